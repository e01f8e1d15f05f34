// perf_static: wall time to the converged pico attitude (CML Air's sample, standard air) on
// uniform grids, against CML Air's measured times for the same run (cml-air-pico.md: 15.6 s
// adaptive 193^2 with 39 finest-grid solves, 8.1 s uniform 193^2, one core), and the time of a
// quasi-static TOV run of the nutcracker-like slider.
//   perf_static            small sizes (ctest): pico 97^2, nutcracker TOV 65^2
//   perf_static --full     pico 193^2 and 385^2, nutcracker TOV 257^2
// Figures of merit: Reynolds solves, seconds per solve, node-solves per second.
#include <Kokkos_Core.hpp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "solver/attitude.hpp"
#include "solver/case_io.hpp"
#include "solver/takeoff_qs.hpp"

namespace {

using namespace liftoff;

void uniform(Case& c, int n) {
  c.numerics.grid.nx = n;
  c.numerics.grid.ny = n;
  c.numerics.grid.x_sections.clear();
  c.numerics.grid.y_sections.clear();
}

void pico(int n) {
  const std::string run = std::string(LIFTOFF_SHARED_DIR) + "/reference/cml-samples/pico/run.dat";
  if (!std::filesystem::exists(run)) {
    std::printf("pico %d^2: skipped (%s not found)\n", n, run.c_str());
    return;
  }
  Case c = load_case(run);
  uniform(c, n);
  const auto t0 = std::chrono::steady_clock::now();
  AttitudeSolver s;
  s.setup(c, operating_points(c).at(0));
  const double t_setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const EquilibriumResult r = s.solve(c.initial);
  Kokkos::fence();
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("pico %3d^2: %s, h_te %.4f nm, pitch %.3f urad; %.2f s total (set-up %.2f s), %d Reynolds "
              "solves (%.3f s each, %.3g node-solves/s), stiffness included\n",
              n, r.converged ? "converged" : "NOT converged", r.attitude.fly_height_m * 1e9,
              r.attitude.pitch_rad * 1e6, t, t_setup, r.reynolds_solves, r.wall_time_s / r.reynolds_solves,
              double(n) * n * r.reynolds_solves / r.wall_time_s);
  if (n == 193)
    std::printf("           CML Air, one core: 8.1 s uniform 193^2, 15.6 s adaptive 193^2 -> speed-up %.1fx / %.1fx\n",
                8.1 / t, 15.6 / t);
}

void nutcracker_tov(int n) {
  Case c = load_case(std::string(LIFTOFF_SOURCE_DIR) + "/examples/nutcracker.toml");
  uniform(c, n);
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
      pico(193);
      pico(385);
      nutcracker_tov(257);
    } else {
      pico(97);
      nutcracker_tov(65);
    }
  }
  Kokkos::finalize();
  return 0;
}
