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

void write_json_file(const nlohmann::json& j, const std::string& path) {
  write_file_atomic(path, j.dump(2) + "\n");
}

}  // namespace liftoff
