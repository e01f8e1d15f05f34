#pragma once
// One Thomas solve of a tridiagonal system, called by one thread for one grid line (as
// kokkos-kernels' batched Serial...::invoke): no allocation, no pivoting, an info code instead
// of an exception. The same routine serves x-lines and y-lines: the system, the work array and
// the solution are read through accessors, and StridedLine gives one for any stride.
//
//   lower(k) x(k-1) + diag(k) x(k) + upper(k) x(k+1) = rhs(k),   k = 0 .. n-1
// (lower(0) and upper(n-1) are never read).
#include "kernels/types.hpp"

namespace liftoff {

/// A line of doubles at a fixed stride: element k is data[k * stride].
struct StridedLine {
  double* data = nullptr;
  long stride = 1;
  KOKKOS_INLINE_FUNCTION double& operator()(int k) const { return data[k * stride]; }
};

/// A tridiagonal system held in four strided lines (lower, diagonal, upper, right-hand side).
struct TridiagLines {
  StridedLine lower, diag, upper, rhs;
  KOKKOS_INLINE_FUNCTION double a(int k) const { return lower(k); }
  KOKKOS_INLINE_FUNCTION double b(int k) const { return diag(k); }
  KOKKOS_INLINE_FUNCTION double c(int k) const { return upper(k); }
  KOKKOS_INLINE_FUNCTION double d(int k) const { return rhs(k); }
};

/// Solves the n x n tridiagonal system `sys` (any type with a(k), b(k), c(k), d(k): lower,
/// diagonal, upper, right-hand side; d(k) is read exactly once, in increasing k, before x(k) is
/// written, so x may alias storage that d reads at index k). `work(k)` is scratch of length n.
/// Returns 0 on success, or k + 1 when the k-th pivot is zero or not finite (x is then
/// unspecified), like LAPACK's info. n <= 0 returns 0 and touches nothing.
template <class System, class Work, class Solution>
KOKKOS_INLINE_FUNCTION int serial_tridiag_solve(int n, const System& sys, const Work& work,
                                                const Solution& x) {
  if (n <= 0) return 0;
  double pivot = sys.b(0);
  // !(|p| > 0) is also true for a NaN pivot.
  if (!(kmath::fabs(pivot) > 0.0) || !kmath::isfinite(pivot)) return 1;
  double inv = 1.0 / pivot;
  double gam = (n > 1) ? sys.c(0) * inv : 0.0;
  double xk = sys.d(0) * inv;
  work(0) = gam;
  x(0) = xk;
  for (int k = 1; k < n; ++k) {
    const double ak = sys.a(k);
    pivot = sys.b(k) - ak * gam;
    if (!(kmath::fabs(pivot) > 0.0) || !kmath::isfinite(pivot)) return k + 1;
    inv = 1.0 / pivot;
    gam = (k + 1 < n) ? sys.c(k) * inv : 0.0;
    xk = (sys.d(k) - ak * xk) * inv;
    work(k) = gam;
    x(k) = xk;
  }
  for (int k = n - 2; k >= 0; --k) {
    xk = x(k) - work(k) * xk;
    x(k) = xk;
  }
  return 0;
}

}  // namespace liftoff
