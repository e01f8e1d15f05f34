// Steady attitude solver (solver/attitude.hpp) on the textbook two-rail taper-flat slider
// (examples/taper-flat.toml) on coarse grids: force and moment balance at convergence checked by
// an independent re-evaluation and reduction, fly height against rpm and preload, the zero-speed
// contact equilibrium, a poor initial guess, the stiffness against a finite difference of the
// converged loads, and a slider that cannot fly.
#include <gtest/gtest.h>

#include <algorithm>

#include <chrono>
#include <cmath>

#include "solver/attitude.hpp"
#include "solver/case_io.hpp"
#include "tests/test_util.hpp"

namespace liftoff {
namespace {

constexpr double kGf = 9.80665e-3;

Case taper_flat(int nx = 49, int ny = 33) {
  Case c = load_case(test::source_path("examples/taper-flat.toml"));
  set_uniform_grid(c.numerics.grid, nx, ny);
  c.numerics.grid.geometry_subsamples = 2;
  return c;
}

OperatingPoint op_of(const Case& c, double rpm) {
  OperatingPoint op = operating_points(c).at(0);
  op.rpm = rpm;
  return op;
}

EquilibriumResult fly(const Case& c, double rpm, double tol = 1e-8, const Attitude* start = nullptr) {
  AttitudeSolver s;
  AttitudeOptions o;
  o.tolerance = tol;
  o.compute_stiffness = false;
  s.setup(c, op_of(c, rpm), o);
  return s.solve(start ? *start : c.initial);
}

void balance_at_convergence() {
  const Case c = taper_flat();
  AttitudeSolver s;
  AttitudeOptions o;
  o.tolerance = 1e-9;
  s.setup(c, op_of(c, 5400.0), o);
  const EquilibriumResult r = s.solve(c.initial);
  ASSERT_TRUE(r.converged) << r.message;
  const double f0 = c.suspension.preload_N, L = c.slider.length_m;
  // independent: re-evaluate at the returned attitude from ambient pressure, reduce the pressure
  // again about the load point
  s.evaluate(r.attitude);
  const AirForces air = reduce_air_forces(s.grid(), c.air.ambient_pressure_Pa, s.pressure(),
                                          c.suspension.load_x_m, c.suspension.load_y_m);
  const AttitudeLoads l = s.evaluate(r.attitude);
  const double F = air.force_N + l.contact.force_N;
  EXPECT_NEAR(F, f0, 1e-6 * f0);
  EXPECT_NEAR(air.pitch_moment_Nm + l.shear_pitch_moment_Nm + l.contact.pitch_moment_Nm +
                  l.contact.friction_pitch_moment_Nm + c.suspension.pitch_torque_Nm,
              0.0, 1e-6 * f0 * L);
  EXPECT_NEAR(air.roll_moment_Nm + l.shear_roll_moment_Nm + l.contact.roll_moment_Nm +
                  l.contact.friction_roll_moment_Nm + c.suspension.roll_torque_Nm,
              0.0, 1e-6 * f0 * L);
  // a taper-flat slider flies on positive pressure only, tens of nanometres high, leading edge up
  EXPECT_GT(r.attitude.fly_height_m, 10e-9);
  EXPECT_LT(r.attitude.fly_height_m, 300e-9);
  EXPECT_GT(r.attitude.pitch_rad, 0.0);
  EXPECT_LT(std::fabs(air.negative_force_N), 0.05 * f0);
  // symmetric slider, zero skew: roll only from the radial speed gradient, small
  EXPECT_LT(std::fabs(r.attitude.roll_rad), 0.2 * r.attitude.pitch_rad);
  // stiffness: the vertical stiffness is positive, and matches a central difference of the
  // force with a step 5x larger than the solver's (within 3 %)
  ASSERT_TRUE(r.stiffness_computed);
  EXPECT_GT(r.stiffness[0][0], 0.0);
  EXPECT_GT(r.stiffness[1][1], 0.0);  // a pitch-up disturbance meets a pitch-down air moment
  const double dh = 0.1e-9;
  Attitude up = r.attitude, dn = r.attitude;
  up.fly_height_m += dh;
  dn.fly_height_m -= dh;
  const double kz = -(s.evaluate(up).air.force_N - s.evaluate(dn).air.force_N) / (2 * dh);
  EXPECT_NEAR(r.stiffness[0][0], kz, 0.03 * kz);
}

void fly_height_rises_with_rpm_falls_with_preload() {
  const Case c = taper_flat();
  double prev = 0.0;
  for (double rpm : {3600.0, 5400.0, 8000.0}) {
    const EquilibriumResult r = fly(c, rpm, 1e-7);
    ASSERT_TRUE(r.converged) << rpm << ": " << r.message;
    EXPECT_GT(r.attitude.fly_height_m, prev * 1.05) << rpm;
    prev = r.attitude.fly_height_m;
  }
  prev = 1.0;
  for (double gf : {2.5, 3.5, 5.0}) {
    Case d = c;
    d.suspension.preload_N = gf * kGf;
    const EquilibriumResult r = fly(d, 5400.0, 1e-7);
    ASSERT_TRUE(r.converged) << gf << ": " << r.message;
    EXPECT_LT(r.attitude.fly_height_m, prev * 0.97) << gf;
    prev = r.attitude.fly_height_m;
  }
}

void zero_speed_contact_carries_the_preload() {
  Case c = taper_flat();
  c.initial.fly_height_m = 8e-9;
  c.initial.pitch_rad = 0.0;
  const EquilibriumResult r = fly(c, 0.0, 1e-9);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.loads.air.force_N, 0.0);
  EXPECT_NEAR(r.loads.contact.force_N, c.suspension.preload_N, 1e-6 * c.suspension.preload_N);
  EXPECT_EQ(r.loads.contact.friction_N, 0.0);  // no sliding on a disk at rest
  // contact alone balances the moments about the load point (the taper shifts the contact
  // centroid aft of the centre, so the slider tilts a little: well under a microradian per mm)
  EXPECT_NEAR(r.loads.contact.pitch_moment_Nm, 0.0, 1e-6 * c.suspension.preload_N * c.slider.length_m);
  EXPECT_NEAR(r.loads.contact.roll_moment_Nm, 0.0, 1e-6 * c.suspension.preload_N * c.slider.length_m);
  EXPECT_LT(std::fabs(r.attitude.pitch_rad), 5e-6);
  EXPECT_LT(std::fabs(r.attitude.roll_rad), 1e-7);  // the rails are symmetric in y
  EXPECT_GT(r.min_spacing_m, 0.5 * c.contact.sigma_m);
  EXPECT_LT(r.min_spacing_m, 6.0 * c.contact.sigma_m);
  EXPECT_GT(r.loads.contact.real_area_m2, 0.0);
}

// AttitudeSolver::min_spacing (CML's minimum over the nodes, POIs and rail centres) against a
// search over the nodes here: the least spacing, at its first node in CML's order (j, then i),
// also where many nodes tie (a flat attitude over the flat rails), and the value at that point.
void min_spacing_is_the_first_least_node() {
  const Case c = taper_flat(49, 33);
  AttitudeSolver s;
  s.setup(c, op_of(c, 5400.0), AttitudeOptions{});
  const Grid& g = s.grid();
  const double L = c.slider.length_m, W = c.slider.width_m, nudge = 1e-8 * L;
  const double pitches[4] = {0.0, 120e-6, -40e-6, 5e-6};
  const double rolls[4] = {0.0, 3e-6, -2e-6, 0.0};
  for (int t = 0; t < 4; ++t) {
    Attitude a;
    a.fly_height_m = 10e-9;
    a.pitch_rad = pitches[t];
    a.roll_rad = rolls[t];
    double sm = 0.0, xm = 0.0, ym = 0.0;
    s.min_spacing(a, sm, xm, ym);
    double best = 1e300, bx = 0.0, by = 0.0;
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const double x = std::clamp(g.x.node_m[i], nudge, L - nudge);
        const double y = std::clamp(g.y.node_m[j], nudge, W - nudge);
        const double h = s.spacing_at(a, x, y);
        if (h < best) best = h, bx = x, by = y;
      }
    SCOPED_TRACE("attitude " + std::to_string(t));
    EXPECT_NEAR(sm, s.spacing_at(a, xm, ym), 1e-22);
    EXPECT_LE(sm, best + 1e-22);  // the POIs and rail centres can only lower it
    if (sm > best - 1e-22) {      // a node has it: the first one
      EXPECT_EQ(xm, bx);
      EXPECT_EQ(ym, by);
    }
  }
}

void poor_initial_guess_reaches_the_same_attitude() {
  const Case c = taper_flat();
  const EquilibriumResult good = fly(c, 5400.0, 1e-9);
  ASSERT_TRUE(good.converged) << good.message;
  Attitude bad;
  bad.fly_height_m = 400e-9;
  bad.pitch_rad = 20e-6;
  bad.roll_rad = 30e-6;
  const EquilibriumResult r = fly(c, 5400.0, 1e-9, &bad);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.attitude.fly_height_m, good.attitude.fly_height_m, 1e-3 * good.attitude.fly_height_m);
  EXPECT_NEAR(r.attitude.pitch_rad, good.attitude.pitch_rad, 1e-3 * good.attitude.pitch_rad);
}

void slider_that_cannot_fly_stops_with_a_message() {
  Case c = taper_flat(33, 25);
  c.contact.model = ContactModel::None;
  c.suspension.preload_N = 2000 * kGf;  // 2 kgf on a 2 mm slider
  const auto t0 = std::chrono::steady_clock::now();
  const EquilibriumResult r = fly(c, 5400.0, 1e-6);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("cannot fly"), std::string::npos) << r.message;
  EXPECT_LT(secs, 30.0);
}

}  // namespace

// A flat slider parallel to the disk at zero skew: P = 1 solves Reynolds exactly, so the film
// shear is pure Couette, mu U / (h + 2 a lambda) with U_x = omega (r + y - W/2), whose mean
// over the slider is omega r: F_x = mu omega r L W / (h + 2 a lambda), F_y = 0, and its moment
// about the load point (zl above the ABS) lowers the pitch: M_p = -zl F_x.
void shear_of_a_parallel_film() {
  Case c = taper_flat(33, 25);
  Slider& sl = c.slider;
  sl.rails.clear();
  sl.walls.clear();
  sl.base_recess_m = 0.0;
  sl.taper_length_m = sl.taper_angle_rad = 0.0;
  sl.crown_m = sl.camber_m = sl.twist_m = 0.0;
  OperatingPoint op = op_of(c, 5400.0);
  op.skew_rad = 0.0;
  AttitudeSolver s;
  s.setup(c, op, AttitudeOptions{});
  Attitude a;
  a.fly_height_m = 100e-9;
  a.pitch_rad = 0.0;
  a.roll_rad = 0.0;
  const AttitudeLoads l = s.evaluate(a);
  const double omega = 2.0 * M_PI * op.rpm / 60.0, alpha = c.air.accommodation;
  const double fx = c.air.viscosity_Pa_s * omega * op.radius_m * sl.length_m * sl.width_m /
                    (a.fly_height_m + 2.0 * (2.0 - alpha) / alpha * c.air.mean_free_path_m);
  EXPECT_NEAR(l.air.force_N, 0.0, 1e-9 * c.air.ambient_pressure_Pa * sl.length_m * sl.width_m);
  EXPECT_NEAR(l.shear_force_x_N, fx, 1e-6 * fx);
  EXPECT_NEAR(l.shear_force_y_N, 0.0, 1e-6 * fx);
  EXPECT_NEAR(l.shear_pitch_moment_Nm, -sl.thickness_m * fx, 1e-6 * sl.thickness_m * fx);
  EXPECT_NEAR(l.shear_roll_moment_Nm, 0.0, 1e-6 * sl.thickness_m * fx);
}

// The shear reduction kernel (AirShearReducer) against the host loop it replaced, term for
// term the same formulas (CML Air's shear: -(h/2) dp per face plus mu U dA / (h + slip)), on a
// graded grid with a skewed operating point and fields that vary in both directions; the two
// differ only in the order of summation, so they agree to round-off of the sum of |terms|.
void shear_kernel_equals_host_loop() {
  const Case c = taper_flat();
  const double L = c.slider.length_m, W = c.slider.width_m;
  std::vector<double> xs, ys;
  const int nx = 41, ny = 29;
  for (int i = 0; i < nx; ++i) xs.push_back(L * std::pow(double(i) / (nx - 1), 1.4));
  for (int j = 0; j < ny; ++j) ys.push_back(W * (0.5 - 0.5 * std::cos(M_PI * j / (ny - 1))));
  Grid g;
  g.x = make_grid_1d(xs);
  g.y = make_grid_1d(ys);
  g.length_m = L;
  g.width_m = W;
  OperatingPoint op;
  op.radius_m = 0.021;
  op.skew_rad = 0.23;
  op.rpm = 7200.0;
  View2D P("P", nx, ny), hx("hx", nx + 1, ny), hy("hy", nx, ny + 1);
  auto hP = Kokkos::create_mirror_view(P);
  auto hhx = Kokkos::create_mirror_view(hx);
  auto hhy = Kokkos::create_mirror_view(hy);
  auto spacing = [&](double x, double y) { return 20e-9 + 60e-9 * (1.0 - x / L) + 8e-9 * std::sin(7.0 * y / W); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      hP(i, j) = 1.0 + 6.0 * std::sin(M_PI * xs[i] / L) * std::sin(M_PI * ys[j] / W) *
                           (1.0 + std::cos(9.0 * xs[i] / L));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i <= nx; ++i) hhx(i, j) = spacing(g.x.face_m[i], ys[j]);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i < nx; ++i) hhy(i, j) = spacing(xs[i], g.y.face_m[j]);
  Kokkos::deep_copy(P, hP);
  Kokkos::deep_copy(hx, hhx);
  Kokkos::deep_copy(hy, hhy);
  AirShearReducer red;
  red.setup(g, c.air, L, W);
  const AirShear k = red.reduce(P, hx, hy, op);
  // reference: the host loop of the first implementation (solver/attitude.cpp, 010e434)
  const double pa = c.air.ambient_pressure_Pa, mu = c.air.viscosity_Pa_s;
  const double alpha = c.air.accommodation > 0.0 ? c.air.accommodation : 1.0;
  const double slip = 2.0 * (2.0 - alpha) / alpha * c.air.mean_free_path_m;
  double fx = 0.0, fy = 0.0, ax = 0.0, ay = 0.0, px = 0.0, py = 0.0;  // px, py: see below
  for (int j = 0; j < ny; ++j) {
    const double dy = g.y.cv_width(j);
    for (int i = 1; i < nx; ++i) {
      const double dx = xs[i] - xs[i - 1], h = hhx(i, j);
      const double u = disk_velocity(op, L, W, g.x.face_m[i], ys[j]).x;
      const double tp = -0.5 * h * (hP(i, j) - hP(i - 1, j)) * pa * dy;
      const double tc = mu * u * dx * dy / (h + slip);
      fx += tp + tc;
      ax += std::fabs(tp) + std::fabs(tc);
      px += std::fabs(tp);
    }
  }
  for (int j = 1; j < ny; ++j) {
    const double dy = ys[j] - ys[j - 1];
    for (int i = 0; i < nx; ++i) {
      const double dx = g.x.cv_width(i), h = hhy(i, j);
      const double v = disk_velocity(op, L, W, xs[i], g.y.face_m[j]).y;
      const double tp = -0.5 * h * (hP(i, j) - hP(i, j - 1)) * pa * dx;
      const double tc = mu * v * dx * dy / (h + slip);
      fy += tp + tc;
      ay += std::fabs(tp) + std::fabs(tc);
      py += std::fabs(tp);
    }
  }
  // both parts carry weight in this field (px, py: sums of |pressure-driven terms|), so the
  // check below is blind to neither; and the sums do not cancel to round-off
  EXPECT_GT(px, 0.01 * ax);
  EXPECT_GT(ax - px, 0.01 * ax);
  EXPECT_GT(py, 0.01 * ay);
  EXPECT_GT(ay - py, 0.01 * ay);
  EXPECT_GT(std::fabs(fx), 1e-6 * ax);
  EXPECT_GT(std::fabs(fy), 1e-6 * ay);
  EXPECT_NEAR(k.force_x_N, fx, 1e-13 * ax);
  EXPECT_NEAR(k.force_y_N, fy, 1e-13 * ay);
  // deterministic: the same answer bit for bit on a second call
  const AirShear k2 = red.reduce(P, hx, hy, op);
  EXPECT_EQ(k2.force_x_N, k.force_x_N);
  EXPECT_EQ(k2.force_y_N, k.force_y_N);
}

TEST(Attitude, BalanceAtConvergence) { balance_at_convergence(); }
TEST(Attitude, ShearOfAParallelFilm) { shear_of_a_parallel_film(); }
TEST(Attitude, ShearKernelEqualsHostLoop) { shear_kernel_equals_host_loop(); }
TEST(Attitude, FlyHeightRisesWithRpmFallsWithPreload) { fly_height_rises_with_rpm_falls_with_preload(); }
TEST(Attitude, ZeroSpeedContactCarriesThePreload) { zero_speed_contact_carries_the_preload(); }
TEST(Attitude, PoorInitialGuess) { poor_initial_guess_reaches_the_same_attitude(); }
TEST(Attitude, MinSpacingIsTheFirstLeastNode) { min_spacing_is_the_first_least_node(); }
TEST(Attitude, CannotFly) { slider_that_cannot_fly_stops_with_a_message(); }

}  // namespace liftoff
