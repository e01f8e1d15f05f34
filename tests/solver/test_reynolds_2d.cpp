// 2-D Reynolds solver: bearing numbers from the disk motion, the air-force reduction against
// analytic integrals, symmetry, the wide-slider limit against the 1-D mode, grid convergence,
// transient limits (squeeze film closed form, dt -> infinity), error reporting, and identical
// results with 1 and 2 threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/geometry.hpp"
#include "solver/reynolds.hpp"
#include "tests/test_util.hpp"

namespace liftoff {
namespace {

constexpr double kL = 1.25e-3, kW = 1.0e-3, kHm = 10e-9;

Grid make_grid2(int nx, int ny, double L = kL, double W = kW) {
  Grid g;
  g.x = uniform_grid_1d(nx, L);
  g.y = uniform_grid_1d(ny, W);
  g.length_m = L;
  g.width_m = W;
  return g;
}

struct Spacing {
  View2D cv, xf, yf;
};

/// Spacing fields (m) from a point function h(x, y): CV values at nodes, face values at the
/// face midpoints (exact face means for fields linear along the face).
Spacing make_spacing(const Grid& g, const std::function<double(double, double)>& h) {
  const int nx = g.nx(), ny = g.ny();
  Spacing s{View2D("h_cv", nx, ny), View2D("h_xf", nx + 1, ny), View2D("h_yf", nx, ny + 1)};
  auto c = Kokkos::create_mirror_view(s.cv);
  auto x = Kokkos::create_mirror_view(s.xf);
  auto y = Kokkos::create_mirror_view(s.yf);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) c(i, j) = h(g.x.node_m[i], g.y.node_m[j]);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i <= nx; ++i) x(i, j) = h(g.x.face_m[i], g.y.node_m[j]);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i < nx; ++i) y(i, j) = h(g.x.node_m[i], g.y.face_m[j]);
  Kokkos::deep_copy(s.cv, c);
  Kokkos::deep_copy(s.xf, x);
  Kokkos::deep_copy(s.yf, y);
  return s;
}

/// Tapered-flat slider with pitch: spacing 2 h_m at the leading edge, h_m at the trailing edge.
double tapered_h(double x, double /*y*/) { return kHm * (2.0 - x / kL); }

Case test_case(SlipModel slip) {
  Case c;
  c.air.slip = slip;
  c.reference_height_m = kHm;
  c.numerics.scheme = DiffScheme::PowerLaw;
  c.numerics.reynolds_tolerance = 1e-10;
  return c;
}

std::vector<double> to_host(const View2D& v) {
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), v);
  std::vector<double> out;
  for (size_t j = 0; j < h.extent(1); ++j)
    for (size_t i = 0; i < h.extent(0); ++i) out.push_back(h(i, j));
  return out;
}

// ------------------------------------------------------------ bearing numbers
void bearing_numbers_follow_disk_rotation() {
  OperatingPoint op{0.03, 0.2, 7200.0};
  const double U = 2.0 * M_PI * op.radius_m * op.rpm / 60.0;
  const Vec2 c = disk_velocity(op, kL, kW, 0.5 * kL, 0.5 * kW);
  EXPECT_NEAR(c.x, U * std::cos(op.skew_rad), 1e-12 * U);
  EXPECT_NEAR(c.y, -U * std::sin(op.skew_rad), 1e-12 * U);
  // rigid rotation: at a point displaced by d from the centre the velocity changes by omega x d
  const double omega = 2.0 * M_PI * op.rpm / 60.0;
  const Vec2 p = disk_velocity(op, kL, kW, 0.5 * kL + 1e-4, 0.5 * kW + 2e-4);
  EXPECT_NEAR(p.x - c.x, omega * 2e-4, 1e-9);
  EXPECT_NEAR(p.y - c.y, -omega * 1e-4, 1e-9);
  // toward the OD (+y at zero skew) the disk is faster
  OperatingPoint op0{0.03, 0.0, 7200.0};
  EXPECT_GT(disk_velocity(op0, kL, kW, 0.5 * kL, kW).x, disk_velocity(op0, kL, kW, 0.5 * kL, 0.0).x);

  const Grid g = make_grid2(9, 7);
  Air air;
  const BearingNumbers bn = compute_bearing_numbers(g, air, kHm, op);
  const double scale = 6.0 * air.viscosity_Pa_s * kL / (air.ambient_pressure_Pa * kHm * kHm);
  EXPECT_NEAR(bn.lambda_centre, scale * U, 1e-9 * scale * U);
  EXPECT_NEAR(bn.sigma_t_s, 12.0 * air.viscosity_Pa_s * kL * kL / (air.ambient_pressure_Pa * kHm * kHm),
              1e-12 * bn.sigma_t_s);
  auto lx = Kokkos::create_mirror_view_and_copy(HostSpace(), bn.lambda_xface);
  auto ly = Kokkos::create_mirror_view_and_copy(HostSpace(), bn.lambda_yface);
  // x-face 3 on row 2, y-face 4 on column 5
  const Vec2 vx = disk_velocity(op, kL, kW, g.x.face_m[3], g.y.node_m[2]);
  const Vec2 vy = disk_velocity(op, kL, kW, g.x.node_m[5], g.y.face_m[4]);
  EXPECT_NEAR(lx(3, 2), scale * vx.x, 1e-9 * scale * U);
  EXPECT_NEAR(ly(5, 4), scale * vy.y, 1e-9 * scale * U);
}

// ------------------------------------------------------------ air forces
void air_forces_match_analytic_integrals() {
  const int n = 257;
  const Grid g = make_grid2(n, n);
  const double pa = 101325.0, c = 0.7;
  View2D P("P", n, n);
  auto h = Kokkos::create_mirror_view(P);
  // sign-changing field: P - 1 = c sin(2 pi X) sin(pi Y), X = x/L, Y = y/W
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      h(i, j) = 1.0 + c * std::sin(2 * M_PI * g.x.node_m[i] / kL) * std::sin(M_PI * g.y.node_m[j] / kW);
  Kokkos::deep_copy(P, h);
  const double xg = 0.3 * kL, yg = 0.8 * kW;
  const AirForces f = reduce_air_forces(g, pa, P, xg, yg);
  const double area = kL * kW;
  const double pos = c * pa * area * (1.0 / M_PI) * (2.0 / M_PI);
  EXPECT_NEAR(f.positive_force_N, pos, 1e-3 * pos);
  EXPECT_NEAR(f.negative_force_N, -pos, 1e-3 * pos);
  EXPECT_NEAR(f.force_N, 0.0, 1e-6 * pos);
  // first moment: int sin(2 pi X) X dX = -1/(2 pi)
  const double mx = c * pa * area * kL * (-1.0 / (2 * M_PI)) * (2.0 / M_PI);
  EXPECT_NEAR(f.first_moment_x_Nm, mx, 1e-3 * std::fabs(mx));
  EXPECT_NEAR(f.pitch_moment_Nm, xg * f.force_N - mx, 1e-3 * std::fabs(mx));

  // positive bump: P - 1 = c sin(pi X) sin(pi Y): centre of pressure at the centre,
  // moments about any point = F (x_g - L/2), F (y_g - W/2)
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      h(i, j) = 1.0 + c * std::sin(M_PI * g.x.node_m[i] / kL) * std::sin(M_PI * g.y.node_m[j] / kW);
  Kokkos::deep_copy(P, h);
  const AirForces b = reduce_air_forces(g, pa, P, xg, yg);
  const double F = c * pa * area * 4.0 / (M_PI * M_PI);
  EXPECT_NEAR(b.force_N, F, 1e-4 * F);
  EXPECT_NEAR(b.negative_force_N, 0.0, 1e-12 * F);
  EXPECT_NEAR(b.centre_x_m, 0.5 * kL, 1e-9 * kL);
  EXPECT_NEAR(b.centre_y_m, 0.5 * kW, 1e-9 * kW);
  EXPECT_NEAR(b.pitch_moment_Nm, b.force_N * (xg - 0.5 * kL), 1e-9 * F * kL);
  EXPECT_NEAR(b.roll_moment_Nm, b.force_N * (yg - 0.5 * kW), 1e-9 * F * kW);
}

// ------------------------------------------------------------ steady 2-D
struct Solved {
  std::vector<double> P;
  SolveStats stats;
  AirForces forces;
};

Solved solve_2d(const Grid& g, const Case& c, const OperatingPoint& op,
                const std::function<double(double, double)>& h, ReynoldsOptions opt = {}) {
  ReynoldsSolver s;
  s.setup(g, c, op, opt);
  const Spacing sp = make_spacing(g, h);
  View2D P("P", g.nx(), g.ny());
  Kokkos::deep_copy(P, 1.0);
  Solved out;
  out.stats = s.solve_steady(sp.cv, sp.xf, sp.yf, P);
  out.P = to_host(P);
  out.forces = reduce_air_forces(g, c.air.ambient_pressure_Pa, P, 0.5 * g.length_m, 0.5 * g.width_m);
  return out;
}

void symmetric_slider_gives_symmetric_pressure() {
  // uniform bearing number along x (zero skew, far from the disk centre): a y-symmetric
  // problem, whose discrete solution must be symmetric to round-off
  const Grid g = make_grid2(65, 49);
  ReynoldsSolver s;
  s.setup(g, make_flow_factor(SlipModel::FukuiKaneko, 6.35), uniform_bearing_numbers(g, 800.0, 0.0, 0.0),
          kHm);
  const Spacing sp = make_spacing(g, [](double x, double y) {
    const double yc = y / kW - 0.5;
    return tapered_h(x, y) * (1.0 + 2.0 * yc * yc);  // a camber-like, symmetric profile
  });
  View2D P("P", 65, 49);
  Kokkos::deep_copy(P, 1.0);
  s.solve_steady(sp.cv, sp.xf, sp.yf, P);
  const std::vector<double> Ph = to_host(P);
  const int nx = g.nx(), ny = g.ny();
  double asym = 0.0, pmax = 0.0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      asym = std::fmax(asym, std::fabs(Ph[i + nx * j] - Ph[i + nx * (ny - 1 - j)]));
      pmax = std::fmax(pmax, Ph[i + nx * j]);
    }
  EXPECT_GT(pmax, 1.05);
  EXPECT_LT(asym, 1e-12 * pmax);
}

/// A slider 16 lengths wide, at its centre line, is the infinitely wide slider: compare with
/// the 1-D mode (zero-flux y edges) on the same x grid.
void wide_slider_matches_1d_mode() {
  const int nx = 129;
  const double W = 16.0 * kL;
  Grid g;
  g.x = uniform_grid_1d(nx, kL);
  // y graded toward both edges (where the side leakage lives), coarse in the middle
  std::vector<double> y;
  const int ny = 81;
  for (int j = 0; j < ny; ++j) {
    const double t = static_cast<double>(j) / (ny - 1);
    y.push_back(0.5 * W * (1.0 - std::cos(M_PI * t)));
  }
  y.front() = 0.0;
  y.back() = W;
  g.y = make_grid_1d(y);
  g.length_m = kL;
  g.width_m = W;
  const double lambda = 300.0;
  const FlowFactor ff = make_flow_factor(SlipModel::FukuiKaneko, 63.5e-9 / kHm);
  const Spacing sp = make_spacing(g, tapered_h);
  ReynoldsSolver wide;
  wide.setup(g, ff, uniform_bearing_numbers(g, lambda, 0.0, 0.0), kHm);
  View2D P("P", nx, ny);
  Kokkos::deep_copy(P, 1.0);
  wide.solve_steady(sp.cv, sp.xf, sp.yf, P);
  const std::vector<double> Pw = to_host(P);

  Grid s = g;
  s.y = uniform_grid_1d(3, 0.1 * kL);
  s.width_m = 0.1 * kL;
  const Spacing ss = make_spacing(s, tapered_h);
  ReynoldsOptions o;
  o.y_boundary = YBoundary::ZeroFlux;
  o.linear_solver = LinearSolverKind::Direct;  // 1-D mode (three rows)
  ReynoldsSolver strip;
  strip.setup(s, ff, uniform_bearing_numbers(s, lambda, 0.0, 0.0), kHm, o);
  View2D Ps("Ps", nx, 3);
  Kokkos::deep_copy(Ps, 1.0);
  strip.solve_steady(ss.cv, ss.xf, ss.yf, Ps);
  const std::vector<double> P1 = to_host(Ps);
  double e = 0.0, pmax = 0.0;
  const int jc = ny / 2;
  for (int i = 0; i < nx; ++i) {
    e = std::fmax(e, std::fabs(Pw[i + nx * jc] - P1[i + nx * 1]));
    pmax = std::fmax(pmax, P1[i + nx]);
  }
  EXPECT_GT(pmax, 1.1);
  EXPECT_LT(e, 1e-6) << "centre line of a 16L-wide slider vs the infinitely wide one";
}

/// Air-bearing force converges at second order under grid refinement (power law, moderate
/// bearing number Lambda ~ 110 at the centre, skewed): Richardson estimate from 33^2, 65^2, 129^2.
void force_converges_second_order() {
  const Case c = test_case(SlipModel::FukuiKaneko);
  const OperatingPoint op{0.02, 0.1, 40.0};
  double F[3];
  int k = 0;
  for (int n : {33, 65, 129}) F[k++] = solve_2d(make_grid2(n, n), c, op, tapered_h).forces.force_N;
  const double p = std::log2((F[0] - F[1]) / (F[1] - F[2]));
  EXPECT_GT(F[2], 0.0);
  EXPECT_GE(p, 1.8) << "forces " << F[0] << " " << F[1] << " " << F[2];
}

// ------------------------------------------------------------ transient
/// One implicit-Euler step of a parallel squeeze film in the 1-D mode, linearised: with
/// P = 1 + q, H = H1 uniform, previous H0 and P = 1, q'' - k^2 q = k^2 (H1 - H0)/H1 with
/// k^2 = sigma_t / (H1^2 dt), so q = e (cosh(k (X - 1/2)) / cosh(k/2) - 1), e = (H1 - H0)/H1.
void squeeze_film_closed_form() {
  const int nx = 257;
  Grid g;
  g.x = uniform_grid_1d(nx, kL);
  g.y = uniform_grid_1d(3, 0.1 * kL);
  g.length_m = kL;
  g.width_m = 0.1 * kL;
  const double H0 = 1.0, H1 = 1.0 - 1e-6, sigma = 2.0, dt = 0.05;
  ReynoldsOptions o;
  o.y_boundary = YBoundary::ZeroFlux;
  o.linear_solver = LinearSolverKind::Direct;  // 1-D mode (three rows)
  ReynoldsSolver s;
  s.setup(g, make_flow_factor(SlipModel::Continuum, 0.0), uniform_bearing_numbers(g, 0.0, 0.0, sigma),
          kHm, o);
  const Spacing old = make_spacing(g, [&](double, double) { return H0 * kHm; });
  const Spacing now = make_spacing(g, [&](double, double) { return H1 * kHm; });
  View2D P0("P0", nx, 3), P("P", nx, 3);
  Kokkos::deep_copy(P0, 1.0);
  Kokkos::deep_copy(P, 1.0);
  TransientHistory hist;
  hist.dt_s = dt;
  hist.P_old = P0;
  hist.h_old_cv = old.cv;
  s.solve_transient(now.cv, now.xf, now.yf, hist, P);
  const std::vector<double> Ph = to_host(P);
  const double k = std::sqrt(sigma / (H1 * H1 * dt)), e = (H1 - H0) / H1;
  double err = 0.0, qmax = 0.0;
  for (int i = 0; i < nx; ++i) {
    const double X = g.x.node_m[i] / kL;
    const double q = e * (std::cosh(k * (X - 0.5)) / std::cosh(0.5 * k) - 1.0);
    err = std::fmax(err, std::fabs(Ph[i + nx] - 1.0 - q));
    qmax = std::fmax(qmax, std::fabs(q));
  }
  EXPECT_GT(qmax, 0.5e-6);  // the film is squeezed: pressure rises
  EXPECT_LT(err, 1e-3 * qmax) << "err " << err << " qmax " << qmax;
}

void transient_with_huge_step_is_steady() {
  const Grid g = make_grid2(33, 33);
  const Case c = test_case(SlipModel::FukuiKaneko);
  const OperatingPoint op{0.02, 0.1, 5000.0};
  const Solved steady = solve_2d(g, c, op, tapered_h);
  ReynoldsSolver s;
  s.setup(g, c, op);
  const Spacing sp = make_spacing(g, tapered_h);
  View2D P0("P0", 33, 33), P("P", 33, 33);
  Kokkos::deep_copy(P0, 1.0);
  Kokkos::deep_copy(P, 1.0);
  for (TimeScheme ts : {TimeScheme::ImplicitEuler, TimeScheme::BDF2}) {
    TransientHistory h;
    h.scheme = ts;
    h.dt_s = 1e6;  // sigma_t / dt ~ 1e-8
    h.dt_old_s = 1e6;
    h.P_old = P0;
    h.h_old_cv = sp.cv;
    h.P_old2 = P0;
    h.h_old2_cv = sp.cv;
    Kokkos::deep_copy(P, 1.0);
    s.solve_transient(sp.cv, sp.xf, sp.yf, h, P);
    const std::vector<double> Pt = to_host(P);
    double d = 0.0;
    for (size_t k = 0; k < Pt.size(); ++k) d = std::fmax(d, std::fabs(Pt[k] - steady.P[k]));
    EXPECT_LT(d, 1e-6) << "scheme " << static_cast<int>(ts);
  }
}

/// BDF2 is second order in time, implicit Euler first: a strip whose spacing oscillates,
/// compared at t_end with a fine-step BDF2 solution.
void bdf2_second_order_in_time() {
  const int nx = 33;
  Grid g;
  g.x = uniform_grid_1d(nx, kL);
  g.y = uniform_grid_1d(3, 0.1 * kL);
  g.length_m = kL;
  g.width_m = 0.1 * kL;
  ReynoldsOptions o;
  o.y_boundary = YBoundary::ZeroFlux;
  o.linear_solver = LinearSolverKind::Direct;  // 1-D mode (three rows)
  ReynoldsSolver s;
  s.setup(g, make_flow_factor(SlipModel::Continuum, 0.0), uniform_bearing_numbers(g, 20.0, 0.0, 1.0),
          kHm, o);
  auto hfun = [](double t) {
    return [t](double x, double) { return kHm * (2.0 - x / kL) * (1.0 + 0.2 * std::sin(2 * M_PI * t)); };
  };
  const double t_end = 0.5;
  auto run = [&](TimeScheme ts, int steps) {
    const double dt = t_end / steps;
    View2D Pm("Pm", nx, 3), Pn("Pn", nx, 3), Pp("Pp", nx, 3);
    Spacing hm = make_spacing(g, hfun(0.0)), hn = make_spacing(g, hfun(0.0));
    // start from the steady state at t = 0
    Kokkos::deep_copy(Pn, 1.0);
    s.solve_steady(hn.cv, hn.xf, hn.yf, Pn);
    Kokkos::deep_copy(Pm, Pn);
    for (int k = 1; k <= steps; ++k) {
      const Spacing hp = make_spacing(g, hfun(k * dt));
      TransientHistory h;
      h.dt_s = dt;
      h.P_old = Pn;
      h.h_old_cv = hn.cv;
      if (ts == TimeScheme::BDF2 && k > 1) {
        h.scheme = TimeScheme::BDF2;
        h.dt_old_s = dt;
        h.P_old2 = Pm;
        h.h_old2_cv = hm.cv;
      }
      Kokkos::deep_copy(Pp, Pn);
      s.solve_transient(hp.cv, hp.xf, hp.yf, h, Pp);
      Kokkos::deep_copy(Pm, Pn);
      Kokkos::deep_copy(Pn, Pp);
      hm = hn;
      hn = hp;
    }
    return to_host(Pn);
  };
  const std::vector<double> ref = run(TimeScheme::BDF2, 320);
  auto err = [&](const std::vector<double>& v) {
    double e = 0.0;
    for (size_t k = 0; k < v.size(); ++k) e = std::fmax(e, std::fabs(v[k] - ref[k]));
    return e;
  };
  const double eb1 = err(run(TimeScheme::BDF2, 20)), eb2 = err(run(TimeScheme::BDF2, 40));
  const double ee1 = err(run(TimeScheme::ImplicitEuler, 20)), ee2 = err(run(TimeScheme::ImplicitEuler, 40));
  // (the first BDF2 step is an Euler step: its O(dt^2) local error keeps the global order 2)
  EXPECT_GE(std::log2(eb1 / eb2), 1.8) << eb1 << " " << eb2;
  EXPECT_NEAR(std::log2(ee1 / ee2), 1.0, 0.2) << ee1 << " " << ee2;
  EXPECT_LT(eb2, ee2);
}

// ------------------------------------------------------------ linear solvers
/// The multigrid solves the Newton system of a skewed FK slider (a non-symmetric system) to
/// the Eigen SparseLU answer within 1e-10.
void multigrid_matches_direct() {
  const int nx = 129, ny = 65;
  const Grid g = make_grid2(nx, ny);
  const Case c = test_case(SlipModel::FukuiKaneko);
  const OperatingPoint op{0.025, 0.15, 7200.0};
  auto h = [](double x, double y) { return kHm * (1.0 + 2.0 * (1.0 - x / kL) + 0.3 * y / kW); };
  const Spacing sp = make_spacing(g, h);
  ReynoldsOptions o;
  o.linear_solver = LinearSolverKind::Direct;
  o.max_iterations = 2;
  o.throw_on_nonconvergence = false;
  ReynoldsSolver s;
  s.setup(g, c, op, o);
  View2D P("P", nx, ny);
  Kokkos::deep_copy(P, 1.0);
  s.solve_steady(sp.cv, sp.xf, sp.yf, P);  // last_system(): the second Newton Jacobian
  const Stencil5& A = s.last_system();
  View2D xd("xd", nx, ny), xm("xm", nx, ny);
  DirectSolver d;
  d.setup(nx, ny);
  d.solve(A, xd);
  MultigridOptions mo;
  mo.tolerance = 1e-14;
  mo.max_cycles = 100;
  Multigrid mg;
  mg.setup(nx, ny, mo);
  const MultigridResult r = mg.solve(A, xm);
  const std::vector<double> vd = to_host(xd), vm = to_host(xm);
  double e = 0.0, m = 0.0;
  for (size_t k = 0; k < vd.size(); ++k) {
    e = std::fmax(e, std::fabs(vd[k] - vm[k]));
    m = std::fmax(m, std::fabs(vd[k]));
  }
  EXPECT_GT(m, 0.0);
  EXPECT_LT(e, 1e-10 * m) << "multigrid " << r.cycles << " cycles, factor " << r.convergence_factor;
}

/// The recessed pad (spacing ratio 8:3) on 97 x 81 with FK slip, solved from P = 1.
Solved solve_recessed_pad(ReynoldsOptions opt = {}) {
  const Grid g = make_grid2(97, 81);
  const Case c = test_case(SlipModel::FukuiKaneko);
  const OperatingPoint op{0.025, 0.15, 7200.0};
  auto h = [](double x, double y) {
    return kHm * (1.0 + 2.0 * (1.0 - x / kL) + 0.3 * y / kW + (x < 0.6 * kL && x > 0.3 * kL ? 5.0 : 0.0));
  };
  return solve_2d(g, c, op, h, opt);
}

/// Whatever the linear solver does (multigrid, or SparseLU after a multigrid failure), the
/// Newton iteration ends at the same pressure; here the recessed pad.
void linear_solver_choice_does_not_change_answer() {
  const Solved sm = solve_recessed_pad();  // default: multigrid
  ReynoldsOptions od;
  od.linear_solver = LinearSolverKind::Direct;
  const Solved sd = solve_recessed_pad(od);
  double dp = 0.0;
  for (size_t k = 0; k < sm.P.size(); ++k) dp = std::fmax(dp, std::fabs(sm.P[k] - sd.P[k]));
  EXPECT_LT(dp, 1e-8);
  std::printf("  multigrid path: %d Newton steps, %d cycles, %d SparseLU fallbacks\n",
              sm.stats.iterations, sm.stats.linear_cycles, sm.stats.direct_fallbacks);
}

/// Inexact Newton (ReynoldsOptions::forcing_max, Eisenstat-Walker forcing) ends at the pressure
/// of the exact-step iteration (every linear step to 1e-6) within the nonlinear tolerance's
/// reach, on the recessed pad from P = 1, with fewer multigrid cycles and at most one more Newton
/// step; the later steps tighten, so the last step's linear tolerance is the tight one.
void inexact_newton_same_answer_fewer_cycles() {
  const Solved inexact = solve_recessed_pad();  // default forcing
  ReynoldsOptions fixed;
  fixed.forcing_max = 0.0;
  const Solved exact = solve_recessed_pad(fixed);
  ASSERT_TRUE(inexact.stats.converged && exact.stats.converged);
  double dp = 0.0, pmax = 0.0;
  for (size_t k = 0; k < exact.P.size(); ++k) {
    dp = std::fmax(dp, std::fabs(inexact.P[k] - exact.P[k]));
    pmax = std::fmax(pmax, exact.P[k]);
  }
  std::printf("  forcing: %d Newton steps, %d cycles; every step to 1e-6: %d steps, %d cycles; "
              "max |dP| / max P = %.2e\n",
              inexact.stats.iterations, inexact.stats.linear_cycles, exact.stats.iterations,
              exact.stats.linear_cycles, dp / pmax);
  EXPECT_LT(dp, 1e-8 * pmax);
  EXPECT_LT(inexact.stats.linear_cycles, exact.stats.linear_cycles);
  EXPECT_LE(inexact.stats.iterations, exact.stats.iterations + 1);
}

// ------------------------------------------------------------ the pico sample
/// The CML pico slider (8 rails, 1.6 um base recess, h_m = 5 nm, Lambda ~ 1e6, FK slip with the
/// standard-atmosphere air of its run.dat) at CML Air's converged attitude (6.872 nm,
/// 117.28 urad, -2.17 urad): the air forces must agree with CML Air's (cml-air-pico.md:
/// +3.1368 g / -2.3368 g, min p/p0 - 1 = -0.880). Our uniform 129^2 grid against CML's adapted
/// 193^2 grid: the positive force moves by 4.7% from 129^2 to 257^2 here, so 5% is the grid
/// uncertainty allowed; the sub-ambient minimum is a smooth feature, 1%.
void pico_forces_match_cml_air(const std::string& run, const std::string& rail) {
  const Case c = read_cml(run, rail);
  const int n = 129;
  Grid g;
  g.x = uniform_grid_1d(n, c.slider.length_m);
  g.y = uniform_grid_1d(n, c.slider.width_m);
  g.length_m = c.slider.length_m;
  g.width_m = c.slider.width_m;
  const Clearance cl = build_clearance(c.slider, g, 4);
  Attitude a;
  a.fly_height_m = 6.872e-9;
  a.pitch_rad = 117.28e-6;
  a.roll_rad = -2.17e-6;
  Spacing sp{View2D("h_cv", n, n), View2D("h_xf", n + 1, n), View2D("h_yf", n, n + 1)};
  compute_spacing(cl, a, sp.cv, sp.xf, sp.yf);
  ReynoldsOptions o;
  o.linear_solver = LinearSolverKind::Direct;
  ReynoldsSolver s;
  s.setup(g, c, OperatingPoint{c.disk.radius_m.at(0), c.disk.skew_rad.at(0), c.disk.rpm.at(0)}, o);
  EXPECT_GT(s.bearing_numbers().lambda_centre, 1e5);
  View2D P("P", n, n);
  Kokkos::deep_copy(P, 1.0);
  const SolveStats st = s.solve_steady(sp.cv, sp.xf, sp.yf, P);
  EXPECT_LE(st.iterations, 10) << "Newton iterations from P = 1";
  const AirForces f = reduce_air_forces(g, c.air.ambient_pressure_Pa, P, 0.0, 0.0);
  const double gram = 9.80665e-3;
  EXPECT_NEAR(f.positive_force_N / gram, 3.1368, 0.05 * 3.1368);
  EXPECT_NEAR(f.negative_force_N / gram, -2.3368, 0.05 * 2.3368);
  const std::vector<double> Ph = to_host(P);
  double pmin = 1e9;
  for (double v : Ph) pmin = std::fmin(pmin, v);
  EXPECT_NEAR(pmin - 1.0, -0.880, 0.01 * 0.880);
  std::printf("  pico 129^2: +%.4f g / %.4f g, min p/p0-1 %.4f, %d Newton steps, %.2f s\n",
              f.positive_force_N / gram, f.negative_force_N / gram, pmin - 1.0, st.iterations,
              st.seconds);
}

// ------------------------------------------------------------ face-flux kernel
// The face-flux kernel (host rows: the power law's faces in DoublePair lanes) gives, face by
// face, the same bits as the per-face function, for every flow-factor kind and both
// directions, over values that put the Fukui-Kaneko argument inside and outside its table
// (a lane of each kind in one pair), the Peclet number on both sides of the power law's
// cut-off at 10, both flow directions and odd and even row lengths.
void face_flux_kernel_matches_per_face_function() {
  const int nx = 9, ny = 12;  // y-faces 1..11 (odd count), x-faces 0..11 (even count)
  auto fill = [](View2D v, auto f) {
    auto h = Kokkos::create_mirror_view(v);
    for (int i = 0; i < static_cast<int>(v.extent(0)); ++i)
      for (int j = 0; j < static_cast<int>(v.extent(1)); ++j) h(i, j) = f(i, j);
    Kokkos::deep_copy(v, h);
  };
  auto wave = [](int i, int j, double a, double b) {
    return a + b * std::sin(1.7 * i + 2.3 * j + 0.4 * i * j);
  };
  View2D P("P", nx, ny), hx("hx", nx + 1, ny), hy("hy", nx, ny + 1);
  View2D lx("lx", nx + 1, ny), ly("ly", nx, ny + 1), nlx("nlx", nx + 1, ny), nly("nly", nx, ny + 1);
  View2D gx("gx", nx + 1, ny), gy("gy", nx, ny + 1);
  fill(P, [&](int i, int j) { return wave(i, j, 2.0, 1.5); });
  // spacing (m, scaled by inv_hm = 1e8): 1e-16 m (the FK argument below its table), 5e-10 ..
  // 2e-7 m (Pe from above 10 to far below) and 1e-4 m (above the table)
  fill(hx, [&](int i, int j) { return (i + j) % 5 == 0 ? 1e-16 : 1e-8 * std::exp(wave(i, j, 0.0, 3.0)); });
  fill(hy, [&](int i, int j) { return (i * j) % 7 == 3 ? 1e-4 : 1e-8 * std::exp(wave(j, i, 0.0, 3.0)); });
  fill(lx, [&](int i, int j) { return wave(i, j, 0.0, 300.0); });
  fill(ly, [&](int i, int j) { return wave(j, i, 0.0, 300.0); });
  fill(nlx, [&](int i, int j) { return wave(i, j, 0.03, 0.02); });
  fill(nly, [&](int i, int j) { return wave(j, i, 0.03, 0.02); });
  fill(gx, [&](int i, int j) { return wave(i, j, 1.0, 0.5); });
  fill(gy, [&](int i, int j) { return wave(j, i, 1.0, 0.5); });
  const SlipModel slips[3] = {SlipModel::Continuum, SlipModel::SecondOrder, SlipModel::FukuiKaneko};
  for (SlipModel slip : slips) {
    const FlowFactor ff = make_flow_factor(slip, 0.06);
    for (bool newton : {true, false}) {
      ReynoldsFaceFluxes f;
      f.ff = ff.device;
      f.P = P;
      f.h_xf = hx;
      f.h_yf = hy;
      f.lam_x = lx;
      f.lam_y = ly;
      f.len_x = nlx;
      f.len_y = nly;
      f.geo_x = gx;
      f.geo_y = gy;
      for (View2D* v : {&f.Jx, &f.dLx, &f.dRx}) *v = View2D("Jx", nx + 1, ny);
      for (View2D* v : {&f.Jy, &f.dLy, &f.dRy}) *v = View2D("Jy", nx, ny + 1);
      f.inv_hm = 1e8;
      f.nx = nx;
      f.ny = ny;
      f.scheme = kPowerLaw;
      f.newton = newton;
      with_face_flux_instance(kPowerLaw, ff.device.kind, [&](auto s, auto k) {
        for_nodes("test::face_fluxes", nx + 1, ny + 1,
                  ReynoldsFaceFluxesFor<decltype(s)::value, decltype(k)::value>{f});
      });
      Kokkos::fence();
      auto H = [](const View2D& v) { return Kokkos::create_mirror_view_and_copy(HostSpace(), v); };
      auto hP = H(P), hhx = H(hx), hhy = H(hy), hlx = H(lx), hly = H(ly), hnx = H(nlx), hny = H(nly),
           hgx = H(gx), hgy = H(gy);
      auto hJx = H(f.Jx), hdLx = H(f.dLx), hdRx = H(f.dRx), hJy = H(f.Jy), hdLy = H(f.dLy),
           hdRy = H(f.dRy);
      int faces = 0, out_of_table = 0;
      for (int dir = 0; dir < 2; ++dir)
        for (int i = 0; i <= nx; ++i)
          for (int j = 0; j <= ny; ++j) {
            const bool xf = dir == 0;
            if (xf ? !(i >= 1 && i < nx && j < ny) : !(j >= 1 && j < ny && i < nx)) continue;
            const double PL = xf ? hP(i - 1, j) : hP(i, j - 1), PR = hP(i, j);
            const double h = xf ? hhx(i, j) : hhy(i, j);
            double J, dL, dR;
            reynolds_face_flux(ff.device, kPowerLaw, newton, PL, PR, h * 1e8,
                               xf ? hlx(i, j) : hly(i, j), xf ? hnx(i, j) : hny(i, j),
                               xf ? hgx(i, j) : hgy(i, j), J, dL, dR);
            EXPECT_EQ(J, xf ? hJx(i, j) : hJy(i, j)) << dir << " " << i << " " << j;
            EXPECT_EQ(dL, xf ? hdLx(i, j) : hdLy(i, j)) << dir << " " << i << " " << j;
            EXPECT_EQ(dR, xf ? hdRx(i, j) : hdRy(i, j)) << dir << " " << i << " " << j;
            ++faces;
            out_of_table += h < 1e-15 || h > 1e-5;
          }
      EXPECT_EQ(faces, (nx - 1) * ny + nx * (ny - 1));
      EXPECT_GT(out_of_table, 10);
    }
  }
}

// ------------------------------------------------------------ CML's face rule
// The face flux with CML's rule (kernels/reynolds_stencil.hpp): without slip (Q̂ = 1) and
// without a bearing number it is J = geo P_f ((1 - w) H_lo^3 + w H_hi^3) (P_L - P_R) exactly,
// with the weight w = (H_f - H_lo) / (H_hi - H_lo) that reproduces the mean spacing; with
// second-order slip (Q̂ and d(Q̂ zeta)/dzeta depend on P) the Newton derivatives equal central
// differences of J; with H_lo = H_hi = H_f it is the mean-spacing rule.
void cml_face_rule_flux() {
  const double PL = 3.7, PR = 2.1, Hf = 0.8, Hlo = 0.35, Hhi = 1.4, len = 0.02, geo = 1.7;
  const double w = (Hf - Hlo) / (Hhi - Hlo);
  {
    const FlowFactor ff = make_flow_factor(SlipModel::Continuum, 0.0);
    double J, dL, dR;
    reynolds_face_flux(ff.device, kPowerLaw, true, PL, PR, Hf, 0.0, len, geo, J, dL, dR, true, Hlo,
                       Hhi, w);
    const double Pf = 0.5 * (PL + PR),
                 G = geo * Pf * ((1.0 - w) * Hlo * Hlo * Hlo + w * Hhi * Hhi * Hhi);
    EXPECT_NEAR(J, G * (PL - PR), 1e-14 * std::fabs(G * (PL - PR)));
    // dJ/dP_L = G + (P_L - P_R) dG/dP_L with dG/dP_L = G / (2 P_f)
    EXPECT_NEAR(dL, G + (PL - PR) * G / (2.0 * Pf), 1e-13 * G);
    EXPECT_NEAR(dR, -G + (PL - PR) * G / (2.0 * Pf), 1e-13 * G);
  }
  const FlowFactor ff = make_flow_factor(SlipModel::SecondOrder, 0.7);
  for (int scheme : {kPowerLaw, kExponential, kCentral}) {
    for (double lam : {0.0, 40.0, -25.0}) {
      auto flux = [&](double pl, double pr) {
        double J, dL, dR;
        reynolds_face_flux(ff.device, scheme, true, pl, pr, Hf, lam, len, geo, J, dL, dR, true, Hlo,
                           Hhi, w);
        return J;
      };
      double J, dL, dR;
      reynolds_face_flux(ff.device, scheme, true, PL, PR, Hf, lam, len, geo, J, dL, dR, true, Hlo,
                         Hhi, w);
      const double e = 1e-6;
      const double fdL = (flux(PL + e, PR) - flux(PL - e, PR)) / (2 * e);
      const double fdR = (flux(PL, PR + e) - flux(PL, PR - e)) / (2 * e);
      const double sc = std::fabs(dL) + std::fabs(dR);
      EXPECT_NEAR(dL, fdL, 1e-7 * sc) << "scheme " << scheme << ", lam " << lam;
      EXPECT_NEAR(dR, fdR, 1e-7 * sc) << "scheme " << scheme << ", lam " << lam;
      double Jm, dLm, dRm, Je, dLe, dRe;
      reynolds_face_flux(ff.device, scheme, true, PL, PR, Hf, lam, len, geo, Jm, dLm, dRm);
      reynolds_face_flux(ff.device, scheme, true, PL, PR, Hf, lam, len, geo, Je, dLe, dRe, true, Hf,
                         Hf);
      EXPECT_NEAR(Je, Jm, 1e-14 * (std::fabs(Jm) + dLm));
      EXPECT_NEAR(dLe, dLm, 1e-14 * std::fabs(dLm));
      EXPECT_NEAR(dRe, dRm, 1e-14 * (std::fabs(dRm) + dLm));
      // the weights keep the mean spacing H_f and H^3 is convex (Jensen): more flow
      if (lam == 0.0) EXPECT_GT(J, Jm);
    }
  }
}

// The solver with CML's face rule: zero extremes give the mean-rule pressure (to round-off); a
// spread on the faces changes it; extremes of the wrong shape are refused.
void cml_face_rule_solver() {
  const Grid g = make_grid2(49, 33);
  const int nx = g.nx(), ny = g.ny();
  const Spacing sp = make_spacing(g, tapered_h);
  auto solve = [&](double spread, View2D P) {
    ReynoldsSolver s;
    s.setup(g, make_flow_factor(SlipModel::FukuiKaneko, 6.35),
            uniform_bearing_numbers(g, 900.0, 150.0, 0.0), kHm);
    if (spread >= 0.0) {
      View2D lx("lo_x", nx + 1, ny), hx("hi_x", nx + 1, ny), ly("lo_y", nx, ny + 1),
          hy("hi_y", nx, ny + 1);
      Kokkos::deep_copy(lx, -spread);
      Kokkos::deep_copy(hx, spread);
      Kokkos::deep_copy(ly, -spread);
      Kokkos::deep_copy(hy, spread);
      s.set_face_extremes(lx, hx, ly, hy);
      EXPECT_TRUE(s.face_extremes());
      EXPECT_THROW(s.set_face_extremes(ly, hy, lx, hx), Error);
    }
    Kokkos::deep_copy(P, 1.0);
    s.solve_steady(sp.cv, sp.xf, sp.yf, P);
  };
  View2D Pm("Pm", nx, ny), P0("P0", nx, ny), Ps("Ps", nx, ny);
  solve(-1.0, Pm);
  solve(0.0, P0);
  solve(0.3 * kHm, Ps);
  const std::vector<double> a = to_host(Pm), b = to_host(P0), c = to_host(Ps);
  double pmax = 0.0, d0 = 0.0, ds = 0.0;
  for (size_t k = 0; k < a.size(); ++k) {
    pmax = std::fmax(pmax, a[k]);
    d0 = std::fmax(d0, std::fabs(a[k] - b[k]));
    ds = std::fmax(ds, std::fabs(a[k] - c[k]));
  }
  EXPECT_GT(pmax, 1.2);
  EXPECT_LT(d0, 1e-8 * pmax);  // both solved to the default 1e-10 relative update
  EXPECT_GT(ds, 1e-3 * (pmax - 1.0));
}

// The Newton step's reductions (kernels/reynolds_stencil.hpp) against the per-entry rules they
// replaced, written out here: ReynoldsStepLimits (positivity limit, max |P|), ReynoldsUpdate (trial,
// max |alpha dP|, bad trial entries) and ReynoldsInputBadCount (the solve's input check), on
// rows of odd and even length (the host rows go two entries at a time) with zero, negative,
// NaN and infinite entries in either lane of a pair and in the last column.
void step_reductions_match_per_entry_rules() {
  const double nan = std::nan(""), inf = HUGE_VAL;
  for (const int ny : {12, 13}) {
    const int nx = 7;
    View2D P("P", nx, ny), dP("dP", nx, ny), Pt("Pt", nx, ny);
    auto hP = Kokkos::create_mirror_view(P), hdP = Kokkos::create_mirror_view(dP);
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) {
        hP(i, j) = 1.5 + std::sin(1.3 * i + 0.7 * j);
        hdP(i, j) = 0.8 * std::sin(2.1 * i - 1.1 * j + 0.3 * i * j);
      }
    hdP(2, 3) = 0.0;
    hdP(3, 4) = -0.0;
    hdP(4, ny - 1) = -3.0 * hP(4, ny - 1);  // the limiting entry, in the last column
    // the reference rules: the largest alpha with P + alpha dP >= keep P (-1 for a NaN in dP),
    // max |P|, max |alpha dP| (NaN as 1e308) and whether a trial entry is not positive and finite
    auto reference = [&](double keep, double alpha, double& amin, double& pmax, double& dmax,
                         bool& bad_trial) {
      amin = 1.7976931348623157e308, pmax = -amin, dmax = -amin, bad_trial = false;
      for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
          const double d = hdP(i, j), p = hP(i, j);
          if (d < 0.0) amin = std::fmin(amin, (1.0 - keep) * p / (-d));
          if (std::isnan(d)) amin = -1.0;
          pmax = std::fmax(pmax, std::isnan(p) ? 1e308 : std::fabs(p));
          const double step = alpha * d, t = p + step;
          dmax = std::fmax(dmax, std::isnan(step) ? 1e308 : std::fabs(step));
          if (!(t > 0.0) || !std::isfinite(t)) bad_trial = true;
        }
    };
    for (int variant = 0; variant < 4; ++variant) {
      if (variant == 1) hdP(5, 6) = -1e300;           // a negative trial, and the smallest limit
      if (variant == 2) hdP(1, ny - 1) = nan;         // NaN in the last column
      if (variant == 3) hdP(6, 0) = nan, hP(0, 1) = inf;  // NaN in a pair's first lane, +inf P
      Kokkos::deep_copy(P, hP);
      Kokkos::deep_copy(dP, hdP);
      const double keep = 0.2, alpha = 0.75;
      double amin, pmax, dmax;
      bool bad_trial;
      reference(keep, alpha, amin, pmax, dmax, bad_trial);
      Kokkos::MinMaxScalar<double> lim{}, tr{};
      reduce_nodes<Kokkos::MinMaxScalar<double>>("test::step_limits", nx, ny,
                                                 ReynoldsStepLimits{P, dP, keep},
                                                 Kokkos::MinMax<double>(lim));
      reduce_nodes<Kokkos::MinMaxScalar<double>>("test::update", nx, ny,
                                                 ReynoldsUpdate{P, dP, Pt, alpha},
                                                 Kokkos::MinMax<double>(tr));
      SCOPED_TRACE("ny " + std::to_string(ny) + ", variant " + std::to_string(variant));
      if (amin < 0.0)
        EXPECT_EQ(lim.min_val, -1.0);
      else
        EXPECT_EQ(lim.min_val, amin);  // bit for bit: the same quotient is the min
      EXPECT_EQ(lim.max_val, pmax);
      EXPECT_EQ(tr.max_val, dmax);
      EXPECT_EQ(!(tr.min_val > 0.0), bad_trial);
      auto hPt = Kokkos::create_mirror_view_and_copy(HostSpace(), Pt);
      int differ = 0;
      for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
          const double t = hP(i, j) + alpha * hdP(i, j);
          if (!(std::memcmp(&t, &hPt(i, j), sizeof t) == 0 || (std::isnan(t) && std::isnan(hPt(i, j)))))
            ++differ;
        }
      EXPECT_EQ(differ, 0);
    }

    // the input check: one bad entry per field, at places the host rows treat differently
    View2D hc("hc", nx, ny), hx("hx", nx + 1, ny), hy("hy", nx, ny + 1);
    Kokkos::deep_copy(hc, 1e-8);
    Kokkos::deep_copy(hx, 1e-8);
    Kokkos::deep_copy(hy, 1e-8);
    auto count = [&](ConstView2D Pin, bool with_p) {
      int n = 0;
      reduce_nodes<int>("test::check_inputs", nx + 1, ny + 1,
                        ReynoldsInputBadCount{hc, hx, hy, Pin, nx, ny, with_p}, n);
      return n;
    };
    EXPECT_EQ(count(P, true), 1);  // the +inf in P of variant 3
    EXPECT_EQ(count(ConstView2D(), false), 0);
    Kokkos::deep_copy(Kokkos::subview(hx, nx, ny - 1), -0.0);  // last x-face row, last column
    Kokkos::deep_copy(Kokkos::subview(hy, 0, ny), nan);        // the y-face column j = ny
    Kokkos::deep_copy(Kokkos::subview(hc, nx - 1, 0), -inf);
    Kokkos::deep_copy(Kokkos::subview(hy, 3, 5), inf);
    EXPECT_EQ(count(ConstView2D(), false), 4);
    EXPECT_EQ(count(P, true), 5);
  }
}

// ------------------------------------------------------------ errors
void errors_name_where_and_when() {
  const Grid g = make_grid2(17, 13);
  const Case c = test_case(SlipModel::FukuiKaneko);
  const OperatingPoint op{0.02, 0.0, 5000.0};
  ReynoldsSolver s;
  s.setup(g, c, op);
  // a spacing that touches the disk at x-face (5, 4)
  Spacing sp = make_spacing(g, tapered_h);
  Kokkos::deep_copy(Kokkos::subview(sp.xf, 5, 4), 0.0);
  View2D P("P", 17, 13);
  Kokkos::deep_copy(P, 1.0);
  try {
    s.solve_steady(sp.cv, sp.xf, sp.yf, P);
    ADD_FAILURE() << "zero spacing accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("h_xface(5, 4)"), std::string::npos) << e.what();
  }
  // a NaN in the initial pressure at node (7, 3)
  sp = make_spacing(g, tapered_h);
  Kokkos::deep_copy(Kokkos::subview(P, 7, 3), std::nan(""));
  try {
    s.solve_steady(sp.cv, sp.xf, sp.yf, P);
    ADD_FAILURE() << "NaN pressure accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("(i, j) = (7, 3)"), std::string::npos) << m;
    EXPECT_NE(m.find("x = "), std::string::npos) << m;
    EXPECT_NE(m.find("iteration 0"), std::string::npos) << m;
  }
  // too few iterations: a clear non-convergence error
  ReynoldsOptions o;
  o.max_iterations = 1;
  ReynoldsSolver s1;
  s1.setup(g, c, OperatingPoint{0.02, 0.0, 15000.0}, o);
  Kokkos::deep_copy(P, 1.0);
  try {
    s1.solve_steady(sp.cv, sp.xf, sp.yf, P);
    ADD_FAILURE() << "one Newton step reported convergence";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did not converge in 1"), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------ determinism
/// Writes the solution of a skewed FK slider to $LIFTOFF_DET_OUT (run by thread_determinism).
void determinism_writer() {
  const char* out = std::getenv("LIFTOFF_DET_OUT");
  if (!out) GTEST_SKIP() << "helper for Reynolds2D.SameAnswerOneAndTwoThreads";
  const Grid g = make_grid2(97, 81);
  const Solved s = solve_2d(g, test_case(SlipModel::FukuiKaneko), OperatingPoint{0.025, 0.15, 7200.0},
                            [](double x, double y) {
                              return kHm * (1.0 + 2.0 * (1.0 - x / kL) + 0.3 * y / kW +
                                            (x < 0.6 * kL && x > 0.3 * kL ? 5.0 : 0.0));
                            });
  std::ofstream f(out, std::ios::binary);
  f.write(reinterpret_cast<const char*>(s.P.data()), s.P.size() * sizeof(double));
  const double forces[3] = {s.forces.force_N, s.forces.pitch_moment_Nm, s.forces.roll_moment_Nm};
  f.write(reinterpret_cast<const char*>(forces), sizeof forces);
  f.write(reinterpret_cast<const char*>(s.stats.residual_history.data()),
          s.stats.residual_history.size() * sizeof(double));
}

void thread_determinism() {
  if (std::getenv("LIFTOFF_DET_OUT")) GTEST_SKIP();
  const std::string exe = std::filesystem::read_symlink("/proc/self/exe").string();
  const auto dir = std::filesystem::temp_directory_path();
  std::vector<std::string> data;
  for (int t : {1, 2}) {
    const std::string file = (dir / ("liftoff_det_" + std::to_string(::getpid()) + "_" +
                                     std::to_string(t) + ".bin")).string();
    const std::string cmd = "LIFTOFF_DET_OUT=" + file + " OMP_NUM_THREADS=" + std::to_string(t) +
                            " OMP_PROC_BIND=false '" + exe +
                            "' --gtest_filter=Reynolds2D.DeterminismWriter --kokkos-threads=" +
                            std::to_string(t) + " > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream f(file, std::ios::binary);
    data.emplace_back((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::filesystem::remove(file);
  }
  ASSERT_GT(data[0].size(), 97u * 81u * sizeof(double));
  EXPECT_EQ(data[0].size(), data[1].size());
  EXPECT_TRUE(data[0] == data[1]) << "pressure, forces or residual history differ between 1 and 2 threads";
}

}  // namespace

TEST(Reynolds2D, BearingNumbersFollowDiskRotation) { bearing_numbers_follow_disk_rotation(); }
TEST(Reynolds2D, AirForcesMatchAnalyticIntegrals) { air_forces_match_analytic_integrals(); }
TEST(Reynolds2D, SymmetricSliderSymmetricPressure) { symmetric_slider_gives_symmetric_pressure(); }
TEST(Reynolds2D, WideSliderMatches1DMode) { wide_slider_matches_1d_mode(); }
TEST(Reynolds2D, ForceConvergesSecondOrder) { force_converges_second_order(); }
TEST(Reynolds2D, SqueezeFilmClosedForm) { squeeze_film_closed_form(); }
TEST(Reynolds2D, TransientHugeStepIsSteady) { transient_with_huge_step_is_steady(); }
TEST(Reynolds2D, Bdf2SecondOrderInTime) { bdf2_second_order_in_time(); }
TEST(Reynolds2D, MultigridMatchesDirect) { multigrid_matches_direct(); }
TEST(Reynolds2D, LinearSolverChoiceSameAnswer) { linear_solver_choice_does_not_change_answer(); }
TEST(Reynolds2D, InexactNewtonSameAnswerFewerCycles) { inexact_newton_same_answer_fewer_cycles(); }
TEST(Reynolds2D, PicoForcesMatchCmlAir) {
  LIFTOFF_REQUIRE_SHARED(run, "reference/cml-samples/pico/run.dat");
  LIFTOFF_REQUIRE_SHARED(rail, "reference/cml-samples/pico/rail.dat");
  pico_forces_match_cml_air(run, rail);
}
TEST(Reynolds2D, FaceFluxKernelMatchesPerFaceFunction) { face_flux_kernel_matches_per_face_function(); }
TEST(Reynolds2D, StepReductionsMatchPerEntryRules) { step_reductions_match_per_entry_rules(); }
TEST(Reynolds2D, CmlFaceRuleFlux) { cml_face_rule_flux(); }
TEST(Reynolds2D, CmlFaceRuleSolver) { cml_face_rule_solver(); }
TEST(Reynolds2D, ErrorsNameWhereAndWhen) { errors_name_where_and_when(); }
TEST(Reynolds2D, DeterminismWriter) { determinism_writer(); }
TEST(Reynolds2D, SameAnswerOneAndTwoThreads) { thread_determinism(); }

}  // namespace liftoff
