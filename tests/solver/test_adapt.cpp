// Pressure-adapted grids (solver/adapt.hpp): the equidistribution rules on model densities,
// interpolation between grids, and the multigrid's convergence on the adapted pico grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solver/adapt.hpp"
#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/reynolds.hpp"
#include "tests/test_util.hpp"

namespace liftoff {
namespace {

std::vector<double> widths(const Grid1D& g) {
  std::vector<double> w;
  for (int i = 0; i + 1 < g.size(); ++i) w.push_back(g.node_m[i + 1] - g.node_m[i]);
  return w;
}

/// Raw values of a step-like field with one steep place at x0: |f'| = exp(-|x - x0| / w) / w.
void spike(int n, double L, double x0, double w, std::vector<double>& at, std::vector<double>& raw) {
  at.clear();
  raw.clear();
  for (int k = 0; k < n; ++k) {
    const double x = L * (k + 0.5) / n;
    at.push_back(x);
    raw.push_back(std::exp(-std::fabs(x - x0) / w) / w);
  }
}

void zero_gradient_gives_uniform_grid() {
  const std::vector<double> at{0.1, 0.5, 0.9}, raw{0.0, 0.0, 0.0};
  const Grid1D g = adapt_axis(33, 1.0, at, raw, AxisAdaptation{});
  for (int i = 0; i < g.size(); ++i) EXPECT_NEAR(g.node_m[i], i / 32.0, 1e-15);
}

/// The cells are smallest at the steep place, grow away from it no faster than the kernel
/// allows, and the largest/smallest ratio stays within difmax.
void spike_concentrates_nodes_within_limits() {
  std::vector<double> at, raw;
  const double L = 2.0, x0 = 1.4;
  spike(400, L, x0, 1e-3, at, raw);
  AxisAdaptation a;
  a.difmax = 20.0;
  a.decay = 30.0;
  const Grid1D g = adapt_axis(129, L, at, raw, a);
  const std::vector<double> w = widths(g);
  const auto [lo, hi] = std::minmax_element(w.begin(), w.end());
  const double ratio = *hi / *lo;
  EXPECT_LE(ratio, a.difmax * 1.02);
  EXPECT_GE(ratio, 0.9 * a.difmax) << "the floor should be reached far from the spike";
  // the smallest cell holds x0
  const int k = static_cast<int>(lo - w.begin());
  EXPECT_LE(g.node_m[k] - 2 * w[k], x0);
  EXPECT_GE(g.node_m[k + 1] + 2 * w[k], x0);
  // neighbouring cells: density ratio at most exp(decay * distance / L) (plus sampling error)
  for (size_t i = 0; i + 1 < w.size(); ++i) {
    const double dist = 0.5 * (w[i] + w[i + 1]);
    const double bound = std::exp(a.decay * dist / L);
    EXPECT_LE(std::max(w[i] / w[i + 1], w[i + 1] / w[i]), bound * 1.01) << "cell " << i;
  }
  EXPECT_EQ(g.node_m.front(), 0.0);
  EXPECT_EQ(g.node_m.back(), L);
}

/// Equidistribution: with a density known in closed form (no floor reached, decay 0 is uniform,
/// so use a linear ramp via many weak gradients), the integral of the density over each cell is
/// the same. Density from the kernel sum of a constant gradient: d ~ 2 - e^{-r x} - e^{-r (L-x)}.
void cells_hold_equal_density() {
  const double L = 1.0, r = 3.0;
  std::vector<double> at, raw;
  for (int k = 0; k < 1000; ++k) {
    at.push_back((k + 0.5) / 1000.0);
    raw.push_back(1.0);
  }
  AxisAdaptation a;
  a.difmax = 1e6;
  a.decay = r;
  const Grid1D g = adapt_axis(41, L, at, raw, a);
  // continuous kernel sum of a uniform weight: D(x) = (2 - e^{-r x} - e^{-r (L - x)}) / r;
  // its integral I(x) = (2x + (e^{-r x} - 1) / r - (e^{-r (L - x)} - e^{-r L}) / r) / r
  auto I = [&](double x) {
    return (2 * x + (std::exp(-r * x) - 1) / r - (std::exp(-r * (L - x)) - std::exp(-r * L)) / r) / r;
  };
  const double per = I(L) / 40.0;
  for (int i = 0; i + 1 < g.size(); ++i)
    EXPECT_NEAR(I(g.node_m[i + 1]) - I(g.node_m[i]), per, 2e-4 * per) << "cell " << i;
}

void symmetric_axis_is_mirrored() {
  std::vector<double> at, raw;
  spike(300, 1.0, 0.3, 1e-2, at, raw);
  AxisAdaptation a;
  a.symmetric = true;
  const Grid1D g = adapt_axis(65, 1.0, at, raw, a);
  for (int j = 0; j < 65; ++j) EXPECT_NEAR(g.node_m[j] + g.node_m[64 - j], 1.0, 1e-15);
  EXPECT_EQ(g.node_m[32], 0.5);
  // the mirrored spike at 0.7 is as refined as the one at 0.3
  const std::vector<double> w = widths(g);
  const double small = *std::min_element(w.begin(), w.end());
  auto width_at = [&](double x) {
    for (int i = 0; i + 1 < g.size(); ++i)
      if (g.node_m[i + 1] >= x) return w[i];
    return w.back();
  };
  EXPECT_LE(width_at(0.3), 1.5 * small);
  EXPECT_LE(width_at(0.7), 1.5 * small);
}

/// x rule: inside a region of amount 1 the density is at least difmax * min = the largest
/// density of a floored grid: the region's cells are as small as the smallest cells.
void refinement_region_raises_density() {
  std::vector<double> at, raw;
  spike(300, 1.0, 0.8, 1e-3, at, raw);
  AxisAdaptation a;
  a.difmax = 10.0;
  a.regions.push_back({0.1, 0.2, 1.0});
  const Grid1D g = adapt_axis(97, 1.0, at, raw, a);
  const std::vector<double> w = widths(g);
  const double small = *std::min_element(w.begin(), w.end());
  int inside = 0;
  for (int i = 0; i + 1 < g.size(); ++i)
    if (g.node_m[i] >= 0.1 && g.node_m[i + 1] <= 0.2) {
      ++inside;
      EXPECT_LE(w[i], 1.05 * small) << "cell " << i;
    }
  EXPECT_GE(inside, 5);
}

void bad_controls_are_refused() {
  const std::vector<double> at{0.5}, raw{1.0};
  AxisAdaptation a;
  a.difmax = 0.5;
  EXPECT_THROW(adapt_axis(9, 1.0, at, raw, a), InputError);
  a.difmax = 10.0;
  a.decay = -1.0;
  EXPECT_THROW(adapt_axis(9, 1.0, at, raw, a), InputError);
}

/// Bilinear fields are reproduced exactly between two unrelated graded grids.
void interpolation_is_exact_for_bilinear_fields() {
  Grid a, b;
  a.length_m = b.length_m = 2.0;
  a.width_m = b.width_m = 1.0;
  a.x = make_grid_1d({0.0, 0.3, 0.35, 1.1, 2.0});
  a.y = make_grid_1d({0.0, 0.6, 0.61, 1.0});
  b.x = uniform_grid_1d(17, 2.0);
  b.y = make_grid_1d({0.0, 0.1, 0.605, 0.9, 1.0});
  auto f = [](double x, double y) { return 1.5 + 0.7 * x - 2.0 * y + 0.3 * x * y; };
  HostView2D fa("fa", a.nx(), a.ny()), fb("fb", b.nx(), b.ny());
  for (int i = 0; i < a.nx(); ++i)
    for (int j = 0; j < a.ny(); ++j) fa(i, j) = f(a.x.node_m[i], a.y.node_m[j]);
  interpolate_nodes(a, fa, b, fb);
  for (int i = 0; i < b.nx(); ++i)
    for (int j = 0; j < b.ny(); ++j) EXPECT_NEAR(fb(i, j), f(b.x.node_m[i], b.y.node_m[j]), 1e-13);
}

// ------------------------------------------------------------ CML Air's rule
/// A uniform grid with a node field f(x, y) on it (pressure-like, host).
struct FieldOnGrid {
  Grid g;
  HostView2D f;
};
template <class F>
FieldOnGrid field_on_uniform(int nx, int ny, double L, double W, F fn) {
  FieldOnGrid r;
  r.g.length_m = L;
  r.g.width_m = W;
  r.g.x = uniform_grid_1d(nx, L);
  r.g.y = uniform_grid_1d(ny, W);
  r.f = HostView2D("f", nx, ny);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) r.f(i, j) = fn(r.g.x.node_m[i], r.g.y.node_m[j]);
  return r;
}

GridSpec cml_spec(double difmax, double decay) {
  GridSpec s;
  s.adapt_rule = AdaptRule::Cml;
  s.difmax_x = s.difmax_y = difmax;
  s.decay_x = s.decay_y = decay;
  return s;
}

/// decay = 0 makes every smoothed density the same sum: a uniform grid, whatever the field.
void cml_rule_zero_decay_gives_uniform_grid() {
  const FieldOnGrid fg = field_on_uniform(49, 33, 1.2e-3, 1.0e-3, [](double x, double y) {
    return 1.0 + 5.0 * std::exp(-std::pow((x - 1.0e-3) / 2e-5, 2)) + 1e3 * y;
  });
  const Grid a = adapt_grid(fg.g, cml_spec(100.0, 0.0), fg.f, fg.f);
  for (int i = 0; i < a.nx(); ++i) EXPECT_NEAR(a.x.node_m[i], fg.g.x.node_m[i], 1e-15);
  for (int j = 0; j < a.ny(); ++j) EXPECT_NEAR(a.y.node_m[j], fg.g.y.node_m[j], 1e-15);
}

/// Without smoothing (a kernel far narrower than the 1001 samples) the cells follow the node
/// density: the smallest at the pressure step, the largest where the floor max / difmax holds,
/// their ratio difmax to the sampling error; more nodes than uniform near the step.
void cml_rule_density_and_floor() {
  const double L = 1.0e-3, W = 0.8e-3, x0 = 0.7e-3, difmax = 10.0;
  const FieldOnGrid fg = field_on_uniform(129, 17, L, W, [&](double x, double) {
    return 1.0 + 3.0 * std::tanh((x - x0) / 1.5e-5) + 0.2 * x / L;
  });
  const Grid a = adapt_grid(fg.g, cml_spec(difmax, 1e6), fg.f, fg.f);
  const std::vector<double> w = widths(a.x);
  const auto [lo, hi] = std::minmax_element(w.begin(), w.end());
  EXPECT_LE(*hi / *lo, difmax * 1.05);
  EXPECT_GE(*hi / *lo, difmax * 0.8);
  const double centre = 0.5 * (a.x.node_m[lo - w.begin()] + a.x.node_m[lo - w.begin() + 1]);
  EXPECT_NEAR(centre, x0, 3e-5);
  int near = 0;
  for (double x : a.x.node_m) near += std::fabs(x - x0) < 0.05 * L;
  EXPECT_GE(near, 2 * 13) << "uniform would put 13 nodes within 5 % of L of the step";
  EXPECT_EQ(a.x.node_m.front(), 0.0);
  EXPECT_EQ(a.x.node_m.back(), L);
}

/// With the slider given, nodes land exactly on every rail vertex coordinate and on the taper
/// end (CML's control points), and stay strictly increasing.
void cml_rule_snaps_nodes_to_rail_vertices() {
  const double L = 1.0e-3, W = 0.8e-3;
  Slider sl;
  sl.length_m = L;
  sl.width_m = W;
  sl.taper_length_m = 0.1e-3;
  Rail r;
  r.vertices_m = {{0.31e-3, 0.21e-3}, {0.713e-3, 0.21e-3}, {0.713e-3, 0.587e-3}, {0.31e-3, 0.587e-3}};
  sl.rails.push_back(r);
  r.vertices_m = {{0.9e-3, 0.05e-3}, {0.99e-3, 0.05e-3}, {0.99e-3, 0.3e-3}};
  sl.rails.push_back(r);
  const FieldOnGrid fg = field_on_uniform(65, 49, L, W, [&](double x, double y) {
    return 1.0 + 4.0 * std::exp(-std::pow((x - 0.95e-3) / 3e-5, 2)) * (1.0 + y / W);
  });
  const Grid a = adapt_grid(fg.g, cml_spec(50.0, 40.0), fg.f, fg.f, &sl);
  auto has = [](const Grid1D& g, double v) {
    return std::any_of(g.node_m.begin(), g.node_m.end(), [&](double x) { return x == v; });
  };
  for (double x : {0.1e-3, 0.31e-3, 0.713e-3, 0.9e-3, 0.99e-3}) EXPECT_TRUE(has(a.x, x)) << x;
  for (double y : {0.05e-3, 0.21e-3, 0.3e-3, 0.587e-3}) EXPECT_TRUE(has(a.y, y)) << y;
  for (const Grid1D* g : {&a.x, &a.y})
    for (int i = 0; i + 1 < g->size(); ++i) EXPECT_LT(g->node_m[i], g->node_m[i + 1]) << i;
  // and the nodes still crowd toward the pressure peak
  int near = 0;
  for (double x : a.x.node_m) near += std::fabs(x - 0.95e-3) < 0.05e-3;
  EXPECT_GE(near, 12) << "uniform: 6";
}


/// The pico sample as its run.dat asks (iadpt = 1) at 129^2: the adapted grid is graded (cell
/// ratio well above 1 in both directions, finest at the trailing pad), and the multigrid on it
/// keeps its convergence: every Newton step's linear solve converges at <= 0.2 per cycle and
/// takes at most 2 cycles more than on the uniform grid at the same attitude.
void pico_adapted_grid_multigrid(AdaptRule rule, double max_factor, double extra_cycles) {
  LIFTOFF_REQUIRE_SHARED(run_dat, "reference/cml-samples/pico/run.dat");
  Case c = load_case(run_dat);
  ASSERT_EQ(c.numerics.grid.adapt, 1);
  ASSERT_EQ(c.numerics.grid.adapt_rule, AdaptRule::Cml);  // a run.dat asks for CML's rule
  c.numerics.grid.adapt_rule = rule;
  const char* rname = rule == AdaptRule::Cml ? "cml rule" : "liftoff rule";
  c.numerics.grid.nx = c.numerics.grid.ny = 129;
  c.numerics.compute_stiffness = false;
  AttitudeSolver solver;
  const std::vector<EquilibriumResult> rs = fly_operating_points(c, solver, AttitudeOptions{});
  ASSERT_EQ(rs.size(), 1u);
  ASSERT_TRUE(rs[0].converged) << rs[0].message;
  EXPECT_EQ(rs[0].grid_adaptations, 2);
  const Grid adapted = solver.grid();
  const std::vector<double> wx = widths(adapted.x), wy = widths(adapted.y);
  const auto [xlo, xhi] = std::minmax_element(wx.begin(), wx.end());
  const auto [ylo, yhi] = std::minmax_element(wy.begin(), wy.end());
  std::printf("%s, adapted 129^2: x cells %.3g .. %.3g um, y cells %.3g .. %.3g um\n", rname, *xlo * 1e6,
              *xhi * 1e6, *ylo * 1e6, *yhi * 1e6);
  EXPECT_GT(*xhi / *xlo, 3.0);
  EXPECT_GT(*yhi / *ylo, 2.0);
  if (rule == AdaptRule::Liftoff)  // (CML's snapping makes its finest cells between close vertices)
    EXPECT_GT(adapted.x.node_m[xlo - wx.begin()], 0.75e-3) << "finest x cells at the trailing pad";

  const Attitude att = rs[0].attitude;
  const OperatingPoint op = rs[0].op;
  auto newton = [&](const Grid& g, const char* name) {
    const Clearance cl = build_clearance(c.slider, g, 4);
    const int nx = g.nx(), ny = g.ny();
    View2D h_cv("h_cv", nx, ny), h_xf("h_xf", nx + 1, ny), h_yf("h_yf", nx, ny + 1);
    compute_spacing(cl, att, h_cv, h_xf, h_yf);
    ReynoldsSolver s;
    ReynoldsOptions ro;
    ro.forcing_max = 0.0;  // every Newton system to the same 1e-6: a factor per system
    s.setup(g, c, op, ro);
    View2D P("P", nx, ny);
    Kokkos::deep_copy(P, 1.0);
    const SolveStats st = s.solve_steady(h_cv, h_xf, h_yf, P);
    EXPECT_TRUE(st.converged) << name;
    EXPECT_EQ(st.direct_fallbacks, 0) << name;
    std::printf("%s: %d Newton steps, %d cycles, factors", name, st.iterations, st.linear_cycles);
    for (double f : st.linear_factors) std::printf(" %.3f", f);
    std::printf("\n");
    for (size_t k = 0; k < st.linear_factors.size(); ++k)
      EXPECT_LE(st.linear_factors[k], max_factor) << name << " Newton step " << k + 1;
    return st;
  };
  Grid uniform = adapted;
  uniform.x = uniform_grid_1d(129, c.slider.length_m);
  uniform.y = uniform_grid_1d(129, c.slider.width_m);
  const SolveStats su = newton(uniform, "uniform 129^2");
  const SolveStats sa = newton(adapted, rule == AdaptRule::Cml ? "adapted 129^2, cml rule" : "adapted 129^2, liftoff rule");
  const double per_u = static_cast<double>(su.linear_cycles) / std::max(1, su.iterations);
  const double per_a = static_cast<double>(sa.linear_cycles) / std::max(1, sa.iterations);
  EXPECT_LE(per_a, per_u + extra_cycles) << rname << ": cycles per linear solve, adapted vs uniform";
}

}  // namespace

TEST(Adapt, ZeroGradientGivesUniformGrid) { zero_gradient_gives_uniform_grid(); }
TEST(Adapt, SpikeConcentratesNodesWithinLimits) { spike_concentrates_nodes_within_limits(); }
TEST(Adapt, CellsHoldEqualDensity) { cells_hold_equal_density(); }
TEST(Adapt, SymmetricAxisIsMirrored) { symmetric_axis_is_mirrored(); }
TEST(Adapt, RefinementRegionRaisesDensity) { refinement_region_raises_density(); }
TEST(Adapt, BadControlsAreRefused) { bad_controls_are_refused(); }
TEST(Adapt, InterpolationIsExactForBilinearFields) { interpolation_is_exact_for_bilinear_fields(); }
TEST(Adapt, CmlRuleZeroDecayGivesUniformGrid) { cml_rule_zero_decay_gives_uniform_grid(); }
TEST(Adapt, CmlRuleDensityAndFloor) { cml_rule_density_and_floor(); }
TEST(Adapt, CmlRuleSnapsNodesToRailVertices) { cml_rule_snaps_nodes_to_rail_vertices(); }
// liftoff's rule: the adapted grid converges as the uniform one does (factor <= 0.2, at most two
// more cycles per linear solve).
TEST(Adapt, PicoAdaptedGridKeepsMultigridConvergence) {
  pico_adapted_grid_multigrid(AdaptRule::Liftoff, 0.2, 2.0);
}
// CML's rule snaps nodes to rail vertices, leaving cells 10x smaller than their neighbours: the
// multigrid still converges without a direct fallback but slower (factors 0.14-0.27 and 10 cycles
// per linear solve against 0.05-0.13 and 7 uniform, measured; docs/grid-adaptation.md). This
// guards that from getting worse: factor <= 0.35, at most 5 more cycles per linear solve.
TEST(Adapt, PicoCmlRuleGridConverges) { pico_adapted_grid_multigrid(AdaptRule::Cml, 0.35, 5.0); }

}  // namespace liftoff
