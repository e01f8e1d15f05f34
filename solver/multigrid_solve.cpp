// Multigrid solve: residuals with deterministic norms, V/W/F cycles, full multigrid, and the
// checks that stop a solve on NaN or divergence.
#include <cmath>
#include <string>

#include "kernels/line_smoother.hpp"
#include "solver/error.hpp"
#include "solver/multigrid.hpp"

namespace liftoff {

namespace {
constexpr double kDivergenceGrowth = 1e6;

void finish(MultigridResult& res, double tolerance, const Kokkos::Timer& timer) {
  res.final_residual = res.history.back();
  res.converged = res.final_residual <= tolerance * res.initial_residual;
  res.convergence_factor =
      (res.cycles > 0 && res.initial_residual > 0.0)
          ? std::pow(res.final_residual / res.initial_residual, 1.0 / res.cycles)
          : 0.0;
  Kokkos::fence();
  res.seconds = timer.seconds();
}
}  // namespace

// Row partial sums are added on the host in a fixed order: the norm, and every decision taken
// from it, is the same for any number of threads.
double Multigrid::host_sum(const View1D& partial, const HostView1D& host, int n) const {
  Kokkos::deep_copy(host, partial);
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += host(i);
  return s;
}

double Multigrid::residual(int l, bool norm) {
  Level& lev = levels_[l];
  const RangePolicy rows(0, lev.nx);
  if (l == 0)
    Kokkos::parallel_for("liftoff::Multigrid::residual", rows,
                         ResidualRows<false>{lev.A, lev.x, lev.r, lev.partial, lev.nx, lev.ny});
  else
    Kokkos::parallel_for("liftoff::Multigrid::residual", rows,
                         ResidualRows<true>{lev.A, lev.x, lev.r, lev.partial, lev.nx, lev.ny});
  return norm ? std::sqrt(host_sum(lev.partial, lev.host_partial, lev.nx)) : 0.0;
}

void Multigrid::fail_non_finite(int cycle_index, const char* where) {
  std::string detail;
  for (int l = 0; l < levels(); ++l) {
    const Level& lev = levels_[l];
    const View2D fields[] = {lev.A.aP,  lev.A.aE,  lev.A.aW,  lev.A.aN,  lev.A.aS, lev.A.aNE,
                             lev.A.aNW, lev.A.aSE, lev.A.aSW, lev.A.b,   lev.x};
    const char* names[] = {"aP", "aE", "aW", "aN", "aS", "aNE", "aNW", "aSE", "aSW", "b", "x"};
    for (int k = 0; k < 11; ++k) {
      if (fields[k].data() == nullptr) continue;
      int count = 0;
      Kokkos::parallel_reduce("liftoff::Multigrid::count_non_finite",
                              MDPolicy2D({0, 0}, {lev.nx, lev.ny}), CountNonFinite{fields[k]},
                              count);
      if (count > 0) {
        detail = "first non-finite values on level " + std::to_string(l) + " (" +
                 std::to_string(lev.nx) + " x " + std::to_string(lev.ny) + "): " +
                 std::to_string(count) + " in " + names[k];
        break;
      }
    }
    if (!detail.empty()) break;
  }
  throw Error("Multigrid: non-finite residual on level 0 (" + std::to_string(levels_[0].nx) +
              " x " + std::to_string(levels_[0].ny) + ", " + where + ") in cycle " +
              std::to_string(cycle_index) + "; " +
              (detail.empty() ? std::string("no non-finite field found") : detail));
}

void Multigrid::check_residual(double norm, double initial, int cycle_index, const char* where) {
  if (!std::isfinite(norm)) fail_non_finite(cycle_index, where);
  if (norm > kDivergenceGrowth * initial)
    throw Error("Multigrid: diverging on level 0 (" + std::to_string(levels_[0].nx) + " x " +
                std::to_string(levels_[0].ny) + "): residual " + std::to_string(norm) +
                " after " + where + " " + std::to_string(cycle_index) + " is more than 1e6 x the initial " +
                std::to_string(initial));
}

void Multigrid::cycle(int l, MultigridOptions::Cycle type) {
  if (type == MultigridOptions::Cycle::V && serial_cycle(l)) return;  // small levels: one launch
  if (l + 1 == levels()) {
    relax(l, options_.coarse_sweeps);
    return;
  }
  relax(l, options_.pre_sweeps);
  residual(l, false);  // the cycle needs r, not its norm
  restrict_residual(l);
  switch (type) {
    case MultigridOptions::Cycle::V:
      cycle(l + 1, type);
      break;
    case MultigridOptions::Cycle::W:
      cycle(l + 1, type);
      // On the coarsest level a second visit would only repeat its relaxation sweeps.
      if (l + 2 < levels()) cycle(l + 1, type);
      break;
    case MultigridOptions::Cycle::F:
      cycle(l + 1, MultigridOptions::Cycle::F);
      if (l + 2 < levels()) cycle(l + 1, MultigridOptions::Cycle::V);
      break;
  }
  correct(l);
  relax(l, options_.post_sweeps);
}

void Multigrid::guard_restriction(const MultigridResult& res) {
  const size_t n = res.history.size();
  if (transpose_restriction_ && n >= 3 && res.history[n - 1] > 0.5 * res.history[n - 2]) {
    transpose_restriction_ = false;
    build_hierarchy();
  }
}

MultigridResult Multigrid::solve(const Stencil5& A, View2D x) {
  if (options_.krylov) return solve_krylov(A, x);
  ProfileRegion region("liftoff::Multigrid::solve");
  Kokkos::fence();
  Kokkos::Timer timer;
  bind_fine(A, x);
  transpose_restriction_ =
      options_.transpose_restriction && options_.cycle == MultigridOptions::Cycle::V;
  cycle_index_ = 0;
  build_hierarchy();
  MultigridResult res;
  res.initial_residual = residual(0);
  res.history.push_back(res.initial_residual);
  if (!std::isfinite(res.initial_residual)) fail_non_finite(0, "initial residual");
  const double target = options_.tolerance * res.initial_residual;
  double norm = res.initial_residual;
  while (norm > target && res.cycles < options_.max_cycles) {
    cycle_index_ = ++res.cycles;
    {
      ProfileRegion c("liftoff::Multigrid::cycle");
      cycle(0, options_.cycle);
    }
    norm = residual(0);
    res.history.push_back(norm);
    check_residual(norm, res.initial_residual, res.cycles, "cycle");
    guard_restriction(res);
  }
  finish(res, options_.tolerance, timer);
  return res;
}

MultigridResult Multigrid::solve_fmg(const Stencil5& A, View2D x) {
  ProfileRegion region("liftoff::Multigrid::solve_fmg");
  Kokkos::fence();
  Kokkos::Timer timer;
  bind_fine(A, x);
  transpose_restriction_ =
      options_.transpose_restriction && options_.cycle == MultigridOptions::Cycle::V;
  cycle_index_ = 0;
  build_hierarchy();
  Level& f = levels_[0];
  Kokkos::parallel_for("liftoff::Multigrid::dirichlet_lift", MDPolicy2D({0, 0}, {f.nx, f.ny}),
                       DirichletLift{f.A.aP, f.A.b, f.mask, f.x});
  MultigridResult res;
  res.initial_residual = residual(0);
  res.history.push_back(res.initial_residual);
  if (!std::isfinite(res.initial_residual)) fail_non_finite(0, "initial residual");
  if (res.initial_residual == 0.0) {
    finish(res, options_.tolerance, timer);
    return res;
  }
  {
    ProfileRegion fmg("liftoff::Multigrid::fmg_pass");
    cycle_index_ = 1;
    // Down: the correction equations A_l e_l = R r_{l-1}, each from a zero guess (r_l = b_l).
    const int L = levels();
    for (int l = 0; l + 1 < L; ++l) {
      if (l > 0) residual(l);
      restrict_residual(l);
    }
    relax(L - 1, options_.coarse_sweeps);
    // Up: interpolate each level's solution as the next finer one's start, then one cycle.
    for (int l = L - 2; l >= 0; --l) {
      prolong(l, 1.0, false);
      cycle(l, options_.cycle);
    }
  }
  res.cycles = 1;
  double norm = residual(0);
  res.history.push_back(norm);
  check_residual(norm, res.initial_residual, 1, "full-multigrid pass");
  const double target = options_.tolerance * res.initial_residual;
  while (norm > target && res.cycles < options_.max_cycles) {
    cycle_index_ = ++res.cycles;
    {
      ProfileRegion c("liftoff::Multigrid::cycle");
      cycle(0, options_.cycle);
    }
    norm = residual(0);
    res.history.push_back(norm);
    check_residual(norm, res.initial_residual, res.cycles, "cycle");
    guard_restriction(res);
  }
  finish(res, options_.tolerance, timer);
  return res;
}

// ---------------------------------------------------------------- BiCGStab acceleration
double Multigrid::sum_partial(const View1D& partial) {
  Level& f = levels_[0];
  return host_sum(partial, f.host_partial, f.nx);
}

void Multigrid::precondition(const View2D& in, const View2D& out) {
  Level& f = levels_[0];
  const View2D b = f.A.b, x = f.x;
  f.A.b = in;
  f.x = out;  // zero: the caller's last kernel zeroed it
  cycle(0, options_.cycle);
  f.A.b = b;
  f.x = x;
}

// Right-preconditioned BiCGStab: x = x0 + M^{-1} y, M^{-1} = one multigrid cycle from zero.
// Breakdown (rho or (rhat, v) = 0) restarts from the current residual.
MultigridResult Multigrid::solve_krylov(const Stencil5& A, View2D x) {
  ProfileRegion region("liftoff::Multigrid::solve_krylov");
  LIFTOFF_REQUIRE(kr_.data() != nullptr, "Multigrid: krylov solve without krylov setup");
  Kokkos::fence();
  Kokkos::Timer timer;
  bind_fine(A, x);
  transpose_restriction_ = false;
  cycle_index_ = 0;
  prepare_hierarchy();
  Level& f = levels_[0];
  const int nx = f.nx, ny = f.ny;
  const RangePolicy rows(0, nx);
  MultigridResult res;
  res.initial_residual = residual(0);
  res.history.push_back(res.initial_residual);
  if (!std::isfinite(res.initial_residual)) fail_non_finite(0, "initial residual");
  const double target = options_.tolerance * res.initial_residual;
  double norm = res.initial_residual;
  bool restart = true;
  bool r_fresh = true;  // f.r still holds b - A x from the initial residual (no cycle since)
  double rho = 1.0, alpha = 1.0, omega = 1.0;
  int iteration = 0;
  while (norm > target && res.cycles + 2 <= options_.max_cycles) {
    if (restart) {  // r = rhat = b - A x, p = r (the direction from p = v = 0)
      if (!r_fresh) residual(0, false);
      r_fresh = false;
      Kokkos::parallel_for("liftoff::Multigrid::krylov_restart", rows,
                           KrylovRestart{f.r, kr_, krhat_, kp_, kph_, f.partial, ny});
      rho = sum_partial(f.partial);
      alpha = omega = 1.0;
      restart = false;
      if (rho == 0.0) break;
    }
    cycle_index_ = ++iteration;
    precondition(kp_, kph_);  // kph_ zeroed by the restart or the last direction
    Kokkos::parallel_for("liftoff::Multigrid::krylov_matvec", rows,
                         KrylovMatVec{f.A, kph_, kv_, krhat_, f.partial, f.partial2, nx, ny});
    const double rhat_v = sum_partial(f.partial);
    if (!std::isfinite(rhat_v)) fail_non_finite(iteration, "BiCGStab iteration");
    if (rhat_v == 0.0) {
      restart = true;
      continue;
    }
    alpha = rho / rhat_v;
    Kokkos::parallel_for("liftoff::Multigrid::krylov_half_step", rows,
                         KrylovHalfStep{ks_, kr_, kv_, ksh_, alpha, f.partial, ny});
    const double half_norm = std::sqrt(sum_partial(f.partial));
    if (half_norm <= target) {
      // converged at the half step: x += alpha M^{-1} p, one cycle instead of two (the
      // recursion's residual is s; the true one is taken after the loop)
      Kokkos::parallel_for("liftoff::Multigrid::krylov_half_update", rows,
                           KrylovHalfUpdate{x, kph_, alpha, ny});
      res.cycles += 1;
      norm = half_norm;
      res.history.push_back(norm);
      check_residual(norm, res.initial_residual, iteration, "BiCGStab half step");
      break;
    }
    precondition(ks_, ksh_);  // ksh_ zeroed by the half step
    Kokkos::parallel_for("liftoff::Multigrid::krylov_matvec", rows,
                         KrylovMatVec{f.A, ksh_, kt_, ks_, f.partial, f.partial2, nx, ny});
    const double ts = sum_partial(f.partial);
    const double tt = sum_partial(f.partial2);
    omega = tt > 0.0 ? ts / tt : 0.0;
    Kokkos::parallel_for("liftoff::Multigrid::krylov_update", rows,
                         KrylovUpdate{x, kph_, ksh_, kr_, ks_, kt_, krhat_, alpha, omega,
                                      f.partial, f.partial2, ny});
    res.cycles += 2;
    norm = std::sqrt(sum_partial(f.partial));
    const double rho_new = sum_partial(f.partial2);
    res.history.push_back(norm);
    check_residual(norm, res.initial_residual, iteration, "BiCGStab iteration");
    if (omega == 0.0 || rho_new == 0.0) {
      restart = true;
      continue;
    }
    const double beta = (rho_new / rho) * (alpha / omega);
    rho = rho_new;
    Kokkos::parallel_for("liftoff::Multigrid::krylov_direction", rows,
                         KrylovDirection{kp_, kr_, kv_, kph_, beta, omega, ny});
  }
  // the true residual (the recursion's drifts from it near machine precision)
  res.history.back() = residual(0);
  finish(res, options_.tolerance, timer);
  return res;
}

}  // namespace liftoff
