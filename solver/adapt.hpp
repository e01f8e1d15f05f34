#pragma once
// Pressure-adapted tensor-product grids (CML Air's iadpt, difmax, decay, ipmax, iadaptmode and
// refinement regions; docs/grid-adaptation.md) and the steady attitudes of a case's operating
// points with that adaptation.
//
// Along each axis a grid-point density d(xi) (xi = position / extent) is built from the field of
// the current solution, then the nodes are placed so that every cell holds the same integral of
// d (equidistribution):
//   1. raw gradient on each interval k of the current grid: g_k = |dP/dx| (or |d recess/dx| when
//      the x axis adapts to the spacing), combined over the lines across it as a width-weighted
//      sum (ipmax = 0, an integral across the slider) or as the maximum (ipmax = 1);
//   2. smoothing: d(xi) = sum_k sqrt(g_k) len_k exp(-decay |xi - xi_k|) (len_k: the interval's
//      share of the axis). The square root balances a few very steep steps (the trailing pad)
//      against broad moderate gradients (the front pads), which carry the pitch moment; the
//      kernel limits the density change between points dxi apart to a factor exp(decay dxi);
//   3. range: pressure gradient: d >= max(d) / difmax; spacing gradient: d <= min(d) difmax;
//   4. refinement regions [lower, upper]: x: d >= amount difmax_x min(d); y: d >= amount max(d);
//   5. symmetric y grids (numerics.grid.symmetric_y) use max(d(y), d(W - y)) and mirrored nodes.
// CML Air's own density formula is not published in its notes; these rules use its controls
// with the meanings cml-format.md gives them (docs/grid-adaptation.md compares the results).
#include <functional>
#include <vector>

#include "kernels/types.hpp"
#include "solver/attitude.hpp"
#include "solver/case.hpp"
#include "solver/grid.hpp"

namespace liftoff {

/// The controls of one axis.
struct AxisAdaptation {
  double difmax = 100.0;  ///< largest ratio of grid-point densities (> 1)
  double decay = 50.0;    ///< smoothing rate per normalised length (> 0)
  bool use_max = false;   ///< ipmax = 1: maximum across the lines; 0: width-weighted sum
  bool cap = false;       ///< spacing mode: cap at min * difmax instead of flooring at max / difmax
  std::vector<RefineRegion> regions;
  bool regions_relative_to_max = false;  ///< y rule (amount * max) instead of x (amount difmax min)
  bool symmetric = false;
};

/// n nodes on [0, extent] equidistributing the density given by raw values raw[k] >= 0 at
/// positions at[k] (sorted, inside [0, extent]) after the smoothing, range and region rules
/// above. All-zero raw values give a uniform grid. Throws InputError for bad controls.
Grid1D adapt_axis(int n, double extent_m, const std::vector<double>& at_m,
                  const std::vector<double>& raw, const AxisAdaptation& a);

/// The adapted grid (same node counts) from the pressure P (host, nx x ny, p / p_a) on grid g
/// and, for x in spacing mode, the control-volume recess (host, nx x ny, m), by spec's
/// adapt_rule. CML Air's rule (docs/grid-adaptation.md): per axis the node density
/// sum_lines |f_i - f_{i-1}| / (x_{i+1} - x_{i-1}) (or the maximum; pressure, or recess for x in
/// spacing mode), limited by difmax, raised in refinement regions, smoothed by
/// sum_j d_j exp(-decay |s_k - s_j|) over 1001 uniform samples (s in slider lengths, for y as
/// well), equidistributed, and snapped to the slider's rail vertices (and taper end) when the
/// slider is given; y symmetry is not imposed.
Grid adapt_grid(const Grid& g, const GridSpec& spec, const HostView2D& pressure,
                const HostView2D& recess_cv, const Slider* slider = nullptr);

/// Bilinear interpolation of a node field from grid a (host fa, a.nx x a.ny) onto the nodes of
/// grid b (fb, b.nx x b.ny); both grids span the same rectangle.
void interpolate_nodes(const Grid& a, const HostView2D& fa, const Grid& b, const HostView2D& fb);

/// Called after each operating point with its index, result and the solver (its grid, fields).
using FlyPointFn = std::function<void(size_t, const EquilibriumResult&, const AttitudeSolver&)>;

/// Steady attitudes at every operating point of c (operating_points order), continuing each from
/// the previous converged attitude, on the case's grid or, with numerics.grid.adapt, on the
/// pressure-adapted grid (as CML Air: "first" adapts for the first point and keeps that grid,
/// "every" adapts for every point). Adapting a point: a Reynolds solve at the start attitude,
/// adapt; an equilibrium to a loose tolerance (1e-2) on that grid, adapt again; the equilibrium to
/// the case's tolerance on the second grid, each stage warm-started from the last pressure
/// interpolated onto the new grid. iterations, reynolds_solves and wall_time_s of a result
/// count every stage; grid_adaptations says how many adaptations its point made.
std::vector<EquilibriumResult> fly_operating_points(const Case& c, AttitudeSolver& solver,
                                                    const AttitudeOptions& opt,
                                                    const FlyPointFn& on_point = {});

}  // namespace liftoff
