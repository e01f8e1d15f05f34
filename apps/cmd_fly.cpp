// liftoff fly CASE [--json FILE] [-o DIR] [--nx N --ny N] [--no-fields] [-v]: the steady flying
// attitude with contact at each of the case's operating points (each rpm at each radius/skew,
// as CML Air runs them). CASE is a TOML case or a CML run.dat (rail.dat beside it). Prints a
// summary per point, writes the JSON summary (docs/json-summary.md; default DIR/summary.json),
// and per point the pressure/spacing/contact fields (DIR/fly_K.vtr) and a pressure map
// (DIR/pressure_K.png). Exit status 3 when some point did not converge.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "apps/commands.hpp"
#include "kernels/types.hpp"
#include "render/colormap.hpp"
#include "render/png.hpp"
#include "solver/adapt.hpp"
#include "solver/attitude.hpp"
#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/summary_json.hpp"
#include "solver/vtk.hpp"

namespace liftoff::app {

namespace {

struct FlyOptions {
  std::string input, output_dir, json;
  int nx = 0, ny = 0;
  std::string adapt;
  bool no_fields = false, verbose = false;
};

void write_fields(const AttitudeSolver& s, const std::string& dir, int k, double pa) {
  const Grid& g = s.grid();
  const int nx = g.nx(), ny = g.ny();
  auto P = Kokkos::create_mirror_view_and_copy(HostSpace(), s.pressure());
  auto hd = Kokkos::create_mirror_view_and_copy(HostSpace(), s.spacing_cv());
  auto pcd = Kokkos::create_mirror_view_and_copy(HostSpace(), s.contact_pressure());
  HostView2D pg("p_gauge", nx, ny), h("spacing", nx, ny), pc("contact", nx, ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      pg(i, j) = (P(i, j) - 1.0) * pa;
      h(i, j) = hd(i, j);
      pc(i, j) = pcd(i, j);
    }
  write_vtr(dir + "/fly_" + std::to_string(k) + ".vtr", g,
            {{"pressure_gauge_Pa", pg}, {"spacing_m", h}, {"contact_pressure_Pa", pc}});
  // Pressure map p/p_a - 1.
  double lo = 1e300, hi = -1e300;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) lo = std::min(lo, P(i, j) - 1.0), hi = std::max(hi, P(i, j) - 1.0);
  const double L = g.length_m, W = g.width_m;
  const int map_w = 640, map_h = std::max(60, static_cast<int>(std::lround(map_w * W / L)));
  render::ImageRGB8 img(40 + map_w + 30 + 18 + 90, map_h + 96);
  render::ColorMap map{lo, hi};
  render::draw_field(img, 40, 40, map_w, map_h, g.x.node_m, g.y.node_m,
                     [&](int i, int j) { return P(i, j) - 1.0; }, map);
  render::draw_colour_bar(img, 40 + map_w + 30, 40, 18, map_h, map, "p/pa-1");
  render::draw_text(img, 40, 12, "pressure p/pa - 1, x: leading edge left, trailing edge right",
                    render::RGB{0, 0, 0});
  render::write_png(dir + "/pressure_" + std::to_string(k) + ".png", img);
}

}  // namespace

Command add_fly(CLI::App& app) {
  auto opt = std::make_shared<FlyOptions>();
  CLI::App* sub = app.add_subcommand("fly", "steady flying attitude (with contact) at each operating point");
  sub->add_option("case", opt->input, "TOML case or CML run.dat")->required();
  sub->add_option("-o,--output", opt->output_dir, "output folder (default: the case's outputs.directory)");
  sub->add_option("--json", opt->json, "JSON summary file (default: DIR/summary.json)");
  sub->add_option("--nx", opt->nx, "grid nodes along x (uniform grid; default: the case's grid)");
  sub->add_option("--ny", opt->ny, "grid nodes along y");
  sub->add_option("--adapt", opt->adapt,
                  "pressure-adapted grid: none, first (first operating point) or every (default: the "
                  "case's numerics.grid.adapt, CML's iadpt)")
      ->check(CLI::IsMember({"none", "first", "every"}));
  sub->add_flag("--no-fields", opt->no_fields, "write no VTK/PNG fields");
  sub->add_flag("-v,--verbose", opt->verbose, "print the Newton log");
  Runner run = [opt]() -> int {
    Case c = load_case(opt->input);
    override_grid(c, opt->nx, opt->ny);
    if (!opt->adapt.empty()) c.numerics.grid.adapt = opt->adapt == "none" ? 0 : opt->adapt == "first" ? 1 : 2;
    const std::string dir = opt->output_dir.empty() ? c.outputs.directory : opt->output_dir;
    std::filesystem::create_directories(dir);
    const std::string json = opt->json.empty() ? dir + "/summary.json" : opt->json;
    std::vector<std::string> poi_names;
    for (const auto& p : c.slider.poi) poi_names.push_back(p.name);

    std::vector<EquilibriumResult> results;
    AttitudeSolver solver;
    AttitudeOptions ao;
    ao.compute_stiffness = c.numerics.compute_stiffness;
    if (opt->verbose) ao.log = [](const std::string& s) { std::cout << "  " << s << "\n"; };
    bool all = true;
    auto report = [&](size_t k, const EquilibriumResult& r, const AttitudeSolver& s) {
      const OperatingPoint& op = r.op;
      std::printf("operating point %zu: radius %.3f mm, skew %.3f deg, %.0f rpm (grid %d x %d%s)\n", k + 1,
                  op.radius_m * 1e3, op.skew_rad * 180.0 / M_PI, op.rpm, s.grid().nx(), s.grid().ny(),
                  r.grid_adaptations > 0 ? ", adapted to the pressure" : "");
      all = all && r.converged;
      std::printf("  %s after %d iterations, %d Reynolds solves, %.2f s\n",
                  r.converged ? "converged" : "NOT CONVERGED", r.iterations, r.reynolds_solves, r.wall_time_s);
      if (!r.converged) std::printf("  reason: %s\n", r.message.c_str());
      std::printf("  nominal fly height %.4f nm, pitch %.3f urad, roll %.3f urad\n", r.attitude.fly_height_m * 1e9,
                  r.attitude.pitch_rad * 1e6, r.attitude.roll_rad * 1e6);
      std::printf("  min spacing %.4f nm at (%.4f, %.4f) mm\n", r.min_spacing_m * 1e9, r.min_spacing_x_m * 1e3,
                  r.min_spacing_y_m * 1e3);
      for (size_t i = 0; i < r.poi_spacing_m.size(); ++i)
        std::printf("  spacing at %-24s %.4f nm\n", poi_names[i].c_str(), r.poi_spacing_m[i] * 1e9);
      std::printf("  air force %.6g N (+%.6g / %.6g), contact force %.6g N, contact area %.4g m^2\n",
                  r.loads.air.force_N, r.loads.air.positive_force_N, r.loads.air.negative_force_N,
                  r.loads.contact.force_N, r.loads.contact.real_area_m2);
      if (r.stiffness_computed) {
        const auto& kc = r.stiffness_cml;
        std::printf("  stiffness, CML convention (g, uN m, uN m per nm, urad, urad):\n");
        for (int i = 0; i < 3; ++i) std::printf("    %12.5g %12.5g %12.5g\n", kc[i][0], kc[i][1], kc[i][2]);
      }
      if (!opt->no_fields) write_fields(s, dir, static_cast<int>(k + 1), c.air.ambient_pressure_Pa);
    };
    results = fly_operating_points(c, solver, ao, report);
    write_json_file(equilibria_json(results, poi_names), json);
    std::printf("wrote %s\n", json.c_str());
    if (!all) {
      std::fprintf(stderr, "liftoff fly: some operating points did not converge (see the reasons above)\n");
      return 3;
    }
    return 0;
  };
  return {sub, run};
}

}  // namespace liftoff::app
