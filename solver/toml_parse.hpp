#pragma once
// TOML parsing that reports a syntax error as liftoff's InputError. toml++ does not compile under
// nvcc: include this only from the host-only sources (LIFTOFF_HOST_ONLY_SOURCES, CMakeLists.txt).
#include <toml++/toml.h>

#include <string>
#include <string_view>

#include "solver/error.hpp"

namespace liftoff::detail {

/// Parses `text` (read from `file_label`); a syntax error becomes
/// InputError(file_label, line, "", "TOML syntax error: ...").
inline toml::table parse_toml(const std::string& text, const std::string& file_label) {
  try {
    return toml::parse(std::string_view(text), std::string_view(file_label));
  } catch (const toml::parse_error& e) {
    throw InputError(file_label, static_cast<int>(e.source().begin.line), "",
                     "TOML syntax error: " + std::string(e.description()));
  }
}

}  // namespace liftoff::detail
