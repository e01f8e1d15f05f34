#pragma once
// Internal helpers shared by the case readers (case_toml.cpp, cml_reader.cpp), the writer and
// validation (case_validate.cpp). Not part of the public interface.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "solver/case.hpp"

namespace liftoff::detail {

/// Where one field of a case was read: file, line (1-based, 0 unknown), the name the user sees
/// (the dotted TOML path, or CML's own name such as "xl") and the text as written.
struct FieldOrigin {
  std::string file;
  int line = 0;
  std::string name;
  std::string text;  ///< the value as written (scalars only; may be empty)
};

/// Origins of a case's fields, keyed by the canonical TOML path ("slider.length_mm",
/// "slider.rail[2].vertices_mm", 1-based indices). Readers fill it, validation reads it.
class FieldOrigins {
 public:
  void set(const std::string& path, FieldOrigin origin) { map_[path] = std::move(origin); }
  /// Origin of `path`, else of its nearest recorded parent (the name stays `path` then, the
  /// file and line are the parent's); else {default_file, 0, path}.
  FieldOrigin find(const std::string& path, const std::string& default_file) const;
  /// Drops every entry whose path starts with `prefix` (a TOML section replacing imported data).
  void erase_prefix(const std::string& prefix);

 private:
  std::map<std::string, FieldOrigin> map_;
};

/// validate() with origins for the messages.
void validate_case(const Case& c, const FieldOrigins& origins);
/// The slider part of validation alone (a rail.dat read on its own).
void validate_slider(const Slider& s, const std::string& file, const FieldOrigins& origins);
/// check_grid_memory() that names a line.
void check_grid_memory_at(const std::string& file, int line, const std::string& field, int nx,
                          int ny);

// ------------------------------------------------------------------ exact decimal units
// Values in unit-suffixed keys (length_mm) are converted by shifting the decimal exponent of the
// text as written and rounding once, so 0.85 (mm) and 8.5E-004 (m) give the same double, and the
// writer can always print a text that reads back to the identical double.

/// Parses a decimal number (TOML or Fortran syntax: sign, digits, '.', exponent letter e/E/d/D/q/Q,
/// TOML underscores are ignored) and returns its value times 10^shift with one rounding.
/// False when `token` is not a finite decimal number.
/// `overflow` (optional) is set when the text is a number whose value is beyond a double.
bool parse_decimal_scaled(std::string_view token, int shift, double& out, bool* overflow = nullptr);

/// The shortest decimal text t with parse_decimal_scaled(t, shift) == x (x finite), written as a
/// TOML float ("0.85", "1.25e-7", "-0.0").
std::string format_decimal_scaled(double x, int shift);

/// Value read in a unit with a non-decimal factor: SI = parse(token, shift) * factor. The writer
/// inverts it: the double p closest to x / factor with p * factor == x (searched over a few ulps).
double invert_factor(double x_si, double factor);

/// Standard gravity (CML's f0 is a mass in kg; preload N = f0 * g).
constexpr double kStandardGravity = 9.80665;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

/// Latin-1 (or any 8-bit) text made printable for messages: bytes >= 0x80 become UTF-8.
std::string latin1_to_utf8(std::string_view s);

/// Resolves `rel` against the folder of `base_file` (absolute `rel` stays as is).
std::string path_beside(const std::string& base_file, const std::string& rel);

/// The lines of text (split at \n, a trailing \r dropped; a final line without \n included).
std::vector<std::string> split_lines(const std::string& text);

/// Reads a whole file; InputError(path, 0, "", "cannot read ...") when it cannot.
std::string read_text_file(const std::string& path);

/// parse_cml_rail that records origins.
void parse_cml_rail_into(const std::string& text, const std::string& label, Slider& slider,
                         FieldOrigins& origins);

}  // namespace liftoff::detail
