// perf_multigrid: the multigrid solver on the Reynolds-like model system (rails/recesses with an
// H^3 jump of 10^3, anisotropy 0.1, Couette convection at cell Peclet 10, power-law upwinding;
// tests/solver/multigrid_model.hpp) against Eigen's SparseLU and single-grid zebra line
// relaxation on the same system, in the same run.
//
//   perf_multigrid [--full] [--threads N] [--sizes 129,257] [--peclet 10] [--eigen-max 513]
//                  [--relax-max-sweeps 2000] [--reps 3] [--galerkin]
//                  [--line-block 0]
// Multigrid runs V(1,1) with restriction from A^T (transpose_restriction = true, the setting of
// the recorded figures); --galerkin uses the solver's default R = P^T.
// Default sizes 129^2 and 257^2 (ctest); --full: 129^2, 257^2, 513^2 and 1025^2.
// Figures of merit: time per solve (to a 1e-8 residual reduction from a zero guess), per
// cycle, and cells x cycles per second. Run once per thread count (--threads 1, --threads 2).
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "perf/perf_args.hpp"
#include "solver/multigrid.hpp"
#include "tests/solver/multigrid_model.hpp"

using namespace liftoff;

namespace {

struct Args {
  bool full = false;
  int threads = 0;
  std::vector<int> sizes;
  double peclet = 10.0;
  int eigen_max = 513;
  int relax_max_sweeps = 2000;
  int reps = 3;
  int line_block = 0;     ///< MultigridOptions::line_block (0: the solver's choice)
  bool galerkin = false;  ///< --galerkin: the solver's default R = P^T instead of A^T
};

Args parse(int argc, char** argv) {
  Args a;
  perf::ArgReader args(argc, argv, "perf_multigrid");
  while (args.next()) {
    if (args.is("--full")) a.full = true;
    else if (args.is("--threads")) a.threads = args.int_value();
    else if (args.is("--sizes")) a.sizes = args.int_list();
    else if (args.is("--peclet")) a.peclet = args.double_value();
    else if (args.is("--eigen-max")) a.eigen_max = args.int_value();
    else if (args.is("--relax-max-sweeps")) a.relax_max_sweeps = args.int_value();
    else if (args.is("--reps")) a.reps = args.int_value();
    else if (args.is("--galerkin")) a.galerkin = true;
    else if (args.is("--line-block")) a.line_block = args.int_value();
    else args.unknown();
  }
  if (a.sizes.empty()) a.sizes = a.full ? std::vector<int>{129, 257, 513, 1025} : std::vector<int>{129, 257};
  return a;
}

double max_relative_difference(const View2D& x, const Eigen::VectorXd& ref) {
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), x);
  const int ny = static_cast<int>(h.extent(1));
  double d = 0.0, s = 0.0;
  for (size_t i = 0; i < h.extent(0); ++i)
    for (int j = 0; j < ny; ++j) {
      const double r = ref(static_cast<long>(i) * ny + j);
      d = std::max(d, std::fabs(h(i, j) - r));
      s = std::max(s, std::fabs(r));
    }
  return d / s;
}

void run(const Args& a) {
  std::printf("perf_multigrid: %s, model cell Peclet %g, tolerance 1e-8 from a zero guess\n",
              execution_space_description().c_str(), a.peclet);
  std::printf("%6s %7s %3s %6s %9s %9s %10s %9s %9s %7s %9s %9s %s\n", "n", "cells", "lev",
              "cycles", "factor", "solve_s", "cycle_ms", "Mcell*cyc", "fmg_s", "lu_s",
              "lu/mg", "relax_s", "relax");
  for (int n : a.sizes) {
    test::ModelProblem mp;
    mp.nx = mp.ny = n;
    mp.peclet_max = a.peclet;
    Stencil5 A;
    test::build_model_problem(mp, A);
    MultigridOptions opt;
    opt.tolerance = 1e-8;
    opt.transpose_restriction = !a.galerkin;
    opt.line_block = a.line_block;
    Multigrid mg;
    mg.setup(n, n, opt);
    View2D x("x", n, n);
    MultigridResult best;
    best.seconds = 1e300;
    for (int r = 0; r < std::max(1, a.reps); ++r) {
      Kokkos::deep_copy(x, 0.0);
      const MultigridResult res = mg.solve(A, x);
      if (res.seconds < best.seconds) best = res;
    }
    double fmg_s = 1e300;
    for (int r = 0; r < std::max(1, a.reps); ++r) fmg_s = std::min(fmg_s, mg.solve_fmg(A, x).seconds);
    const double cells = static_cast<double>(n) * n;
    const double per_cycle = best.seconds / std::max(1, best.cycles);
    const double merit = cells * best.cycles / best.seconds / 1e6;

    double lu_s = -1.0, diff = -1.0;
    if (n <= a.eigen_max) {
      Kokkos::deep_copy(x, 0.0);
      mg.solve(A, x);
      Eigen::SparseMatrix<double> M;
      Eigen::VectorXd rhs;
      test::to_eigen(A, M, rhs);
      Kokkos::Timer t;
      Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
      lu.analyzePattern(M);
      lu.factorize(M);
      const Eigen::VectorXd ref = lu.solve(rhs);
      lu_s = t.seconds();
      diff = max_relative_difference(x, ref);
    }

    // Single-grid line relaxation: the same smoother alone; extrapolated when capped.
    Kokkos::deep_copy(x, 0.0);
    const int cap = n <= 257 ? a.relax_max_sweeps : std::max(50, a.relax_max_sweeps / 8);
    const MultigridResult rel = mg.relax_only(A, x, cap, 1e-8);
    double relax_s = rel.seconds;
    std::string relax_note =
        std::to_string(rel.cycles) + (rel.converged ? " sweeps" : " sweeps, not converged");
    // Rate over the second half of the sweeps (the first ones carry the boundary values in).
    const size_t h = rel.history.size() - 1, h2 = h / 2;
    const double rate = h >= 2 ? std::pow(rel.history[h] / rel.history[h2], 1.0 / (h - h2)) : 0.0;
    if (!rel.converged && rate > 0.0 && rate < 1.0) {
      const double need =
          rel.cycles + std::log(1e-8 * rel.initial_residual / rel.final_residual) / std::log(rate);
      relax_s = rel.seconds / rel.cycles * need;
      char buf[96];
      std::snprintf(buf, sizeof buf, "extrapolated: %.0f sweeps at %.5f/sweep", need, rate);
      relax_note = buf;
    }
    char lu_buf[32] = "-", ratio_buf[32] = "-";
    if (lu_s >= 0) {
      std::snprintf(lu_buf, sizeof lu_buf, "%.3f", lu_s);
      std::snprintf(ratio_buf, sizeof ratio_buf, "%.1f", lu_s / best.seconds);
    }
    std::printf("%6d %7.0f %3d %6d %9.3f %9.4f %10.3f %9.1f %9.4f %7s %9s %9.2f %s\n", n, cells,
                mg.levels(), best.cycles, best.convergence_factor, best.seconds,
                per_cycle * 1e3, merit, fmg_s, lu_buf, ratio_buf, relax_s, relax_note.c_str());
    char diff_buf[48] = "(no SparseLU at this size)";
    if (diff >= 0) std::snprintf(diff_buf, sizeof diff_buf, "%.1e", diff);
    std::printf("        time per cell %.1f ns; multigrid vs SparseLU max relative difference %s\n",
                best.seconds / cells * 1e9, diff_buf);
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  perf::initialize_kokkos(argv[0], a.threads);
  int rc = 0;
  try {
    run(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "perf_multigrid: %s\n", e.what());
    rc = 1;
  }
  Kokkos::finalize();
  return rc;
}
