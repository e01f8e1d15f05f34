#pragma once
// Air-bearing force and moments: per-row partial sums (one row per work item, summed in a fixed
// order), so the result does not depend on the number of threads. The host adds the rows in
// order. Integrals use the node value over its control volume (p = p_a on the edge nodes).
#include "kernels/types.hpp"

namespace liftoff {

/// Columns of the per-row partial sums.
enum AirForceColumn : int { kAfForce = 0, kAfPositive, kAfNegative, kAfFirstX, kAfFirstY, kAfColumns };

struct AirForceRows {
  ConstView2D P;                 ///< nondimensional pressure p / p_a (nx, ny)
  ConstView1D x, y, wx, wy;      ///< CV centres (moment arms, m) and CV widths (m)
  View2D rows;                   ///< (ny, kAfColumns)
  double pa = 101325.0;
  int nx = 0;
  KOKKOS_INLINE_FUNCTION void operator()(const int j) const {
    double f = 0.0, fp = 0.0, fn = 0.0, mx = 0.0, my = 0.0;
    for (int i = 0; i < nx; ++i) {
      const double dF = (P(i, j) - 1.0) * pa * wx(i) * wy(j);
      f += dF;
      if (dF > 0.0) fp += dF; else fn += dF;
      mx += dF * x(i);
      my += dF * y(j);
    }
    rows(j, kAfForce) = f;
    rows(j, kAfPositive) = fp;
    rows(j, kAfNegative) = fn;
    rows(j, kAfFirstX) = mx;
    rows(j, kAfFirstY) = my;
  }
};

}  // namespace liftoff
