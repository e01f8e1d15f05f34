#pragma once
// Air-bearing force and moments: per-row partial sums (one row per work item, summed in a fixed
// order), so the result does not depend on the number of threads. The host adds the rows in
// order. Integrals use the node value over its control volume (p = p_a on the edge nodes).
#include "kernels/disk_motion.hpp"
#include "kernels/types.hpp"

namespace liftoff {

/// f(j) for T = double, (f(j), f(j + 1)) for T = DoublePair: the value of one column or of two
/// neighbouring ones.
template <class T, class F>
KOKKOS_FORCEINLINE_FUNCTION T column_lanes(const int j, const F& f) {
  if constexpr (std::is_same<T, double>::value)
    return f(j);
  else
    return pair_of(f(j), f(j + 1));
}
/// rows(j, c) = v (T = double), or rows(j, c), rows(j + 1, c) = v's lanes.
KOKKOS_FORCEINLINE_FUNCTION void store_columns(const View2D& rows, int j, int c, double v) {
  rows(j, c) = v;
}
KOKKOS_FORCEINLINE_FUNCTION void store_columns(const View2D& rows, int j, int c,
                                               const DoublePair& v) {
  rows(j, c) = v.first();
  rows(j + 1, c) = v.second();
}

/// Columns of the per-row partial sums.
enum AirForceColumn : int { kAfForce = 0, kAfPositive, kAfNegative, kAfFirstX, kAfFirstY, kAfColumns };

struct AirForceRows {
  ConstView2D P;                 ///< nondimensional pressure p / p_a (nx, ny)
  ConstView1D x, y, wx, wy;      ///< CV centres (moment arms, m) and CV widths (m)
  View2D rows;                   ///< (ny, kAfColumns)
  double pa = 101325.0;
  int nx = 0, ny = 0;

  /// Work items over ny columns: the pairs (0, 1), (2, 3), ... (the last one alone when ny is
  /// odd).
  static int work_items(int ny) { return (ny + 1) / 2; }

  KOKKOS_INLINE_FUNCTION void operator()(const int k) const {
    if (2 * k + 1 < ny)
      columns<DoublePair>(2 * k);
    else
      columns<double>(2 * k);
  }

  /// Column j (T = double) or columns j and j + 1 (T = DoublePair), each summed in its own
  /// order with the same operations (the positive and negative parts by a select: adding the
  /// +0 of the other part leaves either sum as it was).
  template <class T>
  KOKKOS_INLINE_FUNCTION void columns(const int j) const {
    const T zero = lanes_of<T>(0.0), one = lanes_of<T>(1.0), pa_ = lanes_of<T>(pa);
    const T wyj = column_lanes<T>(j, [&](const int c) { return wy(c); });
    const T yj = column_lanes<T>(j, [&](const int c) { return y(c); });
    T f = zero, fp = zero, fn = zero, mx = zero, my = zero;
    for (int i = 0; i < nx; ++i) {
      const T dF = (column_lanes<T>(j, [&](const int c) { return P(i, c); }) - one) * pa_ *
                   lanes_of<T>(wx(i)) * wyj;
      f = f + dF;
      fp = fp + select_greater(dF, zero, dF, zero);
      fn = fn + select_greater(dF, zero, zero, dF);
      mx = mx + dF * lanes_of<T>(x(i));
      my = my + dF * yj;
    }
    store_columns(rows, j, kAfForce, f);
    store_columns(rows, j, kAfPositive, fp);
    store_columns(rows, j, kAfNegative, fn);
    store_columns(rows, j, kAfFirstX, mx);
    store_columns(rows, j, kAfFirstY, my);
  }
};

/// Columns of the air shear's per-row partial sums.
enum AirShearColumn : int { kAsForceX = 0, kAsForceY, kAsColumns };

/// Shear force of the air film on the ABS, per row (CML Air's shear formulas). Work item j sums
/// the x-faces i = 1..nx-1 between nodes i-1 and i on row j,
///   -(h/2) (p_i - p_{i-1}) p_a dy_j + mu U_x dx dy_j / (h + slip),  dx = x_i - x_{i-1},
/// and the y-faces between rows j-1 and j (j >= 1) on every column i,
///   -(h/2) (p_j - p_{j-1}) p_a dx_i + mu U_y dx_i dy / (h + slip),  dy = y_j - y_{j-1},
/// with (dx_i, dy_j) the CV widths, h the face spacing and slip = 2 (2 - a) / a lambda_a. The
/// disk velocity (kernels/disk_motion.hpp) has U_x depending on y only and U_y on x only, so an
/// x-face's U_x is that of its row and a y-face's U_y that of its column.
struct AirShearRows {
  ConstView2D P;             ///< nondimensional pressure p / p_a (nx, ny)
  ConstView2D hx, hy;        ///< face spacings (m): (nx+1, ny) and (nx, ny+1)
  ConstView1D xn, yn;        ///< node positions (m)
  ConstView1D wx, wy;        ///< CV widths (m)
  View2D rows;               ///< (ny, kAsColumns)
  double pa = 101325.0, mu = 0.0, slip = 0.0;
  DiskMotion disk;
  int nx = 0, ny = 0;

  /// Work items over ny columns: column 0 alone, then the pairs (1, 2), (3, 4), ... (the last
  /// one alone when ny is even).
  static int work_items(int ny) { return ny < 1 ? 0 : 1 + ny / 2; }

  KOKKOS_INLINE_FUNCTION void operator()(const int k) const {
    if (k == 0)
      columns<double>(0);
    else if (2 * k < ny)
      columns<DoublePair>(2 * k - 1);
    else if (2 * k - 1 < ny)
      columns<double>(2 * k - 1);
  }

  /// Column j (T = double) or columns j and j + 1 (T = DoublePair, j >= 1), each summed in
  /// its own order with the same operations.
  template <class T>
  KOKKOS_INLINE_FUNCTION void columns(const int j) const {
    auto lanes = [&](const auto& f) { return column_lanes<T>(j, f); };
    auto at = [&](const ConstView2D& v, const int i, const int dj) {
      return lanes([&](const int c) { return v(i, c - dj); });
    };
    const T c = lanes_of<T>(-0.5), pa_ = lanes_of<T>(pa), mu_ = lanes_of<T>(mu),
            slip_ = lanes_of<T>(slip);
    T fx = lanes_of<T>(0.0), fy = lanes_of<T>(0.0);
    const T dyj = lanes([&](const int c) { return wy(c); });
    const T ux = lanes([&](const int c) { return disk.u_x(yn(c)); });
    for (int i = 1; i < nx; ++i) {
      const T dx = lanes_of<T>(xn(i) - xn(i - 1)), h = at(hx, i, 0);
      fx = fx + (c * h * (at(P, i, 0) - at(P, i - 1, 0)) * pa_ * dyj +
                 mu_ * ux * dx * dyj / (h + slip_));
    }
    if (j >= 1) {
      const T dy = lanes([&](const int c) { return yn(c) - yn(c - 1); });
      for (int i = 0; i < nx; ++i) {
        const T dxi = lanes_of<T>(wx(i)), h = at(hy, i, 0);
        const T vy = lanes_of<T>(disk.u_y(xn(i)));
        fy = fy + (c * h * (at(P, i, 0) - at(P, i, 1)) * pa_ * dxi +
                   mu_ * vy * dxi * dy / (h + slip_));
      }
    }
    store_columns(rows, j, kAsForceX, fx);
    store_columns(rows, j, kAsForceY, fy);
  }
};

}  // namespace liftoff
