// Quasi-static take-off velocity (solver/takeoff_qs.hpp) on the taper-flat slider on a coarse
// grid: the bracket meets the criterion, the sweep starts from the zero-speed contact
// equilibrium, and the TOV falls when the roughness sigma falls (Hu & Bogy 1996, fig. 17).
#include <gtest/gtest.h>

#include <cmath>

#include "solver/case_io.hpp"
#include "solver/takeoff_qs.hpp"
#include "tests/test_util.hpp"

namespace liftoff {
namespace {

Case coarse_taper_flat() {
  Case c = load_case(test::source_path("examples/taper-flat.toml"));
  set_uniform_grid(c.numerics.grid, 33, 25);
  c.numerics.grid.geometry_subsamples = 2;
  c.numerics.reynolds_tolerance = 1e-8;
  return c;
}

TakeoffResult tov(const Case& c) {
  TakeoffOptions o;
  o.steps = 8;
  o.max_speed_m_s = 4.0;
  o.attitude.tolerance = 1e-7;
  o.attitude.compute_stiffness = false;
  return quasi_static_takeoff(c, o);
}

void take_off_meets_the_criterion() {
  const Case c = coarse_taper_flat();
  const TakeoffResult t = tov(c);
  ASSERT_TRUE(t.found) << t.message;
  const double f0 = c.suspension.preload_N;
  // the sweep starts at rest, where contact carries the whole preload
  ASSERT_FALSE(t.sweep.empty());
  EXPECT_EQ(t.sweep.front().speed_m_s, 0.0);
  EXPECT_NEAR(t.sweep.front().eq.loads.contact.force_N, f0, 1e-6 * f0);
  // at the TOV the contact force is 1 % of the preload; the bracket is 0.1 % of the speed wide
  // and ln F_c is smooth, so the criterion holds to a few percent of itself
  EXPECT_NEAR(t.at_take_off.loads.contact.force_N / f0, 0.01, 0.001);
  EXPECT_GT(t.take_off_velocity_m_s, 0.0);
  EXPECT_LT(t.take_off_velocity_m_s, 4.0 * 4);
  // the bracket: a converged solve within 0.1 % below the TOV still has more contact
  double below = -1.0, above = 1e9;
  for (const auto& p : t.sweep) {
    if (p.speed_m_s < t.take_off_velocity_m_s) below = std::max(below, p.speed_m_s);
    if (p.speed_m_s > t.take_off_velocity_m_s) above = std::min(above, p.speed_m_s);
  }
  EXPECT_LT(std::min(t.take_off_velocity_m_s - below, above - t.take_off_velocity_m_s),
            1.5e-3 * t.take_off_velocity_m_s);
  // contact force falls with speed over the sweep
  for (size_t k = 1; k < t.sweep.size(); ++k)
    EXPECT_LE(t.sweep[k].eq.loads.contact.force_N, t.sweep[k - 1].eq.loads.contact.force_N * (1 + 1e-9));
  // take-off fly height: a few sigma
  EXPECT_GT(t.take_off_fly_height_m, 1.0 * c.contact.sigma_m);
  EXPECT_LT(t.take_off_fly_height_m, 10.0 * c.contact.sigma_m);
}

void tov_falls_with_sigma() {
  Case rough = coarse_taper_flat();
  Case smooth = rough;
  smooth.contact.sigma_m = 0.5 * rough.contact.sigma_m;
  const TakeoffResult tr = tov(rough), ts = tov(smooth);
  ASSERT_TRUE(tr.found) << tr.message;
  ASSERT_TRUE(ts.found) << ts.message;
  EXPECT_LT(ts.take_off_velocity_m_s, 0.9 * tr.take_off_velocity_m_s);
  EXPECT_LT(ts.take_off_fly_height_m, tr.take_off_fly_height_m);
}

/// The nutcracker-like slider without crown at 65 x 65: near take-off its attitude changes fast
/// with the speed (pitch 0.5 -> 23 urad between 745 and 900 rpm), and a Newton solve started
/// from the contact side of the bracket does not converge. The search retries from the flying
/// side and the interpolated attitude, and continuation halves its step where a solve fails, so
/// the take-off is found; the rows it keeps are all converged solves.
void tov_found_where_the_attitude_turns_fast() {
  Case c = load_case(test::source_path("examples/nutcracker.toml"));
  c.slider.crown_m = 0.0;
  set_uniform_grid(c.numerics.grid, 65, 65);
  TakeoffOptions o;
  o.attitude.compute_stiffness = false;
  const TakeoffResult t = quasi_static_takeoff(c, o);
  ASSERT_TRUE(t.found) << t.message;
  const double f0 = c.suspension.preload_N;
  EXPECT_NEAR(t.at_take_off.loads.contact.force_N / f0, 0.01, 0.002);
  for (const auto& p : t.sweep) EXPECT_TRUE(p.eq.converged) << "row at " << p.speed_m_s << " m/s";
}

}  // namespace

TEST(Tov, FoundWhereTheAttitudeTurnsFast) { tov_found_where_the_attitude_turns_fast(); }
TEST(Tov, TakeOffMeetsTheCriterion) { take_off_meets_the_criterion(); }
TEST(Tov, FallsWithSigma) { tov_falls_with_sigma(); }

}  // namespace liftoff
