#pragma once
// JSON summaries of `liftoff fly`, `liftoff tov` and `liftoff takeoff` (docs/json-summary.md:
// the schema is an interface other tools rely on). nlohmann-json; units are in every key.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/attitude.hpp"
#include "solver/takeoff.hpp"

namespace liftoff {

/// One operating point: converged, nominal_fly_height_nm, pitch_urad, roll_urad, min_spacing_nm
/// (+ _x_mm, _y_mm), poi_spacing_nm, air/positive/negative/contact forces (N), contact_area_m2,
/// stiffness (3 x 3 SI), stiffness_cml (CML units), iterations, wall_time_s and the operating
/// point (radius_mm, skew_deg, rpm). poi_names names the points of interest, in order.
nlohmann::json equilibrium_json(const EquilibriumResult& r, const std::vector<std::string>& poi_names);

/// One object for one result, a list for several.
nlohmann::json equilibria_json(const std::vector<EquilibriumResult>& rs,
                               const std::vector<std::string>& poi_names);

/// The summary of `liftoff takeoff` (docs/json-summary.md, "liftoff takeoff").
nlohmann::json takeoff_json(const TakeoffRunResult& r, const Case& c);

/// Writes j (indented) to path through a temporary file and a rename; throws liftoff::Error
/// naming the path if it cannot.
void write_json_file(const nlohmann::json& j, const std::string& path);

}  // namespace liftoff
