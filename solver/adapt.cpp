// Pressure-adapted grids and the fly-height runs that use them (solver/adapt.hpp).
#include "solver/adapt.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "solver/error.hpp"

namespace liftoff {

namespace {

// Density samples per grid interval for the equidistribution. The smoothed density varies on
// the scale extent / decay, far above the sample spacing for any usable decay.
constexpr int kSamplesPerCell = 16;

// Loose equilibrium tolerance of the intermediate solve ("the approximate fly height").
constexpr double kLooseTolerance = 1e-2;

// Exponential-kernel smoothing: sum_k w[k] exp(-rate |s - at[k]|) at the sorted samples s for
// weights w[k] at sorted positions at[k], in linear time (one forward and one backward sweep
// carrying the decayed running sums).
std::vector<double> smoothed_density(const std::vector<double>& s, const std::vector<double>& at,
                                     const std::vector<double>& w, double rate) {
  const size_t m = s.size(), n = at.size();
  std::vector<double> fwd(m, 0.0), out(m, 0.0);
  double v = 0.0, pos = 0.0;
  size_t k = 0;
  for (size_t i = 0; i < m; ++i) {
    while (k < n && at[k] <= s[i]) {
      v = v * std::exp(-rate * (at[k] - pos)) + w[k];
      pos = at[k];
      ++k;
    }
    fwd[i] = v * std::exp(-rate * (s[i] - pos));
  }
  v = 0.0;
  pos = s.empty() ? 0.0 : s.back();
  long kb = static_cast<long>(n) - 1;
  for (long i = static_cast<long>(m) - 1; i >= 0; --i) {
    while (kb >= 0 && at[kb] > s[i]) {
      v = v * std::exp(-rate * (pos - at[kb])) + w[kb];
      pos = at[kb];
      --kb;
    }
    out[i] = fwd[i] + v * std::exp(-rate * (pos - s[i]));
  }
  return out;
}

// Raw density of one axis from a node field f on grid g: |df/dx| on each interval of the axis,
// combined across the other axis (width-weighted sum or maximum).
void raw_gradient(const Grid& g, const HostView2D& f, int axis, bool use_max,
                  std::vector<double>& at, std::vector<double>& raw) {
  const Grid1D& along = axis == 0 ? g.x : g.y;
  const Grid1D& across = axis == 0 ? g.y : g.x;
  const int n = along.size(), m = across.size();
  at.assign(n - 1, 0.0);
  raw.assign(n - 1, 0.0);
  for (int k = 0; k + 1 < n; ++k) {
    const double dx = along.node_m[k + 1] - along.node_m[k];
    at[k] = 0.5 * (along.node_m[k] + along.node_m[k + 1]);
    double acc = 0.0;
    for (int l = 0; l < m; ++l) {
      const double df = axis == 0 ? f(k + 1, l) - f(k, l) : f(l, k + 1) - f(l, k);
      const double gr = std::fabs(df) / dx;
      if (use_max)
        acc = std::max(acc, gr);
      else
        acc += gr * across.cv_width(l);
    }
    raw[k] = std::isfinite(acc) ? acc : 0.0;
  }
}

// The controls both rules need: difmax >= 1 and decay >= 0, finite (InputError naming them).
void check_controls(const AxisAdaptation& a) {
  if (!(a.difmax >= 1.0) || !std::isfinite(a.difmax))
    throw InputError("", 0, "difmax", "must be >= 1, got " + std::to_string(a.difmax));
  if (!(a.decay >= 0.0) || !std::isfinite(a.decay))
    throw InputError("", 0, "decay", "must be >= 0, got " + std::to_string(a.decay));
}

// The controls of axis 0 (x) or 1 (y) from the grid spec: x may adapt to the spacing (a cap
// instead of a floor); y regions are relative to the maximum, and y may be symmetric (liftoff's
// rule only).
AxisAdaptation axis_controls(const GridSpec& spec, int axis) {
  AxisAdaptation a;
  a.difmax = axis == 0 ? spec.difmax_x : spec.difmax_y;
  a.decay = axis == 0 ? spec.decay_x : spec.decay_y;
  a.use_max = (axis == 0 ? spec.ipmax_x : spec.ipmax_y) == 1;
  a.regions = axis == 0 ? spec.x_regions : spec.y_regions;
  a.cap = axis == 0 && spec.adapt_mode_x == 0;
  a.regions_relative_to_max = axis == 1;
  a.symmetric = axis == 1 && spec.symmetric_y;
  return a;
}

// build() for one axis, with an InputError's field renamed to numerics.grid.<field>_x (or _y).
template <class Build>
Grid1D named_axis(int axis, Build&& build) {
  try {
    return build();
  } catch (const InputError& e) {
    throw InputError(e.file(), e.line(),
                     "numerics.grid." + e.field() + (axis == 0 ? "_x" : "_y"), e.message());
  }
}

// n nodes on [0, extent] that split the integral of the density d (sampled at the sorted
// positions s, s.front() = 0, s.back() = extent, linear between samples) into equal parts: the
// cumulative trapezoid integral is inverted exactly on each piece (a quadratic).
std::vector<double> equidistribute(const std::vector<double>& s, const std::vector<double>& d,
                                   int n, double extent_m) {
  const int ms = static_cast<int>(s.size()) - 1;
  std::vector<double> cum(ms + 1, 0.0);
  for (int i = 1; i <= ms; ++i) cum[i] = cum[i - 1] + 0.5 * (d[i - 1] + d[i]) * (s[i] - s[i - 1]);
  const double total = cum[ms];
  std::vector<double> x(n);
  x[0] = 0.0;
  x[n - 1] = extent_m;
  int seg = 0;
  for (int j = 1; j + 1 < n; ++j) {
    const double target = total * static_cast<double>(j) / (n - 1);
    while (seg + 1 < ms && cum[seg + 1] < target) ++seg;
    // Inside [s_seg, s_seg+1] the density is linear: solve the quadratic for the position.
    const double h = s[seg + 1] - s[seg], d0 = d[seg], d1 = d[seg + 1];
    const double need = target - cum[seg];
    const double slope = (d1 - d0) / h;
    double t;
    if (std::fabs(slope) * h < 1e-12 * (d0 + d1))
      t = need / d0;
    else
      t = (-d0 + std::sqrt(std::max(0.0, d0 * d0 + 2.0 * slope * need))) / slope;
    x[j] = s[seg] + std::clamp(t, 0.0, h);
  }
  return x;
}

// ---- CML Air's rule (docs/grid-adaptation.md, "CML's rule")

// Samples of the density on the axis for the smoothing: uniform, as many as CML takes.
constexpr int kCmlSamples = 1001;

// Raw density at every node of one axis, in units of the slider length L: the change of the
// node field f across the cell below the node (above it at the first node), combined over the
// interior lines across the axis (eps + sum, or max(eps, max)), divided by the span of the
// node's two cells (its one cell at the ends).
std::vector<double> cml_node_density(const Grid& g, const HostView2D& f, int axis, bool use_max,
                                     double eps, double L) {
  const Grid1D& along = axis == 0 ? g.x : g.y;
  const int n = along.size(), m = axis == 0 ? g.ny() : g.nx();
  std::vector<double> d(n, 0.0);
  for (int i = 0; i < n; ++i) {
    const int lo = i == 0 ? 0 : i - 1, hi = i == 0 ? 1 : i;
    double acc = use_max ? 0.0 : eps;
    for (int l = 1; l + 1 < m; ++l) {
      const double df = std::fabs(axis == 0 ? f(hi, l) - f(lo, l) : f(l, hi) - f(l, lo));
      acc = use_max ? std::max(acc, df) : acc + df;
    }
    if (use_max) acc = std::max(acc, eps);
    const int a = std::max(0, i - 1), b = std::min(n - 1, i + 1);
    const double span = (along.node_m[b] - along.node_m[a]) / L;
    d[i] = std::isfinite(acc) && span > 0.0 ? acc / span : 0.0;
  }
  return d;
}

// Moves nodes onto the control points c (sorted, c.front() = 0, c.back() = x.back()): for each
// interior point in turn the nearer of the two nodes around it is put on it, but at least the
// node after the last one placed and at most the one that leaves a node for every later point;
// the nodes between two placed nodes are stretched linearly from their positions. Nothing moves
// when there are more points than nodes.
void snap_nodes(std::vector<double>& x, const std::vector<double>& c) {
  const int n = static_cast<int>(x.size()), K = static_cast<int>(c.size());
  if (K < 2 || K > n) return;
  std::vector<int> idx(K);
  idx[0] = 0;
  idx[K - 1] = n - 1;
  int last = 0;
  for (int i = 1; i + 1 < K; ++i) {
    const int k = static_cast<int>(std::lower_bound(x.begin(), x.end(), c[i]) - x.begin());
    int pick = k;
    if (k > 0 && (k >= n || c[i] - x[k - 1] <= x[k] - c[i])) pick = k - 1;
    pick = std::min(std::max(pick, last + 1), n - 1 - (K - 1 - i));
    idx[i] = last = pick;
  }
  const std::vector<double> old = x;
  for (int i = 0; i + 1 < K; ++i) {
    const int a = idx[i], b = idx[i + 1];
    const double scale = (c[i + 1] - c[i]) / (old[b] - old[a]);
    for (int k = a; k <= b; ++k) x[k] = c[i] + (old[k] - old[a]) * scale;
  }
}

// CML's rule along one axis: raw node densities d (cml_node_density) at the old nodes,
// limited (floor max(1e-3, max d) / difmax, or the cap min d * difmax in spacing mode), raised
// inside refinement regions, sampled linearly at kCmlSamples uniform points, smoothed by the
// kernel sum D_k = sum_j d_j exp(-decay |s_k - s_j|) (s in units of L), equidistributed, and
// snapped to the control points.
Grid1D cml_adapt_axis(const Grid1D& old, double extent_m, double L, std::vector<double> d,
                      const AxisAdaptation& a, const std::vector<double>& controls_m) {
  const int n = old.size();
  check_controls(a);
  const double dmax = std::max(1e-3, *std::max_element(d.begin(), d.end()));
  const double dmin = *std::min_element(d.begin(), d.end());
  for (double& v : d) v = a.cap ? std::min(v, dmin * a.difmax) : std::max(v, dmax / a.difmax);
  for (const RefineRegion& r : a.regions) {
    const double level = a.regions_relative_to_max ? r.amount * dmax : r.amount * a.difmax * dmin;
    for (int i = 0; i < n; ++i)
      if (old.node_m[i] > r.lower_m && old.node_m[i] < r.upper_m) d[i] = std::max(d[i], level);
  }
  const double ext = extent_m / L;
  std::vector<double> s(kCmlSamples), ds(kCmlSamples);
  int k = 0;
  for (int q = 0; q < kCmlSamples; ++q) {
    s[q] = ext * static_cast<double>(q) / (kCmlSamples - 1);
    while (k + 2 < n && old.node_m[k + 1] / L < s[q]) ++k;
    const double x0 = old.node_m[k] / L, x1 = old.node_m[k + 1] / L;
    const double t = std::clamp((s[q] - x0) / (x1 - x0), 0.0, 1.0);
    ds[q] = d[k] + t * (d[k + 1] - d[k]);
  }
  const std::vector<double> D = smoothed_density(s, s, ds, a.decay);
  if (!(*std::max_element(D.begin(), D.end()) > 0.0)) return uniform_grid_1d(n, extent_m);
  std::vector<double> x = equidistribute(s, D, n, ext);
  for (double& v : x) v *= L;
  x.back() = extent_m;
  snap_nodes(x, controls_m);
  return make_grid_1d(std::move(x));
}

// CML's control points of one axis: the ends, every rail vertex coordinate strictly inside,
// and (x only) the taper end; sorted, a point within 1e-3 L of the last kept one dropped.
std::vector<double> cml_control_points(const Slider& sl, int axis, double extent_m, double L) {
  std::vector<double> v;
  for (const Rail& r : sl.rails)
    for (const Vec2& p : r.vertices_m) {
      const double c = axis == 0 ? p.x : p.y;
      if (c > 0.0 && c < extent_m) v.push_back(c);
    }
  if (axis == 0 && sl.taper_length_m > 0.0 && sl.taper_length_m < extent_m)
    v.push_back(sl.taper_length_m);
  std::sort(v.begin(), v.end());
  std::vector<double> out{0.0};
  for (double c : v)
    if (c - out.back() > 1e-3 * L && extent_m - c > 1e-3 * L) out.push_back(c);
  out.push_back(extent_m);
  return out;
}

}  // namespace

Grid1D adapt_axis(int n, double extent_m, const std::vector<double>& at_m,
                  const std::vector<double>& raw, const AxisAdaptation& a) {
  if (n < 3) throw InputError("", 0, "grid.n", "needs at least 3 nodes, got " + std::to_string(n));
  check_controls(a);
  if (at_m.size() != raw.size())
    throw Error("adapt_axis: " + std::to_string(at_m.size()) + " positions for " +
                std::to_string(raw.size()) + " values");
  const int ms = kSamplesPerCell * (n - 1);
  std::vector<double> s(ms + 1);
  for (int i = 0; i <= ms; ++i) s[i] = extent_m * static_cast<double>(i) / ms;
  // Each interval's weight: the square root of its gradient times its length (the kernel sum
  // is then a smoothed density independent of how the old grid was spaced).
  std::vector<double> rw(raw.size());
  for (size_t k = 0; k < raw.size(); ++k) {
    const double lo = k == 0 ? 0.0 : 0.5 * (at_m[k - 1] + at_m[k]);
    const double hi = k + 1 == raw.size() ? extent_m : 0.5 * (at_m[k] + at_m[k + 1]);
    rw[k] = std::sqrt(std::max(0.0, raw[k])) * (hi - lo);
  }
  std::vector<double> d = smoothed_density(s, at_m, rw, a.decay / extent_m);
  if (a.symmetric)
    for (int i = 0; i <= ms / 2; ++i) d[i] = d[ms - i] = std::max(d[i], d[ms - i]);
  const double dmax = *std::max_element(d.begin(), d.end());
  if (!(dmax > 0.0) || !std::isfinite(dmax)) return uniform_grid_1d(n, extent_m);
  if (a.cap) {
    double dmin = dmax;
    for (double v : d)
      if (v > 0.0) dmin = std::min(dmin, v);
    for (double& v : d) v = std::clamp(v, dmin, dmin * a.difmax);
  } else {
    for (double& v : d) v = std::max(v, dmax / a.difmax);
  }
  if (!a.regions.empty()) {
    const double lo = *std::min_element(d.begin(), d.end());
    const double hi = *std::max_element(d.begin(), d.end());
    for (const RefineRegion& r : a.regions) {
      const double level = a.regions_relative_to_max ? r.amount * hi : r.amount * a.difmax * lo;
      for (int i = 0; i <= ms; ++i)
        if (s[i] >= r.lower_m && s[i] <= r.upper_m) d[i] = std::max(d[i], level);
    }
  }
  std::vector<double> x = equidistribute(s, d, n, extent_m);
  if (a.symmetric) {
    std::vector<double> y = x;
    for (int j = 0; j < n; ++j) y[j] = 0.5 * (x[j] + extent_m - x[n - 1 - j]);
    if (n % 2 == 1) y[(n - 1) / 2] = 0.5 * extent_m;
    y[0] = 0.0;
    y[n - 1] = extent_m;
    x = std::move(y);
  }
  return make_grid_1d(std::move(x));
}

namespace {

// CML's rule for both axes (docs/grid-adaptation.md): snapped to the slider's control points
// when the slider is given.
Grid adapt_grid_cml(const Grid& g, const GridSpec& spec, const HostView2D& pressure,
                    const HostView2D& recess_cv, const Slider* slider) {
  const double L = g.length_m;
  Grid out = g;
  for (int axis = 0; axis < 2; ++axis) {
    const AxisAdaptation a = axis_controls(spec, axis);
    const Grid1D& old = axis == 0 ? g.x : g.y;
    const double extent = axis == 0 ? g.length_m : g.width_m;
    const std::vector<double> controls =
        slider ? cml_control_points(*slider, axis, extent, L) : std::vector<double>{};
    const HostView2D& field = a.cap ? recess_cv : pressure;
    (axis == 0 ? out.x : out.y) = named_axis(axis, [&] {
      return cml_adapt_axis(old, extent, L,
                            cml_node_density(g, field, axis, a.use_max, axis == 0 ? 1e-12 : 1e-3, L),
                            a, controls);
    });
  }
  return out;
}

}  // namespace

Grid adapt_grid(const Grid& g, const GridSpec& spec, const HostView2D& pressure,
                const HostView2D& recess_cv, const Slider* slider) {
  if (static_cast<int>(pressure.extent(0)) != g.nx() ||
      static_cast<int>(pressure.extent(1)) != g.ny())
    throw Error("adapt_grid: the pressure field does not match the grid");
  if (spec.adapt_rule == AdaptRule::Cml) return adapt_grid_cml(g, spec, pressure, recess_cv, slider);
  Grid out = g;
  std::vector<double> at, raw;
  for (int axis = 0; axis < 2; ++axis) {
    const AxisAdaptation a = axis_controls(spec, axis);
    raw_gradient(g, a.cap ? recess_cv : pressure, axis, a.use_max, at, raw);
    (axis == 0 ? out.x : out.y) = named_axis(axis, [&] {
      return axis == 0 ? adapt_axis(g.nx(), g.length_m, at, raw, a)
                       : adapt_axis(g.ny(), g.width_m, at, raw, a);
    });
  }
  return out;
}

void interpolate_nodes(const Grid& a, const HostView2D& fa, const Grid& b, const HostView2D& fb) {
  // Interval of a's axis holding each of b's nodes, and the weight of its upper end.
  auto locate = [](const Grid1D& from, const Grid1D& to, std::vector<int>& lo,
                   std::vector<double>& w) {
    const int n = to.size(), m = from.size();
    lo.resize(n);
    w.resize(n);
    for (int i = 0; i < n; ++i) {
      const double x = to.node_m[i];
      int k = static_cast<int>(std::upper_bound(from.node_m.begin(), from.node_m.end(), x) -
                               from.node_m.begin()) - 1;
      k = std::clamp(k, 0, m - 2);
      lo[i] = k;
      const double t = (x - from.node_m[k]) / (from.node_m[k + 1] - from.node_m[k]);
      w[i] = std::clamp(t, 0.0, 1.0);
    }
  };
  std::vector<int> ix, iy;
  std::vector<double> wx, wy;
  locate(a.x, b.x, ix, wx);
  locate(a.y, b.y, iy, wy);
  for (int i = 0; i < b.nx(); ++i)
    for (int j = 0; j < b.ny(); ++j) {
      const int p = ix[i], q = iy[j];
      const double u = wx[i], v = wy[j];
      fb(i, j) = (1 - u) * (1 - v) * fa(p, q) + u * (1 - v) * fa(p + 1, q) +
                 (1 - u) * v * fa(p, q + 1) + u * v * fa(p + 1, q + 1);
    }
}

namespace {

HostView2D host_copy(ConstView2D v) {
  HostView2D h("liftoff::adapt::host_field", v.extent(0), v.extent(1));
  Kokkos::deep_copy(h, v);
  return h;
}

// Sets up the solver on grid `to` and hands it the pressure P (on grid `from`) as warm start.
void setup_on(AttitudeSolver& solver, const Case& c, const Grid& from, const HostView2D& P,
              const Grid& to, const OperatingPoint& op, const AttitudeOptions& opt) {
  solver.setup(c, to, op, opt);
  HostView2D Pn("liftoff::adapt::P", to.nx(), to.ny());
  interpolate_nodes(from, P, to, Pn);
  View2D dev("liftoff::adapt::P_device", to.nx(), to.ny());
  Kokkos::deep_copy(dev, Pn);
  solver.set_warm_start(dev);
}

void add_cost(EquilibriumResult& to, const EquilibriumResult& stage) {
  to.iterations += stage.iterations;
  to.reynolds_solves += stage.reynolds_solves;
  to.linearized_solves += stage.linearized_solves;
  for (const std::string& s : stage.log) to.log.push_back(s);
}

}  // namespace

namespace {

/// One operating point with grid adaptation (see fly_operating_points): on the first point the
/// case's grid is set up here, on later points the solver's last grid is the one adapted.
EquilibriumResult solve_adapted(const Case& c, AttitudeSolver& solver, bool first,
                                const OperatingPoint& op, const Attitude& start,
                                const AttitudeOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  EquilibriumResult cost;
  auto note = [&](const std::string& s) {
    cost.log.push_back(s);
    if (opt.log) opt.log(s);
  };
  // Folds the adaptation's log and cost into the final result.
  auto with_cost = [&](EquilibriumResult r) {
    r.log.insert(r.log.begin(), cost.log.begin(), cost.log.end());
    r.iterations += cost.iterations;
    r.reynolds_solves += cost.reynolds_solves;
    r.linearized_solves += cost.linearized_solves;
    return r;
  };
  // Stage 0: a Reynolds solve at the start attitude on the case's (or the last) grid.
  const Grid g0 = first ? make_grid(c.slider, c.numerics.grid) : solver.grid();
  AttitudeOptions quiet = opt;
  quiet.compute_stiffness = false;
  if (first)
    solver.setup(c, g0, op, quiet);
  else
    solver.set_operating_point(op);
  const long before = solver.reynolds_solve_count();
  try {
    solver.evaluate(start);
  } catch (const InputError&) {
    throw;
  } catch (const Error& e) {
    // No pressure to adapt to: solve on this grid (solve() lifts a start below the floor).
    note(std::string("no grid adaptation: the Reynolds solve at the start attitude failed (") + e.what() + ")");
    solver.setup(c, g0, op, opt);
    EquilibriumResult r = solver.solve(start);
    r.log.insert(r.log.begin(), cost.log.begin(), cost.log.end());
    return r;
  }
  cost.reynolds_solves += static_cast<int>(solver.reynolds_solve_count() - before);
  HostView2D P0 = host_copy(solver.pressure());
  const Grid g1 = adapt_grid(g0, c.numerics.grid, P0, solver.clearance().h_recess_cv, &c.slider);
  note("grid adapted to the pressure at the start attitude");
  // Stage 1: the approximate equilibrium on the first adapted grid.
  AttitudeOptions loose = quiet;
  // (CML's first search stops at 4 emax: on the pico sample that gives the same answer to four
  // digits at 129^2, 193^2 and 257^2 with one full and three linearised solves more.)
  loose.tolerance = std::max(kLooseTolerance, opt.tolerance);
  setup_on(solver, c, g0, P0, g1, op, loose);
  const EquilibriumResult r1 = solver.solve(start);
  add_cost(cost, r1);
  const Attitude start2 = r1.converged ? r1.attitude : start;
  HostView2D P1 = host_copy(solver.pressure());
  const Grid g2 = adapt_grid(g1, c.numerics.grid, P1, solver.clearance().h_recess_cv, &c.slider);
  note(std::string("grid adapted again at the ") +
       (r1.converged ? "approximate equilibrium" : "last attitude (the loose solve did not converge)"));
  // Stage 2: the equilibrium on the final grid.
  setup_on(solver, c, g1, P1, g2, op, opt);
  EquilibriumResult r = with_cost(solver.solve(start2));
  r.grid_adaptations = 2;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace

std::vector<EquilibriumResult> fly_operating_points(const Case& c, AttitudeSolver& solver,
                                                    const AttitudeOptions& opt,
                                                    const FlyPointFn& on_point) {
  const std::vector<OperatingPoint> ops = operating_points(c);
  std::vector<EquilibriumResult> results;
  Attitude start = c.initial;
  for (size_t k = 0; k < ops.size(); ++k) {
    const bool adapt = c.numerics.grid.adapt == 2 || (c.numerics.grid.adapt == 1 && k == 0);
    EquilibriumResult r;
    if (adapt) {
      r = solve_adapted(c, solver, k == 0, ops[k], start, opt);
    } else {
      if (k == 0)
        solver.setup(c, ops[k], opt);
      else
        solver.set_operating_point(ops[k]);
      r = solver.solve(start);
    }
    if (r.converged) start = r.attitude;  // continuation to the next point
    if (on_point) on_point(k, r, solver);
    results.push_back(std::move(r));
  }
  return results;
}

}  // namespace liftoff
