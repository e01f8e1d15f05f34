#pragma once
// Slider geometry to clearance. The recess (m, > 0 away from the disk) of the air-bearing
// surface is rasterised once per grid as area averages with sub-cell sampling; the attitude
// then gives the spacing by a cheap kernel (kernels/spacing.hpp) without rasterising again.
//
// Spacing of the CML reference plane:  s_plane(x, y) = h_te + pitch (L - x) - roll (y - W/2)
// Local spacing:                       h(x, y) = s_plane(x, y) + recess(x, y)
#include <string>
#include <vector>

#include "kernels/types.hpp"
#include "solver/case.hpp"
#include "solver/grid.hpp"

namespace liftoff {

/// Recess of the slider surface at one point (m): rails (last painted wins), base recess,
/// wall profiles, taper, minus crown, camber and twist. Exact point evaluation (docs/geometry.md).
/// Throws InputError for an inconsistent slider (see SliderShape).
double recess_at(const Slider& slider, double x_m, double y_m);

/// A slider prepared for repeated evaluation: validated polygons, outward normals, plane
/// coefficients, wall-profile edge bands with their bounding boxes. recess_at(slider, x, y)
/// equals SliderShape(slider).recess(x, y) bit for bit, and recess_row gives the same values for
/// a whole line of points at once (scanline polygon crossings instead of point-in-polygon tests).
class SliderShape {
 public:
  /// Validates the slider (sizes, >= 3 finite vertices per rail, wall indices and tables,
  /// non-colinear plane vertices); throws InputError naming the rail, vertex or wall.
  explicit SliderShape(const Slider& slider);

  /// Per-thread scratch for recess_row. reserve() grows it (call it before a parallel region).
  struct RowScratch {
    std::vector<double> crossings, in_s, in_v;
    std::vector<int> owner;
    void reserve(int n_points, int max_vertices);
  };

  /// Recess at one point (m).
  double recess(double x_m, double y_m) const;
  /// Recess at the n points (xs[k], y), xs sorted ascending, into out[k]. If owner is not null,
  /// owner[k] receives the index of the rail whose polygon sets the point's level (the last rail
  /// containing it, boundary included) or -1 for the base recess.
  void recess_row(double y_m, const double* xs_m, int n, double* out, int* owner,
                  RowScratch& scratch) const;

  int rail_count() const { return static_cast<int>(rails_.size()); }
  int max_vertices() const { return max_vertices_; }
  const Slider& slider() const { return slider_; }

  struct PolyEdge {
    double ax, ay, bx, by;
  };
  struct PreparedRail {
    std::vector<PolyEdge> edges;
    double ymin, ymax;
    bool plane;
    double depth;       ///< Step rails
    double pa, pb, pc;  ///< Plane rails: recess = pa x + pb y + pc
  };
  /// One flagged edge of a walled step rail (depth < base recess).
  struct WallEdge {
    int rail, wall;         ///< rail index, 0-based wall index
    double ax, ay, bx, by;  ///< edge from a to b
    double ux, uy, len;     ///< unit direction and length
    double nx, ny;          ///< outward unit normal
    double prev_ux, prev_uy, next_ux, next_uy;
    bool round_start, round_end;  ///< convex vertex shared with another flagged edge
    /// The neighbour edge at the start (end) has no wall profile: the band stops at that
    /// neighbour's line (CML Air mitres each band end against the neighbour's offset line, at
    /// distance 0 for an unflagged edge), on the side where the edge itself lies.
    bool clip_start = false, clip_end = false;
    double clip_prev_ux = 0.0, clip_prev_uy = 0.0, clip_next_ux = 0.0, clip_next_uy = 0.0;
    double clip_start_sign = 1.0, clip_end_sign = 1.0;
    double x0, x1, y0, y1;        ///< bounding box of the band (edge grown by the band width)
  };

 private:
  double wall_value(int wall, double d) const;
  Slider slider_;
  std::vector<PreparedRail> rails_;
  std::vector<WallEdge> wall_edges_;
  int max_vertices_ = 0;
  bool has_inner_bands_ = false;  ///< some wall starts inside its polygon
};

/// One recess level of the summary (see recess_levels).
struct RecessLevel {
  double depth_m;  ///< nominal level (plane rails: the plane at the polygon's vertex mean)
  double area_m2;
  int rails = 0;       ///< polygons painted at this level (0: base recess only)
  bool plane = false;  ///< a plane (ramp) rail, listed on its own
  bool base = false;   ///< the level includes the base recess
};

/// Rasterised recess on a grid. Device Views plus host mirrors of the same data.
struct Clearance {
  Grid grid;
  /// (nx, ny): mean recess over node (i, j)'s control volume.
  View2D recess_cv;
  /// (nx+1, ny): mean recess along the x-face at xf[i] (between nodes i-1 and i) over the
  /// face's extent [yf[j], yf[j+1]]; i = 0 and i = nx are the slider edges.
  View2D recess_xface;
  /// (nx, ny+1): mean recess along the y-face at yf[j] over [xf[i], xf[i+1]].
  View2D recess_yface;
  /// The face's shallowest and deepest recess about its mean, over the same samples (m):
  /// xface_lo_m = min - recess_xface <= 0, xface_hi_m = max - recess_xface >= 0 (nx+1, ny),
  /// likewise yface_lo_m, yface_hi_m (nx, ny+1): attitude independent. For CML's face rule
  /// (ReynoldsSolver::set_face_extremes) the face's shallowest and deepest spacing are taken as
  /// h_face + lo and h_face + hi, the reference plane at the face centre: its linear variation
  /// along the face (pitch or roll times the face length) is left out. Empty unless
  /// build_clearance was asked for them.
  View2D xface_lo_m, xface_hi_m, yface_lo_m, yface_hi_m;
  /// Control-volume centres and widths (m): plane averages over a CV equal the plane at its centre.
  View1D cv_centre_x_m, cv_centre_y_m, cv_width_x_m, cv_width_y_m;
  /// Control-volume face positions (m): face_x_m (nx+1) = grid.x.face_m, face_y_m (ny+1).
  View1D face_x_m, face_y_m;
  /// Host mirrors (filled at build time; the same Views when the device is the host).
  HostView2D h_recess_cv, h_recess_xface, h_recess_yface;
  int subsamples = 0;
  /// Sampled area (m^2) where each polygon sets the level: [0] base recess, [k+1] rail k
  /// (rails painted in order, so overlaps count for the later rail; wall bands not subtracted).
  std::vector<double> painted_area_m2;
  /// The painted areas grouped by recess level (what recess_levels returns).
  std::vector<RecessLevel> levels;
};

/// Builds the clearance (host rasterisation, then one copy to the device).
/// subsamples: samples per direction per control volume (>= 1). The samples of CV i along x are
/// x = xf[i] + (k + 0.5) * (xf[i+1] - xf[i]) / subsamples, k = 0 .. subsamples-1 (likewise in y);
/// recess_cv is the mean of recess_at over the subsamples^2 points (x_k, y_l), recess_xface(i, j)
/// the mean over (xf[i], y_l) and recess_yface(i, j) the mean over (x_k, yf[j]).
/// face_extremes: also the faces' extremes about their means (xface_lo_m ... yface_hi_m, for
/// CML's face rule); otherwise those four Views stay empty and nothing is spent on them.
Clearance build_clearance(const Slider& slider, const Grid& grid, int subsamples,
                          bool face_extremes = false);

/// Spacing fields for an attitude (device kernel): h_cv (nx, ny), h_xface (nx+1, ny),
/// h_yface (nx, ny+1) in metres. Views must be allocated with those shapes.
void compute_spacing(const Clearance& c, const Attitude& a, View2D h_cv, View2D h_xface,
                     View2D h_yface);

/// h_cv alone (nx, ny), the same values as compute_spacing's (the squeeze term's history level).
void compute_spacing_cv(const Clearance& c, const Attitude& a, View2D h_cv);

/// compute_spacing that also returns how many of the three fields' entries are not positive
/// and finite (counted as they are written: ReynoldsSolver::assume_spacing_checked).
int compute_spacing_checked(const Clearance& c, const Attitude& a, View2D h_cv, View2D h_xface,
                            View2D h_yface);

/// Area of each distinct recess level (m^2) for the summary (exact polygon areas minus overlaps,
/// estimated from the rasterisation).
std::vector<RecessLevel> recess_levels(const Clearance& c);

}  // namespace liftoff
