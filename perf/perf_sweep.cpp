// Sweep throughput (perf/RESULTS.md): points per minute of `liftoff sweep` on a coarse crown
// study of the nutcracker-like slider, at --jobs 1 (in-process, one OpenMP thread), --jobs 1 with
// two OpenMP threads (thread parallelism inside each point, the baseline to beat), and --jobs 2
// (two worker processes of one thread each). Runs the liftoff executable itself (the worker
// processes live in apps/cmd_sweep.cpp), each configuration in a fresh folder.
//   perf_sweep            4 points at 33 x 33 (ctest adds --skip-threads)
//   perf_sweep --full     8 points (crown 2..30 nm) at 65 x 65
//   perf_sweep --monte-carlo N [--grid 65]   the study's tolerance run (scripts/study.sh: crown
//                         normal(15, 2), camber uniform(5, 15), seed 7) with N samples: one sweep
//                         of many points, where the last point's tail weighs little
//   [--points N] [--grid N] [--repeat R] [--skip-threads (no 2-thread run)]
// Checks that the worker processes write the same TOV table as the in-process run (both one
// thread per point: identical text), and the 2-thread run agrees to 1e-6 relative (a reduction
// order may change the last bits), and reports the 2-job speed-up over the 1-job run.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "perf/perf_args.hpp"

namespace {

struct Config {
  const char* name;
  int jobs, threads;
};

/// The take_off_velocity_m_s column of sweep.csv, as text (exact comparison of what the runs
/// wrote).
std::vector<std::string> tov_column(const std::string& csv) {
  std::ifstream f(csv);
  std::string line;
  std::vector<std::string> out;
  auto split = [](const std::string& l) {
    std::vector<std::string> v;
    std::stringstream ss(l);
    std::string x;
    while (std::getline(ss, x, ',')) v.push_back(x);
    return v;
  };
  std::getline(f, line);
  const std::vector<std::string> head = split(line);
  size_t col = 1;
  for (size_t i = 0; i < head.size(); ++i)
    if (head[i] == "take_off_velocity_m_s") col = i;
  while (std::getline(f, line)) {
    const std::vector<std::string> v = split(line);
    out.push_back(col < v.size() ? v[col] : "");
  }
  return out;
}

/// The 1-minute load average (other processes compete for the cores: say how much).
double load_average() {
  std::ifstream f("/proc/loadavg");
  double l = -1.0;
  f >> l;
  return l;
}

}  // namespace

int main(int argc, char** argv) {
  liftoff::perf::ArgReader args(argc, argv, "perf_sweep");
  int points = 4, grid = 33, repeat = 1, samples = 0;
  bool full = false, skip_threads = false;
  while (args.next()) {
    if (args.is("--full"))
      points = 8, grid = 65, full = true;
    else if (args.is("--monte-carlo"))
      samples = args.int_value(), grid = 65;
    else if (args.is("--skip-threads"))
      skip_threads = true;
    else if (args.is("--points"))
      points = args.int_value();
    else if (args.is("--grid"))
      grid = args.int_value();
    else if (args.is("--repeat"))
      repeat = args.int_value();
    else
      args.unknown();
  }
  const std::string exe = LIFTOFF_CLI;
  const std::string case_file = std::string(LIFTOFF_SOURCE_DIR) + "/examples/nutcracker.toml";
  const auto tmp = std::filesystem::temp_directory_path() / ("liftoff_perf_sweep_" + std::to_string(::getpid()));
  // crown 0..30 nm in `points` values (--full: 2..30 nm: the crown-0 point's continuation fails
  // to converge at 65 x 65, a solver gap that would make the timings measure a failure)
  std::string what;
  if (samples > 0) {
    points = samples;
    what = "--monte-carlo " + std::to_string(samples) +
           " --vary 'crown_nm=normal(15,2)' --vary 'camber_nm=uniform(5,15)' --seed 7";
  } else {
    // crown 0..30 nm in `points` values (--full: 2..30 nm: the crown-0 point's continuation
    // failed to converge at 65 x 65, a solver gap that would make the timings measure a failure)
    char spec[64];
    if (full)
      std::snprintf(spec, sizeof spec, "crown_nm=2:30:%.17g", 28.0 / std::max(1, points - 1));
    else
      std::snprintf(spec, sizeof spec, "crown_nm=0:30:%.17g", 30.0 / std::max(1, points - 1));
    what = std::string("--set ") + spec;
  }
  std::printf("perf_sweep: %d points (%s) at %d x %d, nutcracker-like slider, quasi-static TOV\n", points,
              what.c_str(), grid, grid);
  const Config configs[] = {{"jobs 1, 1 thread", 1, 1}, {"jobs 1, 2 threads", 1, 2}, {"jobs 2, 1 thread each", 2, 2}};
  double best[3] = {1e300, 1e300, 1e300};
  std::printf("load average before: %.2f on %u cores\n", load_average(), std::thread::hardware_concurrency());
  std::vector<std::string> reference;
  bool same = true;
  for (int r = 0; r < repeat; ++r)
    for (int k = 0; k < 3; ++k) {
      const Config& c = configs[k];
      if (skip_threads && k == 1) continue;
      const std::string dir = (tmp / ("c" + std::to_string(k))).string();
      std::filesystem::remove_all(dir);
      const std::string cmd = "OMP_PROC_BIND=false OMP_WAIT_POLICY=passive OMP_NUM_THREADS=" +
                              std::to_string(c.threads) + " '" + exe + "' sweep '" + case_file + "' " + what +
                              " --nx " + std::to_string(grid) + " --ny " + std::to_string(grid) + " --jobs " +
                              std::to_string(c.jobs) + " --no-plots -o '" + dir + "' > '" + dir + ".log' 2>&1";
      std::filesystem::create_directories(tmp);
      const auto t0 = std::chrono::steady_clock::now();
      const int rc = std::system(cmd.c_str());
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (rc != 0) {
        std::fprintf(stderr, "perf_sweep: '%s' failed (status %d); see %s.log\n", cmd.c_str(), rc, dir.c_str());
        return 1;
      }
      best[k] = std::min(best[k], s);
      const auto tov = tov_column(dir + "/sweep.csv");
      if (reference.empty()) reference = tov;
      if (static_cast<int>(tov.size()) != points || tov.size() != reference.size()) {
        same = false;
        continue;
      }
      for (size_t i = 0; i < tov.size(); ++i) {
        const double a = std::atof(tov[i].c_str()), b = std::atof(reference[i].c_str());
        if (c.threads == c.jobs ? tov[i] != reference[i] : !(std::fabs(a - b) <= 1e-6 * std::fabs(b))) {
          std::printf("  %s: point %zu TOV %s differs from %s\n", c.name, i, tov[i].c_str(), reference[i].c_str());
          same = false;
        }
      }
    }
  std::printf("%-24s %10s %14s %10s\n", "configuration", "wall (s)", "points/minute", "vs jobs 1");
  for (int k = 0; k < 3; ++k)
    if (!(skip_threads && k == 1))
      std::printf("%-24s %10.2f %14.1f %9.2fx\n", configs[k].name, best[k], points * 60.0 / best[k], best[0] / best[k]);
  std::printf("2-job speed-up over 1 job (1 thread): %.2fx", best[0] / best[2]);
  if (!skip_threads) std::printf("; over 1 job with 2 threads: %.2fx", best[1] / best[2]);
  std::printf("\n");
  std::printf("tables agree across configurations: %s\n", same ? "yes" : "NO");
  std::printf("load average after: %.2f (this benchmark adds up to 2)\n", load_average());
  std::filesystem::remove_all(tmp);
  return same ? 0 : 1;
}
