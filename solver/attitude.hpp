#pragma once
// Steady flying attitude with contact: the nominal fly height h_te, pitch and roll (CML's
// reference plane, docs/conventions.md) at which air bearing + asperity contact (+ contact
// friction) balance the suspension, at one operating point (radius, skew, rpm).
//
// Residuals (docs/validation.md, "equilibrium"):
//   r_F = (F_air + F_contact - preload) / preload
//   r_p = (M_p,air + M_p,contact + M_p,friction + T_p) / (preload L)
//   r_r = (M_r,air + M_r,contact + M_r,friction + T_r) / (preload L)
// Moments are taken about the load point (suspension.load_x_m/load_y_m, as CML Air does) with the
// sign of the paper's eq. (3) (> 0 raises pitch / roll: solver/reynolds.hpp AirForces). T_p, T_r
// are the suspension torques: the applied static torques (CML xfs, yfs), or (PSA - pitch) k_pitch,
// (RSA - roll) k_roll with use_stiffness; a positive torque raises pitch / roll. Friction acts at
// the load point's height (the slider thickness zl, CML's arm) plus the local separation.
// Convergence: CML's measure |r_F| + |r_p| + |r_r| <= tolerance.
//
// Method: Newton in scaled unknowns (nm, urad, urad) with a forward-difference Jacobian (each
// perturbed pressure the linearised response from the current one: one Newton step of Reynolds,
// ReynoldsSolver::linearized_steady), a backtracking line search on the residual 2-norm, and a
// step limit that keeps the minimum spacing above a floor. The stiffness matrix at the converged
// attitude: central differences of linearised responses (one-sided full solves in hard contact
// or next to the floor).
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "solver/bearing.hpp"
#include "solver/case.hpp"
#include "solver/contact.hpp"
#include "solver/geometry.hpp"
#include "solver/grid.hpp"
#include "solver/reynolds.hpp"

namespace liftoff {

struct AttitudeOptions {
  /// Convergence on CML's error measure; <= 0: the case's numerics.equilibrium_tolerance.
  double tolerance = 0.0;
  int max_iterations = 60;
  /// Forward-difference steps of the Jacobian (scaled unknowns: nm, urad, urad).
  double fd_height_nm = 0.02, fd_pitch_urad = 0.2, fd_roll_urad = 0.2;
  /// The step limit keeps the least spacing (grid faces and nodes) at or above this (m).
  double spacing_floor_m = 0.2e-9;
  int max_backtracks = 8;
  /// Largest change of the fly height per Newton step, as a fraction of the current value
  /// (and at least max_step_height_nm), and of pitch/roll (urad).
  double max_step_fraction = 0.6, max_step_height_nm = 2.0, max_step_angle_urad = 200.0;
  bool compute_stiffness = true;
  /// ReynoldsOptions::hierarchy_reuse of the Reynolds solver (0: a multigrid build per linear
  /// solve). The take-off run sets it; refresh_hierarchy() starts a new build.
  int hierarchy_reuse = 0;
  /// Convergence log lines (one per Newton iteration) go here when set.
  std::function<void(const std::string&)> log;
};

/// Loads at one attitude (SI; moments about the load point, paper's eq. (3) sign).
struct AttitudeLoads {
  AirForces air;
  ContactForces contact;
  double pitch_torque_Nm = 0.0, roll_torque_Nm = 0.0;  ///< suspension torques applied
  /// Air shear on the ABS (Poiseuille -(h/2) grad p plus Couette mu U / (h + 2 a lambda_a),
  /// CML Air's shear formulas) and its moments about the load point, which sits the slider
  /// thickness zl above the ABS (CML: zl is the arm of the friction and shear moments). Same sign
  /// conventions as the air moments: a drag toward the trailing edge lowers the pitch.
  double shear_force_x_N = 0.0, shear_force_y_N = 0.0;
  double shear_pitch_moment_Nm = 0.0, shear_roll_moment_Nm = 0.0;
  std::array<double, 3> residual{0, 0, 0};             ///< r_F, r_p, r_r (see above)
  double error() const;  ///< |r_F| + |r_p| + |r_r|, CML's measure
  /// Air + contact force, and the pitch and roll moments of air, shear, contact and friction
  /// about the load point (the suspension torques left out).
  double force_N() const { return air.force_N + contact.force_N; }
  double pitch_moment_Nm() const {
    return air.pitch_moment_Nm + shear_pitch_moment_Nm + contact.pitch_moment_Nm +
           contact.friction_pitch_moment_Nm;
  }
  double roll_moment_Nm() const {
    return air.roll_moment_Nm + shear_roll_moment_Nm + contact.roll_moment_Nm +
           contact.friction_roll_moment_Nm;
  }
};

struct EquilibriumResult {
  OperatingPoint op;
  bool converged = false;
  std::string message;  ///< why it stopped (empty when converged)
  Attitude attitude;    ///< h_te (m), pitch (rad), roll (rad)
  AttitudeLoads loads;
  double error = 0.0;   ///< CML's error measure at the end
  /// CML's minimum spacing: least s_plane + recess over the grid nodes (edge nodes nudged
  /// 1e-8 L inward), the points of interest and the rails' bounding-box centres.
  double min_spacing_m = 0.0, min_spacing_x_m = 0.0, min_spacing_y_m = 0.0;
  std::vector<double> poi_spacing_m;  ///< exact s_plane + recess at each point of interest
  /// Air-bearing (+ contact) stiffness K = -d(F, M_p, M_r)/d(h_te, pitch, roll) at the solution,
  /// rows N, N m, N m; columns per m, per rad, per rad. Zero when not computed.
  std::array<std::array<double, 3>, 3> stiffness{};
  bool stiffness_computed = false;
  /// The same in CML Air's convention and units (stiffness_cml_convention).
  std::array<std::array<double, 3>, 3> stiffness_cml{};
  int iterations = 0;       ///< Newton iterations
  int reynolds_solves = 0;  ///< full Reynolds solves, stiffness included
  int linearized_solves = 0;  ///< linearised responses (one Newton step) for Newton's Jacobians
  int grid_adaptations = 0; ///< pressure adaptations of the grid for this point (solver/adapt.hpp)
  double wall_time_s = 0.0;
  std::vector<std::string> log;
};

/// CML's units for the stiffness: rows g, uN m, uN m; columns per nm, per urad, per urad.
std::array<std::array<double, 3>, 3> stiffness_cml_units(
    const std::array<std::array<double, 3>, 3>& k_si);

/// The stiffness as CML Air prints it (docs/validation.md, "stiffness conventions"): angles
/// perturbed about the load point (x_g, y_g) at a fixed spacing there,
///   K'(:,1) = K(:,1), K'(:,2) = K(:,2) - (L - x_g) K(:,1), K'(:,3) = K(:,3) + (y_g - W/2) K(:,1),
/// then the moment rows and the angle columns with the opposite sign (D K' D, D = diag(1,-1,-1)),
/// in CML's units (stiffness_cml_units).
std::array<std::array<double, 3>, 3> stiffness_cml_convention(
    const std::array<std::array<double, 3>, 3>& k_si, double length_m, double width_m,
    double load_x_m, double load_y_m);

class AttitudeSolver {
 public:
  AttitudeSolver();
  ~AttitudeSolver();
  AttitudeSolver(const AttitudeSolver&) = delete;
  AttitudeSolver& operator=(const AttitudeSolver&) = delete;

  /// Builds the case's grid (make_grid), the clearance, the Reynolds solver for op, the contact
  /// table and every work array. Throws InputError for bad input.
  void setup(const Case& c, const OperatingPoint& op, AttitudeOptions opt = {});
  /// The same on a given grid (grid-convergence studies).
  void setup(const Case& c, const Grid& grid, const OperatingPoint& op, AttitudeOptions opt = {});
  /// New disk speed / radius / skew on the same grid; keeps the pressure as the warm start.
  void set_operating_point(const OperatingPoint& op);
  /// Replaces the Reynolds solver's linear solver (e.g. the multigrid).
  void set_linear_solver(LinearSolverFn fn);

  /// Reynolds solve (warm start from the current pressure) and loads at attitude a.
  AttitudeLoads evaluate(const Attitude& a);

  // --- the take-off run (solver/takeoff.hpp) ---
  /// New disk speed without a new set-up (no allocation after the first call): the bearing
  /// numbers are rescaled (solver/reynolds.hpp set_speed_scale). Radius and skew stay.
  void set_disk_rpm(double rpm);
  /// One implicit time step of the Reynolds equation (squeeze term from hist) at attitude a,
  /// warm-started from the current pressure, and the loads. Unlike evaluate(), the pressure is
  /// solved at zero disk speed too (pure squeeze film); Coulomb friction acts when rpm > 0.
  /// Throws liftoff::Error when the Reynolds solve fails.
  AttitudeLoads evaluate_transient(const Attitude& a, const TransientHistory& hist);
  /// Nonlinear tolerance of the Reynolds solves from now on (default: numerics.reynolds_tolerance).
  /// quadratic_stop: see ReynoldsSolver::set_tolerance.
  void set_reynolds_tolerance(double tolerance, bool quadratic_stop = false);
  /// The next linear solve rebuilds the multigrid's coarse levels (AttitudeOptions::hierarchy_reuse).
  void refresh_hierarchy();
  /// Sets the current pressure (the warm start of the next solve); P is (nx, ny), p / p_a.
  void set_pressure(ConstView2D P);
  /// Sets the current pressure to the linear extrapolation from levels n - 1 and n,
  /// max(P_n + w (P_n - P_nm1), P_n / 2) (kernels/reynolds_stencil.hpp, ReynoldsExtrapolate),
  /// without a work field.
  void set_pressure_extrapolated(ConstView2D P_n, ConstView2D P_nm1, double w);
  /// Newton iteration limit of the next solves (AttitudeOptions::max_iterations).
  void set_max_iterations(int n);
  int max_iterations() const;
  /// Sets the pressure that the next solve() starts from (P is (nx, ny), p / p_a).
  void set_warm_start(ConstView2D P);
  /// Reynolds solves and their nonlinear iterations so far (all evaluations).
  long reynolds_solve_count() const;
  long reynolds_iteration_count() const;
  /// Multigrid cycles of those iterations' linear solves (a direct solve counts 1).
  long linear_cycle_count() const;
  /// Newton search from `initial`. Never throws for a slider that cannot fly or a search that
  /// does not converge: the result then has converged = false and a message saying why.
  EquilibriumResult solve(const Attitude& initial);

  /// Least spacing over nodes, POIs and rail-box centres (CML's rule) and where, for attitude a.
  void min_spacing(const Attitude& a, double& s_m, double& x_m, double& y_m) const;
  /// Exact spacing s_plane + recess at (x, y) for attitude a.
  double spacing_at(const Attitude& a, double x_m, double y_m) const;

  const Grid& grid() const;
  const Clearance& clearance() const;
  const Case& the_case() const;
  const OperatingPoint& operating_point() const;
  /// Fields of the last evaluate(): pressure P = p / p_a (nx, ny), spacing h_cv (m), contact
  /// pressure (Pa).
  ConstView2D pressure() const;
  ConstView2D spacing_cv() const;
  ConstView2D contact_pressure() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Convenience: the case's operating points (each rpm at each radius/skew pair, CML's order).
std::vector<OperatingPoint> operating_points(const Case& c);

}  // namespace liftoff
