// Geometry rasterisation benchmark: build_clearance (scanline rows) for the CML pico sample,
// against brute-force per-sample evaluation measured in the same run on a subset of rows and
// extrapolated to the whole grid. Default 257 x 257 (ctest); --full: 1025 x 1025.
//   perf_geometry [--full] [--n N] [--subsamples S] [--rail PATH] [--no-baseline]
#include <Kokkos_Core.hpp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "kernels/types.hpp"
#include "solver/case_io.hpp"
#include "solver/geometry.hpp"
#include "solver/grid.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Brute force: every sample of CV rows j = 0, stride, 2 stride, ... evaluated point by point
// (CV samples, x-face samples and the y-face row), in parallel over the rows.
template <class PointEval>
double brute_force_rows(const liftoff::Grid& g, int s, int stride, PointEval eval, long& points,
                        double& checksum) {
  const int nx = g.nx(), ny = g.ny();
  std::vector<int> rows;
  for (int j = 0; j < ny; j += stride) rows.push_back(j);
  const int nr = static_cast<int>(rows.size());
  std::vector<double> sums(nr, 0.0);
  auto sample = [&](const liftoff::Grid1D& d, int i, int k) {
    return d.face_m[i] + (k + 0.5) * (d.face_m[i + 1] - d.face_m[i]) / s;
  };
  Kokkos::fence();
  const auto t0 = Clock::now();
  Kokkos::parallel_for(
      "liftoff::perf_geometry::brute_force",
      Kokkos::RangePolicy<liftoff::HostExecSpace, Kokkos::Schedule<Kokkos::Dynamic>>(0, nr),
      [&](int r) {
        const int j = rows[r];
        double acc = 0.0;
        for (int l = 0; l < s; ++l) {
          const double y = sample(g.y, j, l);
          for (int i = 0; i < nx; ++i)
            for (int k = 0; k < s; ++k) acc += eval(sample(g.x, i, k), y);
          for (int i = 0; i <= nx; ++i) acc += eval(g.x.face_m[i], y);
        }
        for (int i = 0; i < nx; ++i)
          for (int k = 0; k < s; ++k) acc += eval(sample(g.x, i, k), g.y.face_m[j]);
        sums[r] = acc;
      });
  Kokkos::fence();
  const double t = seconds_since(t0);
  points = static_cast<long>(nr) * (static_cast<long>(s) * (nx * s + nx + 1) + nx * s);
  checksum = 0.0;
  for (double v : sums) checksum += v;
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  int n = 257, s = 4;
  bool baseline = true;
  std::string rail = std::string(LIFTOFF_SHARED_DIR) + "/reference/cml-samples/pico/rail.dat";
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--full"))
      n = 1025;
    else if (!std::strcmp(argv[a], "--n") && a + 1 < argc)
      n = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--subsamples") && a + 1 < argc)
      s = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--rail") && a + 1 < argc)
      rail = argv[++a];
    else if (!std::strcmp(argv[a], "--no-baseline"))
      baseline = false;
  }
  if (!std::filesystem::exists(rail)) {
    std::printf("perf_geometry: %s not found: skipped\n", rail.c_str());
    return 0;
  }
  Kokkos::initialize(argc, argv);
  int rc = 0;
  {
    liftoff::Slider slider;
    liftoff::read_cml_rail(rail, slider);
    liftoff::GridSpec spec;
    spec.nx = n;
    spec.ny = n;
    const liftoff::Grid g = liftoff::make_grid(slider, spec);
    const long cells = static_cast<long>(n) * n;
    const long samples = cells * s * s + static_cast<long>(n + 1) * n * s * 2;

    // Scanline rasterisation: one warm-up, best of three.
    liftoff::Clearance c = liftoff::build_clearance(slider, g, s);
    // CPU time too: on a shared machine the wall time includes waiting for a core.
    double t_scan = 1e300, cpu_scan = 1e300;
    for (int rep = 0; rep < 3; ++rep) {
      Kokkos::fence();
      const auto t0 = Clock::now();
      const std::clock_t c0 = std::clock();
      c = liftoff::build_clearance(slider, g, s);
      Kokkos::fence();
      t_scan = std::min(t_scan, seconds_since(t0));
      cpu_scan = std::min(cpu_scan, static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
    }
    const int threads = liftoff::HostExecSpace().concurrency();

    // Baselines on a subset of rows, extrapolated to every sample.
    const liftoff::SliderShape shape(slider);
    const int stride_prepared = std::max(1, n / 32), stride_raw = std::max(1, n / 4);
    long pts_prepared = 0, pts_raw = 0;
    double sum_prepared = 0.0, sum_raw = 0.0;
    if (!baseline) {
      std::printf(
          "perf_geometry: pico %d x %d, %d x %d subsamples, %s: build_clearance %.4f s "
          "wall, %.4f s CPU (%.4f s per thread), %.3e cells/s\n",
          n, n, s, s, liftoff::execution_space_description().c_str(), t_scan, cpu_scan,
          cpu_scan / threads, cells / t_scan);
    } else {
      const double t_prepared = brute_force_rows(
          g, s, stride_prepared, [&](double x, double y) { return shape.recess(x, y); },
          pts_prepared, sum_prepared);
      // recess_at validates and prepares the slider at every call: far fewer rows.
      const int s_raw = 1;
      const double t_raw = brute_force_rows(
          g, s_raw, stride_raw,
          [&](double x, double y) { return liftoff::recess_at(slider, x, y); }, pts_raw, sum_raw);
      const double est_prepared = t_prepared / pts_prepared * samples;
      const double est_raw = t_raw / pts_raw * samples;

      std::printf(
          "perf_geometry: CML pico sample (%zu rails), %d x %d nodes, %d x %d subsamples, %s\n",
          slider.rails.size(), n, n, s, s, liftoff::execution_space_description().c_str());
      std::printf("  %-44s %10s %12s %12s %9s\n", "method", "time (s)", "cells/s", "samples/s",
                  "speed-up");
      auto row = [&](const char* name, double t, const char* note) {
        std::printf("  %-44s %10.4f %12.3e %12.3e %8.1fx %s\n", name, t, cells / t, samples / t,
                    t / t_scan, note);
      };
      char note0[96];
      std::snprintf(note0, sizeof note0, "(CPU %.4f s = %.4f s per thread)", cpu_scan,
                    cpu_scan / threads);
      row("build_clearance (scanline rows)", t_scan, note0);
      char note1[96], note2[96];
      std::snprintf(note1, sizeof note1, "(est. from %ld points)", pts_prepared);
      std::snprintf(note2, sizeof note2, "(est. from %ld points)", pts_raw);
      row("brute force: SliderShape::recess per sample", est_prepared, note1);
      row("brute force: recess_at per sample", est_raw, note2);
      std::printf("  (speed-up column: time / build_clearance time; %ld samples per build)\n",
                  samples);
      if (!(sum_prepared == sum_prepared) || !(sum_raw == sum_raw)) rc = 1;
    }
  }
  Kokkos::finalize();
  return rc;
}
