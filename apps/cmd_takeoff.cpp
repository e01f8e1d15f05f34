// liftoff takeoff CASE [-o DIR] [--json FILE] [--mode hybrid|dynamic] [--resume] ...: the
// take-off run (solver/takeoff.hpp, docs/takeoff.md). Writes into DIR: takeoff_history.csv,
// takeoff.json (or --json FILE), takeoff_vs_time.png and takeoff_vs_speed.png (the paper's
// Figs 3-5), snapshots.json + frames/ for `liftoff render`, checkpoint.bin for --resume.
// Progress: a bar with ETA on a terminal, plain lines otherwise. Exit status 0 with a take-off,
// 3 without one, 4 when the run stopped with a diagnosis (outputs so far are kept).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "apps/commands.hpp"
#include "render/plot.hpp"
#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/summary_json.hpp"
#include "solver/takeoff.hpp"

namespace liftoff::app {

namespace {

struct TakeoffCliOptions {
  std::string input, output_dir, json, mode;
  int nx = 0, ny = 0, checkpoint_every = -1;
  double startup_ms = 0.0, dt = 0.0, acceleration = 0.0, criterion = 0.01;
  bool resume = false, fixed_dt = false, no_snapshots = false, quiet = false;
};

/// Progress: a bar with ETA when stderr is a terminal, a plain line every 5 s otherwise.
class Progress {
 public:
  Progress() : tty_(isatty(2) != 0), t0_(std::chrono::steady_clock::now()) {}
  void operator()(double frac, const std::string& status) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    if (tty_) {
      const int w = 24;
      const int fill = frac >= 0.0 ? static_cast<int>(std::lround(frac * w)) : 0;
      std::string bar(fill, '#');
      bar.resize(w, '.');
      char eta[48] = "";
      if (frac > 0.02 && frac < 1.0) std::snprintf(eta, sizeof eta, " ETA %.0f s", el * (1.0 - frac) / frac);
      std::fprintf(stderr, "\r[%s] %3.0f%%%s  %s   ", bar.c_str(), frac >= 0.0 ? 100.0 * frac : 0.0, eta,
                   status.c_str());
      std::fflush(stderr);
      dirty_ = true;
    } else if (el - last_ >= 5.0) {
      last_ = el;
      std::fprintf(stderr, "[takeoff %6.1f s] %s%s\n", el, status.c_str(),
                   frac >= 0.0 ? (" (" + std::to_string(static_cast<int>(100 * frac)) + "% of the start-up)").c_str() : "");
    }
  }
  void done() {
    if (tty_ && dirty_) std::fprintf(stderr, "\n");
  }

 private:
  bool tty_, dirty_ = false;
  std::chrono::steady_clock::time_point t0_;
  double last_ = -1e9;
};

void plots(const TakeoffRunResult& r, double preload, const std::string& dir) {
  using namespace liftoff::render;
  const RGB blue{30, 80, 200}, red{200, 40, 40}, green{20, 140, 60}, grey{120, 120, 120};
  Series te{"te fly height", {}, {}, blue}, rw{"read/write", {}, {}, green}, mn{"minimum", {}, {}, grey};
  Series pitch{"pitch", {}, {}, blue}, roll{"roll", {}, {}, red};
  Series fc{"contact / preload", {}, {}, red}, fa{"air / preload", {}, {}, blue};
  std::vector<double> t_ms, v;
  for (const HistoryRow& h : r.history) {
    t_ms.push_back(h.time_s * 1e3);
    v.push_back(h.disk_speed_m_s);
    te.y.push_back(h.te_fly_height_m * 1e9);
    rw.y.push_back(h.rw_fly_height_m * 1e9);
    mn.y.push_back(h.min_fly_height_m * 1e9);
    pitch.y.push_back(h.pitch_rad * 1e6);
    roll.y.push_back(h.roll_rad * 1e6);
    fc.y.push_back(h.contact_force_N / preload);
    fa.y.push_back(h.air_force_N / preload);
  }
  auto panels = [&](const std::vector<double>& x, const std::string& xl) {
    std::vector<PlotPanel> p(3);
    for (Series* s : {&te, &rw, &mn, &pitch, &roll, &fc, &fa}) s->x = x;
    p[0].title = "fly height";
    p[0].y_label = "nm";
    p[0].series = {te, rw, mn};
    p[1].title = "attitude";
    p[1].y_label = "urad";
    p[1].series = {pitch, roll};
    p[2].title = "loads";
    p[2].y_label = "force / preload";
    p[2].series = {fc, fa};
    for (PlotPanel& q : p) {
      q.x_label = xl;
      if (r.found) {
        const double xt = xl == "time (ms)" ? r.take_off_time_s * 1e3 : r.take_off_velocity_m_s;
        q.markers.push_back({xt, "take-off", grey});
      }
    }
    return p;
  };
  PlotOptions o;
  char cap[200];
  if (r.found)
    std::snprintf(cap, sizeof cap, "take-off %.3f m/s at %.2f ms, fly height %.2f nm (%s)",
                  r.take_off_velocity_m_s, r.take_off_time_s * 1e3, r.take_off_fly_height_m * 1e9,
                  r.mode.c_str());
  else
    std::snprintf(cap, sizeof cap, "no take-off (%s)", r.mode.c_str());
  o.caption = cap;
  write_plot_png(dir + "/takeoff_vs_time.png", panels(t_ms, "time (ms)"), o);
  write_plot_png(dir + "/takeoff_vs_speed.png", panels(v, "disk speed (m/s)"), o);
  // the start-up alone (the paper's Figs 3 and 4): up to the end of the dynamic phase
  size_t n = 0;
  for (const HistoryRow& h : r.history)
    if (h.phase == 0) ++n;
  if (n > 2) {
    Series te2 = te, p2 = pitch;
    te2.x.assign(t_ms.begin(), t_ms.begin() + n);
    te2.y.resize(n);
    p2.x = te2.x;
    p2.y.resize(n);
    std::vector<PlotPanel> p(2);
    p[0].title = "start-up: trailing-edge fly height";
    p[0].y_label = "nm";
    p[0].x_label = "time (ms)";
    p[0].series = {te2};
    p[1].title = "start-up: pitch";
    p[1].y_label = "urad";
    p[1].x_label = "time (ms)";
    p[1].series = {p2};
    write_plot_png(dir + "/takeoff_startup.png", p, o);
  }
}

}  // namespace

Command add_takeoff(CLI::App& app) {
  auto opt = std::make_shared<TakeoffCliOptions>();
  CLI::App* sub = app.add_subcommand("takeoff", "the take-off run: spin-up from rest to take-off (the main job)");
  sub->add_option("case", opt->input, "TOML case or CML run.dat")->required();
  sub->add_option("-o,--output", opt->output_dir, "run directory (default: the case's outputs.directory)");
  sub->add_option("--json", opt->json, "JSON summary file (default: DIR/takeoff.json)");
  sub->add_option("--mode", opt->mode, "hybrid (dynamic start-up, then quasi-static) or dynamic (default: the case's)")
      ->check(CLI::IsMember({"hybrid", "dynamic"}));
  sub->add_flag("--resume", opt->resume, "continue from DIR/checkpoint.bin (same case and settings)");
  sub->add_option("--nx", opt->nx, "grid nodes along x (uniform grid)");
  sub->add_option("--ny", opt->ny, "grid nodes along y");
  sub->add_option("--startup-ms", opt->startup_ms, "length of the dynamic start-up, ms (dynamics.startup_duration_s)");
  sub->add_option("--dt", opt->dt, "time step, s (the first step when adaptive)");
  sub->add_flag("--fixed-dt", opt->fixed_dt, "fixed time step (dynamics.adaptive = false)");
  sub->add_option("--acceleration", opt->acceleration, "ramp spin-up acceleration, rpm/s (disk.spinup)");
  sub->add_option("--checkpoint-every", opt->checkpoint_every, "steps between checkpoints (0: none)");
  sub->add_option("--criterion", opt->criterion, "take-off when contact force / preload falls below this (0.01)");
  sub->add_flag("--no-snapshots", opt->no_snapshots, "no field snapshots (no frames for liftoff render)");
  sub->add_flag("-q,--quiet", opt->quiet, "no progress output");
  Runner run = [opt]() -> int {
    Case c = load_case(opt->input);
    override_grid(c, opt->nx, opt->ny);
    note_grid_not_adapted(c, "takeoff");
    const std::string cl = "(command line)";
    if (!opt->mode.empty()) c.dynamics.mode = opt->mode == "dynamic" ? Dynamics::Mode::Dynamic : Dynamics::Mode::Hybrid;
    if (opt->startup_ms != 0.0) {
      if (!(opt->startup_ms > 0.0)) throw InputError(cl, 0, "--startup-ms", "must be > 0");
      c.dynamics.startup_duration_s = opt->startup_ms * 1e-3;
    }
    if (opt->dt != 0.0) {
      if (!(opt->dt > 0.0)) throw InputError(cl, 0, "--dt", "must be > 0");
      c.dynamics.dt_s = opt->dt;
      c.dynamics.dt_min_s = std::min(c.dynamics.dt_min_s, opt->dt);
      c.dynamics.dt_max_s = std::max(c.dynamics.dt_max_s, opt->dt);
    }
    if (opt->fixed_dt) c.dynamics.adaptive = false;
    if (opt->acceleration != 0.0) {
      if (!(opt->acceleration > 0.0)) throw InputError(cl, 0, "--acceleration", "must be > 0");
      c.disk.spinup.kind = SpinUp::Kind::Ramp;
      c.disk.spinup.acceleration_rpm_per_s = opt->acceleration;
      if (!(c.disk.spinup.final_rpm > 0.0)) c.disk.spinup.final_rpm = c.disk.rpm.front();
    }
    if (opt->checkpoint_every >= 0) c.dynamics.checkpoint_every = opt->checkpoint_every;
    if (!(opt->criterion > 0.0 && opt->criterion < 1.0))
      throw InputError(cl, 0, "--criterion", "must lie in (0, 1)");
    validate(c);
    const std::string dir = opt->output_dir.empty() ? c.outputs.directory : opt->output_dir;
    TakeoffRunOptions ro;
    ro.output_dir = dir;
    ro.resume = opt->resume;
    ro.write_snapshots = !opt->no_snapshots;
    ro.criterion = opt->criterion;
    auto progress = std::make_shared<Progress>();
    if (!opt->quiet) ro.progress = [progress](double f, const std::string& s) { (*progress)(f, s); };
    std::printf("take-off of %s: %s mode, %dx%d grid, spin-up to %.0f rpm at r = %.2f mm\n", c.name.c_str(),
                c.dynamics.mode == Dynamics::Mode::Hybrid ? "hybrid" : "dynamic", c.numerics.grid.nx,
                c.numerics.grid.ny, c.disk.spinup.final_rpm, c.disk.radius_m.front() * 1e3);
    std::fflush(stdout);
    const TakeoffRunResult r = run_takeoff(c, ro);
    progress->done();
    const std::string json = opt->json.empty() ? dir + "/takeoff.json" : opt->json;
    write_json_file(takeoff_json(r, c), json);
    plots(r, c.suspension.preload_N, dir);
    std::printf("at rest: TE fly height %.3f nm, read/write %.3f nm, pitch %.2f urad\n",
                r.at_rest.te_fly_height_m * 1e9, r.at_rest.rw_fly_height_m * 1e9, r.at_rest.pitch_rad * 1e6);
    std::printf("start-up: TE fly height max %.3f nm at %.4f ms; minimum before take-off %.3f nm at %.4f m/s\n",
                r.max_te_fly_height_startup_m * 1e9, r.max_te_fly_height_startup_time_s * 1e3,
                r.min_te_fly_height_m * 1e9, r.min_te_fly_height_speed_m_s);
    std::printf("%ld steps (%ld rejected), %.2f Reynolds evaluations per step, %ld Reynolds solves, "
                "dynamic phase to %.4f ms in %.2f s, total %.2f s\n",
                r.steps, r.rejected_steps, r.mean_coupling_iterations, r.reynolds_solves,
                r.dynamic_end_time_s * 1e3, r.dynamic_wall_time_s, r.wall_time_s);
    if (r.found)
      std::printf("take-off velocity %.4f m/s (%.1f rpm) at %.4f ms, take-off fly height %.3f nm\n",
                  r.take_off_velocity_m_s, r.take_off_rpm, r.take_off_time_s * 1e3, r.take_off_fly_height_m * 1e9);
    std::printf("wrote %s/takeoff_history.csv, %s, %s/takeoff_vs_time.png, %s/takeoff_vs_speed.png%s\n",
                dir.c_str(), json.c_str(), dir.c_str(), dir.c_str(),
                r.snapshots > 0 ? (", " + std::to_string(r.snapshots) + " snapshots").c_str() : "");
    if (!r.completed) {
      std::printf("STOPPED: %s\n", r.message.c_str());
      return 4;
    }
    if (!r.found) {
      std::printf("NO TAKE-OFF: %s\n", r.message.c_str());
      return 3;
    }
    return 0;
  };
  return {sub, run};
}

}  // namespace liftoff::app
