#include "render/synthetic_run.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/geometry.hpp"

namespace liftoff::render {

namespace {
double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3 - 2 * u);
}
double rpm_at(const SpinUp& sp, double t, double fallback) {
  switch (sp.kind) {
    case SpinUp::Kind::Ramp:
      return sp.acceleration_rpm_per_s > 0 ? std::min(sp.acceleration_rpm_per_s * t, sp.final_rpm) : fallback;
    case SpinUp::Kind::Exponential:
      return sp.time_constant_s > 0 ? sp.final_rpm * (1 - std::exp(-t / sp.time_constant_s)) : fallback;
    case SpinUp::Kind::Table: {
      const auto& T = sp.table_time_s;
      const auto& R = sp.table_rpm;
      if (T.empty() || T.size() != R.size()) return fallback;
      if (t <= T.front()) return R.front();
      for (std::size_t k = 1; k < T.size(); ++k)
        if (t <= T[k]) return R[k - 1] + (R[k] - R[k - 1]) * (t - T[k - 1]) / (T[k] - T[k - 1]);
      return R.back();
    }
  }
  return fallback;
}
}  // namespace

void synthetic_frame(const Case& c, int nx, int ny, double t, double duration, SnapshotFrame& fr,
                     SnapshotFields& f) {
  LIFTOFF_REQUIRE(nx >= 2 && ny >= 2 && duration > 0, "synthetic run needs a 2 x 2 grid and a duration");
  const Slider& s = c.slider;
  const double L = s.length_m, W = s.width_m;
  const double u = t / duration, e = smoothstep(u);
  fr = SnapshotFrame{};
  fr.time_s = t;
  const double final_rpm = c.disk.rpm.empty() ? 5400.0 : c.disk.rpm.front();
  const double radius = c.disk.radius_m.empty() ? 0.025 : c.disk.radius_m.front();
  fr.disk_rpm = rpm_at(c.disk.spinup, t, final_rpm * e);
  fr.disk_speed_m_per_s = fr.disk_rpm * 2 * M_PI / 60 * radius;
  fr.fly_height_te_m = 1e-9 + 14e-9 * e;
  fr.pitch_rad = 60e-6 + 90e-6 * e;
  fr.roll_rad = 2e-6 * std::sin(2 * M_PI * u);
  auto plane = [&](double x, double y) {
    return fr.fly_height_te_m + fr.pitch_rad * (L - x) - fr.roll_rad * (y - 0.5 * W);
  };
  f.resize(nx, ny);
  for (int i = 0; i < nx; ++i) f.x_m[i] = i == nx - 1 ? L : L * i / (nx - 1);
  for (int j = 0; j < ny; ++j) f.y_m[j] = j == ny - 1 ? W : W * j / (ny - 1);
  const SliderShape shape(s);
  SliderShape::RowScratch scratch;
  scratch.reserve(nx, shape.max_vertices());
  std::vector<double> rec(nx);
  // The bump: travels from 15 % to 85 % of the length, sways across the width, grows.
  const double xc = L * (0.15 + 0.7 * u), yc = W * (0.5 + 0.2 * std::sin(2 * M_PI * u));
  const double sig = 0.12 * L, amp = 0.5 + 2.5 * e;
  const double sigma_c = c.contact.sigma_m > 0 ? c.contact.sigma_m : 3e-9;
  const double pa = c.air.ambient_pressure_Pa;
  double fc = 0, fa = 0;
  for (int j = 0; j < ny; ++j) {
    shape.recess_row(f.y_m[j], f.x_m.data(), nx, rec.data(), nullptr, scratch);
    const double wy = (j == 0 || j == ny - 1 ? 0.5 : 1.0) * W / (ny - 1);
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = f.index(i, j);
      const double x = f.x_m[i], y = f.y_m[j];
      const double edge = std::sin(M_PI * x / L) * std::sin(M_PI * y / W);  // p = p_a on the edges
      const double on_rail = rec[i] < 0.5e-6 ? 1.0 : 0.25;
      const double bump = std::exp(-((x - xc) * (x - xc) + (y - yc) * (y - yc)) / (2 * sig * sig));
      const double dip = rec[i] > 1e-6 ? -0.45 * e : 0.0;  // sub-ambient cavity
      f.pressure_ratio[k] = 1.0 + edge * (amp * on_rail * bump + dip);
      f.spacing_m[k] = plane(x, y) + rec[i];
      const double d = (3 * sigma_c - f.spacing_m[k]) / sigma_c;
      f.contact_pressure_Pa[k] = d > 0 ? 2e6 * std::pow(d, 1.5) : 0.0;
      const double wx = (i == 0 || i == nx - 1 ? 0.5 : 1.0) * L / (nx - 1);
      fc += f.contact_pressure_Pa[k] * wx * wy;
      fa += (f.pressure_ratio[k] - 1.0) * pa * wx * wy;
    }
  }
  fr.contact_force_N = fc;
  fr.air_force_N = fa;
  if (!s.poi.empty()) fr.fly_height_rw_m = plane(s.poi[0].x_m, s.poi[0].y_m) + shape.recess(s.poi[0].x_m, s.poi[0].y_m);
}

SnapshotIndex write_synthetic_run(const Case& c, const std::string& run_dir, const SyntheticRunOptions& opt) {
  LIFTOFF_REQUIRE(opt.frames >= 1, "synthetic run needs at least one frame");
  std::error_code ec;
  std::filesystem::create_directories(run_dir, ec);
  if (ec) throw Error("cannot create run directory '" + run_dir + "': " + ec.message());
  {
    const std::string path = (std::filesystem::path(run_dir) / "case.toml").string();
    std::ofstream out(path, std::ios::trunc);
    out << "# Synthetic run (liftoff render --write-synthetic): NOT a take-off simulation.\n"
        << write_case_toml(c);
    if (!out) throw Error("cannot write '" + path + "'");
  }
  SnapshotIndex idx;
  idx.case_name = c.name + " (synthetic)";
  idx.case_file = "case.toml";
  idx.ambient_pressure_Pa = c.air.ambient_pressure_Pa;
  idx.length_m = c.slider.length_m, idx.width_m = c.slider.width_m;
  SnapshotWriter w(run_dir, idx, opt.precision);
  SnapshotFrame fr;
  SnapshotFields f;
  for (int k = 0; k < opt.frames; ++k) {
    const double t = opt.frames > 1 ? opt.duration_s * k / (opt.frames - 1) : 0.0;
    synthetic_frame(c, opt.nx, opt.ny, t, opt.duration_s, fr, f);
    w.append(fr, f);
  }
  return w.index();
}

}  // namespace liftoff::render
