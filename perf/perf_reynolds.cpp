// perf_reynolds: steady Reynolds solve of the CML pico slider at CML Air's converged attitude
// (6.872 nm, 117.28 urad, -2.17 urad; /work/shared/reference/cml-air-pico.md) with the default
// linear solver (BiCGStab + multigrid V(1,1)), against the same Newton solve with Eigen's
// SparseLU, and on the last Newton system of the solve: the multigrid (BiCGStab and plain
// V-cycles), SparseLU and single-grid zebra line relaxation (Multigrid::relax_only), each to a
// 1e-8 residual reduction from a zero guess.
//
//   perf_reynolds [--full] [--threads N] [--sizes 129,257] [--eigen-max 513]
//                 [--relax-max-sweeps 2000] [--line-block 0]
// Default sizes 129^2 and 257^2 (ctest); --full: 129^2, 257^2, 513^2, 1025^2. SparseLU is
// skipped above --eigen-max. Run once per thread count (--threads 1, --threads 2).
// Needs the shared CML pico sample (LIFTOFF_SHARED_DIR); says so and passes without it.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "solver/case_io.hpp"
#include "solver/direct_solver.hpp"
#include "solver/error.hpp"
#include "solver/geometry.hpp"
#include "perf/perf_args.hpp"
#include "solver/multigrid.hpp"
#include "solver/reynolds.hpp"

using namespace liftoff;

namespace {

struct Args {
  bool full = false;
  int threads = 0;
  std::vector<int> sizes;
  int eigen_max = 513;
  int relax_max_sweeps = 2000;
  int line_block = 0;  ///< MultigridOptions::line_block (0: the solver's choice)
};

Args parse(int argc, char** argv) {
  Args a;
  perf::ArgReader args(argc, argv, "perf_reynolds");
  while (args.next()) {
    if (args.is("--full")) a.full = true;
    else if (args.is("--threads")) a.threads = args.int_value();
    else if (args.is("--sizes")) a.sizes = args.int_list();
    else if (args.is("--eigen-max")) a.eigen_max = args.int_value();
    else if (args.is("--relax-max-sweeps")) a.relax_max_sweeps = args.int_value();
    else if (args.is("--line-block")) a.line_block = args.int_value();
    else args.unknown();
  }
  if (a.sizes.empty())
    a.sizes = a.full ? std::vector<int>{129, 257, 513, 1025} : std::vector<int>{129, 257};
  return a;
}

struct Geometry {
  Grid g;
  View2D cv, xf, yf;
};

Geometry pico_geometry(const Case& c, int n) {
  Geometry geo;
  geo.g.x = uniform_grid_1d(n, c.slider.length_m);
  geo.g.y = uniform_grid_1d(n, c.slider.width_m);
  geo.g.length_m = c.slider.length_m;
  geo.g.width_m = c.slider.width_m;
  const Clearance cl = build_clearance(c.slider, geo.g, 4);
  Attitude a;
  a.fly_height_m = 6.872e-9;
  a.pitch_rad = 117.28e-6;
  a.roll_rad = -2.17e-6;
  geo.cv = View2D("h_cv", n, n);
  geo.xf = View2D("h_xf", n + 1, n);
  geo.yf = View2D("h_yf", n, n + 1);
  compute_spacing(cl, a, geo.cv, geo.xf, geo.yf);
  return geo;
}

void print_linear(const char* what, int n, double seconds, int cycles, double reduction) {
  const double cells = static_cast<double>(n) * n;
  std::printf("  %-26s %5d^2 %9.4f s %5d cycles %9.3f ms/cycle %9.3g cells*cycles/s  reduction %.1e\n",
              what, n, seconds, cycles, cycles > 0 ? 1e3 * seconds / cycles : 0.0,
              seconds > 0.0 ? cells * cycles / seconds : 0.0, reduction);
}

void run_size(const Case& c, const Args& args, int n) {
  const Geometry geo = pico_geometry(c, n);
  const OperatingPoint op{c.disk.radius_m.at(0), c.disk.skew_rad.at(0), c.disk.rpm.at(0)};
  View2D P("P", n, n);

  // Steady solve, default linear solver (BiCGStab + multigrid).
  ReynoldsOptions om;
  om.multigrid.line_block = args.line_block;
  ReynoldsSolver s;
  s.setup(geo.g, c, op, om);
  Kokkos::deep_copy(P, 1.0);
  const SolveStats st = s.solve_steady(geo.cv, geo.xf, geo.yf, P);
  const double cells = static_cast<double>(n) * n;
  std::printf("steady %d^2 multigrid: %.4f s (linear %.4f s), %d Newton steps, %d cycles, "
              "%.3f ms/cycle, %.3g cells*cycles/s, %d SparseLU fallbacks, converged %d\n",
              n, st.seconds, st.linear_seconds, st.iterations, st.linear_cycles,
              1e3 * st.linear_seconds / st.linear_cycles,
              cells * st.linear_cycles / st.linear_seconds, st.direct_fallbacks, st.converged);
  // the answer, for comparisons across builds (perf/gpu-check.sh)
  const AirForces af = reduce_air_forces(geo.g, c.air.ambient_pressure_Pa, P, 0.5 * geo.g.length_m,
                                         0.5 * geo.g.width_m);
  std::printf("steady %d^2 air force %.12e N, pitch moment %.12e N m\n", n, af.force_N, af.pitch_moment_Nm);
  if (n <= args.eigen_max) {
    ReynoldsOptions od;
    od.linear_solver = LinearSolverKind::Direct;
    ReynoldsSolver sd;
    sd.setup(geo.g, c, op, od);
    View2D Pd("Pd", n, n);
    Kokkos::deep_copy(Pd, 1.0);
    const SolveStats sdt = sd.solve_steady(geo.cv, geo.xf, geo.yf, Pd);
    std::printf("steady %d^2 SparseLU : %.4f s (linear %.4f s), %d Newton steps\n", n,
                sdt.seconds, sdt.linear_seconds, sdt.iterations);
  } else {
    std::printf("steady %d^2 SparseLU : skipped (above --eigen-max %d)\n", n, args.eigen_max);
  }

  // The last Newton system, solved from zero to a 1e-8 reduction by each method.
  const Stencil5& A = s.last_system();
  View2D x("x", n, n);
  MultigridOptions mo = ReynoldsOptions::default_multigrid();
  mo.tolerance = 1e-8;
  mo.max_cycles = 200;
  mo.line_block = args.line_block;
  Multigrid mk;
  mk.setup(n, n, mo);
  Kokkos::deep_copy(x, 0.0);
  MultigridResult r = mk.solve(A, x);
  print_linear("BiCGStab+multigrid V(1,1)", n, r.seconds, r.cycles,
               r.final_residual / r.initial_residual);
  mo.krylov = false;
  Multigrid mv;
  mv.setup(n, n, mo);
  Kokkos::deep_copy(x, 0.0);
  try {
    r = mv.solve(A, x);
    print_linear("multigrid V(1,1) alone", n, r.seconds, r.cycles,
                 r.final_residual / r.initial_residual);
  } catch (const Error& e) {
    std::printf("  multigrid V(1,1) alone    %5d^2 failed: %s\n", n, e.what());
  }
  Kokkos::deep_copy(x, 0.0);
  r = mv.relax_only(A, x, args.relax_max_sweeps, 1e-8);
  print_linear("line relaxation alone", n, r.seconds, r.cycles,
               r.final_residual / r.initial_residual);
  if (n <= args.eigen_max) {
    DirectSolver lu;
    lu.setup(n, n);
    Kokkos::fence();
    Kokkos::Timer t;
    lu.solve(A, x);
    Kokkos::fence();
    std::printf("  %-26s %5d^2 %9.4f s (pattern set-up excluded)\n", "Eigen SparseLU", n,
                t.seconds());
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  perf::initialize_kokkos(argv[0], a.threads);
  int rc = 0;
  {
    const std::filesystem::path dir = std::filesystem::path(LIFTOFF_SHARED_DIR) /
                                      "reference/cml-samples/pico";
    if (!std::filesystem::exists(dir / "run.dat")) {
      std::printf("perf_reynolds: %s not found: skipped\n", (dir / "run.dat").string().c_str());
    } else {
      try {
        const Case c = read_cml((dir / "run.dat").string(), (dir / "rail.dat").string());
        std::printf("perf_reynolds: pico at 6.872 nm / 117.28 urad / -2.17 urad, %d threads\n",
                    Kokkos::DefaultExecutionSpace().concurrency());
        for (int n : a.sizes) run_size(c, a, n);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "perf_reynolds: %s\n", e.what());
        rc = 1;
      }
    }
  }
  Kokkos::finalize();
  return rc;
}
