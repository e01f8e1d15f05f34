// Sweeps and Monte Carlo studies (solver/sweep.hpp, docs/sweep.md).
#include "solver/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/sweep_internal.hpp"
#include "solver/takeoff.hpp"
#include "solver/takeoff_qs.hpp"

namespace liftoff {

namespace {

using detail::kCmdLine;
using detail::split;
using detail::to_number;
using detail::trim;

bool valid_name(const std::string& n) {
  if (n.empty()) return false;
  for (char ch : n)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' || ch == '[' || ch == ']' ||
          ch == '-'))
      return false;
  return true;
}

std::pair<std::string, std::string> split_assignment(const std::string& text, const char* opt) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError(kCmdLine, 0, std::string(opt) + " " + text, "expected NAME=VALUES, got '" + text + "'");
  const std::string name = trim(text.substr(0, eq)), rhs = trim(text.substr(eq + 1));
  if (!valid_name(name))
    throw InputError(kCmdLine, 0, std::string(opt) + " " + text, "bad field name '" + name + "'");
  if (rhs.empty()) throw InputError(kCmdLine, 0, std::string(opt) + " " + text, "no values after '='");
  return {name, rhs};
}

}  // namespace

// ------------------------------------------------------------------ spec

std::string resolve_field_path(const std::string& name) {
  static const std::map<std::string, std::string> kShort = {
      {"crown_nm", "slider.crown_nm"},           {"camber_nm", "slider.camber_nm"},
      {"twist_nm", "slider.twist_nm"},           {"taper_angle_rad", "slider.taper_angle_rad"},
      {"sigma_nm", "contact.sigma_nm"},          {"friction_coefficient", "contact.friction_coefficient"},
  };
  auto it = kShort.find(name);
  return it == kShort.end() ? name : it->second;
}

std::string format_value(double x) {
  char b[40];
  int p = 1;
  for (; p < 17; ++p) {
    std::snprintf(b, sizeof b, "%.*g", p, x);
    if (std::strtod(b, nullptr) == x) break;
  }
  // at least the integer digits, so that 10 prints as "10", not "1e+01"
  if (x != 0.0 && std::isfinite(x)) {
    const int int_digits = static_cast<int>(std::floor(std::log10(std::fabs(x)))) + 1;
    p = std::min(17, std::max(p, int_digits));
  }
  std::snprintf(b, sizeof b, "%.*g", p, x);
  return b;
}

SweepAxis parse_set_spec(const std::string& text) {
  auto [name, rhs] = split_assignment(text, "--set");
  const std::string field = "--set " + text;
  SweepAxis a;
  a.name = name;
  a.path = resolve_field_path(name);
  if (rhs.find(':') != std::string::npos) {
    const auto parts = split(rhs, ':');
    if (parts.size() != 3)
      throw InputError(kCmdLine, 0, field, "a range is lo:hi:step, got '" + rhs + "'");
    double v[3];
    for (int k = 0; k < 3; ++k) {
      auto x = to_number(parts[k]);
      if (!x) throw InputError(kCmdLine, 0, field, "not a number: '" + parts[k] + "'");
      v[k] = *x;
    }
    const double lo = v[0], hi = v[1], step = v[2];
    if (!(step != 0.0) || (hi - lo) / step < 0.0)
      throw InputError(kCmdLine, 0, field,
                       "step " + parts[2] + " does not lead from " + parts[0] + " to " + parts[1]);
    const double span = (hi - lo) / step;
    if (span > 1e6) throw InputError(kCmdLine, 0, field, "more than a million values");
    // inclusive: a range whose end is within 1e-9 steps of hi ends at hi exactly
    const long n = static_cast<long>(std::floor(span + 1e-9)) + 1;
    for (long k = 0; k < n; ++k) {
      double x = lo + static_cast<double>(k) * step;
      if (std::fabs(x - hi) <= 1e-9 * std::fabs(step)) x = hi;
      // rounding noise of lo + k step (0.005 + 5 * 0.005 = 0.030000000000000002): the value at
      // 12 significant digits relative to the step is what the user meant
      const double scale = std::pow(10.0, std::floor(std::log10(std::fabs(step))) - 9);
      x = std::round(x / scale) * scale;
      char b[40];
      std::snprintf(b, sizeof b, "%.15g", x);
      a.values.push_back(format_value(std::strtod(b, nullptr)));
    }
    return a;
  }
  for (const std::string& item : split(rhs, ',')) {
    if (item.empty()) throw InputError(kCmdLine, 0, field, "empty value in the list '" + rhs + "'");
    auto x = to_number(item);
    a.values.push_back(x ? format_value(*x) : item);
  }
  return a;
}

SweepDistribution parse_vary_spec(const std::string& text) {
  auto [name, rhs] = split_assignment(text, "--vary");
  const std::string field = "--vary " + text;
  SweepDistribution d;
  d.name = name;
  d.path = resolve_field_path(name);
  d.text = text;
  const size_t open = rhs.find('(');
  if (open == std::string::npos || rhs.back() != ')')
    throw InputError(kCmdLine, 0, field, "expected normal(mean,std) or uniform(lo,hi), got '" + rhs + "'");
  const std::string kind = trim(rhs.substr(0, open));
  const auto args = split(rhs.substr(open + 1, rhs.size() - open - 2), ',');
  if (kind == "normal")
    d.kind = SweepDistribution::Kind::Normal;
  else if (kind == "uniform")
    d.kind = SweepDistribution::Kind::Uniform;
  else
    throw InputError(kCmdLine, 0, field, "unknown distribution '" + kind + "' (normal or uniform)");
  if (args.size() != 2) throw InputError(kCmdLine, 0, field, kind + " takes two numbers, got '" + rhs + "'");
  auto a = to_number(args[0]), b = to_number(args[1]);
  if (!a || !b) throw InputError(kCmdLine, 0, field, "not a number in '" + rhs + "'");
  d.a = *a;
  d.b = *b;
  if (d.kind == SweepDistribution::Kind::Normal && !(d.b >= 0.0))
    throw InputError(kCmdLine, 0, field, "the standard deviation must be >= 0, got " + args[1]);
  if (d.kind == SweepDistribution::Kind::Uniform && !(d.b >= d.a))
    throw InputError(kCmdLine, 0, field, "uniform(lo,hi) needs lo <= hi, got '" + rhs + "'");
  return d;
}

std::vector<std::string> sweep_columns(const SweepSpec& spec) {
  std::vector<std::string> c;
  for (const auto& a : spec.axes) c.push_back(a.name);
  for (const auto& d : spec.vary) c.push_back(d.name);
  return c;
}

std::vector<std::string> sweep_paths(const SweepSpec& spec) {
  std::vector<std::string> c;
  for (const auto& a : spec.axes) c.push_back(a.path);
  for (const auto& d : spec.vary) c.push_back(d.path);
  return c;
}

std::vector<std::vector<std::string>> sweep_points(const SweepSpec& spec) {
  {
    std::set<std::string> seen;
    for (const std::string& p : sweep_paths(spec))
      if (!seen.insert(p).second)
        throw InputError(kCmdLine, 0, p, "the field is given twice (--set / --vary)");
  }
  std::vector<std::vector<std::string>> pts;
  if (spec.monte_carlo_samples > 0 || !spec.vary.empty()) {
    if (!spec.axes.empty())
      throw InputError(kCmdLine, 0, "--set", "a Monte Carlo study takes --vary only, not --set");
    if (spec.vary.empty()) throw InputError(kCmdLine, 0, "--vary", "--monte-carlo needs at least one --vary");
    if (spec.monte_carlo_samples <= 0)
      throw InputError(kCmdLine, 0, "--monte-carlo", "--vary needs --monte-carlo N with N >= 1");
    Xoshiro256 rng(spec.seed);
    for (int k = 0; k < spec.monte_carlo_samples; ++k) {
      std::vector<std::string> row;
      for (const auto& d : spec.vary) {
        const double x = d.kind == SweepDistribution::Kind::Normal ? d.a + d.b * rng.normal()
                                                                    : d.a + (d.b - d.a) * rng.uniform01();
        // 10 significant digits: the text is what is applied and stored
        char b[40];
        std::snprintf(b, sizeof b, "%.10g", x);
        row.push_back(format_value(std::strtod(b, nullptr)));
      }
      pts.push_back(row);
    }
    return pts;
  }
  if (spec.axes.empty()) throw InputError(kCmdLine, 0, "--set", "nothing to sweep: give --set or --vary");
  if (spec.zip) {
    const size_t n = spec.axes[0].values.size();
    for (const auto& a : spec.axes)
      if (a.values.size() != n)
        throw InputError(kCmdLine, 0, "--zip",
                         "zipped --set lists must have equal lengths: " + spec.axes[0].name + " has " +
                             std::to_string(n) + " values, " + a.name + " has " + std::to_string(a.values.size()));
    for (size_t k = 0; k < n; ++k) {
      std::vector<std::string> row;
      for (const auto& a : spec.axes) row.push_back(a.values[k]);
      pts.push_back(row);
    }
    return pts;
  }
  size_t total = 1;
  for (const auto& a : spec.axes) {
    total *= a.values.size();
    if (total > 10000000) throw InputError(kCmdLine, 0, "--set", "more than 10 million grid points");
  }
  for (size_t k = 0; k < total; ++k) {
    std::vector<std::string> row(spec.axes.size());
    size_t rest = k;
    for (size_t j = spec.axes.size(); j-- > 0;) {
      const size_t m = spec.axes[j].values.size();
      row[j] = spec.axes[j].values[rest % m];
      rest /= m;
    }
    pts.push_back(row);
  }
  return pts;
}

nlohmann::json spec_json(const SweepSpec& spec) {
  nlohmann::json j;
  j["axes"] = nlohmann::json::array();
  for (const auto& a : spec.axes) j["axes"].push_back({{"name", a.name}, {"path", a.path}, {"values", a.values}});
  j["zip"] = spec.zip;
  j["vary"] = nlohmann::json::array();
  for (const auto& d : spec.vary)
    j["vary"].push_back({{"name", d.name},
                         {"path", d.path},
                         {"distribution", d.kind == SweepDistribution::Kind::Normal ? "normal" : "uniform"},
                         {"a", d.a},
                         {"b", d.b}});
  j["monte_carlo_samples"] = spec.monte_carlo_samples;
  j["seed"] = spec.seed;
  j["mode"] = spec.dynamic ? "dynamic" : "quasi-static";
  j["criterion"] = spec.criterion;
  j["steps"] = spec.steps;
  j["max_speed_m_s"] = spec.max_speed_m_s;
  j["case_digest"] = spec.case_digest;
  return j;
}

// ------------------------------------------------------------------ points

nlohmann::json point_result_json(const SweepPointResult& r) {
  nlohmann::json j;
  j["index"] = r.index;
  j["status"] = r.status;
  if (!r.message.empty()) j["message"] = r.message;
  const bool ok = r.status == "ok";
  j["take_off_velocity_m_s"] = ok ? nlohmann::json(r.take_off_velocity_m_s) : nlohmann::json();
  j["take_off_rpm"] = ok ? nlohmann::json(r.take_off_rpm) : nlohmann::json();
  j["take_off_fly_height_nm"] = ok ? nlohmann::json(r.take_off_fly_height_m * 1e9) : nlohmann::json();
  j["max_te_fly_height_startup_nm"] =
      r.max_te_fly_height_startup_m >= 0 ? nlohmann::json(r.max_te_fly_height_startup_m * 1e9) : nlohmann::json();
  j["min_te_fly_height_nm"] = r.min_te_fly_height_m >= 0 ? nlohmann::json(r.min_te_fly_height_m * 1e9) : nlohmann::json();
  j["min_te_fly_height_speed_m_s"] =
      r.min_te_fly_height_speed_m_s >= 0 ? nlohmann::json(r.min_te_fly_height_speed_m_s) : nlohmann::json();
  j["wall_time_s"] = r.wall_time_s;
  if (!r.history.is_null()) j["history"] = r.history;
  return j;
}

SweepPointResult point_result_from_json(const nlohmann::json& j) {
  SweepPointResult r;
  r.index = j.at("index").get<int>();
  r.status = j.at("status").get<std::string>();
  if (j.contains("message")) r.message = j["message"].get<std::string>();
  auto num = [&](const char* k, double scale, double def) {
    return j.contains(k) && j[k].is_number() ? j[k].get<double>() * scale : def;
  };
  r.take_off_velocity_m_s = num("take_off_velocity_m_s", 1.0, 0.0);
  r.take_off_rpm = num("take_off_rpm", 1.0, 0.0);
  r.take_off_fly_height_m = num("take_off_fly_height_nm", 1e-9, 0.0);
  r.max_te_fly_height_startup_m = num("max_te_fly_height_startup_nm", 1e-9, -1.0);
  r.min_te_fly_height_m = num("min_te_fly_height_nm", 1e-9, -1.0);
  r.min_te_fly_height_speed_m_s = num("min_te_fly_height_speed_m_s", 1.0, -1.0);
  r.wall_time_s = num("wall_time_s", 1.0, 0.0);
  if (j.contains("history")) r.history = j["history"];
  return r;
}

namespace {

/// The dynamic start-up phase of a take-off run, for overlaid plots: at most `max_rows` rows
/// (every k-th, the last kept), time in ms, TE fly height in nm, pitch change from rest in urad.
nlohmann::json startup_history(const TakeoffRunResult& t, size_t max_rows = 400) {
  std::vector<const HistoryRow*> rows;
  for (const auto& h : t.history)
    if (h.phase == 0) rows.push_back(&h);
  nlohmann::json j = {{"time_ms", nlohmann::json::array()},
                      {"disk_rpm", nlohmann::json::array()},
                      {"te_fly_height_nm", nlohmann::json::array()},
                      {"pitch_change_urad", nlohmann::json::array()}};
  if (rows.empty()) return j;
  const size_t stride = (rows.size() + max_rows - 1) / max_rows;
  std::vector<size_t> keep;
  for (size_t k = 0; k < rows.size(); k += stride) keep.push_back(k);
  if (keep.back() != rows.size() - 1) keep.push_back(rows.size() - 1);
  for (size_t k : keep) {
    const HistoryRow& h = *rows[k];
    j["time_ms"].push_back(h.time_s * 1e3);
    j["disk_rpm"].push_back(h.disk_rpm);
    j["te_fly_height_nm"].push_back(h.te_fly_height_m * 1e9);
    j["pitch_change_urad"].push_back((h.pitch_rad - t.at_rest.pitch_rad) * 1e6);
  }
  return j;
}

SweepPointResult dynamic_point(const Case& c, const SweepSpec& spec) {
  SweepPointResult r;
  TakeoffRunOptions o;  // no output folder: nothing written
  o.write_snapshots = false;
  o.criterion = spec.criterion;
  const TakeoffRunResult t = run_takeoff(c, o);
  if (t.found) {
    r.status = "ok";
    r.take_off_velocity_m_s = t.take_off_velocity_m_s;
    r.take_off_rpm = t.take_off_rpm;
    r.take_off_fly_height_m = t.take_off_fly_height_m;
  } else {
    r.status = t.completed ? "no-take-off" : "failed";
    r.message = t.message;
  }
  if (!t.history.empty()) {
    r.max_te_fly_height_startup_m = t.max_te_fly_height_startup_m;
    if (t.min_te_fly_height_m > 0.0) {
      r.min_te_fly_height_m = t.min_te_fly_height_m;
      r.min_te_fly_height_speed_m_s = t.min_te_fly_height_speed_m_s;
    }
    r.history = startup_history(t);
  }
  return r;
}

}  // namespace

SweepPointResult compute_sweep_point(const Case& c, const SweepSpec& spec) {
  SweepPointResult r;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (spec.dynamic) {
      r = dynamic_point(c, spec);
      r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return r;
    }
    TakeoffOptions o;
    o.criterion = spec.criterion;
    o.steps = spec.steps;
    o.max_speed_m_s = spec.max_speed_m_s;
    o.attitude.compute_stiffness = false;
    const TakeoffResult t = quasi_static_takeoff(c, o);
    if (t.found) {
      r.status = "ok";
      r.take_off_velocity_m_s = t.take_off_velocity_m_s;
      r.take_off_rpm = t.take_off_rpm;
      r.take_off_fly_height_m = t.take_off_fly_height_m;
    } else {
      // "no-take-off": every steady solve converged and the slider stayed in contact (or was
      // already flying); a solve that did not converge is a failure of the point
      bool all_converged = !t.sweep.empty();
      for (const auto& p : t.sweep) all_converged = all_converged && p.eq.converged;
      r.status = all_converged ? "no-take-off" : "failed";
      r.message = t.message;
    }
  } catch (const std::exception& e) {
    r.status = "failed";
    r.message = e.what();
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

// ------------------------------------------------------------------ the table

std::string fnv1a_hex(const std::string& text) {
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(fnv1a(text.data(), text.size())));
  return b;
}

namespace {
/// The case's TOML without the "written from" line: the digest does not depend on where the
/// case file lives, only on what it says.
std::string case_digest(const Case& c) {
  Case d = c;
  d.source_file.clear();
  return fnv1a_hex(write_case_toml(d));
}
}  // namespace

SweepRun::SweepRun(SweepSpec spec, const Case& base, std::string dir, Resume resume)
    : spec_(std::move(spec)), base_(base), dir_(std::move(dir)) {
  spec_.case_digest = case_digest(base_);
  columns_ = sweep_columns(spec_);
  paths_ = sweep_paths(spec_);
  points_ = sweep_points(spec_);
  results_.resize(points_.size());
  for (size_t k = 0; k < results_.size(); ++k) results_[k].index = static_cast<int>(k);
  if (resume == Resume::Worker) return;
  std::filesystem::create_directories(dir_);
  const bool exists = std::filesystem::exists(json_path());
  if (resume == Resume::Require && !exists)
    throw InputError(kCmdLine, 0, "--resume", "nothing to resume: '" + json_path() + "' does not exist");
  if (!exists || resume == Resume::Fresh) return;
  nlohmann::json old;
  {
    std::ifstream f(json_path());
    try {
      f >> old;
    } catch (const std::exception& e) {
      throw InputError(json_path(), 0, "", std::string("cannot resume: not a readable sweep table (") + e.what() +
                                               "); remove it or run with --fresh");
    }
  }
  const nlohmann::json now = spec_json(spec_);
  if (!old.contains("spec") || old["spec"] != now) {
    std::string what = "a different sweep";
    if (old.contains("spec")) {
      for (auto it = now.begin(); it != now.end(); ++it)
        if (!old["spec"].contains(it.key()) || old["spec"][it.key()] != it.value()) {
          what = "a sweep with a different '" + it.key() + "'" +
                 (it.key() == "case_digest" ? " (the case or its --nx/--ny changed)" : "");
          break;
        }
    }
    throw InputError(json_path(), 0, "spec",
                     "this folder holds " + what + "; refusing to resume it with this spec. Use another -o "
                     "folder, or --fresh to discard the old results");
  }
  for (const auto& p : old.value("points", nlohmann::json::array())) {
    if (!p.contains("status") || p["status"] == "pending") continue;
    SweepPointResult r = point_result_from_json(p);
    if (r.index < 0 || r.index >= static_cast<int>(results_.size())) continue;
    results_[r.index] = r;
    ++resumed_;
  }
}

std::vector<int> SweepRun::pending() const {
  std::vector<int> p;
  for (const auto& r : results_)
    if (r.status == "pending") p.push_back(r.index);
  return p;
}

Case SweepRun::case_for(int i) const {
  LIFTOFF_REQUIRE(i >= 0 && i < static_cast<int>(points_.size()), "point index in range");
  std::vector<std::string> labels;
  for (const auto& c : columns_) labels.push_back((spec_.vary.empty() ? "--set " : "--vary ") + c);
  return set_case_fields(base_, paths_, points_[i], labels);
}

void SweepRun::record(const SweepPointResult& r) {
  LIFTOFF_REQUIRE(r.index >= 0 && r.index < static_cast<int>(results_.size()), "result of a point of the sweep");
  results_[r.index] = r;
  write();
}

nlohmann::json SweepRun::table_json() const {
  nlohmann::json j;
  j["format"] = "liftoff-sweep-1";
  j["spec"] = spec_json(spec_);
  j["case"] = base_.source_file;
  j["columns"] = columns_;
  j["points"] = nlohmann::json::array();
  int done = 0;
  for (size_t k = 0; k < results_.size(); ++k) {
    nlohmann::json p = point_result_json(results_[k]);
    nlohmann::json vals;
    for (size_t c = 0; c < columns_.size(); ++c) {
      auto x = to_number(points_[k][c]);
      vals[columns_[c]] = x ? nlohmann::json(*x) : nlohmann::json(points_[k][c]);
    }
    p["values"] = vals;
    j["points"].push_back(p);
    if (results_[k].status != "pending") ++done;
  }
  j["finished_points"] = done;
  j["complete"] = done == static_cast<int>(results_.size());
  if (done > 0) j["statistics"] = sweep_statistics(*this);
  return j;
}

void SweepRun::write() const {
  write_file_atomic(json_path(), table_json().dump(1) + "\n");
  std::ostringstream csv;
  for (const auto& c : columns_) csv << c << ",";
  csv << "take_off_velocity_m_s,take_off_fly_height_nm,status,wall_time_s,take_off_rpm,"
         "max_te_fly_height_startup_nm,min_te_fly_height_nm,min_te_fly_height_speed_m_s,point\n";
  char b[200];
  for (size_t k = 0; k < results_.size(); ++k) {
    const auto& r = results_[k];
    if (r.status == "pending") continue;
    for (const auto& v : points_[k]) {
      const bool needs_quotes = v.find_first_of(",\"") != std::string::npos;
      csv << (needs_quotes ? "\"" + v + "\"" : v) << ",";
    }
    if (r.status == "ok")
      std::snprintf(b, sizeof b, "%.9g,%.9g,", r.take_off_velocity_m_s, r.take_off_fly_height_m * 1e9);
    else
      std::snprintf(b, sizeof b, ",,");
    csv << b << r.status << ",";
    std::snprintf(b, sizeof b, "%.4g,", r.wall_time_s);
    csv << b;
    if (r.status == "ok") {
      std::snprintf(b, sizeof b, "%.9g", r.take_off_rpm);
      csv << b;
    }
    csv << ",";
    for (double v : {r.max_te_fly_height_startup_m * 1e9, r.min_te_fly_height_m * 1e9, r.min_te_fly_height_speed_m_s}) {
      if (v >= 0) {
        std::snprintf(b, sizeof b, "%.9g", v);
        csv << b;
      }
      csv << ",";
    }
    csv << k << "\n";
  }
  write_file_atomic(csv_path(), csv.str());
}

void run_sweep_serial(SweepRun& run, const SweepPointFunction& f) {
  for (int i : run.pending()) {
    SweepPointResult r;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      r = f(run.case_for(i), i);
    } catch (const std::exception& e) {
      r.status = "failed";
      r.message = e.what();
      r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    r.index = i;
    run.record(r);
  }
}

// ------------------------------------------------------------------ statistics

SampleStats sample_stats(std::vector<double> v) {
  SampleStats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / s.n;
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : 0.0;
  auto pct = [&](double p) {
    const double h = (s.n - 1) * p;
    const size_t lo = static_cast<size_t>(std::floor(h));
    const size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  s.p5 = pct(0.05);
  s.p50 = pct(0.5);
  s.p95 = pct(0.95);
  s.min = v.front();
  s.max = v.back();
  return s;
}

Sensitivity linear_sensitivity(const std::vector<double>& x, const std::vector<double>& y) {
  Sensitivity s;
  const size_t n = std::min(x.size(), y.size());
  if (n < 2) return s;
  double mx = 0, my = 0;
  for (size_t k = 0; k < n; ++k) mx += x[k], my += y[k];
  mx /= n;
  my /= n;
  double sxx = 0, syy = 0, sxy = 0;
  for (size_t k = 0; k < n; ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    syy += (y[k] - my) * (y[k] - my);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  if (sxx > 0) s.slope = sxy / sxx;
  s.intercept = my - s.slope * mx;
  if (sxx > 0 && syy > 0) s.correlation = sxy / std::sqrt(sxx * syy);
  return s;
}

nlohmann::json sweep_statistics(const SweepRun& run) {
  std::vector<double> tov, fh;
  std::vector<std::vector<double>> cols(run.columns().size());
  std::vector<bool> numeric(run.columns().size(), true);
  int failed = 0, no_take_off = 0;
  for (size_t k = 0; k < run.results().size(); ++k) {
    const auto& r = run.results()[k];
    if (r.status == "failed") ++failed;
    if (r.status == "no-take-off") ++no_take_off;
    if (r.status != "ok") continue;
    tov.push_back(r.take_off_velocity_m_s);
    fh.push_back(r.take_off_fly_height_m * 1e9);
    for (size_t c = 0; c < cols.size(); ++c) {
      auto x = to_number(run.points()[k][c]);
      if (x)
        cols[c].push_back(*x);
      else
        numeric[c] = false;
    }
  }
  auto stats = [](const std::vector<double>& v) {
    const SampleStats s = sample_stats(v);
    return nlohmann::json{{"n", s.n},     {"mean", s.mean}, {"std", s.std}, {"p5", s.p5},
                          {"p50", s.p50}, {"p95", s.p95},   {"min", s.min}, {"max", s.max}};
  };
  nlohmann::json j;
  j["ok_points"] = tov.size();
  j["failed_points"] = failed;
  j["no_take_off_points"] = no_take_off;
  j["take_off_velocity_m_s"] = stats(tov);
  j["take_off_fly_height_nm"] = stats(fh);
  nlohmann::json sens = nlohmann::json::object();
  for (size_t c = 0; c < cols.size(); ++c) {
    if (!numeric[c] || cols[c].size() < 2) continue;
    const Sensitivity a = linear_sensitivity(cols[c], tov), b = linear_sensitivity(cols[c], fh);
    sens[run.columns()[c]] = {{"tov_slope_m_s_per_unit", a.slope},
                              {"tov_correlation", a.correlation},
                              {"fly_height_slope_nm_per_unit", b.slope},
                              {"fly_height_correlation", b.correlation}};
  }
  j["sensitivity"] = sens;
  return j;
}

// ------------------------------------------------------------------ generator

namespace {
std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

Xoshiro256::Xoshiro256(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto& s : s_) s = splitmix64(x);
}

std::uint64_t Xoshiro256::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Xoshiro256::uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Xoshiro256::normal() {
  // Box-Muller with u1 in (0, 1]: log never sees 0
  const double u1 = 1.0 - uniform01(), u2 = uniform01();
  const double kTwoPi = 6.283185307179586476925;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

}  // namespace liftoff
