#pragma once
// The take-off run (docs/takeoff.md): the slider parked on the disk's asperities, the disk
// starting to turn, Coulomb friction kicking the slider, the air bearing building, take-off.
//
// Dynamics: the structure of solver/suspension.hpp (lumped or modal) integrated by Newmark-beta
// (solver/newmark.hpp) with the bearing loads Q(q) of a transient Reynolds step (BDF2 squeeze
// term; implicit Euler on the first step and after a rejected one), the CEB contact and Coulomb
// friction at the new level. Each step is a nonlinear system in the new displacement, solved by
// a quasi-Newton iteration on the step residual
//   R(eta) = M a(eta) + C v(eta) + K eta - f0 - G^T Q(q0 + G eta)
// with the Jacobian M/(beta dt^2) + C gamma/(beta dt) + K + G^T K_b G, K_b = -dQ/dq the bearing's
// step stiffness (squeeze included) from finite differences, kept across steps and refreshed
// when the step size changes or the iteration slows, with Broyden updates in between. Converged
// when the displacement change is below dynamics.coupling_tolerance (the paper's criterion); a
// plain fixed-point iteration (the paper's) diverges once the contact stiffness gives
// beta (omega dt)^2 > 1, i.e. for every step above ~0.5 us at rest on 3 nm asperities.
//
// Time step: fixed, or adaptive from the Newmark local error estimate (dt^2 (beta - 1/6) da)
// within [dt_min, dt_max]; a rejected or non-converged step is retried smaller; below dt_min the
// run stops with a diagnosis (what was written so far is kept).
//
// Modes: hybrid (default) integrates the start-up for dynamics.startup_duration_s (then until
// the start-up transient has decayed) and continues quasi-statically (solver/takeoff_qs.hpp)
// from the reached speed and attitude to take-off; dynamic integrates to take-off.
//
// Outputs in the run directory (when TakeoffRunOptions::output_dir is set): the history CSV,
// field snapshots for the renderer (docs/snapshot-format.md), checkpoints for --resume; the JSON
// summary and plots are written by the caller (apps/cmd_takeoff.cpp) from the result.
#include <functional>
#include <string>
#include <vector>

#include "solver/attitude.hpp"
#include "solver/case.hpp"
#include "solver/takeoff_qs.hpp"

namespace liftoff {

/// One row of the time history (SI; docs/takeoff.md lists the CSV columns).
struct HistoryRow {
  double time_s = 0.0, disk_rpm = 0.0, disk_speed_m_s = 0.0;
  double te_fly_height_m = 0.0;   ///< nominal fly height: reference plane at the TE centre
  double rw_fly_height_m = 0.0;   ///< spacing at the read/write element (poi[0])
  double min_fly_height_m = 0.0;  ///< least spacing (CML's rule)
  double pitch_rad = 0.0, roll_rad = 0.0;
  double air_force_N = 0.0, contact_force_N = 0.0, friction_force_N = 0.0;
  double contact_area_m2 = 0.0;
  double dt_s = 0.0;              ///< step that reached this row (0: quasi-static rows)
  int coupling_iterations = 0;    ///< Reynolds evaluations of the step (quasi-static: 0)
  int phase = 0;                  ///< 0 rest / dynamic, 1 quasi-static continuation
};

/// The CSV header and a row, with round-trip precision.
std::string history_csv_header();
std::string history_csv_row(const HistoryRow& r);

struct TakeoffRunOptions {
  std::string output_dir;        ///< empty: nothing written (tests)
  bool resume = false;           ///< continue from output_dir/checkpoint.bin
  bool write_snapshots = true;
  /// Progress callback (fraction in [0, 1] or negative when unknown, a one-line status).
  std::function<void(double, const std::string&)> progress;
  /// Stop after this many accepted steps as if killed (tests of --resume); 0: no limit.
  long stop_after_steps = 0;
  /// Take-off criterion: contact force / preload.
  double criterion = 0.01;
  /// Start from this attitude, released with the steady pressure of the disk speed at t = 0,
  /// instead of the rest equilibrium (tests: a disturbed slider at full speed settles).
  bool release = false;
  Attitude release_attitude;
  /// Linear solves served by one build of the multigrid's coarse levels in the Reynolds solves
  /// (ReynoldsOptions::hierarchy_reuse; 1: a build per solve). Every checkpoint step starts a
  /// new build, so --resume repeats the uninterrupted run bit for bit.
  int hierarchy_reuse = 16;
};

struct TakeoffRunResult {
  bool found = false;             ///< a take-off was found
  bool completed = false;         ///< false when stopped by stop_after_steps or a failure
  std::string message;            ///< why not found / why stopped
  std::string mode;               ///< "hybrid" or "dynamic"
  double take_off_velocity_m_s = 0.0, take_off_rpm = 0.0, take_off_time_s = 0.0;
  double take_off_fly_height_m = 0.0;  ///< spacing at poi[0] at take-off (min spacing without POIs)
  double max_te_fly_height_startup_m = 0.0, max_te_fly_height_startup_time_s = 0.0;
  double min_te_fly_height_m = 0.0, min_te_fly_height_speed_m_s = 0.0, min_te_fly_height_time_s = 0.0;
  HistoryRow at_rest;              ///< the static contact equilibrium at zero speed
  double dynamic_end_time_s = 0.0; ///< end of the dynamic phase
  long steps = 0, rejected_steps = 0, reynolds_solves = 0, jacobian_updates = 0;
  long reynolds_iterations = 0;  ///< nonlinear iterations of the dynamic phase's Reynolds solves
  long linear_cycles = 0;        ///< multigrid cycles of those iterations' linear solves
  double mean_coupling_iterations = 0.0;
  double wall_time_s = 0.0, dynamic_wall_time_s = 0.0;
  int snapshots = 0;
  bool resumed = false;
  std::vector<HistoryRow> history;
};

/// Runs the take-off of case c (its first radius/skew; the disk speed from disk.spinup; the
/// settings in c.dynamics). Throws InputError for bad input; a run that cannot continue returns
/// completed = false with the diagnosis in message (outputs written so far are kept).
TakeoffRunResult run_takeoff(const Case& c, const TakeoffRunOptions& opt = {});

/// Disk rpm at time t of the spin-up profile (t measured from the disk's start).
double spinup_rpm(const SpinUp& s, double t_s);
/// First time at which the profile reaches rpm (linear search + bisection); infinity if never.
double spinup_time_for_rpm(const SpinUp& s, double rpm);

}  // namespace liftoff
