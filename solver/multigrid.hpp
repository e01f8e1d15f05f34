#pragma once
// Multigrid for five-point systems (solver/stencil.hpp) on any grid size: Petrov-Galerkin coarse
// levels (Q^T A P, nine-point) with operator-dependent prolongation P from A and restriction
// from A^T (black-box multigrid, de Zeeuw's variant for convection), alternating zebra line
// relaxation on every level, V/W/F cycles, full multigrid for cold starts.
// See docs/multigrid.md for the method, the measurements behind the defaults and the limits.
//
// Usage: Multigrid mg; mg.setup(nx, ny, opts);   // allocates every level, once
//        MultigridResult res = mg.solve(A, x);   // x: initial guess in, solution out
// A solve allocates nothing; its result does not depend on the number of threads.
#include <string>
#include <vector>

#include "kernels/line_smoother.hpp"
#include "kernels/types.hpp"
#include "solver/stencil.hpp"

namespace liftoff {

struct MultigridOptions {
  int max_levels = 0;  ///< 0: coarsen until both directions have <= 5 lines
  enum class Cycle { V, W, F } cycle = Cycle::V;
  int pre_sweeps = 1, post_sweeps = 1;  ///< one sweep = x-lines (even, odd) then y-lines (even, odd)
  int coarse_sweeps = 20;               ///< sweeps on the coarsest level
  int max_cycles = 100;
  double tolerance = 1e-10;  ///< on the residual 2-norm, relative to the initial residual
  /// Factor on each prolonged correction (1: plain Galerkin correction; > 1 over-correction).
  double correction_scale = 1.0;
  /// false (default): Galerkin, R = P^T. true, V-cycles only: restriction from the transposed
  /// operator (Petrov-Galerkin): about twice as fast on the convective model systems of the
  /// tests, but it diverged in the first cycle on a Reynolds Newton system (97 x 81 recessed
  /// pad, test_reynolds_2d) where Galerkin converges at ~0.06 per cycle. A solve falls back to
  /// Galerkin for good when a cycle after the first reduces the residual by less than 2x. W and
  /// F cycles always use Galerkin (with it they diverged on graded grids).
  bool transpose_restriction = false;
  /// true: solve() runs BiCGStab (van der Vorst 1992) right-preconditioned by one cycle of this
  /// multigrid per preconditioner application (two cycles per iteration, one for an iteration
  /// whose half step meets the tolerance; cycles and
  /// convergence_factor count cycles, history holds the residual after every iteration).
  /// Robust on the non-symmetric Reynolds Newton systems (docs/multigrid.md). Galerkin only.
  bool krylov = false;
  /// Lines of one colour relaxed together by one thread of the line smoother (1 ..
  /// kMaxLineBlock, kernels/line_smoother.hpp), in both directions. 0 (default): per level and
  /// direction, kLineBlockStrided or kLineBlockContiguous (kernels/types.hpp) as the lines run
  /// across or along the layout's contiguous index, fewer where a level has few lines. Any value
  /// gives bitwise the same result; it only changes the order of memory accesses.
  int line_block = 0;
  /// true (default): in a V-cycle, the part below the first level from which every level has
  /// at most 4096 nodes runs as one single-thread launch (SerialCycle, kernels/line_smoother.hpp)
  /// instead of about five launches per level. Bitwise the same result; false keeps the
  /// separate launches (for comparison).
  bool serial_small_levels = true;
};

struct MultigridResult {
  int cycles = 0;                    ///< cycles (relax_only: sweeps) done
  double initial_residual = 0.0;     ///< 2-norm of b - A x at entry
  double final_residual = 0.0;       ///< 2-norm at exit
  double convergence_factor = 0.0;   ///< (final / initial)^(1 / cycles)
  std::vector<double> history;       ///< residual 2-norm at entry and after every cycle
  bool converged = false;            ///< final <= tolerance * initial
  double seconds = 0.0;              ///< wall time of the solve (device fenced)
};

class Multigrid {
 public:
  /// Allocates every level for an nx x ny fine grid (nx, ny >= 1). Call again to resize.
  void setup(int nx, int ny, const MultigridOptions& options);

  /// Cycles from the initial guess in x until the residual 2-norm drops by `tolerance` or
  /// `max_cycles` is reached. A must be nx x ny as set up (aP != 0 on every row). Throws
  /// liftoff::Error naming level and cycle on a zero pivot, a NaN or a residual growth > 1e6.
  MultigridResult solve(const Stencil5& A, View2D x);

  /// Full multigrid for a cold start (x's input is ignored): Dirichlet lift, coarse-to-fine
  /// pass with one cycle per level, then cycles as solve(). cycles counts the FMG pass as one.
  MultigridResult solve_fmg(const Stencil5& A, View2D x);

  /// Baseline: alternating zebra line relaxation on the fine grid alone, until the residual
  /// drops by tol or max_sweeps sweeps (cycles = sweeps).
  MultigridResult relax_only(const Stencil5& A, View2D x, int max_sweeps, double tol);

  int levels() const { return static_cast<int>(levels_.size()); }
  /// Grid size of level l (0 = finest).
  int level_nx(int l) const { return levels_.at(l).nx; }
  int level_ny(int l) const { return levels_.at(l).ny; }
  const MultigridOptions& options() const { return options_; }
  /// Changes options().tolerance for the next solves (no new set-up).
  void set_tolerance(double tolerance) { options_.tolerance = tolerance; }
  /// With reuse, the next Krylov solves (options().krylov) keep the coarse levels (transfer
  /// weights and Galerkin operators) built by the last solve that built them and refresh only
  /// the finest level's line packs and mask: a cheaper, weaker preconditioner for a system close
  /// to that one. The answer still meets the tolerance. Without (the default) every solve
  /// rebuilds; so does a solve with no hierarchy for this size yet.
  void set_reuse_coarse(bool reuse) { reuse_coarse_ = reuse; }

 private:
  struct Level {
    int nx = 0, ny = 0;
    int cx = 1, cy = 1;  ///< coarsening to the next level per direction (2: every other line)
    int line_block[2] = {1, 1};  ///< lines per work item of the line smoother: x-lines, y-lines
    /// Per direction, where line_block > 1: the LineFactor pack of the level's lines (their
    /// Thomas factorisation and couplings, kernels/line_smoother.hpp), refreshed whenever the
    /// level's operator is, and the offset of colour 1 in it. Empty otherwise.
    View2D pack[2];
    long pack_colour1[2] = {0, 0};
    /// Per direction and colour: 1 + the largest line whose factorisation met a zero or
    /// non-finite pivot, 0 for none. Reported when a sweep reaches that colour, as the sweeps
    /// of unpacked lines report theirs.
    int pack_bad[2][2] = {{0, 0}, {0, 0}};
    StencilFields A;     ///< level 0: the caller's five-point system; coarse: nine-point, owned
    View2D x, r, work, mask;
    ProlongationWeights P;  ///< from the next coarser level to this one (not on the coarsest)
    ProlongationWeights Q;  ///< restriction R = Q^T (Q built like P from the transposed stencil)
    StencilFields AT;       ///< transposed stencil (off-diagonals only), for Q
    View3D AP;              ///< A P (nx, ny, 9), the first half of the coarse operator
    View1D partial;     ///< per-row sums of squares (deterministic norms)
    View1D partial2;    ///< second per-row partial (Krylov dots)
    HostView1D host_partial;
  };

  // setup / hierarchy (multigrid_setup.cpp)
  void bind_fine(const Stencil5& A, View2D x);
  void build_hierarchy();
  // relaxation (multigrid_relax.cpp)
  void relax(int l, int sweeps);
  /// Level lev's ZebraRelaxSerial (one work item relaxing the whole level `sweeps` times).
  template <bool Nine>
  static ZebraRelaxSerial<Nine> serial_relax(const Level& lev, int sweeps);
  void sweep_direction(int l, int direction);
  /// Factors level l's blocked lines into its packs (LineFactor) and records their failed
  /// pivots (Level::pack_bad).
  void pack_lines(int l);
  [[noreturn]] void throw_zero_pivot(int l, int direction, int line) const;
  // transfer (multigrid_transfer.cpp)
  void coarse_operator(int l);
  void restrict_residual(int l);
  void correct(int l);
  void prolong(int l, double scale, bool overwrite);
  // solve (multigrid_solve.cpp)
  double residual(int l, bool norm = true);  ///< r = b - A x on level l; returns the 2-norm (0 without norm)
  void cycle(int l, MultigridOptions::Cycle type);
  void check_residual(double norm, double initial, int cycle_index, const char* where);
  [[noreturn]] void fail_non_finite(int cycle_index, const char* where);
  double host_sum(const View1D& partial, const HostView1D& host, int n) const;

  // BiCGStab (multigrid_solve.cpp), vectors on the finest level (allocated when krylov)
  MultigridResult solve_krylov(const Stencil5& A, View2D x);
  /// out = one cycle on A e = in, from out = 0: the caller zeroes out (the Krylov kernel that
  /// writes `in` does it).
  void precondition(const View2D& in, const View2D& out);
  double sum_partial(const View1D& partial);  ///< fixed-order host sum over fine rows
  View2D kr_, krhat_, kp_, kv_, ks_, kt_, kph_, ksh_;

  MultigridOptions options_;
  std::vector<Level> levels_;
  int cycle_index_ = 0;  ///< for error messages
  bool transpose_restriction_ = true;  ///< this solve's restriction (see MultigridOptions)
  bool reuse_coarse_ = false;          ///< set_reuse_coarse
  bool hierarchy_built_ = false;       ///< the coarse levels exist (built by a Krylov solve)
  /// build_hierarchy(), or with reuse_coarse_ and a hierarchy only the finest level's refresh.
  void prepare_hierarchy();
  /// Level l's line packs and coupling mask from its current operator.
  void refresh_level(int l);
  /// After a cycle: switch to Galerkin and rebuild the coarse levels if the residual grew.
  void guard_restriction(const MultigridResult& res);

  // The V-cycle below level serial_from_ in one launch (multigrid_relax.cpp, SerialCycle):
  // every level from there down is small. Its functor is kept (its Views are the levels') and
  // rebuilt after a level's lines are factored again or when the restriction changes.
  /// Runs cycle(l, V) as SerialCycle if l >= serial_from_; false otherwise (nothing done).
  bool serial_cycle(int l);
  void plan_serial_cycle();  ///< serial_from_ for the levels of setup()
  void build_serial_cycle();
  int serial_from_ = -1;  ///< first level of SerialCycle (>= 1), -1: none
  SerialCycle serial_;
  bool serial_valid_ = false;
  bool serial_transpose_ = false;  ///< the restriction serial_ was built with
};

}  // namespace liftoff
