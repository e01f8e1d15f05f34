// Agreement with CML Air on its pico sample (/work/shared/reference/cml-air-pico.md): the
// run.dat as given (standard air, Fukui-Kaneko slip, 0.8 gf at x_f0 = +63 um, 0.32 uN m pitch
// torque, 193 x 193 grid adapted to the pressure: iadpt = 1, solver/adapt.hpp) against CML Air's
// adaptive answer, and the same on a uniform 193 x 193 grid against CML Air's uniform run.
// A run.dat is solved with CML's discretisation choices (the face rule and the grid-adaptation
// rule, docs/validation.md). Criteria of issue #5: nominal fly height within 2 %, pitch 3 %,
// minimum spacing 5 %, stiffness diagonal 10 % (CML's convention, solver/attitude.hpp
// stiffness_cml_convention); roll is reported, not tested.
// Slow (a few dozen 193^2 Reynolds solves): label "slow", still in the normal ctest run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "solver/adapt.hpp"
#include "solver/attitude.hpp"
#include "solver/case_io.hpp"
#include "tests/test_util.hpp"

namespace liftoff {
namespace {

struct PicoRun {
  bool ok = false;
  EquilibriumResult r;
};

/// The pico solve at 193^2 as the run.dat asks (adapted grid) or on a uniform grid (once each
/// per test executable).
const PicoRun& pico_193(bool adapted) {
  static PicoRun runs[2];
  static bool done[2] = {false, false};
  PicoRun& run = runs[adapted ? 1 : 0];
  if (done[adapted ? 1 : 0]) return run;
  done[adapted ? 1 : 0] = true;
  const std::string path = test::shared_path("reference/cml-samples/pico/run.dat");
  if (path.empty()) return run;
  Case c = load_case(path);
  EXPECT_EQ(c.numerics.grid.nx, 193);
  EXPECT_EQ(c.numerics.grid.ny, 193);
  EXPECT_EQ(c.numerics.grid.adapt, 1);
  if (!adapted) c.numerics.grid.adapt = 0;
  AttitudeSolver s;
  const std::vector<EquilibriumResult> rs = fly_operating_points(c, s, AttitudeOptions{});
  run.r = rs.at(0);
  run.ok = true;
  const EquilibriumResult& r = run.r;
  const auto& k = r.stiffness_cml;
  std::printf("pico 193x193 %s: h_te %.4f nm, pitch %.3f urad, roll %.3f urad, min %.4f nm at (%.4f, %.4f) mm, "
              "K diag %.4g %.4g %.4g, %d Reynolds solves, %.2f s\n",
              adapted ? "adapted" : "uniform", r.attitude.fly_height_m * 1e9, r.attitude.pitch_rad * 1e6,
              r.attitude.roll_rad * 1e6, r.min_spacing_m * 1e9, r.min_spacing_x_m * 1e3, r.min_spacing_y_m * 1e3,
              k[0][0], k[1][1], k[2][2], r.reynolds_solves, r.wall_time_s);
  return run;
}

void pico_agrees_with_cml_air() {
  LIFTOFF_REQUIRE_SHARED(run_dat, "reference/cml-samples/pico/run.dat");
  const PicoRun& run = pico_193(true);
  ASSERT_TRUE(run.ok);
  const EquilibriumResult& r = run.r;
  ASSERT_TRUE(r.converged) << r.message;
  ASSERT_TRUE(r.stiffness_computed);
  EXPECT_EQ(r.grid_adaptations, 2);
  // CML Air, adaptive 193 x 193 grid (cml-air-pico.md); issue #5's tolerances
  EXPECT_NEAR(r.attitude.fly_height_m * 1e9, 6.872, 0.02 * 6.872);
  EXPECT_NEAR(r.attitude.pitch_rad * 1e6, 117.28, 0.03 * 117.28);
  EXPECT_NEAR(r.min_spacing_m * 1e9, 2.333, 0.05 * 2.333);
  EXPECT_NEAR(r.stiffness_cml[0][0], 0.4037, 0.10 * 0.4037);
  EXPECT_NEAR(r.stiffness_cml[1][1], 0.4333, 0.10 * 0.4333);
  EXPECT_NEAR(r.stiffness_cml[2][2], 0.0205, 0.10 * 0.0205);
  // the minimum lies at the trailing edge of the ID-side rail, as CML's (0.840, 0.323) mm
  EXPECT_NEAR(r.min_spacing_x_m, 0.840e-3, 0.01e-3);
  EXPECT_NEAR(r.min_spacing_y_m, 0.323e-3, 0.02e-3);
  // the points of interest follow the same plane: spacing falls toward the trailing edge
  ASSERT_EQ(r.poi_spacing_m.size(), 4u);
  EXPECT_LT(r.poi_spacing_m[0], r.poi_spacing_m[1]);
  EXPECT_LT(r.poi_spacing_m[1], r.poi_spacing_m[2]);
  // CML's spacings there (2.839, 3.347, 3.872, 33.99 nm) and its positive and negative air
  // forces (3.1368 g, -2.3368 g), to the fly height's 2 %
  const double poi_nm[4] = {2.839, 3.347, 3.872, 33.99};
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(r.poi_spacing_m[k] * 1e9, poi_nm[k], 0.02 * poi_nm[k]) << "poi " << k + 1;
  const double gram = 9.80665e-3;
  EXPECT_NEAR(r.loads.air.positive_force_N / gram, 3.1368, 0.02 * 3.1368);
  EXPECT_NEAR(r.loads.air.negative_force_N / gram, -2.3368, 0.02 * 2.3368);
}

/// Uniform 193^2 against CML Air's uniform 193^2 run (6.905 nm, 122.31 urad, minimum 2.434 nm),
/// with issue #5's tolerances.
void pico_uniform_agrees_with_cml_uniform() {
  LIFTOFF_REQUIRE_SHARED(run_dat, "reference/cml-samples/pico/run.dat");
  const PicoRun& run = pico_193(false);
  ASSERT_TRUE(run.ok);
  const EquilibriumResult& r = run.r;
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.grid_adaptations, 0);
  EXPECT_NEAR(r.attitude.fly_height_m * 1e9, 6.905, 0.02 * 6.905);
  EXPECT_NEAR(r.attitude.pitch_rad * 1e6, 122.31, 0.03 * 122.31);
  EXPECT_NEAR(r.min_spacing_m * 1e9, 2.434, 0.05 * 2.434);
}

/// The pico sample at 2000 rpm, where CML Air's quasi-Newton search oscillates and does not
/// converge (issue #5): liftoff's Newton converges from CML's initial guess, on the uniform and on
/// the adapted 97^2 grid, in a handful of iterations, with the loads balancing the suspension.
void pico_converges_at_2000_rpm() {
  LIFTOFF_REQUIRE_SHARED(run_dat, "reference/cml-samples/pico/run.dat");
  for (int adapt : {0, 1}) {
    Case c = load_case(run_dat);
    c.disk.rpm = {2000.0};
    c.numerics.grid.nx = c.numerics.grid.ny = 97;
    c.numerics.grid.adapt = adapt;
    c.numerics.compute_stiffness = false;
    AttitudeSolver s;
    const EquilibriumResult r = fly_operating_points(c, s, AttitudeOptions{}).at(0);
    ASSERT_TRUE(r.converged) << (adapt ? "adapted: " : "uniform: ") << r.message;
    EXPECT_LE(r.iterations, 12) << "adapt " << adapt;
    const AttitudeLoads& l = r.loads;
    const double f0 = c.suspension.preload_N;
    EXPECT_NEAR(l.air.force_N + l.contact.force_N, f0, 1e-4 * f0) << "adapt " << adapt;
    EXPECT_LE(l.error(), c.numerics.equilibrium_tolerance) << "adapt " << adapt;
    EXPECT_GT(r.attitude.fly_height_m, 0.0);
    std::printf("pico 2000 rpm, 97^2 %s: h_te %.4f nm, pitch %.3f urad, %d Newton iterations\n",
                adapt ? "adapted" : "uniform", r.attitude.fly_height_m * 1e9, r.attitude.pitch_rad * 1e6,
                r.iterations);
  }
}

}  // namespace

TEST(PicoCml, ConvergesAt2000Rpm) { pico_converges_at_2000_rpm(); }
TEST(PicoCml, AdaptedAgreesWithCmlAir) { pico_agrees_with_cml_air(); }
TEST(PicoCml, UniformFlyHeightPitchMinSpacing) { pico_uniform_agrees_with_cml_uniform(); }

}  // namespace liftoff
