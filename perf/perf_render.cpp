// perf_render: frames per second of the OSMesa renderer for each view (pressure, attitude,
// both) on frames of the synthetic run (nutcracker slider, 129 x 105 nodes). Small size under
// ctest (320 x 180, 6 frames), --full: 1280 x 720, 40 frames. Goal (issue #8): >= 10 frames/s at
// 1280 x 720 on 2 cores. Baseline in the same run: the CPU nearest-node map (render::draw_field)
// of the same field at the same size. PNG encoding is timed separately (not part of a frame).
// Thread count: llvmpipe's LP_NUM_THREADS (set to 2 when unset).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "render/colormap.hpp"
#include "render/png.hpp"
#include "render/synthetic_run.hpp"
#include "solver/case_io.hpp"
#if LIFTOFF_HAVE_RENDER
#include "render/osmesa_context.hpp"
#include "render/scene.hpp"
#endif

using namespace liftoff;

int main(int argc, char** argv) {
  bool full = false;
  std::string write_dir;  // --write DIR: also save the last frame of each view (for a look)
  for (int k = 1; k < argc; ++k) {
    full = full || std::string(argv[k]) == "--full";
    if (std::string(argv[k]) == "--write" && k + 1 < argc) write_dir = argv[++k];
  }
#if !LIFTOFF_HAVE_RENDER
  std::printf("perf_render: built without OSMesa (LIFTOFF_HAVE_RENDER=OFF): nothing to measure\n");
  return 0;
#else
  const int w = full ? 1280 : 320, h = full ? 720 : 180, frames = full ? 40 : 6;
  const Case c = load_case(std::string(LIFTOFF_SOURCE_DIR) + "/examples/nutcracker.toml");
  const int distinct = 8;
  std::vector<SnapshotFrame> fr(distinct);
  std::vector<SnapshotFields> f(distinct);
  render::RunScales sc;
  for (int k = 0; k < distinct; ++k) {
    render::synthetic_frame(c, 129, 105, 0.02 * k / (distinct - 1), 0.02, fr[k], f[k]);
    sc.include(fr[k], f[k], c.slider);
  }
  render::FrameRenderer r(c.slider, w, h);
  const char* lp = std::getenv("LP_NUM_THREADS");
  std::printf("perf_render: %d x %d, %d frames per view, grid 129 x 105, LP_NUM_THREADS=%s\n", w, h, frames,
              lp ? lp : "(unset)");
  using clk = std::chrono::steady_clock;
  double png_s = 0;
  int png_n = 0;
  for (render::View v : {render::View::Pressure, render::View::Attitude, render::View::Both}) {
    r.render(v, fr[0], f[0], sc);  // warm-up (llvmpipe compiles its shaders on first use)
    double best = 1e300, total = 0;
    render::ImageRGB8 img;
    for (int k = 0; k < frames; ++k) {
      const auto t0 = clk::now();
      img = r.render(v, fr[k % distinct], f[k % distinct], sc);
      const double dt = std::chrono::duration<double>(clk::now() - t0).count();
      best = std::min(best, dt), total += dt;
    }
    if (!write_dir.empty())
      render::write_png(write_dir + "/perf_render_" + render::view_name(v) + ".png", img);
    if (v == render::View::Both) {
      const std::string p = "perf_render_frame.png";
      const auto t0 = clk::now();
      for (int k = 0; k < 3; ++k) render::write_png(p, img);
      png_s = std::chrono::duration<double>(clk::now() - t0).count(), png_n = 3;
      std::remove(p.c_str());
    }
    std::printf("  %-9s %7.1f frames/s (mean %.2f ms, best %.2f ms)%s\n", render::view_name(v), frames / total,
                1e3 * total / frames, 1e3 * best, full && frames / total < 10 ? "  BELOW GOAL (10/s)" : "");
  }
  // Baseline: the CPU nearest-node pressure map, same field, same size.
  {
    render::ImageRGB8 img(w, h);
    const render::ColorMap map{sc.pressure_lo, sc.pressure_hi};
    const auto t0 = clk::now();
    for (int k = 0; k < frames; ++k) {
      const SnapshotFields& g = f[k % distinct];
      render::draw_field(img, 0, 0, w, h, g.x_m, g.y_m, [&](int i, int j) { return g.pressure_ratio[g.index(i, j)]; },
                         map);
    }
    const double total = std::chrono::duration<double>(clk::now() - t0).count();
    std::printf("  baseline  %7.1f frames/s (render::draw_field, CPU nearest node, map only)\n", frames / total);
  }
  std::printf("  png       %7.1f images/s (libpng write of a 'both' frame)\n", png_n / png_s);
  return 0;
#endif
}
