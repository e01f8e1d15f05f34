// Infinitely wide sliders: the 2-D Reynolds solver in its genuine 1-D mode (zero-flux y edges,
// y-uniform spacing, three rows of nodes) against an independent solution of the 1-D steady
// compressible Reynolds equation computed here by adaptive ODE shooting:
//   Q̂ P H^3 P' - Lambda P H = -C  (the flux, constant),  P(0) = P(1) = 1,
// integrated from X = 1 toward X = 0 (the stable direction at high bearing number) with an
// embedded Dormand–Prince 5(4) pair, C found by safeguarded false position on P(0) = 1.
// The FK reference uses fk_poiseuille_exact (quad-precision closed form) through a piecewise
// Chebyshev interpolant built here, independent of the library's Hermite table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "solver/reynolds.hpp"

namespace liftoff {
namespace {

constexpr double kLength = 1e-3;  // m (only nondimensional numbers matter)
constexpr double kHm = 10e-9;     // m
constexpr double kKappa = 6.35;   // lambda_a / h_m = 63.5 nm / 10 nm

// ------------------------------------------------------------ reference flow factor
struct ChebPiece {
  double a = 0, b = 0;
  std::vector<double> c;
  void fit(double a_, double b_, int n, const std::function<double(double)>& f) {
    a = a_;
    b = b_;
    std::vector<double> fv(n);
    for (int k = 0; k < n; ++k) {
      const double t = std::cos(M_PI * (k + 0.5) / n);
      fv[k] = f(0.5 * (a + b) + 0.5 * (b - a) * t);
    }
    c.assign(n, 0.0);
    for (int j = 0; j < n; ++j) {
      double s = 0.0;
      for (int k = 0; k < n; ++k) s += fv[k] * std::cos(M_PI * j * (k + 0.5) / n);
      c[j] = 2.0 * s / n;
    }
    c[0] *= 0.5;
  }
  double eval(double x) const {
    const double t = (2.0 * x - a - b) / (b - a);
    double b1 = 0.0, b2 = 0.0;
    for (int j = static_cast<int>(c.size()) - 1; j >= 1; --j) {
      const double tmp = 2.0 * t * b1 - b2 + c[j];
      b2 = b1;
      b1 = tmp;
    }
    return t * b1 - b2 + c[0];
  }
};

/// Q̂(zeta) for the reference ODE: continuum, or FK via Chebyshev pieces of Q_P in ln D.
struct RefFlowFactor {
  bool fk = false;
  double D0 = 0.5 * std::sqrt(M_PI) / kKappa;
  std::vector<ChebPiece> pieces;
  explicit RefFlowFactor(bool use_fk) : fk(use_fk) {
    if (!fk) return;
    const double cuts[] = {std::log(1e-2), std::log(0.2), std::log(kFkBlendLow),
                           std::log(kFkBlendHigh), std::log(50.0), std::log(1e3)};
    for (int p = 0; p + 1 < 6; ++p) {
      ChebPiece c;
      c.fit(cuts[p], cuts[p + 1], 40, [](double s) { return fk_poiseuille_exact(std::exp(s)); });
      pieces.push_back(c);
    }
  }
  double qp(double D) const {
    const double s = std::log(D);
    for (const ChebPiece& c : pieces)
      if (s <= c.b) return c.eval(s);
    ADD_FAILURE() << "reference flow factor out of range, D = " << D;
    return NAN;
  }
  double qhat(double zeta) const {
    if (!fk) return 1.0;
    const double D = D0 * zeta;
    return 6.0 * qp(D) / D;
  }
};

// ------------------------------------------------------------ geometry
struct Slider1D {
  std::function<double(double)> H;  // spacing / h_m; steps only at grid nodes
  double step_at = -1.0;            // X of the step (a node of every grid used)
};

Slider1D tapered() { return {[](double x) { return 2.0 - x; }, -1.0}; }
Slider1D stepped() { return {[](double x) { return x < 0.5 ? 2.0 : 1.0; }, 0.5}; }

// ------------------------------------------------------------ ODE reference
/// Integrates P from X = 1 (P = 1) backward to each node; returns P at the nodes (nodes
/// ascending, nodes.back() = 1). Returns false if P leaves (0, 1e6).
bool integrate_backward(const Slider1D& s, const RefFlowFactor& q, double lambda, double C,
                        const std::vector<double>& nodes, std::vector<double>& P, bool& went_low) {
  const int n = static_cast<int>(nodes.size());
  P.assign(n, 0.0);
  P[n - 1] = 1.0;
  double y = 1.0;
  // Dormand–Prince 5(4)
  static const double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  static const double a21 = 1.0 / 5, a31 = 3.0 / 40, a32 = 9.0 / 40, a41 = 44.0 / 45,
                      a42 = -56.0 / 15, a43 = 32.0 / 9, a51 = 19372.0 / 6561,
                      a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729,
                      a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                      a64 = 49.0 / 176, a65 = -5103.0 / 18656, b1 = 35.0 / 384,
                      b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84,
                      e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                      e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
  double h = -1e-6;
  long steps = 0;
  for (int k = n - 1; k >= 1; --k) {
    const double x0 = nodes[k], x1 = nodes[k - 1];
    const double Hmid = s.H(0.5 * (x0 + x1));
    const bool piecewise_const = s.step_at >= 0.0;
    auto f = [&](double x, double p) {
      const double H = piecewise_const ? Hmid : s.H(x);
      return (lambda * p * H - C) / (q.qhat(p * H) * p * H * H * H);
    };
    double x = x0;
    double k1 = f(x, y);
    while (x > x1) {
      if (x + h < x1) h = x1 - x;
      const double y2 = y + h * a21 * k1;
      const double k2 = f(x + c2 * h, y2);
      const double k3 = f(x + c3 * h, y + h * (a31 * k1 + a32 * k2));
      const double k4 = f(x + c4 * h, y + h * (a41 * k1 + a42 * k2 + a43 * k3));
      const double k5 = f(x + c5 * h, y + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4));
      const double k6 = f(x + h, y + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5));
      const double yn = y + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
      const double k7 = f(x + h, yn);
      const double err =
          std::fabs(h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7));
      const double tol = 1e-13 * std::max(1.0, std::fabs(yn));
      if (++steps > 2000000) {
        ADD_FAILURE() << "reference ODE: too many steps, C = " << C << " x = " << x << " h = " << h
                      << " y = " << y << " yn = " << yn << " err = " << err;
        return false;
      }
      if (std::isfinite(yn) && yn < 0.2) {  // far below any pressure of these sliders
        went_low = true;
        return false;
      }
      if (!std::isfinite(yn) || !std::isfinite(err)) {
        if (std::fabs(h) < 1e-14) {
          went_low = true;
          return false;
        }
        h *= 0.25;
        continue;
      }
      if (err <= tol) {
        x += h;
        y = yn;
        k1 = k7;
        if (y > 1e6) {
          went_low = false;
          return false;
        }
      }
      const double fac = err > 0 ? 0.9 * std::pow(tol / err, 0.2) : 5.0;
      h *= std::min(5.0, std::max(0.2, fac));
    }
    P[k - 1] = y;
  }
  return true;
}

/// The reference pressure at the nodes (shooting on the flux constant C).
std::vector<double> reference_solution(const Slider1D& s, bool fk, double lambda,
                                       const std::vector<double>& nodes) {
  const RefFlowFactor q(fk);
  std::vector<double> P;
  auto g = [&](double C) {
    bool low = false;
    if (!integrate_backward(s, q, lambda, C, nodes, P, low)) return low ? -1.0 : 1e6;
    return P[0] - 1.0;
  };
  double lo = 0.0, glo = g(lo);
  double hi = lambda * 2.0 + 1.0, ghi = g(hi);
  while (ghi < 0.0) {
    lo = hi;
    glo = ghi;
    hi *= 2.0;
    ghi = g(hi);
  }
  EXPECT_LT(glo, 0.0);
  // Illinois false position with bisection safeguard
  int side = 0;
  for (int it = 0; it < 200 && (hi - lo) > 1e-15 * hi; ++it) {
    double c = (glo > -1.0 + 1e-12 && ghi < 1e6 - 1) ? (lo * ghi - hi * glo) / (ghi - glo)
                                                     : 0.5 * (lo + hi);
    if (!(c > lo && c < hi)) c = 0.5 * (lo + hi);
    const double gc = g(c);
    if (gc == 0.0) {
      lo = hi = c;
      break;
    }
    if (gc < 0.0) {
      lo = c;
      glo = gc;
      if (side == -1) ghi *= 0.5;
      side = -1;
    } else {
      hi = c;
      ghi = gc;
      if (side == 1) glo *= 0.5;
      side = 1;
    }
  }
  const double C = 0.5 * (lo + hi);
  bool low = false;
  EXPECT_TRUE(integrate_backward(s, q, lambda, C, nodes, P, low));
  EXPECT_NEAR(P[0], 1.0, 1e-9) << "shooting did not close";
  return P;
}

// ------------------------------------------------------------ the solver in 1-D mode
struct Strip {
  Grid grid;
  View2D hcv, hxf, hyf;
};

Strip make_strip(const std::vector<double>& X, const Slider1D& s) {
  std::vector<double> xm(X.size());
  for (size_t k = 0; k < X.size(); ++k) xm[k] = X[k] * kLength;
  xm.back() = kLength;
  Strip st;
  st.grid.x = make_grid_1d(xm);
  st.grid.y = uniform_grid_1d(3, 0.1 * kLength);
  st.grid.length_m = kLength;
  st.grid.width_m = 0.1 * kLength;
  const int nx = st.grid.nx(), ny = st.grid.ny();
  st.hcv = View2D("hcv", nx, ny);
  st.hxf = View2D("hxf", nx + 1, ny);
  st.hyf = View2D("hyf", nx, ny + 1);
  auto hc = Kokkos::create_mirror_view(st.hcv);
  auto hx = Kokkos::create_mirror_view(st.hxf);
  auto hy = Kokkos::create_mirror_view(st.hyf);
  const Grid1D& g = st.grid.x;
  for (int i = 0; i <= nx; ++i) {
    // face spacing: for a step at a node the faces lie on either side, never on the step
    const double xf = g.face_m[i] / kLength;
    for (int j = 0; j < ny; ++j) hx(i, j) = s.H(xf) * kHm;
  }
  for (int i = 0; i < nx; ++i) {
    const double xc = g.node_m[i] / kLength;
    for (int j = 0; j < ny; ++j) hc(i, j) = s.H(xc) * kHm;
    for (int j = 0; j <= ny; ++j) hy(i, j) = s.H(xc) * kHm;
  }
  Kokkos::deep_copy(st.hcv, hc);
  Kokkos::deep_copy(st.hxf, hx);
  Kokkos::deep_copy(st.hyf, hy);
  return st;
}

std::vector<double> uniform_nodes(int n) {
  std::vector<double> X(n);
  for (int k = 0; k < n; ++k) X[k] = static_cast<double>(k) / (n - 1);
  return X;
}

/// Nodes clustered toward the right end of each segment (sinh stretching, factor beta), for the
/// thin layers upstream of the trailing edge and of a step at high bearing number. The segment
/// ends (0, the step, 1) are nodes of every grid.
std::vector<double> clustered_nodes(int n, const std::vector<double>& ends, double beta) {
  const int segments = static_cast<int>(ends.size()) - 1;
  const int m = (n - 1) / segments;
  std::vector<double> X{0.0};
  for (int s = 0; s < segments; ++s) {
    const double a = ends[s], b = ends[s + 1];
    for (int k = 1; k <= m; ++k) {
      const double t = 1.0 - static_cast<double>(k) / m;
      X.push_back(k == m ? b : b - (b - a) * std::sinh(beta * t) / std::sinh(beta));
    }
  }
  return X;
}

struct NumResult {
  std::vector<double> P;  // row j = 1
  SolveStats stats;
};

NumResult solve_strip(const Strip& st, SlipModel slip, double lambda, DiffScheme scheme,
                      NonlinearMethod method = NonlinearMethod::Newton) {
  ReynoldsOptions opt;
  opt.scheme = scheme;
  opt.method = method;
  opt.y_boundary = YBoundary::ZeroFlux;
  opt.max_iterations = 400;
  opt.linear_solver = LinearSolverKind::Direct;  // three rows: the 1-D mode needs no multigrid
  ReynoldsSolver s;
  s.setup(st.grid, make_flow_factor(slip, kKappa), uniform_bearing_numbers(st.grid, lambda, 0.0, 0.0),
          kHm, opt);
  View2D P("P", st.grid.nx(), st.grid.ny());
  Kokkos::deep_copy(P, 1.0);
  NumResult r;
  r.stats = s.solve_steady(st.hcv, st.hxf, st.hyf, P);
  if (getenv("LIFTOFF_TEST_VERBOSE")) {
    std::printf("    backtracks %d; residuals:", r.stats.backtracks);
    for (double v : r.stats.residual_history) std::printf(" %.2e", v);
    std::printf("\n");
  }
  auto hP = Kokkos::create_mirror_view_and_copy(HostSpace(), P);
  r.P.resize(st.grid.nx());
  for (int i = 0; i < st.grid.nx(); ++i) {
    r.P[i] = hP(i, 1);
    // y-independence of the 1-D mode (rows 0 and 2 are half cells with the same equation)
    EXPECT_NEAR(hP(i, 0), hP(i, 1), 1e-12 * hP(i, 1));
    EXPECT_NEAR(hP(i, 2), hP(i, 1), 1e-12 * hP(i, 1));
  }
  return r;
}

double max_error(const std::vector<double>& a, const std::vector<double>& b, int* where = nullptr) {
  double e = 0.0;
  for (size_t k = 0; k < a.size(); ++k)
    if (std::fabs(a[k] - b[k]) > e) {
      e = std::fabs(a[k] - b[k]);
      if (where) *where = static_cast<int>(k);
    }
  return e;
}

struct Case1D {
  const char* name;
  Slider1D slider;
  SlipModel slip;
  double lambda;
  double beta;  // 0: uniform grid; > 0: clustered toward the trailing edge (and the step)
};

std::vector<double> nodes_for(const Case1D& c, int n) {
  if (c.beta <= 0.0) return uniform_nodes(n);
  if (c.slider.step_at > 0.0) return clustered_nodes(n, {0.0, c.slider.step_at, 1.0}, c.beta);
  return clustered_nodes(n, {0.0, 1.0}, c.beta);
}

double order(const std::vector<double>& e) { return std::log2(e[0] / e[2]) / 2.0; }

// Uniform grids for Lambda <= 100; at Lambda = 1e4 the layers upstream of the trailing edge
// and of the step are ~1e-4 thick, so the grid is clustered there (sinh stretching, beta = 9:
// smallest cell 2e-6 of the length on 513 nodes), as one clusters a CML grid.
const Case1D kCases[] = {
    {"tapered", tapered(), SlipModel::Continuum, 1.0, 0.0},
    {"tapered", tapered(), SlipModel::Continuum, 100.0, 0.0},
    {"tapered", tapered(), SlipModel::Continuum, 1e4, 9.0},
    {"tapered", tapered(), SlipModel::FukuiKaneko, 1.0, 0.0},
    {"tapered", tapered(), SlipModel::FukuiKaneko, 100.0, 0.0},
    {"tapered", tapered(), SlipModel::FukuiKaneko, 1e4, 9.0},
    {"step", stepped(), SlipModel::Continuum, 1.0, 0.0},
    {"step", stepped(), SlipModel::Continuum, 100.0, 0.0},
    {"step", stepped(), SlipModel::Continuum, 1e4, 9.0},
    {"step", stepped(), SlipModel::FukuiKaneko, 1.0, 0.0},
    {"step", stepped(), SlipModel::FukuiKaneko, 100.0, 0.0},
    {"step", stepped(), SlipModel::FukuiKaneko, 1e4, 9.0},
};
constexpr int kNumCases = sizeof(kCases) / sizeof(kCases[0]);
const int kSizes[3] = {129, 257, 513};

/// Reference solutions, computed once per case and grid (the shooting dominates the run time).
const std::vector<double>& reference(int c, int g) {
  static std::vector<std::vector<double>> cache(kNumCases * 3);
  std::vector<double>& r = cache[c * 3 + g];
  if (r.empty())
    r = reference_solution(kCases[c].slider, kCases[c].slip == SlipModel::FukuiKaneko,
                           kCases[c].lambda, nodes_for(kCases[c], kSizes[g]));
  return r;
}

/// Max nodal error on 129, 257, 513 nodes.
std::vector<double> errors_for(int ci, DiffScheme scheme) {
  const Case1D& c = kCases[ci];
  std::vector<double> e;
  for (int g = 0; g < 3; ++g) {
    const std::vector<double> X = nodes_for(c, kSizes[g]);
    const std::vector<double>& ref = reference(ci, g);
    const NumResult r = solve_strip(make_strip(X, c.slider), c.slip, c.lambda, scheme);
    int at = 0;
    e.push_back(max_error(r.P, ref, &at));
    std::printf("  %-7s %-3s Lambda %5.0f %s n %3d: max error %.2e at X = %.5f (%d Newton it)\n",
                c.name, c.slip == SlipModel::FukuiKaneko ? "FK" : "con", c.lambda,
                scheme == DiffScheme::Central ? "central " : "powerlaw", kSizes[g], e.back(), X[at],
                r.stats.iterations);
  }
  return e;
}

/// Central differences: second order everywhere (on the clustered grid at Lambda = 1e4).
void central_case(int ci) {
  const std::vector<double> e = errors_for(ci, DiffScheme::Central);
  EXPECT_LT(e[2], 1e-3) << "max error on 513 nodes";
  // (errors at round-off level, as for the FK step at Lambda = 1, have no order to observe)
  if (e[2] > 1e-11) EXPECT_GE(order(e), 1.8) << "observed order 129 -> 513";
}

/// Power law (the default): second order where the cell Peclet number is moderate (uniform
/// grids, Lambda <= 100); at Lambda = 1e4 the coarse cells away from the layers have cell
/// Peclet numbers ~100 where the power law is upwinding, so it is first order there.
void power_law_case(int ci) {
  const std::vector<double> e = errors_for(ci, DiffScheme::PowerLaw);
  if (kCases[ci].lambda <= 100.0) {
    EXPECT_LT(e[2], 1e-3) << "max error on 513 nodes";
    if (e[2] > 1e-11) EXPECT_GE(order(e), 1.8) << "observed order 129 -> 513";
  } else {
    EXPECT_LT(e[2], 1e-2) << "max error on 513 nodes";
    EXPECT_GE(order(e), 0.9) << "observed order 129 -> 513";
  }
}

// ------------------------------------------------------------ limits
/// Incompressible limit: (P - 1)/Lambda -> p1 with d/dX(H^3 p1') = dH/dX, p1(0) = p1(1) = 0,
/// whose closed form for the linear slider H = a + b X is
/// p1 = -1/(b H) + 1/(b H0) + c (1/(2 b H0^2) - 1/(2 b H^2)),  c = -2 H0 H1 / (H0 + H1).
void incompressible_limit() {
  const double H0 = 2.0, H1 = 1.0, b = H1 - H0;
  const Slider1D s{[=](double x) { return H0 + b * x; }, -1.0};
  const double lambda = 1e-4;
  const std::vector<double> X = uniform_nodes(257);
  const NumResult r = solve_strip(make_strip(X, s), SlipModel::Continuum, lambda, DiffScheme::PowerLaw);
  const double c = -2.0 * H0 * H1 / (H0 + H1);
  double emax = 0.0, pmax = 0.0;
  for (size_t k = 0; k < X.size(); ++k) {
    const double H = H0 + b * X[k];
    const double p1 = -1.0 / (b * H) + 1.0 / (b * H0) + c * (1.0 / (2 * b * H0 * H0) - 1.0 / (2 * b * H * H));
    emax = std::max(emax, std::fabs((r.P[k] - 1.0) / lambda - p1));
    pmax = std::max(pmax, std::fabs(p1));
  }
  EXPECT_GT(pmax, 0.01);  // p1 is not trivially small (max 0.042 for this slider)
  // O(Lambda) compressibility (1e-4 relative) plus O(dx^2) discretisation (~1e-5)
  EXPECT_LT(emax, 1e-3 * pmax) << "max |(P-1)/Lambda - p1| = " << emax << ", max p1 = " << pmax;
}

/// Continuum limit of every slip model: the difference to the continuum solution vanishes
/// linearly with lambda_a / h_m.
void continuum_limit() {
  const std::vector<double> X = uniform_nodes(129);
  const Slider1D s = tapered();
  const Strip st = make_strip(X, s);
  auto solve = [&](SlipModel m, double kappa) {
    ReynoldsOptions opt;
    opt.y_boundary = YBoundary::ZeroFlux;
    opt.linear_solver = LinearSolverKind::Direct;
    ReynoldsSolver rs;
    rs.setup(st.grid, make_flow_factor(m, kappa), uniform_bearing_numbers(st.grid, 50.0, 0.0, 0.0),
             kHm, opt);
    View2D P("P", st.grid.nx(), st.grid.ny());
    Kokkos::deep_copy(P, 1.0);
    rs.solve_steady(st.hcv, st.hxf, st.hyf, P);
    auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), P);
    std::vector<double> v(X.size());
    for (size_t k = 0; k < X.size(); ++k) v[k] = h(k, 1);
    return v;
  };
  const std::vector<double> con = solve(SlipModel::Continuum, 0.0);
  for (SlipModel m : {SlipModel::FirstOrder, SlipModel::SecondOrder, SlipModel::FukuiKaneko,
                      SlipModel::UserPolynomial}) {
    const double d1 = max_error(solve(m, 1e-4), con);
    const double d2 = max_error(solve(m, 1e-5), con);
    EXPECT_LT(d2, 1e-4) << "model " << static_cast<int>(m);
    EXPECT_GT(d1, 0.0);
    EXPECT_NEAR(d1 / d2, 10.0, 1.0) << "model " << static_cast<int>(m) << ": " << d1 << " " << d2;
  }
}

/// Newton and Picard reach the same discrete solution; Newton converges quadratically.
void newton_and_picard_agree() {
  const std::vector<double> X = uniform_nodes(257);
  const Strip st = make_strip(X, stepped());
  const NumResult n = solve_strip(st, SlipModel::FukuiKaneko, 100.0, DiffScheme::PowerLaw,
                                  NonlinearMethod::Newton);
  const NumResult p = solve_strip(st, SlipModel::FukuiKaneko, 100.0, DiffScheme::PowerLaw,
                                  NonlinearMethod::Picard);
  EXPECT_LT(max_error(n.P, p.P), 1e-8);
  EXPECT_LE(n.stats.iterations, 8);
  EXPECT_GT(p.stats.iterations, n.stats.iterations);
  // quadratic convergence: once in the basin, each residual is below C r^2 of the previous
  const std::vector<double>& r = n.stats.residual_history;
  ASSERT_GE(r.size(), 4u);
  const size_t k = r.size() - 2;  // the last two full steps before the converged one
  EXPECT_LT(r[k], 10.0 * r[k - 1] * r[k - 1] / r[0] + 1e-13 * r[0])
      << r[k - 1] << " -> " << r[k];
}

}  // namespace

TEST(Reynolds1D, CentralTaperedContinuum) { for (int c : {0, 1, 2}) central_case(c); }
TEST(Reynolds1D, CentralTaperedFK) { for (int c : {3, 4, 5}) central_case(c); }
TEST(Reynolds1D, CentralStepContinuum) { for (int c : {6, 7, 8}) central_case(c); }
TEST(Reynolds1D, CentralStepFK) { for (int c : {9, 10, 11}) central_case(c); }
TEST(Reynolds1D, PowerLawTapered) { for (int c : {0, 1, 2, 3, 4, 5}) power_law_case(c); }
TEST(Reynolds1D, PowerLawStep) { for (int c : {6, 7, 8, 9, 10, 11}) power_law_case(c); }
TEST(Reynolds1D, IncompressibleLimit) { incompressible_limit(); }
TEST(Reynolds1D, ContinuumLimitOfSlipModels) { continuum_limit(); }
TEST(Reynolds1D, NewtonAndPicardAgree) { newton_and_picard_agree(); }

}  // namespace liftoff
