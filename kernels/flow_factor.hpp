#pragma once
// Poiseuille flow factor Q̂ of the generalized Reynolds equation, evaluated inside kernels
// through one inline function (FlowFactorModel::evaluate). The host builds the model once per
// run (solver/flow_factor.hpp: make_flow_factor); the kernels only read it.
//
// Variable: zeta = P H (nondimensional pressure times spacing). With kappa = lambda_a / h_m the
// local Knudsen number is K = kappa / zeta and the Fukui–Kaneko inverse Knudsen number is
// D = D0 zeta, D0 = (sqrt(pi)/2) / kappa.
//
// evaluate() returns Q̂ and g = d(Q̂ zeta)/d zeta, so that the diffusion coefficient
// Gamma = Q̂ P H^3 = (Q̂ zeta) H^2 has dGamma/dP = g H^3 (what a Newton Jacobian needs).
#include "kernels/types.hpp"

namespace liftoff {

enum class FlowFactorKind : int {
  Continuum = 0,   ///< Q̂ = 1
  Polynomial = 1,  ///< Q̂ = 1 + c1 K + c2 K^2 (first order, second order, user polynomial)
  FukuiKaneko = 2  ///< Q̂ = 6 Q_P(D)/D from a cubic Hermite table indexed by the bits of D
};

/// Flow-factor model, copied by value into kernels. TV is the table View type (device
/// TableView, or a host View for host evaluation).
///
/// Fukui–Kaneko table, read without a logarithm: each octave [2^e, 2^(e+1)) of D,
/// e = e_lo .. e_lo + n_oct - 1, is split into K = 2^log2_per_octave equal intervals
/// [2^e (1 + k/K), 2^e (1 + (k+1)/K)), so that the interval and the local coordinate u in
/// [0, 1) are bit fields of D (exponent, top log2 K mantissa bits, the rest). On each interval
/// R = Q_P - D/6 (smooth and bounded in both limits) is a cubic Hermite piece in u (values
/// and slopes of the exact formula at both ends), stored as power-basis coefficients
/// coef(4 m + i) of u^i: one 32-byte record per evaluation. With D = 2^e (K + k + u)/K,
/// dR/dD = (K + k + u) (dR/du) / D, so Q̂ = 6 R/D + 1 and g = 6 dQ_P/dD = 6 dR/dD + 1 take one
/// division. K = 64 (the default): relative width 1/64 per interval (like 0.008 - 0.016 in
/// ln D), interpolation error 2.3e-10. Outside the table:
///  - D < D_lo = 2^e_lo: R continues linearly in s = ln D with the end slope. This is the
///    free-molecular (Knudsen) asymptote of the exact formula, Q_P ~ -ln(D)/sqrt(pi) + const,
///    so Q_P and Q̂ stay finite for D > 0, grow monotonically as D -> 0, and are C1 at D_lo.
///    D is clamped at 1e-300 so zeta <= 0 still returns a finite number.
///  - D >= D_hi = 2^(e_lo + n_oct): R = A + B/D with A, B matching value and slope at D_hi
///    (the continuum asymptote Q_P = D/6 + A + B/D, so Q̂ -> 1 as D -> infinity).
template <class TV>
struct FlowFactorModel {
  int kind = static_cast<int>(FlowFactorKind::Continuum);
  double kappa = 0.0;  ///< lambda_a / h_m
  double c1 = 0.0, c2 = 0.0;
  double D0 = 0.0;
  // table
  TV coef;  ///< 4 n_oct K power-basis coefficients of R(u) (see above)
  int biased_e_lo = 0;   ///< biased IEEE exponent of D_lo = 2^e_lo (1023 + e_lo)
  int n_oct = 0;         ///< octaves in the table
  int log2_per_octave = 6;
  double u_scale = 0.0;  ///< 2^-(52 - log2_per_octave): the mantissa bits below the interval index as u
  double s_lo = 0.0;     ///< ln D_lo
  double lo_R = 0.0, lo_dR = 0.0;  ///< R and dR/ds at D_lo (the linear continuation below)
  double hi_A = 0.0, hi_B = 0.0;   ///< R = hi_A + hi_B / D at and above D_hi

  /// Fukui–Kaneko Q̂ and g = 6 dQ_P/dD at D > 0 (clamped at 1e-300).
  KOKKOS_FORCEINLINE_FUNCTION void fk_evaluate(double D, double& qhat, double& g) const {
    D = kmath::fmax(D, 1e-300);
    const double inv_D = 1.0 / D;
    const std::uint64_t bits = double_bits(D);
    const int oct = static_cast<int>(bits >> 52) - biased_e_lo;  // D > 0: no sign bit
    double r, dRdD;
    if (oct >= 0 && oct < n_oct) {
      int b;
      double u, kk;
      table_point(bits, oct, b, u, kk);
      table_piece(coef(b), coef(b + 1), coef(b + 2), coef(b + 3), u, kk, inv_D, r, dRdD);
    } else if (oct < 0) {
      r = lo_R + lo_dR * (kmath::log(D) - s_lo);
      dRdD = lo_dR * inv_D;
    } else {
      r = hi_A + hi_B * inv_D;
      dRdD = -hi_B * inv_D * inv_D;
    }
    qhat = 6.0 * r * inv_D + 1.0;
    g = 6.0 * dRdD + 1.0;
  }

  /// The table interval of D inside the table (bits = D's bits, oct its octave): the record's
  /// first coefficient b, the local coordinate u and K + k (D = 2^e (K + k + u) / K).
  KOKKOS_FORCEINLINE_FUNCTION void table_point(std::uint64_t bits, int oct, int& b, double& u,
                                               double& kk) const {
    const int shift = 52 - log2_per_octave;  // mantissa bits below the interval index
    const std::uint64_t mant = bits & ((std::uint64_t(1) << 52) - 1);
    const int k = static_cast<int>(mant >> shift);
    u = static_cast<double>(static_cast<std::int64_t>(mant & ((std::uint64_t(1) << shift) - 1))) *
        u_scale;
    b = 4 * ((oct << log2_per_octave) + k);
    kk = static_cast<double>((1 << log2_per_octave) + k);
  }

  /// R and dR/dD of one cubic piece (coefficients a0..a3 of u^i), for double or DoublePair.
  template <class T>
  KOKKOS_FORCEINLINE_FUNCTION static void table_piece(const T& a0, const T& a1, const T& a2,
                                                      const T& a3, const T& u, const T& kk,
                                                      const T& inv_D, T& r, T& dRdD) {
    r = a0 + u * (a1 + u * (a2 + u * a3));
    dRdD = (a1 + u * (lanes_of<T>(2.0) * a2 + u * (lanes_of<T>(3.0) * a3))) * (kk + u) * inv_D;
  }

  /// fk_evaluate of two values of D at once (lanes; the same operations per lane, so the same
  /// bits): in pairs where both lie in the table, lane by lane otherwise.
  KOKKOS_FORCEINLINE_FUNCTION void fk_evaluate(DoublePair D_in, DoublePair& qhat,
                                               DoublePair& g) const {
    const DoublePair D = pair_fmax(D_in, splat(1e-300));
    const std::uint64_t bits0 = double_bits(D.first()), bits1 = double_bits(D.second());
    const int oct0 = static_cast<int>(bits0 >> 52) - biased_e_lo;
    const int oct1 = static_cast<int>(bits1 >> 52) - biased_e_lo;
    if (!(oct0 >= 0 && oct0 < n_oct && oct1 >= 0 && oct1 < n_oct)) {
      double q0, g0, q1, g1;
      fk_evaluate(D.first(), q0, g0);
      fk_evaluate(D.second(), q1, g1);
      qhat = pair_of(q0, q1);
      g = pair_of(g0, g1);
      return;
    }
    const DoublePair inv_D = splat(1.0) / D;
    int b0, b1;
    double u0, u1, k0, k1;
    table_point(bits0, oct0, b0, u0, k0);
    table_point(bits1, oct1, b1, u1, k1);
    DoublePair r, dRdD;
    table_piece(pair_of(coef(b0), coef(b1)), pair_of(coef(b0 + 1), coef(b1 + 1)),
                pair_of(coef(b0 + 2), coef(b1 + 2)), pair_of(coef(b0 + 3), coef(b1 + 3)),
                pair_of(u0, u1), pair_of(k0, k1), inv_D, r, dRdD);
    qhat = splat(6.0) * r * inv_D + splat(1.0);
    g = splat(6.0) * dRdD + splat(1.0);
  }

  /// Q_P(D) and dQ_P/dD from the table (D > 0).
  KOKKOS_INLINE_FUNCTION void fk_poiseuille(double D, double& qp, double& dqp_dD) const {
    double qh, g;
    fk_evaluate(D, qh, g);
    qp = kmath::fmax(D, 1e-300) * qh / 6.0;
    dqp_dD = g / 6.0;
  }

  /// evaluate() for a kind known at compile time (Kind = static_cast<int>(FlowFactorKind)):
  /// kernels that run per face instantiate one body per kind instead of branching on `kind`
  /// (which must equal Kind).
  template <int Kind>
  KOKKOS_FORCEINLINE_FUNCTION void evaluate_as(double zeta, double& qhat, double& g) const {
    if constexpr (Kind == static_cast<int>(FlowFactorKind::Continuum)) {
      qhat = 1.0;
      g = 1.0;
    } else if constexpr (Kind == static_cast<int>(FlowFactorKind::Polynomial)) {
      const double z = kmath::fmax(zeta, 1e-300);
      const double K = kappa / z;
      qhat = 1.0 + c1 * K + c2 * K * K;
      g = 1.0 - c2 * K * K;  // d/dz (z + c1 kappa + c2 kappa^2 / z)
    } else {
      // Q̂(zeta) = Q̂_FK(D0 zeta); d(Q̂ zeta)/d zeta = d(Q̂ D)/dD = 6 dQ_P/dD
      fk_evaluate(D0 * kmath::fmax(zeta, 1e-300), qhat, g);
    }
  }

  /// evaluate_as of two values of zeta at once (lanes; the same operations per lane).
  template <int Kind>
  KOKKOS_FORCEINLINE_FUNCTION void evaluate_as(DoublePair zeta, DoublePair& qhat,
                                               DoublePair& g) const {
    if constexpr (Kind == static_cast<int>(FlowFactorKind::Continuum)) {
      qhat = splat(1.0);
      g = splat(1.0);
    } else if constexpr (Kind == static_cast<int>(FlowFactorKind::Polynomial)) {
      const DoublePair z = pair_fmax(zeta, splat(1e-300));
      const DoublePair K = splat(kappa) / z;
      qhat = splat(1.0) + splat(c1) * K + splat(c2) * K * K;
      g = splat(1.0) - splat(c2) * K * K;
    } else {
      fk_evaluate(splat(D0) * pair_fmax(zeta, splat(1e-300)), qhat, g);
    }
  }

  /// Q̂(zeta) and g = d(Q̂ zeta)/d zeta for zeta = P H.
  KOKKOS_FORCEINLINE_FUNCTION void evaluate(double zeta, double& qhat, double& g) const {
    if (kind == static_cast<int>(FlowFactorKind::Continuum))
      evaluate_as<static_cast<int>(FlowFactorKind::Continuum)>(zeta, qhat, g);
    else if (kind == static_cast<int>(FlowFactorKind::Polynomial))
      evaluate_as<static_cast<int>(FlowFactorKind::Polynomial)>(zeta, qhat, g);
    else
      evaluate_as<static_cast<int>(FlowFactorKind::FukuiKaneko)>(zeta, qhat, g);
  }

  KOKKOS_INLINE_FUNCTION double qhat(double zeta) const {
    double q, g;
    evaluate(zeta, q, g);
    return q;
  }
};

using HostTableView = Kokkos::View<const double*, HostSpace>;
using FlowFactorDevice = FlowFactorModel<TableView>;
using FlowFactorHost = FlowFactorModel<HostTableView>;

/// Kernel functor: qhat(k) = Q̂(zeta(k)), g(k) = d(Q̂ zeta)/d zeta (for tests and diagnostics).
struct EvaluateFlowFactor {
  FlowFactorDevice model;
  ConstView1D zeta;
  View1D qhat, g;
  KOKKOS_INLINE_FUNCTION void operator()(const int k) const {
    double q, gg;
    model.evaluate(zeta(k), q, gg);
    qhat(k) = q;
    g(k) = gg;
  }
};

}  // namespace liftoff
