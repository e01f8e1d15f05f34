// liftoff tov CASE [-o DIR] [--json FILE] [--criterion C] [--steps N] [--max-speed V] [--nx --ny]:
// the quasi-static take-off velocity (solver/takeoff_qs.hpp). Writes DIR/tov.csv (speed, rpm,
// fly heights, pitch, roll, contact and air force of every steady solve), the JSON summary
// (docs/json-summary.md; default DIR/tov.json) and DIR/tov.png (fly height and contact force
// against disk speed). Exit status 3 when no take-off was found.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "apps/commands.hpp"
#include "render/colormap.hpp"
#include "render/png.hpp"
#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/summary_json.hpp"
#include "solver/takeoff_qs.hpp"

namespace liftoff::app {

namespace {

struct TovOptions {
  std::string input, output_dir, json;
  double criterion = 0.01, max_speed = 0.0;
  int steps = 12, nx = 0, ny = 0;
};

double fh(const EquilibriumResult& e) {
  return e.poi_spacing_m.empty() ? e.min_spacing_m : e.poi_spacing_m[0];
}

void plot(const TakeoffResult& t, double preload, const std::string& path) {
  const int W = 720, H = 420, x0 = 70, y0 = 40, pw = 560, ph = 300;
  render::ImageRGB8 img(W, H);
  const render::RGB black{0, 0, 0}, blue{30, 80, 200}, red{200, 40, 40}, grey{200, 200, 200};
  double vmax = 0.0, hmax = 0.0;
  for (const auto& p : t.sweep) vmax = std::max(vmax, p.speed_m_s), hmax = std::max(hmax, fh(p.eq));
  if (vmax <= 0.0 || hmax <= 0.0) return;
  render::fill_rect(img, x0, y0, pw, ph, render::RGB{250, 250, 250});
  render::draw_line(img, x0, y0 + ph, x0 + pw, y0 + ph, black);
  render::draw_line(img, x0, y0, x0, y0 + ph, black);
  render::draw_line(img, x0 + pw, y0, x0 + pw, y0 + ph, black);
  auto px = [&](double v) { return x0 + static_cast<int>(std::lround(v / vmax * pw)); };
  auto py = [&](double f) { return y0 + ph - static_cast<int>(std::lround(f * ph)); };
  if (t.found) {
    const int xt = px(t.take_off_velocity_m_s);
    render::draw_line(img, xt, y0, xt, y0 + ph, grey);
  }
  for (size_t k = 1; k < t.sweep.size(); ++k) {
    const auto& a = t.sweep[k - 1];
    const auto& b = t.sweep[k];
    render::draw_line(img, px(a.speed_m_s), py(fh(a.eq) / hmax), px(b.speed_m_s), py(fh(b.eq) / hmax), blue);
    render::draw_line(img, px(a.speed_m_s), py(a.eq.loads.contact.force_N / preload), px(b.speed_m_s),
                      py(b.eq.loads.contact.force_N / preload), red);
  }
  char b[160];
  std::snprintf(b, sizeof b, "blue: fly height (0 - %.1f nm)   red: contact force / preload (0 - 1)", hmax * 1e9);
  render::draw_text(img, x0, 14, b, black);
  std::snprintf(b, sizeof b, "disk speed 0 - %.2f m/s", vmax);
  render::draw_text(img, x0, y0 + ph + 12, b, black);
  if (t.found) {
    std::snprintf(b, sizeof b, "tov %.3f m/s", t.take_off_velocity_m_s);
    render::draw_text(img, x0, y0 + ph + 30, b, black);
  }
  render::write_png(path, img);
}

}  // namespace

Command add_tov(CLI::App& app) {
  auto opt = std::make_shared<TovOptions>();
  CLI::App* sub = app.add_subcommand("tov", "quasi-static take-off velocity");
  sub->add_option("case", opt->input, "TOML case or CML run.dat")->required();
  sub->add_option("-o,--output", opt->output_dir, "output folder (default: the case's outputs.directory)");
  sub->add_option("--json", opt->json, "JSON summary file (default: DIR/tov.json)");
  sub->add_option("--criterion", opt->criterion, "take-off when contact force / preload falls to this (0.01)");
  sub->add_option("--steps", opt->steps, "speed steps of the sweep (12)");
  sub->add_option("--max-speed", opt->max_speed, "largest speed of the sweep, m/s (default: the case's rpm)");
  sub->add_option("--nx", opt->nx, "grid nodes along x (uniform grid)");
  sub->add_option("--ny", opt->ny, "grid nodes along y");
  Runner run = [opt]() -> int {
    Case c = load_case(opt->input);
    override_grid(c, opt->nx, opt->ny);
    note_grid_not_adapted(c, "tov");
    if (!(opt->criterion > 0.0 && opt->criterion < 1.0))
      throw InputError("(command line)", 0, "--criterion", "must lie in (0, 1), got " + std::to_string(opt->criterion));
    if (opt->steps < 2) throw InputError("(command line)", 0, "--steps", "must be at least 2");
    const std::string dir = opt->output_dir.empty() ? c.outputs.directory : opt->output_dir;
    std::filesystem::create_directories(dir);
    TakeoffOptions to;
    to.criterion = opt->criterion;
    to.steps = opt->steps;
    to.max_speed_m_s = opt->max_speed;
    to.attitude.compute_stiffness = false;
    const TakeoffResult t = quasi_static_takeoff(c, to);

    const std::string csv = dir + "/tov.csv";
    std::ofstream f(csv);
    if (!f) throw Error("cannot write '" + csv + "'");
    f << "speed_m_s,rpm,converged,nominal_fly_height_nm,poi0_spacing_nm,min_spacing_nm,pitch_urad,roll_urad,"
         "contact_force_N,air_force_N\n";
    char line[400];
    for (const auto& p : t.sweep) {
      std::snprintf(line, sizeof line, "%.6g,%.6g,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", p.speed_m_s, p.rpm,
                    p.eq.converged ? 1 : 0, p.eq.attitude.fly_height_m * 1e9, fh(p.eq) * 1e9,
                    p.eq.min_spacing_m * 1e9, p.eq.attitude.pitch_rad * 1e6, p.eq.attitude.roll_rad * 1e6,
                    p.eq.loads.contact.force_N, p.eq.loads.air.force_N);
      f << line;
    }
    f.close();
    std::vector<std::string> poi_names;
    for (const auto& p : c.slider.poi) poi_names.push_back(p.name);
    nlohmann::json j = equilibrium_json(t.at_take_off, poi_names);
    j["take_off_found"] = t.found;
    if (!t.found) j["message"] = t.message;
    j["take_off_velocity_m_s"] = t.found ? nlohmann::json(t.take_off_velocity_m_s) : nlohmann::json();
    j["take_off_rpm"] = t.found ? nlohmann::json(t.take_off_rpm) : nlohmann::json();
    j["take_off_fly_height_nm"] = t.found ? nlohmann::json(t.take_off_fly_height_m * 1e9) : nlohmann::json();
    j["criterion"] = opt->criterion;
    j["steady_solves"] = t.sweep.size();
    j["wall_time_s"] = t.wall_time_s;
    const std::string json = opt->json.empty() ? dir + "/tov.json" : opt->json;
    write_json_file(j, json);
    plot(t, c.suspension.preload_N, dir + "/tov.png");
    std::printf("%zu steady solves, %d Reynolds solves, %.2f s\n", t.sweep.size(), t.reynolds_solves, t.wall_time_s);
    if (!t.found) {
      std::printf("NO TAKE-OFF: %s\n", t.message.c_str());
      std::printf("wrote %s, %s\n", csv.c_str(), json.c_str());
      return 3;
    }
    std::printf("take-off velocity %.4f m/s (%.1f rpm at %.3f mm), take-off fly height %.4f nm\n",
                t.take_off_velocity_m_s, t.take_off_rpm, operating_points(c)[0].radius_m * 1e3,
                t.take_off_fly_height_m * 1e9);
    std::printf("wrote %s, %s, %s\n", csv.c_str(), json.c_str(), (dir + "/tov.png").c_str());
    return 0;
  };
  return {sub, run};
}

}  // namespace liftoff::app
