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
  FukuiKaneko = 2  ///< Q̂ = 6 Q_P(D)/D, Q_P from a cubic Hermite table in ln D
};

/// Flow-factor model, copied by value into kernels. TV is the table View type (device
/// TableView, or a host View for host evaluation).
///
/// Fukui–Kaneko table: nodes s_k = s0 + k ds (s = ln D), k = 0..n-1, sampling
/// R(s) = Q_P(D) - D/6 and dR/ds (R is smooth and bounded in both limits, which keeps the cubic
/// Hermite interpolation accurate to ~1e-9). The Hermite cubic of interval k is stored as its
/// power-basis coefficients in u = (s - s_k)/ds, coef(4k + m) for u^m, m = 0..3, so that an
/// evaluation is two Horner sums on one 32-byte record. Outside the table:
///  - D < D_min = exp(s0): R continues linearly in s with the end slope. This is the
///    free-molecular (Knudsen) asymptote of the exact formula, Q_P ~ -ln(D)/sqrt(pi) + const,
///    so Q_P and Q̂ stay finite for D > 0, grow monotonically as D -> 0, and are C1 at D_min.
///    D is clamped at 1e-300 so zeta <= 0 still returns a finite number.
///  - D > D_max: R = A + B/D with A, B matching value and slope at D_max (the continuum
///    asymptote Q_P = D/6 + A + B/D, so Q̂ -> 1 as D -> infinity).
template <class TV>
struct FlowFactorModel {
  int kind = static_cast<int>(FlowFactorKind::Continuum);
  double kappa = 0.0;  ///< lambda_a / h_m
  double c1 = 0.0, c2 = 0.0;
  double D0 = 0.0;
  // table
  TV coef;  ///< 4 (n - 1) power-basis coefficients (see above)
  double s0 = 0.0, inv_ds = 1.0, ds = 1.0;
  int n = 0;
  double lo_R = 0.0, lo_dR = 0.0;  ///< R and dR/ds at s0 (the linear continuation below)
  double hi_A = 0.0, hi_B = 0.0;   ///< R = hi_A + hi_B / D above the table

  /// R(ln D) and dR/ds at D > 0 (clamped at 1e-300); inv_D = 1 / D (clamped).
  KOKKOS_INLINE_FUNCTION void fk_remainder(double D, double& r, double& drds, double& inv_D) const {
    D = kmath::fmax(D, 1e-300);
    inv_D = 1.0 / D;
    const double s = kmath::log(D);
    const double t = (s - s0) * inv_ds;
    if (t <= 0.0) {
      drds = lo_dR;
      r = lo_R + lo_dR * (s - s0);
    } else if (t >= static_cast<double>(n - 1)) {
      r = hi_A + hi_B * inv_D;
      drds = -hi_B * inv_D;
    } else {
      int k = static_cast<int>(t);  // t > 0: truncation is the floor
      if (k > n - 2) k = n - 2;
      const double u = t - static_cast<double>(k);
      const int b = 4 * k;
      const double a0 = coef(b), a1 = coef(b + 1), a2 = coef(b + 2), a3 = coef(b + 3);
      r = a0 + u * (a1 + u * (a2 + u * a3));
      drds = (a1 + u * (2.0 * a2 + u * (3.0 * a3))) * inv_ds;
    }
  }

  /// Q_P(D) and dQ_P/dD from the table (D > 0).
  KOKKOS_INLINE_FUNCTION void fk_poiseuille(double D, double& qp, double& dqp_dD) const {
    double r, drds, inv_D;
    fk_remainder(D, r, drds, inv_D);
    qp = r + kmath::fmax(D, 1e-300) / 6.0;
    dqp_dD = drds * inv_D + 1.0 / 6.0;
  }

  /// Q̂(zeta) and g = d(Q̂ zeta)/d zeta for zeta = P H.
  KOKKOS_INLINE_FUNCTION void evaluate(double zeta, double& qhat, double& g) const {
    if (kind == static_cast<int>(FlowFactorKind::Continuum)) {
      qhat = 1.0;
      g = 1.0;
    } else if (kind == static_cast<int>(FlowFactorKind::Polynomial)) {
      const double z = kmath::fmax(zeta, 1e-300);
      const double K = kappa / z;
      qhat = 1.0 + c1 * K + c2 * K * K;
      g = 1.0 - c2 * K * K;  // d/dz (z + c1 kappa + c2 kappa^2 / z)
    } else {
      // Q̂ = 6 Q_P / D = 6 R / D + 1 and g = 6 dQ_P/dD = 6 (dR/ds) / D + 1: one division
      const double z = kmath::fmax(zeta, 1e-300);
      double r, drds, inv_D;
      fk_remainder(D0 * z, r, drds, inv_D);
      qhat = 6.0 * r * inv_D + 1.0;
      g = 6.0 * drds * inv_D + 1.0;
    }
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
