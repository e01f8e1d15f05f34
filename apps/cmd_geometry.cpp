// liftoff geometry CASE [-o DIR] [--nx N --ny N] [--subsamples S]: rasterise the slider's
// air-bearing surface on the case's grid, print a summary (size, rails, recess levels and their
// areas, crown/camber/twist, taper, points of interest, grid) and write DIR/geometry.png (depth
// map with colour bar and rail outlines) and DIR/geometry.vtr (recess and spacing at the case's
// initial attitude, for ParaView).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "kernels/types.hpp"
#include "render/colormap.hpp"
#include "render/png.hpp"
#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/geometry.hpp"
#include "solver/grid.hpp"
#include "solver/vtk.hpp"

namespace liftoff::app {

namespace {

struct GeometryOptions {
  std::string input, output_dir;
  int nx = 0, ny = 0, subsamples = 0;
};

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

std::string grid_kind(const std::vector<GridSection>& sec) {
  if (sec.empty()) return "uniform";
  return "graded, " + std::to_string(sec.size()) + " section" + (sec.size() > 1 ? "s" : "");
}

void cell_range(const Grid1D& g, double& lo, double& hi) {
  lo = 1e300, hi = 0.0;
  for (int i = 0; i + 1 < g.size(); ++i) {
    const double d = g.node_m[i + 1] - g.node_m[i];
    lo = std::min(lo, d), hi = std::max(hi, d);
  }
}

// Depth map: recess of each node's control volume, shallow (ABS) bright, deep dark.
render::ImageRGB8 depth_map(const Slider& s, const Clearance& c, const std::string& title) {
  const int map_w = 720;
  const int map_h = std::max(60, static_cast<int>(std::lround(map_w * s.width_m / s.length_m)));
  const int margin = 40, bar_w = 18, bar_gap = 30, label_w = 90;
  render::ImageRGB8 img(margin + map_w + bar_gap + bar_w + label_w, map_h + 2 * margin + 16);
  const int nx = c.grid.nx(), ny = c.grid.ny();
  double lo = 1e300, hi = -1e300;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      lo = std::min(lo, c.h_recess_cv(i, j));
      hi = std::max(hi, c.h_recess_cv(i, j));
    }
  // Shallow bright, deep dark; logarithmic in the depth below the shallowest point, so that
  // levels of a few tens of nanometres stay apart beside a micrometre-deep base recess.
  render::ColorMap map{lo, hi};
  map.reversed = true;
  map.log_floor = 10e-9;
  const int x0 = margin, y0 = margin;
  render::draw_field(
      img, x0, y0, map_w, map_h, c.grid.x.node_m, c.grid.y.node_m,
      [&](int i, int j) { return c.h_recess_cv(i, j); }, map);
  // Rail outlines.
  const render::RGB white{255, 255, 255}, black{0, 0, 0};
  auto px = [&](double x) {
    return x0 + static_cast<int>(std::lround(x / s.length_m * (map_w - 1)));
  };
  auto py = [&](double y) {
    return y0 + map_h - 1 - static_cast<int>(std::lround(y / s.width_m * (map_h - 1)));
  };
  for (const Rail& r : s.rails)
    for (size_t k = 0; k < r.vertices_m.size(); ++k) {
      const Vec2 a = r.vertices_m[k], b = r.vertices_m[(k + 1) % r.vertices_m.size()];
      render::draw_line(img, px(a.x), py(a.y), px(b.x), py(b.y), white);
    }
  for (const PointOfInterest& p : s.poi) {
    render::draw_line(img, px(p.x_m) - 3, py(p.y_m), px(p.x_m) + 3, py(p.y_m), black);
    render::draw_line(img, px(p.x_m), py(p.y_m) - 3, px(p.x_m), py(p.y_m) + 3, black);
  }
  render::draw_text(img, x0, y0 - 20, title, black);
  render::draw_text(img, x0, y0 + map_h + 8, "leading edge", black);
  render::draw_text(img, x0 + map_w - render::text_width("trailing edge"), y0 + map_h + 8,
                    "trailing edge", black);
  // Colour bar in nm, shallow at the top, labelled at the extremes and the recess levels.
  std::vector<double> ticks{lo, hi};
  for (const RecessLevel& l : recess_levels(c)) ticks.push_back(l.depth_m);
  render::draw_colour_bar(img, x0 + map_w + bar_gap, y0, bar_w, map_h, map, "recess nm", 1e9,
                          ticks);
  return img;
}

int run_geometry(const GeometryOptions& opt) {
  Case c = load_case(opt.input);
  override_grid(c, opt.nx, opt.ny);
  const GridSpec& spec = c.numerics.grid;
  const int subsamples = opt.subsamples > 0 ? opt.subsamples : spec.geometry_subsamples;
  const Slider& s = c.slider;
  // Grid and geometry errors know no file of their own: name the case's.
  auto with_file = [&](const InputError& e) {
    return e.file().empty() ? InputError(c.source_file, e.line(), e.field(), e.message()) : e;
  };
  Grid grid;
  try {
    grid = make_grid(s, spec);
  } catch (const InputError& e) {
    throw with_file(e);
  }
  const auto t0 = std::chrono::steady_clock::now();
  Clearance cl;
  try {
    cl = build_clearance(s, grid, subsamples);
  } catch (const InputError& e) {
    throw with_file(e);
  }
  Kokkos::fence();
  const double t_raster =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int nx = grid.nx(), ny = grid.ny();
  View2D h_cv("liftoff::geometry::h_cv", nx, ny), h_xf("liftoff::geometry::h_xface", nx + 1, ny),
      h_yf("liftoff::geometry::h_yface", nx, ny + 1);
  compute_spacing(cl, c.initial, h_cv, h_xf, h_yf);
  auto spacing = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h_cv);

  // ---- summary
  std::ostream& os = std::cout;
  const double nmf = 1e9, umf = 1e6, mmf = 1e3;
  os << "liftoff geometry: " << (c.name.empty() ? std::string("case") : c.name) << " ("
     << c.source_file << ")\n";
  os << "  slider          : " << fmt("%.4g", s.length_m * mmf) << " x "
     << fmt("%.4g", s.width_m * mmf) << " x " << fmt("%.4g", s.thickness_m * mmf)
     << " mm (length x width x thickness)\n";
  int planes = 0;
  for (const Rail& r : s.rails) planes += r.type == RailType::Plane;
  os << "  rails           : " << s.rails.size() << " (" << s.rails.size() - planes << " step, "
     << planes << " plane), " << s.walls.size() << " wall profile(s)\n";
  os << "  base recess     : " << fmt("%.1f", s.base_recess_m * nmf) << " nm\n";
  os << "  recess levels   :   depth (nm)   area (mm^2)   share   polygons\n";
  const double total = s.length_m * s.width_m;
  for (const RecessLevel& l : recess_levels(cl)) {
    char line[160];
    std::snprintf(line, sizeof line, "                    %10.1f   %11.5f   %5.1f%%   %d%s%s\n",
                  l.depth_m * nmf, l.area_m2 * mmf * mmf, 100.0 * l.area_m2 / total, l.rails,
                  l.base ? " + base" : "", l.plane ? " (plane rail, mean depth)" : "");
    os << line;
  }
  os << "  crown/camber/twist: " << fmt("%.2f", s.crown_m * nmf) << " / "
     << fmt("%.2f", s.camber_m * nmf) << " / " << fmt("%.2f", s.twist_m * nmf) << " nm\n";
  if (s.taper_length_m > 0 && s.taper_angle_rad != 0)
    os << "  taper           : length " << fmt("%.1f", s.taper_length_m * umf) << " um, angle "
       << fmt("%.3g", s.taper_angle_rad * 1e3) << " mrad ("
       << fmt("%.1f", s.taper_angle_rad * s.taper_length_m * nmf)
       << " nm deep at the leading edge)\n";
  else
    os << "  taper           : none\n";
  const Attitude& a = c.initial;
  auto plane = [&](double x, double y) {
    return a.fly_height_m + a.pitch_rad * (s.length_m - x) - a.roll_rad * (y - 0.5 * s.width_m);
  };
  if (!s.poi.empty()) {
    os << "  points of interest (x, y mm; recess nm; spacing nm at the initial attitude):\n";
    const SliderShape shape(s);
    for (size_t k = 0; k < s.poi.size(); ++k) {
      const PointOfInterest& p = s.poi[k];
      const double r = shape.recess(p.x_m, p.y_m);
      char line[160];
      std::snprintf(line, sizeof line, "    %-12s %8.4f %8.4f %10.2f %10.2f\n",
                    p.name.empty() ? ("poi" + std::to_string(k + 1)).c_str() : p.name.c_str(),
                    p.x_m * mmf, p.y_m * mmf, r * nmf, (plane(p.x_m, p.y_m) + r) * nmf);
      os << line;
    }
  }
  double dxl, dxh, dyl, dyh;
  cell_range(grid.x, dxl, dxh);
  cell_range(grid.y, dyl, dyh);
  os << "  grid            : " << nx << " x " << ny << " nodes; x " << grid_kind(spec.x_sections)
     << ", cells " << fmt("%.3g", dxl * umf) << "-" << fmt("%.3g", dxh * umf) << " um; y "
     << grid_kind(spec.y_sections) << (spec.symmetric_y ? " (symmetric)" : "") << ", cells "
     << fmt("%.3g", dyl * umf) << "-" << fmt("%.3g", dyh * umf) << " um; " << subsamples << "x"
     << subsamples << " samples per control volume\n";
  int imin = 0, jmin = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (spacing(i, j) < spacing(imin, jmin)) imin = i, jmin = j;
  os << "  initial attitude: fly height " << fmt("%.2f", a.fly_height_m * nmf) << " nm, pitch "
     << fmt("%.2f", a.pitch_rad * 1e6) << " urad, roll " << fmt("%.2f", a.roll_rad * 1e6)
     << " urad; least CV-mean spacing " << fmt("%.2f", spacing(imin, jmin) * nmf) << " nm at ("
     << fmt("%.4f", grid.x.node_m[imin] * mmf) << ", " << fmt("%.4f", grid.y.node_m[jmin] * mmf)
     << ") mm\n";
  os << "  rasterised in " << fmt("%.3f", t_raster) << " s (" << execution_space_description()
     << ")\n";

  // ---- files
  const std::string dir = opt.output_dir.empty() ? c.outputs.directory : opt.output_dir;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create output folder '" + dir + "': " + ec.message());
  const std::string png = (std::filesystem::path(dir) / "geometry.png").string();
  const std::string vtr = (std::filesystem::path(dir) / "geometry.vtr").string();
  render::write_png(png, depth_map(s, cl,
                                   (c.name.empty() ? std::string("slider") : c.name) +
                                       ": recess (control-volume means)"));
  HostView2D spacing_h("spacing_m", nx, ny);
  Kokkos::deep_copy(spacing_h, spacing);
  write_vtr(vtr, grid, {{"recess_m", cl.h_recess_cv}, {"spacing_m", spacing_h}});
  os << "  wrote " << png << "\n  wrote " << vtr << "\n";
  return 0;
}

}  // namespace

Command add_geometry(CLI::App& app) {
  auto opt = std::make_shared<GeometryOptions>();
  CLI::App* sub = app.add_subcommand(
      "geometry", "Rasterise the slider geometry: summary, depth map PNG and VTK file");
  sub->add_option("case", opt->input, "case file (.toml, or a CML run.dat with rail.dat beside it)")
      ->required();
  sub->add_option("-o,--output", opt->output_dir,
                  "output folder (default: the case's output folder)");
  sub->add_option("--nx", opt->nx, "grid nodes along x (replaces the case's grid, uniform)")
      ->check(CLI::Range(3, 1 << 16));
  sub->add_option("--ny", opt->ny, "grid nodes along y (replaces the case's grid, uniform)")
      ->check(CLI::Range(3, 1 << 16));
  sub->add_option("--subsamples", opt->subsamples, "samples per direction per control volume")
      ->check(CLI::Range(1, 64));
  return Command{sub, [opt]() -> int { return run_geometry(*opt); }};
}

}  // namespace liftoff::app
