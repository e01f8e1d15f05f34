// Range and consistency checks of a case (liftoff::validate) and the grid-memory guard.
// Messages name the field as the user wrote it: the readers record where every field came from
// (detail::FieldOrigins); without origins the field is the dotted TOML path.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "solver/case_internal.hpp"
#include "solver/error.hpp"
#include "solver/grid.hpp"

namespace liftoff {

namespace detail {

namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

class Checker {
 public:
  Checker(const std::string& file, const FieldOrigins& o) : file_(file), o_(o) {}

  [[noreturn]] void fail(const std::string& path, const std::string& msg) const {
    FieldOrigin w = o_.find(path, file_);
    throw InputError(w.file, w.line, w.name, msg);
  }
  /// "got X" with the text as written when the reader kept it, else the SI value and unit.
  std::string got(const std::string& path, double v, const char* unit) const {
    FieldOrigin w = o_.find(path, file_);
    if (!w.text.empty()) return "got '" + w.text + "'";
    return "got " + num(v) + (unit[0] ? std::string(" ") + unit : std::string());
  }
  void finite(const std::string& p, double v, const char* unit) const {
    if (!std::isfinite(v)) fail(p, "must be a finite number, " + got(p, v, unit));
  }
  void positive(const std::string& p, double v, const char* unit) const {
    finite(p, v, unit);
    if (!(v > 0.0)) fail(p, "must be > 0, " + got(p, v, unit));
  }
  void non_negative(const std::string& p, double v, const char* unit) const {
    finite(p, v, unit);
    if (v < 0.0) fail(p, "must be >= 0, " + got(p, v, unit));
  }
  void range(const std::string& p, double v, double lo, double hi, const char* unit,
             const char* what = nullptr) const {
    finite(p, v, unit);
    if (v < lo || v > hi)
      fail(p, std::string("must lie in [") + num(lo) + ", " + num(hi) + "]" +
                  (unit[0] ? std::string(" ") + unit : "") + (what ? std::string(" ") + what : "") +
                  ", " + got(p, v, unit));
  }
  void irange(const std::string& p, long long v, long long lo, long long hi) const {
    if (v < lo || v > hi)
      fail(p, "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                  std::to_string(v));
  }

 private:
  const std::string& file_;
  const FieldOrigins& o_;
};

double cross(Vec2 o, Vec2 a, Vec2 b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}
int sgn(double v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }
bool on_segment(Vec2 p, Vec2 a, Vec2 b) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}
/// Closed segments ab and cd share at least one point.
bool segments_meet(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  int d1 = sgn(cross(c, d, a)), d2 = sgn(cross(c, d, b));
  int d3 = sgn(cross(a, b, c)), d4 = sgn(cross(a, b, d));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  if (d1 == 0 && on_segment(a, c, d)) return true;
  if (d2 == 0 && on_segment(b, c, d)) return true;
  if (d3 == 0 && on_segment(c, a, b)) return true;
  if (d4 == 0 && on_segment(d, a, b)) return true;
  return false;
}

void check_polygon(const Checker& ck, const std::string& p, const std::vector<Vec2>& v) {
  const int n = static_cast<int>(v.size());
  if (n < 3) ck.fail(p, "a rail polygon needs at least 3 vertices, got " + std::to_string(n));
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(v[k].x) || !std::isfinite(v[k].y))
      ck.fail(p + "[" + std::to_string(k + 1) + "]", "vertex is not a finite number");
  // Edges k (v[k] -> v[k+1]); a zero-length edge (repeated vertex) is skipped. Adjacent edges
  // share their common vertex and must meet nowhere else.
  auto is_point = [&](int k) { return v[k].x == v[(k + 1) % n].x && v[k].y == v[(k + 1) % n].y; };
  for (int a = 0; a < n; ++a) {
    if (is_point(a)) continue;
    for (int b = a + 1; b < n; ++b) {
      if (is_point(b)) continue;
      Vec2 A = v[a], B = v[(a + 1) % n], C = v[b], D = v[(b + 1) % n];
      bool adjacent = (b == a + 1) || (a == 0 && b == n - 1);
      if (adjacent) {
        // They share one vertex; overlap beyond it means the polygon folds back on itself.
        Vec2 shared = (b == a + 1) ? B : A;
        Vec2 other_a = (b == a + 1) ? A : B, other_b = (b == a + 1) ? D : C;
        if (sgn(cross(shared, other_a, other_b)) == 0 &&
            (other_a.x - shared.x) * (other_b.x - shared.x) +
                    (other_a.y - shared.y) * (other_b.y - shared.y) >
                0)
          ck.fail(p, "polygon folds back on itself at vertex " +
                         std::to_string((b == a + 1 ? a + 1 : 0) + 1));
        continue;
      }
      if (segments_meet(A, B, C, D))
        ck.fail(p, "polygon is self-intersecting: edge " + std::to_string(a + 1) + "-" +
                       std::to_string((a + 1) % n + 1) + " meets edge " + std::to_string(b + 1) +
                       "-" + std::to_string((b + 1) % n + 1) + " (vertices (" + num(A.x * 1e3) +
                       ", " + num(A.y * 1e3) + ") mm ... (" + num(C.x * 1e3) + ", " +
                       num(C.y * 1e3) + ") mm)");
    }
  }
  double area2 = 0.0;
  for (int k = 0; k < n; ++k) area2 += cross(Vec2{0, 0}, v[k], v[(k + 1) % n]);
  if (area2 == 0.0) ck.fail(p, "polygon has zero area");
}

std::string idx(const std::string& base, size_t k) {
  return base + "[" + std::to_string(k + 1) + "]";
}

}  // namespace

void validate_slider(const Slider& s, const std::string& file, const FieldOrigins& o) {
  Checker ck(file, o);
  ck.positive("slider.length_mm", s.length_m, "m");
  ck.positive("slider.width_mm", s.width_m, "m");
  ck.positive("slider.thickness_mm", s.thickness_m, "m");
  ck.non_negative("slider.mass_mg", s.mass_kg, "kg");
  ck.non_negative("slider.pitch_inertia_kg_m2", s.pitch_inertia_kg_m2, "kg m^2");
  ck.non_negative("slider.roll_inertia_kg_m2", s.roll_inertia_kg_m2, "kg m^2");
  ck.finite("slider.cg_x_mm", s.cg_x_m, "m");
  ck.finite("slider.cg_y_mm", s.cg_y_m, "m");
  if (s.cg_x_m > s.length_m)
    ck.fail("slider.cg_x_mm", "lies beyond the slider, " + ck.got("slider.cg_x_mm", s.cg_x_m, "m"));
  if (s.cg_y_m > s.width_m)
    ck.fail("slider.cg_y_mm", "lies beyond the slider, " + ck.got("slider.cg_y_mm", s.cg_y_m, "m"));
  ck.non_negative("slider.base_recess_um", s.base_recess_m, "m");
  ck.range("slider.taper_length_um", s.taper_length_m, 0.0, s.length_m, "m",
           "(0 .. slider length)");
  ck.range("slider.taper_angle_rad", s.taper_angle_rad, 0.0, 0.1, "rad");
  ck.range("slider.crown_nm", s.crown_m, -10e-6, 10e-6, "m");
  ck.range("slider.camber_nm", s.camber_m, -10e-6, 10e-6, "m");
  ck.range("slider.twist_nm", s.twist_m, -10e-6, 10e-6, "m");
  if (s.rails.empty()) ck.fail("slider.rail", "at least one rail is required");
  const int nwalls = static_cast<int>(s.walls.size());
  for (size_t r = 0; r < s.rails.size(); ++r) {
    const Rail& rail = s.rails[r];
    const std::string rp = idx("slider.rail", r);
    check_polygon(ck, rp + ".vertices_mm", rail.vertices_m);
    if (!rail.edge_wall.empty()) {
      if (rail.edge_wall.size() != rail.vertices_m.size())
        ck.fail(rp + ".edge_walls", "needs one entry per vertex (" +
                                        std::to_string(rail.vertices_m.size()) + "), got " +
                                        std::to_string(rail.edge_wall.size()));
      for (size_t k = 0; k < rail.edge_wall.size(); ++k)
        ck.irange(idx(rp + ".edge_walls", k), rail.edge_wall[k], 0, nwalls);
    }
    if (rail.type == RailType::Step) {
      ck.non_negative(rp + ".depth_um", rail.depth_m, "m");
    } else {
      for (int k = 0; k < 3; ++k)
        ck.non_negative(idx(rp + ".depths_um", k), rail.plane_depth_m[k], "m");
      const auto& v = rail.vertices_m;
      if (cross(v[0], v[1], v[2]) == 0.0)
        ck.fail(rp + ".vertices_mm", "a plane rail's first three vertices must not be colinear");
    }
  }
  for (size_t w = 0; w < s.walls.size(); ++w) {
    const WallProfile& wall = s.walls[w];
    const std::string wp = idx("slider.wall", w);
    if (wall.distance_m.size() < 2)
      ck.fail(wp + ".distance_um", "a wall profile needs at least 2 points, got " +
                                       std::to_string(wall.distance_m.size()));
    if (wall.depth_m.size() != wall.distance_m.size())
      ck.fail(wp + ".depth_um", "needs as many values as distance_um (" +
                                    std::to_string(wall.distance_m.size()) + "), got " +
                                    std::to_string(wall.depth_m.size()));
    for (size_t k = 0; k < wall.distance_m.size(); ++k) {
      ck.finite(idx(wp + ".distance_um", k), wall.distance_m[k], "m");
      if (k > 0 && !(wall.distance_m[k] > wall.distance_m[k - 1]))
        ck.fail(idx(wp + ".distance_um", k), "distances must increase, got " +
                                                 num(wall.distance_m[k - 1]) + " m then " +
                                                 num(wall.distance_m[k]) + " m");
      ck.non_negative(idx(wp + ".depth_um", k), wall.depth_m[k], "m");
    }
  }
  for (size_t k = 0; k < s.poi.size(); ++k) {
    const std::string pp = idx("slider.poi", k);
    ck.finite(pp + ".x_mm", s.poi[k].x_m, "m");
    ck.finite(pp + ".y_mm", s.poi[k].y_m, "m");
  }
}

void check_grid_memory_at(const std::string& file, int line, const std::string& field, int nx,
                          int ny) {
  const double fields = 60.0;
  const double need = fields * 8.0 * static_cast<double>(nx) * static_cast<double>(ny);
  double avail = -1.0;
  std::ifstream in("/proc/meminfo");
  std::string key;
  while (in >> key) {
    if (key == "MemAvailable:") {
      double kb = 0;
      in >> kb;
      avail = kb * 1024.0;
      break;
    }
    std::string rest;
    std::getline(in, rest);
  }
  if (avail < 0) return;  // no /proc/meminfo: cannot tell
  if (need > avail) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "numerics.nx x numerics.ny = %d x %d nodes need about %.3g GiB (~60 fields of "
                  "doubles), more than the %.3g GiB available (MemAvailable)",
                  nx, ny, need / 1073741824.0, avail / 1073741824.0);
    throw InputError(file, line, field, buf);
  }
}

void validate_case(const Case& c, const FieldOrigins& o) {
  const std::string& file = c.source_file;
  Checker ck(file, o);
  validate_slider(c.slider, file, o);
  const Slider& s = c.slider;
  // disk
  const Disk& d = c.disk;
  if (d.radius_m.empty()) ck.fail("disk.radius_mm", "at least one radius is required");
  if (d.rpm.empty()) ck.fail("disk.rpm", "at least one rpm is required");
  if (d.skew_rad.size() != d.radius_m.size())
    ck.fail("disk.skew_deg", "needs one skew per radius (" + std::to_string(d.radius_m.size()) +
                                 "), got " + std::to_string(d.skew_rad.size()));
  for (size_t k = 0; k < d.radius_m.size(); ++k) {
    ck.positive(d.radius_m.size() > 1 ? idx("disk.radius_mm", k) : "disk.radius_mm", d.radius_m[k],
                "m");
    ck.range(d.skew_rad.size() > 1 ? idx("disk.skew_deg", k) : "disk.skew_deg", d.skew_rad[k], -1.5,
             1.5, "rad", "(|skew| < 86 deg)");
  }
  for (size_t k = 0; k < d.rpm.size(); ++k)
    ck.range(d.rpm.size() > 1 ? idx("disk.rpm", k) : "disk.rpm", d.rpm[k], 1e-6, 1e6, "rpm");
  const SpinUp& su = d.spinup;
  ck.non_negative("disk.spinup.acceleration_rpm_per_s", su.acceleration_rpm_per_s, "rpm/s");
  ck.non_negative("disk.spinup.final_rpm", su.final_rpm, "rpm");
  ck.non_negative("disk.spinup.time_constant_s", su.time_constant_s, "s");
  if (su.kind == SpinUp::Kind::Exponential)
    ck.positive("disk.spinup.time_constant_s", su.time_constant_s, "s");
  if (su.table_time_s.size() != su.table_rpm.size())
    ck.fail("disk.spinup.rpm", "needs one rpm per time (" + std::to_string(su.table_time_s.size()) +
                                   "), got " + std::to_string(su.table_rpm.size()));
  if (su.kind == SpinUp::Kind::Table && su.table_time_s.size() < 2)
    ck.fail("disk.spinup.time_s", "a table spin-up needs at least 2 points");
  for (size_t k = 0; k < su.table_time_s.size(); ++k) {
    ck.non_negative(idx("disk.spinup.time_s", k), su.table_time_s[k], "s");
    if (k > 0 && !(su.table_time_s[k] > su.table_time_s[k - 1]))
      ck.fail(idx("disk.spinup.time_s", k), "times must increase");
    ck.non_negative(idx("disk.spinup.rpm", k), su.table_rpm[k], "rpm");
  }
  // dynamics (the take-off run)
  const Dynamics& dy = c.dynamics;
  ck.range("dynamics.newmark_beta", dy.newmark_beta, 0.0, 0.5, "", "(Newmark beta)");
  ck.range("dynamics.newmark_gamma", dy.newmark_gamma, 0.5, 1.0, "", "(gamma >= 1/2: no growth)");
  if (dy.newmark_beta < 0.5 * dy.newmark_gamma - 1e-15)
    ck.fail("dynamics.newmark_beta",
            "must be at least gamma / 2 for an unconditionally stable scheme (the contact and "
            "air-bearing stiffness are far too high for a conditionally stable one)");
  ck.non_negative("dynamics.start_time_s", dy.start_time_s, "s");
  ck.positive("dynamics.startup_duration_s", dy.startup_duration_s, "s");
  ck.non_negative("dynamics.decay_pitch_rate_rad_per_s", dy.decay_pitch_rate_rad_per_s, "rad/s");
  ck.positive("dynamics.decay_window_s", dy.decay_window_s, "s");
  ck.non_negative("dynamics.after_takeoff_s", dy.after_takeoff_s, "s");
  ck.non_negative("dynamics.end_time_s", dy.end_time_s, "s");
  ck.range("dynamics.dt_s", dy.dt_s, 1e-13, 1e-2, "s");
  ck.range("dynamics.dt_min_s", dy.dt_min_s, 1e-14, 1e-2, "s");
  ck.range("dynamics.dt_max_s", dy.dt_max_s, 1e-13, 1e-2, "s");
  if (!(dy.dt_min_s <= dy.dt_s) || !(dy.dt_s <= dy.dt_max_s))
    ck.fail("dynamics.dt_s", "needs dt_min_s <= dt_s <= dt_max_s");
  ck.positive("dynamics.error_tolerance_nm", dy.error_tolerance_m, "m");
  ck.range("dynamics.coupling_tolerance", dy.coupling_tolerance, 1e-12, 0.1, "");
  ck.range("dynamics.reynolds_tolerance", dy.reynolds_tolerance, 1e-14, 1e-3, "");
  ck.positive("dynamics.qs_speed_step_m_s", dy.qs_speed_step_m_s, "m/s");
  ck.non_negative("dynamics.snapshot_interval_s", dy.snapshot_interval_s, "s");
  // air
  const Air& a = c.air;
  ck.range("air.temperature_C", a.temperature_C, -100.0, 500.0, "C");
  if (a.altitude_m.empty()) ck.fail("air.altitude_m", "at least one altitude is required");
  for (size_t k = 0; k < a.altitude_m.size(); ++k)
    ck.range(a.altitude_m.size() > 1 ? idx("air.altitude_m", k) : "air.altitude_m", a.altitude_m[k],
             -4999.0, 11000.0, "m", "(standard-atmosphere troposphere)");
  ck.positive("air.ambient_pressure_Pa", a.ambient_pressure_Pa, "Pa");
  ck.positive("air.viscosity_Pa_s", a.viscosity_Pa_s, "Pa s");
  ck.positive("air.mean_free_path_nm", a.mean_free_path_m, "m");
  ck.range("air.accommodation", a.accommodation, 1e-3, 1.0, "");
  ck.finite("air.beta", a.user_beta, "");
  ck.finite("air.gamma", a.user_gamma, "");
  if (a.slip == SlipModel::UserPolynomial) {
    ck.non_negative("air.beta", a.user_beta, "");
    ck.non_negative("air.gamma", a.user_gamma, "");
  }
  // suspension
  const Suspension& su2 = c.suspension;
  ck.positive("suspension.preload_gf", su2.preload_N, "N");
  ck.finite("suspension.load_x_mm", su2.load_x_m, "m");
  ck.finite("suspension.load_y_mm", su2.load_y_m, "m");
  if (su2.load_x_m > s.length_m)
    ck.fail("suspension.load_x_mm", "load point lies beyond the slider, " +
                                        ck.got("suspension.load_x_mm", su2.load_x_m, "m"));
  if (su2.load_y_m > s.width_m)
    ck.fail("suspension.load_y_mm", "load point lies beyond the slider, " +
                                        ck.got("suspension.load_y_mm", su2.load_y_m, "m"));
  ck.finite("suspension.pitch_torque_uNm", su2.pitch_torque_Nm, "N m");
  ck.finite("suspension.roll_torque_uNm", su2.roll_torque_Nm, "N m");
  ck.range("suspension.static_pitch_urad", su2.static_pitch_rad, -0.1, 0.1, "rad");
  ck.range("suspension.static_roll_urad", su2.static_roll_rad, -0.1, 0.1, "rad");
  ck.non_negative("suspension.vertical_stiffness_N_per_m", su2.vertical_stiffness_N_per_m, "N/m");
  ck.non_negative("suspension.pitch_stiffness_Nm_per_rad", su2.pitch_stiffness_Nm_per_rad,
                  "N m/rad");
  ck.non_negative("suspension.roll_stiffness_Nm_per_rad", su2.roll_stiffness_Nm_per_rad, "N m/rad");
  ck.non_negative("suspension.vertical_damping_N_s_per_m", su2.vertical_damping_N_s_per_m, "N s/m");
  ck.non_negative("suspension.pitch_damping_Nm_s_per_rad", su2.pitch_damping_Nm_s_per_rad,
                  "N m s/rad");
  ck.non_negative("suspension.roll_damping_Nm_s_per_rad", su2.roll_damping_Nm_s_per_rad,
                  "N m s/rad");
  // contact
  const Contact& ct = c.contact;
  ck.non_negative("contact.sigma_nm", ct.sigma_m, "m");
  ck.non_negative("contact.density_per_um2", ct.density_per_m2, "1/m^2");
  ck.non_negative("contact.asperity_radius_nm", ct.asperity_radius_m, "m");
  ck.non_negative("contact.elastic_modulus_GPa", ct.elastic_modulus_Pa, "Pa");
  ck.range("contact.poisson_ratio", ct.poisson_ratio, 0.0, 0.5, "");
  ck.non_negative("contact.yield_strength_GPa", ct.yield_strength_Pa, "Pa");
  ck.range("contact.friction_coefficient", ct.friction_coefficient, 0.0, 10.0, "");
  ck.finite("contact.hamaker_A_J", ct.hamaker_A, "J");
  ck.finite("contact.hamaker_B_J_m6", ct.hamaker_B, "J m^6");
  ck.finite("contact.electrostatic_potential_V", ct.electrostatic_potential_V, "V");
  if (ct.model != ContactModel::None) {
    ck.positive("contact.sigma_nm", ct.sigma_m, "m");
    ck.positive("contact.density_per_um2", ct.density_per_m2, "1/m^2");
    ck.positive("contact.asperity_radius_nm", ct.asperity_radius_m, "m");
    ck.positive("contact.elastic_modulus_GPa", ct.elastic_modulus_Pa, "Pa");
    if (ct.model == ContactModel::ChangEtsionBogy)
      ck.positive("contact.yield_strength_GPa", ct.yield_strength_Pa, "Pa");
  }
  // numerics
  const Numerics& n = c.numerics;
  const GridSpec& g = n.grid;
  ck.irange("numerics.nx", g.nx, 5, 1 << 20);
  ck.irange("numerics.ny", g.ny, 5, 1 << 20);
  {
    FieldOrigin w = o.find("numerics.nx", file);
    check_grid_memory_at(w.file, w.line,
                         w.name == "numerics.nx" ? std::string("numerics.nx/ny") : w.name, g.nx,
                         g.ny);
  }
  auto check_sections = [&](const std::string& p, const std::vector<GridSection>& secs, int nodes,
                            double extent) {
    for (size_t k = 0; k < secs.size(); ++k) {
      const std::string q = idx(p, k);
      ck.positive(q + ".ratio", secs[k].ratio, "");
      ck.range(q + ".end_mm", secs[k].end_m, 0.0, extent, "m", "(0 .. slider size)");
      ck.irange(q + ".end_index", secs[k].end_index, 1, nodes - 1);
      if (k > 0 && !(secs[k].end_m > secs[k - 1].end_m))
        ck.fail(q + ".end_mm", "section ends must increase");
      if (k > 0 && !(secs[k].end_index > secs[k - 1].end_index))
        ck.fail(q + ".end_index", "section end indices must increase");
    }
  };
  check_sections("numerics.grid.x_section", g.x_sections, g.nx, s.length_m);
  check_sections("numerics.grid.y_section", g.y_sections, g.ny, s.width_m);
  ck.irange("numerics.grid.adapt", g.adapt, 0, 2);
  ck.range("numerics.grid.difmax_x", g.difmax_x, 1.0, 1e6, "");
  ck.range("numerics.grid.difmax_y", g.difmax_y, 1.0, 1e6, "");
  ck.non_negative("numerics.grid.decay_x", g.decay_x, "");
  ck.non_negative("numerics.grid.decay_y", g.decay_y, "");
  ck.irange("numerics.grid.x_gradient", g.ipmax_x, 0, 1);
  ck.irange("numerics.grid.y_gradient", g.ipmax_y, 0, 1);
  ck.irange("numerics.grid.x_adapt_to", g.adapt_mode_x, 0, 1);
  auto check_regions = [&](const std::string& p, const std::vector<RefineRegion>& regs,
                           double extent) {
    for (size_t k = 0; k < regs.size(); ++k) {
      const std::string q = idx(p, k);
      ck.range(q + ".lower_mm", regs[k].lower_m, 0.0, extent, "m", "(0 .. slider size)");
      ck.range(q + ".upper_mm", regs[k].upper_m, regs[k].lower_m, extent, "m",
               "(lower .. slider size)");
      ck.non_negative(q + ".amount", regs[k].amount, "");
    }
  };
  check_regions("numerics.grid.x_region", g.x_regions, s.length_m);
  check_regions("numerics.grid.y_region", g.y_regions, s.width_m);
  ck.irange("numerics.grid.subsamples", g.geometry_subsamples, 1, 64);
  ck.range("numerics.reynolds_tolerance", n.reynolds_tolerance, 1e-16, 1.0, "");
  ck.range("numerics.equilibrium_tolerance", n.equilibrium_tolerance, 1e-16, 1.0, "");
  ck.irange("numerics.multigrid_levels", n.multigrid_levels, 0, 30);
  // initial attitude and normalisation
  ck.range("initial.fly_height_nm", c.initial.fly_height_m, 1e-12, 1e-3, "m");
  ck.range("initial.pitch_urad", c.initial.pitch_rad, -0.1, 0.1, "rad");
  ck.range("initial.roll_urad", c.initial.roll_rad, -0.1, 0.1, "rad");
  ck.range("reference_height_nm", c.reference_height_m, 1e-12, 1e-3, "m");
  if (c.outputs.directory.empty()) ck.fail("outputs.directory", "must not be empty");
  // CML run control
  if (c.cml.present) {
    ck.irange("cml.isolv", c.cml.isolv, 0, 3);
    ck.irange("cml.ioldg", c.cml.ioldg, 0, 1);
    ck.irange("cml.isave", c.cml.isave, 0, 2);
    ck.range("cml.humidity_percent", c.cml.humidity_percent, 0.0, 100.0, "%");
  }
}

}  // namespace detail

void validate(const Case& c) { detail::validate_case(c, detail::FieldOrigins{}); }

void check_grid_memory(const std::string& file, int nx, int ny) {
  detail::check_grid_memory_at(file, 0, "numerics.nx/ny", nx, ny);
}

}  // namespace liftoff
