#pragma once
// Local spacing from the rasterised recess and an attitude (docs/conventions.md):
//   h(x, y) = h_te + pitch (L - x) - roll (y - W/2) + recess(x, y)
// The reference plane is linear, so its mean over a control volume (or a face) is its value at
// the centre of that control volume (or face): the spacing means need no sub-sampling.
#include "kernels/types.hpp"

namespace liftoff {

/// CML's reference plane: spacing at (x, y) of the plane through the trailing-edge centre.
struct ReferencePlane {
  double fly_height_m = 0.0;  ///< h_te: plane spacing at (L, W/2)
  double pitch_rad = 0.0;     ///< + : leading edge farther from the disk
  double roll_rad = 0.0;      ///< + : the y = W side closer to the disk
  double length_m = 0.0;
  double half_width_m = 0.0;
  KOKKOS_INLINE_FUNCTION double operator()(double x, double y) const {
    return fly_height_m + pitch_rad * (length_m - x) - roll_rad * (y - half_width_m);
  }
};

/// Spacing at CV centres (nx, ny), x-face centres (nx+1, ny) and y-face centres (nx, ny+1),
/// launched over (nx+1) x (ny+1); with cv_only, h_cv alone (the faces' Views are not touched),
/// launched over nx x ny.
struct SpacingFunctor {
  ConstView2D recess_cv, recess_xface, recess_yface;
  ConstView1D centre_x, centre_y, face_x, face_y;
  View2D h_cv, h_xface, h_yface;
  ReferencePlane plane;
  int nx = 0, ny = 0;
  bool cv_only = false;

  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j) const {
    if (cv_only) {
      h_cv(i, j) = plane(centre_x(i), centre_y(j)) + recess_cv(i, j);
      return;
    }
    if (j < ny) {
      const double yc = centre_y(j);
      h_xface(i, j) = plane(face_x(i), yc) + recess_xface(i, j);
      if (i < nx) h_cv(i, j) = plane(centre_x(i), yc) + recess_cv(i, j);
    }
    if (i < nx) h_yface(i, j) = plane(centre_x(i), face_y(j)) + recess_yface(i, j);
  }
  /// Row i whole (for_nodes on host backends): the plane's x part, h_te + pitch (L - x), taken
  /// once per row; plane() adds the same two terms in the same order, so the bits agree.
  KOKKOS_FORCEINLINE_FUNCTION void row(const int i, const int) const { row_counting<false>(i); }
  /// The same, counting the spacings that are not positive and finite (reduce_nodes; each
  /// value is counted as it is stored).
  KOKKOS_FORCEINLINE_FUNCTION void row(const int i, const int, int& bad) const {
    bad += static_cast<int>(row_counting<true>(i));
  }
  /// (i, j) with the count (device backends): the values stored by operator()(i, j).
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j, int& bad) const {
    (*this)(i, j);
    double n = 0.0;
    if (cv_only) {
      n += kmath::not_positive_finite(h_cv(i, j));
    } else {
      if (j < ny) n += kmath::not_positive_finite(h_xface(i, j));
      if (j < ny && i < nx) n += kmath::not_positive_finite(h_cv(i, j));
      if (i < nx) n += kmath::not_positive_finite(h_yface(i, j));
    }
    bad += static_cast<int>(n);
  }

 private:
  /// Row i; with Count, returns the number of bad values stored (else 0), counted in a
  /// double per loop (kmath::not_positive_finite) so that the loops vectorise.
  template <bool Count>
  KOKKOS_FORCEINLINE_FUNCTION double row_counting(const int i) const {
    const ReferencePlane& q = plane;
    double n = 0.0;
    if (cv_only) {
      const double ac = q.fly_height_m + q.pitch_rad * (q.length_m - centre_x(i));
      for (int j = 0; j < ny; ++j) {
        const double v = (ac - q.roll_rad * (centre_y(j) - q.half_width_m)) + recess_cv(i, j);
        h_cv(i, j) = v;
        if constexpr (Count) n += kmath::not_positive_finite(v);
      }
      return n;
    }
    const double ax = q.fly_height_m + q.pitch_rad * (q.length_m - face_x(i));
    if (i < nx) {
      const double ac = q.fly_height_m + q.pitch_rad * (q.length_m - centre_x(i));
      for (int j = 0; j < ny; ++j) {
        const double ry = q.roll_rad * (centre_y(j) - q.half_width_m);
        const double vx = (ax - ry) + recess_xface(i, j), vc = (ac - ry) + recess_cv(i, j);
        h_xface(i, j) = vx;
        h_cv(i, j) = vc;
        if constexpr (Count)
          n += kmath::not_positive_finite(vx) + kmath::not_positive_finite(vc);
      }
      double m = 0.0;
      for (int j = 0; j <= ny; ++j) {
        const double v = (ac - q.roll_rad * (face_y(j) - q.half_width_m)) + recess_yface(i, j);
        h_yface(i, j) = v;
        if constexpr (Count) m += kmath::not_positive_finite(v);
      }
      n += m;
    } else {
      for (int j = 0; j < ny; ++j) {
        const double v = (ax - q.roll_rad * (centre_y(j) - q.half_width_m)) + recess_xface(i, j);
        h_xface(i, j) = v;
        if constexpr (Count) n += kmath::not_positive_finite(v);
      }
    }
    return n;
  }
};

}  // namespace liftoff
