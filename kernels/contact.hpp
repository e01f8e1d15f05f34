#pragma once
// Asperity contact on lookup tables: Chang-Etsion-Bogy (CEB, elastic-plastic) and
// Greenwood-Williamson (GW, elastic). docs/contact.md derives everything used here.
//
// With h = d/sigma (d the local separation between the slider surface and the disk's mean
// summit plane) and w = omega_c/sigma, the nominal contact pressure and the real-area fraction are
//   p_c(d)   = eta (4/3) E sqrt(R) sigma^{3/2} G_p(h),  G_p = I_e(h) + (3/2) sqrt(w) I_p(h)
//   A_r/A(d) = pi eta R sigma G_a(h),                   G_a = F_1(h) + F_1(h + w)
// with I_e = int_0^w u^{3/2} phi(h+u) du, I_p = 2 F_1(h+w) + w F_0(h+w) and
// F_n(t) = int_t^inf (s - t)^n phi(s) ds (phi: the standard normal density). GW is w -> inf:
// G_p = F_{3/2}(h), G_a = F_1(h).
//
// G_p and G_a are tabulated on the host (solver/contact.cpp) as cubic Hermite pieces on a
// uniform grid of h in [h_lo, h_hi]. Outside the table:
//   h >= h_hi : zero (the table ends where p_c has fallen below ~1e-17 of p_c(0));
//   h <  h_lo : the deep-interference asymptote (contact_asymptote below).
#include "kernels/types.hpp"

namespace liftoff {

/// Coefficients per table interval (one 64-byte line), interleaved so that the pressure and
/// area cubics evaluate as pairs: [p0, a0, p1, a1, p2, a2, p3, a3], value c0 + c1 t + c2 t^2 +
/// c3 t^3 at the fraction t in [0, 1] of the interval.
constexpr int kContactCoefPerInterval = 8;

/// Small fixed parameters of one run's table; they ride in functors by value.
struct ContactTableParams {
  double h_lo = 0.0;      ///< lower end of the table (units of sigma)
  double h_hi = 0.0;      ///< upper end: zero pressure and area at and above
  double inv_dh = 0.0;    ///< 1 / table spacing
  int n_intervals = 0;
  int greenwood_williamson = 0;  ///< 1: w = infinity (no plastic branch)
  double w = 0.0;                ///< omega_c / sigma (CEB)
  double plastic_factor = 0.0;   ///< (3/2) sqrt(w) (CEB), 0 for GW
  /// The reduction's two-cell fast path takes h with |h - pair_mid| < pair_half: strictly inside
  /// [h_lo, h_hi), and only where both cubics of every interval are positive (else pair_half < 0
  /// and every cell goes through the general test).
  double pair_mid = 0.0;
  double pair_half = -1.0;
};

/// Standard normal density.
KOKKOS_INLINE_FUNCTION double std_normal_pdf(double s) {
  return 0.39894228040143267794 * kmath::exp(-0.5 * s * s);
}
/// F_0(t) = P(Z > t).
KOKKOS_INLINE_FUNCTION double gaussian_f0(double t) {
  return 0.5 * kmath::erfc(t * 0.70710678118654752440);
}
/// F_1(t) = E[(Z - t)_+] = phi(t) - t F_0(t).
KOKKOS_INLINE_FUNCTION double gaussian_f1(double t) {
  return std_normal_pdf(t) - t * gaussian_f0(t);
}

/// Deep interference, h < h_lo (h_lo <= -12): with a = -h, expand
/// (s - h)^{3/2} = a^{3/2} (1 + s/a)^{3/2} = a^{3/2} sum_k C(3/2, k) (s/a)^k, so that
/// I_e = a^{3/2} sum_k C(3/2,k) a^{-k} M_k(h + w) with the truncated Gaussian moments
/// M_k(t) = int_{-inf}^t s^k phi(s) ds (M_k = (k-1) M_{k-2} - t^{k-1} phi(t)); the mass of phi
/// below s = h is < phi(12) ~ 1e-32 and is neglected. For GW M_k are the full moments
/// 1, 0, 1, 0, 3, 0, 15, 0, 105. I_p and G_a keep their closed forms. Terms up to k = 8: the
/// first neglected one is below 1e-10 relative at a = 12.
KOKKOS_INLINE_FUNCTION void contact_asymptote(const ContactTableParams& p, double h_in, double& gp,
                                              double& ga) {
  // Separations below -1e100 sigma (or -inf) are taken as -1e100 sigma: results stay finite.
  const double h = kmath::fmax(h_in, -1e100);
  const double a = -h;
  const double inv_a = 1.0 / a;
  // C(3/2, k), k = 0..8
  const double c[9] = {1.0,           1.5,           0.375,          -0.0625,       0.0234375,
                       -0.01171875,   0.0068359375,  -0.00439453125, 0.003021240234375};
  double m[9];
  // Above t = 40 phi(t) t^7 underflows: the truncated moments are the full ones.
  const double t = p.greenwood_williamson ? 0.0 : h + p.w;
  if (p.greenwood_williamson || t > 40.0) {
    m[0] = 1.0; m[1] = 0.0; m[2] = 1.0; m[3] = 0.0; m[4] = 3.0;
    m[5] = 0.0; m[6] = 15.0; m[7] = 0.0; m[8] = 105.0;
  } else if (t < -40.0) {  // |t|^7 phi(t) underflows: nothing of the elastic branch is left
    for (int k = 0; k <= 8; ++k) m[k] = 0.0;
  } else {
    const double ph = std_normal_pdf(t);
    m[0] = gaussian_f0(-t);  // Phi(t), accurate in the lower tail too
    m[1] = -ph;
    double tk = t;  // t^{k-1}
    for (int k = 2; k <= 8; ++k) {
      m[k] = (k - 1) * m[k - 2] - tk * ph;
      tk *= t;
    }
  }
  double sum = 0.0, ak = 1.0;
  for (int k = 0; k <= 8; ++k) {
    sum += c[k] * ak * m[k];
    ak *= inv_a;
  }
  const double ie = a * kmath::sqrt(a) * sum;
  if (p.greenwood_williamson) {
    gp = ie;
    ga = gaussian_f1(h);
  } else {
    const double f0t = gaussian_f0(t);
    const double f1t = std_normal_pdf(t) - t * f0t;
    gp = ie + p.plastic_factor * (2.0 * f1t + p.w * f0t);
    ga = gaussian_f1(h) + f1t;
  }
}

/// (G_p, G_a) on table interval k at fraction tau in [0, 1): both cubics of the interval as pairs.
template <class CoefView>
KOKKOS_FORCEINLINE_FUNCTION DoublePair contact_table_interval(const CoefView& coef, const long k,
                                                              const double tau_in) {
  const DoublePair tau = splat(tau_in);
  const double* c = coef.data() + kContactCoefPerInterval * k;  // 32-byte aligned (set-up checks)
  // Horner's rule c0 + t (c1 + t (c2 + t c3)): three fused multiply-adds where the target has
  // them (kernels/types.hpp, fused_mul_add). Estrin's split (c0 + c1 t) + t^2 (c2 + c3 t) halves
  // the dependency chain for one multiply more; the reduction keeps enough independent cells in
  // flight that the multiply costs more than the latency (perf/RESULTS.md).
  return fused_mul_add(
      tau,
      fused_mul_add(tau, fused_mul_add(tau, load_pair_aligned(c + 6), load_pair_aligned(c + 4)),
                    load_pair_aligned(c + 2)),
      load_pair_aligned(c));
}

/// G_p and G_a of two or four cells at once, on table intervals k[l] at fractions tau: each lane
/// does contact_table_interval's operations for its cell, so the bits are the same.
template <class CoefView>
KOKKOS_FORCEINLINE_FUNCTION void contact_table_lanes(const CoefView& coef, const long* k,
                                                     const DoublePair tau, DoublePair& gp,
                                                     DoublePair& ga) {
  const DoublePair g0 = contact_table_interval(coef, k[0], tau.first());
  const DoublePair g1 = contact_table_interval(coef, k[1], tau.second());
  gp = first_lanes(g0, g1);
  ga = second_lanes(g0, g1);
}
/// Four cells A, B, C, D: (pA, aA, pC, aC) evaluated from coefficient pairs joined from the
/// intervals of A and C (join_blocks_aligned), (pB, aB, pD, aD) from those of B and D, then one
/// interleave each way gives (pA, pB, pC, pD) and (aA, aB, aC, aD): eight 32-byte loads, eight
/// joins and four shuffles besides the arithmetic, where a 4 x 8 transpose of the coefficients
/// would take sixteen.
template <class CoefView>
KOKKOS_FORCEINLINE_FUNCTION void contact_table_lanes(const CoefView& coef, const long* k,
                                                     const DoubleQuad tau, DoubleQuad& gp,
                                                     DoubleQuad& ga) {
  const double* const c = coef.data();  // 32-byte aligned (set-up checks)
  const double *ca = c + kContactCoefPerInterval * k[0], *cb = c + kContactCoefPerInterval * k[1],
               *cc = c + kContactCoefPerInterval * k[2], *cd = c + kContactCoefPerInterval * k[3];
  auto cubic = [](const double* lo, const double* hi, const DoubleQuad t) {
    DoubleQuad q[4];
    join_blocks_aligned(lo, hi, q);
    return fused_mul_add(t, fused_mul_add(t, fused_mul_add(t, q[3], q[2]), q[1]), q[0]);
  };
  const DoubleQuad ac = cubic(ca, cc, duplicate_even(tau)), bd = cubic(cb, cd, duplicate_odd(tau));
  gp = interleave_even(ac, bd);
  ga = interleave_odd(ac, bd);
}

/// The table interval k of h_lo <= h < h_hi and the fraction of h in it (split_whole).
KOKKOS_FORCEINLINE_FUNCTION double contact_interval(const ContactTableParams& p, const double h,
                                                    long& k) {
  const double u = h - p.h_lo;
  double tau = split_whole(u, p.inv_dh, k);
  if (k >= p.n_intervals) {  // h just below h_hi, x rounded up to n_intervals
    k = p.n_intervals - 1;
    tau = fused_mul_add(u, p.inv_dh, -static_cast<double>(k));
  }
  return tau;
}

/// (G_p(h), G_a(h)) from the table, for h_lo <= h < h_hi.
template <class CoefView>
KOKKOS_FORCEINLINE_FUNCTION DoublePair contact_table(const CoefView& coef,
                                                     const ContactTableParams& p, double h) {
  long k;
  const double tau = contact_interval(p, h, k);
  return contact_table_interval(coef, k, tau);
}

/// The nondimensional contact integrals G_p(h) and G_a(h) at h = d/sigma: table lookup inside
/// [h_lo, h_hi), the asymptote below, zero at and above h_hi (and for NaN).
template <class CoefView>
KOKKOS_INLINE_FUNCTION void contact_integrals(const CoefView& coef, const ContactTableParams& p,
                                              double h, double& gp, double& ga) {
  if (!(h < p.h_hi)) {
    gp = 0.0;
    ga = 0.0;
    return;
  }
  if (h < p.h_lo) {
    contact_asymptote(p, h, gp, ga);
    return;
  }
  const DoublePair g = contact_table(coef, p, h);
  gp = g.first();
  ga = g.second();
}

/// G_p alone (the pressure field without the area): half the table loads.
template <class CoefView>
KOKKOS_INLINE_FUNCTION double contact_pressure_integral(const CoefView& coef,
                                                        const ContactTableParams& p, double h) {
  if (!(h < p.h_hi)) return 0.0;
  if (h < p.h_lo) {
    double gp, ga;
    contact_asymptote(p, h, gp, ga);
    return gp;
  }
  long k;
  const double tau = contact_interval(p, h, k);
  const long b = kContactCoefPerInterval * k;
  // the first lane of contact_table_interval, operation for operation
  return fused_mul_add(
      tau, fused_mul_add(tau, fused_mul_add(tau, coef(b + 6), coef(b + 4)), coef(b + 2)), coef(b));
}

/// Scales from the nondimensional integrals to SI: p_c = pressure_scale G_p, A_r/A = area_scale
/// G_a.
struct ContactScales {
  double inv_sigma = 0.0;          ///< 1/m
  double pressure_scale_Pa = 0.0;  ///< eta (4/3) E sqrt(R) sigma^{3/2}
  double area_scale = 0.0;         ///< pi eta R sigma
};

/// The lane type of the contact row loops (contact_row_walk): four cells per step where the host
/// compiler targets 256-bit vectors, else two.
using ContactRowLanes = std::conditional<kWideHostVectors, DoubleQuad, DoublePair>::type;

/// Steps of W cells per chunk of the two-phase row loops on the host (contact_row_walk and
/// ContactReduceFunctor::row). On a device a row is one thread's work and the chunk's buffers
/// would sit in local memory: one step per chunk there, which leaves the two-phase path out.
constexpr int kContactChunkSteps = kHostMemory ? 16 : 1;

/// Cells (i, j .. j + V::lanes - 1) of a 2-D View: one load where j runs along memory
/// (LayoutRight), else one per lane.
template <class V, class View2>
KOKKOS_FORCEINLINE_FUNCTION V row_lanes(const View2& v, const int i, const int j) {
  if constexpr (std::is_same<typename View2::array_layout, Kokkos::LayoutRight>::value) {
    return load_lanes<V>(&v(i, j));
  } else {
    double d[V::lanes];
    for (int l = 0; l < V::lanes; ++l) d[l] = v(i, j + l);
    return load_lanes<V>(d);
  }
}
/// v(i, j + l) = lane l of x.
template <class V, class View2>
KOKKOS_FORCEINLINE_FUNCTION void store_row_lanes(const View2& v, const int i, const int j,
                                                 const V x) {
  if constexpr (std::is_same<typename View2::array_layout, Kokkos::LayoutRight>::value) {
    store_lanes(&v(i, j), x);
  } else {
    for (int l = 0; l < V::lanes; ++l) v(i, j + l) = x.lane(l);
  }
}

/// The walk over one grid line shared by ContactPressureFunctor and ContactReduceFunctor: cells
/// j = 0 .. ny - 1, W = V::lanes per step, spacings load(j) (W lanes, metres). A step whose cells
/// all lie inside the table where its cubics are positive (|h - pair_mid| < pair_half: then all
/// of them are in contact) is the fast path: fast(j, k, tau, d, first) gets the cells' intervals k
/// and fractions tau; any other step goes to other(j, d, h, first), and the cells of a line
/// shorter than W to cell(j). first is 0 except in the line's last step: the last ny mod W cells
/// take one more step over the line's last W cells, and its lanes below first are cells already
/// done (callbacks must not count them twice; storing them again stores the same bits). On the
/// host, a chunk of kContactChunkSteps steps whose first step passes the test goes in two phases:
/// the intervals and fractions of all its cells are computed and stored first, the test kept
/// lane by lane without a branch, and if every cell passed, the lookups follow from the stored
/// values: the coefficient loads of one step then wait on no arithmetic of the same step, and
/// the indices come from memory instead of vector-to-integer moves. A chunk that fails goes step
/// by step. Returns the number of cells that took the fast path (each counted once).
template <class V, class Load, class Fast, class Other, class Cell>
KOKKOS_FORCEINLINE_FUNCTION long contact_row_walk(const ContactTableParams& p,
                                                  const double inv_sigma, const int ny,
                                                  const Load& load, const Fast& fast,
                                                  const Other& other, const Cell& cell) {
  constexpr int W = V::lanes, S = kContactChunkSteps, C = S * W;
  if (ny < W) {
    for (int j = 0; j < ny; ++j) cell(j);
    return 0;
  }
  const V zero = lanes_of<V>(0.0), v_inv_sigma = lanes_of<V>(inv_sigma),
          v_h_lo = lanes_of<V>(p.h_lo), v_inv_dh = lanes_of<V>(p.inv_dh),
          v_mid = lanes_of<V>(p.pair_mid), v_half = lanes_of<V>(p.pair_half);
  auto in_range = [&](const V h) { return all_less(lane_fabs(h - v_mid), v_half); };
  // one step at j from lane first on: the fast path or the other one
  auto step = [&](const int j, const int first) -> bool {
    const V d = load(j);
    const V h = d * v_inv_sigma;
    if (in_range(h)) {
      long k[W];
      const V tau = split_whole(h - v_h_lo, v_inv_dh, k);
      fast(j, k, tau, d, first);
      return true;
    }
    other(j, d, h, first);
    return false;
  };
  long fast_cells = 0;
  int j = 0;
  while (j + W <= ny) {
    if (S > 1 && j + C <= ny && in_range(load(j) * v_inv_sigma)) {
      long kb[C];
      double tb[C];
      V all_fast = lanes_of<V>(1.0);  // a lane stays 1 while the test holds in it, else 0
      for (int m = 0; m < S; ++m) {
        const V h = load(j + m * W) * v_inv_sigma;
        all_fast = select_greater(v_half, lane_fabs(h - v_mid), all_fast, zero);
        store_lanes(tb + m * W, split_whole_store(h - v_h_lo, v_inv_dh, kb + m * W));
      }
      if (all_less(zero, all_fast)) {
        for (int m = 0; m < S; ++m, j += W)
          fast(j, kb + m * W, load_lanes<V>(tb + m * W), load(j), 0);
        fast_cells += C;
        continue;
      }
    }
    // else step by step to the chunk's end
    const int j_end = j + C <= ny ? j + C : ny - ny % W;
    for (; j < j_end; j += W)
      if (step(j, 0)) fast_cells += W;
  }
  const int rem = ny - j;
  if (rem > 0 && step(ny - W, W - rem)) fast_cells += rem;
  return fast_cells;
}

/// Per-cell fields: contact pressure (Pa) and real-area fraction from the spacing (m).
/// Works on 1-D (flattened) and 2-D Views through the two operator() overloads, and on 2-D Views
/// one grid line per work item (Rows) through contact_row_walk.
template <class SpacingView, class OutView>
struct ContactPressureFunctor {
  SpacingView spacing_m;
  OutView pressure_Pa;
  OutView area_fraction;  ///< may be empty (extent 0): then not written
  TableView coef;
  ContactTableParams p;
  ContactScales s;
  bool write_area = false;

  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    double gp, ga;
    contact_integrals(coef, p, spacing_m(i) * s.inv_sigma, gp, ga);
    pressure_Pa(i) = s.pressure_scale_Pa * gp;
    if (write_area) area_fraction(i) = s.area_scale * ga;
  }
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j) const {
    if (write_area) {
      double gp, ga;
      contact_integrals(coef, p, spacing_m(i, j) * s.inv_sigma, gp, ga);
      pressure_Pa(i, j) = s.pressure_scale_Pa * gp;
      area_fraction(i, j) = s.area_scale * ga;
    } else {
      pressure_Pa(i, j) =
          s.pressure_scale_Pa * contact_pressure_integral(coef, p, spacing_m(i, j) * s.inv_sigma);
    }
  }
  /// Tag for one grid line per work item (2-D Views). A fast step stores its W cells' pressure
  /// and area from the lane lookups (the same bits as cell by cell), a step above the table W
  /// zeros; other cells go cell by cell.
  struct Rows {};
  KOKKOS_INLINE_FUNCTION void operator()(Rows, const int i) const {
    typedef ContactRowLanes V;
    constexpr int W = V::lanes;
    const int ny = static_cast<int>(spacing_m.extent(1));
    const V zero = lanes_of<V>(0.0), v_h_hi = lanes_of<V>(p.h_hi),
            v_pressure = lanes_of<V>(s.pressure_scale_Pa), v_area = lanes_of<V>(s.area_scale);
    auto load = [this, i](const int j) { return row_lanes<V>(spacing_m, i, j); };
    auto fast = [&](const int j, const long* k, const V tau, const V, const int) {
      V gp, ga;
      contact_table_lanes(coef, k, tau, gp, ga);
      store_row_lanes(pressure_Pa, i, j, v_pressure * gp);
      if (write_area) store_row_lanes(area_fraction, i, j, v_area * ga);
    };
    auto other = [&](const int j, const V, const V h, const int first) {
      if (all_less_equal(v_h_hi, h)) {  // all above the table (a NaN lane fails the test)
        store_row_lanes(pressure_Pa, i, j, zero);
        if (write_area) store_row_lanes(area_fraction, i, j, zero);
      } else {
        for (int l = first; l < W; ++l) (*this)(i, j + l);
      }
    };
    auto cell = [&](const int j) { (*this)(i, j); };
    contact_row_walk<V>(p, s.inv_sigma, ny, load, fast, other, cell);
  }
};

/// Sums gathered by ContactReduceFunctor (one small struct comes back to the host).
struct ContactSums {
  double force_N = 0.0;          ///< sum p dA
  double pitch_moment_Nm = 0.0;  ///< sum p (x_g - x) dA
  double roll_moment_Nm = 0.0;   ///< sum p (y_g - y) dA
  double force_spacing_Nm = 0.0; ///< sum p d dA (friction arm correction)
  double real_area_m2 = 0.0;     ///< sum (A_r/A) dA
  long cells_in_contact = 0;     ///< cells with p > 0
  long bad_cells = 0;            ///< cells whose spacing is not finite
};

/// Force, moments and area of the contact pressure over a field of control volumes.
/// With WritePressure the per-cell pressure (Pa) is stored as well (snapshots). Lanes (DoublePair
/// or DoubleQuad) is the number of cells per step of the row loop; both give the same pressure
/// bits and the same sums up to their order.
/// One work item per grid line i (RangePolicy over nx): the loop over j runs along contiguous
/// memory for LayoutRight and across consecutive threads for LayoutLeft, and the row's
/// x-geometry is loaded once; partial sums stay in registers until the end of the row.
template <bool WritePressure, class Lanes = ContactRowLanes>
struct ContactReduceFunctor {
  using value_type = ContactSums;
  ConstView2D spacing_m;
  ConstView1D centre_x_m, centre_y_m, width_x_m, width_y_m;
  View2D pressure_Pa;  ///< used only when WritePressure
  TableView coef;
  ContactTableParams p;
  ContactScales s;
  double x_g_m = 0.0, y_g_m = 0.0;

  KOKKOS_INLINE_FUNCTION void operator()(const int i, value_type& sum) const { row(i, sum); }

  /// Row i, W = 2 or 4 cells (j .. j + W - 1) per step, lane l summing the cells j = l mod W.
  /// A step inside the table (the cells that matter) takes one range test, W lookups and the
  /// sums as lane operations (the fast path); a step above it only the tests for NaN and +inf (a
  /// table cell's separation is finite, one below the table can only be -inf); other steps go
  /// cell by cell. Where a chunk of kContactChunkSteps steps starts inside the table, its
  /// intervals and fractions are computed and stored first, and if every cell passed the fast
  /// path's test the lookups follow from the stored values: the coefficient loads of one step then
  /// do not wait on arithmetic of the same step, and the indices come from memory instead of
  /// vector-to-integer moves. Otherwise the chunk goes step by step. The last ny mod W cells take
  /// one more step over the row's last W cells, with the lanes already done weighted zero. Cells
  /// below the table (deep interference, h < h_lo) take a second pass over the row, only where
  /// the row has one, so that the main loop stays small. Every path does the same operations per
  /// cell, so the pressure bits do not depend on the path. This is contact_row_walk's loop written
  /// out: through the walker, with the five running sums captured by its callbacks, GCC 12 built
  /// the reduction 4-6 % slower with every cell in the table and up to 25 % slower on a
  /// take-off-like field (perf/RESULTS.md), and this loop is the one the take-off runs.
  KOKKOS_INLINE_FUNCTION void row(const int i, value_type& sum) const {
    typedef Lanes V;
    constexpr int W = V::lanes;
    const int ny = static_cast<int>(spacing_m.extent(1));
    const double inv_sigma = s.inv_sigma, h_lo = p.h_lo, h_hi = p.h_hi;
    const V zero = lanes_of<V>(0.0);
    // (sum gp wy, sum ga wy, sum fw (y_g - y), sum fw d, cells) per lane, fw = gp wy
    V f_sum = zero, a_sum = zero, y_sum = zero, d_sum = zero, n_sum = zero;
    long bad = 0;
    bool deep = false;
    // adds W cells' integrals lane by lane; a lane with gp <= 0 adds nothing
    auto add = [&](const V gp, const V ga, const V d, const V wy, const V cy) {
      const V on = select_greater(gp, zero, lanes_of<V>(1.0), zero);
      const V fw = select_greater(gp, zero, gp, zero) * wy;
      f_sum = f_sum + fw;
      a_sum = fused_mul_add(select_greater(gp, zero, ga, zero), wy, a_sum);
      y_sum = fused_mul_add(fw, lanes_of<V>(y_g_m) - cy, y_sum);
      d_sum = fused_mul_add(fw, d, d_sum);
      n_sum = n_sum + on;
    };
    // adds one cell's integrals in lane 0
    auto add_one = [&](const double gp, const double ga, const double d, const int j) {
      double l[5][W] = {};
      l[0][0] = gp;
      l[1][0] = ga;
      l[2][0] = d;
      l[3][0] = width_y_m(j);
      l[4][0] = centre_y_m(j);
      add(load_lanes<V>(l[0]), load_lanes<V>(l[1]), load_lanes<V>(l[2]), load_lanes<V>(l[3]),
          load_lanes<V>(l[4]));
    };
    // one cell by the general tests: its integrals inside the table, zero elsewhere
    auto cell = [&](const int j, const double d, double& gp, double& ga) {
      gp = ga = 0.0;
      const double h = d * inv_sigma;
      if (!(h < h_hi)) {                       // above the table (or NaN): no contact
        if (!(d <= kmath::kFiniteMax)) ++bad;  // NaN or +inf
        if (WritePressure) pressure_Pa(i, j) = 0.0;
        return;
      }
      if (h < h_lo) {                           // below the table: the second pass
        if (!(d >= -kmath::kFiniteMax)) ++bad;  // -inf
        deep = true;
        return;
      }
      const DoublePair g = contact_table(coef, p, h);
      if (WritePressure) pressure_Pa(i, j) = s.pressure_scale_Pa * g.first();
      gp = g.first();
      ga = g.second();
    };
    const V v_inv_sigma = lanes_of<V>(inv_sigma), v_h_lo = lanes_of<V>(h_lo),
            v_h_hi = lanes_of<V>(h_hi), v_inv_dh = lanes_of<V>(p.inv_dh),
            v_y_g = lanes_of<V>(y_g_m), v_finite = lanes_of<V>(kmath::kFiniteMax),
            v_mid = lanes_of<V>(p.pair_mid), v_half = lanes_of<V>(p.pair_half),
            v_scale = lanes_of<V>(s.pressure_scale_Pa);
    const double* const wy_row = width_y_m.data();
    const double* const cy_row = centre_y_m.data();
    // the fast path's test: all W cells inside the table, where its cubics are positive (then
    // all of them are in contact)
    auto fast = [&](const V h) { return all_less(lane_fabs(h - v_mid), v_half); };
    // the fast path's lookups and sums for cells j .. j + W - 1 on intervals k at fractions tau,
    // with their widths wy (zero in a lane leaves its cell out of the sums)
    auto add_fast = [&](const int j, const long* k, const V tau, const V d, const V wy) {
      V gp, ga;
      contact_table_lanes(coef, k, tau, gp, ga);
      if (WritePressure) store_pressure(i, j, v_scale * gp);
      const V fw = gp * wy;
      f_sum = f_sum + fw;
      a_sum = fused_mul_add(ga, wy, a_sum);
      y_sum = fused_mul_add(fw, v_y_g - load_lanes<V>(cy_row + j), y_sum);
      d_sum = fused_mul_add(fw, d, d_sum);
    };
    // The fast path's cells are counted from the steps that took another path (the general path
    // counts its cells in n_sum): the fast path then keeps no count of its own.
    long other_steps = 0, tail_fast_cells = 0;
    constexpr int S = kContactChunkSteps, C = S * W;
    int j = 0;
    while (j + W <= ny) {
      // A chunk of S steps whose cells all take the fast path goes in two phases: the intervals
      // and fractions of all its cells first, then the lookups. The second phase's loads of the
      // coefficients then wait on nothing computed in the same step.
      if (S > 1 && j + C <= ny && fast(spacing_lanes(i, j) * v_inv_sigma)) {
        long kb[C];
        double tb[C];
        V all_fast = lanes_of<V>(1.0);  // a lane stays 1 while the test holds in it, else 0
        for (int m = 0; m < S; ++m) {
          const V h = spacing_lanes(i, j + m * W) * v_inv_sigma;
          all_fast = select_greater(v_half, lane_fabs(h - v_mid), all_fast, zero);
          store_lanes(tb + m * W, split_whole_store(h - v_h_lo, v_inv_dh, kb + m * W));
        }
        if (all_less(zero, all_fast)) {
          for (int m = 0; m < S; ++m, j += W)
            add_fast(j, kb + m * W, load_lanes<V>(tb + m * W), spacing_lanes(i, j),
                     load_lanes<V>(wy_row + j));
          continue;
        }
      }
      // else step by step to the chunk's end
      const int j_end = j + C <= ny ? j + C : ny - ny % W;
      for (; j < j_end; j += W) {
        const V d = spacing_lanes(i, j);
        const V h = d * v_inv_sigma;
        if (fast(h)) {
          long k[W];
          const V tau = split_whole(h - v_h_lo, v_inv_dh, k);
          add_fast(j, k, tau, d, load_lanes<V>(wy_row + j));
        } else if (all_less_equal(v_h_hi, h) && all_less_equal(d, v_finite)) {
          if (WritePressure) store_pressure(i, j, zero);
          ++other_steps;
        } else {
          ++other_steps;
          // (the spacings are read again: d need not stay live across the fast path)
          double gp[W], ga[W];
          for (int l = 0; l < W; ++l) cell(j + l, spacing_m(i, j + l), gp[l], ga[l]);
          add(load_lanes<V>(gp), load_lanes<V>(ga), spacing_lanes(i, j), load_lanes<V>(wy_row + j),
              load_lanes<V>(cy_row + j));
        }
      }
    }
    // The last ny mod W cells: a step over the row's last W cells, the lanes of the cells done
    // above weighted zero (their pressure is stored again, the same bits); cell by cell where
    // that step takes neither the fast path nor the one above the table, or the row is shorter
    // than W.
    const int rem = ny - j;
    if (rem > 0 && ny >= W) {
      const int jt = ny - W;
      const V d = spacing_lanes(i, jt);
      const V h = d * v_inv_sigma;
      if (fast(h)) {
        double on[W];
        for (int l = 0; l < W; ++l) on[l] = l < W - rem ? 0.0 : 1.0;
        long k[W];
        const V tau = split_whole(h - v_h_lo, v_inv_dh, k);
        add_fast(jt, k, tau, d, load_lanes<V>(wy_row + jt) * load_lanes<V>(on));
        tail_fast_cells = rem;
        j = ny;
      } else if (all_less_equal(v_h_hi, h) && all_less_equal(d, v_finite)) {
        if (WritePressure) store_pressure(i, jt, zero);
        j = ny;
      }
    }
    for (; j < ny; ++j) {  // in lane 0
      const double d = spacing_m(i, j);
      double gp, ga;
      cell(j, d, gp, ga);
      add_one(gp, ga, d, j);
    }
    if (deep) {
      for (j = 0; j < ny; ++j) {
        const double d = spacing_m(i, j);
        const double h = d * inv_sigma;
        if (!(h < h_lo)) continue;
        double gp, ga;
        contact_asymptote(p, h, gp, ga);
        if (WritePressure) pressure_Pa(i, j) = s.pressure_scale_Pa * gp;
        add_one(gp, ga, d, j);
      }
    }
    const double f_row = lane_sum(f_sum);
    const double sx = s.pressure_scale_Pa * width_x_m(i);
    sum.force_N += sx * f_row;
    sum.pitch_moment_Nm += sx * f_row * (x_g_m - centre_x_m(i));
    sum.roll_moment_Nm += sx * lane_sum(y_sum);
    sum.force_spacing_Nm += sx * lane_sum(d_sum);
    sum.real_area_m2 += s.area_scale * width_x_m(i) * lane_sum(a_sum);
    const long fast_cells = W * (ny / W - other_steps) + tail_fast_cells;
    sum.cells_in_contact += fast_cells + static_cast<long>(lane_sum(n_sum));
    sum.bad_cells += bad;
  }
  /// Cells (i, j .. j + W - 1) of the spacing, and the pressure stores of W cells.
  KOKKOS_FORCEINLINE_FUNCTION Lanes spacing_lanes(const int i, const int j) const {
    return row_lanes<Lanes>(spacing_m, i, j);
  }
  KOKKOS_FORCEINLINE_FUNCTION void store_pressure(const int i, const int j, const Lanes v) const {
    store_row_lanes(pressure_Pa, i, j, v);
  }
  KOKKOS_INLINE_FUNCTION void init(value_type& v) const { v = value_type(); }
  KOKKOS_INLINE_FUNCTION void join(value_type& a, const value_type& b) const { add(a, b); }
  KOKKOS_INLINE_FUNCTION void join(volatile value_type& a, const volatile value_type& b) const {
    add(a, b);
  }

 private:
  template <class A, class B>
  KOKKOS_INLINE_FUNCTION static void add(A& a, const B& b) {
    a.force_N += b.force_N;
    a.pitch_moment_Nm += b.pitch_moment_Nm;
    a.roll_moment_Nm += b.roll_moment_Nm;
    a.force_spacing_Nm += b.force_spacing_Nm;
    a.real_area_m2 += b.real_area_m2;
    a.cells_in_contact += b.cells_in_contact;
    a.bad_cells += b.bad_cells;
  }
};

}  // namespace liftoff
