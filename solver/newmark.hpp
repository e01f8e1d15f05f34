#pragma once
// Newmark-beta time integration for M a + C v + K x = f(x, v, t) (host, small dense systems:
// the slider's 3 degrees of freedom or a handful of suspension modes). The displacement at the
// new level is the unknown; velocity and acceleration follow from it:
//   a1 = (x1 - x0 - dt v0 - dt^2 (1/2 - beta) a0) / (beta dt^2)
//   v1 = v0 + dt ((1 - gamma) a0 + gamma a1)
// beta = 1/4, gamma = 1/2 (average acceleration, the default) is second order, unconditionally
// stable and conserves the energy of an undamped linear system exactly (up to round-off).
// Local error estimate (Zienkiewicz & Xie 1991): e = dt^2 (beta - 1/6) (a1 - a0).
#include <Eigen/Dense>

namespace liftoff {

struct NewmarkParams {
  double beta = 0.25, gamma = 0.5;
};

struct NewmarkState {
  Eigen::VectorXd x, v, a;
};

/// Velocity and acceleration at the new level for the trial displacement x1.
inline void newmark_rates(const NewmarkParams& p, const NewmarkState& s0, double dt,
                          const Eigen::VectorXd& x1, Eigen::VectorXd& v1, Eigen::VectorXd& a1) {
  a1 = (x1 - s0.x - dt * s0.v - dt * dt * (0.5 - p.beta) * s0.a) / (p.beta * dt * dt);
  v1 = s0.v + dt * ((1.0 - p.gamma) * s0.a + p.gamma * a1);
}

/// The predictor: the new displacement if the acceleration stayed a0.
inline Eigen::VectorXd newmark_predict(const NewmarkParams& p, const NewmarkState& s0, double dt) {
  (void)p;
  return s0.x + dt * s0.v + 0.5 * dt * dt * s0.a;
}

/// d(a1)/d(x1) = 1/(beta dt^2), d(v1)/d(x1) = gamma/(beta dt): the step Jacobian is
/// M/(beta dt^2) + C gamma/(beta dt) + K - df/dx - df/dv gamma/(beta dt).
inline double newmark_da_dx(const NewmarkParams& p, double dt) { return 1.0 / (p.beta * dt * dt); }
inline double newmark_dv_dx(const NewmarkParams& p, double dt) { return p.gamma / (p.beta * dt); }

/// Local truncation-error estimate of the displacement over the step.
inline Eigen::VectorXd newmark_error(const NewmarkParams& p, double dt, const Eigen::VectorXd& a0,
                                     const Eigen::VectorXd& a1) {
  return dt * dt * (p.beta - 1.0 / 6.0) * (a1 - a0);
}

/// One step of the linear system M a + C v + K x = f (f at the new level): solves for x1.
/// For tests and for the linear part of the suspension.
inline NewmarkState newmark_linear_step(const NewmarkParams& p, const Eigen::MatrixXd& M,
                                        const Eigen::MatrixXd& C, const Eigen::MatrixXd& K,
                                        const Eigen::VectorXd& f1, const NewmarkState& s0,
                                        double dt) {
  const double ca = newmark_da_dx(p, dt), cv = newmark_dv_dx(p, dt);
  // a1 = ca (x1 - xs), v1 = vs + cv (x1 - xs) with xs, vs the parts independent of x1
  const Eigen::VectorXd xs = s0.x + dt * s0.v + dt * dt * (0.5 - p.beta) * s0.a;
  const Eigen::VectorXd vs = s0.v + dt * (1.0 - p.gamma) * s0.a;
  const Eigen::MatrixXd J = ca * M + cv * C + K;
  const Eigen::VectorXd rhs = f1 + ca * (M * xs) + cv * (C * xs) - C * vs;
  NewmarkState s1;
  s1.x = J.partialPivLu().solve(rhs);
  newmark_rates(p, s0, dt, s1.x, s1.v, s1.a);
  return s1;
}

}  // namespace liftoff
