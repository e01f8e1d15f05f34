// CML Air rail.dat and run.dat readers (/work/shared/reference/cml-format.md, our own code).
// The files are Fortran list-directed records: one READ takes one record and carries on to the
// following records while its list needs values; what is left of its last record is dropped.
// Header lines are READs with an empty list: they consume exactly one record.
#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

#include "solver/case_internal.hpp"
#include "solver/case_io.hpp"
#include "solver/error.hpp"

namespace liftoff {

namespace {

using detail::FieldOrigin;
using detail::FieldOrigins;

struct Token {
  std::string text;
  int line = 0;
};

/// Splits text into records (lines), accepting LF and CRLF; bytes are kept as they are
/// (Latin-1 is only ever in header text, which is skipped).
class Records {
 public:
  Records(const std::string& text, std::string file) : file_(std::move(file)) {
    size_t start = 0;
    while (start <= text.size()) {
      size_t nl = text.find('\n', start);
      std::string line =
          text.substr(start, nl == std::string::npos ? std::string::npos : nl - start);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines_.push_back(std::move(line));
      if (nl == std::string::npos) break;
      start = nl + 1;
    }
    // A final newline does not start one more (empty) record.
    if (!text.empty() && text.back() == '\n') lines_.pop_back();
  }

  const std::string& file() const { return file_; }
  bool at_end() const { return next_ >= lines_.size(); }
  /// 1-based number of the record the next read starts at.
  int next_line() const { return static_cast<int>(next_) + 1; }
  /// Line of the last record consumed (for messages about what was just read).
  int last_line() const { return static_cast<int>(next_); }
  const std::string& peek() const { return lines_[next_]; }

  [[noreturn]] void fail(int line, const std::string& field, const std::string& msg) const {
    throw InputError(file_, line, field, msg);
  }

  /// A header or skipped record. `what` names the record expected (for a truncated file).
  std::string skip(const std::string& what) {
    if (at_end())
      fail(static_cast<int>(lines_.size()), what, "unexpected end of file (expected " + what + ")");
    return lines_[next_++];
  }

  /// Number of words of a header record, which it consumes.
  int header_words(const std::string& what) {
    int line = next_line();
    std::string h = skip(what);
    (void)line;
    int words = 0;
    bool in = false;
    for (char ch : h) {
      bool sep = ch == ' ' || ch == '\t' || ch == ',';
      if (!sep && !in) ++words;
      in = !sep;
    }
    return words;
  }

  /// One list-directed READ of n values. field(k) names value k (0-based) for messages.
  std::vector<Token> read(int n, const std::function<std::string(int)>& field) {
    std::vector<Token> out;
    if (n <= 0) {
      skip(field(0));
      return out;
    }
    if (at_end())
      fail(static_cast<int>(lines_.size()), field(0),
           "unexpected end of file: expected " + std::to_string(n) + " value(s)");
    while (static_cast<int>(out.size()) < n) {
      if (at_end())
        fail(static_cast<int>(lines_.size()), field(static_cast<int>(out.size())),
             "unexpected end of file: expected " + std::to_string(n) + " value(s), found " +
                 std::to_string(out.size()));
      const int line = next_line();
      const std::string& rec = lines_[next_++];
      size_t i = 0;
      bool slash = false;
      while (i < rec.size() && static_cast<int>(out.size()) < n) {
        char ch = rec[i];
        if (ch == ' ' || ch == '\t' || ch == ',') {
          ++i;
          continue;
        }
        if (ch == '/') {  // ends the READ: the rest of the list keeps no value
          slash = true;
          break;
        }
        size_t j = i;
        while (j < rec.size() && rec[j] != ' ' && rec[j] != '\t' && rec[j] != ',' && rec[j] != '/')
          ++j;
        std::string word = rec.substr(i, j - i);
        i = j;
        // r*value repeat count
        size_t star = word.find('*');
        if (star != std::string::npos && star > 0 &&
            std::all_of(word.begin(), word.begin() + star,
                        [](char c) { return c >= '0' && c <= '9'; })) {
          long long r = star <= 6 ? std::stoll(word.substr(0, star)) : 1000000;
          std::string value = word.substr(star + 1);
          if (value.empty())
            fail(line, field(static_cast<int>(out.size())),
                 "a null value ('" + detail::latin1_to_utf8(word) + "') is not accepted");
          if (r < 1 || r > n - static_cast<long long>(out.size()))
            r = std::max<long long>(1,
                                    std::min<long long>(r, n - static_cast<long long>(out.size())));
          for (long long k = 0; k < r; ++k) out.push_back(Token{value, line});
          continue;
        }
        out.push_back(Token{word, line});
      }
      if (slash && static_cast<int>(out.size()) < n)
        fail(line, field(static_cast<int>(out.size())),
             "'/' ended the record before all " + std::to_string(n) + " values were given");
    }
    return out;
  }

  double number(const Token& t, const std::string& field, int shift = 0) const {
    double v = 0.0;
    bool overflow = false;
    if (!detail::parse_decimal_scaled(t.text, shift, v, &overflow)) {
      if (overflow)
        fail(t.line, field, "number out of range: '" + detail::latin1_to_utf8(t.text) + "'");
      std::string lower = t.text;
      for (auto& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      bool special =
          lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos;
      fail(t.line, field,
           std::string(special ? "not a finite number: '" : "not a number: '") +
               detail::latin1_to_utf8(t.text) + "'");
    }
    return v;
  }
  int integer(const Token& t, const std::string& field) const {
    const std::string& s = t.text;
    size_t i = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
    bool ok = i < s.size() && s.size() - i <= 9 &&
              std::all_of(s.begin() + i, s.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!ok) fail(t.line, field, "not an integer: '" + detail::latin1_to_utf8(s) + "'");
    return std::stoi(s);
  }
  int count(const Token& t, const std::string& field, int lo, int hi) const {
    int v = integer(t, field);
    if (v < lo || v > hi)
      fail(t.line, field,
           "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
               std::to_string(v));
    return v;
  }

 private:
  std::string file_;
  std::vector<std::string> lines_;
  size_t next_ = 0;
};

std::function<std::string(int)> names(std::vector<std::string> n) {
  return [n](int k) { return k < static_cast<int>(n.size()) ? n[k] : n.back(); };
}
std::function<std::string(int)> indexed(const std::string& base) {
  return [base](int k) { return base + " " + std::to_string(k + 1); };
}

/// Records where a scalar field came from: canonical TOML path -> (file, line, CML name, text).
void note(FieldOrigins& o, const Records& r, const std::string& path, const Token& t,
          const std::string& cml_name) {
  o.set(path, FieldOrigin{r.file(), t.line, cml_name, detail::latin1_to_utf8(t.text)});
}
void note_line(FieldOrigins& o, const Records& r, const std::string& path, int line,
               const std::string& cml_name) {
  o.set(path, FieldOrigin{r.file(), line, cml_name, ""});
}
std::string idx(const std::string& base, size_t k) {
  return base + "[" + std::to_string(k + 1) + "]";
}

}  // namespace

namespace detail {

void parse_cml_rail_into(const std::string& text, const std::string& label, Slider& s,
                         FieldOrigins& o) {
  Records r(text, label);
  r.skip("the version line");
  r.skip("the second header line");
  auto size = r.read(3, names({"xl", "yl", "zl"}));
  s.length_m = r.number(size[0], "xl");
  s.width_m = r.number(size[1], "yl");
  s.thickness_m = r.number(size[2], "zl");
  note(o, r, "slider.length_mm", size[0], "xl");
  note(o, r, "slider.width_mm", size[1], "yl");
  note(o, r, "slider.thickness_mm", size[2], "zl");
  auto counts = r.read(2, names({"numRails", "numWalls"}));
  const int nrails = r.count(counts[0], "numRails", 1, 10000);
  const int nwalls = r.count(counts[1], "numWalls", 0, 10000);
  s.rails.clear();
  s.walls.clear();
  for (int k = 0; k < nrails; ++k) {
    const std::string rn = "rail " + std::to_string(k + 1);
    const std::string rp = idx("slider.rail", k);
    auto head = r.read(2, names({rn + " point count", rn + " istep"}));
    const int np = r.count(head[0], rn + " point count", 3, 100000);
    const int istep = r.integer(head[1], rn + " istep");
    note_line(o, r, rp, head[0].line, rn);
    note_line(o, r, rp + ".vertices_mm", head[0].line, rn);
    Rail rail;
    rail.name = "rail" + std::to_string(k + 1);
    rail.type = istep == 0 ? RailType::Plane : RailType::Step;
    bool any_wall = false;
    for (int v = 0; v < np; ++v) {
      const std::string vn = rn + " vertex " + std::to_string(v + 1);
      auto t = r.read(3, names({vn + " x", vn + " y", vn + " wall index"}));
      Vec2 p{r.number(t[0], vn + " x"), r.number(t[1], vn + " y")};
      int iw = r.integer(t[2], vn + " wall index");
      if (iw < 0) r.fail(t[2].line, vn + " wall index", "must be >= 0, got " + std::to_string(iw));
      if (iw > nwalls) iw = 0;  // CML resets an index above numWalls to "no wall"
      any_wall = any_wall || iw != 0;
      rail.vertices_m.push_back(p);
      rail.edge_wall.push_back(iw);
      note_line(o, r, idx(rp + ".vertices_mm", v), t[0].line, vn);
      note(o, r, idx(rp + ".edge_walls", v), t[2], vn + " wall index");
    }
    if (!any_wall) rail.edge_wall.clear();
    if (rail.type == RailType::Step) {
      auto t = r.read(1, names({rn + " depth"}));
      rail.depth_m = r.number(t[0], rn + " depth");
      note(o, r, rp + ".depth_um", t[0], rn + " depth");
    } else {
      auto t = r.read(3, names({rn + " depth 1", rn + " depth 2", rn + " depth 3"}));
      for (int q = 0; q < 3; ++q) {
        rail.plane_depth_m[q] = r.number(t[q], rn + " depth " + std::to_string(q + 1));
        note(o, r, idx(rp + ".depths_um", q), t[q], rn + " depth " + std::to_string(q + 1));
      }
    }
    s.rails.push_back(std::move(rail));
  }
  if (nwalls > 0) {
    auto t = r.read(nwalls, [](int k) { return "wall " + std::to_string(k + 1) + " point count"; });
    std::vector<int> npts(nwalls);
    for (int w = 0; w < nwalls; ++w)
      npts[w] = r.count(t[w], "wall " + std::to_string(w + 1) + " point count", 1, 100000);
    for (int w = 0; w < nwalls; ++w) {
      const std::string wn = "wall " + std::to_string(w + 1);
      const std::string wp = idx("slider.wall", w);
      WallProfile wall;
      auto dist =
          r.read(npts[w], [wn](int k) { return wn + " distance " + std::to_string(k + 1); });
      for (int k = 0; k < npts[w]; ++k) {
        wall.distance_m.push_back(r.number(dist[k], wn + " distance " + std::to_string(k + 1)));
        note(o, r, idx(wp + ".distance_um", k), dist[k], wn + " distance " + std::to_string(k + 1));
      }
      note_line(o, r, wp, dist[0].line, wn);
      note_line(o, r, wp + ".distance_um", dist[0].line, wn + " distances");
      auto dep = r.read(npts[w], [wn](int k) { return wn + " recess " + std::to_string(k + 1); });
      for (int k = 0; k < npts[w]; ++k) {
        wall.depth_m.push_back(r.number(dep[k], wn + " recess " + std::to_string(k + 1)));
        note(o, r, idx(wp + ".depth_um", k), dep[k], wn + " recess " + std::to_string(k + 1));
      }
      note_line(o, r, wp + ".depth_um", dep[0].line, wn + " recesses");
      s.walls.push_back(std::move(wall));
    }
  }
  auto taper = r.read(3, names({"xt", "ht", "rebase"}));
  s.taper_length_m = r.number(taper[0], "xt");
  s.taper_angle_rad = r.number(taper[1], "ht");
  s.base_recess_m = r.number(taper[2], "rebase");
  note(o, r, "slider.taper_length_um", taper[0], "xt");
  note(o, r, "slider.taper_angle_rad", taper[1], "ht");
  note(o, r, "slider.base_recess_um", taper[2], "rebase");
  auto ccc = r.read(3, names({"crown", "camber", "twist"}));
  s.crown_m = r.number(ccc[0], "crown");
  s.camber_m = r.number(ccc[1], "camber");
  s.twist_m = r.number(ccc[2], "twist");
  note(o, r, "slider.crown_nm", ccc[0], "crown");
  note(o, r, "slider.camber_nm", ccc[1], "camber");
  note(o, r, "slider.twist_nm", ccc[2], "twist");
  // Points of interest: the x record's word count sets the number (4 .. 250).
  s.poi.clear();
  if (!r.at_end()) {
    std::string rec = r.peek();
    int words = 0;
    bool in = false;
    for (char ch : rec) {
      bool sep = ch == ' ' || ch == '\t' || ch == ',';
      if (!sep && !in) ++words;
      in = !sep;
    }
    const int npoi = std::clamp(words, 4, 250);
    auto xs =
        r.read(npoi, [](int k) { return "point of interest " + std::to_string(k + 1) + " x"; });
    auto ys =
        r.read(npoi, [](int k) { return "point of interest " + std::to_string(k + 1) + " y"; });
    for (int k = 0; k < npoi; ++k) {
      const std::string pn = "point of interest " + std::to_string(k + 1);
      PointOfInterest p;
      p.name = "poi" + std::to_string(k + 1);
      p.x_m = r.number(xs[k], pn + " x");
      p.y_m = r.number(ys[k], pn + " y");
      note(o, r, idx("slider.poi", k) + ".x_mm", xs[k], pn + " x");
      note(o, r, idx("slider.poi", k) + ".y_mm", ys[k], pn + " y");
      s.poi.push_back(p);
    }
  } else {
    r.fail(r.last_line(), "point of interest 1 x",
           "unexpected end of file (expected the points of interest)");
  }
}

}  // namespace detail

void parse_cml_rail(const std::string& text, const std::string& file_label, Slider& slider) {
  detail::FieldOrigins o;
  Slider s;
  detail::parse_cml_rail_into(text, file_label, s, o);
  detail::validate_slider(s, file_label, o);
  slider = std::move(s);
}

void read_cml_rail(const std::string& rail_path, Slider& slider) {
  parse_cml_rail(detail::read_text_file(rail_path), rail_path, slider);
}

namespace {

/// The same flow factors as CML's imdoel, in liftoff's slip models.
void set_slip(Air& air, int imdoel, double beta, double gamma, const Records& r, const Token& t) {
  auto poly = [&](double b, double g) {
    air.slip = SlipModel::UserPolynomial;
    air.user_beta = b;
    air.user_gamma = g;
  };
  switch (imdoel) {
    case 0:
      air.slip = SlipModel::Continuum;
      break;
    case 1:
      air.slip = SlipModel::FirstOrder;
      break;
    case 2:
      air.slip = SlipModel::SecondOrder;
      break;
    case 3:
    case 4:
    case 5:
      air.slip = SlipModel::FukuiKaneko;
      break;
    case 6:
      poly(6.0, 12.0);
      break;
    case 8:
      poly(beta, gamma);
      break;
    case 11:
      poly(4.0, 0.0);
      break;
    case 15:
      poly(6.0, 8.0 / 3.0);
      break;
    case 22:
      poly(4.0, 3.0);
      break;
    default:
      r.fail(t.line, "imdoel",
             "unknown flow-factor model " + std::to_string(imdoel) +
                 " (known: 0, 1, 2, 3, 4, 5, 6, 8, 11, 15, 22)");
  }
}

int cml_rounded_grid(int n) { return std::clamp((n + 7) / 16 * 16 + 1, 33, 993); }

}  // namespace

Case parse_cml(const std::string& run_text, const std::string& run_label,
               const std::string& rail_text, const std::string& rail_label) {
  FieldOrigins o;
  Case c;
  c.source_file = run_label;
  detail::parse_cml_rail_into(rail_text, rail_label, c.slider, o);
  {
    std::string stem = run_label;
    size_t slash = stem.find_last_of('/');
    std::string dir = slash == std::string::npos ? std::string() : stem.substr(0, slash);
    size_t s2 = dir.find_last_of('/');
    c.name =
        dir.empty() ? std::string("cml-case") : dir.substr(s2 == std::string::npos ? 0 : s2 + 1);
  }
  Records r(run_text, run_label);
  c.cml.present = true;
  // CML Air's Reynolds face coefficient (a two-point rule for Q P H^3 at a face's shallowest and
  // deepest spacing, docs/validation.md): a run.dat is solved with CML's discretisation. A
  // converted TOML case keeps it as numerics.face_rule = "cml".
  c.numerics.face_rule = FaceRule::CmlExtremes;
  // and CML's grid adaptation (gradient density, nodes snapped to the rail vertices).
  c.numerics.grid.adapt_rule = AdaptRule::Cml;
  r.skip("the version line");
  for (int k = 0; k < 3; ++k) r.skip("a header line");
  {
    auto t = r.read(5, names({"istiff", "isolv", "ioldg", "iadpt", "isave"}));
    c.numerics.compute_stiffness = r.integer(t[0], "istiff") == 1;
    c.cml.isolv = r.integer(t[1], "isolv");
    c.cml.ioldg = r.integer(t[2], "ioldg");
    c.numerics.grid.adapt = r.integer(t[3], "iadpt");
    c.cml.isave = r.integer(t[4], "isave");
    note(o, r, "numerics.compute_stiffness", t[0], "istiff");
    note(o, r, "cml.isolv", t[1], "isolv");
    note(o, r, "cml.ioldg", t[2], "ioldg");
    note(o, r, "numerics.grid.adapt", t[3], "iadpt");
    note(o, r, "cml.isave", t[4], "isave");
  }
  r.skip("a header line");
  r.skip("a header line");
  {
    auto t = r.read(3, names({"hm", "pitch", "roll"}));
    c.initial.fly_height_m = r.number(t[0], "hm");
    c.initial.pitch_rad = r.number(t[1], "pitch");
    c.initial.roll_rad = r.number(t[2], "roll");
    // hm is also CML's height normalisation, at least 5 nm.
    c.reference_height_m = std::max(c.initial.fly_height_m, 5e-9);
    note(o, r, "initial.fly_height_nm", t[0], "hm");
    note(o, r, "initial.pitch_urad", t[1], "pitch");
    note(o, r, "initial.roll_urad", t[2], "roll");
    note(o, r, "reference_height_nm", t[0], "hm");
  }
  r.skip("a header line");
  int irad = 0, irpm = 0, ialt = 0;
  {
    const bool has_sort = r.header_words("the irad/irpm/ialt header") >= 4;
    auto t = r.read(has_sort ? 4 : 3, names({"irad", "irpm", "ialt", "sort"}));
    irad = r.count(t[0], "irad", 1, 100);
    irpm = r.count(t[1], "irpm", 1, 100);
    ialt = r.count(t[2], "ialt", 0, 100);
    c.cml.sort = has_sort ? r.integer(t[3], "sort") : 0;
  }
  r.skip("the radii header");
  auto trad = r.read(irad, indexed("radius"));
  r.skip("the skews header");
  auto tskew = r.read(irad, indexed("skew"));
  r.skip("the RPMs header");
  auto trpm = r.read(irpm, indexed("rpm"));
  r.skip("the altitudes header");
  auto talt = r.read(ialt, indexed("altitude"));  // an empty list still consumes the record
  {
    std::vector<std::pair<double, double>> rs;
    for (int k = 0; k < irad; ++k)
      rs.emplace_back(r.number(trad[k], "radius " + std::to_string(k + 1)),
                      r.number(tskew[k], "skew " + std::to_string(k + 1)) * detail::kDegToRad);
    // CML's run order: by radius when sort = 1 (and irad >= 2), else by |skew|.
    if (c.cml.sort == 1 && irad >= 2)
      std::stable_sort(rs.begin(), rs.end(), [](auto& a, auto& b) { return a.first < b.first; });
    else
      std::stable_sort(rs.begin(), rs.end(),
                       [](auto& a, auto& b) { return std::fabs(a.second) < std::fabs(b.second); });
    for (auto& p : rs) {
      c.disk.radius_m.push_back(p.first);
      c.disk.skew_rad.push_back(p.second);
    }
    for (int k = 0; k < irpm; ++k)
      c.disk.rpm.push_back(r.number(trpm[k], "rpm " + std::to_string(k + 1)));
    std::stable_sort(c.disk.rpm.begin(), c.disk.rpm.end());
    note(o, r, "disk.radius_mm", trad[0], irad > 1 ? "radii" : "radius");
    note(o, r, "disk.skew_deg", tskew[0], irad > 1 ? "skews" : "skew");
    note(o, r, "disk.rpm", trpm[0], irpm > 1 ? "RPMs" : "rpm");
    for (int k = 0; k < irad && irad > 1; ++k) {
      note_line(o, r, idx("disk.radius_mm", k), trad[k].line, "radii");
      note_line(o, r, idx("disk.skew_deg", k), tskew[k].line, "skews");
    }
    for (int k = 0; k < irpm && irpm > 1; ++k)
      note_line(o, r, idx("disk.rpm", k), trpm[k].line, "RPMs");
    c.air.altitude_m.clear();
    for (int k = 0; k < ialt; ++k) {
      c.air.altitude_m.push_back(r.number(talt[k], "altitude " + std::to_string(k + 1)));
      if (ialt > 1)
        note(o, r, idx("air.altitude_m", k), talt[k], "altitude " + std::to_string(k + 1));
    }
    if (ialt == 0) c.air.altitude_m.push_back(0.0);
    if (ialt >= 1) note(o, r, "air.altitude_m", talt[0], ialt > 1 ? "altitudes" : "altitude");
  }
  r.skip("a header line");
  r.skip("the p0/al/vis header");
  Token t_p0;
  {
    auto t = r.read(3, names({"p0", "al", "vis"}));
    c.air.ambient_pressure_Pa = r.number(t[0], "p0");
    c.air.mean_free_path_m = r.number(t[1], "al");
    c.air.viscosity_Pa_s = r.number(t[2], "vis");
    note(o, r, "air.ambient_pressure_Pa", t[0], "p0");
    note(o, r, "air.mean_free_path_nm", t[1], "al");
    note(o, r, "air.viscosity_Pa_s", t[2], "vis");
    t_p0 = t[0];
  }
  r.skip("a header line");
  {
    const bool new_form = r.header_words("the f0 header") >= 4;
    auto t = r.read(new_form ? 6 : 3, names({"f0", "xf0", "yf0", "PSA", "RSA", "usestiff"}));
    auto& su = c.suspension;
    su.preload_N = r.number(t[0], "f0") * detail::kStandardGravity;
    su.load_x_m = 0.5 * c.slider.length_m + r.number(t[1], "xf0");
    su.load_y_m = 0.5 * c.slider.width_m + r.number(t[2], "yf0");
    note(o, r, "suspension.preload_gf", t[0], "f0");
    note(o, r, "suspension.load_x_mm", t[1], "xf0");
    note(o, r, "suspension.load_y_mm", t[2], "yf0");
    if (new_form) {
      su.static_pitch_rad = r.number(t[3], "PSA");
      su.static_roll_rad = r.number(t[4], "RSA");
      su.use_stiffness = r.integer(t[5], "usestiff") == 1;
      note(o, r, "suspension.static_pitch_urad", t[3], "PSA");
      note(o, r, "suspension.static_roll_urad", t[4], "RSA");
      note(o, r, "suspension.use_stiffness", t[5], "usestiff");
    }
    r.skip("the xfs/yfs/emax header");
    auto u = r.read(new_form ? 5 : 3, names({"xfs", "yfs", "emax", "skp", "skr"}));
    su.pitch_torque_Nm = r.number(u[0], "xfs", -6);  // uN m
    su.roll_torque_Nm = r.number(u[1], "yfs", -6);
    c.numerics.equilibrium_tolerance = r.number(u[2], "emax");
    note(o, r, "suspension.pitch_torque_uNm", u[0], "xfs");
    note(o, r, "suspension.roll_torque_uNm", u[1], "yfs");
    note(o, r, "numerics.equilibrium_tolerance", u[2], "emax");
    if (new_form) {
      su.pitch_stiffness_Nm_per_rad = r.number(u[3], "skp");
      su.roll_stiffness_Nm_per_rad = r.number(u[4], "skr");
      note(o, r, "suspension.pitch_stiffness_Nm_per_rad", u[3], "skp");
      note(o, r, "suspension.roll_stiffness_Nm_per_rad", u[4], "skr");
    }
  }
  r.skip("a header line");
  r.skip("the nx/ny header");
  auto& g = c.numerics.grid;
  {
    auto t = r.read(2, names({"nx", "ny"}));
    g.nx = r.integer(t[0], "nx");
    g.ny = r.integer(t[1], "ny");
    if (g.nx < 5 || g.nx > (1 << 20))
      r.fail(t[0].line, "nx", "must lie in [5, 1048576], got " + std::to_string(g.nx));
    if (g.ny < 5 || g.ny > (1 << 20))
      r.fail(t[1].line, "ny", "must lie in [5, 1048576], got " + std::to_string(g.ny));
    c.cml.nx_rounded = cml_rounded_grid(g.nx);
    c.cml.ny_rounded = cml_rounded_grid(g.ny);
    note_line(o, r, "numerics.nx", t[0].line, "nx/ny");
    note(o, r, "numerics.ny", t[1], "ny");
  }
  r.skip("the nsx/nsy header");
  int nsx = 1, nsy = 1;
  {
    auto t = r.read(3, names({"nsx", "nsy", "isymm"}));
    nsx = r.count(t[0], "nsx", 1, 100);
    nsy = r.count(t[1], "nsy", 1, 100);
    g.symmetric_y = r.integer(t[2], "isymm") == 1;
    note(o, r, "numerics.grid.symmetric_y", t[2], "isymm");
  }
  auto sections = [&](int ns, const char* ax, double extent, int nodes,
                      std::vector<GridSection>& out, const std::string& path) {
    std::vector<Token> ends, idxs, ratios;
    const std::string a(ax);
    if (ns > 1) {
      r.skip(a + "nt header");
      ends = r.read(ns - 1, [a](int k) { return a + "nt(" + std::to_string(k + 2) + ")"; });
      r.skip(a + "nt header");  // the n?t header
      idxs = r.read(ns - 1, [a](int k) { return "n" + a + "t(" + std::to_string(k + 2) + ")"; });
    } else {
      for (int k = 0; k < 4; ++k) r.skip("the " + a + " section records");
    }
    r.skip("the d" + a + "r header");
    ratios = r.read(ns, [a](int k) { return "d" + a + "r(" + std::to_string(k + 1) + ")"; });
    out.clear();
    for (int k = 0; k < ns; ++k) {
      GridSection sec;
      sec.ratio = r.number(ratios[k], "d" + a + "r(" + std::to_string(k + 1) + ")");
      if (k < ns - 1) {
        sec.end_m = r.number(ends[k], a + "nt(" + std::to_string(k + 2) + ")");
        // CML's indices are 1-based; liftoff's end_index is the 0-based node index.
        sec.end_index = r.integer(idxs[k], "n" + a + "t(" + std::to_string(k + 2) + ")") - 1;
        note(o, r, idx(path, k) + ".end_mm", ends[k], a + "nt(" + std::to_string(k + 2) + ")");
        note(o, r, idx(path, k) + ".end_index", idxs[k],
             "n" + a + "t(" + std::to_string(k + 2) + ")");
      } else {
        sec.end_m = extent;
        sec.end_index = nodes - 1;
      }
      note(o, r, idx(path, k) + ".ratio", ratios[k], "d" + a + "r(" + std::to_string(k + 1) + ")");
      out.push_back(sec);
    }
    // One uniform section is the same as none.
    if (ns == 1 && out[0].ratio == 1.0) out.clear();
  };
  sections(nsx, "x", c.slider.length_m, g.nx, g.x_sections, "numerics.grid.x_section");
  sections(nsy, "y", c.slider.width_m, g.ny, g.y_sections, "numerics.grid.y_section");
  r.skip("a header line");
  r.skip("the difmax_x header");
  {
    auto t = r.read(4, names({"difmax_x", "decay_x", "ipmax_x", "iadaptmode_x"}));
    g.difmax_x = r.number(t[0], "difmax_x");
    g.decay_x = r.number(t[1], "decay_x");
    g.ipmax_x = r.integer(t[2], "ipmax_x");
    g.adapt_mode_x =
        r.integer(t[3], "iadaptmode_x") == 0 ? 0 : 1;  // code: 0 spacing, else pressure
    note(o, r, "numerics.grid.difmax_x", t[0], "difmax_x");
    note(o, r, "numerics.grid.decay_x", t[1], "decay_x");
    note(o, r, "numerics.grid.x_gradient", t[2], "ipmax_x");
    note(o, r, "numerics.grid.x_adapt_to", t[3], "iadaptmode_x");
    r.skip("the difmax_y header");
    auto u = r.read(3, names({"difmax_y", "decay_y", "ipmax_y"}));
    g.difmax_y = r.number(u[0], "difmax_y");
    g.decay_y = r.number(u[1], "decay_y");
    g.ipmax_y = r.integer(u[2], "ipmax_y");
    note(o, r, "numerics.grid.difmax_y", u[0], "difmax_y");
    note(o, r, "numerics.grid.decay_y", u[1], "decay_y");
    note(o, r, "numerics.grid.y_gradient", u[2], "ipmax_y");
  }
  auto regions = [&](const char* ax, std::vector<RefineRegion>& out, const std::string& path) {
    const std::string a(ax);
    r.skip("the " + a + " refinement header");
    r.skip("the num" + a + "Regions header");
    auto t = r.read(1, names({"num" + a + "Regions"}));
    const int n = r.count(t[0], "num" + a + "Regions", 0, 1000);
    r.skip("the Lower/Upper/Amount header");
    out.clear();
    for (int k = 0; k < n; ++k) {
      const std::string rn = a + " region " + std::to_string(k + 1);
      auto v = r.read(3, names({rn + " lower", rn + " upper", rn + " amount"}));
      RefineRegion reg;
      reg.lower_m = r.number(v[0], rn + " lower");
      reg.upper_m = r.number(v[1], rn + " upper");
      reg.amount = r.number(v[2], rn + " amount");
      note(o, r, idx(path, k) + ".lower_mm", v[0], rn + " lower");
      note(o, r, idx(path, k) + ".upper_mm", v[1], rn + " upper");
      note(o, r, idx(path, k) + ".amount", v[2], rn + " amount");
      out.push_back(reg);
    }
  };
  regions("X", g.x_regions, "numerics.grid.x_region");
  regions("Y", g.y_regions, "numerics.grid.y_region");
  r.skip("the Reynolds equation header");
  int imdoel = 0;
  Token t_imdoel;
  double beta = 6.0, gamma = 6.0;
  {
    const int words = r.header_words("the ischeme/imdoel header");
    const int nv = words < 6 ? 5 : (words == 6 ? 6 : 7);
    auto t = r.read(
        nv, names({"ischeme", "imdoel", "akmax", "beta", "gamma", "accommodation", "mgnest"}));
    const int ischeme = r.integer(t[0], "ischeme");
    switch (ischeme) {
      case 0:
        c.numerics.scheme = DiffScheme::Upwind;
        break;
      case 1:
        c.numerics.scheme = DiffScheme::Hybrid;
        break;
      case 2:
        c.numerics.scheme = DiffScheme::PowerLaw;
        break;
      case 3:
        c.numerics.scheme = DiffScheme::Central;
        break;
      default:
        r.fail(t[0].line, "ischeme",
               "must be 0 (upwind), 1 (hybrid), 2 (power law) or 3 (central), got " +
                   std::to_string(ischeme));
    }
    note(o, r, "numerics.scheme", t[0], "ischeme");
    imdoel = r.integer(t[1], "imdoel");
    t_imdoel = t[1];
    c.numerics.reynolds_tolerance = r.number(t[2], "akmax");
    beta = r.number(t[3], "beta");
    gamma = r.number(t[4], "gamma");
    note(o, r, "numerics.reynolds_tolerance", t[2], "akmax");
    note(o, r, "air.beta", t[3], "beta");
    note(o, r, "air.gamma", t[4], "gamma");
    if (nv >= 6) {
      c.air.accommodation = r.number(t[5], "accommodation");
      note(o, r, "air.accommodation", t[5], "accommodation");
    }
    if (nv >= 7) {
      c.numerics.multigrid_levels = r.integer(t[6], "mgnest");
      note(o, r, "numerics.multigrid_levels", t[6], "mgnest");
    }
    set_slip(c.air, imdoel, beta, gamma, r, t[1]);
    note(o, r, "air.slip", t[1], "imdoel");
  }
  r.skip("the partial contact header");
  int icmodel = 0;
  {
    const bool with_ab = r.header_words("the icmodel header") >= 4;
    auto t =
        r.read(with_ab ? 5 : 3, names({"icmodel", "stdasp", "dnsasp", "ConstantA", "ConstantB"}));
    icmodel = r.integer(t[0], "icmodel");
    auto& ct = c.contact;
    switch (icmodel) {
      case 0:
        ct.model = ContactModel::None;
        break;
      case 1:
        ct.model = ContactModel::GreenwoodWilliamson;
        break;
      case 2:
        ct.model = ContactModel::ChangEtsionBogy;
        break;
      case 3:
        ct.model = ContactModel::None;
        ct.intermolecular = true;
        break;  // legacy: IMF on, no contact
      default:
        r.fail(t[0].line, "icmodel", "must be 0, 1, 2 or 3, got " + std::to_string(icmodel));
    }
    note(o, r, "contact.model", t[0], "icmodel");
    note(o, r, "contact.intermolecular", t[0], "icmodel");
    ct.sigma_m = r.number(t[1], "stdasp");
    ct.density_per_m2 = r.number(t[2], "dnsasp");
    note(o, r, "contact.sigma_nm", t[1], "stdasp");
    note(o, r, "contact.density_per_um2", t[2], "dnsasp");
    if (with_ab) {
      ct.hamaker_A = r.number(t[3], "ConstantA");
      ct.hamaker_B = r.number(t[4], "ConstantB");
      note(o, r, "contact.hamaker_A_J", t[3], "ConstantA");
      note(o, r, "contact.hamaker_B_J_m6", t[4], "ConstantB");
    }
    const bool with_pot = r.header_words("the rdsasp header") >= 4;
    auto u = r.read(with_pot ? 4 : 3, names({"rdsasp", "eyoung", "yldstr", "elecpot"}));
    ct.asperity_radius_m = r.number(u[0], "rdsasp");
    ct.elastic_modulus_Pa = r.number(u[1], "eyoung");
    ct.yield_strength_Pa = r.number(u[2], "yldstr");
    note(o, r, "contact.asperity_radius_nm", u[0], "rdsasp");
    note(o, r, "contact.elastic_modulus_GPa", u[1], "eyoung");
    note(o, r, "contact.yield_strength_GPa", u[2], "yldstr");
    if (with_pot) {
      ct.electrostatic_potential_V = r.number(u[3], "elecpot");
      note(o, r, "contact.electrostatic_potential_V", u[3], "elecpot");
    }
    r.skip("the frcoe/pratio header");
    auto f = r.read(2, names({"frcoe", "pratio"}));
    ct.friction_coefficient = r.number(f[0], "frcoe");
    ct.poisson_ratio = r.number(f[1], "pratio");
    note(o, r, "contact.friction_coefficient", f[0], "frcoe");
    note(o, r, "contact.poisson_ratio", f[1], "pratio");
  }
  r.skip("the sensitivities header");
  {
    auto& m = c.cml;
    r.skip("the crowninc header");
    auto a = r.read(3, names({"crowninc", "camberinc", "twistinc"}));
    m.crown_inc_m = r.number(a[0], "crowninc");
    m.camber_inc_m = r.number(a[1], "camberinc");
    m.twist_inc_m = r.number(a[2], "twistinc");
    note(o, r, "cml.crown_inc_nm", a[0], "crowninc");
    note(o, r, "cml.camber_inc_nm", a[1], "camberinc");
    note(o, r, "cml.twist_inc_nm", a[2], "twistinc");
    r.skip("the tlnginc header");
    auto b = r.read(3, names({"tlnginc", "tanginc", "loadinc"}));
    m.taper_length_inc_m = r.number(b[0], "tlnginc");
    m.taper_angle_inc_rad = r.number(b[1], "tanginc");
    m.load_inc_N = r.number(b[2], "loadinc") * detail::kStandardGravity;
    note(o, r, "cml.taper_length_inc_um", b[0], "tlnginc");
    note(o, r, "cml.taper_angle_inc_rad", b[1], "tanginc");
    note(o, r, "cml.load_inc_gf", b[2], "loadinc");
    r.skip("the ptrqinc header");
    auto d = r.read(3, names({"ptrqinc", "rtrqinc", "recessinc"}));
    m.pitch_torque_inc_Nm = r.number(d[0], "ptrqinc", -6);
    m.roll_torque_inc_Nm = r.number(d[1], "rtrqinc", -6);
    m.recess_inc_m = r.number(d[2], "recessinc");
    note(o, r, "cml.pitch_torque_inc_uNm", d[0], "ptrqinc");
    note(o, r, "cml.roll_torque_inc_uNm", d[1], "rtrqinc");
    note(o, r, "cml.recess_inc_nm", d[2], "recessinc");
    r.skip("the iwscale header");
    auto w = r.read(1, names({"iwscale"}));
    m.iwscale = r.integer(w[0], "iwscale");
    note(o, r, "cml.iwscale", w[0], "iwscale");
  }
  // Optional section: name records and value records in pairs, matched by substring.
  bool use_standard_air = true, use_imf = false;
  Token t_sa;
  {
    bool in_section = false;
    while (!r.at_end()) {
      const std::string& rec = r.peek();
      if (rec.find("End of Input Data") != std::string::npos ||
          rec.find("omments") != std::string::npos)
        break;
      if (!in_section) {
        if (rec.find("dditional") != std::string::npos ||
            rec.find("arameters") != std::string::npos)
          in_section = true;
        r.skip("the optional section");
        continue;
      }
      if (rec.find("****") != std::string::npos) break;
      // a name record
      std::vector<std::string> keys;
      {
        std::string word;
        for (char ch : rec + " ") {
          if (ch == ' ' || ch == '\t' || ch == ',') {
            if (!word.empty()) keys.push_back(word);
            word.clear();
          } else {
            word += ch;
          }
        }
      }
      r.skip("an optional parameter name line");
      if (keys.empty()) continue;
      auto vals = r.read(static_cast<int>(keys.size()),
                         [keys](int k) { return keys[std::min<size_t>(k, keys.size() - 1)]; });
      for (size_t k = 0; k < keys.size(); ++k) {
        const std::string& key = keys[k];
        const Token& v = vals[k];
        if (key.find("output_shear") != std::string::npos) {
          c.cml.output_shear = r.integer(v, key) == 1;
          note(o, r, "cml.output_shear", v, key);
        } else if (key.find("use_imf") != std::string::npos) {
          use_imf = r.integer(v, key) == 1;
          note(o, r, "contact.intermolecular", v, key);
        } else if (key.find("use_standard_air") != std::string::npos) {
          use_standard_air = r.integer(v, key) != 0;
          t_sa = v;
        } else if (key.find("do_humidity") != std::string::npos) {
          c.cml.do_humidity = r.integer(v, key) == 1;
          note(o, r, "cml.do_humidity", v, key);
        } else if (key.find("temperature") != std::string::npos) {
          c.air.temperature_C = r.number(v, key);
          note(o, r, "air.temperature_C", v, key);
        } else if (key.find("humidity") != std::string::npos) {
          c.cml.humidity_percent = r.number(v, key);
          note(o, r, "cml.humidity_percent", v, key);
        }
        // other names: ignored, as CML Air ignores names it does not know
      }
    }
  }
  if (use_imf) {
    c.contact.intermolecular = true;
    if (c.contact.model != ContactModel::None) c.contact.hamaker_B = 0.0;  // CML's rule
  }
  c.air.standard_air = use_standard_air;
  if (use_standard_air) {
    for (const char* p : {"air.ambient_pressure_Pa", "air.viscosity_Pa_s", "air.mean_free_path_nm"})
      o.set(p, FieldOrigin{run_label, t_sa.line, "use_standard_air", ""});
    const FieldOrigin alt = o.find("air.altitude_m", run_label);
    const FieldOrigin tmp = o.find("air.temperature_C", run_label);
    if (!(c.air.temperature_C > -100.0 && c.air.temperature_C < 500.0))
      throw InputError(tmp.file, tmp.line, tmp.name,
                       "must lie in [-100, 500] C, got '" + tmp.text + "'");
    if (!(c.air.altitude_m[0] > -4999.0 && c.air.altitude_m[0] <= 11000.0))
      throw InputError(
          alt.file, alt.line, alt.name,
          "must lie in [-4999, 11000] m (standard atmosphere), got '" + alt.text + "'");
    apply_standard_air(c.air, c.air.altitude_m[0]);
  }
  (void)t_p0;
  (void)t_imdoel;
  (void)icmodel;
  detail::validate_case(c, o);
  return c;
}

Case read_cml(const std::string& run_path, const std::string& rail_path) {
  return parse_cml(detail::read_text_file(run_path), run_path, detail::read_text_file(rail_path),
                   rail_path);
}

}  // namespace liftoff
