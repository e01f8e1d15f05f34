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

}  // namespace

Grid1D adapt_axis(int n, double extent_m, const std::vector<double>& at_m,
                  const std::vector<double>& raw, const AxisAdaptation& a) {
  if (n < 3) throw InputError("", 0, "grid.n", "needs at least 3 nodes, got " + std::to_string(n));
  if (!(a.difmax >= 1.0) || !std::isfinite(a.difmax))
    throw InputError("", 0, "difmax", "must be >= 1, got " + std::to_string(a.difmax));
  if (!(a.decay >= 0.0) || !std::isfinite(a.decay))
    throw InputError("", 0, "decay", "must be >= 0, got " + std::to_string(a.decay));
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
  // Cumulative integral (trapezoid) and its inverse at equal steps.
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

Grid adapt_grid(const Grid& g, const GridSpec& spec, const HostView2D& pressure,
                const HostView2D& recess_cv) {
  if (static_cast<int>(pressure.extent(0)) != g.nx() ||
      static_cast<int>(pressure.extent(1)) != g.ny())
    throw Error("adapt_grid: the pressure field does not match the grid");
  Grid out = g;
  std::vector<double> at, raw;

  AxisAdaptation ax;
  ax.difmax = spec.difmax_x;
  ax.decay = spec.decay_x;
  ax.use_max = spec.ipmax_x == 1;
  ax.regions = spec.x_regions;
  const bool spacing_mode = spec.adapt_mode_x == 0;
  ax.cap = spacing_mode;
  raw_gradient(g, spacing_mode ? recess_cv : pressure, 0, ax.use_max, at, raw);
  try {
    out.x = adapt_axis(g.nx(), g.length_m, at, raw, ax);
  } catch (const InputError& e) {
    throw InputError(e.file(), e.line(), "numerics.grid." + e.field() + "_x", e.message());
  }

  AxisAdaptation ay;
  ay.difmax = spec.difmax_y;
  ay.decay = spec.decay_y;
  ay.use_max = spec.ipmax_y == 1;
  ay.regions = spec.y_regions;
  ay.regions_relative_to_max = true;
  ay.symmetric = spec.symmetric_y;
  raw_gradient(g, pressure, 1, ay.use_max, at, raw);
  try {
    out.y = adapt_axis(g.ny(), g.width_m, at, raw, ay);
  } catch (const InputError& e) {
    throw InputError(e.file(), e.line(), "numerics.grid." + e.field() + "_y", e.message());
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
  const Grid g1 = adapt_grid(g0, c.numerics.grid, P0, solver.clearance().h_recess_cv);
  note("grid adapted to the pressure at the start attitude");
  // Stage 1: the approximate equilibrium on the first adapted grid.
  AttitudeOptions loose = quiet;
  loose.tolerance = std::max(kLooseTolerance, opt.tolerance);
  setup_on(solver, c, g0, P0, g1, op, loose);
  const EquilibriumResult r1 = solver.solve(start);
  add_cost(cost, r1);
  const Attitude start2 = r1.converged ? r1.attitude : start;
  HostView2D P1 = host_copy(solver.pressure());
  const Grid g2 = adapt_grid(g1, c.numerics.grid, P1, solver.clearance().h_recess_cv);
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
