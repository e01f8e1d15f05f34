// Multigrid relaxation: alternating-direction zebra line relaxation (x-lines even then odd,
// then y-lines even then odd), one Thomas solve per line, and the single-grid baseline.
#include <algorithm>
#include <cmath>
#include <string>

#include "kernels/line_smoother.hpp"
#include "solver/error.hpp"
#include "solver/multigrid.hpp"

namespace liftoff {

namespace {
// Levels with at most this many nodes relax in one single-thread launch per relax() call
// (ZebraRelaxSerial): fork/join costs more than the work there.
constexpr long kSerialRelaxCells = 4096;

template <bool Nine, int MaxBlock>
int sweep_colour(const StencilFields& A, const View2D& x, const View2D& work, int nx, int ny,
                 int direction, int colour, int block, const View2D& pack, long pack_offset) {
  const int count = zebra_lines_of_colour(direction == 0 ? ny : nx, colour);
  int bad_line = 0;
  if (count <= 0) return bad_line;
  const ZebraLineSweep<Nine, MaxBlock> op{A,     x,     work,  nx,   ny,         direction,
                                           colour, block, count, pack, pack_offset};
  Kokkos::parallel_reduce(
      direction == 0 ? "liftoff::LineSmoother::sweep_x" : "liftoff::LineSmoother::sweep_y",
      RangePolicy(0, zebra_line_blocks(count, block)), op, Kokkos::Max<int>(bad_line));
  return bad_line;
}

template <bool Nine>
int sweep_colour(const StencilFields& A, const View2D& x, const View2D& work, int nx, int ny,
                 int direction, int colour, int block, const View2D& pack, long pack_offset) {
  if (block > 1)
    return sweep_colour<Nine, kMaxLineBlock>(A, x, work, nx, ny, direction, colour, block, pack,
                                             pack_offset);
  return sweep_colour<Nine, 1>(A, x, work, nx, ny, direction, colour, 1, View2D(), 0);
}

/// Factors the lines of one direction and colour into the level's pack; returns LineFactor's
/// reduction (1-based line index of a zero pivot, <= 0: none).
template <bool Nine>
int factor_colour(const StencilFields& A, const View2D& pack, int nx, int ny, int direction,
                  int colour, int block, long pack_offset) {
  const int count = zebra_lines_of_colour(direction == 0 ? ny : nx, colour);
  int bad_line = 0;
  if (count <= 0) return bad_line;
  const LineFactor<Nine> op{A, pack, nx, ny, direction, colour, block, count, pack_offset};
  Kokkos::parallel_reduce(
      direction == 0 ? "liftoff::LineSmoother::factor_x" : "liftoff::LineSmoother::factor_y",
      RangePolicy(0, zebra_line_blocks(count, block)), op, Kokkos::Max<int>(bad_line));
  return bad_line;
}
}  // namespace

void Multigrid::pack_lines(int l) {
  Level& lev = levels_[l];
  if (l >= 1) serial_valid_ = false;  // SerialCycle holds the coarse levels' pack_bad
  for (int d = 0; d < 2; ++d) {
    if (lev.pack[d].data() == nullptr) continue;
    for (int colour = 0; colour < 2; ++colour) {
      const long offset = colour == 0 ? 0 : lev.pack_colour1[d];
      const int bad_line =
          l == 0 ? factor_colour<false>(lev.A, lev.pack[d], lev.nx, lev.ny, d, colour,
                                        lev.line_block[d], offset)
                 : factor_colour<true>(lev.A, lev.pack[d], lev.nx, lev.ny, d, colour,
                                       lev.line_block[d], offset);
      lev.pack_bad[d][colour] = bad_line > 0 ? bad_line : 0;
    }
  }
}

template <bool Nine>
ZebraRelaxSerial<Nine> Multigrid::serial_relax(const Level& lev, int sweeps) {
  ZebraRelaxSerial<Nine> op;
  op.A = lev.A;
  op.x = lev.x;
  op.work = lev.work;
  op.nx = lev.nx;
  op.ny = lev.ny;
  op.sweeps = sweeps;
  for (int d = 0; d < 2; ++d) {
    op.pack[d] = lev.pack[d];
    op.block[d] = lev.line_block[d];
    op.pack_colour1[d] = lev.pack_colour1[d];
    for (int c = 0; c < 2; ++c) op.pack_bad[d][c] = lev.pack_bad[d][c];
  }
  return op;
}

void Multigrid::plan_serial_cycle() {
  serial_valid_ = false;
  serial_from_ = -1;
  if (!options_.serial_small_levels) return;
  // the lowest level >= 1 from which every level relaxes in one launch (as relax() decides)
  int from = levels();
  while (from - 1 >= 1 &&
         static_cast<long>(levels_[from - 1].nx) * levels_[from - 1].ny <= kSerialRelaxCells)
    --from;
  from = std::max(from, levels() - kMaxSerialLevels);
  if (levels() - from >= 2) serial_from_ = from;  // one level alone gains nothing
}

void Multigrid::build_serial_cycle() {
  const int first = serial_from_;
  SerialCycle& sc = serial_;
  sc = SerialCycle();
  sc.n = levels() - first;
  for (int k = 0; k < sc.n; ++k) {
    const Level& lev = levels_[first + k];
    sc.relax[k] = serial_relax<true>(lev, 0);  // SerialCycle passes the sweeps
    sc.rows[k] = lev.nx;
    if (k + 1 == sc.n) break;  // the coarsest level: relaxation only
    const Level& c = levels_[first + k + 1];
    sc.residual[k] = ResidualRows<true>{lev.A, lev.x, lev.r, lev.partial, lev.nx, lev.ny};
    sc.restriction[k] = NodeRows<RestrictResidual>{
        RestrictResidual{lev.r, transpose_restriction_ ? lev.Q : lev.P, c.A.b, c.x, lev.nx,
                         lev.ny, lev.cx, lev.cy},
        c.ny};
    sc.coarse_rows[k] = c.nx;
    sc.prolong[k] = NodeRows<ProlongCorrection>{
        ProlongCorrection{lev.x, c.x, lev.P, options_.correction_scale, lev.nx, lev.ny, lev.cx,
                          lev.cy, false},
        lev.ny};
  }
  serial_transpose_ = transpose_restriction_;
  serial_valid_ = true;
}

bool Multigrid::serial_cycle(int l) {
  if (serial_from_ < 0 || l < serial_from_) return false;
  if (!serial_valid_ || serial_transpose_ != transpose_restriction_) build_serial_cycle();
  serial_.first = l - serial_from_;
  serial_.pre = options_.pre_sweeps;
  serial_.post = options_.post_sweeps;
  serial_.coarsest = options_.coarse_sweeps;
  long failure = 0;
  Kokkos::parallel_reduce("liftoff::Multigrid::serial_cycle", RangePolicy(0, 1), serial_,
                          Kokkos::Max<long>(failure));
  if (failure > 0) {
    const int k = static_cast<int>(failure / SerialCycle::kLevelCode);
    const int code = static_cast<int>(failure % SerialCycle::kLevelCode);
    const int direction = code >= kSerialRelaxDirection ? 1 : 0;
    throw_zero_pivot(serial_from_ + k, direction, code - direction * kSerialRelaxDirection - 1);
  }
  return true;
}

void Multigrid::sweep_direction(int l, int direction) {
  Level& lev = levels_[l];
  const int block = lev.line_block[direction];
  const View2D& pack = lev.pack[direction];
  for (int colour = 0; colour < 2; ++colour) {
    const long offset = colour == 0 ? 0 : lev.pack_colour1[direction];
    int bad_line =
        l == 0 ? sweep_colour<false>(lev.A, lev.x, lev.work, lev.nx, lev.ny, direction, colour,
                                     block, pack, offset)
               : sweep_colour<true>(lev.A, lev.x, lev.work, lev.nx, lev.ny, direction, colour,
                                    block, pack, offset);
    // the packed lines' pivots were checked when they were factored
    if (pack.data() != nullptr && lev.pack_bad[direction][colour] > bad_line)
      bad_line = lev.pack_bad[direction][colour];
    if (bad_line > 0) throw_zero_pivot(l, direction, bad_line - 1);  // Max starts from INT_MIN
  }
}

void Multigrid::throw_zero_pivot(int l, int direction, int line) const {
  const Level& lev = levels_[l];
  throw Error("Multigrid: zero pivot in the tridiagonal solve of " +
              std::string(direction == 0 ? "x-line j = " : "y-line i = ") + std::to_string(line) +
              " on level " + std::to_string(l) + " (" + std::to_string(lev.nx) + " x " +
              std::to_string(lev.ny) + ") in cycle " + std::to_string(cycle_index_));
}

void Multigrid::relax(int l, int sweeps) {
  ProfileRegion region("liftoff::Multigrid::relax");
  Level& lev = levels_[l];
  if (sweeps > 0 && static_cast<long>(lev.nx) * lev.ny <= kSerialRelaxCells) {
    int failure = 0;
    const RangePolicy one(0, 1);
    if (l == 0)
      Kokkos::parallel_reduce("liftoff::LineSmoother::relax_small", one,
                              serial_relax<false>(lev, sweeps), Kokkos::Max<int>(failure));
    else
      Kokkos::parallel_reduce("liftoff::LineSmoother::relax_small", one,
                              serial_relax<true>(lev, sweeps), Kokkos::Max<int>(failure));
    if (failure > 0) {
      const int direction = failure >= kSerialRelaxDirection ? 1 : 0;
      throw_zero_pivot(l, direction, failure - direction * kSerialRelaxDirection - 1);
    }
    return;
  }
  for (int s = 0; s < sweeps; ++s) {
    sweep_direction(l, 0);
    sweep_direction(l, 1);
  }
}

MultigridResult Multigrid::relax_only(const Stencil5& A, View2D x, int max_sweeps, double tol) {
  ProfileRegion region("liftoff::Multigrid::relax_only");
  LIFTOFF_REQUIRE(max_sweeps >= 0, "Multigrid::relax_only: max_sweeps < 0");
  Kokkos::fence();
  Kokkos::Timer timer;
  bind_fine(A, x);
  cycle_index_ = 0;
  pack_lines(0);
  MultigridResult res;
  res.initial_residual = residual(0);
  res.history.push_back(res.initial_residual);
  double norm = res.initial_residual;
  if (!std::isfinite(norm)) fail_non_finite(0, "initial residual");
  const double target = tol * res.initial_residual;
  while (norm > target && res.cycles < max_sweeps) {
    cycle_index_ = ++res.cycles;
    sweep_direction(0, 0);
    sweep_direction(0, 1);
    norm = residual(0);
    res.history.push_back(norm);
    check_residual(norm, res.initial_residual, res.cycles, "relaxation sweep");
  }
  res.final_residual = norm;
  res.converged = norm <= target;
  res.convergence_factor =
      (res.cycles > 0 && res.initial_residual > 0.0)
          ? std::pow(res.final_residual / res.initial_residual, 1.0 / res.cycles)
          : 0.0;
  Kokkos::fence();
  res.seconds = timer.seconds();
  return res;
}

}  // namespace liftoff
