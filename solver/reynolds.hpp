#pragma once
// Steady and transient solution of the nondimensional generalized Reynolds equation
// (docs/reynolds.md): Patankar control volumes (kernels/reynolds_stencil.hpp), Newton (default)
// or Picard iteration with positivity-preserving damped steps and a residual line search,
// each linearised system solved by a pluggable linear solver (default: Eigen SparseLU; the
// multigrid plugs in through set_linear_solver).
//
// setup() allocates every View; solve_*() allocate nothing (except inside the direct solver's
// factorisation, see solver/direct_solver.hpp).
#include <functional>
#include <string>
#include <vector>

#include "kernels/reynolds_stencil.hpp"
#include "solver/bearing.hpp"
#include "solver/case.hpp"
#include "solver/direct_solver.hpp"
#include "solver/flow_factor.hpp"
#include "solver/grid.hpp"
#include "solver/multigrid.hpp"
#include "solver/stencil.hpp"

namespace liftoff {

enum class NonlinearMethod { Newton, Picard };
enum class TimeScheme { ImplicitEuler, BDF2 };
/// Boundary condition on the y = 0 and y = W edges: ambient pressure (the physical slider), or
/// zero flux (dP/dY = 0: with y-uniform data this is the infinitely wide slider, a genuine 1-D
/// mode of the same 2-D discretisation).
enum class YBoundary { Ambient, ZeroFlux };
/// Linear solver for each Newton/Picard step.
enum class LinearSolverKind {
  Multigrid,  ///< solver/multigrid.hpp (default). If it fails on a step (diverges, does not
              ///< converge in max_cycles), SparseLU solves that step and the rest of the solve.
  Direct      ///< Eigen SparseLU (solver/direct_solver.hpp)
};

struct ReynoldsOptions {
  DiffScheme scheme = DiffScheme::PowerLaw;
  NonlinearMethod method = NonlinearMethod::Newton;
  YBoundary y_boundary = YBoundary::Ambient;
  /// Converged when a full (undamped) step changes P by at most tolerance * max(P).
  double tolerance = 1e-10;
  int max_iterations = 200;
  /// Positivity: a step may lower any pressure by at most this fraction of its value.
  double max_pressure_drop = 0.5;
  int max_backtracks = 12;
  /// Divergence: residual above this multiple of the initial residual.
  double divergence_factor = 1e12;
  bool throw_on_nonconvergence = true;
  LinearSolverKind linear_solver = LinearSolverKind::Multigrid;
  /// Multigrid settings; tolerance is the relative residual reduction of each linear step
  /// (inexact Newton: 1e-6 keeps the outer convergence at least linear with factor 1e-6).
  MultigridOptions multigrid = default_multigrid();
  /// Inexact Newton (Eisenstat & Walker 1996, choice 2): the first linear step of a solve is
  /// solved to multigrid.tolerance; step k > 1 to eta_k = 0.9 (R_k / R_{k-1})^2, kept within
  /// [multigrid.tolerance, forcing_max]. While Newton is far from the solution (slow residual
  /// decrease) the linear solves stop early; near it they tighten, so the quadratic
  /// convergence and the final tolerance are unchanged. forcing_max <= multigrid.tolerance:
  /// every step to multigrid.tolerance.
  double forcing_max = 0.1;
  /// Relative residual reduction of the linear solve of linearized_steady (the linearised
  /// responses behind finite-difference Jacobians and stiffnesses). Their own error is second
  /// order in the attitude step, about (0.25 nm / h)^2 ~ 1e-3 relative at a few nm, so 1e-4
  /// adds a tenth of that; the converged attitude does not depend on it (only the Newton
  /// path). Values below multigrid.tolerance are raised to it.
  double linearized_tolerance = 1e-4;
  /// Coarse-level reuse across linear solves (multigrid with krylov): one build of the
  /// multigrid's transfer weights and coarse operators serves up to this many linear solves
  /// (steps of this and later solve calls); 0 or 1 builds at every linear solve (the default).
  /// A reusing solve that needs more than twice the cycles of the last building solve, or
  /// fails, ends the reuse (a failed one is redone with a fresh build). The answer meets the same
  /// tolerance either way; the rounding depends on the history since the last build
  /// (refresh_hierarchy starts a new one: the take-off run calls it at every checkpoint step).
  int hierarchy_reuse = 0;
  static MultigridOptions default_multigrid() {
    MultigridOptions m;
    m.tolerance = 1e-6;
    m.max_cycles = 60;
    m.krylov = true;  // BiCGStab + multigrid: <= 0.1 per cycle on the pico Newton systems
    return m;
  }
};

struct SolveStats {
  int iterations = 0;        ///< nonlinear iterations (linear solves)
  int linear_cycles = 0;     ///< total multigrid cycles (direct: 1 per solve)
  int backtracks = 0;        ///< line-search halvings in all
  int direct_fallbacks = 0;  ///< steps done by SparseLU after the multigrid failed on one
  std::vector<double> linear_factors;  ///< multigrid convergence factor of each step
  /// 2-norm of the nondimensional residual (flux units) per iterate; deterministic (row sums
  /// added in a fixed order), so the same for any number of threads.
  std::vector<double> residual_history;
  std::vector<double> update_history;    ///< max |dP| / max P of each accepted step
  double final_residual = 0.0;
  double seconds = 0.0;
  double linear_seconds = 0.0;
  bool converged = false;
};

/// Previous time levels for solve_transient (spacings in metres on the CVs).
struct TransientHistory {
  TimeScheme scheme = TimeScheme::ImplicitEuler;
  double dt_s = 0.0;
  ConstView2D P_old, h_old_cv;    ///< level n
  double dt_old_s = 0.0;          ///< BDF2 only: t_n - t_{n-1}
  ConstView2D P_old2, h_old2_cv;  ///< BDF2 only: level n-1
};

using LinearSolverFn = std::function<LinearSolveReport(const Stencil5&, View2D)>;

class ReynoldsSolver {
 public:
  /// From the case: air (viscosity, ambient pressure, mean free path, slip model), the
  /// normalisation height case.reference_height_m, numerics.scheme, the operating point.
  void setup(const Grid& grid, const Case& c, const OperatingPoint& op, ReynoldsOptions opt = {});
  /// Low-level setup with explicit flow factor and bearing numbers (tests, 1-D verification).
  void setup(const Grid& grid, FlowFactor ff, BearingNumbers bn, double reference_height_m,
             ReynoldsOptions opt = {});

  /// The next linear solve rebuilds the multigrid's coarse levels (ReynoldsOptions::hierarchy_reuse),
  /// and the next quadratic-stop solve forgets the last first-step size (set_tolerance): what a
  /// solve does then depends on nothing before this call.
  void refresh_hierarchy() {
    solves_since_build_ = -1;
    last_first_step_ = 0.0;
  }

  /// Replaces the built-in linear solvers (options().linear_solver) by any function. It must
  /// solve the Stencil5 for the delta (x = 0 on entry) and return what it did.
  void set_linear_solver(LinearSolverFn fn) { linear_ = std::move(fn); }

  /// The next solve's spacing fields are known to be positive and finite (the caller counted
  /// them as it computed them: compute_spacing_checked), so its input check covers P only.
  /// For that one solve (or residual_norm) only.
  void assume_spacing_checked() { spacing_checked_ = true; }

  /// Steady solve. Spacings in metres: h_cv (nx, ny), h_xface (nx+1, ny), h_yface (nx, ny+1).
  /// P (nx, ny) is the initial guess on entry (P = 1 everywhere is fine) and the solution on
  /// exit. Throws liftoff::Error naming node, position and iteration on a non-positive or
  /// non-finite pressure or spacing, on divergence, or (by default) on non-convergence.
  SolveStats solve_steady(ConstView2D h_cv, ConstView2D h_xface, ConstView2D h_yface, View2D P);
  /// One Newton step of the steady equation from P, which must solve it at a nearby spacing:
  /// the linearised response of the pressure to the spacing change (its error is second order
  /// in the change), for finite-difference Jacobians of the loads. No line search; the
  /// positivity limit applies. Stats: one iteration, converged = true.
  SolveStats linearized_steady(ConstView2D h_cv, ConstView2D h_xface, ConstView2D h_yface, View2D P);
  /// One implicit time step (Euler or BDF2) of sigma dT(PH) with the new spacings.
  SolveStats solve_transient(ConstView2D h_cv, ConstView2D h_xface, ConstView2D h_yface,
                             const TransientHistory& hist, View2D P);

  /// CML Air's face rule (kernels/reynolds_stencil.hpp, reynolds_face_flux): each face's
  /// coefficient is a two-point rule for Q̂ P H^3 at the face's shallowest and deepest spacing,
  /// h_f + lo and h_f + hi (m, lo <= 0 <= hi; Clearance::xface_lo_m etc.), with weights
  /// hi / (hi - lo) and -lo / (hi - lo) that reproduce the mean spacing h_f, instead of taking
  /// Q̂ P H^3 at h_f. Shapes (nx+1, ny) and (nx, ny+1). Until the next setup(), which returns
  /// to the mean-spacing rule. No allocation.
  void set_face_extremes(ConstView2D lo_x, ConstView2D hi_x, ConstView2D lo_y, ConstView2D hi_y);
  bool face_extremes() const { return flux_.extremes; }

  /// Multiplies the bearing numbers given at setup by `scale` (they are linear in the disk
  /// speed: scale = rpm / rpm at setup). No allocation: the take-off run changes the disk speed
  /// every time step. The squeeze factor sigma_t does not depend on the speed.
  void set_speed_scale(double scale);
  /// Changes the nonlinear convergence tolerance (options().tolerance) without a new set-up.
  /// quadratic_stop (Newton only): also converged after a full step of relative size d <=
  /// sqrt(tolerance), since Newton's next update would be about its square (the take-off's
  /// time steps, well warm-started, then need one Newton iteration instead of two). Such a
  /// step's linear solve need not be tight either: its error is about rho d, rho the relative
  /// residual it reached, so the stop also asks rho d <= tolerance, and the first linear step of
  /// a solve is solved to eta = max(sqrt(tolerance), tolerance / (2 d_last)) (within
  /// [multigrid.tolerance, forcing_max]), d_last the first step of the previous solve: the
  /// looser the smaller the steps have been. refresh_hierarchy() forgets d_last.
  void set_tolerance(double tolerance, bool quadratic_stop = false);
  double speed_scale() const { return speed_scale_; }

  /// Nondimensional residual R(P) at P (2-norm over all nodes, as residual_history), steady.
  double residual_norm(ConstView2D h_cv, ConstView2D h_xface, ConstView2D h_yface, ConstView2D P);

  /// The last linearised system (delta form) handed to the linear solver.
  const Stencil5& last_system() const { return A_; }
  const ReynoldsOptions& options() const { return opt_; }
  const Grid& grid() const { return grid_; }
  const FlowFactor& flow_factor() const { return ff_; }
  const BearingNumbers& bearing_numbers() const { return bn_; }
  double reference_height_m() const { return hm_; }

 private:
  /// The face-flux and node kernels of one assembly (or residual), every field set but P and
  /// the assemble flags, which run_assembly sets.
  struct Assembly {
    ReynoldsFaceFluxes faces;
    ReynoldsAssemble cells;
  };
  Assembly make_assembly(ConstView2D h_cv, ConstView2D h_xface, ConstView2D h_yface,
                         double sq0) const;
  /// Face fluxes, then the residual R_ (and, with assemble, the system A_) at P.
  void run_assembly(Assembly a, ConstView2D P, bool assemble) const;
  SolveStats solve_impl(ConstView2D h_cv, ConstView2D h_xface, ConstView2D h_yface, double sq0,
                        bool single_step,
                        View2D P);
  /// Throws with the first bad entry when a spacing (or P, unless empty) is not positive and
  /// finite; after assume_spacing_checked() the next call checks P alone.
  void check_inputs(ConstView2D h_cv, ConstView2D h_xface, ConstView2D h_yface, ConstView2D P);
  bool spacing_checked_ = false;  ///< assume_spacing_checked(), for the next solve only
  [[noreturn]] void fail_at_bad_node(ConstView2D P, int iteration, const std::string& what) const;

  Grid grid_;
  ReynoldsOptions opt_;
  FlowFactor ff_;
  BearingNumbers bn_;
  double hm_ = 1.0;
  double speed_scale_ = 1.0, lambda_centre_ref_ = 0.0;
  bool quadratic_stop_ = false;
  View2D lam_x_ref_, lam_y_ref_;  ///< bearing numbers as given at setup
  int nx_ = 0, ny_ = 0;
  double residual_l2() const;  ///< 2-norm of R_ (deterministic)
  LinearSolveReport linear_solve(SolveStats& st);  ///< A_ dP_ = b with the configured solver
  /// Relative linear tolerance of nonlinear iteration `iteration` (1-based) from the residuals
  /// before it (r) and before the previous one (r_prev): ReynoldsOptions::forcing_max.
  double forcing(int iteration, double r, double r_prev) const;

  View2D len_x_, geo_x_, len_y_, geo_y_, area_, sold_, R_, dP_, Ptrial_;
  ReynoldsFaceFluxes flux_;  ///< holds only the face-flux Views (allocated at setup)
  View1D rows_;
  HostView1D h_rows_;
  Stencil5 A_;
  DirectSolver direct_;
  bool direct_ready_ = false;
  int solves_since_build_ = -1;  ///< linear solves on the current coarse levels (-1: none)
  int build_cycles_ = 0;         ///< cycles of the last solve that built them
  double last_first_step_ = 0.0; ///< quadratic stop: relative size of the last first step (0: none)
  Multigrid mg_;
  LinearSolverFn linear_;
};

/// Air-bearing force (N), positive and negative parts, moments (N m) about (x_g, y_g) with the
/// convention of the paper's eq. 3: M_pitch = ∫(p - p_a)(x_g - x) dA, M_roll = ∫(p - p_a)(y_g - y) dA,
/// and the centre of pressure (m; NaN when the force is zero).
struct AirForces {
  double force_N = 0.0, positive_force_N = 0.0, negative_force_N = 0.0;
  double pitch_moment_Nm = 0.0, roll_moment_Nm = 0.0;
  double centre_x_m = 0.0, centre_y_m = 0.0;
  double first_moment_x_Nm = 0.0, first_moment_y_Nm = 0.0;  ///< ∫(p - p_a) x dA, ∫(p - p_a) y dA
};

/// Reduction kernel with per-row partials (deterministic for any thread count).
class AirForceReducer {
 public:
  void setup(const Grid& grid, double ambient_pressure_Pa);  ///< allocates
  AirForces reduce(ConstView2D P, double x_g_m, double y_g_m) const;

 private:
  View1D x_, y_, wx_, wy_;
  View2D rows_;
  HostView2D h_rows_;
  double pa_ = 101325.0;
  int nx_ = 0, ny_ = 0;
};

/// Shear force (N) of the air film on the ABS: Poiseuille -(h/2) grad p plus Couette
/// mu U / (h + 2 (2 - a) / a lambda_a) summed over the CV faces (CML Air's shear formulas;
/// kernels/air_forces.hpp, AirShearRows). Positive along +x (+y).
struct AirShear {
  double force_x_N = 0.0, force_y_N = 0.0;
};

/// Reduction kernel for AirShear with per-row partials (deterministic for any thread count).
class AirShearReducer {
 public:
  /// Allocates. length_m, width_m: the slider's (the disk velocity's reference point is its
  /// centre, solver/bearing.hpp).
  void setup(const Grid& grid, const Air& air, double length_m, double width_m);
  /// P (nx, ny), face spacings h_xface (nx+1, ny) and h_yface (nx, ny+1) in m.
  AirShear reduce(ConstView2D P, ConstView2D h_xface, ConstView2D h_yface,
                  const OperatingPoint& op) const;

 private:
  View1D xn_, yn_, wx_, wy_;
  View2D rows_;
  HostView2D h_rows_;
  double pa_ = 101325.0, mu_ = 0.0, slip_ = 0.0, L_ = 0.0, W_ = 0.0;
  int nx_ = 0, ny_ = 0;
};

/// Convenience (allocates): forces of P on a grid.
AirForces reduce_air_forces(const Grid& grid, double ambient_pressure_Pa, ConstView2D P,
                            double x_g_m, double y_g_m);

}  // namespace liftoff
