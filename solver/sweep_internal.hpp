#pragma once
// Text helpers shared by solver/sweep.cpp and solver/sweep_fields.cpp (not a public header).
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

namespace liftoff::detail {

inline constexpr const char* kCmdLine = "(command line)";

inline std::string trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : s) {
    if (ch == sep) {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(trim(cur));
  return out;
}

/// A whole-text number, or nullopt.
inline std::optional<double> to_number(const std::string& t) {
  if (t.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace liftoff::detail
