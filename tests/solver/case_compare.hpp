#pragma once
// Field-by-field comparison of two Cases for the reader tests: every field of solver/case.hpp,
// doubles compared exactly or within a number of ulps. Returns the list of differences.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "solver/case.hpp"

namespace liftoff::test {

struct CompareOptions {
  int ulps = 0;              ///< allowed distance of doubles in units in the last place
  int factor_ulps = 0;       ///< for fields stored through a non-decimal unit (deg, gf)
  bool names = true;         ///< compare case, rail and POI names
  bool source_file = false;  ///< compare Case::source_file
  bool cml = true;           ///< compare Case::cml
};

class CaseDiff {
 public:
  explicit CaseDiff(CompareOptions o) : o_(o) {}
  std::vector<std::string> diffs;

  static int64_t ulp_distance(double a, double b) {
    if (a == b) return 0;
    if (std::isnan(a) || std::isnan(b)) return INT64_MAX;
    int64_t ia, ib;
    std::memcpy(&ia, &a, 8);
    std::memcpy(&ib, &b, 8);
    if (ia < 0) ia = INT64_MIN - ia;
    if (ib < 0) ib = INT64_MIN - ib;
    return ia > ib ? ia - ib : ib - ia;
  }
  void d(const std::string& p, double a, double b, bool factor = false) {
    const int tol = factor ? std::max(o_.ulps, o_.factor_ulps) : o_.ulps;
    if (ulp_distance(a, b) > tol) {
      std::ostringstream s;
      s.precision(17);
      s << p << ": " << a << " != " << b;
      diffs.push_back(s.str());
    }
  }
  template <class T>
  void e(const std::string& p, const T& a, const T& b) {
    if (!(a == b)) diffs.push_back(p + ": differs");
  }
  void s(const std::string& p, const std::string& a, const std::string& b) {
    if (a != b) diffs.push_back(p + ": '" + a + "' != '" + b + "'");
  }
  void v(const std::string& p, const std::vector<double>& a, const std::vector<double>& b,
         bool factor = false) {
    if (a.size() != b.size()) {
      diffs.push_back(p + ": size " + std::to_string(a.size()) + " != " + std::to_string(b.size()));
      return;
    }
    for (size_t k = 0; k < a.size(); ++k) d(p + "[" + std::to_string(k) + "]", a[k], b[k], factor);
  }

  void slider(const Slider& a, const Slider& b) {
    d("slider.length", a.length_m, b.length_m);
    d("slider.width", a.width_m, b.width_m);
    d("slider.thickness", a.thickness_m, b.thickness_m);
    d("slider.mass", a.mass_kg, b.mass_kg);
    d("slider.pitch_inertia", a.pitch_inertia_kg_m2, b.pitch_inertia_kg_m2);
    d("slider.roll_inertia", a.roll_inertia_kg_m2, b.roll_inertia_kg_m2);
    d("slider.cg_x", a.cg_x_m, b.cg_x_m);
    d("slider.cg_y", a.cg_y_m, b.cg_y_m);
    d("slider.base_recess", a.base_recess_m, b.base_recess_m);
    d("slider.taper_length", a.taper_length_m, b.taper_length_m);
    d("slider.taper_angle", a.taper_angle_rad, b.taper_angle_rad);
    d("slider.crown", a.crown_m, b.crown_m);
    d("slider.camber", a.camber_m, b.camber_m);
    d("slider.twist", a.twist_m, b.twist_m);
    if (a.rails.size() != b.rails.size()) {
      diffs.push_back("slider.rails: count differs");
    } else {
      for (size_t r = 0; r < a.rails.size(); ++r) {
        const Rail &x = a.rails[r], &y = b.rails[r];
        const std::string p = "slider.rail" + std::to_string(r);
        if (o_.names) s(p + ".name", x.name, y.name);
        e(p + ".type", x.type, y.type);
        e(p + ".edge_wall", x.edge_wall, y.edge_wall);
        d(p + ".depth", x.depth_m, y.depth_m);
        for (int k = 0; k < 3; ++k)
          d(p + ".plane_depth" + std::to_string(k), x.plane_depth_m[k], y.plane_depth_m[k]);
        if (x.vertices_m.size() != y.vertices_m.size()) {
          diffs.push_back(p + ".vertices: count differs");
        } else {
          for (size_t k = 0; k < x.vertices_m.size(); ++k) {
            d(p + ".v" + std::to_string(k) + ".x", x.vertices_m[k].x, y.vertices_m[k].x);
            d(p + ".v" + std::to_string(k) + ".y", x.vertices_m[k].y, y.vertices_m[k].y);
          }
        }
      }
    }
    if (a.walls.size() != b.walls.size()) {
      diffs.push_back("slider.walls: count differs");
    } else {
      for (size_t w = 0; w < a.walls.size(); ++w) {
        v("slider.wall" + std::to_string(w) + ".distance", a.walls[w].distance_m,
          b.walls[w].distance_m);
        v("slider.wall" + std::to_string(w) + ".depth", a.walls[w].depth_m, b.walls[w].depth_m);
      }
    }
    if (a.poi.size() != b.poi.size()) {
      diffs.push_back("slider.poi: count differs");
    } else {
      for (size_t k = 0; k < a.poi.size(); ++k) {
        const std::string p = "slider.poi" + std::to_string(k);
        if (o_.names) s(p + ".name", a.poi[k].name, b.poi[k].name);
        d(p + ".x", a.poi[k].x_m, b.poi[k].x_m);
        d(p + ".y", a.poi[k].y_m, b.poi[k].y_m);
      }
    }
  }

  void grid(const GridSpec& a, const GridSpec& b) {
    e("grid.nx", a.nx, b.nx);
    e("grid.ny", a.ny, b.ny);
    auto secs = [&](const std::string& p, const std::vector<GridSection>& x,
                    const std::vector<GridSection>& y) {
      if (x.size() != y.size()) return diffs.push_back(p + ": count differs");
      for (size_t k = 0; k < x.size(); ++k) {
        d(p + std::to_string(k) + ".end", x[k].end_m, y[k].end_m);
        e(p + std::to_string(k) + ".end_index", x[k].end_index, y[k].end_index);
        d(p + std::to_string(k) + ".ratio", x[k].ratio, y[k].ratio);
      }
    };
    secs("grid.x_sections", a.x_sections, b.x_sections);
    secs("grid.y_sections", a.y_sections, b.y_sections);
    e("grid.symmetric_y", a.symmetric_y, b.symmetric_y);
    e("grid.adapt", a.adapt, b.adapt);
    d("grid.difmax_x", a.difmax_x, b.difmax_x);
    d("grid.decay_x", a.decay_x, b.decay_x);
    d("grid.difmax_y", a.difmax_y, b.difmax_y);
    d("grid.decay_y", a.decay_y, b.decay_y);
    e("grid.ipmax_x", a.ipmax_x, b.ipmax_x);
    e("grid.ipmax_y", a.ipmax_y, b.ipmax_y);
    e("grid.adapt_mode_x", a.adapt_mode_x, b.adapt_mode_x);
    e("grid.adapt_rule", a.adapt_rule, b.adapt_rule);
    auto regs = [&](const std::string& p, const std::vector<RefineRegion>& x,
                    const std::vector<RefineRegion>& y) {
      if (x.size() != y.size()) return diffs.push_back(p + ": count differs");
      for (size_t k = 0; k < x.size(); ++k) {
        d(p + std::to_string(k) + ".lower", x[k].lower_m, y[k].lower_m);
        d(p + std::to_string(k) + ".upper", x[k].upper_m, y[k].upper_m);
        d(p + std::to_string(k) + ".amount", x[k].amount, y[k].amount);
      }
    };
    regs("grid.x_regions", a.x_regions, b.x_regions);
    regs("grid.y_regions", a.y_regions, b.y_regions);
    e("grid.geometry_subsamples", a.geometry_subsamples, b.geometry_subsamples);
  }

  void all(const Case& a, const Case& b) {
    if (o_.names) s("name", a.name, b.name);
    if (o_.source_file) s("source_file", a.source_file, b.source_file);
    slider(a.slider, b.slider);
    v("disk.radius", a.disk.radius_m, b.disk.radius_m);
    v("disk.skew", a.disk.skew_rad, b.disk.skew_rad, true);
    v("disk.rpm", a.disk.rpm, b.disk.rpm);
    const SpinUp &sa = a.disk.spinup, &sb = b.disk.spinup;
    e("spinup.kind", sa.kind, sb.kind);
    d("spinup.acceleration", sa.acceleration_rpm_per_s, sb.acceleration_rpm_per_s);
    d("spinup.final_rpm", sa.final_rpm, sb.final_rpm);
    d("spinup.time_constant", sa.time_constant_s, sb.time_constant_s);
    v("spinup.table_time", sa.table_time_s, sb.table_time_s);
    v("spinup.table_rpm", sa.table_rpm, sb.table_rpm);
    const Air &aa = a.air, &ab = b.air;
    e("air.standard_air", aa.standard_air, ab.standard_air);
    d("air.temperature", aa.temperature_C, ab.temperature_C);
    v("air.altitude", aa.altitude_m, ab.altitude_m);
    d("air.pressure", aa.ambient_pressure_Pa, ab.ambient_pressure_Pa);
    d("air.viscosity", aa.viscosity_Pa_s, ab.viscosity_Pa_s);
    d("air.mean_free_path", aa.mean_free_path_m, ab.mean_free_path_m);
    e("air.slip", aa.slip, ab.slip);
    d("air.accommodation", aa.accommodation, ab.accommodation);
    d("air.beta", aa.user_beta, ab.user_beta);
    d("air.gamma", aa.user_gamma, ab.user_gamma);
    const Suspension &ua = a.suspension, &ub = b.suspension;
    d("suspension.preload", ua.preload_N, ub.preload_N, true);
    d("suspension.load_x", ua.load_x_m, ub.load_x_m);
    d("suspension.load_y", ua.load_y_m, ub.load_y_m);
    d("suspension.pitch_torque", ua.pitch_torque_Nm, ub.pitch_torque_Nm);
    d("suspension.roll_torque", ua.roll_torque_Nm, ub.roll_torque_Nm);
    d("suspension.static_pitch", ua.static_pitch_rad, ub.static_pitch_rad);
    d("suspension.static_roll", ua.static_roll_rad, ub.static_roll_rad);
    e("suspension.use_stiffness", ua.use_stiffness, ub.use_stiffness);
    d("suspension.kz", ua.vertical_stiffness_N_per_m, ub.vertical_stiffness_N_per_m);
    d("suspension.kp", ua.pitch_stiffness_Nm_per_rad, ub.pitch_stiffness_Nm_per_rad);
    d("suspension.kr", ua.roll_stiffness_Nm_per_rad, ub.roll_stiffness_Nm_per_rad);
    d("suspension.cz", ua.vertical_damping_N_s_per_m, ub.vertical_damping_N_s_per_m);
    d("suspension.cp", ua.pitch_damping_Nm_s_per_rad, ub.pitch_damping_Nm_s_per_rad);
    d("suspension.cr", ua.roll_damping_Nm_s_per_rad, ub.roll_damping_Nm_s_per_rad);
    s("suspension.modal_file", ua.modal_file, ub.modal_file);
    const Contact &ca = a.contact, &cb = b.contact;
    e("contact.model", ca.model, cb.model);
    d("contact.sigma", ca.sigma_m, cb.sigma_m);
    d("contact.density", ca.density_per_m2, cb.density_per_m2);
    d("contact.radius", ca.asperity_radius_m, cb.asperity_radius_m);
    d("contact.E", ca.elastic_modulus_Pa, cb.elastic_modulus_Pa);
    d("contact.nu", ca.poisson_ratio, cb.poisson_ratio);
    d("contact.Y", ca.yield_strength_Pa, cb.yield_strength_Pa);
    d("contact.friction", ca.friction_coefficient, cb.friction_coefficient);
    e("contact.intermolecular", ca.intermolecular, cb.intermolecular);
    d("contact.A", ca.hamaker_A, cb.hamaker_A);
    d("contact.B", ca.hamaker_B, cb.hamaker_B);
    d("contact.potential", ca.electrostatic_potential_V, cb.electrostatic_potential_V);
    grid(a.numerics.grid, b.numerics.grid);
    e("numerics.scheme", a.numerics.scheme, b.numerics.scheme);
    e("numerics.face_rule", a.numerics.face_rule, b.numerics.face_rule);
    d("numerics.reynolds_tolerance", a.numerics.reynolds_tolerance, b.numerics.reynolds_tolerance);
    d("numerics.equilibrium_tolerance", a.numerics.equilibrium_tolerance,
      b.numerics.equilibrium_tolerance);
    e("numerics.multigrid_levels", a.numerics.multigrid_levels, b.numerics.multigrid_levels);
    e("numerics.compute_stiffness", a.numerics.compute_stiffness, b.numerics.compute_stiffness);
    d("initial.fly_height", a.initial.fly_height_m, b.initial.fly_height_m);
    d("initial.pitch", a.initial.pitch_rad, b.initial.pitch_rad);
    d("initial.roll", a.initial.roll_rad, b.initial.roll_rad);
    d("reference_height", a.reference_height_m, b.reference_height_m);
    s("outputs.directory", a.outputs.directory, b.outputs.directory);
    e("outputs.vtk", a.outputs.write_vtk, b.outputs.write_vtk);
    e("outputs.png", a.outputs.write_png, b.outputs.write_png);
    if (o_.cml) {
      const CmlRunControl &ma = a.cml, &mb = b.cml;
      e("cml.present", ma.present, mb.present);
      e("cml.isolv", ma.isolv, mb.isolv);
      e("cml.ioldg", ma.ioldg, mb.ioldg);
      e("cml.isave", ma.isave, mb.isave);
      e("cml.sort", ma.sort, mb.sort);
      e("cml.nx_rounded", ma.nx_rounded, mb.nx_rounded);
      e("cml.ny_rounded", ma.ny_rounded, mb.ny_rounded);
      e("cml.output_shear", ma.output_shear, mb.output_shear);
      e("cml.do_humidity", ma.do_humidity, mb.do_humidity);
      d("cml.humidity", ma.humidity_percent, mb.humidity_percent);
      d("cml.crown_inc", ma.crown_inc_m, mb.crown_inc_m);
      d("cml.camber_inc", ma.camber_inc_m, mb.camber_inc_m);
      d("cml.twist_inc", ma.twist_inc_m, mb.twist_inc_m);
      d("cml.taper_length_inc", ma.taper_length_inc_m, mb.taper_length_inc_m);
      d("cml.taper_angle_inc", ma.taper_angle_inc_rad, mb.taper_angle_inc_rad);
      d("cml.load_inc", ma.load_inc_N, mb.load_inc_N, true);
      d("cml.pitch_torque_inc", ma.pitch_torque_inc_Nm, mb.pitch_torque_inc_Nm);
      d("cml.roll_torque_inc", ma.roll_torque_inc_Nm, mb.roll_torque_inc_Nm);
      d("cml.recess_inc", ma.recess_inc_m, mb.recess_inc_m);
      e("cml.iwscale", ma.iwscale, mb.iwscale);
    }
  }

 private:
  CompareOptions o_;
};

/// Differences between two cases ("" when equal), one per line.
inline std::string case_differences(const Case& a, const Case& b, CompareOptions o = {}) {
  CaseDiff cd(o);
  cd.all(a, b);
  std::string out;
  for (auto& s : cd.diffs) out += s + "\n";
  return out;
}

}  // namespace liftoff::test
