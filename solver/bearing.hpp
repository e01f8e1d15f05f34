#pragma once
// Bearing and squeeze numbers of the nondimensional Reynolds equation (physics-notes.md):
//   Lambda_x = 6 mu u L / (p_a h_m^2),  Lambda_y = 6 mu v L / (p_a h_m^2),
// with (u, v) the local disk surface velocity in slider coordinates, and the squeeze factor
//   sigma_t = 12 mu L^2 / (p_a h_m^2)  [s]
// so that sigma dT(PH) = sigma_t d(PH)/dt with t in seconds (T = omega t for any reference
// omega; omega cancels).
//
// Disk velocity (cml-format.md §0): in slider coordinates the slider centre sits at
// r (sin beta, cos beta) from the disk centre (beta = skew), so a slider point (x, y) is at
// p = r (sin beta, cos beta) + (x - L/2, y - W/2) and the disk surface moves there with
// omega (p_y, -p_x), omega = 2 pi rpm / 60. At the slider centre this is U (cos beta, -sin beta).
#include "kernels/disk_motion.hpp"
#include "kernels/types.hpp"
#include "solver/case.hpp"
#include "solver/grid.hpp"

namespace liftoff {

struct OperatingPoint {
  double radius_m = 0.0;
  double skew_rad = 0.0;
  double rpm = 0.0;
};

/// The disk's motion under a slider of length L and width W (kernels/disk_motion.hpp).
DiskMotion disk_motion(const OperatingPoint& op, double length_m, double width_m);

/// Disk surface velocity (m/s) at slider point (x, y) for a slider of length L and width W.
Vec2 disk_velocity(const OperatingPoint& op, double length_m, double width_m, double x_m,
                   double y_m);

/// Face bearing numbers on a grid.
struct BearingNumbers {
  double lambda_centre = 0.0;  ///< |Lambda| at the slider centre (6 mu U L / (p_a h_m^2))
  double sigma_t_s = 0.0;      ///< 12 mu L^2 / (p_a h_m^2), seconds
  /// (nx+1, ny): Lambda_x at x-face i (x = xf[i]) on row j (y = y_j).
  View2D lambda_xface;
  /// (nx, ny+1): Lambda_y at y-face j (y = yf[j]) on column i (x = x_i).
  View2D lambda_yface;
};

/// Bearing numbers from the air, normalisation height h_m (m), slider length and the operating
/// point. Throws liftoff::Error for non-positive viscosity, ambient pressure or h_m.
BearingNumbers compute_bearing_numbers(const Grid& grid, const Air& air, double reference_height_m,
                                       const OperatingPoint& op);

/// Uniform bearing numbers (tests, 1-D verification): Lambda_x, Lambda_y and sigma_t given.
BearingNumbers uniform_bearing_numbers(const Grid& grid, double lambda_x, double lambda_y,
                                       double sigma_t_s);

}  // namespace liftoff
