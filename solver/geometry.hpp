#pragma once
// Slider geometry to clearance. The recess (m, > 0 away from the disk) of the air-bearing
// surface is rasterised once per grid as area averages with sub-cell sampling; the attitude
// then gives the spacing by a cheap kernel (kernels/spacing.hpp) without rasterising again.
//
// Spacing of the CML reference plane:  s_plane(x, y) = h_te + pitch (L - x) - roll (y - W/2)
// Local spacing:                       h(x, y) = s_plane(x, y) + recess(x, y)
#include <string>

#include "kernels/types.hpp"
#include "solver/case.hpp"
#include "solver/grid.hpp"

namespace liftoff {

/// Recess of the slider surface at one point (m): rails (last painted wins), base recess,
/// wall profiles, taper, minus crown, camber and twist. Exact point evaluation.
double recess_at(const Slider& slider, double x_m, double y_m);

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
  /// Control-volume centres and widths (m): plane averages over a CV equal the plane at its centre.
  View1D cv_centre_x_m, cv_centre_y_m, cv_width_x_m, cv_width_y_m;
  /// Host mirrors (filled at build time).
  HostView2D h_recess_cv, h_recess_xface, h_recess_yface;
};

/// Builds the clearance (host rasterisation, then one copy to the device).
/// subsamples: samples per direction per control volume (>= 1).
Clearance build_clearance(const Slider& slider, const Grid& grid, int subsamples);

/// Spacing fields for an attitude (device kernel): h_cv (nx, ny), h_xface (nx+1, ny),
/// h_yface (nx, ny+1) in metres. Views must be allocated with those shapes.
void compute_spacing(const Clearance& c, const Attitude& a, View2D h_cv, View2D h_xface,
                     View2D h_yface);

/// Area of each distinct recess level (m^2) for the summary (exact polygon areas minus overlaps,
/// estimated from the rasterisation).
struct RecessLevel {
  double depth_m;
  double area_m2;
};
std::vector<RecessLevel> recess_levels(const Clearance& c);

}  // namespace liftoff
