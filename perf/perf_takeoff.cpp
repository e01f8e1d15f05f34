// perf_takeoff: cost of the take-off run (solver/takeoff.hpp) on the nutcracker-like slider.
//  1. Time per time step of the start-up (disk starting at t = 0, fixed step dt, the default
//     coupling tolerance) on each grid, with the Reynolds evaluations per step and the Newton
//     iterations per Reynolds solve; for scale, CML's public dynamic simulator takes 12.1 ms per
//     step on a 66 x 66 grid with 3.8 coupling iterations per step (issue #6), printed as a ratio.
//  2. (--full) The whole default hybrid take-off (what `liftoff takeoff` runs) on each grid.
// Usage: perf_takeoff [--full] [--threads N] [--grids 66,129] [--steps N] [--dt S]
// Under ctest (small): 33^2 and 49^2, 30 steps, no full run.
#include <Kokkos_Core.hpp>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "perf/perf_args.hpp"
#include "solver/case_io.hpp"
#include "solver/takeoff.hpp"

namespace {

liftoff::Case nutcracker(int n) {
  liftoff::Case c = liftoff::load_case(std::string(LIFTOFF_SOURCE_DIR) + "/examples/nutcracker.toml");
  liftoff::set_uniform_grid(c.numerics.grid, n, n);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  bool full = false;
  int threads = 0;
  long steps = 30;
  double dt = 1e-7;
  std::vector<int> grids;
  liftoff::perf::ArgReader args(argc, argv, "perf_takeoff");
  while (args.next()) {
    if (args.is("--full")) full = true;
    else if (args.is("--threads")) threads = args.int_value();
    else if (args.is("--grids")) grids = args.int_list();
    else if (args.is("--steps")) steps = args.int_value();
    else if (args.is("--dt")) dt = args.double_value();
    else args.unknown();
  }
  if (grids.empty()) grids = full ? std::vector<int>{66, 129, 257} : std::vector<int>{33, 49};
  if (full && steps == 30) steps = 300;
  liftoff::perf::initialize_kokkos(argv[0], threads);
  int rc = 0;
  {
    std::printf("perf_takeoff: %d OpenMP threads (Kokkos %s)\n", Kokkos::DefaultExecutionSpace().concurrency(),
                Kokkos::DefaultExecutionSpace::name());
    std::printf("1. start-up steps: fixed dt %.3g s, disk starting at t = 0, %ld steps\n", dt, steps);
    std::printf("%8s %12s %14s %16s %14s %14s %12s\n", "grid", "ms/step", "evals/step", "newton/solve",
                "cycles/newton", "ms/eval", "CML/this");
    for (int n : grids) {
      liftoff::Case c = nutcracker(n);
      c.dynamics.mode = liftoff::Dynamics::Mode::Dynamic;
      c.dynamics.start_time_s = 0.0;
      c.dynamics.adaptive = false;
      c.dynamics.dt_s = dt;
      c.dynamics.dt_min_s = std::min(c.dynamics.dt_min_s, dt);
      c.dynamics.dt_max_s = std::max(c.dynamics.dt_max_s, dt);
      liftoff::TakeoffRunOptions o;
      o.stop_after_steps = steps;
      const auto t0 = std::chrono::steady_clock::now();
      const liftoff::TakeoffRunResult r = liftoff::run_takeoff(c, o);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (r.steps != steps) {
        std::printf("%5dx%-3d FAILED after %ld steps: %s\n", n, n, r.steps, r.message.c_str());
        rc = 1;
        continue;
      }
      const double per_step = r.dynamic_wall_time_s / r.steps * 1e3;
      const double evals = r.mean_coupling_iterations;
      const double solves = static_cast<double>(r.reynolds_solves);
      std::printf("%5dx%-3d %12.3f %14.2f %16.2f %14.2f %14.3f %12s  (set-up and rest %.2f s)\n", n, n, per_step,
                  evals, r.reynolds_iterations / std::max(1.0, solves),
                  static_cast<double>(r.linear_cycles) / std::max(1L, r.reynolds_iterations),
                  r.dynamic_wall_time_s / solves * 1e3,
                  n == 66 ? std::to_string(12.1 / per_step).substr(0, 5).c_str() : "-",
                  wall - r.dynamic_wall_time_s);
    }
    if (full) {
      std::printf("2. the default hybrid take-off (liftoff takeoff examples/nutcracker.toml)\n");
      for (int n : grids) {
        if (n == 66) continue;
        liftoff::Case c = nutcracker(n);
        liftoff::TakeoffRunOptions o;
        const liftoff::TakeoffRunResult r = liftoff::run_takeoff(c, o);
        std::printf("%5dx%-3d %s: TOV %.4f m/s, %ld steps, dynamic phase %.2f s, total %.2f s\n", n, n,
                    r.found ? "take-off" : "NO TAKE-OFF", r.take_off_velocity_m_s, r.steps,
                    r.dynamic_wall_time_s, r.wall_time_s);
        if (!r.found) rc = 1;
      }
    }
  }
  Kokkos::finalize();
  return rc;
}
