// load_case dispatch and the small helpers the case readers share (solver/case_internal.hpp).
#include "solver/case_io.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "solver/case_internal.hpp"
#include "solver/error.hpp"

namespace liftoff {

namespace detail {

FieldOrigin FieldOrigins::find(const std::string& path, const std::string& default_file) const {
  auto it = map_.find(path);
  if (it != map_.end()) return it->second;
  std::string p = path;
  while (!p.empty()) {
    // Strip the last component: "[k]" or ".name".
    size_t cut = p.find_last_of(".[");
    if (cut == std::string::npos) break;
    p.resize(cut);
    auto jt = map_.find(p);
    if (jt != map_.end()) {
      FieldOrigin o = jt->second;
      // A parent's own name was CML's (e.g. "rail 2"): keep it and add the child's path.
      o.name = o.name == p ? path : o.name + " (" + path + ")";
      o.text.clear();
      return o;
    }
  }
  return FieldOrigin{default_file, 0, path, ""};
}

void FieldOrigins::erase_prefix(const std::string& prefix) {
  for (auto it = map_.lower_bound(prefix);
       it != map_.end() && it->first.compare(0, prefix.size(), prefix) == 0;)
    it = map_.erase(it);
}

bool parse_decimal_scaled(std::string_view token, int shift, double& out, bool* overflow) {
  if (overflow) *overflow = false;
  std::string mant;
  mant.reserve(token.size());
  size_t i = 0;
  if (i < token.size() && (token[i] == '+' || token[i] == '-')) mant += token[i++];
  int digits = 0;
  bool dot = false;
  for (; i < token.size(); ++i) {
    char ch = token[i];
    if (ch >= '0' && ch <= '9') {
      mant += ch;
      ++digits;
    } else if (ch == '.' && !dot) {
      mant += ch;
      dot = true;
    } else if (ch == '_') {
      continue;  // TOML digit separator
    } else {
      break;
    }
  }
  if (digits == 0) return false;
  long long exponent = 0;
  if (i < token.size()) {
    char e = token[i];
    if (!(e == 'e' || e == 'E' || e == 'd' || e == 'D' || e == 'q' || e == 'Q')) return false;
    ++i;
    bool neg = false;
    if (i < token.size() && (token[i] == '+' || token[i] == '-')) neg = token[i++] == '-';
    int edigits = 0;
    for (; i < token.size(); ++i) {
      char ch = token[i];
      if (ch == '_') continue;
      if (ch < '0' || ch > '9') return false;
      if (exponent < 100000) exponent = exponent * 10 + (ch - '0');
      ++edigits;
    }
    if (edigits == 0) return false;
    if (neg) exponent = -exponent;
  }
  exponent += shift;
  std::string text = mant + "e" + std::to_string(exponent);
  errno = 0;
  char* end = nullptr;
  double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return false;
  if (!std::isfinite(v)) {
    if (overflow) *overflow = true;
    return false;
  }
  out = v;
  return true;
}

std::string format_decimal_scaled(double x, int shift) {
  LIFTOFF_REQUIRE(std::isfinite(x), "format_decimal_scaled: not finite");
  char buf[64];
  int prec = 1;
  for (; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*e", prec - 1, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  // buf = [-]d.ddde[+-]XX
  std::string s(buf);
  bool neg = s[0] == '-';
  if (neg) s.erase(0, 1);
  size_t epos = s.find('e');
  std::string digits = s.substr(0, 1) + (epos > 2 ? s.substr(2, epos - 2) : std::string());
  int e10 = std::atoi(s.c_str() + epos + 1) - shift;  // value = d1.d2d3... * 10^e10
  std::string out = neg ? "-" : "";
  const int n = static_cast<int>(digits.size());
  if (x == 0.0) return out + "0.0";
  if (e10 >= -4 && e10 < 16) {
    if (e10 < 0) {
      out += "0." + std::string(-e10 - 1, '0') + digits;
    } else if (e10 + 1 >= n) {
      out += digits + std::string(e10 + 1 - n, '0') + ".0";
    } else {
      out += digits.substr(0, e10 + 1) + "." + digits.substr(e10 + 1);
    }
  } else {
    out += digits.substr(0, 1) + "." + (n > 1 ? digits.substr(1) : std::string("0")) + "e" +
           std::to_string(e10);
  }
  return out;
}

double invert_factor(double x_si, double factor) {
  // Every p within a few ulps of x / factor with p * factor == x reads back to x; prefer the one
  // with the shortest decimal text (8e-4 kg rather than 7.999999999999999e-4).
  const double c = x_si / factor;
  if (x_si == 0.0 || !std::isfinite(c)) return c;
  double best = c;
  size_t best_len = c * factor == x_si ? format_decimal_scaled(c, 0).size() : 100;
  double lo = c, hi = c;
  for (int k = 0; k < 8; ++k) {
    lo = std::nextafter(lo, -INFINITY);
    hi = std::nextafter(hi, INFINITY);
  }
  for (double p = lo; p <= hi; p = std::nextafter(p, INFINITY)) {
    if (p * factor != x_si) continue;
    size_t len = format_decimal_scaled(p, 0).size();
    if (len < best_len) {
      best_len = len;
      best = p;
    }
  }
  return best;
}

std::string latin1_to_utf8(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (unsigned char ch : s) {
    if (ch < 0x80) {
      if (ch < 0x20 && ch != '\t') {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\x%02X", ch);
        out += buf;
      } else {
        out += static_cast<char>(ch);
      }
    } else {
      out += static_cast<char>(0xC0 | (ch >> 6));
      out += static_cast<char>(0x80 | (ch & 0x3F));
    }
  }
  return out;
}

std::string path_beside(const std::string& base_file, const std::string& rel) {
  namespace fs = std::filesystem;
  fs::path r(rel);
  if (r.is_absolute()) return r.string();
  return (fs::path(base_file).parent_path() / r).lexically_normal().string();
}

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, 0, "", "is a folder, not a file");
  if (!std::filesystem::exists(path, ec)) throw InputError(path, 0, "", "no such file");
  // Only regular files (not /dev/zero, a FIFO...), and not absurdly large ones.
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path, 0, "", "is not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > (64u << 20))
    throw InputError(path, 0, "", "is larger than 64 MiB: not a case file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "", "cannot read the file");
  return ss.str();
}

}  // namespace detail

Case load_case(const std::string& path) {
  namespace fs = std::filesystem;
  std::string ext = fs::path(path).extension().string();
  for (auto& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".toml") return read_case_toml(path);
  // A CML run.dat: its rail.dat sits in the same folder (rail.dat or RAIL.DAT).
  fs::path dir = fs::path(path).parent_path();
  std::string rail;
  for (const char* name : {"rail.dat", "RAIL.DAT", "Rail.dat"}) {
    fs::path p = dir / name;
    std::error_code ec;
    if (fs::exists(p, ec)) {
      rail = p.string();
      break;
    }
  }
  if (rail.empty())
    throw InputError(path, 0, "",
                     "not a .toml file, so read as a CML run.dat, but no rail.dat beside it in '" +
                         (dir.empty() ? std::string(".") : dir.string()) + "'");
  return read_cml(path, rail);
}

}  // namespace liftoff
