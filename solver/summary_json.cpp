// JSON summaries (solver/summary_json.hpp, docs/json-summary.md).
#include "solver/summary_json.hpp"

#include <cmath>

#include "solver/error.hpp"
#include "solver/file_io.hpp"

namespace liftoff {

namespace {
nlohmann::json matrix(const std::array<std::array<double, 3>, 3>& k) {
  nlohmann::json m = nlohmann::json::array();
  for (const auto& row : k) m.push_back({row[0], row[1], row[2]});
  return m;
}
/// JSON has no NaN: non-finite numbers become null.
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
}  // namespace

nlohmann::json equilibrium_json(const EquilibriumResult& r, const std::vector<std::string>& poi_names) {
  nlohmann::json j;
  j["radius_mm"] = r.op.radius_m * 1e3;
  j["skew_deg"] = r.op.skew_rad * 180.0 / M_PI;
  j["rpm"] = r.op.rpm;
  j["converged"] = r.converged;
  if (!r.converged) j["message"] = r.message;
  j["nominal_fly_height_nm"] = num(r.attitude.fly_height_m * 1e9);
  j["pitch_urad"] = num(r.attitude.pitch_rad * 1e6);
  j["roll_urad"] = num(r.attitude.roll_rad * 1e6);
  j["min_spacing_nm"] = num(r.min_spacing_m * 1e9);
  j["min_spacing_x_mm"] = num(r.min_spacing_x_m * 1e3);
  j["min_spacing_y_mm"] = num(r.min_spacing_y_m * 1e3);
  nlohmann::json poi = nlohmann::json::array();
  for (double s : r.poi_spacing_m) poi.push_back(num(s * 1e9));
  j["poi_spacing_nm"] = poi;
  j["poi_names"] = poi_names;
  j["air_force_N"] = num(r.loads.air.force_N);
  j["positive_air_force_N"] = num(r.loads.air.positive_force_N);
  j["negative_air_force_N"] = num(r.loads.air.negative_force_N);
  j["contact_force_N"] = num(r.loads.contact.force_N);
  j["contact_area_m2"] = num(r.loads.contact.real_area_m2);
  j["friction_force_N"] = num(r.loads.contact.friction_N);
  j["equilibrium_error"] = num(r.error);
  j["stiffness_computed"] = r.stiffness_computed;
  j["stiffness"] = matrix(r.stiffness);
  j["stiffness_cml"] = matrix(r.stiffness_cml);
  j["iterations"] = r.iterations;
  j["reynolds_solves"] = r.reynolds_solves;
  j["linearized_reynolds_solves"] = r.linearized_solves;
  j["grid_adaptations"] = r.grid_adaptations;
  j["wall_time_s"] = r.wall_time_s;
  return j;
}

nlohmann::json equilibria_json(const std::vector<EquilibriumResult>& rs,
                               const std::vector<std::string>& poi_names) {
  if (rs.size() == 1) return equilibrium_json(rs[0], poi_names);
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : rs) a.push_back(equilibrium_json(r, poi_names));
  return a;
}

namespace {

nlohmann::json row_json(const HistoryRow& r) {
  return {{"time_s", r.time_s},
          {"disk_speed_m_s", r.disk_speed_m_s},
          {"te_fly_height_nm", r.te_fly_height_m * 1e9},
          {"rw_fly_height_nm", r.rw_fly_height_m * 1e9},
          {"min_fly_height_nm", r.min_fly_height_m * 1e9},
          {"pitch_urad", r.pitch_rad * 1e6},
          {"roll_urad", r.roll_rad * 1e6},
          {"contact_force_N", r.contact_force_N}};
}

}  // namespace

nlohmann::json takeoff_json(const TakeoffRunResult& r, const Case& c) {
  nlohmann::json j;
  auto num_or_null = [&](bool ok, double v) { return ok ? nlohmann::json(v) : nlohmann::json(); };
  j["case"] = c.name;
  j["mode"] = r.mode;
  j["take_off_found"] = r.found;
  j["completed"] = r.completed;
  if (!r.message.empty()) j["message"] = r.message;
  j["take_off_velocity_m_s"] = num_or_null(r.found, r.take_off_velocity_m_s);
  j["take_off_rpm"] = num_or_null(r.found, r.take_off_rpm);
  j["take_off_time_s"] = num_or_null(r.found, r.take_off_time_s);
  j["take_off_fly_height_nm"] = num_or_null(r.found, r.take_off_fly_height_m * 1e9);
  j["max_te_fly_height_startup_nm"] = r.max_te_fly_height_startup_m * 1e9;
  j["max_te_fly_height_startup_time_s"] = r.max_te_fly_height_startup_time_s;
  j["min_te_fly_height_nm"] = r.min_te_fly_height_m * 1e9;
  j["min_te_fly_height_speed_m_s"] = r.min_te_fly_height_speed_m_s;
  j["min_te_fly_height_time_s"] = r.min_te_fly_height_time_s;
  j["at_rest"] = row_json(r.at_rest);
  j["dynamic_end_time_s"] = r.dynamic_end_time_s;
  j["steps"] = r.steps;
  j["rejected_steps"] = r.rejected_steps;
  j["mean_coupling_iterations"] = r.mean_coupling_iterations;
  j["jacobian_updates"] = r.jacobian_updates;
  j["reynolds_solves"] = r.reynolds_solves;
  j["dynamic_reynolds_iterations"] = r.reynolds_iterations;
  j["dynamic_linear_cycles"] = r.linear_cycles;
  j["snapshots"] = r.snapshots;
  j["resumed"] = r.resumed;
  j["grid"] = {c.numerics.grid.nx, c.numerics.grid.ny};
  j["dynamic_wall_time_s"] = r.dynamic_wall_time_s;
  j["wall_time_s"] = r.wall_time_s;
  return j;
}

void write_json_file(const nlohmann::json& j, const std::string& path) {
  write_file_atomic(path, j.dump(2) + "\n");
}

}  // namespace liftoff
