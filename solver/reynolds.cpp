#include "solver/reynolds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "kernels/air_forces.hpp"
#include "kernels/reynolds_stencil.hpp"
#include "solver/error.hpp"

namespace liftoff {
namespace {

int scheme_code(DiffScheme s) {
  switch (s) {
    case DiffScheme::Upwind: return kUpwind;
    case DiffScheme::Hybrid: return kHybrid;
    case DiffScheme::PowerLaw: return kPowerLaw;
    case DiffScheme::Central: return kCentral;
    case DiffScheme::Exponential: return kExponential;
  }
  return kPowerLaw;
}

/// for_nodes of the face-flux kernel instantiated for f's scheme and flow-factor kind.
void run_face_fluxes(const char* label, int n0, int n1, const ReynoldsFaceFluxes& f) {
  LIFTOFF_REQUIRE(f.scheme >= kUpwind && f.scheme <= kExponential,
                  "ReynoldsSolver: unknown scheme code " + std::to_string(f.scheme));
  LIFTOFF_REQUIRE(f.ff.kind >= static_cast<int>(FlowFactorKind::Continuum) &&
                      f.ff.kind <= static_cast<int>(FlowFactorKind::FukuiKaneko),
                  "ReynoldsSolver: unknown flow-factor kind " + std::to_string(f.ff.kind));
  with_face_flux_instance(f.scheme, f.ff.kind, [&](auto s, auto k) {
    for_nodes(label, n0, n1, ReynoldsFaceFluxesFor<decltype(s)::value, decltype(k)::value>{f});
  });
}

}  // namespace

void ReynoldsSolver::setup(const Grid& grid, const Case& c, const OperatingPoint& op,
                           ReynoldsOptions opt) {
  opt.scheme = c.numerics.scheme;
  if (c.numerics.reynolds_tolerance > 0.0) opt.tolerance = c.numerics.reynolds_tolerance;
  setup(grid, make_flow_factor(c.air, c.reference_height_m),
        compute_bearing_numbers(grid, c.air, c.reference_height_m, op), c.reference_height_m, opt);
}

void ReynoldsSolver::setup(const Grid& grid, FlowFactor ff, BearingNumbers bn,
                           double reference_height_m, ReynoldsOptions opt) {
  LIFTOFF_REQUIRE(grid.nx() >= 3 && grid.ny() >= (opt.y_boundary == YBoundary::ZeroFlux ? 1 : 3),
                  "ReynoldsSolver: grid too small");
  LIFTOFF_REQUIRE(grid.length_m > 0.0, "ReynoldsSolver: grid length must be > 0");
  LIFTOFF_REQUIRE(reference_height_m > 0.0, "ReynoldsSolver: reference height must be > 0");
  LIFTOFF_REQUIRE(opt.tolerance > 0.0 && opt.max_iterations > 0 && opt.max_pressure_drop > 0.0 &&
                      opt.max_pressure_drop < 1.0,
                  "ReynoldsSolver: bad options");
  grid_ = grid;
  opt_ = opt;
  ff_ = std::move(ff);
  bn_ = std::move(bn);
  hm_ = reference_height_m;
  nx_ = grid.nx();
  ny_ = grid.ny();
  LIFTOFF_REQUIRE(static_cast<int>(bn_.lambda_xface.extent(0)) == nx_ + 1 &&
                      static_cast<int>(bn_.lambda_xface.extent(1)) == ny_ &&
                      static_cast<int>(bn_.lambda_yface.extent(0)) == nx_ &&
                      static_cast<int>(bn_.lambda_yface.extent(1)) == ny_ + 1,
                  "ReynoldsSolver: bearing numbers do not match the grid");
  lam_x_ref_ = View2D("liftoff::Reynolds::lambda_x_ref", nx_ + 1, ny_);
  lam_y_ref_ = View2D("liftoff::Reynolds::lambda_y_ref", nx_, ny_ + 1);
  Kokkos::deep_copy(lam_x_ref_, bn_.lambda_xface);
  Kokkos::deep_copy(lam_y_ref_, bn_.lambda_yface);
  lambda_centre_ref_ = bn_.lambda_centre;
  speed_scale_ = 1.0;
  quadratic_stop_ = false;
  const double invL = 1.0 / grid.length_m;
  const Grid1D& gx = grid.x;
  const Grid1D& gy = grid.y;
  len_x_ = View2D("liftoff::Reynolds::len_x", nx_ + 1, ny_);
  geo_x_ = View2D("liftoff::Reynolds::geo_x", nx_ + 1, ny_);
  len_y_ = View2D("liftoff::Reynolds::len_y", nx_, ny_ + 1);
  geo_y_ = View2D("liftoff::Reynolds::geo_y", nx_, ny_ + 1);
  area_ = View2D("liftoff::Reynolds::area", nx_, ny_);
  sold_ = View2D("liftoff::Reynolds::sold", nx_, ny_);
  R_ = View2D("liftoff::Reynolds::R", nx_, ny_);
  dP_ = View2D("liftoff::Reynolds::dP", nx_, ny_);
  Ptrial_ = View2D("liftoff::Reynolds::Ptrial", nx_, ny_);
  flux_.extremes = false;  // the mean-spacing face rule until set_face_extremes
  flux_.lo_x = flux_.hi_x = flux_.lo_y = flux_.hi_y = ConstView2D();
  flux_.Jx = View2D("liftoff::Reynolds::Jx", nx_ + 1, ny_);
  flux_.dLx = View2D("liftoff::Reynolds::dLx", nx_ + 1, ny_);
  flux_.dRx = View2D("liftoff::Reynolds::dRx", nx_ + 1, ny_);
  flux_.Jy = View2D("liftoff::Reynolds::Jy", nx_, ny_ + 1);
  flux_.dLy = View2D("liftoff::Reynolds::dLy", nx_, ny_ + 1);
  flux_.dRy = View2D("liftoff::Reynolds::dRy", nx_, ny_ + 1);
  rows_ = View1D("liftoff::Reynolds::rows", ny_);
  h_rows_ = HostView1D("liftoff::Reynolds::rows_host", ny_);
  auto hlx = Kokkos::create_mirror_view(len_x_);
  auto hgx = Kokkos::create_mirror_view(geo_x_);
  auto hly = Kokkos::create_mirror_view(len_y_);
  auto hgy = Kokkos::create_mirror_view(geo_y_);
  auto har = Kokkos::create_mirror_view(area_);
  for (int j = 0; j < ny_; ++j) {
    const double dy = gy.cv_width(j) * invL;
    for (int i = 0; i <= nx_; ++i) {
      hlx(i, j) = dy;
      hgx(i, j) = (i >= 1 && i < nx_) ? dy / ((gx.node_m[i] - gx.node_m[i - 1]) * invL) : 0.0;
    }
  }
  for (int j = 0; j <= ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      const double dx = gx.cv_width(i) * invL;
      hly(i, j) = dx;
      hgy(i, j) = (j >= 1 && j < ny_) ? dx / ((gy.node_m[j] - gy.node_m[j - 1]) * invL) : 0.0;
    }
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) har(i, j) = gx.cv_width(i) * gy.cv_width(j) * invL * invL;
  Kokkos::deep_copy(len_x_, hlx);
  Kokkos::deep_copy(geo_x_, hgx);
  Kokkos::deep_copy(len_y_, hly);
  Kokkos::deep_copy(geo_y_, hgy);
  Kokkos::deep_copy(area_, har);
  // The five-point system (allocated here, not through Stencil5::allocate, to keep this file
  // independent of the multigrid's sources).
  A_.nx = nx_;
  A_.ny = ny_;
  A_.aP = View2D("liftoff::Reynolds::aP", nx_, ny_);
  A_.aE = View2D("liftoff::Reynolds::aE", nx_, ny_);
  A_.aW = View2D("liftoff::Reynolds::aW", nx_, ny_);
  A_.aN = View2D("liftoff::Reynolds::aN", nx_, ny_);
  A_.aS = View2D("liftoff::Reynolds::aS", nx_, ny_);
  A_.b = View2D("liftoff::Reynolds::b", nx_, ny_);
  direct_ready_ = false;
  solves_since_build_ = -1;
  last_first_step_ = 0.0;
  if (opt_.linear_solver == LinearSolverKind::Direct) {
    direct_.setup(nx_, ny_);
    direct_ready_ = true;
  } else {
    mg_.setup(nx_, ny_, opt_.multigrid);
  }
}

void ReynoldsSolver::set_speed_scale(double scale) {
  LIFTOFF_REQUIRE(std::isfinite(scale) && scale >= 0.0,
                  "ReynoldsSolver::set_speed_scale: the scale must be finite and >= 0");
  if (scale == speed_scale_) return;
  speed_scale_ = scale;
  bn_.lambda_centre = scale * lambda_centre_ref_;
  for_nodes("liftoff::Reynolds::scale_lambda", nx_ + 1, ny_ + 1,
            ReynoldsScaleFaces{bn_.lambda_xface, bn_.lambda_yface, lam_x_ref_, lam_y_ref_, scale,
                               nx_, ny_});
}

void ReynoldsSolver::set_tolerance(double tolerance, bool quadratic_stop) {
  LIFTOFF_REQUIRE(tolerance > 0.0 && std::isfinite(tolerance), "ReynoldsSolver::set_tolerance: must be > 0");
  opt_.tolerance = tolerance;
  quadratic_stop_ = quadratic_stop && opt_.method == NonlinearMethod::Newton;
}

double ReynoldsSolver::forcing(int iteration, double r, double r_prev) const {
  const double tight = opt_.multigrid.tolerance;
  if (opt_.forcing_max <= tight) return tight;
  // The quadratic stop accepts a step of relative size d <= sqrt(tolerance) whose linear error,
  // rho d, is <= tolerance too (set_tolerance): with d like the last solve's first step,
  // tolerance / (2 d) leaves a factor 2 of room; sqrt(tolerance) always suffices for d <= sqrt.
  if (iteration == 1 && quadratic_stop_) {
    double eta = std::sqrt(opt_.tolerance);
    if (last_first_step_ > 0.0) eta = std::fmax(eta, 0.5 * opt_.tolerance / last_first_step_);
    return std::fmin(opt_.forcing_max, std::fmax(tight, eta));
  }
  if (iteration == 1 || !(r_prev > 0.0)) return tight;
  // Eisenstat-Walker choice 2, gamma = 0.9, alpha = 2; solve_impl has checked that r is finite
  const double q = r / r_prev;
  return std::fmin(opt_.forcing_max, std::fmax(tight, 0.9 * q * q));
}

LinearSolveReport ReynoldsSolver::linear_solve(SolveStats& st) {
  if (linear_) return linear_(A_, dP_);
  auto report = [&st](const MultigridResult& m) {
    LinearSolveReport r;
    r.cycles = m.cycles;
    r.initial_residual = m.initial_residual;
    r.final_residual = m.final_residual;
    r.seconds = m.seconds;
    r.converged = true;
    st.linear_factors.push_back(m.convergence_factor);
    return r;
  };
  if (opt_.linear_solver == LinearSolverKind::Multigrid && st.direct_fallbacks == 0) {
    const bool reuse = opt_.hierarchy_reuse > 1 && opt_.multigrid.krylov &&
                       solves_since_build_ >= 1 && solves_since_build_ < opt_.hierarchy_reuse;
    if (reuse) {
      mg_.set_reuse_coarse(true);
      MultigridResult m;
      bool ok = false;
      try {
        m = mg_.solve(A_, dP_);
        ok = m.converged;
      } catch (const Error&) {
      }
      mg_.set_reuse_coarse(false);
      if (ok) {
        // too slow on the old coarse levels: the next solve builds new ones
        solves_since_build_ = m.cycles > 2 * std::max(build_cycles_, 1) ? -1 : solves_since_build_ + 1;
        return report(m);
      }
      Kokkos::deep_copy(dP_, 0.0);  // failed on the old levels: redo with a fresh build
    }
    solves_since_build_ = -1;
    try {
      const MultigridResult m = mg_.solve(A_, dP_);
      if (m.converged) {
        solves_since_build_ = 1;
        build_cycles_ = m.cycles;
        return report(m);
      }
    } catch (const Error&) {
      // fall through to the direct solver for this step (counted in the stats)
    }
    // the multigrid could not solve this step: SparseLU does, and the rest of this solve
    ++st.direct_fallbacks;
    Kokkos::deep_copy(dP_, 0.0);
  } else if (opt_.linear_solver == LinearSolverKind::Multigrid) {
    ++st.direct_fallbacks;
  }
  if (!direct_ready_) {  // first fallback: set up the direct solver once
    direct_.setup(nx_, ny_);
    direct_ready_ = true;
  }
  return direct_.solve(A_, dP_);
}

void ReynoldsSolver::check_inputs(ConstView2D h_cv, ConstView2D h_xface, ConstView2D h_yface,
                                  ConstView2D P) {
  const bool spacing_known_good = spacing_checked_;
  spacing_checked_ = false;
  LIFTOFF_REQUIRE(static_cast<int>(h_cv.extent(0)) == nx_ && static_cast<int>(h_cv.extent(1)) == ny_ &&
                      static_cast<int>(h_xface.extent(0)) == nx_ + 1 &&
                      static_cast<int>(h_xface.extent(1)) == ny_ &&
                      static_cast<int>(h_yface.extent(0)) == nx_ &&
                      static_cast<int>(h_yface.extent(1)) == ny_ + 1,
                  "ReynoldsSolver: spacing fields have the wrong shape");
  const bool with_pressure = P.data() != nullptr;
  int bad = 0;
  if (spacing_known_good) {
    if (with_pressure)
      reduce_nodes<int>("liftoff::Reynolds::check_pressure", nx_, ny_,
                        ReynoldsInputBadCount{h_cv, h_xface, h_yface, P, nx_, ny_, true, false},
                        bad);
  } else {
    reduce_nodes<int>("liftoff::Reynolds::check_inputs", nx_ + 1, ny_ + 1,
                      ReynoldsInputBadCount{h_cv, h_xface, h_yface, P, nx_, ny_, with_pressure},
                      bad);
  }
  if (bad == 0) return;
  // the diagnosis on the host: the first bad spacing entry (field by field), else the pressure
  const ConstView2D fields[3] = {h_cv, h_xface, h_yface};
  const char* names[3] = {"h_cv", "h_xface", "h_yface"};
  for (int f = 0; f < 3; ++f) {
    const int ex = static_cast<int>(fields[f].extent(0)), ey = static_cast<int>(fields[f].extent(1));
    auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), fields[f]);
    auto is_bad = [&](int i, int j) { return !(h(i, j) > 0.0) || !std::isfinite(h(i, j)); };
    int count = 0, bi = -1, bj = -1;
    for (int j = 0; j < ey; ++j)
      for (int i = 0; i < ex; ++i)
        if (is_bad(i, j) && count++ == 0) bi = i, bj = j;
    if (count == 0) continue;
    std::ostringstream os;
    os << "Reynolds solve: spacing " << names[f] << "(" << bi << ", " << bj << ") = " << h(bi, bj)
       << " m is not positive (" << count << " such entries): the slider touches or "
       << "penetrates the disk there; the air-bearing solve needs h > 0";
    throw Error(os.str());
  }
  if (with_pressure) fail_at_bad_node(P, 0, "non-positive or non-finite initial pressure");
}

void ReynoldsSolver::fail_at_bad_node(ConstView2D P, int iteration, const std::string& what) const {
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), P);
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i)
      if (!(h(i, j) > 0.0) || !std::isfinite(h(i, j))) {
        std::ostringstream os;
        os.precision(6);
        os << "Reynolds solve: " << what << ": P = " << h(i, j) << " at node (i, j) = (" << i << ", "
           << j << "), x = " << grid_.x.node_m[i] << " m, y = " << grid_.y.node_m[j]
           << " m, in nonlinear iteration " << iteration;
        throw Error(os.str());
      }
  std::ostringstream os;
  os << "Reynolds solve: " << what << " in nonlinear iteration " << iteration;
  throw Error(os.str());
}

double ReynoldsSolver::residual_l2() const {
  Kokkos::parallel_for("liftoff::Reynolds::residual_rows", RangePolicy(0, ny_),
                       ReynoldsResidualRows{R_, rows_, nx_});
  Kokkos::deep_copy(h_rows_, rows_);
  double s = 0.0;
  for (int j = 0; j < ny_; ++j) s += h_rows_(j);
  return std::sqrt(s);
}

void ReynoldsSolver::set_face_extremes(ConstView2D lo_x, ConstView2D hi_x, ConstView2D lo_y,
                                       ConstView2D hi_y) {
  auto shape = [](ConstView2D v, int n0, int n1) {
    return static_cast<int>(v.extent(0)) == n0 && static_cast<int>(v.extent(1)) == n1;
  };
  LIFTOFF_REQUIRE(shape(lo_x, nx_ + 1, ny_) && shape(hi_x, nx_ + 1, ny_) &&
                      shape(lo_y, nx_, ny_ + 1) && shape(hi_y, nx_, ny_ + 1),
                  "ReynoldsSolver::set_face_extremes: the face extremes do not match the grid");
  flux_.lo_x = lo_x;
  flux_.hi_x = hi_x;
  flux_.lo_y = lo_y;
  flux_.hi_y = hi_y;
  flux_.extremes = true;
}

ReynoldsSolver::Assembly ReynoldsSolver::make_assembly(ConstView2D h_cv, ConstView2D h_xface,
                                                      ConstView2D h_yface, double sq0) const {
  Assembly a;
  ReynoldsFaceFluxes& f = a.faces;
  f = flux_;
  f.ff = ff_.device;
  f.h_xf = h_xface;
  f.h_yf = h_yface;
  f.lam_x = bn_.lambda_xface;
  f.lam_y = bn_.lambda_yface;
  f.len_x = len_x_;
  f.geo_x = geo_x_;
  f.len_y = len_y_;
  f.geo_y = geo_y_;
  f.inv_hm = 1.0 / hm_;
  f.nx = nx_;
  f.ny = ny_;
  f.scheme = scheme_code(opt_.scheme);
  f.newton = opt_.method == NonlinearMethod::Newton;
  ReynoldsAssemble& c = a.cells;
  c.h_cv = h_cv;
  c.area = area_;
  c.sold = sold_;
  c.Jx = flux_.Jx; c.dLx = flux_.dLx; c.dRx = flux_.dRx;
  c.Jy = flux_.Jy; c.dLy = flux_.dLy; c.dRy = flux_.dRy;
  c.aP = A_.aP; c.aE = A_.aE; c.aW = A_.aW; c.aN = A_.aN; c.aS = A_.aS; c.b = A_.b;
  c.R = R_;
  c.x0 = dP_;  // zeroed by each assembly: the Newton step's linear solve starts from it
  c.inv_hm = 1.0 / hm_;
  c.sq0 = sq0;
  c.nx = nx_;
  c.ny = ny_;
  c.y_zero_flux = opt_.y_boundary == YBoundary::ZeroFlux;
  return a;
}

void ReynoldsSolver::run_assembly(Assembly a, ConstView2D P, bool assemble) const {
  a.faces.P = P;
  a.faces.derivatives = assemble;
  a.cells.P = P;
  a.cells.assemble = assemble;
  run_face_fluxes("liftoff::Reynolds::face_fluxes", nx_ + 1, ny_ + 1, a.faces);
  for_nodes(assemble ? "liftoff::Reynolds::assemble" : "liftoff::Reynolds::residual", nx_, ny_,
            a.cells);
}

double ReynoldsSolver::residual_norm(ConstView2D h_cv, ConstView2D h_xface, ConstView2D h_yface,
                                     ConstView2D P) {
  check_inputs(h_cv, h_xface, h_yface, ConstView2D());
  run_assembly(make_assembly(h_cv, h_xface, h_yface, 0.0), P, false);
  return residual_l2();
}

SolveStats ReynoldsSolver::solve_steady(ConstView2D h_cv, ConstView2D h_xface,
                                        ConstView2D h_yface, View2D P) {
  ProfileRegion region("liftoff::Reynolds::solve_steady");
  return solve_impl(h_cv, h_xface, h_yface, 0.0, false, P);
}

SolveStats ReynoldsSolver::linearized_steady(ConstView2D h_cv, ConstView2D h_xface,
                                             ConstView2D h_yface, View2D P) {
  ProfileRegion region("liftoff::Reynolds::linearized_steady");
  return solve_impl(h_cv, h_xface, h_yface, 0.0, true, P);
}

SolveStats ReynoldsSolver::solve_transient(ConstView2D h_cv, ConstView2D h_xface,
                                           ConstView2D h_yface, const TransientHistory& hist,
                                           View2D P) {
  ProfileRegion region("liftoff::Reynolds::solve_transient");
  LIFTOFF_REQUIRE(hist.dt_s > 0.0 && std::isfinite(hist.dt_s),
                  "ReynoldsSolver::solve_transient: dt must be > 0");
  LIFTOFF_REQUIRE(hist.P_old.extent(0) == static_cast<size_t>(nx_) &&
                      hist.h_old_cv.extent(0) == static_cast<size_t>(nx_),
                  "ReynoldsSolver::solve_transient: history fields missing or mis-sized");
  const double sig = bn_.sigma_t_s;
  ReynoldsSqueezeHistory s;
  s.P1 = hist.P_old;
  s.h1 = hist.h_old_cv;
  s.area = area_;
  s.sold = sold_;
  s.inv_hm = 1.0 / hm_;
  double c0 = 1.0, c1 = 1.0, c2 = 0.0;
  if (hist.scheme == TimeScheme::BDF2) {
    LIFTOFF_REQUIRE(hist.dt_old_s > 0.0 && hist.P_old2.extent(0) == static_cast<size_t>(nx_) &&
                        hist.h_old2_cv.extent(0) == static_cast<size_t>(nx_),
                    "ReynoldsSolver::solve_transient: BDF2 needs dt_old and level n-1");
    const double w = hist.dt_s / hist.dt_old_s;
    c0 = (1.0 + 2.0 * w) / (1.0 + w);
    c1 = 1.0 + w;
    c2 = w * w / (1.0 + w);
    s.P2 = hist.P_old2;
    s.h2 = hist.h_old2_cv;
    s.has2 = true;
  } else {
    s.P2 = hist.P_old;
    s.h2 = hist.h_old_cv;
  }
  s.k1 = sig * c1 / hist.dt_s;
  s.k2 = sig * c2 / hist.dt_s;
  for_nodes("liftoff::Reynolds::squeeze_history", nx_, ny_, s);
  return solve_impl(h_cv, h_xface, h_yface, sig * c0 / hist.dt_s, false, P);
}

SolveStats ReynoldsSolver::solve_impl(ConstView2D h_cv, ConstView2D h_xface, ConstView2D h_yface,
                                      double sq0, bool single_step, View2D P) {
  Kokkos::Timer timer;
  SolveStats st;
  LIFTOFF_REQUIRE(static_cast<int>(P.extent(0)) == nx_ && static_cast<int>(P.extent(1)) == ny_,
                  "ReynoldsSolver: P has the wrong shape");
  check_inputs(h_cv, h_xface, h_yface, P);
  const Assembly asm_kernels = make_assembly(h_cv, h_xface, h_yface, sq0);
  const View2D dP = dP_, Pt = Ptrial_;

  auto residual_at = [&](ConstView2D Pv, bool assemble) {
    run_assembly(asm_kernels, Pv, assemble);
    return residual_l2();
  };

  double r = residual_at(P, true);
  const double r0 = r;
  double r_prev = r;
  st.residual_history.push_back(r);
  int failed_searches = 0;
  for (int it = 1; it <= opt_.max_iterations; ++it) {
    if (!std::isfinite(r)) fail_at_bad_node(P, it - 1, "non-finite residual");
    if (r > opt_.divergence_factor * r0 && r0 > 0.0) {
      std::ostringstream os;
      os << "Reynolds solve diverged: residual " << r << " > " << opt_.divergence_factor
         << " x initial residual " << r0 << " at nonlinear iteration " << it - 1;
      throw Error(os.str());
    }
    // linear solve for the step, to the forcing term of this iteration
    mg_.set_tolerance(single_step ? std::fmax(opt_.linearized_tolerance, opt_.multigrid.tolerance)
                                  : forcing(it, r, r_prev));
    // dP = 0, the linear solve's start: set by the assembly just run (residual_at(P, true)
    // starts every iteration; the line search's residuals do not assemble)
    const LinearSolveReport lr = linear_solve(st);
    const double rho = lr.initial_residual > 0.0 ? lr.final_residual / lr.initial_residual : 0.0;
    st.linear_cycles += lr.cycles;
    st.linear_seconds += lr.seconds;
    st.iterations = it;
    Kokkos::MinMaxScalar<double> limits{};
    reduce_nodes<Kokkos::MinMaxScalar<double>>(
        "liftoff::Reynolds::step_limits", nx_, ny_,
        ReynoldsStepLimits{P, dP, 1.0 - opt_.max_pressure_drop},
        Kokkos::MinMax<double>(limits));
    if (limits.min_val < 0.0) fail_at_bad_node(dP, it, "linear solve returned a non-finite update");
    double alpha = std::fmin(limits.min_val, 1.0);
    const double pmax = limits.max_val;
    // backtracking line search on the residual 2-norm (Armijo on 1/2 |R|^2, for which the
    // Newton step is a descent direction; the norm is summed deterministically)
    double rt = 0.0, dmax = 0.0;
    double trial_min = -1.0;  // min_val of the last trial (ReynoldsUpdate): <= 0 if Pt is bad
    bool accepted = false, small = false;
    for (int k = 0; k <= opt_.max_backtracks; ++k) {
      Kokkos::MinMaxScalar<double> trial{};
      reduce_nodes<Kokkos::MinMaxScalar<double>>("liftoff::Reynolds::update", nx_, ny_,
                                                 ReynoldsUpdate{P, dP, Pt, alpha},
                                                 Kokkos::MinMax<double>(trial));
      dmax = trial.max_val;
      trial_min = trial.min_val;
      if (single_step) {  // the linearised response: the (positivity-limited) step as it is,
        small = accepted = true;  // taken as converged like a quadratic stop (rt: the residual
        rt = r;                   // before the step)
        break;
      }
      small = alpha == 1.0 && (dmax <= opt_.tolerance * pmax ||
                               (quadratic_stop_ && dmax * dmax <= opt_.tolerance * pmax * pmax &&
                                rho * dmax <= opt_.tolerance * pmax));
      if (quadratic_stop_ && it == 1 && k == 0) last_first_step_ = pmax > 0.0 ? dmax / pmax : 0.0;
      if (small && quadratic_stop_) {  // converged: the take-off's steps skip the last residual
        rt = r;                         // (final_residual is then the one before the last step)
        accepted = true;
        break;
      }
      rt = residual_at(Pt, false);
      if (small || rt <= (1.0 - 1e-4 * alpha) * r || !(r > 0.0)) {
        accepted = true;
        break;
      }
      if (k < opt_.max_backtracks) {
        alpha *= 0.5;
        ++st.backtracks;
      }
    }
    failed_searches = accepted ? 0 : failed_searches + 1;
    if (failed_searches >= 3) {
      std::ostringstream os;
      os << "Reynolds solve stagnated: no residual decrease along the step for 3 iterations "
         << "(residual " << r << ", step " << dmax / pmax << ") at nonlinear iteration " << it;
      throw Error(os.str());
    }
    Kokkos::deep_copy(P, Pt);
    st.update_history.push_back(dmax / pmax);
    if (!(trial_min > 0.0)) fail_at_bad_node(P, it, "non-positive or non-finite pressure");
    if (small) {
      st.converged = true;
      r = rt;
      st.residual_history.push_back(r);
      break;
    }
    r_prev = r;
    r = residual_at(P, true);
    st.residual_history.push_back(r);
  }
  st.final_residual = r;
  Kokkos::fence();
  st.seconds = timer.seconds();
  if (!st.converged && opt_.throw_on_nonconvergence) {
    std::ostringstream os;
    os << "Reynolds solve did not converge in " << opt_.max_iterations
       << " nonlinear iterations (residual " << r << ", last step "
       << (st.update_history.empty() ? 0.0 : st.update_history.back()) << ")";
    throw Error(os.str());
  }
  return st;
}

// ------------------------------------------------------------------ air forces

namespace {
// Device copies of one axis: the control-volume centres (or the nodes) and widths (set-up only).
void upload_axis(const Grid1D& g, bool nodes, const std::string& name, View1D& pos, View1D& width) {
  const int n = g.size();
  pos = View1D(name, n);
  width = View1D(name + "_width", n);
  auto hp = Kokkos::create_mirror_view(pos);
  auto hw = Kokkos::create_mirror_view(width);
  for (int i = 0; i < n; ++i) {
    hp(i) = nodes ? g.node_m[i] : g.cv_centre(i);
    hw(i) = g.cv_width(i);
  }
  Kokkos::deep_copy(pos, hp);
  Kokkos::deep_copy(width, hw);
}
}  // namespace

void AirForceReducer::setup(const Grid& grid, double ambient_pressure_Pa) {
  nx_ = grid.nx();
  ny_ = grid.ny();
  pa_ = ambient_pressure_Pa;
  upload_axis(grid.x, false, "liftoff::AirForces::x", x_, wx_);
  upload_axis(grid.y, false, "liftoff::AirForces::y", y_, wy_);
  rows_ = View2D("liftoff::AirForces::rows", ny_, kAfColumns);
  h_rows_ = HostView2D("liftoff::AirForces::rows_host", ny_, kAfColumns);
}

AirForces AirForceReducer::reduce(ConstView2D P, double x_g_m, double y_g_m) const {
  LIFTOFF_REQUIRE(static_cast<int>(P.extent(0)) == nx_ && static_cast<int>(P.extent(1)) == ny_,
                  "AirForceReducer: P has the wrong shape (call setup with the same grid)");
  AirForceRows k{P, x_, y_, wx_, wy_, rows_, pa_, nx_, ny_};
  Kokkos::parallel_for("liftoff::AirForces::rows", RangePolicy(0, AirForceRows::work_items(ny_)), k);
  Kokkos::deep_copy(h_rows_, rows_);
  double s[kAfColumns] = {0, 0, 0, 0, 0};
  for (int j = 0; j < ny_; ++j)
    for (int c = 0; c < kAfColumns; ++c) s[c] += h_rows_(j, c);
  AirForces a;
  a.force_N = s[kAfForce];
  a.positive_force_N = s[kAfPositive];
  a.negative_force_N = s[kAfNegative];
  a.first_moment_x_Nm = s[kAfFirstX];
  a.first_moment_y_Nm = s[kAfFirstY];
  a.pitch_moment_Nm = x_g_m * a.force_N - a.first_moment_x_Nm;
  a.roll_moment_Nm = y_g_m * a.force_N - a.first_moment_y_Nm;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  a.centre_x_m = a.force_N != 0.0 ? a.first_moment_x_Nm / a.force_N : nan;
  a.centre_y_m = a.force_N != 0.0 ? a.first_moment_y_Nm / a.force_N : nan;
  return a;
}

void AirShearReducer::setup(const Grid& grid, const Air& air, double length_m, double width_m) {
  nx_ = grid.nx();
  ny_ = grid.ny();
  pa_ = air.ambient_pressure_Pa;
  mu_ = air.viscosity_Pa_s;
  const double alpha = air.accommodation > 0.0 ? air.accommodation : 1.0;
  slip_ = 2.0 * (2.0 - alpha) / alpha * air.mean_free_path_m;
  L_ = length_m;
  W_ = width_m;
  upload_axis(grid.x, true, "liftoff::AirShear::x", xn_, wx_);
  upload_axis(grid.y, true, "liftoff::AirShear::y", yn_, wy_);
  rows_ = View2D("liftoff::AirShear::rows", ny_, kAsColumns);
  h_rows_ = HostView2D("liftoff::AirShear::rows_host", ny_, kAsColumns);
}

AirShear AirShearReducer::reduce(ConstView2D P, ConstView2D h_xface, ConstView2D h_yface,
                                 const OperatingPoint& op) const {
  LIFTOFF_REQUIRE(static_cast<int>(P.extent(0)) == nx_ && static_cast<int>(P.extent(1)) == ny_ &&
                      static_cast<int>(h_xface.extent(0)) == nx_ + 1 &&
                      static_cast<int>(h_xface.extent(1)) == ny_ &&
                      static_cast<int>(h_yface.extent(0)) == nx_ &&
                      static_cast<int>(h_yface.extent(1)) == ny_ + 1,
                  "AirShearReducer: P or a face spacing has the wrong shape (call setup with the "
                  "same grid)");
  AirShearRows k;
  k.P = P;
  k.hx = h_xface;
  k.hy = h_yface;
  k.xn = xn_;
  k.yn = yn_;
  k.wx = wx_;
  k.wy = wy_;
  k.rows = rows_;
  k.pa = pa_;
  k.mu = mu_;
  k.slip = slip_;
  k.disk = disk_motion(op, L_, W_);
  k.nx = nx_;
  k.ny = ny_;
  Kokkos::parallel_for("liftoff::AirShear::rows", RangePolicy(0, AirShearRows::work_items(ny_)), k);
  Kokkos::deep_copy(h_rows_, rows_);
  AirShear s;
  for (int j = 0; j < ny_; ++j) {
    s.force_x_N += h_rows_(j, kAsForceX);
    s.force_y_N += h_rows_(j, kAsForceY);
  }
  return s;
}

AirForces reduce_air_forces(const Grid& grid, double ambient_pressure_Pa, ConstView2D P,
                            double x_g_m, double y_g_m) {
  AirForceReducer r;
  r.setup(grid, ambient_pressure_Pa);
  return r.reduce(P, x_g_m, y_g_m);
}

}  // namespace liftoff
