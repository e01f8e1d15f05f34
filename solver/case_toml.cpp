// Native TOML cases (docs/case-format.md): reader with strict keys and exact unit conversion,
// and a writer whose output reads back to the identical Case.
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "solver/case_internal.hpp"
#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/toml_parse.hpp"

namespace liftoff {

namespace {

using detail::FieldOrigin;
using detail::FieldOrigins;

/// A unit as the reader applies it: SI = (text * 10^shift) * factor.
struct Unit {
  int shift = 0;
  double factor = 1.0;
  const char* name = "";
};
constexpr Unit kSI{0, 1.0, ""};
constexpr Unit kMM{-3, 1.0, "mm"};
constexpr Unit kUM{-6, 1.0, "um"};
constexpr Unit kNM{-9, 1.0, "nm"};
constexpr Unit kMG{-6, 1.0, "mg"};  // mg -> kg
constexpr Unit kGF{-3, detail::kStandardGravity, "gf"};
constexpr Unit kDEG{0, detail::kDegToRad, "deg"};
constexpr Unit kURAD{-6, 1.0, "urad"};
constexpr Unit kUNM{-6, 1.0, "uN m"};
constexpr Unit kGPA{9, 1.0, "GPa"};
constexpr Unit kPER_UM2{12, 1.0, "1/um^2"};

std::string idx(const std::string& base, size_t k) {
  return base + "[" + std::to_string(k + 1) + "]";
}

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

/// The document: file label, its lines (to read numbers as written) and the origins.
struct Doc {
  std::string file;
  std::vector<std::string> lines;
  FieldOrigins* origins = nullptr;

  int line_of(const toml::node& n) const { return static_cast<int>(n.source().begin.line); }
  [[noreturn]] void fail(int line, const std::string& field, const std::string& msg) const {
    throw InputError(file, line, field, msg);
  }
  /// The text of a number as written (from the node's source position), or "".
  std::string token_of(const toml::node& n) const {
    const auto& b = n.source().begin;
    if (b.line == 0 || b.line > lines.size()) return "";
    const std::string& l = lines[b.line - 1];
    // toml++ counts columns in code points: walk UTF-8 to the byte offset.
    size_t byte = 0;
    for (size_t cp = 1; cp < b.column && byte < l.size(); ++cp) {
      unsigned char ch = static_cast<unsigned char>(l[byte]);
      byte += ch < 0x80 ? 1 : (ch >> 5) == 6 ? 2 : (ch >> 4) == 14 ? 3 : 4;
    }
    size_t end = byte;
    while (end < l.size() && std::string(" \t,]}#\r").find(l[end]) == std::string::npos) ++end;
    return byte < l.size() ? l.substr(byte, end - byte) : "";
  }
};

/// One TOML table with the keys it accepts; finish() rejects the keys nobody asked for.
class Section {
 public:
  Section(Doc* d, const toml::table* t, std::string path) : d_(d), t_(t), path_(std::move(path)) {}
  bool present() const { return t_ != nullptr; }
  const std::string& path() const { return path_; }
  int line() const { return t_ ? d_->line_of(*t_) : 0; }
  std::string field(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }

  bool has(const std::string& key) {
    known_.insert(key);
    return t_ && t_->get(key) != nullptr;
  }
  const toml::node* node(const std::string& key) {
    known_.insert(key);
    return t_ ? t_->get(key) : nullptr;
  }
  [[noreturn]] void missing(const std::string& key) const {
    d_->fail(line(), field(key),
             "required field missing" + (path_.empty() ? std::string() : " in [" + path_ + "]"));
  }

  /// A number in `unit`, converted to SI from its text as written.
  double number_of(const toml::node& n, const std::string& fld, Unit u) const {
    double nv = 0.0;
    if (auto f = n.as_floating_point()) {
      nv = f->get();
      if (!std::isfinite(nv))
        d_->fail(d_->line_of(n), fld, "not a finite number: '" + d_->token_of(n) + "'");
    } else if (auto i = n.as_integer()) {
      nv = static_cast<double>(i->get());
    } else {
      d_->fail(d_->line_of(n), fld, std::string("expected a number, got ") + type_name(n));
    }
    std::string tok = d_->token_of(n);
    double check = 0.0, v = 0.0;
    bool ok = !tok.empty() && detail::parse_decimal_scaled(tok, 0, check) &&
              std::fabs(check - nv) <= 1e-15 * std::fabs(nv) &&
              detail::parse_decimal_scaled(tok, u.shift, v);
    if (!ok) {  // not a plain decimal (hex integer, ...): go through the parsed value
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", nv);
      tok = buf;
      if (!detail::parse_decimal_scaled(tok, u.shift, v))
        d_->fail(d_->line_of(n), fld, "number out of range: '" + tok + "'");
    }
    if (u.factor != 1.0) v *= u.factor;
    if (!std::isfinite(v)) d_->fail(d_->line_of(n), fld, "number out of range: '" + tok + "'");
    return v;
  }

  std::optional<double> number(const std::string& key, Unit u = kSI) {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    double v = number_of(*n, field(key), u);
    record(key, *n, d_->token_of(*n));
    return v;
  }
  double number_or(const std::string& key, Unit u, double def) {
    return number(key, u).value_or(def);
  }
  double required(const std::string& key, Unit u = kSI) {
    auto v = number(key, u);
    if (!v) missing(key);
    return *v;
  }
  /// A list of numbers; a scalar is accepted as a list of one when scalar_ok.
  std::optional<std::vector<double>> numbers(const std::string& key, Unit u, bool scalar_ok) {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    std::vector<double> out;
    if (auto a = n->as_array()) {
      for (size_t k = 0; k < a->size(); ++k) {
        const toml::node& e = *a->get(k);
        out.push_back(number_of(e, idx(field(key), k), u));
        set_origin(idx(key, k), e, d_->token_of(e));
      }
      record(key, *n, "");
    } else if (scalar_ok) {
      out.push_back(number_of(*n, field(key), u));
      record(key, *n, d_->token_of(*n));
    } else {
      d_->fail(d_->line_of(*n), field(key),
               std::string("expected an array of numbers, got ") + type_name(*n));
    }
    return out;
  }
  std::optional<long long> integer(const std::string& key, long long lo, long long hi) {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    auto i = n->as_integer();
    if (!i)
      d_->fail(
          d_->line_of(*n), field(key),
          std::string("expected an integer, got ") + type_name(*n) + " '" + d_->token_of(*n) + "'");
    long long v = i->get();
    if (v < lo || v > hi)
      d_->fail(d_->line_of(*n), field(key),
               "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                   std::to_string(v));
    record(key, *n, d_->token_of(*n));
    return v;
  }
  std::optional<bool> boolean(const std::string& key) {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    auto b = n->as_boolean();
    if (!b)
      d_->fail(d_->line_of(*n), field(key),
               std::string("expected true or false, got ") + type_name(*n));
    record(key, *n, b->get() ? "true" : "false");
    return b->get();
  }
  std::optional<std::string> string(const std::string& key) {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    auto s = n->as_string();
    if (!s)
      d_->fail(d_->line_of(*n), field(key), std::string("expected a string, got ") + type_name(*n));
    record(key, *n, s->get());
    return s->get();
  }
  template <class E>
  E choice(const std::string& key, const std::vector<std::pair<const char*, E>>& options, E def) {
    auto s = string(key);
    if (!s) return def;
    for (auto& [name, v] : options)
      if (*s == name) return v;
    std::string list;
    for (auto& [name, v] : options)
      list += std::string(list.empty() ? "" : ", ") + "\"" + name + "\"";
    d_->fail(d_->line_of(*node(key)), field(key),
             "unknown value \"" + *s + "\" (allowed: " + list + ")");
  }
  /// A sub-table (absent: a Section that is not present()).
  Section table(const std::string& key) {
    const toml::node* n = node(key);
    if (n && !n->is_table())
      d_->fail(d_->line_of(*n), field(key),
               std::string("expected a table [") + field(key) + "], got " + type_name(*n));
    if (n) d_->origins->set(field(key), FieldOrigin{d_->file, d_->line_of(*n), field(key), ""});
    return Section(d_, n ? n->as_table() : nullptr, field(key));
  }
  /// An array of tables ([[path.key]]); nullopt when absent.
  std::optional<std::vector<Section>> tables(const std::string& key) {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    auto a = n->as_array();
    if (!a || !a->is_array_of_tables())
      d_->fail(
          d_->line_of(*n), field(key),
          std::string("expected an array of tables [[") + field(key) + "]], got " + type_name(*n));
    std::vector<Section> out;
    for (size_t k = 0; k < a->size(); ++k) {
      const toml::table* t = a->get(k)->as_table();
      out.emplace_back(d_, t, idx(field(key), k));
      d_->origins->set(idx(field(key), k),
                       FieldOrigin{d_->file, d_->line_of(*t), idx(field(key), k), ""});
    }
    return out;
  }
  void set_origin(const std::string& key, const toml::node& n, const std::string& text) const {
    d_->origins->set(field(key), FieldOrigin{d_->file, d_->line_of(n), field(key), text});
  }
  void record(const std::string& key, const toml::node& n, const std::string& text) const {
    set_origin(key, n, text);
  }

  /// Rejects every key that no reader asked for, at its line, naming its dotted path.
  void finish() const {
    if (!t_) return;
    const toml::key* worst = nullptr;
    for (auto&& [k, v] : *t_) {
      (void)v;
      if (known_.count(std::string(k.str()))) continue;
      if (!worst || k.source().begin.line < worst->source().begin.line) worst = &k;
    }
    if (worst) {
      std::string list;
      for (auto& k : known_) list += (list.empty() ? "" : ", ") + k;
      d_->fail(static_cast<int>(worst->source().begin.line), field(std::string(worst->str())),
               "unknown key" + (list.empty() ? std::string() : " (known here: " + list + ")"));
    }
  }

 private:
  Doc* d_;
  const toml::table* t_;
  std::string path_;
  std::set<std::string> known_;
};

// ------------------------------------------------------------------ reading

void read_slider(Section& s, Slider& sl, Doc& doc) {
  if (!s.present()) s.missing("length_mm");
  if (auto p = s.string("rails_from_cml")) {
    const std::string rail = detail::path_beside(doc.file, *p);
    std::string text;
    try {
      text = detail::read_text_file(rail);
    } catch (const InputError& e) {
      doc.fail(s.line(), s.field("rails_from_cml"), "cannot read '" + rail + "': " + e.message());
    }
    detail::parse_cml_rail_into(text, rail, sl, *doc.origins);
  }
  const bool imported = !sl.rails.empty();
  auto length = [&](const char* key, Unit u, double& dst, bool required) {
    if (auto v = s.number(key, u))
      dst = *v;
    else if (required && !imported)
      s.missing(key);
  };
  length("length_mm", kMM, sl.length_m, true);
  length("width_mm", kMM, sl.width_m, true);
  length("thickness_mm", kMM, sl.thickness_m, true);
  length("mass_mg", kMG, sl.mass_kg, false);
  length("pitch_inertia_kg_m2", kSI, sl.pitch_inertia_kg_m2, false);
  length("roll_inertia_kg_m2", kSI, sl.roll_inertia_kg_m2, false);
  length("cg_x_mm", kMM, sl.cg_x_m, false);
  length("cg_y_mm", kMM, sl.cg_y_m, false);
  length("base_recess_um", kUM, sl.base_recess_m, false);
  length("taper_length_um", kUM, sl.taper_length_m, false);
  length("taper_angle_rad", kSI, sl.taper_angle_rad, false);
  length("crown_nm", kNM, sl.crown_m, false);
  length("camber_nm", kNM, sl.camber_m, false);
  length("twist_nm", kNM, sl.twist_m, false);
  if (auto rails = s.tables("rail")) {
    doc.origins->erase_prefix("slider.rail[");
    sl.rails.clear();
    for (size_t k = 0; k < rails->size(); ++k) {
      Section& t = (*rails)[k];
      doc.origins->set(t.path(), FieldOrigin{doc.file, t.line(), t.path(), ""});
      Rail r;
      r.name = t.string("name").value_or("rail" + std::to_string(k + 1));
      r.type = t.choice<RailType>("type", {{"step", RailType::Step}, {"plane", RailType::Plane}},
                                  RailType::Step);
      if (r.type == RailType::Step) {
        r.depth_m = t.required("depth_um", kUM);
        if (t.has("depths_um"))
          doc.fail(t.line(), t.field("depths_um"), "a step rail takes depth_um, not depths_um");
      } else {
        if (t.has("depth_um"))
          doc.fail(t.line(), t.field("depth_um"),
                   "a plane rail takes depths_um = [d1, d2, d3], not depth_um");
        auto d = t.numbers("depths_um", kUM, false);
        if (!d) t.missing("depths_um");
        if (d->size() != 3)
          doc.fail(doc.line_of(*t.node("depths_um")), t.field("depths_um"),
                   "needs 3 depths (at vertices 1, 2, 3), got " + std::to_string(d->size()));
        for (int q = 0; q < 3; ++q) r.plane_depth_m[q] = (*d)[q];
      }
      const toml::node* vn = t.node("vertices_mm");
      if (!vn) t.missing("vertices_mm");
      const toml::array* va = vn->as_array();
      if (!va)
        doc.fail(doc.line_of(*vn), t.field("vertices_mm"),
                 std::string("expected [[x, y], ...], got ") + type_name(*vn));
      t.record("vertices_mm", *vn, "");
      for (size_t v = 0; v < va->size(); ++v) {
        const toml::node& e = *va->get(v);
        const std::string f = idx(t.field("vertices_mm"), v);
        const toml::array* xy = e.as_array();
        if (!xy || xy->size() != 2)
          doc.fail(doc.line_of(e), f,
                   "a vertex is [x, y], got " +
                       (xy ? std::to_string(xy->size()) + " values" : std::string(type_name(e))));
        Vec2 p{t.number_of(*xy->get(0), f + ".x", kMM), t.number_of(*xy->get(1), f + ".y", kMM)};
        r.vertices_m.push_back(p);
        t.set_origin(idx("vertices_mm", v), e, "");
      }
      if (const toml::node* en = t.node("edge_walls")) {
        const toml::array* ea = en->as_array();
        if (!ea)
          doc.fail(doc.line_of(*en), t.field("edge_walls"),
                   std::string("expected an array of integers, got ") + type_name(*en));
        t.record("edge_walls", *en, "");
        for (size_t v = 0; v < ea->size(); ++v) {
          const toml::node& e = *ea->get(v);
          auto i = e.as_integer();
          if (!i)
            doc.fail(doc.line_of(e), idx(t.field("edge_walls"), v),
                     std::string("expected an integer, got ") + type_name(e));
          if (i->get() < 0 || i->get() > 100000)
            doc.fail(doc.line_of(e), idx(t.field("edge_walls"), v),
                     "must lie in [0, number of walls], got " + std::to_string(i->get()));
          r.edge_wall.push_back(static_cast<int>(i->get()));
          t.set_origin(idx("edge_walls", v), e, std::to_string(i->get()));
        }
      }
      t.finish();
      sl.rails.push_back(std::move(r));
    }
  }
  if (auto walls = s.tables("wall")) {
    doc.origins->erase_prefix("slider.wall[");
    sl.walls.clear();
    for (auto& t : *walls) {
      doc.origins->set(t.path(), FieldOrigin{doc.file, t.line(), t.path(), ""});
      WallProfile w;
      auto dist = t.numbers("distance_um", kUM, false);
      if (!dist) t.missing("distance_um");
      auto dep = t.numbers("depth_um", kUM, false);
      if (!dep) t.missing("depth_um");
      w.distance_m = *dist;
      w.depth_m = *dep;
      t.finish();
      sl.walls.push_back(std::move(w));
    }
  }
  if (auto pois = s.tables("poi")) {
    doc.origins->erase_prefix("slider.poi[");
    sl.poi.clear();
    for (size_t k = 0; k < pois->size(); ++k) {
      Section& t = (*pois)[k];
      PointOfInterest p;
      p.name = t.string("name").value_or("poi" + std::to_string(k + 1));
      p.x_m = t.required("x_mm", kMM);
      p.y_m = t.required("y_mm", kMM);
      t.finish();
      sl.poi.push_back(p);
    }
  }
  s.finish();
}

void read_disk(Section& s, Disk& d) {
  if (!s.present()) s.missing("radius_mm");
  auto r = s.numbers("radius_mm", kMM, true);
  if (!r) s.missing("radius_mm");
  d.radius_m = *r;
  if (auto k = s.numbers("skew_deg", kDEG, true))
    d.skew_rad = *k;
  else
    d.skew_rad.assign(d.radius_m.size(), 0.0);
  auto rpm = s.numbers("rpm", kSI, true);
  if (!rpm) s.missing("rpm");
  d.rpm = *rpm;
  Section su = s.table("spinup");
  if (su.present()) {
    SpinUp& u = d.spinup;
    u.kind = su.choice<SpinUp::Kind>("kind",
                                     {{"ramp", SpinUp::Kind::Ramp},
                                      {"table", SpinUp::Kind::Table},
                                      {"exponential", SpinUp::Kind::Exponential}},
                                     SpinUp::Kind::Ramp);
    u.acceleration_rpm_per_s = su.number_or("acceleration_rpm_per_s", kSI, 0.0);
    u.final_rpm = su.number_or("final_rpm", kSI, 0.0);
    u.time_constant_s = su.number_or("time_constant_s", kSI, 0.0);
    u.table_time_s = su.numbers("time_s", kSI, false).value_or(std::vector<double>{});
    u.table_rpm = su.numbers("rpm", kSI, false).value_or(std::vector<double>{});
    su.finish();
  }
  s.finish();
}

void read_air(Section& s, Air& a, Doc& doc) {
  a.standard_air = s.boolean("standard_air").value_or(false);
  a.temperature_C = s.number_or("temperature_C", kSI, a.temperature_C);
  if (auto alt = s.numbers("altitude_m", kSI, true)) a.altitude_m = *alt;
  const char* computed[] = {"ambient_pressure_Pa", "viscosity_Pa_s", "mean_free_path_nm"};
  if (a.standard_air) {
    for (const char* k : computed)
      if (s.has(k))
        doc.fail(doc.line_of(*s.node(k)), s.field(k),
                 "is computed when standard_air = true: remove it or set standard_air = false");
    if (!(a.temperature_C > -100.0 && a.temperature_C < 500.0))
      doc.fail(s.line(), s.field("temperature_C"), "must lie in [-100, 500] C for standard air");
    if (a.altitude_m.empty() || !(a.altitude_m[0] > -4999.0 && a.altitude_m[0] <= 11000.0))
      doc.fail(s.line(), s.field("altitude_m"),
               "must lie in [-4999, 11000] m (standard-atmosphere troposphere)");
    apply_standard_air(a, a.altitude_m[0]);
  } else {
    a.ambient_pressure_Pa = s.number_or("ambient_pressure_Pa", kSI, a.ambient_pressure_Pa);
    a.viscosity_Pa_s = s.number_or("viscosity_Pa_s", kSI, a.viscosity_Pa_s);
    a.mean_free_path_m = s.number_or("mean_free_path_nm", kNM, a.mean_free_path_m);
  }
  a.slip = s.choice<SlipModel>("slip",
                               {{"continuum", SlipModel::Continuum},
                                {"first-order", SlipModel::FirstOrder},
                                {"second-order", SlipModel::SecondOrder},
                                {"fukui-kaneko", SlipModel::FukuiKaneko},
                                {"polynomial", SlipModel::UserPolynomial}},
                               a.slip);
  a.accommodation = s.number_or("accommodation", kSI, a.accommodation);
  a.user_beta = s.number_or("beta", kSI, a.user_beta);
  a.user_gamma = s.number_or("gamma", kSI, a.user_gamma);
  s.finish();
}

void read_suspension(Section& s, Suspension& u) {
  if (!s.present()) s.missing("preload_gf");
  u.preload_N = s.required("preload_gf", kGF);
  u.load_x_m = s.number_or("load_x_mm", kMM, u.load_x_m);
  u.load_y_m = s.number_or("load_y_mm", kMM, u.load_y_m);
  u.pitch_torque_Nm = s.number_or("pitch_torque_uNm", kUNM, 0.0);
  u.roll_torque_Nm = s.number_or("roll_torque_uNm", kUNM, 0.0);
  u.static_pitch_rad = s.number_or("static_pitch_urad", kURAD, 0.0);
  u.static_roll_rad = s.number_or("static_roll_urad", kURAD, 0.0);
  u.use_stiffness = s.boolean("use_stiffness").value_or(false);
  u.vertical_stiffness_N_per_m = s.number_or("vertical_stiffness_N_per_m", kSI, 0.0);
  u.pitch_stiffness_Nm_per_rad = s.number_or("pitch_stiffness_Nm_per_rad", kSI, 0.0);
  u.roll_stiffness_Nm_per_rad = s.number_or("roll_stiffness_Nm_per_rad", kSI, 0.0);
  u.vertical_damping_N_s_per_m = s.number_or("vertical_damping_N_s_per_m", kSI, 0.0);
  u.pitch_damping_Nm_s_per_rad = s.number_or("pitch_damping_Nm_s_per_rad", kSI, 0.0);
  u.roll_damping_Nm_s_per_rad = s.number_or("roll_damping_Nm_s_per_rad", kSI, 0.0);
  u.modal_file = s.string("modal_file").value_or("");
  s.finish();
}

void read_contact(Section& s, Contact& c) {
  c.model = s.choice<ContactModel>("model",
                                   {{"none", ContactModel::None},
                                    {"greenwood-williamson", ContactModel::GreenwoodWilliamson},
                                    {"ceb", ContactModel::ChangEtsionBogy}},
                                   ContactModel::None);
  c.sigma_m = s.number_or("sigma_nm", kNM, 0.0);
  c.density_per_m2 = s.number_or("density_per_um2", kPER_UM2, 0.0);
  c.asperity_radius_m = s.number_or("asperity_radius_nm", kNM, 0.0);
  c.elastic_modulus_Pa = s.number_or("elastic_modulus_GPa", kGPA, 0.0);
  c.poisson_ratio = s.number_or("poisson_ratio", kSI, c.poisson_ratio);
  c.yield_strength_Pa = s.number_or("yield_strength_GPa", kGPA, 0.0);
  c.friction_coefficient = s.number_or("friction_coefficient", kSI, 0.0);
  c.intermolecular = s.boolean("intermolecular").value_or(false);
  c.hamaker_A = s.number_or("hamaker_A_J", kSI, 0.0);
  c.hamaker_B = s.number_or("hamaker_B_J_m6", kSI, 0.0);
  c.electrostatic_potential_V = s.number_or("electrostatic_potential_V", kSI, 0.0);
  s.finish();
}

void read_sections(Section& g, const char* key, std::vector<GridSection>& out) {
  if (auto ts = g.tables(key)) {
    for (auto& t : *ts) {
      GridSection sec;
      sec.end_m = t.required("end_mm", kMM);
      sec.end_index = static_cast<int>(*[&] {
        auto v = t.integer("end_index", 0, 1 << 24);
        if (!v) t.missing("end_index");
        return v;
      }());
      sec.ratio = t.number_or("ratio", kSI, 1.0);
      t.finish();
      out.push_back(sec);
    }
  }
}
void read_regions(Section& g, const char* key, std::vector<RefineRegion>& out) {
  if (auto ts = g.tables(key)) {
    for (auto& t : *ts) {
      RefineRegion r;
      r.lower_m = t.required("lower_mm", kMM);
      r.upper_m = t.required("upper_mm", kMM);
      r.amount = t.required("amount", kSI);
      t.finish();
      out.push_back(r);
    }
  }
}

void read_numerics(Section& s, Numerics& n) {
  GridSpec& g = n.grid;
  g.nx = static_cast<int>(s.integer("nx", 5, 1 << 20).value_or(g.nx));
  g.ny = static_cast<int>(s.integer("ny", 5, 1 << 20).value_or(g.ny));
  n.scheme = s.choice<DiffScheme>("scheme",
                                  {{"upwind", DiffScheme::Upwind},
                                   {"hybrid", DiffScheme::Hybrid},
                                   {"power-law", DiffScheme::PowerLaw},
                                   {"central", DiffScheme::Central},
                                   {"exponential", DiffScheme::Exponential}},
                                  n.scheme);
  n.face_rule = s.choice<FaceRule>(
      "face_rule", {{"mean", FaceRule::Mean}, {"cml", FaceRule::CmlExtremes}}, n.face_rule);
  n.reynolds_tolerance = s.number_or("reynolds_tolerance", kSI, n.reynolds_tolerance);
  n.equilibrium_tolerance = s.number_or("equilibrium_tolerance", kSI, n.equilibrium_tolerance);
  n.multigrid_levels = static_cast<int>(s.integer("multigrid_levels", 0, 30).value_or(0));
  n.compute_stiffness = s.boolean("compute_stiffness").value_or(true);
  Section gs = s.table("grid");
  if (gs.present()) {
    g.geometry_subsamples =
        static_cast<int>(gs.integer("subsamples", 1, 64).value_or(g.geometry_subsamples));
    g.symmetric_y = gs.boolean("symmetric_y").value_or(false);
    g.adapt = gs.choice<int>("adapt", {{"none", 0}, {"first", 1}, {"every", 2}}, 0);
    g.difmax_x = gs.number_or("difmax_x", kSI, g.difmax_x);
    g.decay_x = gs.number_or("decay_x", kSI, g.decay_x);
    g.ipmax_x = gs.choice<int>("x_gradient", {{"sum", 0}, {"max", 1}}, 0);
    g.adapt_mode_x = gs.choice<int>("x_adapt_to", {{"spacing", 0}, {"pressure", 1}}, 1);
    g.difmax_y = gs.number_or("difmax_y", kSI, g.difmax_y);
    g.decay_y = gs.number_or("decay_y", kSI, g.decay_y);
    g.ipmax_y = gs.choice<int>("y_gradient", {{"sum", 0}, {"max", 1}}, 0);
    g.adapt_rule = gs.choice<AdaptRule>(
        "adapt_rule", {{"liftoff", AdaptRule::Liftoff}, {"cml", AdaptRule::Cml}}, AdaptRule::Liftoff);
    read_sections(gs, "x_section", g.x_sections);
    read_sections(gs, "y_section", g.y_sections);
    read_regions(gs, "x_region", g.x_regions);
    read_regions(gs, "y_region", g.y_regions);
    gs.finish();
  }
  s.finish();
}

void read_dynamics(Section& s, Dynamics& d) {
  d.mode = s.choice<Dynamics::Mode>("mode", {{"hybrid", Dynamics::Mode::Hybrid},
                                              {"dynamic", Dynamics::Mode::Dynamic}},
                                    d.mode);
  d.newmark_beta = s.number_or("newmark_beta", kSI, d.newmark_beta);
  d.newmark_gamma = s.number_or("newmark_gamma", kSI, d.newmark_gamma);
  d.start_time_s = s.number_or("start_time_s", kSI, d.start_time_s);
  d.startup_duration_s = s.number_or("startup_duration_s", kSI, d.startup_duration_s);
  d.decay_pitch_rate_rad_per_s =
      s.number_or("decay_pitch_rate_rad_per_s", kSI, d.decay_pitch_rate_rad_per_s);
  d.decay_window_s = s.number_or("decay_window_s", kSI, d.decay_window_s);
  d.after_takeoff_s = s.number_or("after_takeoff_s", kSI, d.after_takeoff_s);
  d.end_time_s = s.number_or("end_time_s", kSI, d.end_time_s);
  d.dt_s = s.number_or("dt_s", kSI, d.dt_s);
  d.adaptive = s.boolean("adaptive").value_or(d.adaptive);
  d.dt_min_s = s.number_or("dt_min_s", kSI, d.dt_min_s);
  d.dt_max_s = s.number_or("dt_max_s", kSI, d.dt_max_s);
  d.error_tolerance_m = s.number_or("error_tolerance_nm", kNM, d.error_tolerance_m);
  d.coupling_tolerance = s.number_or("coupling_tolerance", kSI, d.coupling_tolerance);
  d.max_coupling_iterations = static_cast<int>(
      s.integer("max_coupling_iterations", 1, 1000).value_or(d.max_coupling_iterations));
  d.reynolds_tolerance = s.number_or("reynolds_tolerance", kSI, d.reynolds_tolerance);
  d.qs_speed_step_m_s = s.number_or("qs_speed_step_m_s", kSI, d.qs_speed_step_m_s);
  d.snapshot_interval_s = s.number_or("snapshot_interval_s", kSI, d.snapshot_interval_s);
  d.checkpoint_every =
      static_cast<int>(s.integer("checkpoint_every", 0, 1 << 30).value_or(d.checkpoint_every));
  s.finish();
}

void read_cml_section(Section& s, CmlRunControl& m) {
  m.present = true;
  m.isolv = static_cast<int>(s.integer("isolv", 0, 3).value_or(m.isolv));
  m.ioldg = static_cast<int>(s.integer("ioldg", 0, 1).value_or(0));
  m.isave = static_cast<int>(s.integer("isave", 0, 2).value_or(0));
  m.sort = static_cast<int>(s.integer("sort", -1000000, 1000000).value_or(0));
  m.nx_rounded = static_cast<int>(s.integer("nx_rounded", 0, 1 << 20).value_or(0));
  m.ny_rounded = static_cast<int>(s.integer("ny_rounded", 0, 1 << 20).value_or(0));
  m.output_shear = s.boolean("output_shear").value_or(false);
  m.do_humidity = s.boolean("do_humidity").value_or(false);
  m.humidity_percent = s.number_or("humidity_percent", kSI, 0.0);
  m.crown_inc_m = s.number_or("crown_inc_nm", kNM, 0.0);
  m.camber_inc_m = s.number_or("camber_inc_nm", kNM, 0.0);
  m.twist_inc_m = s.number_or("twist_inc_nm", kNM, 0.0);
  m.taper_length_inc_m = s.number_or("taper_length_inc_um", kUM, 0.0);
  m.taper_angle_inc_rad = s.number_or("taper_angle_inc_rad", kSI, 0.0);
  m.load_inc_N = s.number_or("load_inc_gf", kGF, 0.0);
  m.pitch_torque_inc_Nm = s.number_or("pitch_torque_inc_uNm", kUNM, 0.0);
  m.roll_torque_inc_Nm = s.number_or("roll_torque_inc_uNm", kUNM, 0.0);
  m.recess_inc_m = s.number_or("recess_inc_nm", kNM, 0.0);
  m.iwscale = static_cast<int>(s.integer("iwscale", -1000000, 1000000).value_or(0));
  s.finish();
}

}  // namespace

namespace detail {

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string cur;
  for (char ch : text) {
    if (ch == '\n') {
      if (!cur.empty() && cur.back() == '\r') cur.pop_back();
      lines.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  lines.push_back(cur);
  return lines;
}

}  // namespace detail

Case parse_case_toml(const std::string& text, const std::string& file_label) {
  FieldOrigins origins;
  Doc doc{file_label, detail::split_lines(text), &origins};
  toml::table root = detail::parse_toml(text, file_label);
  Case c;
  c.source_file = file_label;
  Section top(&doc, &root, "");
  {
    std::string stem = std::filesystem::path(file_label).stem().string();
    c.name = top.string("name").value_or(stem.empty() ? std::string("case") : stem);
  }
  Section slider = top.table("slider");
  read_slider(slider, c.slider, doc);
  Section disk = top.table("disk");
  read_disk(disk, c.disk);
  Section air = top.table("air");
  read_air(air, c.air, doc);
  Section susp = top.table("suspension");
  read_suspension(susp, c.suspension);
  Section contact = top.table("contact");
  read_contact(contact, c.contact);
  Section initial = top.table("initial");
  c.initial.fly_height_m = initial.number_or("fly_height_nm", kNM, c.initial.fly_height_m);
  c.initial.pitch_rad = initial.number_or("pitch_urad", kURAD, c.initial.pitch_rad);
  c.initial.roll_rad = initial.number_or("roll_urad", kURAD, c.initial.roll_rad);
  initial.finish();
  c.reference_height_m =
      top.number_or("reference_height_nm", kNM, std::max(c.initial.fly_height_m, 5e-9));
  Section num = top.table("numerics");
  read_numerics(num, c.numerics);
  Section out = top.table("outputs");
  c.outputs.directory = out.string("directory").value_or(c.outputs.directory);
  c.outputs.write_vtk = out.boolean("vtk").value_or(true);
  c.outputs.write_png = out.boolean("png").value_or(true);
  out.finish();
  Section dyn = top.table("dynamics");
  if (dyn.present()) read_dynamics(dyn, c.dynamics);
  Section cml = top.table("cml");
  if (cml.present()) read_cml_section(cml, c.cml);
  top.finish();
  detail::validate_case(c, origins);
  return c;
}

Case read_case_toml(const std::string& path) {
  return parse_case_toml(detail::read_text_file(path), path);
}

// ------------------------------------------------------------------ writing

namespace {

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (unsigned char ch : s) {
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (ch < 0x20 || ch == 0x7F) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04X", ch);
          out += buf;
        } else {
          out += static_cast<char>(ch);
        }
    }
  }
  return out + "\"";
}

std::string fmt(double x, Unit u) {
  const double pre = u.factor == 1.0 ? x : detail::invert_factor(x, u.factor);
  return detail::format_decimal_scaled(pre, u.shift);
}

class Writer {
 public:
  void header(const std::string& h) { os_ << "\n[" << h << "]\n"; }
  void array_header(const std::string& h) { os_ << "\n[[" << h << "]]\n"; }
  void comment(const std::string& c) { os_ << "# " << c << "\n"; }
  void num(const char* key, double x, Unit u, const char* note = nullptr) {
    line(key, fmt(x, u), note);
  }
  void nums(const char* key, const std::vector<double>& v, Unit u, bool scalar_if_one,
            const char* note = nullptr) {
    if (scalar_if_one && v.size() == 1) return num(key, v[0], u, note);
    std::string s = "[";
    for (size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + fmt(v[k], u);
    line(key, s + "]", note);
  }
  void integer(const char* key, long long v, const char* note = nullptr) {
    line(key, std::to_string(v), note);
  }
  void boolean(const char* key, bool v, const char* note = nullptr) {
    line(key, v ? "true" : "false", note);
  }
  void str(const char* key, const std::string& v, const char* note = nullptr) {
    line(key, quote(v), note);
  }
  void raw(const std::string& s) { os_ << s; }
  std::string text() const { return os_.str(); }

 private:
  void line(const char* key, const std::string& value, const char* note) {
    std::string l = std::string(key) + " = " + value;
    if (note) {
      if (l.size() < 40) l += std::string(40 - l.size(), ' ');
      l += std::string("  # ") + note;
    }
    os_ << l << "\n";
  }
  std::ostringstream os_;
};

template <class E>
const char* name_of(E v, const std::vector<std::pair<const char*, E>>& options) {
  for (auto& [n, e] : options)
    if (e == v) return n;
  return options.front().first;
}

}  // namespace

std::string write_case_toml(const Case& c) {
  Writer w;
  w.comment("liftoff case (docs/case-format.md). Units are in the key names.");
  if (!c.source_file.empty()) w.comment("written from " + c.source_file);
  w.str("name", c.name);
  w.num("reference_height_nm", c.reference_height_m, kNM,
        "normalisation height of the Reynolds equation");

  const Slider& s = c.slider;
  w.header("slider");
  w.num("length_mm", s.length_m, kMM);
  w.num("width_mm", s.width_m, kMM);
  w.num("thickness_mm", s.thickness_m, kMM);
  w.num("mass_mg", s.mass_kg, kMG, "0: from the size, density 4300 kg/m^3");
  w.num("pitch_inertia_kg_m2", s.pitch_inertia_kg_m2, kSI, "0: uniform block");
  w.num("roll_inertia_kg_m2", s.roll_inertia_kg_m2, kSI, "0: uniform block");
  if (s.cg_x_m >= 0)
    w.num("cg_x_mm", s.cg_x_m, kMM);
  else
    w.comment("cg_x_mm: geometric centre");
  if (s.cg_y_m >= 0)
    w.num("cg_y_mm", s.cg_y_m, kMM);
  else
    w.comment("cg_y_mm: geometric centre");
  w.num("base_recess_um", s.base_recess_m, kUM);
  w.num("taper_length_um", s.taper_length_m, kUM);
  w.num("taper_angle_rad", s.taper_angle_rad, kSI);
  w.num("crown_nm", s.crown_m, kNM);
  w.num("camber_nm", s.camber_m, kNM);
  w.num("twist_nm", s.twist_m, kNM);
  for (const Rail& r : s.rails) {
    w.array_header("slider.rail");
    w.str("name", r.name);
    if (r.type == RailType::Step) {
      w.str("type", "step");
      w.num("depth_um", r.depth_m, kUM);
    } else {
      w.str("type", "plane");
      w.nums("depths_um", std::vector<double>(r.plane_depth_m.begin(), r.plane_depth_m.end()), kUM,
             false, "at vertices 1, 2, 3");
    }
    std::string v = "vertices_mm = [\n";
    for (const Vec2& p : r.vertices_m) v += "  [" + fmt(p.x, kMM) + ", " + fmt(p.y, kMM) + "],\n";
    w.raw(v + "]\n");
    if (!r.edge_wall.empty()) {
      std::string e = "edge_walls = [";
      for (size_t k = 0; k < r.edge_wall.size(); ++k)
        e += (k ? ", " : "") + std::to_string(r.edge_wall[k]);
      w.raw(e + "]  # wall profile of the edge from vertex k to k+1 (0 = sharp step)\n");
    }
  }
  for (const WallProfile& wp : s.walls) {
    w.array_header("slider.wall");
    w.nums("distance_um", wp.distance_m, kUM, false);
    w.nums("depth_um", wp.depth_m, kUM, false);
  }
  for (const PointOfInterest& p : s.poi) {
    w.array_header("slider.poi");
    w.str("name", p.name);
    w.num("x_mm", p.x_m, kMM);
    w.num("y_mm", p.y_m, kMM);
  }

  const Disk& d = c.disk;
  w.header("disk");
  w.nums("radius_mm", d.radius_m, kMM, true);
  w.nums("skew_deg", d.skew_rad, kDEG, true);
  w.nums("rpm", d.rpm, kSI, true);
  w.header("disk.spinup");
  w.str("kind", name_of<SpinUp::Kind>(d.spinup.kind, {{"ramp", SpinUp::Kind::Ramp},
                                                      {"table", SpinUp::Kind::Table},
                                                      {"exponential", SpinUp::Kind::Exponential}}));
  w.num("acceleration_rpm_per_s", d.spinup.acceleration_rpm_per_s, kSI);
  w.num("final_rpm", d.spinup.final_rpm, kSI);
  w.num("time_constant_s", d.spinup.time_constant_s, kSI);
  w.nums("time_s", d.spinup.table_time_s, kSI, false);
  w.nums("rpm", d.spinup.table_rpm, kSI, false);

  const Air& a = c.air;
  w.header("air");
  w.boolean("standard_air", a.standard_air);
  w.num("temperature_C", a.temperature_C, kSI);
  w.nums("altitude_m", a.altitude_m, kSI, true);
  if (a.standard_air) {
    w.comment("computed by standard_air: ambient_pressure_Pa = " + fmt(a.ambient_pressure_Pa, kSI) +
              ", viscosity_Pa_s = " + fmt(a.viscosity_Pa_s, kSI) +
              ", mean_free_path_nm = " + fmt(a.mean_free_path_m, kNM));
  } else {
    w.num("ambient_pressure_Pa", a.ambient_pressure_Pa, kSI);
    w.num("viscosity_Pa_s", a.viscosity_Pa_s, kSI);
    w.num("mean_free_path_nm", a.mean_free_path_m, kNM);
  }
  w.str("slip", name_of<SlipModel>(a.slip, {{"continuum", SlipModel::Continuum},
                                            {"first-order", SlipModel::FirstOrder},
                                            {"second-order", SlipModel::SecondOrder},
                                            {"fukui-kaneko", SlipModel::FukuiKaneko},
                                            {"polynomial", SlipModel::UserPolynomial}}));
  w.num("accommodation", a.accommodation, kSI);
  w.num("beta", a.user_beta, kSI, "polynomial slip: Q = 1 + beta Kn + gamma Kn^2");
  w.num("gamma", a.user_gamma, kSI);

  const Suspension& u = c.suspension;
  w.header("suspension");
  w.num("preload_gf", u.preload_N, kGF);
  if (u.load_x_m >= 0)
    w.num("load_x_mm", u.load_x_m, kMM);
  else
    w.comment("load_x_mm: geometric centre");
  if (u.load_y_m >= 0)
    w.num("load_y_mm", u.load_y_m, kMM);
  else
    w.comment("load_y_mm: geometric centre");
  w.num("pitch_torque_uNm", u.pitch_torque_Nm, kUNM);
  w.num("roll_torque_uNm", u.roll_torque_Nm, kUNM);
  w.num("static_pitch_urad", u.static_pitch_rad, kURAD);
  w.num("static_roll_urad", u.static_roll_rad, kURAD);
  w.boolean("use_stiffness", u.use_stiffness);
  w.num("vertical_stiffness_N_per_m", u.vertical_stiffness_N_per_m, kSI);
  w.num("pitch_stiffness_Nm_per_rad", u.pitch_stiffness_Nm_per_rad, kSI);
  w.num("roll_stiffness_Nm_per_rad", u.roll_stiffness_Nm_per_rad, kSI);
  w.num("vertical_damping_N_s_per_m", u.vertical_damping_N_s_per_m, kSI);
  w.num("pitch_damping_Nm_s_per_rad", u.pitch_damping_Nm_s_per_rad, kSI);
  w.num("roll_damping_Nm_s_per_rad", u.roll_damping_Nm_s_per_rad, kSI);
  if (!u.modal_file.empty()) w.str("modal_file", u.modal_file);

  const Contact& ct = c.contact;
  w.header("contact");
  w.str("model", name_of<ContactModel>(ct.model,
                                       {{"none", ContactModel::None},
                                        {"greenwood-williamson", ContactModel::GreenwoodWilliamson},
                                        {"ceb", ContactModel::ChangEtsionBogy}}));
  w.num("sigma_nm", ct.sigma_m, kNM);
  w.num("density_per_um2", ct.density_per_m2, kPER_UM2);
  w.num("asperity_radius_nm", ct.asperity_radius_m, kNM);
  w.num("elastic_modulus_GPa", ct.elastic_modulus_Pa, kGPA);
  w.num("poisson_ratio", ct.poisson_ratio, kSI);
  w.num("yield_strength_GPa", ct.yield_strength_Pa, kGPA);
  w.num("friction_coefficient", ct.friction_coefficient, kSI);
  w.boolean("intermolecular", ct.intermolecular, "not modelled: liftoff refuses to run with it on");
  w.num("hamaker_A_J", ct.hamaker_A, kSI);
  w.num("hamaker_B_J_m6", ct.hamaker_B, kSI);
  w.num("electrostatic_potential_V", ct.electrostatic_potential_V, kSI);

  w.header("initial");
  w.num("fly_height_nm", c.initial.fly_height_m, kNM);
  w.num("pitch_urad", c.initial.pitch_rad, kURAD);
  w.num("roll_urad", c.initial.roll_rad, kURAD);

  const Numerics& n = c.numerics;
  const GridSpec& g = n.grid;
  w.header("numerics");
  w.integer("nx", g.nx);
  w.integer("ny", g.ny);
  w.str("scheme", name_of<DiffScheme>(n.scheme, {{"upwind", DiffScheme::Upwind},
                                                 {"hybrid", DiffScheme::Hybrid},
                                                 {"power-law", DiffScheme::PowerLaw},
                                                 {"central", DiffScheme::Central},
                                                 {"exponential", DiffScheme::Exponential}}));
  w.str("face_rule",
        name_of<FaceRule>(n.face_rule, {{"mean", FaceRule::Mean}, {"cml", FaceRule::CmlExtremes}}));
  w.num("reynolds_tolerance", n.reynolds_tolerance, kSI);
  w.num("equilibrium_tolerance", n.equilibrium_tolerance, kSI);
  w.integer("multigrid_levels", n.multigrid_levels, "0: as many as the grid allows");
  w.boolean("compute_stiffness", n.compute_stiffness);
  w.header("numerics.grid");
  w.integer("subsamples", g.geometry_subsamples);
  w.boolean("symmetric_y", g.symmetric_y);
  w.str("adapt", g.adapt == 0 ? "none" : g.adapt == 1 ? "first" : "every");
  w.num("difmax_x", g.difmax_x, kSI);
  w.num("decay_x", g.decay_x, kSI);
  w.str("x_gradient", g.ipmax_x == 1 ? "max" : "sum");
  w.str("x_adapt_to", g.adapt_mode_x == 0 ? "spacing" : "pressure");
  w.num("difmax_y", g.difmax_y, kSI);
  w.num("decay_y", g.decay_y, kSI);
  w.str("y_gradient", g.ipmax_y == 1 ? "max" : "sum");
  w.str("adapt_rule", g.adapt_rule == AdaptRule::Cml ? "cml" : "liftoff");
  auto sections = [&](const char* key, const std::vector<GridSection>& v) {
    for (const GridSection& sec : v) {
      w.array_header(std::string("numerics.grid.") + key);
      w.num("end_mm", sec.end_m, kMM);
      w.integer("end_index", sec.end_index, "0-based index of the section's last node");
      w.num("ratio", sec.ratio, kSI);
    }
  };
  sections("x_section", g.x_sections);
  sections("y_section", g.y_sections);
  auto regions = [&](const char* key, const std::vector<RefineRegion>& v) {
    for (const RefineRegion& r : v) {
      w.array_header(std::string("numerics.grid.") + key);
      w.num("lower_mm", r.lower_m, kMM);
      w.num("upper_mm", r.upper_m, kMM);
      w.num("amount", r.amount, kSI);
    }
  };
  regions("x_region", g.x_regions);
  regions("y_region", g.y_regions);

  w.header("outputs");
  w.str("directory", c.outputs.directory);
  w.boolean("vtk", c.outputs.write_vtk);
  w.boolean("png", c.outputs.write_png);

  const Dynamics& dy = c.dynamics;
  w.header("dynamics");
  w.str("mode", dy.mode == Dynamics::Mode::Hybrid ? "hybrid" : "dynamic");
  w.num("newmark_beta", dy.newmark_beta, kSI);
  w.num("newmark_gamma", dy.newmark_gamma, kSI);
  w.num("start_time_s", dy.start_time_s, kSI);
  w.num("startup_duration_s", dy.startup_duration_s, kSI);
  w.num("decay_pitch_rate_rad_per_s", dy.decay_pitch_rate_rad_per_s, kSI);
  w.num("decay_window_s", dy.decay_window_s, kSI);
  w.num("after_takeoff_s", dy.after_takeoff_s, kSI);
  w.num("end_time_s", dy.end_time_s, kSI);
  w.num("dt_s", dy.dt_s, kSI);
  w.boolean("adaptive", dy.adaptive);
  w.num("dt_min_s", dy.dt_min_s, kSI);
  w.num("dt_max_s", dy.dt_max_s, kSI);
  w.num("error_tolerance_nm", dy.error_tolerance_m, kNM);
  w.num("coupling_tolerance", dy.coupling_tolerance, kSI);
  w.integer("max_coupling_iterations", dy.max_coupling_iterations);
  w.num("reynolds_tolerance", dy.reynolds_tolerance, kSI);
  w.num("qs_speed_step_m_s", dy.qs_speed_step_m_s, kSI);
  w.num("snapshot_interval_s", dy.snapshot_interval_s, kSI);
  w.integer("checkpoint_every", dy.checkpoint_every);

  if (c.cml.present) {
    const CmlRunControl& m = c.cml;
    w.header("cml");
    w.comment("CML Air run.dat values without another place (docs/cml-compatibility.md)");
    w.integer("isolv", m.isolv, "0 fixed attitude, 1 equilibrium, 2 geometry, 3 gap extrapolation");
    w.integer("ioldg", m.ioldg);
    w.integer("isave", m.isave);
    w.integer("sort", m.sort);
    w.integer("nx_rounded", m.nx_rounded, "CML's own grid size; liftoff uses numerics.nx");
    w.integer("ny_rounded", m.ny_rounded);
    w.boolean("output_shear", m.output_shear);
    w.boolean("do_humidity", m.do_humidity);
    w.num("humidity_percent", m.humidity_percent, kSI);
    w.num("crown_inc_nm", m.crown_inc_m, kNM);
    w.num("camber_inc_nm", m.camber_inc_m, kNM);
    w.num("twist_inc_nm", m.twist_inc_m, kNM);
    w.num("taper_length_inc_um", m.taper_length_inc_m, kUM);
    w.num("taper_angle_inc_rad", m.taper_angle_inc_rad, kSI);
    w.num("load_inc_gf", m.load_inc_N, kGF);
    w.num("pitch_torque_inc_uNm", m.pitch_torque_inc_Nm, kUNM);
    w.num("roll_torque_inc_uNm", m.roll_torque_inc_Nm, kUNM);
    w.num("recess_inc_nm", m.recess_inc_m, kNM);
    w.integer("iwscale", m.iwscale);
  }
  return w.text();
}

}  // namespace liftoff
