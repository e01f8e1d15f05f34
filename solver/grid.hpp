#pragma once
// Structured tensor-product grids with node-centred control volumes (Patankar's practice B):
// nodes x_m[0] = 0 ... x_m[nx-1] = length lie on the slider edges (where P = 1), and the
// control volume of node i spans [xf_m[i], xf_m[i+1]] with xf_m[0] = 0, xf_m[nx] = length and
// interior faces midway between nodes. Boundary control volumes are half cells.
#include <vector>

#include "solver/case.hpp"

namespace liftoff {

struct Grid1D {
  std::vector<double> node_m;  ///< n nodes, strictly increasing, first 0, last = extent
  std::vector<double> face_m;  ///< n+1 control-volume faces
  int size() const { return static_cast<int>(node_m.size()); }
  double cv_width(int i) const { return face_m[i + 1] - face_m[i]; }
  double cv_centre(int i) const { return 0.5 * (face_m[i] + face_m[i + 1]); }
};

struct Grid {
  Grid1D x, y;
  double length_m = 0.0, width_m = 0.0;
  int nx() const { return x.size(); }
  int ny() const { return y.size(); }
};

/// Grid1D from node positions (validates: >= 3 nodes, increasing, ends at 0 and extent).
Grid1D make_grid_1d(std::vector<double> nodes_m);

/// Uniform grid of n nodes on [0, extent].
Grid1D uniform_grid_1d(int n, double extent_m);

/// Graded grid: sections with end positions, end indices and geometric expansion ratios as
/// CML's run.dat gives them (nxt/xnt/dxr). An empty section list gives a uniform grid.
Grid1D graded_grid_1d(int n, double extent_m, const std::vector<GridSection>& sections);

/// The case's grid (before any pressure adaptation).
Grid make_grid(const Slider& slider, const GridSpec& spec);

/// Refuses grids whose fields would not fit in memory (throws InputError naming the field).
void check_grid_memory(const std::string& file, int nx, int ny);

}  // namespace liftoff
