// perf_static: wall time to the converged pico attitude (CML Air's sample, standard air) on
// uniform grids and on the pressure-adapted grid the run.dat asks for (solver/adapt.hpp), against CML Air's measured times for the same run (cml-air-pico.md: 15.6 s
// adaptive 193^2 with 39 finest-grid solves, 8.1 s uniform 193^2, one core), and the time of a
// quasi-static TOV run of the nutcracker-like slider.
//   perf_static            small sizes (ctest): pico 97^2 uniform and adapted, nutcracker TOV 65^2
//   perf_static --full     pico 193^2 uniform and adapted, 385^2 uniform, nutcracker TOV 257^2
// Figures of merit: Reynolds solves, seconds per solve, node-solves per second.
#include <Kokkos_Core.hpp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "solver/adapt.hpp"
#include "solver/attitude.hpp"
#include "solver/case_io.hpp"
#include "solver/takeoff_qs.hpp"

namespace {

using namespace liftoff;

void pico(int n, bool adapted) {
  const std::string run = std::string(LIFTOFF_SHARED_DIR) + "/reference/cml-samples/pico/run.dat";
  if (!std::filesystem::exists(run)) {
    std::printf("pico %d^2: skipped (%s not found)\n", n, run.c_str());
    return;
  }
  Case c = load_case(run);
  set_uniform_grid(c.numerics.grid, n, n);
  c.numerics.grid.adapt = adapted ? 1 : 0;
  const auto t0 = std::chrono::steady_clock::now();
  AttitudeSolver s;
  const EquilibriumResult r = fly_operating_points(c, s, AttitudeOptions{}).at(0);
  Kokkos::fence();
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("pico %3d^2 %s: %s, h_te %.4f nm, pitch %.3f urad; %.2f s total (set-ups included), %d Reynolds "
              "solves (%.3f s each), stiffness included\n",
              n, adapted ? "adapted" : "uniform", r.converged ? "converged" : "NOT converged",
              r.attitude.fly_height_m * 1e9, r.attitude.pitch_rad * 1e6, t, r.reynolds_solves,
              t / r.reynolds_solves);
  if (n == 193)
    std::printf("           CML Air, one core: %s -> speed-up %.1fx\n",
                adapted ? "15.6 s adaptive 193^2 (39 finest-grid solves)" : "8.1 s uniform 193^2",
                (adapted ? 15.6 : 8.1) / t);
}

void nutcracker_tov(int n) {
  Case c = load_case(std::string(LIFTOFF_SOURCE_DIR) + "/examples/nutcracker.toml");
  set_uniform_grid(c.numerics.grid, n, n);
  TakeoffOptions o;
  o.attitude.compute_stiffness = false;
  const TakeoffResult t = quasi_static_takeoff(c, o);
  std::printf("nutcracker TOV %3d^2: %s, TOV %.4f m/s, take-off fly height %.3f nm; %.2f s, %zu steady solves, "
              "%d Reynolds solves\n",
              n, t.found ? "found" : ("NOT found: " + t.message).c_str(), t.take_off_velocity_m_s,
              t.take_off_fly_height_m * 1e9, t.wall_time_s, t.sweep.size(), t.reynolds_solves);
}

}  // namespace

int main(int argc, char** argv) {
  bool full = false;
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--full")) full = true;
  Kokkos::initialize(argc, argv);
  {
    std::printf("perf_static (%d threads)\n", Kokkos::DefaultExecutionSpace::concurrency());
    if (full) {
      pico(193, false);
      pico(193, true);
      pico(385, false);
      nutcracker_tov(257);
    } else {
      pico(97, false);
      pico(97, true);
      nutcracker_tov(65);
    }
  }
  Kokkos::finalize();
  return 0;
}
