#pragma once
// The disk surface's velocity under the slider, for host code and kernels alike
// (solver/bearing.hpp derives it: the slider centre sits at r (sin beta, cos beta) from the
// disk centre, beta the skew, so slider point (x, y) is at p = r (sin beta, cos beta) +
// (x - L/2, y - W/2) and the disk moves there with omega (p_y, -p_x)). u_x depends on y only
// and u_y on x only.
#include "kernels/types.hpp"

namespace liftoff {

struct DiskMotion {
  double omega = 0.0;               ///< rad/s
  double r_sin = 0.0, r_cos = 0.0;  ///< r sin(beta), r cos(beta) (m)
  double half_L = 0.0, half_W = 0.0;

  KOKKOS_INLINE_FUNCTION double u_x(double y_m) const { return omega * (r_cos + (y_m - half_W)); }
  KOKKOS_INLINE_FUNCTION double u_y(double x_m) const { return -omega * (r_sin + (x_m - half_L)); }
};

}  // namespace liftoff
