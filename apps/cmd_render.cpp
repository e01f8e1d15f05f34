// liftoff render RUN_DIR [--size 1280x720] [--fps 30] [--view pressure|attitude|both] [-o DIR]
// [--no-movie]: renders every snapshot listed in RUN_DIR/snapshots.json (docs/snapshot-format.md)
// to DIR/frame_NNNNN.png and, when ffmpeg is on the PATH, assembles DIR/VIEW.mp4 (H.264,
// yuv420p). Colour scales and exaggerations are fixed from the whole run. Without OSMesa the
// command says how to enable it and exits with 1.
// Developer option (hidden): --write-synthetic CASE writes a synthetic run into RUN_DIR first
// (render/synthetic_run.hpp; not physics: real runs come from `liftoff takeoff`).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "render/png.hpp"
#include "render/synthetic_run.hpp"
#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/snapshot.hpp"
#if LIFTOFF_HAVE_RENDER
#include "render/scene.hpp"
#endif

namespace liftoff::app {

namespace {

namespace fs = std::filesystem;

struct RenderOptions {
  std::string run_dir, output_dir, size = "1280x720", view = "both", synthetic_case;
  int fps = 30, synthetic_frames = 48;
  bool no_movie = false;
};

void parse_size(const std::string& s, int& w, int& h) {
  int n = 0;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%dx%d%n%c", &w, &h, &n, &tail) < 2 || n != static_cast<int>(s.size()) ||
      w < 16 || h < 16 || w > 8192 || h > 8192)
    throw InputError("", 0, "--size", "'" + s + "' is not WIDTHxHEIGHT with 16 .. 8192 pixels per side");
}

bool have_ffmpeg() { return std::system("command -v ffmpeg > /dev/null 2>&1") == 0; }

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

int run_render(const RenderOptions& opt) {
  if (!opt.synthetic_case.empty()) {
    const Case c = load_case(opt.synthetic_case);
    render::SyntheticRunOptions so;
    so.frames = opt.synthetic_frames;
    const SnapshotIndex idx = render::write_synthetic_run(c, opt.run_dir, so);
    std::cout << "liftoff render: wrote a synthetic run (" << idx.frames.size() << " frames, not physics) to "
              << opt.run_dir << "\n";
  }
#if !LIFTOFF_HAVE_RENDER
  std::cerr << "liftoff render: this liftoff was built without the OSMesa renderer. Install OSMesa\n"
               "(Debian: apt-get install libosmesa6-dev) and reconfigure with\n"
               "  cmake -DLIFTOFF_ENABLE_RENDER=ON ...\n";
  return 1;
#else
  int w = 0, h = 0;
  parse_size(opt.size, w, h);
  const render::View view = render::parse_view(opt.view);
  const SnapshotIndex idx = read_snapshot_index(opt.run_dir);
  const std::string index_path = (fs::path(opt.run_dir) / kSnapshotIndexName).string();
  if (idx.frames.empty()) throw InputError(index_path, 0, "frames", "the run has no frames to render");
  const Case c = load_case((fs::path(opt.run_dir) / idx.case_file).string());
  const Slider& s = c.slider;
  auto frame_path = [&](const SnapshotFrame& f) { return (fs::path(opt.run_dir) / f.file).string(); };
  auto with_file = [](const InputError& e, const std::string& file) {
    return e.file().empty() ? InputError(file, e.line(), e.field(), e.message()) : e;
  };
  // Pass 1: scales from the whole run (frames are read again in pass 2 rather than kept).
  render::RunScales scales;
  for (const SnapshotFrame& f : idx.frames) {
    const std::string p = frame_path(f);
    try {
      scales.include(f, read_snapshot_fields(p), s, p);
    } catch (const InputError& e) {
      throw with_file(e, p);
    }
  }
  const std::string out = opt.output_dir.empty() ? (fs::path(opt.run_dir) / "render").string() : opt.output_dir;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw Error("cannot create output folder '" + out + "': " + ec.message());
  render::FrameRenderer renderer(s, w, h);
  double ex_s, ex_r;
  render::FrameRenderer::exaggerations(s, scales, ex_s, ex_r);
  std::cout << "liftoff render: " << idx.frames.size() << " frames of " << idx.case_name << ", "
            << w << " x " << h << ", view " << render::view_name(view) << "\n"
            << "  p/p_a scale " << scales.pressure_lo << " .. " << scales.pressure_hi
            << ", contact pressure up to " << scales.contact_hi_Pa * 1e-6 << " MPa, vertical exaggeration: spacing x"
            << ex_s << ", relief x" << ex_r << "\n";
  double t_render = 0, t_png = 0;
  for (std::size_t k = 0; k < idx.frames.size(); ++k) {
    const std::string p = frame_path(idx.frames[k]);
    const SnapshotFields fields = read_snapshot_fields(p);
    const auto t0 = std::chrono::steady_clock::now();
    render::ImageRGB8 img;
    try {
      img = renderer.render(view, idx.frames[k], fields, scales);
    } catch (const InputError& e) {
      throw with_file(e, p);
    }
    const auto t1 = std::chrono::steady_clock::now();
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05zu.png", k);
    render::write_png((fs::path(out) / name).string(), img);
    t_render += std::chrono::duration<double>(t1 - t0).count();
    t_png += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  }
  std::printf("  rendered %zu frames in %.2f s (%.1f frames/s; PNG writing %.2f s more)\n", idx.frames.size(),
              t_render, idx.frames.size() / std::max(t_render, 1e-9), t_png);
  std::cout << "  wrote " << (fs::path(out) / "frame_00000.png").string() << " ...\n";
  if (opt.no_movie) return 0;
  if (!have_ffmpeg()) {
    std::cout << "  ffmpeg not found: no movie (the PNG frames are complete)\n";
    return 0;
  }
  const std::string mp4 = (fs::path(out) / (std::string(render::view_name(view)) + ".mp4")).string();
  // yuv420p needs even dimensions: pad by one pixel where the size is odd.
  const std::string cmd = "ffmpeg -y -loglevel error -framerate " + std::to_string(opt.fps) + " -i " +
                          quoted((fs::path(out) / "frame_%05d.png").string()) +
                          " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p -r " +
                          std::to_string(opt.fps) + " " + quoted(mp4);
  if (std::system(cmd.c_str()) != 0) throw Error("ffmpeg failed: " + cmd);
  std::cout << "  wrote " << mp4 << "\n";
  return 0;
#endif
}

}  // namespace

Command add_render(CLI::App& app) {
  auto opt = std::make_shared<RenderOptions>();
  CLI::App* sub = app.add_subcommand(
      "render", "Render a run's snapshots to PNG frames and an MP4 movie (OSMesa, offscreen)");
  sub->add_option("run_dir", opt->run_dir, "run directory with snapshots.json (from liftoff takeoff)")
      ->required();
  sub->add_option("--size", opt->size, "frame size WIDTHxHEIGHT (default 1280x720)");
  sub->add_option("--fps", opt->fps, "movie frames per second (default 30)")->check(CLI::Range(1, 240));
  sub->add_option("--view", opt->view, "pressure, attitude or both (default both)");
  sub->add_option("-o,--output", opt->output_dir, "output folder (default RUN_DIR/render)");
  sub->add_flag("--no-movie", opt->no_movie, "write the PNG frames only");
  // Developer options: a synthetic run to render before the take-off driver exists.
  sub->add_option("--write-synthetic", opt->synthetic_case,
                  "write a synthetic (not physical) run of CASE's slider into RUN_DIR first")
      ->group("");
  sub->add_option("--synthetic-frames", opt->synthetic_frames, "frames of the synthetic run")
      ->check(CLI::Range(1, 100000))
      ->group("");
  return Command{sub, [opt]() -> int { return run_render(*opt); }};
}

}  // namespace liftoff::app
