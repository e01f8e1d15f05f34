#pragma once
// Quasi-static take-off velocity (TOV): from rest (zero disk speed: contact alone carries the
// preload) the disk speed is raised in steps and the steady attitude with contact solved at each
// (continuation from the previous speed); the TOV is the speed at which the contact force falls to
// `criterion` x preload (1 % by default, the paper's criterion), located in the first bracketing
// step by a safeguarded secant (Illinois) on ln(F_c / preload) to `speed_tolerance` (relative).
// The take-off fly height is the spacing at the first point of interest (the read/write element)
// at that speed; without points of interest, the minimum spacing.
// A steady solve that fails is retried before the search gives up: while stepping, by halving the
// step (three times at most); while locating, from the flying end of the bracket and then from
// the attitude interpolated between its ends (near take-off the attitude can turn fast with the
// speed). A replaced attempt leaves no row in the sweep.
#include <functional>
#include <string>
#include <vector>

#include "solver/attitude.hpp"
#include "solver/case.hpp"

namespace liftoff {

struct TakeoffPoint;

struct TakeoffOptions {
  double criterion = 0.01;         ///< contact force / preload at take-off
  double speed_tolerance = 1e-3;   ///< relative width of the final bracket
  int steps = 12;                  ///< speed steps from 0 to the largest speed
  /// Largest disk speed of the sweep (m/s); <= 0: the case's largest rpm at its first radius.
  /// If the slider has not taken off there, the sweep goes on up to 4x that speed.
  double max_speed_m_s = 0.0;
  AttitudeOptions attitude;        ///< for every steady solve (stiffness off by default here)
  /// Speed step (m/s); > 0 replaces max_speed / steps (the hybrid take-off run uses a fine step
  /// to resolve the minimum fly height before take-off).
  double speed_step_m_s = 0.0;
  /// Continuation from a given state (the end of a dynamic start-up) instead of from rest:
  /// when start_speed_m_s > 0 the sweep starts there from start_attitude.
  double start_speed_m_s = 0.0;
  Attitude start_attitude;
  /// Called after every steady solve with the solver (its fields are the solution's) and the point.
  std::function<void(const AttitudeSolver&, const TakeoffPoint&)> on_solve;
};

struct TakeoffPoint {
  double speed_m_s = 0.0, rpm = 0.0;
  EquilibriumResult eq;
};

struct TakeoffResult {
  bool found = false;
  std::string message;               ///< why not found
  double take_off_velocity_m_s = 0.0;
  double take_off_rpm = 0.0;
  double take_off_fly_height_m = 0.0;  ///< spacing at poi[0] (or the minimum spacing)
  EquilibriumResult at_take_off;     ///< the steady attitude at the TOV
  std::vector<TakeoffPoint> sweep;   ///< every solve, in the order done (sorted by speed at exit)
  int reynolds_solves = 0;
  double wall_time_s = 0.0;
};

/// Runs the quasi-static sweep at the case's first radius and skew. The speed is the disk speed
/// at the slider centre, U = 2 pi r rpm / 60. Never throws for a slider that does not take off:
/// found = false with a message. Throws InputError for bad input.
TakeoffResult quasi_static_takeoff(const Case& c, const TakeoffOptions& opt = {});

/// The rpm giving centre speed U at radius r.
double rpm_for_speed(double speed_m_s, double radius_m);

}  // namespace liftoff
