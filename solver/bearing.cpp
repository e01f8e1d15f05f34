#include "solver/bearing.hpp"

#include <cmath>
#include <string>

#include "solver/error.hpp"

namespace liftoff {

DiskMotion disk_motion(const OperatingPoint& op, double length_m, double width_m) {
  DiskMotion m;
  m.omega = 2.0 * M_PI * op.rpm / 60.0;
  m.r_sin = op.radius_m * std::sin(op.skew_rad);
  m.r_cos = op.radius_m * std::cos(op.skew_rad);
  m.half_L = 0.5 * length_m;
  m.half_W = 0.5 * width_m;
  return m;
}

Vec2 disk_velocity(const OperatingPoint& op, double length_m, double width_m, double x_m,
                   double y_m) {
  const DiskMotion m = disk_motion(op, length_m, width_m);
  return Vec2{m.u_x(y_m), m.u_y(x_m)};
}

BearingNumbers compute_bearing_numbers(const Grid& grid, const Air& air, double reference_height_m,
                                       const OperatingPoint& op) {
  LIFTOFF_REQUIRE(air.viscosity_Pa_s > 0.0, "bearing numbers: viscosity must be > 0, got " +
                                                std::to_string(air.viscosity_Pa_s));
  LIFTOFF_REQUIRE(air.ambient_pressure_Pa > 0.0,
                  "bearing numbers: ambient pressure must be > 0, got " +
                      std::to_string(air.ambient_pressure_Pa));
  LIFTOFF_REQUIRE(reference_height_m > 0.0, "bearing numbers: h_m must be > 0");
  LIFTOFF_REQUIRE(grid.length_m > 0.0 && grid.nx() >= 2 && grid.ny() >= 2,
                  "bearing numbers: empty grid");
  const double L = grid.length_m, W = grid.width_m;
  const double scale =
      6.0 * air.viscosity_Pa_s * L / (air.ambient_pressure_Pa * reference_height_m * reference_height_m);
  const int nx = grid.nx(), ny = grid.ny();
  BearingNumbers b;
  b.sigma_t_s = 2.0 * scale * L;
  const Vec2 uc = disk_velocity(op, L, W, 0.5 * L, 0.5 * W);
  b.lambda_centre = scale * std::hypot(uc.x, uc.y);
  b.lambda_xface = View2D("liftoff::Bearing::lambda_xface", nx + 1, ny);
  b.lambda_yface = View2D("liftoff::Bearing::lambda_yface", nx, ny + 1);
  auto hx = Kokkos::create_mirror_view(b.lambda_xface);
  auto hy = Kokkos::create_mirror_view(b.lambda_yface);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i <= nx; ++i)
      hx(i, j) = scale * disk_velocity(op, L, W, grid.x.face_m[i], grid.y.node_m[j]).x;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i < nx; ++i)
      hy(i, j) = scale * disk_velocity(op, L, W, grid.x.node_m[i], grid.y.face_m[j]).y;
  Kokkos::deep_copy(b.lambda_xface, hx);
  Kokkos::deep_copy(b.lambda_yface, hy);
  return b;
}

BearingNumbers uniform_bearing_numbers(const Grid& grid, double lambda_x, double lambda_y,
                                       double sigma_t_s) {
  BearingNumbers b;
  b.sigma_t_s = sigma_t_s;
  b.lambda_centre = std::hypot(lambda_x, lambda_y);
  b.lambda_xface = View2D("liftoff::Bearing::lambda_xface", grid.nx() + 1, grid.ny());
  b.lambda_yface = View2D("liftoff::Bearing::lambda_yface", grid.nx(), grid.ny() + 1);
  Kokkos::deep_copy(b.lambda_xface, lambda_x);
  Kokkos::deep_copy(b.lambda_yface, lambda_y);
  return b;
}

}  // namespace liftoff
