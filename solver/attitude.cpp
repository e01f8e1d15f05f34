// Steady flying attitude: Newton with a forward-difference Jacobian, warm-started Reynolds
// solves, backtracking line search and a spacing-floor step limit (solver/attitude.hpp).
#include "solver/attitude.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "kernels/reynolds_stencil.hpp"
#include "solver/error.hpp"

namespace liftoff {

namespace {

constexpr double kNm = 1e-9, kUrad = 1e-6;
constexpr double kGravity = 9.80665;  // g-force per kg; CML's g columns

struct PlanePoint {
  double x, y, recess;
};

double plane_spacing(const Attitude& a, double L, double W, double x, double y) {
  return a.fly_height_m + a.pitch_rad * (L - x) - a.roll_rad * (y - 0.5 * W);
}

Attitude from_scaled(const std::array<double, 3>& u) {
  Attitude a;
  a.fly_height_m = u[0] * kNm;
  a.pitch_rad = u[1] * kUrad;
  a.roll_rad = u[2] * kUrad;
  return a;
}

std::array<double, 3> to_scaled(const Attitude& a) {
  return {a.fly_height_m / kNm, a.pitch_rad / kUrad, a.roll_rad / kUrad};
}

double norm2(const std::array<double, 3>& r) { return std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]); }

std::string fmt_attitude(const Attitude& a) {
  char b[160];
  std::snprintf(b, sizeof b, "h_te %.4f nm, pitch %.3f urad, roll %.3f urad", a.fly_height_m / kNm,
                a.pitch_rad / kUrad, a.roll_rad / kUrad);
  return b;
}

}  // namespace

double AttitudeLoads::error() const {
  return std::fabs(residual[0]) + std::fabs(residual[1]) + std::fabs(residual[2]);
}

std::array<std::array<double, 3>, 3> stiffness_cml_units(
    const std::array<std::array<double, 3>, 3>& k) {
  // rows: N -> g (1000/g0), N m -> uN m (1e6); columns: per m -> per nm (1e-9), per rad -> per urad
  const double row[3] = {1000.0 / kGravity, 1e6, 1e6};
  const double col[3] = {1e-9, 1e-6, 1e-6};
  std::array<std::array<double, 3>, 3> out{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[i][j] = k[i][j] * row[i] * col[j];
  return out;
}

std::array<std::array<double, 3>, 3> stiffness_cml_convention(
    const std::array<std::array<double, 3>, 3>& k, double L, double W, double xg, double yg) {
  std::array<std::array<double, 3>, 3> kp = k;
  for (int i = 0; i < 3; ++i) {
    kp[i][1] = k[i][1] - (L - xg) * k[i][0];
    kp[i][2] = k[i][2] + (yg - 0.5 * W) * k[i][0];
  }
  const double d[3] = {1.0, -1.0, -1.0};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) kp[i][j] *= d[i] * d[j];
  return stiffness_cml_units(kp);
}

std::vector<OperatingPoint> operating_points(const Case& c) {
  std::vector<OperatingPoint> ops;
  for (size_t r = 0; r < c.disk.radius_m.size(); ++r)
    for (double rpm : c.disk.rpm) {
      OperatingPoint op;
      op.radius_m = c.disk.radius_m[r];
      op.skew_rad = r < c.disk.skew_rad.size() ? c.disk.skew_rad[r] : 0.0;
      op.rpm = rpm;
      ops.push_back(op);
    }
  return ops;
}

struct AttitudeSolver::Impl {
  Case c;
  OperatingPoint op;
  AttitudeOptions opt;
  Clearance clr;
  ReynoldsSolver rey;
  ReynoldsOptions ropt;
  std::unique_ptr<AsperityContact> contact;
  AirForceReducer reducer;
  AirShearReducer shear;
  View2D h_cv, h_xf, h_yf, P, P_base, pc;
  LinearSolverFn linear;
  double xg = 0.0, yg = 0.0, L = 0.0, W = 0.0, preload = 0.0;
  // CML's minimum-spacing points: nodes (nudged), POIs, rail bounding-box centres, as three
  // arrays (min_spacing reads them two at a time).
  std::vector<double> cml_x, cml_y, cml_recess;
  void add_cml_point(double x, double y, double recess) {
    cml_x.push_back(x);
    cml_y.push_back(y);
    cml_recess.push_back(recess);
  }
  // Every point whose spacing the Reynolds solve needs positive (CVs and faces).
  std::vector<PlanePoint> solver_points;
  int solves = 0;
  int linearized_solves = 0;  // linearised responses (evaluate(a, true))
  long reynolds_iterations = 0;
  long linear_cycles = 0;  // multigrid cycles of those iterations (direct solves count 1)
  double reynolds_seconds = 0.0;

  /// Coulomb friction needs sliding: none on a disk at rest.
  double friction_coefficient() const { return op.rpm > 0.0 ? c.contact.friction_coefficient : 0.0; }

  FlowFactor ff;  // built once (its table is the costly part of a Reynolds set-up)
  bool have_ff = false;

  double setup_rpm = 0.0;  // rpm of the bearing numbers of the last Reynolds set-up
  double tolerance_override = 0.0;  // > 0: set_reynolds_tolerance
  bool quadratic_stop = false;

  void setup_reynolds() {
    setup_rpm = op.rpm;
    if (!have_ff) {
      ff = make_flow_factor(c.air, c.reference_height_m);
      have_ff = true;
    }
    ReynoldsOptions o = ropt;
    o.scheme = c.numerics.scheme;
    if (c.numerics.reynolds_tolerance > 0.0) o.tolerance = c.numerics.reynolds_tolerance;
    if (tolerance_override > 0.0) o.tolerance = tolerance_override;
    rey.setup(clr.grid, ff, compute_bearing_numbers(clr.grid, c.air, c.reference_height_m, op),
              c.reference_height_m, o);
    if (c.numerics.face_rule == FaceRule::CmlExtremes)
      rey.set_face_extremes(clr.xface_lo_m, clr.xface_hi_m, clr.yface_lo_m, clr.yface_hi_m);
    if (linear) rey.set_linear_solver(linear);
    if (tolerance_override > 0.0) rey.set_tolerance(tolerance_override, quadratic_stop);
  }

  /// Reynolds solve (warm start from the current P) and the loads at attitude a. linearized:
  /// the pressure's linearised response from the current P (a solution at a nearby attitude),
  /// one Newton step (ReynoldsSolver::linearized_steady), for the Jacobians.
  AttitudeLoads evaluate(const Attitude& a, bool linearized = false) {
    const int bad_spacing = compute_spacing_checked(clr, a, h_cv, h_xf, h_yf);
    if (op.rpm > 0.0) {
      if (bad_spacing == 0) rey.assume_spacing_checked();  // else the solve names the entry
      const SolveStats st = linearized ? rey.linearized_steady(h_cv, h_xf, h_yf, P)
                                       : rey.solve_steady(h_cv, h_xf, h_yf, P);
      ++(linearized ? linearized_solves : solves);
      reynolds_iterations += st.iterations;
      linear_cycles += st.linear_cycles;
      reynolds_seconds += st.seconds;
    } else {
      Kokkos::deep_copy(P, 1.0);  // no disk motion: ambient pressure, no air-bearing force
    }
    return loads_at(a);
  }

  /// Shear force of the air film on the ABS (AirShearReducer, a Kokkos reduction) and its
  /// moments about the load point, which sits zl (the slider thickness) above the ABS.
  void air_shear(AttitudeLoads& out) const {
    const AirShear sh = shear.reduce(P, h_xf, h_yf, op);
    const double zl = c.slider.thickness_m;
    out.shear_force_x_N = sh.force_x_N;
    out.shear_force_y_N = sh.force_y_N;
    out.shear_pitch_moment_Nm = -zl * sh.force_x_N;
    out.shear_roll_moment_Nm = -zl * sh.force_y_N;
  }

  /// Loads of the current P and h_cv at attitude a.
  AttitudeLoads loads_at(const Attitude& a) {
    AttitudeLoads out;
    out.air = reducer.reduce(P, xg, yg);
    if (op.rpm > 0.0) air_shear(out);
    out.contact = contact->evaluate(h_cv, clr, xg, yg, c.slider.thickness_m, op.skew_rad,
                                    friction_coefficient(), pc);
    const Suspension& s = c.suspension;
    if (s.use_stiffness) {
      out.pitch_torque_Nm = (s.static_pitch_rad - a.pitch_rad) * s.pitch_stiffness_Nm_per_rad;
      out.roll_torque_Nm = (s.static_roll_rad - a.roll_rad) * s.roll_stiffness_Nm_per_rad;
    } else {
      out.pitch_torque_Nm = s.pitch_torque_Nm;
      out.roll_torque_Nm = s.roll_torque_Nm;
    }
    const std::array<double, 3> t = totals(out);  // F, M_p, M_r
    out.residual[0] = (t[0] - preload) / preload;
    out.residual[1] = (t[1] + out.pitch_torque_Nm) / (preload * L);
    out.residual[2] = (t[2] + out.roll_torque_Nm) / (preload * L);
    return out;
  }

  static std::array<double, 3> totals(const AttitudeLoads& l) {
    return {l.force_N(), l.pitch_moment_Nm(), l.roll_moment_Nm()};
  }

  double least_solver_spacing(const Attitude& a) const {
    double m = std::numeric_limits<double>::infinity();
    for (const PlanePoint& p : solver_points)
      m = std::min(m, plane_spacing(a, L, W, p.x, p.y) + p.recess);
    return m;
  }

  /// Largest alpha in (0, 1] keeping every solver point at or above the floor along a + alpha d.
  double feasible_alpha(const Attitude& a, const Attitude& d) const {
    double amax = 1.0;
    for (const PlanePoint& p : solver_points) {
      const double s = plane_spacing(a, L, W, p.x, p.y) + p.recess;
      const double ds = d.fly_height_m + d.pitch_rad * (L - p.x) - d.roll_rad * (p.y - 0.5 * W);
      if (ds < 0.0) amax = std::min(amax, std::max(0.0, (s - opt.spacing_floor_m) / -ds));
    }
    return amax;
  }
};

AttitudeSolver::AttitudeSolver() : impl_(std::make_unique<Impl>()) {}
AttitudeSolver::~AttitudeSolver() = default;

void AttitudeSolver::setup(const Case& c, const OperatingPoint& op, AttitudeOptions opt) {
  setup(c, make_grid(c.slider, c.numerics.grid), op, std::move(opt));
}

void AttitudeSolver::setup(const Case& c, const Grid& grid, const OperatingPoint& op,
                           AttitudeOptions opt) {
  Impl& m = *impl_;
  m.c = c;
  m.op = op;
  m.opt = std::move(opt);
  if (m.opt.tolerance <= 0.0) m.opt.tolerance = c.numerics.equilibrium_tolerance;
  if (m.opt.tolerance <= 0.0) m.opt.tolerance = 1e-4;
  m.L = c.slider.length_m;
  m.W = c.slider.width_m;
  if (!(c.suspension.preload_N > 0.0))
    throw InputError(c.source_file, 0, "suspension.preload",
                     "the attitude solver needs a positive preload");
  m.preload = c.suspension.preload_N;
  m.xg = c.suspension.load_x_m >= 0.0 ? c.suspension.load_x_m : 0.5 * m.L;
  m.yg = c.suspension.load_y_m >= 0.0 ? c.suspension.load_y_m : 0.5 * m.W;
  m.clr = build_clearance(c.slider, grid, std::max(1, c.numerics.grid.geometry_subsamples),
                          c.numerics.face_rule == FaceRule::CmlExtremes);
  const int nx = grid.nx(), ny = grid.ny();
  m.h_cv = View2D("liftoff::attitude::h_cv", nx, ny);
  m.h_xf = View2D("liftoff::attitude::h_xface", nx + 1, ny);
  m.h_yf = View2D("liftoff::attitude::h_yface", nx, ny + 1);
  m.P = View2D("liftoff::attitude::P", nx, ny);
  m.P_base = View2D("liftoff::attitude::P_base", nx, ny);
  m.pc = View2D("liftoff::attitude::contact_pressure", nx, ny);
  Kokkos::deep_copy(m.P, 1.0);
  Kokkos::deep_copy(m.P_base, 1.0);
  m.ropt = ReynoldsOptions{};
  m.tolerance_override = 0.0;
  m.quadratic_stop = false;
  m.have_ff = false;
  m.ropt.throw_on_nonconvergence = true;
  m.ropt.hierarchy_reuse = m.opt.hierarchy_reuse;
  m.setup_reynolds();
  m.reducer.setup(grid, c.air.ambient_pressure_Pa);
  m.shear.setup(grid, c.air, m.L, m.W);
  m.contact = std::make_unique<AsperityContact>(c.contact, AsperityContact::kDefaultAccuracy,
                                                c.source_file);

  // Points for the spacing floor: CV centres and face midpoints with their mean recesses.
  m.solver_points.clear();
  m.solver_points.reserve(3 * static_cast<size_t>(nx) * ny + nx + ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      m.solver_points.push_back({grid.x.cv_centre(i), grid.y.cv_centre(j), m.clr.h_recess_cv(i, j)});
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i <= nx; ++i)
      m.solver_points.push_back({grid.x.face_m[i], grid.y.cv_centre(j), m.clr.h_recess_xface(i, j)});
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i < nx; ++i)
      m.solver_points.push_back({grid.x.cv_centre(i), grid.y.face_m[j], m.clr.h_recess_yface(i, j)});

  // CML's minimum-spacing points, exact recess.
  SliderShape shape(c.slider);
  SliderShape::RowScratch scratch;
  scratch.reserve(nx, shape.max_vertices());
  std::vector<double> xs(nx), out(nx);
  const double nudge = 1e-8 * m.L;
  for (int i = 0; i < nx; ++i)
    xs[i] = std::clamp(grid.x.node_m[i], nudge, m.L - nudge);
  m.cml_x.clear(), m.cml_y.clear(), m.cml_recess.clear();
  const size_t n_cml = static_cast<size_t>(nx) * ny + c.slider.poi.size() + c.slider.rails.size();
  m.cml_x.reserve(n_cml), m.cml_y.reserve(n_cml), m.cml_recess.reserve(n_cml);
  for (int j = 0; j < ny; ++j) {
    const double y = std::clamp(grid.y.node_m[j], nudge, m.W - nudge);
    shape.recess_row(y, xs.data(), nx, out.data(), nullptr, scratch);
    for (int i = 0; i < nx; ++i) m.add_cml_point(xs[i], y, out[i]);
  }
  for (const PointOfInterest& p : c.slider.poi)
    m.add_cml_point(p.x_m, p.y_m, shape.recess(p.x_m, p.y_m));
  for (const Rail& r : c.slider.rails) {
    if (r.vertices_m.empty()) continue;
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Vec2& v : r.vertices_m) {
      x0 = std::min(x0, v.x), x1 = std::max(x1, v.x);
      y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
    }
    const double x = 0.5 * (x0 + x1), y = 0.5 * (y0 + y1);
    if (x >= 0.0 && x <= m.L && y >= 0.0 && y <= m.W) m.add_cml_point(x, y, shape.recess(x, y));
  }
}

void AttitudeSolver::set_operating_point(const OperatingPoint& op) {
  impl_->op = op;
  impl_->setup_reynolds();
}

void AttitudeSolver::set_linear_solver(LinearSolverFn fn) {
  impl_->linear = std::move(fn);
  if (impl_->linear) impl_->rey.set_linear_solver(impl_->linear);
}

AttitudeLoads AttitudeSolver::evaluate(const Attitude& a) { return impl_->evaluate(a); }

void AttitudeSolver::set_disk_rpm(double rpm) {
  Impl& m = *impl_;
  LIFTOFF_REQUIRE(std::isfinite(rpm) && rpm >= 0.0, "AttitudeSolver::set_disk_rpm: rpm must be >= 0");
  if (!(m.setup_rpm > 0.0)) {  // bearing numbers at a reference speed, once
    m.op.rpm = 1.0;
    m.setup_reynolds();
  }
  m.rey.set_speed_scale(rpm / m.setup_rpm);
  m.op.rpm = rpm;
}

AttitudeLoads AttitudeSolver::evaluate_transient(const Attitude& a, const TransientHistory& hist) {
  Impl& m = *impl_;
  if (!(m.setup_rpm > 0.0)) set_disk_rpm(m.op.rpm);
  if (compute_spacing_checked(m.clr, a, m.h_cv, m.h_xf, m.h_yf) == 0)
    m.rey.assume_spacing_checked();  // else the solve names the bad entry
  const SolveStats st = m.rey.solve_transient(m.h_cv, m.h_xf, m.h_yf, hist, m.P);
  ++m.solves;
  m.reynolds_iterations += st.iterations;
  m.linear_cycles += st.linear_cycles;
  m.reynolds_seconds += st.seconds;
  return m.loads_at(a);
}

void AttitudeSolver::set_reynolds_tolerance(double tolerance, bool quadratic_stop) {
  impl_->tolerance_override = tolerance;
  impl_->quadratic_stop = quadratic_stop;
  impl_->rey.set_tolerance(tolerance, quadratic_stop);
}

void AttitudeSolver::set_pressure(ConstView2D P) { Kokkos::deep_copy(impl_->P, P); }

void AttitudeSolver::set_pressure_extrapolated(ConstView2D P_n, ConstView2D P_nm1, double w) {
  const View2D P = impl_->P;
  LIFTOFF_REQUIRE(P_n.extent(0) == P.extent(0) && P_n.extent(1) == P.extent(1) &&
                      P_nm1.extent(0) == P.extent(0) && P_nm1.extent(1) == P.extent(1),
                  "AttitudeSolver::set_pressure_extrapolated: fields of the wrong shape");
  for_nodes("liftoff::takeoff::extrapolate_pressure", static_cast<int>(P.extent(0)),
            static_cast<int>(P.extent(1)), ReynoldsExtrapolate{P, P_n, P_nm1, w});
}

void AttitudeSolver::refresh_hierarchy() { impl_->rey.refresh_hierarchy(); }
void AttitudeSolver::set_max_iterations(int n) { impl_->opt.max_iterations = std::max(1, n); }
int AttitudeSolver::max_iterations() const { return impl_->opt.max_iterations; }

void AttitudeSolver::set_warm_start(ConstView2D P) {
  Kokkos::deep_copy(impl_->P, P);
  Kokkos::deep_copy(impl_->P_base, P);
}
long AttitudeSolver::reynolds_solve_count() const { return impl_->solves; }
long AttitudeSolver::reynolds_iteration_count() const { return impl_->reynolds_iterations; }
long AttitudeSolver::linear_cycle_count() const { return impl_->linear_cycles; }

void AttitudeSolver::min_spacing(const Attitude& a, double& s_m, double& x_m, double& y_m) const {
  // The least spacing (plane_spacing + recess, the same operations) and the first point that
  // has it: the minimum two points at a time, then a search for its first occurrence.
  const Impl& m = *impl_;
  const int n = static_cast<int>(m.cml_x.size());
  const double* px = m.cml_x.data();
  const double* py = m.cml_y.data();
  const double* pr = m.cml_recess.data();
  auto spacing = [&](const int k) { return plane_spacing(a, m.L, m.W, px[k], py[k]) + pr[k]; };
  // plane_spacing's operations on two points
  const DoublePair fly = splat(a.fly_height_m), pitch = splat(a.pitch_rad),
                   roll = splat(a.roll_rad), L = splat(m.L), half_w = splat(0.5 * m.W);
  const double inf = std::numeric_limits<double>::infinity();
  DoublePair least = splat(inf);
  int k = 0;
  for (; k + 1 < n; k += 2) {
    const DoublePair s = fly + pitch * (L - load_pair(px + k)) -
                         roll * (load_pair(py + k) - half_w) + load_pair(pr + k);
    least = select_greater(least, s, s, least);  // s < least (NaN never)
  }
  s_m = least.first() < least.second() ? least.first() : least.second();
  for (; k < n; ++k) {
    const double s = spacing(k);
    if (s < s_m) s_m = s;
  }
  x_m = y_m = 0.0;
  if (!(s_m < inf)) return;  // no point below +inf (as the search in order leaves it)
  for (k = 0; k < n; ++k)
    if (spacing(k) == s_m) {  // (its own value: a -0 and a +0 compare equal)
      s_m = spacing(k), x_m = px[k], y_m = py[k];
      return;
    }
}

double AttitudeSolver::spacing_at(const Attitude& a, double x_m, double y_m) const {
  return plane_spacing(a, impl_->L, impl_->W, x_m, y_m) + recess_at(impl_->c.slider, x_m, y_m);
}

const Grid& AttitudeSolver::grid() const { return impl_->clr.grid; }
const Clearance& AttitudeSolver::clearance() const { return impl_->clr; }
const Case& AttitudeSolver::the_case() const { return impl_->c; }
const OperatingPoint& AttitudeSolver::operating_point() const { return impl_->op; }
ConstView2D AttitudeSolver::pressure() const { return impl_->P; }
ConstView2D AttitudeSolver::spacing_cv() const { return impl_->h_cv; }
ConstView2D AttitudeSolver::contact_pressure() const { return impl_->pc; }

EquilibriumResult AttitudeSolver::solve(const Attitude& initial) {
  Impl& m = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  const int solves0 = m.solves;
  const int linearized0 = m.linearized_solves;
  EquilibriumResult res;
  res.op = m.op;
  auto note = [&](const std::string& s) {
    res.log.push_back(s);
    if (m.opt.log) m.opt.log(s);
  };
  const double fd[3] = {m.opt.fd_height_nm, m.opt.fd_pitch_urad, m.opt.fd_roll_urad};
  const double floor_nm = m.opt.spacing_floor_m / kNm;

  // Start: lift the initial guess above the spacing floor if it is not.
  Attitude a = initial;
  {
    const double least = m.least_solver_spacing(a);
    const double wanted = m.opt.spacing_floor_m + 1e-9;
    if (least < wanted) {
      a.fly_height_m += wanted - least;
      note("initial attitude below the spacing floor: raised to " + fmt_attitude(a));
    }
  }
  // Reynolds from the current pressure (the last solution: warm start across calls).
  Kokkos::deep_copy(m.P, m.P_base);
  AttitudeLoads loads;
  try {
    loads = m.evaluate(a);
  } catch (const InputError&) {
    throw;
  } catch (const Error& e) {
    // a stale warm start may be far from this attitude: retry from ambient pressure
    Kokkos::deep_copy(m.P, 1.0);
    try {
      loads = m.evaluate(a);
    } catch (const Error& e2) {
      res.converged = false;
      res.message = std::string("Reynolds solve failed at the initial attitude: ") + e2.what();
      res.attitude = a;
      res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return res;
    }
  }
  Kokkos::deep_copy(m.P_base, m.P);
  std::array<double, 3> u = to_scaled(a);
  int floor_stalls = 0;
  bool failed = false, descending = false;

  // Forward-difference Jacobian of the residual (and of the physical loads) at u.
  // linearized: the perturbed pressures are the linearised responses from the current pressure
  // (one Newton step each, error second order in the step: enough for Newton's Jacobian); the
  // stiffness at the solution uses full solves.
  auto jacobian = [&](const std::array<double, 3>& uc, const AttitudeLoads& lc, Eigen::Matrix3d& Jr,
                      Eigen::Matrix3d& Jphys, bool linearized) {
    const std::array<double, 3> tc = Impl::totals(lc);
    // In hard contact the spacing change of an angle step over the slider's length must stay
    // as small as that of the height step: 0.2 urad moves the leading edge by 0.4 nm, a 40 %
    // change of a 3 nm-sigma contact force, and the Newton direction is then no descent.
    const bool hard_contact = lc.contact.force_N > 0.01 * m.preload;
    for (int k = 0; k < 3; ++k) {
      double step = fd[k];
      if (hard_contact && k > 0) step = std::min(step, fd[0] * kNm / std::max(m.L, m.W) / kUrad);
      for (int attempt = 0; attempt < 2; ++attempt) {
        std::array<double, 3> up = uc;
        up[k] += step;
        const Attitude ap = from_scaled(up);
        if (m.least_solver_spacing(ap) < 0.5 * m.opt.spacing_floor_m) {
          step = -step;
          continue;
        }
        Kokkos::deep_copy(m.P, m.P_base);
        try {
          const AttitudeLoads lp = m.evaluate(ap, linearized);
          const std::array<double, 3> tp = Impl::totals(lp);
          for (int i = 0; i < 3; ++i) {
            Jr(i, k) = (lp.residual[i] - lc.residual[i]) / step;
            Jphys(i, k) = (tp[i] - tc[i]) / (step * (k == 0 ? kNm : kUrad));
          }
          break;
        } catch (const InputError&) {
          throw;
        } catch (const Error&) {
          if (attempt == 1) throw;
          step = -step;
        }
      }
    }
    Kokkos::deep_copy(m.P, m.P_base);
  };

  // Moves to `at`, warm-started from the accepted pressure; on a failed Reynolds solve leaves
  // res.message (prefix + the error) and returns false.
  auto move_to = [&](const Attitude& at, const char* failure_prefix) -> bool {
    Kokkos::deep_copy(m.P, m.P_base);
    try {
      loads = m.evaluate(at);
    } catch (const InputError&) {
      throw;
    } catch (const Error& e) {
      res.message = std::string(failure_prefix) + e.what();
      return false;
    }
    u = to_scaled(at);
    Kokkos::deep_copy(m.P_base, m.P);
    return true;
  };

  Eigen::Matrix3d Jr = Eigen::Matrix3d::Zero(), Jphys = Eigen::Matrix3d::Zero();
  for (int it = 0;; ++it) {
    const double err = loads.error();
    {
      char b[256];
      std::snprintf(b, sizeof b,
                    "iter %2d: %s, error %.3e (F %.2e, Mp %.2e, Mr %.2e), %d solves + %d linearised, "
                    "%ld Reynolds iterations, %.3f s in Reynolds",
                    it, fmt_attitude(from_scaled(u)).c_str(), err, loads.residual[0], loads.residual[1],
                    loads.residual[2], m.solves - solves0, m.linearized_solves - linearized0, m.reynolds_iterations,
                    m.reynolds_seconds);
      note(b);
    }
    res.iterations = it;
    if (err <= m.opt.tolerance) {
      res.converged = true;
      break;
    }
    if (it >= m.opt.max_iterations) {
      res.message = "no convergence in " + std::to_string(m.opt.max_iterations) +
                    " Newton iterations (error " + std::to_string(err) + ")";
      failed = true;
      break;
    }
    if (descending && loads.residual[0] < 0.0) {
      // After a failed line search with too little force: keep lowering the plane (h alone)
      // until the force reaches the preload or the floor shows that it never will.
      const Attitude acur = from_scaled(u);
      const double least = m.least_solver_spacing(acur);
      if (least < 1.5 * m.opt.spacing_floor_m) {
        res.message = "the force stays below the preload down to the spacing floor";
        failed = true;
        break;
      }
      Attitude at = acur;
      at.fly_height_m -= 0.7 * (least - m.opt.spacing_floor_m);
      if (!move_to(at, "Reynolds solve failed while descending: ")) {
        failed = true;
        break;
      }
      continue;
    }
    descending = false;
    try {
      jacobian(u, loads, Jr, Jphys, true);
    } catch (const Error& e) {
      res.message = std::string("Reynolds solve failed while differentiating: ") + e.what();
      failed = true;
      break;
    }
    const Eigen::Vector3d r(loads.residual[0], loads.residual[1], loads.residual[2]);
    Eigen::FullPivLU<Eigen::Matrix3d> lu(Jr);
    if (!lu.isInvertible() || !(lu.rcond() > 1e-12)) {
      if (loads.residual[0] < 0.0) {
        // no force responds yet (e.g. far above a disk at rest): lower the plane
        descending = true;
        note("singular Jacobian with too little force: lowering the slider");
        continue;
      }
      res.message = "singular equilibrium Jacobian at " + fmt_attitude(from_scaled(u));
      failed = true;
      break;
    }
    Eigen::Vector3d du = -lu.solve(r);
    // Step limits (direction kept).
    double scale = 1.0;
    const double hmax = std::max(m.opt.max_step_fraction * u[0], m.opt.max_step_height_nm);
    if (std::fabs(du[0]) > hmax) scale = std::min(scale, hmax / std::fabs(du[0]));
    for (int k = 1; k < 3; ++k)
      if (std::fabs(du[k]) > m.opt.max_step_angle_urad)
        scale = std::min(scale, m.opt.max_step_angle_urad / std::fabs(du[k]));
    du *= scale;
    const Attitude acur = from_scaled(u);
    Attitude d;
    d.fly_height_m = du[0] * kNm;
    d.pitch_rad = du[1] * kUrad;
    d.roll_rad = du[2] * kUrad;
    double alpha = m.feasible_alpha(acur, d);
    if (alpha < 1.0) alpha *= 0.9;  // stay a little above the floor
    // A slider that cannot fly: the step wants to go through the floor while the loads are
    // still below the preload.
    if (alpha < 0.05 && loads.residual[0] < 0.0) {
      if (++floor_stalls >= 3) {
        char b[400];
        std::snprintf(b, sizeof b,
                      "the slider cannot fly: at the spacing floor (%.2f nm) the air + contact "
                      "force is %.4g N, below the preload %.4g N",
                      floor_nm, loads.force_N(), m.preload);
        res.message = b;
        failed = true;
        break;
      }
    } else {
      floor_stalls = 0;
    }
    if (alpha <= 0.0) {
      // at the floor: slide along it by taking only the angular part of the step
      d.fly_height_m = 0.0;
      alpha = std::min(1.0, m.feasible_alpha(acur, d)) * 0.9;
      if (alpha <= 0.0) {
        res.message = "the search is stuck at the spacing floor at " + fmt_attitude(acur);
        failed = true;
        break;
      }
    }
    // Backtracking line search on the residual 2-norm.
    const double r0 = norm2(loads.residual);
    bool accepted = false;
    double best_norm = std::numeric_limits<double>::infinity(), best_alpha = 0.0;
    for (int b = 0; b <= m.opt.max_backtracks; ++b, alpha *= 0.5) {
      Attitude at = acur;
      at.fly_height_m += alpha * d.fly_height_m;
      at.pitch_rad += alpha * d.pitch_rad;
      at.roll_rad += alpha * d.roll_rad;
      Kokkos::deep_copy(m.P, m.P_base);
      AttitudeLoads lt;
      try {
        lt = m.evaluate(at);
      } catch (const InputError&) {
        throw;
      } catch (const Error&) {
        continue;
      }
      const double rn = norm2(lt.residual);
      if (rn < best_norm) best_norm = rn, best_alpha = alpha;
      if (rn <= (1.0 - 1e-4 * alpha) * r0) {
        accepted = true;
        u = to_scaled(at);
        loads = lt;
        Kokkos::deep_copy(m.P_base, m.P);
        break;
      }
    }
    if (!accepted) {
      if (best_norm < r0) {
        // accept the best trial, recomputing its pressure
        Attitude at = acur;
        at.fly_height_m += best_alpha * d.fly_height_m;
        at.pitch_rad += best_alpha * d.pitch_rad;
        at.roll_rad += best_alpha * d.roll_rad;
        Kokkos::deep_copy(m.P, m.P_base);
        loads = m.evaluate(at);
        u = to_scaled(at);
        Kokkos::deep_copy(m.P_base, m.P);
      } else {
        // Fallback: move the plane along h alone toward the side the force asks for (down when
        // the loads fall short of the preload, up otherwise), halving the way to the floor.
        const double least = m.least_solver_spacing(acur);
        Attitude at = acur;
        if (loads.residual[0] < 0.0) {
          if (least < 1.5 * m.opt.spacing_floor_m) {
            res.message = "line search failed at the spacing floor at " + fmt_attitude(acur);
            failed = true;
            break;
          }
          at.fly_height_m -= 0.5 * (least - m.opt.spacing_floor_m);
        } else {
          at.fly_height_m += 0.5 * std::max(acur.fly_height_m, 1e-9);
        }
        if (!move_to(at, "line search failed and the fallback step too: ")) {
          failed = true;
          break;
        }
        descending = true;
        note("line search failed: fallback step along h to " + fmt_attitude(at));
      }
    }
  }
  if (failed) {
    // A search that fails pressed against the spacing floor with the loads still short of the
    // preload means that no attitude carries it.
    const Attitude af = from_scaled(u);
    const double least = m.least_solver_spacing(af);
    if (loads.residual[0] < 0.0 && least < 5.0 * m.opt.spacing_floor_m &&
        res.message.find("cannot fly") == std::string::npos) {
      char b[400];
      std::snprintf(b, sizeof b,
                    "the slider cannot fly: with the least spacing at %.2f nm (floor %.2f nm) the air + "
                    "contact force is %.4g N, below the preload %.4g N (%s)",
                    least / kNm, floor_nm, loads.force_N(), m.preload,
                    res.message.c_str());
      res.message = b;
    }
  }

  Kokkos::deep_copy(m.P, m.P_base);
  res.attitude = from_scaled(u);
  res.loads = loads;
  res.error = loads.error();
  // Stiffness at the solution: central differences of the linearised responses (their
  // second-order errors cancel, so the derivative is second-order accurate in the step), or
  // one-sided full solves when a step would cross the spacing floor.
  auto central_stiffness = [&](Eigen::Matrix3d& K) -> bool {
    for (int k = 0; k < 3; ++k) {
      std::array<double, 3> t[2];
      for (int side = 0; side < 2; ++side) {
        std::array<double, 3> up = u;
        up[k] += side == 0 ? fd[k] : -fd[k];
        const Attitude ap = from_scaled(up);
        if (m.least_solver_spacing(ap) < 0.5 * m.opt.spacing_floor_m) return false;
        Kokkos::deep_copy(m.P, m.P_base);
        t[side] = Impl::totals(m.evaluate(ap, true));
      }
      for (int i = 0; i < 3; ++i) K(i, k) = -(t[0][i] - t[1][i]) / (2.0 * fd[k] * (k == 0 ? kNm : kUrad));
    }
    Kokkos::deep_copy(m.P, m.P_base);
    return true;
  };
  if (res.converged && m.opt.compute_stiffness) {
    try {
      Eigen::Matrix3d K;
      const bool hard_contact = loads.contact.force_N > 0.01 * m.preload;
      if (!hard_contact && central_stiffness(K)) {
        Jphys = -K;
      } else {
        jacobian(u, loads, Jr, Jphys, false);
      }
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) res.stiffness[i][j] = -Jphys(i, j);
      res.stiffness_computed = true;
      res.stiffness_cml = stiffness_cml_convention(res.stiffness, m.L, m.W, m.xg, m.yg);
    } catch (const Error& e) {
      note(std::string("stiffness not computed: ") + e.what());
    }
  }
  // Fields at the solution (spacing and contact pressure of the final attitude).
  Kokkos::deep_copy(m.P, m.P_base);
  compute_spacing(m.clr, res.attitude, m.h_cv, m.h_xf, m.h_yf);
  m.contact->evaluate(m.h_cv, m.clr, m.xg, m.yg, m.c.slider.thickness_m, m.op.skew_rad,
                      m.friction_coefficient(), m.pc);
  min_spacing(res.attitude, res.min_spacing_m, res.min_spacing_x_m, res.min_spacing_y_m);
  res.poi_spacing_m.clear();
  for (const PointOfInterest& p : m.c.slider.poi) res.poi_spacing_m.push_back(spacing_at(res.attitude, p.x_m, p.y_m));
  res.reynolds_solves = m.solves - solves0;
  res.linearized_solves = m.linearized_solves - linearized0;
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (res.converged)
    note("converged: " + fmt_attitude(res.attitude));
  else
    note("not converged: " + res.message);
  return res;
}

}  // namespace liftoff
