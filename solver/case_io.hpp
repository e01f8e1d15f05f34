#pragma once
// Reading and writing cases: native TOML (docs/case-format.md) and CML Air rail.dat/run.dat
// (docs/cml-compatibility.md). Every reader error is an InputError naming file, line and field.
#include <string>

#include "solver/case.hpp"

namespace liftoff {

/// Loads a case: a TOML file (*.toml), or a CML run.dat whose rail.dat sits in the same folder.
Case load_case(const std::string& path);

/// Native TOML.
Case read_case_toml(const std::string& path);
Case parse_case_toml(const std::string& text, const std::string& file_label);
std::string write_case_toml(const Case& c);

/// CML Air inputs. rail.dat alone fills c.slider (and nothing else).
void read_cml_rail(const std::string& rail_path, Slider& slider);
void parse_cml_rail(const std::string& text, const std::string& file_label, Slider& slider);
Case read_cml(const std::string& run_path, const std::string& rail_path);
Case parse_cml(const std::string& run_text, const std::string& run_label,
               const std::string& rail_text, const std::string& rail_label);

/// Standard air as CML Air computes it (1976 standard atmosphere, Sutherland viscosity,
/// hard-sphere mean free path): fills p, mu, lambda from temperature and altitude.
void apply_standard_air(Air& air, double altitude_m);

}  // namespace liftoff
