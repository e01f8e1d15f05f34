// The take-off run (solver/takeoff.hpp) on the nutcracker-like slider at coarse grids:
//  - a slider released from a disturbed attitude at full speed settles to the static attitude
//    of the attitude solver (issue #5) within 0.5 %;
//  - a run killed and resumed from its last checkpoint gives bit for bit the uninterrupted run;
//  - the paper's sequence (Hu & Bogy 1996, Figs 3-5): a start-up oscillation, the trailing-edge
//    fly height rising after the start, a minimum before take-off, then take-off; a larger
//    friction coefficient changes the TOV by less than 3 % but raises the start-up oscillation;
//  - hybrid and fully dynamic runs give the same TOV within 5 % (fast ramp, coarse grid).
#include <gtest/gtest.h>

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "solver/attitude.hpp"
#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/suspension.hpp"
#include "solver/takeoff.hpp"
#include "tests/test_util.hpp"

namespace liftoff {
namespace {

namespace fs = std::filesystem;

Case nutcracker(int n) {
  Case c = load_case(test::source_path("examples/nutcracker.toml"));
  set_uniform_grid(c.numerics.grid, n, n);
  return c;
}

std::string temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("liftoff_test_takeoff_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

void released_slider_settles_to_the_static_attitude() {
  Case c = nutcracker(41);
  const double rpm = c.disk.rpm.front();
  c.disk.spinup.kind = SpinUp::Kind::Table;  // full speed from t = 0
  c.disk.spinup.table_time_s = {0.0, 1.0};
  c.disk.spinup.table_rpm = {rpm, rpm};
  c.dynamics.mode = Dynamics::Mode::Dynamic;
  c.dynamics.start_time_s = 0.0;
  c.dynamics.end_time_s = 1.0e-3;
  c.dynamics.after_takeoff_s = 1.0;  // run to end_time
  // the static attitude (issue #5) on the same grid
  AttitudeSolver s;
  OperatingPoint op = operating_points(c)[0];
  AttitudeOptions ao;
  ao.compute_stiffness = false;
  ao.tolerance = 1e-9;
  s.setup(c, op, ao);
  const EquilibriumResult eq = s.solve(c.initial);
  ASSERT_TRUE(eq.converged) << eq.message;
  ASSERT_LT(eq.loads.contact.force_N, 1e-3 * c.suspension.preload_N) << "flies at full speed";
  TakeoffRunOptions o;
  o.release = true;
  o.release_attitude = eq.attitude;
  o.release_attitude.fly_height_m += 3e-9;
  o.release_attitude.pitch_rad += 15e-6;
  o.release_attitude.roll_rad += 3e-6;
  const TakeoffRunResult r = run_takeoff(c, o);
  ASSERT_TRUE(r.completed) << r.message;
  ASSERT_GT(r.history.size(), 10u);
  const HistoryRow& end = r.history.back();
  EXPECT_NEAR(end.time_s, 1.0e-3, 1e-9);
  const double h = eq.attitude.fly_height_m, p = eq.attitude.pitch_rad;
  EXPECT_NEAR(end.te_fly_height_m, h, 0.005 * h);
  EXPECT_NEAR(end.pitch_rad, p, 0.005 * p);
  EXPECT_NEAR(end.roll_rad, eq.attitude.roll_rad, 0.005 * p);
  // it did move: the start was 10 % off in pitch
  EXPECT_GT(std::fabs(r.history.front().pitch_rad - p), 0.05 * p);
}

bool same_rows(const std::vector<HistoryRow>& a, const std::vector<HistoryRow>& b, std::string& why) {
  if (a.size() != b.size()) {
    why = "row counts " + std::to_string(a.size()) + " and " + std::to_string(b.size());
    return false;
  }
  for (size_t k = 0; k < a.size(); ++k) {
    const double va[] = {a[k].time_s, a[k].te_fly_height_m, a[k].pitch_rad, a[k].roll_rad, a[k].contact_force_N,
                         a[k].air_force_N, a[k].dt_s};
    const double vb[] = {b[k].time_s, b[k].te_fly_height_m, b[k].pitch_rad, b[k].roll_rad, b[k].contact_force_N,
                         b[k].air_force_N, b[k].dt_s};
    if (std::memcmp(va, vb, sizeof va) != 0 || a[k].coupling_iterations != b[k].coupling_iterations) {
      why = "row " + std::to_string(k) + " differs";
      return false;
    }
  }
  return true;
}

/// The coarse nutcracker's first 40 us at fixed 0.5 us steps, fully dynamic, no checkpoints.
Case fixed_step_startup() {
  Case c = nutcracker(33);
  c.dynamics.mode = Dynamics::Mode::Dynamic;
  c.dynamics.start_time_s = 2e-6;
  c.dynamics.end_time_s = 40e-6;
  c.dynamics.adaptive = false;
  c.dynamics.dt_s = 0.5e-6;
  c.dynamics.checkpoint_every = 0;
  return c;
}

/// Reusing the multigrid's coarse levels across the Reynolds solves (the default,
/// TakeoffRunOptions::hierarchy_reuse) changes only how the linear steps converge, not what
/// they converge to: the start-up history agrees with a build per solve to 1e-9, a thousandth
/// of the take-off's Reynolds tolerance (1e-6; measured: ~1e-14).
void hierarchy_reuse_keeps_the_history() {
  Case c = fixed_step_startup();
  TakeoffRunOptions o;
  o.hierarchy_reuse = 1;
  const TakeoffRunResult ref = run_takeoff(c, o);
  o.hierarchy_reuse = 16;
  const TakeoffRunResult re = run_takeoff(c, o);
  ASSERT_TRUE(ref.completed) << ref.message;
  ASSERT_TRUE(re.completed) << re.message;
  ASSERT_EQ(ref.history.size(), re.history.size());
  ASSERT_GT(ref.history.size(), 50u);
  double dh = 0.0, dp = 0.0, dr = 0.0, df = 0.0;
  for (size_t k = 0; k < ref.history.size(); ++k) {
    const HistoryRow &a = ref.history[k], &b = re.history[k];
    dh = std::fmax(dh, std::fabs(a.te_fly_height_m - b.te_fly_height_m) / a.te_fly_height_m);
    dp = std::fmax(dp, std::fabs(a.pitch_rad - b.pitch_rad) / std::fabs(a.pitch_rad));
    dr = std::fmax(dr, std::fabs(a.roll_rad - b.roll_rad) / std::fabs(a.pitch_rad));
    df = std::fmax(df, std::fabs(a.air_force_N - b.air_force_N) / c.suspension.preload_N);
  }
  std::printf("hierarchy reuse: max relative differences fly height %.2e, pitch %.2e, roll %.2e, air force "
              "%.2e; dynamic phase %.3f s (a build per solve: %.3f s)\n",
              dh, dp, dr, df, re.dynamic_wall_time_s, ref.dynamic_wall_time_s);
  EXPECT_LE(dh, 1e-9);
  EXPECT_LE(dp, 1e-9);
  EXPECT_LE(dr, 1e-9);
  EXPECT_LE(df, 1e-9);
}

/// The time steps' Reynolds solves stop at dynamics.reynolds_tolerance (1e-6) with loose linear
/// solves (ReynoldsSolver::set_tolerance: the first linear step to max(sqrt(tol), tol / 2 d_last),
/// the quadratic stop asking rho d <= tol). Their history must agree with one solved to 1e-10
/// (where the same rule solves every linear step far more tightly) to 1e-7: fly height and
/// pitch relative, the air force relative to the preload. Measured: 4e-10, 2e-9, 7e-9. With the
/// first linear step at forcing_max (0.1) and no rho d check the differences are 4e-7, 2e-6
/// and 5e-6, and this test fails.
void loose_linear_solves_keep_the_history() {
  Case c = fixed_step_startup();
  c.dynamics.reynolds_tolerance = 1e-10;
  const TakeoffRunResult ref = run_takeoff(c);
  c.dynamics.reynolds_tolerance = 1e-6;
  const TakeoffRunResult re = run_takeoff(c);
  ASSERT_TRUE(ref.completed) << ref.message;
  ASSERT_TRUE(re.completed) << re.message;
  ASSERT_EQ(ref.history.size(), re.history.size());
  ASSERT_GT(ref.history.size(), 50u);
  double dh = 0.0, dp = 0.0, df = 0.0;
  for (size_t k = 0; k < ref.history.size(); ++k) {
    const HistoryRow &a = ref.history[k], &b = re.history[k];
    dh = std::fmax(dh, std::fabs(a.te_fly_height_m - b.te_fly_height_m) / a.te_fly_height_m);
    dp = std::fmax(dp, std::fabs(a.pitch_rad - b.pitch_rad) / std::fabs(a.pitch_rad));
    df = std::fmax(df, std::fabs(a.air_force_N - b.air_force_N) / c.suspension.preload_N);
  }
  std::printf("reynolds tolerance 1e-6 against 1e-10: max relative differences fly height %.2e, pitch "
              "%.2e, air force %.2e; %.2f against %.2f cycles per Newton iteration\n",
              dh, dp, df, double(re.linear_cycles) / re.reynolds_iterations,
              double(ref.linear_cycles) / ref.reynolds_iterations);
  EXPECT_LE(dh, 1e-7);
  EXPECT_LE(dp, 1e-7);
  EXPECT_LE(df, 1e-7);
  EXPECT_LT(re.linear_cycles, ref.linear_cycles);
}

void resume_equals_the_uninterrupted_run() {
  Case c = nutcracker(33);
  c.dynamics.mode = Dynamics::Mode::Dynamic;
  c.dynamics.start_time_s = 2e-6;
  c.dynamics.end_time_s = 40e-6;
  c.dynamics.checkpoint_every = 10;
  c.dynamics.snapshot_interval_s = 5e-6;
  const std::string d1 = temp_dir("full"), d2 = temp_dir("resumed");
  TakeoffRunOptions o;
  o.output_dir = d1;
  const TakeoffRunResult full = run_takeoff(c, o);
  ASSERT_TRUE(full.completed) << full.message;
  ASSERT_GT(full.steps, 40);
  // killed after 33 steps: the last checkpoint is at step 30
  o.output_dir = d2;
  o.stop_after_steps = 33;
  const TakeoffRunResult part = run_takeoff(c, o);
  ASSERT_FALSE(part.completed);
  ASSERT_EQ(part.steps, 33);
  o.stop_after_steps = 0;
  o.resume = true;
  const TakeoffRunResult res = run_takeoff(c, o);
  ASSERT_TRUE(res.completed) << res.message;
  EXPECT_TRUE(res.resumed);
  std::string why;
  EXPECT_TRUE(same_rows(full.history, res.history, why)) << why;
  EXPECT_EQ(full.steps, res.steps);
  EXPECT_EQ(full.rejected_steps, res.rejected_steps);
  EXPECT_EQ(full.max_te_fly_height_startup_m, res.max_te_fly_height_startup_m);
  // the snapshots are the same list (frames after the checkpoint written again)
  EXPECT_EQ(full.snapshots, res.snapshots);
  // a resume with other settings is refused
  c.dynamics.coupling_tolerance *= 2.0;
  EXPECT_THROW(run_takeoff(c, o), InputError);
  fs::remove_all(d1);
  fs::remove_all(d2);
}

double pitch_range(const TakeoffRunResult& r, double t0, double t1) {
  double lo = 1e300, hi = -1e300;
  for (const HistoryRow& h : r.history)
    if (h.time_s >= t0 && h.time_s <= t1) lo = std::min(lo, h.pitch_rad), hi = std::max(hi, h.pitch_rad);
  return hi - lo;
}

TakeoffRunResult hybrid(double friction) {
  Case c = nutcracker(41);
  c.contact.friction_coefficient = friction;
  c.dynamics.startup_duration_s = 0.3e-3;
  c.dynamics.snapshot_interval_s = 0.0;
  c.dynamics.checkpoint_every = 0;
  return run_takeoff(c, {});
}

void the_papers_sequence_and_the_friction_trend() {
  const TakeoffRunResult r = hybrid(0.2);
  ASSERT_TRUE(r.found) << r.message;
  const double t0 = Case().dynamics.start_time_s;
  // 1. the start-up oscillation: pitch swings by more than 0.2 urad in the first 0.1 ms
  const double swing = pitch_range(r, t0, t0 + 1e-4);
  EXPECT_GT(swing, 0.2e-6);
  // 2. friction pitches the slider down after the start: the TE fly height rises
  EXPECT_GT(r.max_te_fly_height_startup_m, r.at_rest.te_fly_height_m + 0.3e-9);
  EXPECT_GT(r.max_te_fly_height_startup_time_s, t0);
  // 3. a minimum before take-off, below the start-up maximum and below the at-rest value
  EXPECT_LT(r.min_te_fly_height_m, r.max_te_fly_height_startup_m);
  EXPECT_LT(r.min_te_fly_height_m, r.at_rest.te_fly_height_m);
  EXPECT_GT(r.min_te_fly_height_speed_m_s, 0.0);
  EXPECT_LT(r.min_te_fly_height_speed_m_s, r.take_off_velocity_m_s);
  // 4. take-off: the contact force of the last rows is below 1 % of the preload
  const double f0 = nutcracker(41).suspension.preload_N;
  EXPECT_LT(r.history.back().contact_force_N, 0.0101 * f0);
  EXPECT_GT(r.take_off_velocity_m_s, 0.2);
  EXPECT_LT(r.take_off_velocity_m_s, 3.0);
  // friction (paper section 3.6): the TOV barely moves, the start-up oscillation grows
  const TakeoffRunResult lo = hybrid(0.1), hi = hybrid(0.4);
  ASSERT_TRUE(lo.found && hi.found) << lo.message << " / " << hi.message;
  EXPECT_NEAR(hi.take_off_velocity_m_s, lo.take_off_velocity_m_s, 0.03 * lo.take_off_velocity_m_s);
  EXPECT_GT(pitch_range(hi, t0, t0 + 1e-4), 1.5 * pitch_range(lo, t0, t0 + 1e-4));
}

void hybrid_and_dynamic_agree() {
  // The quasi-static continuation is right for spin-ups slow against the ~2-4 ms squeeze creep
  // of the slider in contact (docs/takeoff.md, "What the two modes can disagree on"): at
  // 5000 rpm/s the TOV (~470 rpm at 33^2) comes after ~95 ms, 25+ time constants. The dynamic
  // run uses dissipative Newmark (gamma = 0.6) so that the lightly damped 220 kHz pitch mode,
  // which the long steps of the creep cannot resolve, is damped instead of ringing and limiting
  // the step: the test is about the two modes' TOV, not about that mode.
  Case c = nutcracker(33);
  c.disk.spinup.acceleration_rpm_per_s = 5000.0;
  c.dynamics.snapshot_interval_s = 0.0;
  c.dynamics.checkpoint_every = 0;
  c.dynamics.startup_duration_s = 0.3e-3;
  const TakeoffRunResult h = run_takeoff(c, {});
  c.dynamics.mode = Dynamics::Mode::Dynamic;
  c.dynamics.newmark_beta = 0.3025;
  c.dynamics.newmark_gamma = 0.6;
  c.dynamics.dt_max_s = 1e-4;
  c.dynamics.error_tolerance_m = 0.02e-9;
  const TakeoffRunResult d = run_takeoff(c, {});
  ASSERT_TRUE(h.found) << h.message;
  ASSERT_TRUE(d.found) << d.message;
  EXPECT_NEAR(d.take_off_velocity_m_s, h.take_off_velocity_m_s, 0.05 * h.take_off_velocity_m_s);
  EXPECT_EQ(h.mode, "hybrid");
  EXPECT_EQ(d.mode, "dynamic");
  EXPECT_GT(d.dynamic_end_time_s, d.take_off_time_s);
  // the lag has the sign of the creep: the dynamic slider lifts off later, not earlier
  EXPECT_GT(d.take_off_velocity_m_s, h.take_off_velocity_m_s);
}

void modal_suspension_equals_the_lumped_one() {
  // Three modes with unit participations, the slider's masses and the lumped vertical spring as
  // the bounce frequency are the lumped suspension: the two runs must agree to round-off.
  Case c = nutcracker(25);
  c.suspension.vertical_damping_N_s_per_m = 0.0;  // a zero-frequency mode cannot carry damping
  c.suspension.pitch_damping_Nm_s_per_rad = 0.0;
  c.suspension.roll_damping_Nm_s_per_rad = 0.0;
  c.dynamics.mode = Dynamics::Mode::Dynamic;
  c.dynamics.start_time_s = 1e-6;
  c.dynamics.end_time_s = 20e-6;
  c.dynamics.snapshot_interval_s = 0.0;
  c.dynamics.checkpoint_every = 0;
  const TakeoffRunResult lumped = run_takeoff(c, {});
  const SliderInertia in = slider_inertia(c.slider);
  const double fz = std::sqrt(c.suspension.vertical_stiffness_N_per_m / in.mass_kg) / (2.0 * M_PI);
  const fs::path dir = temp_dir("modal");
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "modes.toml");
    f.precision(17);
    f << "[[mode]]\nmodal_mass_kg = " << in.mass_kg << "\nfrequency_Hz = " << fz
      << "\nparticipation = [1.0, 0.0, 0.0]\n[[mode]]\nmodal_mass_kg = " << in.pitch_kg_m2
      << "\nfrequency_Hz = 0.0\nparticipation = [0.0, 1.0, 0.0]\n[[mode]]\nmodal_mass_kg = "
      << in.roll_kg_m2 << "\nfrequency_Hz = 0.0\nparticipation = [0.0, 0.0, 1.0]\n";
  }
  c.suspension.modal_file = (dir / "modes.toml").string();
  const TakeoffRunResult modal = run_takeoff(c, {});
  ASSERT_TRUE(lumped.completed && modal.completed) << lumped.message << modal.message;
  ASSERT_EQ(lumped.history.size(), modal.history.size());
  ASSERT_GT(lumped.history.size(), 20u);
  double worst = 0.0;
  for (size_t k = 0; k < lumped.history.size(); ++k) {
    worst = std::max(worst, std::fabs(lumped.history[k].te_fly_height_m - modal.history[k].te_fly_height_m));
    worst = std::max(worst, std::fabs(lumped.history[k].pitch_rad - modal.history[k].pitch_rad) * 2e-3);
  }
  EXPECT_LT(worst, 1e-15);  // m (2 pi f)^2 = k to round-off
  // and the start-up moved the slider (the comparison is not between two resting sliders)
  double moved = 0.0;
  for (const HistoryRow& h : lumped.history)
    moved = std::max(moved, std::fabs(h.pitch_rad - lumped.history.front().pitch_rad));
  EXPECT_GT(moved, 0.3e-6);
  fs::remove_all(dir);
}

TEST(Takeoff, ReleasedSliderSettlesToTheStaticAttitude) { released_slider_settles_to_the_static_attitude(); }
TEST(Takeoff, ResumeEqualsTheUninterruptedRun) { resume_equals_the_uninterrupted_run(); }
TEST(Takeoff, LooseLinearSolvesKeepTheHistory) { loose_linear_solves_keep_the_history(); }
TEST(Takeoff, HierarchyReuseKeepsTheHistory) { hierarchy_reuse_keeps_the_history(); }
TEST(Takeoff, ThePapersSequenceAndTheFrictionTrend) { the_papers_sequence_and_the_friction_trend(); }
TEST(Takeoff, HybridAndDynamicAgree) { hybrid_and_dynamic_agree(); }
TEST(Takeoff, ModalSuspensionEqualsTheLumpedOne) { modal_suspension_equals_the_lumped_one(); }

}  // namespace
}  // namespace liftoff
