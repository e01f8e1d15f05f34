#pragma once
// Kernels of the multigrid solver (solver/multigrid*.cpp). Systems are five-point on the finest
// level (solver/stencil.hpp) and nine-point on the Galerkin coarse levels, all in Patankar's
// convention
//   aP x_P = sum_nb a_nb x_nb + b,   nb in {E, W, N, S} (+ {NE, NW, SE, SW} when Nine).
// - ZebraLineSweep: one colour of zebra line relaxation (x-lines: fixed j, i varies; y-lines:
//   fixed i, j varies); couplings to the neighbouring lines (of the other colour) go to the
//   right-hand side, so lines of one colour are independent and the result does not depend on
//   how lines are spread over threads.
// - ResidualRows: r = b - A x with per-row partial sums of r^2 (a deterministic 2-norm).
// - Transfers for standard coarsening (coarse nodes = fine nodes 0, 2, 4, ... and the last one,
//   so any size works; a direction with few lines is not coarsened): operator-dependent
//   prolongation (Dendy's black-box multigrid, Alcouffe et al. 1981: weights from the fine
//   stencil collapsed across the interpolation line, so coefficient jumps and anisotropy are
//   followed), restriction = the transpose of the same construction applied to A^T (de Zeeuw
//   1990; for symmetric A it is P^T), coarse operator = R A P (nine-point).
//   Decoupled (Dirichlet) nodes neither give nor receive interpolated corrections.
// All functors hold copies of the Views they need; none captures a host object.
#include "kernels/tridiag.hpp"
#include "kernels/types.hpp"

namespace liftoff {

/// The coefficient fields of one level (corners empty on the five-point finest level).
struct StencilFields {
  View2D aP, aE, aW, aN, aS, aNE, aNW, aSE, aSW, b;
};

/// Neighbour coefficient a_nb of node (i, j) for the offset (di, dj) in {-1, 0, 1}^2 \ {0}.
template <bool Nine>
KOKKOS_INLINE_FUNCTION double neighbour_coef(const StencilFields& A, int i, int j, int di,
                                             int dj) {
  if (dj == 0) return di > 0 ? A.aE(i, j) : A.aW(i, j);
  if (di == 0) return dj > 0 ? A.aN(i, j) : A.aS(i, j);
  if constexpr (Nine) {
    if (dj > 0) return di > 0 ? A.aNE(i, j) : A.aNW(i, j);
    return di > 0 ? A.aSE(i, j) : A.aSW(i, j);
  } else {
    return 0.0;
  }
}

/// The tridiagonal system of one grid line; the neighbouring lines' values (minus side and
/// plus side, each with its along-line lower/upper diagonal couplings) go to the right-hand side.
template <bool Nine>
struct StencilLineSystem {
  const double *ap, *alo, *ahi, *rhs, *x;
  const double *am, *am_lo, *am_hi;  // minus-side line: straight, diagonal lower, diagonal upper
  const double *ap_, *ap_lo, *ap_hi; // plus-side line
  long s;    // stride along the line
  long off;  // stride to the neighbouring lines
  int n;
  bool has_minus, has_plus;
  KOKKOS_INLINE_FUNCTION double a(int k) const { return -alo[k * s]; }
  KOKKOS_INLINE_FUNCTION double b(int k) const { return ap[k * s]; }
  KOKKOS_INLINE_FUNCTION double c(int k) const { return -ahi[k * s]; }
  KOKKOS_INLINE_FUNCTION double d(int k) const {
    const long p = k * s;
    double v = rhs[p];
    if (has_minus) {
      const long q = p - off;
      v += am[p] * x[q];
      if constexpr (Nine) {
        if (k > 0) v += am_lo[p] * x[q - s];
        if (k + 1 < n) v += am_hi[p] * x[q + s];
      }
    }
    if (has_plus) {
      const long q = p + off;
      v += ap_[p] * x[q];
      if constexpr (Nine) {
        if (k > 0) v += ap_lo[p] * x[q - s];
        if (k + 1 < n) v += ap_hi[p] * x[q + s];
      }
    }
    return v;
  }
};

/// Most lines of one colour that one work item of ZebraLineSweep relaxes together.
constexpr int kMaxLineBlock = 16;

/// Fields of a packed line layout (LineFactor): the lines of one direction of a level, per
/// colour in the order ZebraLineSweep walks them, as their Thomas factorisation (the inverse
/// pivots and the eliminated upper diagonal, which depend only on the operator) with the
/// couplings that the sweeps still read.
enum LinePackField {
  kPackInvPivot = 0,  // 1 / pivot of the forward elimination
  kPackLo,            // along-line lower coefficient (x-lines: aW)
  kPackGamma,         // eliminated upper diagonal: -a_hi / pivot (0 at a line's end)
  kPackMinus,         // minus-side line (x-lines: aS), plus-side:
  kPackPlus,
  kPackFivePointFields,
  kPackMinusLo = kPackFivePointFields,  // nine-point corners (x-lines: aSW, aSE, aNW, aNE)
  kPackMinusHi,
  kPackPlusLo,
  kPackPlusHi,
  kPackNinePointFields
};

/// Entries per field that the lines of one colour take in a packed layout: `count` lines of
/// length n in work items of `block` lines (the last item padded).
KOKKOS_INLINE_FUNCTION long line_pack_entries(int count, int block, int n) {
  return static_cast<long>((count + block - 1) / block) * block * n;
}

/// Factors the line systems of one colour and direction into pack(field, e), e = pack_offset
/// (0 for colour 0; colour 1: line_pack_entries of colour 0) + (w n + k) block + m for line
/// 2 (w block + m) + colour, step k along the line: the lines of a work item sit side by side,
/// step after step. Per node it stores the Thomas elimination of serial_tridiag_solve (pivot
/// p_k = aP - (-a_lo) gamma_{k-1}, its inverse, gamma_k = -a_hi / p_k) and copies the couplings
/// that the sweeps read, so that ZebraLineSweep's blocked lines skip the divisions and the pivot
/// checks: a level's operator is fixed for all the sweeps of a solve (the finest) or of a
/// hierarchy (the coarse ones). Same operations in the same order as serial_tridiag_solve, so
/// the sweeps give the same bits. Launched like ZebraLineSweep (work item = up to `block`
/// lines); reduces (max) the 1-based index of a line with a zero or non-finite pivot.
template <bool Nine, int MaxBlock = kMaxLineBlock>
struct LineFactor {
  StencilFields A;
  View2D pack;
  int nx = 0, ny = 0, direction = 0, colour = 0;
  int block = 1;  ///< lines per work item, 1 .. MaxBlock
  int count = 0;  ///< lines of this colour
  long pack_offset = 0;

  KOKKOS_INLINE_FUNCTION void operator()(const int item, int& bad_line) const {
    const bool xdir = direction == 0;
    const int n = xdir ? nx : ny;
    const int k0 = item * block;
    const int nb = (k0 + block < count ? k0 + block : count) - k0;
    const long ps = static_cast<long>(pack.stride(0));
    double* const c0 = pack.data() + pack_offset + static_cast<long>(item) * block * n;
    // every field of a level has aP's layout: node (k, m) at base + k s + m step
    const long s0 = static_cast<long>(A.aP.stride(0)), s1 = static_cast<long>(A.aP.stride(1));
    const long s = xdir ? s0 : s1, off = xdir ? s1 : s0, step = 2 * off;
    const long base = (2 * k0 + colour) * off;
    const double* const ap = A.aP.data() + base;
    const double* const alo = (xdir ? A.aW : A.aS).data() + base;
    const double* const ahi = (xdir ? A.aE : A.aN).data() + base;
    const double* const am = (xdir ? A.aS : A.aW).data() + base;
    const double* const apl = (xdir ? A.aN : A.aE).data() + base;
    const double *am_lo = nullptr, *am_hi = nullptr, *ap_lo = nullptr, *ap_hi = nullptr;
    if constexpr (Nine) {
      am_lo = A.aSW.data() + base;
      am_hi = (xdir ? A.aSE : A.aNW).data() + base;
      ap_lo = (xdir ? A.aNW : A.aSE).data() + base;
      ap_hi = A.aNE.data() + base;
    }
    double gam[MaxBlock];
    // 1 where a pivot of line m was zero or not finite: a double like the rest of the step, so
    // that GCC vectorises the loops over the block's lines
    double bad[MaxBlock];
    auto step_k = [&](const int k, const bool first) {
      const bool hi = k + 1 < n;
      LIFTOFF_INDEPENDENT_ITERATIONS  // each m: its own line's entries
      for (int m = 0; m < nb; ++m) {
        const long p = k * s + m * step;
        double* const c = c0 + static_cast<long>(k) * block + m;
        const double ak = -alo[p];
        const double pivot = first ? ap[p] : ap[p] - ak * gam[m];
        const double size = kmath::fabs(pivot);  // NaN fails both tests below, inf the second
        const bool good = size > 0.0 && size <= kmath::kFiniteMax;
        bad[m] = good ? (first ? 0.0 : bad[m]) : 1.0;
        const double inv = 1.0 / pivot;
        gam[m] = hi ? -ahi[p] * inv : 0.0;
        c[kPackInvPivot * ps] = inv;
        c[kPackLo * ps] = alo[p];
        c[kPackGamma * ps] = gam[m];
        c[kPackMinus * ps] = am[p];
        c[kPackPlus * ps] = apl[p];
        if constexpr (Nine) {
          c[kPackMinusLo * ps] = am_lo[p];
          c[kPackMinusHi * ps] = am_hi[p];
          c[kPackPlusLo * ps] = ap_lo[p];
          c[kPackPlusHi * ps] = ap_hi[p];
        }
      }
    };
    if (n > 0) step_k(0, true);
    for (int k = 1; k < n; ++k) step_k(k, false);
    for (int m = 0; m < nb && n > 0; ++m) {
      const int line = 2 * (k0 + m) + colour;
      if (bad[m] != 0.0 && line + 1 > bad_line) bad_line = line + 1;
    }
  }
};

/// One colour of zebra line relaxation. direction 0: x-lines (line index j, length nx),
/// direction 1: y-lines (line index i, length ny). colour 0: even lines, 1: odd lines.
/// Work item w relaxes the `block` lines of this colour 2 (w block) + colour, ... (block <=
/// MaxBlock; launched over zebra_line_blocks(count, block) items, count = lines of the colour).
/// With block > 1 (and the direction's LineFactor pack; without one each line is solved alone)
/// the Thomas recurrences of those lines advance together, one along-line step
/// for all of them at a time: when the lines run across the layout's contiguous index (x-lines
/// under LayoutRight) the lines of a block are 2 doubles apart, so each cache line fetched serves
/// several lines instead of one. Every line sees exactly the operations of serial_tridiag_solve
/// in the same order, so the result is bitwise the same for every block width and every split of
/// the items over threads. Reduces (max) the 1-based index of a line whose tridiagonal solve met
/// a zero pivot (the reduction starts below 1: none); the lines of a pack are not checked here
/// (LineFactor checked them).
template <bool Nine, int MaxBlock = 1>
struct ZebraLineSweep {
  StencilFields A;
  View2D x, work;
  int nx = 0, ny = 0, direction = 0, colour = 0;
  int block = 1;  ///< lines per work item, 1 .. MaxBlock
  int count = 0;  ///< lines of this colour
  /// With block > 1: this direction's LineFactor pack (same block), whose factorisation and
  /// couplings the blocked lines read instead of the strided fields; pack_offset: this colour's.
  View2D pack;
  long pack_offset = 0;

  KOKKOS_INLINE_FUNCTION void operator()(const int item, int& bad_line) const {
    if constexpr (MaxBlock == 1) {
      solve_line(2 * item + colour, bad_line);
    } else {
      const int nlines = direction == 0 ? ny : nx;
      int k0 = item * block;
      int k1 = k0 + block < count ? k0 + block : count;  // colour-line indices [k0, k1)
      // The first and last grid lines lack a neighbour line: solved alone, so that the block
      // loop needs no per-line tests.
      if (k1 > k0 && 2 * k0 + colour == 0) solve_line(2 * k0++ + colour, bad_line);
      if (k1 > k0 && 2 * (k1 - 1) + colour == nlines - 1) solve_line(2 * --k1 + colour, bad_line);
      if (pack.data() != nullptr) {
        if (k1 > k0) solve_block(item, k0, k1 - k0);
      } else {  // no factored pack (Multigrid builds one wherever block > 1): lines alone
        for (int k = k0; k < k1; ++k) solve_line(2 * k + colour, bad_line);
      }
    }
  }

  /// One line alone (serial_tridiag_solve on the line's system).
  KOKKOS_INLINE_FUNCTION void solve_line(const int line, int& bad_line) const {
    const long s0 = static_cast<long>(x.stride(0)), s1 = static_cast<long>(x.stride(1));
    StencilLineSystem<Nine> sys;
    long base;
    auto ptr = [&](const View2D& v) -> const double* {
      return v.data() != nullptr ? v.data() + base : nullptr;
    };
    if (direction == 0) {  // x-line at j: along W/E; minus line S (SW, SE), plus line N (NW, NE)
      base = line * s1;
      sys.n = nx;
      sys.s = s0;
      sys.off = s1;
      sys.has_minus = line > 0;
      sys.has_plus = line + 1 < ny;
      sys.alo = ptr(A.aW);
      sys.ahi = ptr(A.aE);
      sys.am = ptr(A.aS);
      sys.ap_ = ptr(A.aN);
      sys.am_lo = ptr(A.aSW);
      sys.am_hi = ptr(A.aSE);
      sys.ap_lo = ptr(A.aNW);
      sys.ap_hi = ptr(A.aNE);
    } else {  // y-line at i: along S/N; minus line W (SW, NW), plus line E (SE, NE)
      base = line * s0;
      sys.n = ny;
      sys.s = s1;
      sys.off = s0;
      sys.has_minus = line > 0;
      sys.has_plus = line + 1 < nx;
      sys.alo = ptr(A.aS);
      sys.ahi = ptr(A.aN);
      sys.am = ptr(A.aW);
      sys.ap_ = ptr(A.aE);
      sys.am_lo = ptr(A.aSW);
      sys.am_hi = ptr(A.aNW);
      sys.ap_lo = ptr(A.aSE);
      sys.ap_hi = ptr(A.aNE);
    }
    sys.ap = A.aP.data() + base;
    sys.rhs = A.b.data() + base;
    sys.x = x.data() + base;
    const StridedLine xl{x.data() + base, sys.s};
    const StridedLine wl{work.data() + base, sys.s};
    const int info = serial_tridiag_solve(sys.n, sys, wl, xl);
    if (info != 0 && line + 1 > bad_line) bad_line = line + 1;
  }

  /// nb (<= MaxBlock) lines of colour-line indices k0 .. k0 + nb - 1 of work item `item`, each
  /// with both neighbour lines, from the LineFactor pack (which checked the pivots): the
  /// arithmetic of serial_tridiag_solve and StencilLineSystem line by line, the forward pass
  /// x_k = (d_k - a_k x_{k-1}) / p_k with the stored 1 / p_k and the back substitution with the
  /// stored gamma, with the loop over the lines innermost.
  KOKKOS_INLINE_FUNCTION void solve_block(const int item, const int k0, const int nb) const {
    const int line0 = 2 * k0 + colour;
    const long s0 = static_cast<long>(x.stride(0)), s1 = static_cast<long>(x.stride(1));
    const bool xdir = direction == 0;
    const long s = xdir ? s0 : s1;    // along the lines
    const long off = xdir ? s1 : s0;  // to the neighbouring lines
    const long step = 2 * off;        // between the lines of the block
    const int n = xdir ? nx : ny;
    const long base = line0 * off;
    // pack entry (k, m) at c + k block + m
    const long ps = static_cast<long>(pack.stride(0));
    const double* c = pack.data() + pack_offset + static_cast<long>(item) * block * n +
                      (k0 - item * block);
    const double* inv = c + kPackInvPivot * ps;
    const double* alo = c + kPackLo * ps;
    const double* gam = c + kPackGamma * ps;
    const double* am = c + kPackMinus * ps;
    const double* apl = c + kPackPlus * ps;
    const double *am_lo = nullptr, *am_hi = nullptr, *ap_lo = nullptr, *ap_hi = nullptr;
    if constexpr (Nine) {
      am_lo = c + kPackMinusLo * ps;
      am_hi = c + kPackMinusHi * ps;
      ap_lo = c + kPackPlusLo * ps;
      ap_hi = c + kPackPlusHi * ps;
    }
    const double* rhs = A.b.data() + base;
    double* xv = x.data() + base;
    // d(k) of StencilLineSystem (both neighbour lines present): grid index p, pack entry e
    auto d = [&](const long p, const long e, const bool lo, const bool hi) -> double {
      double v = rhs[p];
      const long qm = p - off, qp = p + off;
      v += am[e] * xv[qm];
      if constexpr (Nine) {
        if (lo) v += am_lo[e] * xv[qm - s];
        if (hi) v += am_hi[e] * xv[qm + s];
      }
      v += apl[e] * xv[qp];
      if constexpr (Nine) {
        if (lo) v += ap_lo[e] * xv[qp - s];
        if (hi) v += ap_hi[e] * xv[qp + s];
      }
      return v;
    };
    // The lines of the block are disjoint: each iteration over m reads and writes only its own
    // line's entries (and reads the neighbouring lines of the other colour).
    double xk[MaxBlock];
    const bool hi0 = n > 1;
    LIFTOFF_INDEPENDENT_ITERATIONS
    for (int m = 0; m < nb; ++m) {
      const long p = m * step;
      xk[m] = d(p, m, false, hi0) * inv[m];
      xv[p] = xk[m];
    }
    for (int k = 1; k < n; ++k) {
      const long pk = k * s, ek = static_cast<long>(k) * block;
      const bool hi = k + 1 < n;
      LIFTOFF_INDEPENDENT_ITERATIONS
      for (int m = 0; m < nb; ++m) {
        const long p = pk + m * step, e = ek + m;
        const double ak = -alo[e];
        xk[m] = (d(p, e, true, hi) - ak * xk[m]) * inv[e];
        xv[p] = xk[m];
      }
    }
    for (int k = n - 2; k >= 0; --k) {
      const long pk = k * s, ek = static_cast<long>(k) * block;
      LIFTOFF_INDEPENDENT_ITERATIONS
      for (int m = 0; m < nb; ++m) {
        const long p = pk + m * step, e = ek + m;
        xk[m] = xv[p] - gam[e] * xk[m];
        xv[p] = xk[m];
      }
    }
  }
};

/// Work items of a zebra sweep over `count` lines of one colour, `block` lines per item.
KOKKOS_INLINE_FUNCTION int zebra_line_blocks(int count, int block) {
  return (count + block - 1) / block;
}

/// Number of lines of one colour among nlines.
inline int zebra_lines_of_colour(int nlines, int colour) { return (nlines - colour + 1) / 2; }

/// `sweeps` alternating zebra sweeps (x-lines even, odd, then y-lines even, odd) of a small
/// level in one work item: the colours in the order of separate ZebraLineSweep launches, each
/// line as ZebraLineSweep solves it (from the direction's LineFactor pack where the level has
/// one, in the level's blocks), so the result is the same bits; one launch instead of 4 per
/// sweep (on the coarsest level 80 per cycle, each a fork and join of every thread).
/// Reduces (max) 0 or, for the first colour with a zero pivot, its largest failing line + 1 +
/// direction * kSerialRelaxDirection; later sweeps are then skipped.
constexpr int kSerialRelaxDirection = 1 << 28;
template <bool Nine>
struct ZebraRelaxSerial {
  StencilFields A;
  View2D x, work;
  int nx = 0, ny = 0, sweeps = 1;
  View2D pack[2];                 ///< per direction: the level's pack, or empty (lines alone)
  int block[2] = {1, 1};          ///< per direction: the pack's block
  long pack_colour1[2] = {0, 0};  ///< per direction: colour 1's offset in the pack
  /// per direction and colour: LineFactor's reduction for the pack's lines (their pivots are
  /// not checked again here), <= 0 for none
  int pack_bad[2][2] = {{0, 0}, {0, 0}};
  KOKKOS_INLINE_FUNCTION void operator()(const int, int& failure) const { relax(sweeps, failure); }
  /// The work item's sweeps, `n` of them (SerialCycle runs one level's pre-, post- and coarsest
  /// sweeps through this).
  KOKKOS_INLINE_FUNCTION void relax(const int n, int& failure) const {
    for (int sweep = 0; sweep < n; ++sweep)
      for (int direction = 0; direction < 2; ++direction)
        for (int colour = 0; colour < 2; ++colour) {
          const int count = ((direction == 0 ? ny : nx) - colour + 1) / 2;  // zebra_lines_of_colour
          int bad_line = 0;
          if (pack[direction].data() != nullptr) {
            const int b = block[direction];
            const ZebraLineSweep<Nine, kMaxLineBlock> op{
                A,     x, work,  nx, ny, direction, colour, b, count, pack[direction],
                colour == 0 ? 0 : pack_colour1[direction]};
            const int items = zebra_line_blocks(count, b);
            for (int k = 0; k < items; ++k) op(k, bad_line);
            if (pack_bad[direction][colour] > bad_line) bad_line = pack_bad[direction][colour];
          } else {
            const ZebraLineSweep<Nine, 1> op{A,     x, work,  nx,       ny, direction,
                                             colour, 1, count, View2D(), 0};
            for (int k = 0; k < count; ++k) op(k, bad_line);
          }
          if (bad_line > 0) {
            const int code = bad_line + direction * kSerialRelaxDirection;
            if (code > failure) failure = code;
            return;
          }
        }
  }
};

/// q = A e (the operator without its right-hand side) at node (i, j). Interior: the node is
/// known to have all eight neighbours, so the tests fold away (the same sums otherwise).
template <bool Nine, bool Interior = false>
KOKKOS_INLINE_FUNCTION double apply_operator(const StencilFields& A, const View2D& e, int nx,
                                             int ny, int i, int j) {
  const bool w = Interior || i > 0, east = Interior || i + 1 < nx;
  const bool s = Interior || j > 0, n = Interior || j + 1 < ny;
  double q = A.aP(i, j) * e(i, j);
  if (w) q -= A.aW(i, j) * e(i - 1, j);
  if (east) q -= A.aE(i, j) * e(i + 1, j);
  if (s) q -= A.aS(i, j) * e(i, j - 1);
  if (n) q -= A.aN(i, j) * e(i, j + 1);
  if constexpr (Nine) {
    if (w && s) q -= A.aSW(i, j) * e(i - 1, j - 1);
    if (east && s) q -= A.aSE(i, j) * e(i + 1, j - 1);
    if (w && n) q -= A.aNW(i, j) * e(i - 1, j + 1);
    if (east && n) q -= A.aNE(i, j) * e(i + 1, j + 1);
  }
  return q;
}

/// apply_operator along row i for j = 0 .. ny - 1, calling f(j, q): the same sums in the same
/// order, with the neighbour tests taken once per row for its interior nodes.
template <bool Nine, class F>
KOKKOS_FORCEINLINE_FUNCTION void apply_operator_row(const StencilFields& A, const View2D& e,
                                                    int nx, int ny, int i, const F& f) {
  if (i == 0 || i + 1 >= nx || ny < 3) {
    for (int j = 0; j < ny; ++j) f(j, apply_operator<Nine>(A, e, nx, ny, i, j));
    return;
  }
  f(0, apply_operator<Nine>(A, e, nx, ny, i, 0));
  for (int j = 1; j + 1 < ny; ++j) f(j, apply_operator<Nine, true>(A, e, nx, ny, i, j));
  f(ny - 1, apply_operator<Nine>(A, e, nx, ny, i, ny - 1));
}

/// r = b - A x row by row (row = fixed i), with partial(i) = sum_j r(i,j)^2.
template <bool Nine>
struct ResidualRows {
  StencilFields A;
  View2D x, r;
  View1D partial;
  int nx = 0, ny = 0;
  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    double sum = 0.0;
    apply_operator_row<Nine>(A, x, nx, ny, i, [&](const int j, const double q) {
      const double v = A.b(i, j) - q;
      r(i, j) = v;
      sum += v * v;
    });
    partial(i) = sum;
  }
};

/// mask = 1 where the equation couples to a neighbour, 0 for decoupled (Dirichlet) nodes.
template <bool Nine>
struct CouplingMask {
  StencilFields A;
  View2D mask;
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j) const {
    bool coupled = false;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di)
        if ((di != 0 || dj != 0) && neighbour_coef<Nine>(A, i, j, di, dj) != 0.0) coupled = true;
    mask(i, j) = coupled ? 1.0 : 0.0;
  }
};

/// Coarse neighbours of fine index i in one direction of n fine points, coarsened (c = 2, nc =
/// n / 2 + 1 coarse points: fine 0, 2, 4, ... and n - 1) or kept (c = 1). lo == hi for a fine
/// point that is itself a coarse point.
KOKKOS_INLINE_FUNCTION void coarse_neighbours(int i, int n, int c, int& lo, int& hi) {
  if (c == 1) {
    lo = hi = i;
  } else if (i == n - 1) {
    lo = hi = n / 2;
  } else if (i % 2 == 0) {
    lo = hi = i / 2;
  } else {
    lo = i / 2;
    hi = lo + 1;
  }
}

/// Fine index of coarse point I.
KOKKOS_INLINE_FUNCTION int fine_of_coarse(int I, int n, int c) {
  if (c == 1) return I;
  const int f = 2 * I;
  return f > n - 1 ? n - 1 : f;
}

/// Prolongation weights of one level: node (i, j) receives
///   w00 x_c(il, jl) + w10 x_c(ih, jl) + w01 x_c(il, jh) + w11 x_c(ih, jh)
/// with (il, ih), (jl, jh) from coarse_neighbours (slots with lo == hi are unused and zero).
struct ProlongationWeights {
  View2D w00, w10, w01, w11;
};

/// Weight of fine node (i, j) towards coarse node (I, J) (0 when not a neighbour).
KOKKOS_INLINE_FUNCTION double prolongation_weight(const ProlongationWeights& P, int nx, int ny,
                                                  int cx, int cy, int i, int j, int I, int J) {
  int il, ih, jl, jh;
  coarse_neighbours(i, nx, cx, il, ih);
  coarse_neighbours(j, ny, cy, jl, jh);
  double w = 0.0;
  if (I == il && J == jl) w += P.w00(i, j);
  if (ih != il && I == ih && J == jl) w += P.w10(i, j);
  if (jh != jl && I == il && J == jh) w += P.w01(i, j);
  if (ih != il && jh != jl && I == ih && J == jh) w += P.w11(i, j);
  return w;
}

/// Which of fine index i's coarse neighbours (coarse_neighbours) coarse index I is: 0 (lo), 1 (hi,
/// when distinct from lo) or -1 (neither). prolongation_weight(i, j, I, J) is the weight of slot
/// (slot(i, I), slot(j, J)) (w00, w10, w01, w11), or 0 when either slot is -1.
KOKKOS_INLINE_FUNCTION int coarse_slot(int i, int n, int c, int I) {
  int lo, hi;
  coarse_neighbours(i, n, c, lo, hi);
  if (I == lo) return 0;
  return (hi != lo && I == hi) ? 1 : -1;
}

/// The weight of slot (a, b) of fine node (i, j) (a, b from coarse_slot; 0 when either is -1).
/// Equals prolongation_weight(...) bit for bit, except that it gives +0.0 for a weight of -0.0.
KOKKOS_INLINE_FUNCTION double slot_weight(const ProlongationWeights& P, int i, int j, int a,
                                          int b) {
  if (a < 0 || b < 0) return 0.0;
  if (b == 0) return a == 0 ? P.w00(i, j) : P.w10(i, j);
  return a == 0 ? P.w01(i, j) : P.w11(i, j);
}

/// Weights of coarse points (identity) and of points between two coarse points on a grid line
/// (the stencil collapsed across the line, as in Dendy's black-box multigrid: aW' = aW + aNW +
/// aSW, aE' likewise, weights aW' / d and aE' / d with d = aP - aN - aS, the collapsed diagonal).
/// The true diagonal matters: it keeps couplings to eliminated Dirichlet nodes, and in rows
/// without diagonal dominance (a Couette flux F = Lambda H that changes across a step) the
/// weights reproduce the operator's smooth near-null vector (F x = const), not constants.
/// Centre points: CentreWeights.
template <bool Nine>
struct EdgeWeights {
  StencilFields A;
  View2D mask;
  ProlongationWeights P;
  int nx = 0, ny = 0, cx = 2, cy = 2;
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j) const {
    int il, ih, jl, jh;
    coarse_neighbours(i, nx, cx, il, ih);
    coarse_neighbours(j, ny, cy, jl, jh);
    double w00 = 0.0, w10 = 0.0, w01 = 0.0;
    const double m = mask(i, j);
    if (il == ih && jl == jh) {
      w00 = m;  // a Dirichlet coarse point passes no correction on
    } else if (jl == jh) {  // between coarse points along x
      double lo = A.aW(i, j), hi = A.aE(i, j);
      if constexpr (Nine) {
        lo += A.aNW(i, j) + A.aSW(i, j);
        hi += A.aNE(i, j) + A.aSE(i, j);
      }
      double sum = A.aP(i, j) - A.aN(i, j) - A.aS(i, j);
      if (!(sum > 0.0)) sum = lo + hi;
      if (sum != 0.0 && m != 0.0) {
        w00 = lo / sum * mask(i - 1, j);
        w10 = hi / sum * mask(i + 1, j);
      }
    } else if (il == ih) {  // between coarse points along y
      double lo = A.aS(i, j), hi = A.aN(i, j);
      if constexpr (Nine) {
        lo += A.aSW(i, j) + A.aSE(i, j);
        hi += A.aNW(i, j) + A.aNE(i, j);
      }
      double sum = A.aP(i, j) - A.aW(i, j) - A.aE(i, j);
      if (!(sum > 0.0)) sum = lo + hi;
      if (sum != 0.0 && m != 0.0) {
        w00 = lo / sum * mask(i, j - 1);
        w01 = hi / sum * mask(i, j + 1);
      }
    }
    P.w00(i, j) = w00;
    P.w10(i, j) = w10;
    P.w01(i, j) = w01;
    P.w11(i, j) = 0.0;
  }
};

/// Weights of centre points (between coarse points in both directions): the node's equation
/// with its eight neighbours' interpolated values, e = sum a_nb e_nb / aP.
template <bool Nine>
struct CentreWeights {
  StencilFields A;
  View2D mask;
  ProlongationWeights P;
  int nx = 0, ny = 0, cx = 2, cy = 2;
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j) const {
    int il, ih, jl, jh;
    coarse_neighbours(i, nx, cx, il, ih);
    coarse_neighbours(j, ny, cy, jl, jh);
    if (il == ih || jl == jh) return;
    double w[4] = {0.0, 0.0, 0.0, 0.0}, sum = 0.0;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const double a = neighbour_coef<Nine>(A, i, j, di, dj);
        if (a == 0.0) continue;
        sum += a;
        w[0] += a * prolongation_weight(P, nx, ny, cx, cy, i + di, j + dj, il, jl);
        w[1] += a * prolongation_weight(P, nx, ny, cx, cy, i + di, j + dj, ih, jl);
        w[2] += a * prolongation_weight(P, nx, ny, cx, cy, i + di, j + dj, il, jh);
        w[3] += a * prolongation_weight(P, nx, ny, cx, cy, i + di, j + dj, ih, jh);
      }
    const double diag = A.aP(i, j) > 0.0 ? A.aP(i, j) : sum;
    const double scale = (diag != 0.0 && mask(i, j) != 0.0) ? 1.0 / diag : 0.0;
    P.w00(i, j) = w[0] * scale;
    P.w10(i, j) = w[1] * scale;
    P.w01(i, j) = w[2] * scale;
    P.w11(i, j) = w[3] * scale;
  }
};

/// The transposed stencil AT (row p of A^T holds A(q, p)), used to build the restriction of
/// convection-dominated (non-symmetric) systems from A^T rather than A (de Zeeuw 1990).
template <bool Nine>
struct TransposeStencil {
  StencilFields A, AT;
  int nx = 0, ny = 0;
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j) const {
    const bool e = i + 1 < nx, w = i > 0, n = j + 1 < ny, s = j > 0;
    AT.aE(i, j) = e ? A.aW(i + 1, j) : 0.0;
    AT.aW(i, j) = w ? A.aE(i - 1, j) : 0.0;
    AT.aN(i, j) = n ? A.aS(i, j + 1) : 0.0;
    AT.aS(i, j) = s ? A.aN(i, j - 1) : 0.0;
    if constexpr (Nine) {
      AT.aNE(i, j) = (e && n) ? A.aSW(i + 1, j + 1) : 0.0;
      AT.aNW(i, j) = (w && n) ? A.aSE(i - 1, j + 1) : 0.0;
      AT.aSE(i, j) = (e && s) ? A.aNW(i + 1, j - 1) : 0.0;
      AT.aSW(i, j) = (w && s) ? A.aNE(i - 1, j - 1) : 0.0;
    }
  }
};

/// First half of the coarse operator R A P: the product T = A P on the fine grid, A in matrix
/// form (diagonal aP, off-diagonals -a_nb). Row (i, j) of A P is non-zero only at coarse nodes
/// (lo_i + dI, lo_j + dJ), dI, dJ in {-1, 0, 1}, with lo the first of coarse_neighbours (the
/// fine neighbours' coarse neighbours lie there); it is stored as T(i, j, 3 (dI + 1) + dJ + 1).
template <bool Nine>
struct OperatorTimesProlongation {
  StencilFields A;  // fine
  ProlongationWeights P;
  View3D T;  // (nx, ny, 9)
  int nx = 0, ny = 0, cx = 2, cy = 2;
  KOKKOS_FORCEINLINE_FUNCTION void operator()(const int i, const int j) const {
    double acc[3][3] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};  // [dI+1][dJ+1]
    // coarse neighbours of the fine rows i - 1 .. i + 1 and columns j - 1 .. j + 1, relative
    // to lo of row i and column j (the window's centre)
    int il[3], ih[3], jl[3], jh[3];
    int loi, loj, unused;
    coarse_neighbours(i, nx, cx, loi, unused);
    coarse_neighbours(j, ny, cy, loj, unused);
    for (int t = 0; t < 3; ++t) {
      il[t] = ih[t] = jl[t] = jh[t] = 0;
      const int qi = i - 1 + t, qj = j - 1 + t;
      if (qi >= 0 && qi < nx) coarse_neighbours(qi, nx, cx, il[t], ih[t]);
      if (qj >= 0 && qj < ny) coarse_neighbours(qj, ny, cy, jl[t], jh[t]);
      il[t] -= loi;
      ih[t] -= loi;
      jl[t] -= loj;
      jh[t] -= loj;
    }
    // the stencil's entries in matrix form: centre, E, W, N, S (and NE, NW, SE, SW)
    constexpr int kEntries = Nine ? 9 : 5;
    const int odi[9] = {0, 1, -1, 0, 0, 1, -1, 1, -1};
    const int odj[9] = {0, 0, 0, 1, -1, 1, 1, -1, -1};
    for (int k = 0; k < kEntries; ++k) {
      const int qi = i + odi[k], qj = j + odj[k];
      if (qi < 0 || qi >= nx || qj < 0 || qj >= ny) continue;
      const double apq = k == 0 ? A.aP(i, j) : -neighbour_coef<Nine>(A, i, j, odi[k], odj[k]);
      if (apq == 0.0) continue;
      const int ti = odi[k] + 1, tj = odj[k] + 1;
      const int a0 = il[ti] + 1, a1 = ih[ti] + 1, b0 = jl[tj] + 1, b1 = jh[tj] + 1;
      acc[a0][b0] += apq * P.w00(qi, qj);
      if (a1 != a0) acc[a1][b0] += apq * P.w10(qi, qj);
      if (b1 != b0) {
        acc[a0][b1] += apq * P.w01(qi, qj);
        if (a1 != a0) acc[a1][b1] += apq * P.w11(qi, qj);
      }
    }
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) T(i, j, 3 * a + b) = acc[a][b];
  }
};

/// Second half: the coarse operator R T = R A P, nine-point, in Patankar's convention, per
/// coarse node. R is the transpose of the weights Q (Q = P: Galerkin; Q from A^T:
/// Petrov-Galerkin). Together with OperatorTimesProlongation this forms each fine product
/// once (9 A entries x 4 weights per fine node, 9 x 9 per coarse node) instead of per coarse
/// node over the whole 5 x 5 fine neighbourhood.
struct GalerkinOperator {
  ProlongationWeights Q;
  View3D T;          // A P on the fine grid (OperatorTimesProlongation)
  StencilFields C;   // coarse (b untouched)
  int nx = 0, ny = 0, cx = 2, cy = 2, ncx = 0, ncy = 0;
  KOKKOS_FORCEINLINE_FUNCTION void operator()(const int I, const int J) const {
    double acc[3][3] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};  // [dI+1][dJ+1]
    const int fi = fine_of_coarse(I, nx, cx), fj = fine_of_coarse(J, ny, cy);
    for (int pi = fi - 1; pi <= fi + 1; ++pi) {
      if (pi < 0 || pi >= nx) continue;
      const int a = coarse_slot(pi, nx, cx, I);
      if (a < 0) continue;
      int loi, hii;
      coarse_neighbours(pi, nx, cx, loi, hii);
      for (int pj = fj - 1; pj <= fj + 1; ++pj) {
        if (pj < 0 || pj >= ny) continue;
        const int b = coarse_slot(pj, ny, cy, J);
        const double wp = slot_weight(Q, pi, pj, a, b);
        if (wp == 0.0) continue;
        int loj, hij;
        coarse_neighbours(pj, ny, cy, loj, hij);
        for (int eI = -1; eI <= 1; ++eI) {
          const int kI = I + eI - loi;  // T's window offset of coarse row I + eI
          if (kI < -1 || kI > 1) continue;  // outside the window: A P is zero there
          for (int eJ = -1; eJ <= 1; ++eJ) {
            const int kJ = J + eJ - loj;
            if (kJ < -1 || kJ > 1) continue;
            acc[eI + 1][eJ + 1] += wp * T(pi, pj, 3 * (kI + 1) + kJ + 1);
          }
        }
      }
    }
    double p = acc[1][1];
    const bool empty_row = p == 0.0;
    if (empty_row) p = 1.0;  // no fine equation maps here: keep the correction at zero
    C.aP(I, J) = p;
    C.aE(I, J) = I + 1 < ncx ? -acc[2][1] : 0.0;
    C.aW(I, J) = I > 0 ? -acc[0][1] : 0.0;
    C.aN(I, J) = J + 1 < ncy ? -acc[1][2] : 0.0;
    C.aS(I, J) = J > 0 ? -acc[1][0] : 0.0;
    C.aNE(I, J) = (I + 1 < ncx && J + 1 < ncy) ? -acc[2][2] : 0.0;
    C.aNW(I, J) = (I > 0 && J + 1 < ncy) ? -acc[0][2] : 0.0;
    C.aSE(I, J) = (I + 1 < ncx && J > 0) ? -acc[2][0] : 0.0;
    C.aSW(I, J) = (I > 0 && J > 0) ? -acc[0][0] : 0.0;
  }
};

/// Coarse right-hand side = Q^T r; coarse initial guess = 0.
struct RestrictResidual {
  View2D r;  // fine
  ProlongationWeights P;  // the restriction's weights Q
  View2D bc, xc;  // coarse
  int nx = 0, ny = 0, cx = 2, cy = 2;
  // Sum over the fine neighbourhood in the order pi, then pj, of w r with w =
  // prolongation_weight (the slots found once per fine row and column).
  /// Coarse node (I, J) in the interior of standard coarsening (cx = cy = 2, I >= 1,
  /// 2 I + 1 <= nx - 2, likewise J): fine rows 2I - 1, 2I, 2I + 1 see I as their upper, own and
  /// lower coarse neighbour (slots 1, 0, 0), likewise the columns: operator()'s loop with the
  /// slots written out (same terms, same order).
  KOKKOS_FORCEINLINE_FUNCTION void interior(const int I, const int J) const {
    const int fi = 2 * I, fj = 2 * J;
    double sum = 0.0;
    add(sum, P.w11(fi - 1, fj - 1), fi - 1, fj - 1);
    add(sum, P.w10(fi - 1, fj), fi - 1, fj);
    add(sum, P.w10(fi - 1, fj + 1), fi - 1, fj + 1);
    for (int pi = fi; pi <= fi + 1; ++pi) {
      add(sum, P.w01(pi, fj - 1), pi, fj - 1);
      add(sum, P.w00(pi, fj), pi, fj);
      add(sum, P.w00(pi, fj + 1), pi, fj + 1);
    }
    bc(I, J) = sum;
    xc(I, J) = 0.0;
  }
  /// sum += w r(pi, pj) where w != 0 (a member, not a lambda: GCC does not always inline a
  /// lambda once the row sits inside a bigger kernel such as SerialCycle).
  KOKKOS_FORCEINLINE_FUNCTION void add(double& sum, const double w, const int pi,
                                       const int pj) const {
    if (w != 0.0) sum += w * r(pi, pj);
  }

  /// Coarse row I whole (for_nodes on host backends; nJ coarse columns).
  KOKKOS_FORCEINLINE_FUNCTION void row(const int I, const int nJ) const {
    if (!(cx == 2 && cy == 2 && I >= 1 && 2 * I + 1 <= nx - 2)) {
      for (int J = 0; J < nJ; ++J) (*this)(I, J);
      return;
    }
    const int J1 = (ny - 3) / 2;  // last interior column: 2 J + 1 <= ny - 2
    int J = 0;
    for (; J < 1 && J < nJ; ++J) (*this)(I, J);
    for (; J <= J1 && J < nJ; ++J) interior(I, J);
    for (; J < nJ; ++J) (*this)(I, J);
  }

  KOKKOS_FORCEINLINE_FUNCTION void operator()(const int I, const int J) const {
    if (cx == 2 && cy == 2 && I >= 1 && 2 * I + 1 <= nx - 2 && J >= 1 && 2 * J + 1 <= ny - 2) {
      interior(I, J);
      return;
    }
    const int fi = fine_of_coarse(I, nx, cx), fj = fine_of_coarse(J, ny, cy);
    int bs[3];
    for (int t = 0; t < 3; ++t) {
      const int pj = fj - 1 + t;
      bs[t] = (pj < 0 || pj >= ny) ? -1 : coarse_slot(pj, ny, cy, J);
    }
    double sum = 0.0;
    for (int pi = fi - 1; pi <= fi + 1; ++pi) {
      if (pi < 0 || pi >= nx) continue;
      const int a = coarse_slot(pi, nx, cx, I);
      if (a < 0) continue;
      for (int t = 0; t < 3; ++t) {
        const int pj = fj - 1 + t;
        const double w = slot_weight(P, pi, pj, a, bs[t]);
        if (w != 0.0) sum += w * r(pi, pj);
      }
    }
    bc(I, J) = sum;
    xc(I, J) = 0.0;
  }
};

/// The prolonged correction at fine node (i, j).
/// prolonged() with the coarse neighbours (il, ih) of i and (jl, jh) of j already found.
KOKKOS_FORCEINLINE_FUNCTION double prolonged_from(const ProlongationWeights& P, const View2D& xc,
                                                  int i, int j, int il, int ih, int jl, int jh) {
  double e = P.w00(i, j) * xc(il, jl);
  if (ih != il) e += P.w10(i, j) * xc(ih, jl);
  if (jh != jl) e += P.w01(i, j) * xc(il, jh);
  if (ih != il && jh != jl) e += P.w11(i, j) * xc(ih, jh);
  return e;
}
KOKKOS_INLINE_FUNCTION double prolonged(const ProlongationWeights& P, const View2D& xc, int nx,
                                        int ny, int cx, int cy, int i, int j) {
  int il, ih, jl, jh;
  coarse_neighbours(i, nx, cx, il, ih);
  coarse_neighbours(j, ny, cy, jl, jh);
  return prolonged_from(P, xc, i, j, il, ih, jl, jh);
}

/// x += scale * P xc (overwrite = true: x = P xc), row by row.
struct ProlongCorrection {
  View2D x, xc;
  ProlongationWeights P;
  double scale = 1.0;
  int nx = 0, ny = 0, cx = 2, cy = 2;
  bool overwrite = false;
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j) const {
    const double e = scale * prolonged(P, xc, nx, ny, cx, cy, i, j);
    x(i, j) = overwrite ? e : x(i, j) + e;
  }
  /// Row i whole (for_nodes on host backends): prolonged() with the row's coarse neighbours
  /// found once; coarsened in y (cy = 2), the row runs in pairs of an even node (one coarse
  /// neighbour in y) and an odd one (two), with the same sums.
  KOKKOS_INLINE_FUNCTION void row(const int i, const int) const {
    int il, ih;
    coarse_neighbours(i, nx, cx, il, ih);
    if (cy == 2 && ny >= 2) {
      if (ih != il)
        coarsened_row<true>(i, il, ih);
      else
        coarsened_row<false>(i, il, ih);
      return;
    }
    for (int j = 0; j < ny; ++j) {
      int jl, jh;
      coarse_neighbours(j, ny, cy, jl, jh);
      set(i, j, prolonged_from(P, xc, i, j, il, ih, jl, jh));
    }
  }

 private:
  KOKKOS_FORCEINLINE_FUNCTION void set(const int i, const int j, const double p) const {
    const double e = scale * p;
    x(i, j) = overwrite ? e : x(i, j) + e;
  }
  /// Row i with cy = 2: fine j = 2J has coarse neighbour J alone, j = 2J + 1 (< ny - 1) J and
  /// J + 1, and the last node j = ny - 1 the last coarse node ny / 2 (coarse_neighbours).
  /// TwoI: ih != il (passing il for ih otherwise lets the compiler fold that test away).
  template <bool TwoI>
  KOKKOS_FORCEINLINE_FUNCTION void coarsened_row(const int i, const int il, const int ih_) const {
    const int ih = TwoI ? ih_ : il;
    int j = 0;
    for (; j + 2 < ny; j += 2) {
      const int J = j / 2;
      set(i, j, prolonged_from(P, xc, i, j, il, ih, J, J));
      set(i, j + 1, prolonged_from(P, xc, i, j + 1, il, ih, J, J + 1));
    }
    if (j + 1 < ny) {  // an even node before the last
      set(i, j, prolonged_from(P, xc, i, j, il, ih, j / 2, j / 2));
      ++j;
    }
    set(i, j, prolonged_from(P, xc, i, j, il, ih, ny / 2, ny / 2));  // j = ny - 1
  }
};

/// Most levels SerialCycle takes (a hierarchy with more small levels runs them as separate
/// launches).
constexpr int kMaxSerialLevels = 12;

/// The V-cycle below a level whose levels are all small, in one work item: on each level the
/// pre-sweeps (ZebraRelaxSerial), the residual (ResidualRows) and its restriction
/// (RestrictResidual) to the next, the coarsest level's sweeps, then back up the correction
/// (ProlongCorrection) and the post-sweeps: the kernels of Multigrid::cycle in the same order,
/// each node's arithmetic the same (the transfers through NodeRows, as for_nodes runs them on
/// host backends), so the result is the same bits, in one launch instead of about five per
/// level (each a fork and join of every thread). Entry k of the arrays is the k-th small level
/// (Multigrid's serial_from_ + k); a launch runs the cycle from entry `first` down to n - 1.
/// Reduces (max) 0 or, for the first zero pivot, ZebraRelaxSerial's code + k * 2^29 for the
/// entry k where it met it; the cycle then stops.
struct SerialCycle {
  static constexpr long kLevelCode = 2L * kSerialRelaxDirection;
  ZebraRelaxSerial<true> relax[kMaxSerialLevels];
  ResidualRows<true> residual[kMaxSerialLevels];             ///< one item per row i
  NodeRows<RestrictResidual> restriction[kMaxSerialLevels];  ///< level k to k + 1
  NodeRows<ProlongCorrection> prolong[kMaxSerialLevels];     ///< level k + 1 into k
  int rows[kMaxSerialLevels] = {};         ///< per level: nx (residual and prolong rows)
  int coarse_rows[kMaxSerialLevels] = {};  ///< per level: the next level's nx (restriction rows)
  int first = 0, n = 0;
  int pre = 1, post = 1, coarsest = 1;

  KOKKOS_INLINE_FUNCTION void operator()(const int, long& failure) const {
    for (int k = first; k + 1 < n; ++k) {
      if (!relaxed(k, pre, failure)) return;
      for (int i = 0; i < rows[k]; ++i) residual[k](i);
      for (int i = 0; i < coarse_rows[k]; ++i) restriction[k](i);
    }
    if (!relaxed(n - 1, coarsest, failure)) return;
    for (int k = n - 2; k >= first; --k) {
      for (int i = 0; i < rows[k]; ++i) prolong[k](i);
      if (!relaxed(k, post, failure)) return;
    }
  }
  /// Entry k's `sweeps`; false, with failure set, at a zero pivot.
  KOKKOS_INLINE_FUNCTION bool relaxed(const int k, const int sweeps, long& failure) const {
    int bad = 0;
    relax[k].relax(sweeps, bad);
    if (bad > 0) failure = bad + k * kLevelCode;
    return bad <= 0;
  }
};

/// Full-multigrid start: decoupled (Dirichlet) nodes take their value b/aP, the others 0.
struct DirichletLift {
  View2D aP, b, mask, x;
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j) const {
    x(i, j) = mask(i, j) != 0.0 ? 0.0 : b(i, j) / aP(i, j);
  }
};

// ---- BiCGStab acceleration (Multigrid with MultigridOptions::krylov): row-wise vector
// kernels of the five-point finest level with per-row partial sums (deterministic dots).

/// y = A x (five-point), pw(i) = sum_j w y, pyy(i) = sum_j y y.
struct KrylovMatVec {
  StencilFields A;
  View2D x, y, w;
  View1D pw, pyy;
  int nx = 0, ny = 0;
  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    double sw = 0.0, syy = 0.0;
    apply_operator_row<false>(A, x, nx, ny, i, [&](const int j, const double v) {
      y(i, j) = v;
      sw += w(i, j) * v;
      syy += v * v;
    });
    pw(i) = sw;
    pyy(i) = syy;
  }
};

// Each kernel that writes a vector the next preconditioner application reads also zeroes
// that application's output (`zero`: the cycle starts from it), instead of a separate fill.

/// BiCGStab (re)start from the residual f: r = rhat = f and p = f (what KrylovDirection gives
/// from p = v = 0 with beta = 0: f + 0, so a -0 in f becomes +0 in p as it does there);
/// prr(i) = sum_j rhat r; zero = 0. One pass instead of two copies, two fills and two kernels.
struct KrylovRestart {
  View2D f, r, rhat, p, zero;
  View1D prr;
  int ny = 0;
  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    double d = 0.0;
    for (int j = 0; j < ny; ++j) {
      const double v = f(i, j);
      r(i, j) = v;
      rhat(i, j) = v;
      p(i, j) = v + 0.0;
      zero(i, j) = 0.0;
      d += v * v;
    }
    prr(i) = d;
  }
};

/// p = r + beta (p - omega v); zero = 0.
struct KrylovDirection {
  View2D p, r, v, zero;
  double beta = 0.0, omega = 0.0;
  int ny = 0;
  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    for (int j = 0; j < ny; ++j) {
      p(i, j) = r(i, j) + beta * (p(i, j) - omega * v(i, j));
      zero(i, j) = 0.0;
    }
  }
};

/// s = r - alpha v, pss(i) = sum_j s s; zero = 0.
struct KrylovHalfStep {
  View2D s, r, v, zero;
  double alpha = 0.0;
  View1D pss;
  int ny = 0;
  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    double ss = 0.0;
    for (int j = 0; j < ny; ++j) {
      const double val = r(i, j) - alpha * v(i, j);
      s(i, j) = val;
      zero(i, j) = 0.0;
      ss += val * val;
    }
    pss(i) = ss;
  }
};

/// BiCGStab stopping at its half step: x += alpha ph (KrylovHalfStep has s and its norm).
struct KrylovHalfUpdate {
  View2D x, ph;
  double alpha = 0.0;
  int ny = 0;
  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    for (int j = 0; j < ny; ++j) x(i, j) += alpha * ph(i, j);
  }
};

/// x += alpha ph + omega sh; r = s - omega t; prr(i) = sum r r, prh(i) = sum rhat r.
struct KrylovUpdate {
  View2D x, ph, sh, r, s, t, rhat;
  double alpha = 0.0, omega = 0.0;
  View1D prr, prh;
  int ny = 0;
  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    double rr = 0.0, rh = 0.0;
    for (int j = 0; j < ny; ++j) {
      x(i, j) += alpha * ph(i, j) + omega * sh(i, j);
      const double v = s(i, j) - omega * t(i, j);
      r(i, j) = v;
      rr += v * v;
      rh += rhat(i, j) * v;
    }
    prr(i) = rr;
    prh(i) = rh;
  }
};

/// Counts non-finite values of a field (diagnostics on the failure path only).
struct CountNonFinite {
  View2D f;
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j, int& count) const {
    if (!kmath::isfinite(f(i, j))) ++count;
  }
};

}  // namespace liftoff
