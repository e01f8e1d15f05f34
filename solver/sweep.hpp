#pragma once
// Parameter sweeps and Monte Carlo tolerance studies (docs/sweep.md): the spec (--set / --vary
// texts), the points it generates, case fields set by their TOML path, the result table written
// as each point ends (CSV + JSON, atomically) and resumed after a kill, and the Monte Carlo
// statistics. Process management (worker processes, MPI ranks) lives in apps/cmd_sweep.cpp: the
// library only says which points are pending and records results in any order.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/case.hpp"
#include "solver/file_io.hpp"  // write_file_atomic, fnv1a

namespace liftoff {

// ------------------------------------------------------------------ spec

/// One swept field: `name` as the user wrote it before '=' (the column name), `path` the full
/// dotted TOML key it sets (short names resolved), the values as text (numbers formatted so that
/// the text reads back to the value applied).
struct SweepAxis {
  std::string name, path;
  std::vector<std::string> values;
};

/// A Monte Carlo distribution of one field: normal(mean, std) or uniform(lo, hi).
struct SweepDistribution {
  std::string name, path;
  enum class Kind { Normal, Uniform } kind = Kind::Normal;
  double a = 0.0, b = 0.0;  ///< normal: mean, std; uniform: lo, hi
  std::string text;         ///< as given, for messages
};

struct SweepSpec {
  std::vector<SweepAxis> axes;             ///< --set, in the order given
  bool zip = false;                        ///< axes advance together (equal lengths)
  std::vector<SweepDistribution> vary;     ///< --vary (Monte Carlo); axes must then be empty
  int monte_carlo_samples = 0;             ///< > 0: Monte Carlo study
  std::uint64_t seed = 1;
  bool dynamic = false;                    ///< point = take-off run (solver/takeoff.hpp)
  double criterion = 0.01;                 ///< take-off: contact force / preload
  int steps = 12;                          ///< quasi-static speed steps
  double max_speed_m_s = 0.0;              ///< <= 0: the case's rpm
  std::string case_digest;                 ///< hash of the base case's TOML (set by SweepRun)
};

/// The six short names of the paper's study -> dotted TOML keys; any other name is taken as a
/// dotted path itself. (crown_nm -> slider.crown_nm, sigma_nm -> contact.sigma_nm, ...)
std::string resolve_field_path(const std::string& name);

/// Parses "NAME=lo:hi:step" (inclusive; the last value is hi when within 1e-9 steps of it) or
/// "NAME=v1,v2,..." (numbers or words). Throws InputError naming `--set TEXT` on a bad spec.
SweepAxis parse_set_spec(const std::string& text);
/// Parses "NAME=normal(mean,std)" or "NAME=uniform(lo,hi)"; InputError naming `--vary TEXT`.
SweepDistribution parse_vary_spec(const std::string& text);

/// Shortest decimal text that reads back to x exactly (at most 17 significant digits).
std::string format_value(double x);

/// The points: each is one value text per column (axes, or the varied fields for Monte Carlo).
/// Grid: the last axis varies fastest. Zip: equal lengths required (InputError otherwise).
/// Monte Carlo: spec.monte_carlo_samples draws, reproducible for a seed (xoshiro256** seeded by
/// splitmix64, Box-Muller normals), independent of the C++ standard library.
std::vector<std::vector<std::string>> sweep_points(const SweepSpec& spec);
/// Column names of the points (axis names, or the varied names).
std::vector<std::string> sweep_columns(const SweepSpec& spec);
/// The dotted paths matching sweep_columns.
std::vector<std::string> sweep_paths(const SweepSpec& spec);

/// The spec as JSON (stored in sweep.json; a resume compares it).
nlohmann::json spec_json(const SweepSpec& spec);

// ------------------------------------------------------------------ case fields

/// Sets fields of a case by their dotted TOML key (e.g. "slider.crown_nm", "contact.model",
/// "slider.rail[2].depth_um", 1-based array index) to values written as TOML-like text (a
/// number, true/false, or a word that becomes a string when the field is a string). Works on
/// the case's TOML (write_case_toml), edits that key's value and reads it back with
/// parse_case_toml, so units, validation and errors are the reader's; an InputError names
/// `label` (e.g. "--set crown_nm") and the value.
Case set_case_fields(const Case& base, const std::vector<std::string>& paths,
                     const std::vector<std::string>& values, const std::vector<std::string>& labels);

// ------------------------------------------------------------------ points and table

/// Result of one point.
struct SweepPointResult {
  int index = -1;
  std::string status = "pending";  ///< "ok", "no-take-off" or "failed"
  std::string message;             ///< why not ok
  double take_off_velocity_m_s = 0.0, take_off_rpm = 0.0, take_off_fly_height_m = 0.0;
  double max_te_fly_height_startup_m = -1.0;  ///< dynamic runs only; < 0: not computed
  /// Dynamic runs: the least TE fly height before take-off and the disk speed there; < 0: none.
  double min_te_fly_height_m = -1.0, min_te_fly_height_speed_m_s = -1.0;
  double wall_time_s = 0.0;
  nlohmann::json history;  ///< dynamic runs: {time_s, rpm, te_fly_height_nm, pitch_urad}; null
};
nlohmann::json point_result_json(const SweepPointResult& r);
SweepPointResult point_result_from_json(const nlohmann::json& j);

/// Computes one point for the spec's mode: the quasi-static TOV (solver/takeoff_qs.hpp), or with
/// spec.dynamic a take-off run (solver/takeoff.hpp: run_takeoff, the case's dynamics settings,
/// nothing written), which also gives max_te_fly_height_startup_m and the start-up history
/// (phase-0 rows, at most 400: time_ms, disk_rpm, te_fly_height_nm, pitch_change_urad from
/// rest). Never throws: a failure becomes status "failed" with the message.
SweepPointResult compute_sweep_point(const Case& c, const SweepSpec& spec);

/// A sweep in a folder: DIR/sweep.json (spec, columns, results) and DIR/sweep.csv, both
/// rewritten (temp file + rename) after every recorded point.
class SweepRun {
 public:
  /// resume_mode: Auto (resume when DIR/sweep.json exists for this spec; refuse if it exists for
  /// another), Require (as Auto but DIR/sweep.json must exist), Fresh (discard old results),
  /// Worker (an MPI rank other than 0: the folder is neither read nor written).
  enum class Resume { Auto, Require, Fresh, Worker };
  SweepRun(SweepSpec spec, const Case& base, std::string dir, Resume resume = Resume::Auto);

  const SweepSpec& spec() const { return spec_; }
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::vector<std::string>>& points() const { return points_; }
  const std::vector<SweepPointResult>& results() const { return results_; }
  int resumed_count() const { return resumed_; }
  /// Indices of the points without a result, ascending.
  std::vector<int> pending() const;
  /// The case of point i (base case with that point's values set).
  Case case_for(int i) const;
  /// Stores the result (r.index must be a point) and rewrites the table files.
  void record(const SweepPointResult& r);
  /// Rewrites the table (called by record; after the last point it also adds the statistics).
  void write() const;
  const std::string& dir() const { return dir_; }
  std::string json_path() const { return dir_ + "/sweep.json"; }
  std::string csv_path() const { return dir_ + "/sweep.csv"; }
  nlohmann::json table_json() const;

 private:
  SweepSpec spec_;
  Case base_;
  std::string dir_;
  std::vector<std::string> columns_, paths_;
  std::vector<std::vector<std::string>> points_;
  std::vector<SweepPointResult> results_;  ///< one per point, status "pending" until recorded
  int resumed_ = 0;
};

/// Runs the pending points one after another with `f` (tests pass a fake), recording each.
using SweepPointFunction = std::function<SweepPointResult(const Case&, int index)>;
void run_sweep_serial(SweepRun& run, const SweepPointFunction& f);

// ------------------------------------------------------------------ statistics

struct SampleStats {
  int n = 0;
  double mean = 0.0, std = 0.0, p5 = 0.0, p50 = 0.0, p95 = 0.0, min = 0.0, max = 0.0;
};
/// Mean, sample standard deviation (n - 1), percentiles by linear interpolation between order
/// statistics (the "type 7" rule), min, max.
SampleStats sample_stats(std::vector<double> v);
/// Least-squares slope dy/dx of y on x alone and the Pearson correlation.
struct Sensitivity {
  double slope = 0.0, intercept = 0.0, correlation = 0.0;
};
Sensitivity linear_sensitivity(const std::vector<double>& x, const std::vector<double>& y);
/// Statistics of the finished points ("ok" only): take_off_velocity_m_s and
/// take_off_fly_height_nm stats, and for each numeric column the sensitivity of both.
nlohmann::json sweep_statistics(const SweepRun& run);

/// Small reproducible generator (xoshiro256**, seeded through splitmix64).
class Xoshiro256 {
 public:
  explicit Xoshiro256(std::uint64_t seed);
  std::uint64_t next();
  double uniform01();  ///< in [0, 1), 53 random bits
  double normal();     ///< standard normal (Box-Muller, one variate per call)

 private:
  std::uint64_t s_[4];
};

/// FNV-1a 64-bit hash as 16 hex digits.
std::string fnv1a_hex(const std::string& text);

}  // namespace liftoff
