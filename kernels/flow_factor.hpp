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
/// Fukui–Kaneko table: nodes s_k = s0 + k ds (s = ln D), k = 0..n-1, holding
/// R(s) = Q_P(D) - D/6 and dR/ds (R is smooth and bounded in both limits, which keeps the cubic
/// Hermite interpolation accurate to ~1e-9). Outside the table:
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
  TV R, dR;
  double s0 = 0.0, inv_ds = 1.0, ds = 1.0;
  int n = 0;
  double hi_A = 0.0, hi_B = 0.0;  ///< R = hi_A + hi_B / D above the table

  /// Q_P(D) and dQ_P/dD from the table (D > 0).
  KOKKOS_INLINE_FUNCTION void fk_poiseuille(double D, double& qp, double& dqp_dD) const {
    D = kmath::fmax(D, 1e-300);
    const double s = kmath::log(D);
    const double t = (s - s0) * inv_ds;
    double r, drds;
    if (t <= 0.0) {
      drds = dR(0);
      r = R(0) + drds * (s - s0);
    } else if (t >= static_cast<double>(n - 1)) {
      r = hi_A + hi_B / D;
      drds = -hi_B / D;
    } else {
      int k = static_cast<int>(kmath::floor(t));
      if (k > n - 2) k = n - 2;
      const double u = t - static_cast<double>(k);
      const double u2 = u * u, u3 = u2 * u;
      const double h00 = 2.0 * u3 - 3.0 * u2 + 1.0, h10 = u3 - 2.0 * u2 + u;
      const double h01 = -2.0 * u3 + 3.0 * u2, h11 = u3 - u2;
      const double y0 = R(k), y1 = R(k + 1), m0 = dR(k) * ds, m1 = dR(k + 1) * ds;
      r = h00 * y0 + h10 * m0 + h01 * y1 + h11 * m1;
      const double d00 = 6.0 * u2 - 6.0 * u, d10 = 3.0 * u2 - 4.0 * u + 1.0;
      const double d01 = -6.0 * u2 + 6.0 * u, d11 = 3.0 * u2 - 2.0 * u;
      drds = (d00 * y0 + d10 * m0 + d01 * y1 + d11 * m1) * inv_ds;
    }
    qp = r + D / 6.0;
    dqp_dD = drds / D + 1.0 / 6.0;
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
      const double z = kmath::fmax(zeta, 1e-300);
      const double D = D0 * z;
      double qp, dqp;
      fk_poiseuille(D, qp, dqp);
      qhat = 6.0 * qp / D;
      g = 6.0 * dqp;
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
