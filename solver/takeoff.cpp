// The take-off run: Newmark coupler on the host, transient Reynolds + contact on the device
// (solver/takeoff.hpp, docs/takeoff.md).
#include "solver/takeoff.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/file_io.hpp"
#include "solver/newmark.hpp"
#include "solver/snapshot.hpp"
#include "solver/suspension.hpp"

namespace liftoff {

namespace fs = std::filesystem;

// ------------------------------------------------------------------ spin-up profile

double spinup_rpm(const SpinUp& s, double t) {
  if (!(t > 0.0)) return s.kind == SpinUp::Kind::Table && !s.table_rpm.empty() && t == 0.0
                              ? s.table_rpm.front()
                              : 0.0;
  switch (s.kind) {
    case SpinUp::Kind::Ramp:
      return std::min(s.acceleration_rpm_per_s * t, s.final_rpm);
    case SpinUp::Kind::Exponential:
      return s.final_rpm * -std::expm1(-t / s.time_constant_s);
    case SpinUp::Kind::Table: {
      const auto& tt = s.table_time_s;
      const auto& rr = s.table_rpm;
      if (tt.empty()) return 0.0;
      if (t <= tt.front()) return rr.front();
      if (t >= tt.back()) return rr.back();
      const size_t k = static_cast<size_t>(std::upper_bound(tt.begin(), tt.end(), t) - tt.begin());
      const double w = (t - tt[k - 1]) / (tt[k] - tt[k - 1]);
      return rr[k - 1] + w * (rr[k] - rr[k - 1]);
    }
  }
  return 0.0;
}

double spinup_time_for_rpm(const SpinUp& s, double rpm) {
  if (rpm <= 0.0) return 0.0;
  // bracket by doubling, then bisect (profiles are continuous; the first crossing of a
  // non-monotone table is found on the doubling grid's first bracket)
  double lo = 0.0, hi = 1e-6;
  while (spinup_rpm(s, hi) < rpm) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e7) return std::numeric_limits<double>::infinity();
  }
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double m = 0.5 * (lo + hi);
    (spinup_rpm(s, m) < rpm ? lo : hi) = m;
  }
  return hi;
}

// ------------------------------------------------------------------ history CSV

std::string history_csv_header() {
  return "time_s,disk_rpm,disk_speed_m_s,te_fly_height_nm,rw_fly_height_nm,min_fly_height_nm,"
         "pitch_urad,roll_urad,air_force_N,contact_force_N,friction_force_N,contact_area_um2,"
         "dt_s,coupling_iterations,phase";
}

std::string history_csv_row(const HistoryRow& r) {
  char b[640];
  std::snprintf(b, sizeof b,
                "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%s",
                r.time_s, r.disk_rpm, r.disk_speed_m_s, r.te_fly_height_m * 1e9,
                r.rw_fly_height_m * 1e9, r.min_fly_height_m * 1e9, r.pitch_rad * 1e6,
                r.roll_rad * 1e6, r.air_force_N, r.contact_force_N, r.friction_force_N,
                r.contact_area_m2 * 1e12, r.dt_s, r.coupling_iterations,
                r.phase == 0 ? "dynamic" : "quasi-static");
  return b;
}

namespace {

constexpr double kNm = 1e-9, kUrad = 1e-6;

/// Binary checkpoint stream (little-endian hosts; the file records the byte order check).
class Blob {
 public:
  void put(double v) { raw(&v, sizeof v); }
  void put(std::int64_t v) { raw(&v, sizeof v); }
  void put_vec(const Eigen::VectorXd& v) {
    put(static_cast<std::int64_t>(v.size()));
    raw(v.data(), sizeof(double) * v.size());
  }
  void put_mat(const Eigen::MatrixXd& m) {
    put(static_cast<std::int64_t>(m.rows()));
    put(static_cast<std::int64_t>(m.cols()));
    raw(m.data(), sizeof(double) * m.size());
  }
  void raw(const void* p, size_t n) {
    const auto* c = static_cast<const char*>(p);
    bytes.insert(bytes.end(), c, c + n);
  }
  std::vector<char> bytes;
};

class Reader {
 public:
  Reader(const std::vector<char>& b, std::string path) : b_(b), path_(std::move(path)) {}
  double d() {
    double v;
    raw(&v, sizeof v);
    return v;
  }
  std::int64_t i() {
    std::int64_t v;
    raw(&v, sizeof v);
    return v;
  }
  Eigen::VectorXd vec() {
    const std::int64_t n = i();
    if (n < 0 || n > 100000) bad("vector size");
    Eigen::VectorXd v(n);
    raw(v.data(), sizeof(double) * n);
    return v;
  }
  Eigen::MatrixXd mat() {
    const std::int64_t r = i(), c = i();
    if (r < 0 || c < 0 || r * c > 1000000) bad("matrix size");
    Eigen::MatrixXd m(r, c);
    raw(m.data(), sizeof(double) * r * c);
    return m;
  }
  void raw(void* p, size_t n) {
    if (pos_ + n > b_.size()) bad("truncated");
    std::memcpy(p, b_.data() + pos_, n);
    pos_ += n;
  }
  [[noreturn]] void bad(const std::string& what) const {
    throw InputError(path_, 0, "checkpoint", "corrupted or incompatible checkpoint (" + what + ")");
  }

 private:
  const std::vector<char>& b_;
  std::string path_;
  size_t pos_ = 0;
};

constexpr char kCheckpointMagic[8] = {'L', 'F', 'C', 'K', 'P', 'T', '0', '1'};

class TakeoffRun {
 public:
  TakeoffRun(const Case& c, const TakeoffRunOptions& opt) : c_(c), opt_(opt) {}

  TakeoffRunResult run();

 private:
  // ---- set-up
  void setup();
  void rest_equilibrium();
  // ---- stepping
  bool try_step(double dt, std::string& why);
  Eigen::VectorXd residual(const Eigen::VectorXd& eta, double dt, const TransientHistory& hist,
                           AttitudeLoads& loads, Eigen::Vector3d& Q);
  Eigen::Vector3d bearing_q(const AttitudeLoads& l) const;
  void refresh_jacobian(const Eigen::VectorXd& eta, double dt, const TransientHistory& hist,
                        const Eigen::Vector3d& Q0);
  Eigen::MatrixXd step_jacobian(double dt) const;
  double spacing_error(const Eigen::VectorXd& e_eta) const;
  bool converged(const Eigen::VectorXd& d_eta, const Eigen::VectorXd& eta) const;
  TransientHistory history_for(double dt) const;
  /// Spacing at the read/write element (poi[0]; the minimum spacing without POIs) and the
  /// minimum spacing (CML's rule) at attitude a.
  double rw_spacing(const AttitudeSolver& s, const Attitude& a, double* min_spacing_m) const;
  HistoryRow make_row(const Attitude& a, const AttitudeLoads& l, double t, double rpm, double dt,
                      int iters, int phase) const;
  void accept(const HistoryRow& row);
  void maybe_snapshot(double t, double rpm, const Attitude& a, const AttitudeLoads& l,
                      const AttitudeSolver& s, bool force);
  // ---- events and phases
  bool dynamic_phase_done(double t) const;
  void quasi_static_continuation();
  void finish_events();
  // ---- outputs
  void write_checkpoint();
  void read_checkpoint();
  void write_history();
  void report_progress(bool force);
  bool snapshots_on() const {
    return !dir_.empty() && opt_.write_snapshots && dyn_.snapshot_interval_s > 0.0;
  }
  double disk_speed(double rpm) const { return 2.0 * M_PI * op_.radius_m * rpm / 60.0; }
  double rpm_at(double t) const { return spinup_rpm(c_.disk.spinup, t - dyn_.start_time_s); }
  Eigen::Vector3d q_of(const Eigen::VectorXd& eta) const { return st_.q0 + st_.G * eta; }
  Attitude attitude_of(const Eigen::VectorXd& eta) const {
    return q_to_attitude(q_of(eta), L_, W_, st_.inertia.cg_x_m, st_.inertia.cg_y_m);
  }

  const Case& c_;
  TakeoffRunOptions opt_;
  Dynamics dyn_;
  OperatingPoint op_;
  AttitudeSolver solver_;
  StructureModel st_;
  NewmarkParams nm_;
  double L_ = 0.0, W_ = 0.0, preload_ = 0.0;
  int nx_ = 0, ny_ = 0, n_ = 3;
  std::uint64_t case_hash_ = 0;
  fs::path dir_;
  std::unique_ptr<SnapshotWriter> snaps_;

  // State at level n (everything a checkpoint holds).
  NewmarkState s_;
  double t_ = 0.0, dt_ = 0.0, dt_prev_ = 0.0;
  bool have_prev_level_ = false;  // P_nm1_ / h_nm1_ valid (BDF2)
  View2D P_n_, P_nm1_, h_n_, h_nm1_;
  Eigen::Matrix3d Kb_ = Eigen::Matrix3d::Zero();  // bearing step stiffness -dQ/dq
  double kb_dt_ = 0.0;
  bool have_kb_ = false;
  long steps_ = 0, rejected_ = 0, solves_ = 0, iter_sum_ = 0, jac_updates_ = 0;
  long steps_since_kb_ = 0;
  int last_iters_ = 0;
  double next_snapshot_t_ = 0.0;
  double last_active_t_ = 0.0;  // last time |pitch rate| exceeded the decay threshold
  bool took_off_ = false;
  double takeoff_t_ = 0.0, takeoff_rw_ = 0.0;
  double prev_fc_ = 0.0, prev_rw_ = 0.0, prev_t_ = 0.0;
  bool failed_ = false;
  std::string fail_message_;
  std::vector<HistoryRow> rows_;
  // Work (not state)
  Eigen::MatrixXd J_;
  AttitudeLoads last_loads_;
  Attitude last_att_;
  TakeoffRunResult res_;
  std::chrono::steady_clock::time_point t0_;
  double last_progress_s_ = -1e9;
  double wall_before_ = 0.0;  // wall time of the run before a resume
};

void TakeoffRun::setup() {
  dyn_ = c_.dynamics;
  if (c_.contact.model == ContactModel::None)
    throw InputError(c_.source_file, 0, "contact.model",
                     "a take-off run needs a contact model (it is 'none'): the slider starts "
                     "parked on the disk's asperities");
  const SpinUp& su = c_.disk.spinup;
  if (su.kind != SpinUp::Kind::Table && !(su.final_rpm > 0.0))
    throw InputError(c_.source_file, 0, "disk.spinup.final_rpm",
                     "a take-off run needs the spin-up's final rpm > 0");
  if (su.kind == SpinUp::Kind::Ramp && !(su.acceleration_rpm_per_s > 0.0))
    throw InputError(c_.source_file, 0, "disk.spinup.acceleration_rpm_per_s",
                     "a ramp spin-up needs an acceleration > 0");
  std::vector<OperatingPoint> ops = operating_points(c_);
  LIFTOFF_REQUIRE(!ops.empty(), "the case has no operating point");
  op_ = ops[0];
  op_.rpm = 0.0;
  nm_.beta = dyn_.newmark_beta;
  nm_.gamma = dyn_.newmark_gamma;
  L_ = c_.slider.length_m;
  W_ = c_.slider.width_m;
  preload_ = c_.suspension.preload_N;
  AttitudeOptions ao;
  ao.compute_stiffness = false;
  // One multigrid build serves several linear solves (time steps change the system little);
  // every checkpoint step starts a new build, so a resumed run repeats the same sequence.
  ao.hierarchy_reuse = opt_.hierarchy_reuse;
  solver_.setup(c_, op_, ao);
  nx_ = solver_.grid().nx();
  ny_ = solver_.grid().ny();
  P_n_ = View2D("liftoff::takeoff::P_n", nx_, ny_);
  P_nm1_ = View2D("liftoff::takeoff::P_nm1", nx_, ny_);
  h_n_ = View2D("liftoff::takeoff::h_n", nx_, ny_);
  h_nm1_ = View2D("liftoff::takeoff::h_nm1", nx_, ny_);
  const std::string text = write_case_toml(c_);
  case_hash_ = fnv1a(text.data(), text.size());
  if (!opt_.output_dir.empty()) dir_ = opt_.output_dir;
}

void TakeoffRun::rest_equilibrium() {
  // The static contact equilibrium at zero speed (contact alone carries the preload), from a
  // flat start with the lowest point 3 sigma from the disk.
  Attitude zero;
  zero.fly_height_m = zero.pitch_rad = zero.roll_rad = 0.0;
  double least = 0.0, x = 0.0, y = 0.0;
  solver_.min_spacing(zero, least, x, y);
  Attitude start = zero;
  start.fly_height_m = 3.0 * c_.contact.sigma_m - least;
  EquilibriumResult eq;
  if (opt_.release) {
    eq.attitude = opt_.release_attitude;
  } else {
    eq = solver_.solve(start);
    if (!eq.converged)
      throw Error("no contact equilibrium at rest for '" + c_.source_file + "': " + eq.message);
  }
  const SliderInertia in = slider_inertia(c_.slider);
  const Eigen::Vector3d q0 = attitude_to_q(eq.attitude, L_, W_, in.cg_x_m, in.cg_y_m);
  st_ = build_structure(c_, q0);
  n_ = st_.n;
  s_.x = Eigen::VectorXd::Zero(n_);
  s_.v = Eigen::VectorXd::Zero(n_);
  s_.a = Eigen::VectorXd::Zero(n_);
  // The rest state is an equilibrium of the structure too: f0 + G^T Q(q0) = 0 to the static
  // tolerance. The acceleration takes up the small remainder (so the run starts in balance).
  const double rpm0 = opt_.release ? rpm_at(0.0) : 0.0;
  solver_.set_disk_rpm(rpm0);
  Kokkos::deep_copy(P_n_, 1.0);
  solver_.set_pressure(P_n_);
  const AttitudeLoads l = solver_.evaluate(eq.attitude);  // steady pressure when rpm0 > 0
  Kokkos::deep_copy(P_n_, solver_.pressure());
  const Eigen::Vector3d Q = bearing_q(l);
  s_.a = st_.M.partialPivLu().solve(st_.f0 + st_.G.transpose() * Q);
  Kokkos::deep_copy(h_n_, solver_.spacing_cv());
  t_ = 0.0;
  dt_ = dyn_.dt_s;
  next_snapshot_t_ = 0.0;
  res_.at_rest = make_row(eq.attitude, l, 0.0, rpm0, 0.0, 0, 0);
  last_att_ = eq.attitude;
  last_loads_ = l;
  prev_fc_ = l.contact.force_N;
  prev_rw_ = res_.at_rest.rw_fly_height_m;
  rows_.push_back(res_.at_rest);
}

Eigen::Vector3d TakeoffRun::bearing_q(const AttitudeLoads& l) const {
  // AttitudeSolver moments are about the load point; the equations of motion take them about
  // the centre of gravity: M_cg = M_load + F (x_cg - x_load). Friction and the air shear (both
  // at the ABS, arm zl) are taken as couples.
  const double F = l.force_N();
  const double dx = st_.inertia.cg_x_m - st_.load_x_m, dy = st_.inertia.cg_y_m - st_.load_y_m;
  return {F, l.pitch_moment_Nm() + F * dx, l.roll_moment_Nm() + F * dy};
}

TransientHistory TakeoffRun::history_for(double dt) const {
  TransientHistory h;
  h.dt_s = dt;
  h.P_old = P_n_;
  h.h_old_cv = h_n_;
  if (have_prev_level_) {
    h.scheme = TimeScheme::BDF2;
    h.dt_old_s = dt_prev_;
    h.P_old2 = P_nm1_;
    h.h_old2_cv = h_nm1_;
  } else {
    h.scheme = TimeScheme::ImplicitEuler;
  }
  return h;
}

Eigen::VectorXd TakeoffRun::residual(const Eigen::VectorXd& eta, double dt,
                                     const TransientHistory& hist, AttitudeLoads& loads,
                                     Eigen::Vector3d& Q) {
  Eigen::VectorXd v1, a1;
  newmark_rates(nm_, s_, dt, eta, v1, a1);
  loads = solver_.evaluate_transient(attitude_of(eta), hist);
  ++solves_;
  Q = bearing_q(loads);
  return st_.M * a1 + st_.C * v1 + st_.K * eta - st_.f0 - st_.G.transpose() * Q;
}

void TakeoffRun::refresh_jacobian(const Eigen::VectorXd& eta, double dt,
                                  const TransientHistory& hist, const Eigen::Vector3d& Q0) {
  // -dQ/dq by forward differences in (h_cg, pitch, roll), the pressure warm-started.
  const double step[3] = {0.05 * kNm, 0.2 * kUrad, 0.2 * kUrad};
  const Eigen::Vector3d q = q_of(eta);
  for (int d = 0; d < 3; ++d) {
    Eigen::Vector3d qd = q;
    qd[d] += step[d];
    const Attitude a = q_to_attitude(qd, L_, W_, st_.inertia.cg_x_m, st_.inertia.cg_y_m);
    const AttitudeLoads l = solver_.evaluate_transient(a, hist);
    ++solves_;
    Kb_.col(d) = -(bearing_q(l) - Q0) / step[d];
  }
  kb_dt_ = dt;
  have_kb_ = true;
  steps_since_kb_ = 0;
  ++jac_updates_;
}

Eigen::MatrixXd TakeoffRun::step_jacobian(double dt) const {
  return newmark_da_dx(nm_, dt) * st_.M + newmark_dv_dx(nm_, dt) * st_.C + st_.K +
         st_.G.transpose() * Kb_ * st_.G;
}

bool TakeoffRun::converged(const Eigen::VectorXd& d_eta, const Eigen::VectorXd& eta) const {
  // The paper's criterion on the displacements: fly height, pitch, roll.
  const Eigen::Vector3d dq = st_.G * d_eta;
  const Attitude da = q_to_attitude(dq, L_, W_, st_.inertia.cg_x_m, st_.inertia.cg_y_m);
  const Attitude a = attitude_of(eta);
  const double tol = dyn_.coupling_tolerance;
  // With adaptive steps the iteration error must also sit well below the local error bound:
  // the error estimate differences accelerations, which amplify the iteration's remainder.
  if (dyn_.adaptive && spacing_error(d_eta) > 0.1 * dyn_.error_tolerance_m) return false;
  return std::fabs(da.fly_height_m) <= tol * std::max(std::fabs(a.fly_height_m), kNm) &&
         std::fabs(da.pitch_rad) <= tol * std::max(std::fabs(a.pitch_rad), kUrad) &&
         std::fabs(da.roll_rad) <= tol * std::max(std::fabs(a.roll_rad), kUrad);
}

double TakeoffRun::spacing_error(const Eigen::VectorXd& e_eta) const {
  // Largest spacing error over the slider's corners: |e_h| + |e_pitch| L + |e_roll| W / 2.
  const Eigen::Vector3d e = st_.G * e_eta;
  const Attitude a = q_to_attitude(e, L_, W_, st_.inertia.cg_x_m, st_.inertia.cg_y_m);
  return std::fabs(a.fly_height_m) + std::fabs(a.pitch_rad) * L_ + std::fabs(a.roll_rad) * 0.5 * W_;
}

bool TakeoffRun::try_step(double dt, std::string& why) {
  const double t1 = t_ + dt;
  const double rpm1 = rpm_at(t1);
  solver_.set_disk_rpm(rpm1);
  // warm start: the pressure extrapolated linearly from levels n-1 and n
  if (have_prev_level_) {
    solver_.set_pressure_extrapolated(P_n_, P_nm1_, dt / dt_prev_);
  } else {
    solver_.set_pressure(P_n_);
  }
  const TransientHistory hist = history_for(dt);
  Eigen::VectorXd eta = newmark_predict(nm_, s_, dt);
  AttitudeLoads loads;
  Eigen::Vector3d Q;
  int iters = 0;
  try {
    Eigen::VectorXd R = residual(eta, dt, hist, loads, Q);
    ++iters;
    const bool stale = !have_kb_ || dt > 2.0 * kb_dt_ || dt < kb_dt_ / 2.0 || last_iters_ > 4 ||
                       steps_since_kb_ >= 200;
    if (stale) refresh_jacobian(eta, dt, hist, Q);
    J_ = step_jacobian(dt);
    bool refreshed = stale;
    double rnorm = R.norm();
    for (int k = 0; k < dyn_.max_coupling_iterations; ++k) {
      const Eigen::VectorXd d = -J_.partialPivLu().solve(R);
      if (!d.allFinite()) {
        why = "the coupling step is not finite";
        break;
      }
      const Eigen::VectorXd eta1 = eta + d;
      // The paper's criterion: the displacement the loads at eta give (eta1) differs from eta
      // by less than the tolerance: accept eta1 (its loads are those at eta, O(tol) apart).
      if (converged(d, eta1)) {
        last_iters_ = iters;
        Eigen::VectorXd v1, a1;
        newmark_rates(nm_, s_, dt, eta1, v1, a1);
        if (dyn_.adaptive) {
          const double err = spacing_error(newmark_error(nm_, dt, s_.a, a1));
          if (err > dyn_.error_tolerance_m) {
            char b[160];
            std::snprintf(b, sizeof b, "local error %.3g nm above the tolerance", err / kNm);
            why = b;
            dt_ = dt * std::max(0.2, 0.9 * std::cbrt(dyn_.error_tolerance_m / err));
            return false;
          }
          const double grow = err > 0.0 ? 0.9 * std::cbrt(dyn_.error_tolerance_m / err) : 2.0;
          dt_ = std::min(dyn_.dt_max_s, dt * std::clamp(grow, 0.5, 2.0));
        }
        if (t1 == dyn_.start_time_s) dt_ = std::min(dt_, dyn_.dt_s);  // resolve the start-up
        // level n becomes n - 1 by swapping the handles (members only hold them; each step's
        // TransientHistory takes them afresh); level n is then overwritten whole
        std::swap(P_nm1_, P_n_);
        std::swap(h_nm1_, h_n_);
        Kokkos::deep_copy(P_n_, solver_.pressure());
        last_att_ = attitude_of(eta1);
        compute_spacing_cv(solver_.clearance(), last_att_, h_n_);  // at eta1
        have_prev_level_ = true;
        dt_prev_ = dt;
        s_.x = eta1;
        s_.v = v1;
        s_.a = a1;
        t_ = t1;
        ++steps_;
        ++steps_since_kb_;
        iter_sum_ += iters;
        last_loads_ = loads;
        accept(make_row(last_att_, loads, t1, rpm1, dt, iters, 0));
        return true;
      }
      const Eigen::VectorXd R1 = residual(eta1, dt, hist, loads, Q);
      ++iters;
      // Broyden's update of the step Jacobian
      const double dd = d.squaredNorm();
      if (dd > 0.0) J_ += ((R1 - R) - J_ * d) * d.transpose() / dd;
      const double r1 = R1.norm();
      eta = eta1;
      R = R1;
      if (!(r1 < 2.0 * rnorm) && k >= 2) {
        if (!refreshed) {  // Broyden went astray: one fresh finite-difference Jacobian
          refresh_jacobian(eta, dt, hist, Q);
          J_ = step_jacobian(dt);
          refreshed = true;
        } else {
          why = "the coupling iteration diverges";
          break;
        }
      }
      rnorm = std::min(rnorm, r1);
    }
    if (why.empty())
      why = "the coupling iteration did not converge in " + std::to_string(dyn_.max_coupling_iterations) +
            " iterations";
  } catch (const InputError&) {
    throw;
  } catch (const Error& e) {
    why = std::string("Reynolds/contact evaluation failed: ") + e.what();
  }
  last_iters_ = 100;  // force a fresh Jacobian on the retry
  return false;
}

double TakeoffRun::rw_spacing(const AttitudeSolver& s, const Attitude& a, double* min_spacing_m) const {
  double ms = 0.0, mx = 0.0, my = 0.0;
  s.min_spacing(a, ms, mx, my);
  if (min_spacing_m) *min_spacing_m = ms;
  const auto& poi = c_.slider.poi;
  return poi.empty() ? ms : s.spacing_at(a, poi[0].x_m, poi[0].y_m);
}

namespace {
/// The fields of a history row that come from the time, the disk and the attitude and loads
/// (the spacings at the read/write element and the minimum are the caller's).
HistoryRow attitude_row(double t, double rpm, double speed_m_s, const Attitude& a,
                        const AttitudeLoads& l) {
  HistoryRow r;
  r.time_s = t;
  r.disk_rpm = rpm;
  r.disk_speed_m_s = speed_m_s;
  r.te_fly_height_m = a.fly_height_m;
  r.pitch_rad = a.pitch_rad;
  r.roll_rad = a.roll_rad;
  r.air_force_N = l.air.force_N;
  r.contact_force_N = l.contact.force_N;
  r.friction_force_N = l.contact.friction_N;
  r.contact_area_m2 = l.contact.real_area_m2;
  return r;
}
}  // namespace

HistoryRow TakeoffRun::make_row(const Attitude& a, const AttitudeLoads& l, double t, double rpm,
                                double dt, int iters, int phase) const {
  HistoryRow r = attitude_row(t, rpm, disk_speed(rpm), a, l);
  r.rw_fly_height_m = rw_spacing(solver_, a, &r.min_fly_height_m);
  r.dt_s = dt;
  r.coupling_iterations = iters;
  r.phase = phase;
  return r;
}

void TakeoffRun::accept(const HistoryRow& row) {
  rows_.push_back(row);
  // take-off: the contact force falls below criterion x preload (first crossing after start)
  const double thr = opt_.criterion * preload_;
  if (!took_off_ && row.time_s > dyn_.start_time_s && row.contact_force_N < thr && prev_fc_ >= thr) {
    const double la = std::log(std::max(prev_fc_, 1e-300)), lb = std::log(std::max(row.contact_force_N, 1e-300));
    const double w = la > lb ? (la - std::log(thr)) / (la - lb) : 1.0;
    took_off_ = true;
    takeoff_t_ = prev_t_ + w * (row.time_s - prev_t_);
    takeoff_rw_ = prev_rw_ + w * (row.rw_fly_height_m - prev_rw_);
  }
  prev_fc_ = row.contact_force_N;
  prev_rw_ = row.rw_fly_height_m;
  prev_t_ = row.time_s;
  const double pitch_rate = (st_.G * s_.v)[1];
  if (std::fabs(pitch_rate) > dyn_.decay_pitch_rate_rad_per_s || row.time_s <= dyn_.start_time_s)
    last_active_t_ = row.time_s;
  maybe_snapshot(row.time_s, row.disk_rpm, last_att_, last_loads_, solver_, false);
  if (dyn_.checkpoint_every > 0 && steps_ % dyn_.checkpoint_every == 0) {
    solver_.refresh_hierarchy();  // with or without a file: the same solves either way
    if (!dir_.empty()) write_checkpoint();
  }
  report_progress(false);
}

void TakeoffRun::maybe_snapshot(double t, double rpm, const Attitude& a, const AttitudeLoads& l,
                                const AttitudeSolver& s, bool force) {
  if (!snaps_ || dyn_.snapshot_interval_s <= 0.0) return;
  if (!force && t < next_snapshot_t_) return;
  if (!snaps_->index().frames.empty() && !(t > snaps_->index().frames.back().time_s)) return;
  SnapshotFields f;
  const Grid& g = s.grid();
  const int nx = g.nx(), ny = g.ny();
  f.resize(nx, ny);
  f.x_m = g.x.node_m;
  f.y_m = g.y.node_m;
  auto hp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.pressure());
  auto hh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.spacing_cv());
  auto hc = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.contact_pressure());
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      f.pressure_ratio[f.index(i, j)] = hp(i, j);
      f.spacing_m[f.index(i, j)] = hh(i, j);
      f.contact_pressure_Pa[f.index(i, j)] = hc(i, j);
    }
  SnapshotFrame fr;
  fr.time_s = t;
  fr.disk_rpm = rpm;
  fr.disk_speed_m_per_s = disk_speed(rpm);
  fr.fly_height_te_m = a.fly_height_m;
  fr.fly_height_rw_m = rw_spacing(s, a, nullptr);
  fr.pitch_rad = a.pitch_rad;
  fr.roll_rad = a.roll_rad;
  fr.contact_force_N = l.contact.force_N;
  fr.air_force_N = l.air.force_N;
  snaps_->append(fr, f);
  while (next_snapshot_t_ <= t) next_snapshot_t_ += dyn_.snapshot_interval_s;
}

bool TakeoffRun::dynamic_phase_done(double t) const {
  const double t_start_end = dyn_.start_time_s + dyn_.startup_duration_s;
  if (dyn_.mode == Dynamics::Mode::Dynamic) {
    if (took_off_ && t >= takeoff_t_ + dyn_.after_takeoff_s) return true;
    if (dyn_.end_time_s > 0.0 && t >= dyn_.end_time_s) return true;
    return false;
  }
  if (took_off_) return true;
  if (t < t_start_end) return false;
  if (t >= dyn_.start_time_s + 4.0 * dyn_.startup_duration_s) return true;
  return t - last_active_t_ >= dyn_.decay_window_s;
}

void TakeoffRun::quasi_static_continuation() {
  TakeoffOptions to;
  to.criterion = opt_.criterion;
  to.speed_step_m_s = dyn_.qs_speed_step_m_s;
  const double rpm_now = rpm_at(t_);
  to.start_speed_m_s = disk_speed(rpm_now);
  to.start_attitude = last_att_;
  to.attitude.compute_stiffness = false;
  // snapshots of the stepping points (speeds increasing; the bracket refinement's are skipped)
  to.on_solve = [&](const AttitudeSolver& s, const TakeoffPoint& p) {
    const double t = dyn_.start_time_s + spinup_time_for_rpm(c_.disk.spinup, p.rpm);
    if (!std::isfinite(t)) return;
    maybe_snapshot(t, p.rpm, p.eq.attitude, p.eq.loads, s, true);
  };
  if (!(to.start_speed_m_s > 0.0)) {
    res_.message = "the dynamic phase ended before the disk started";
    return;
  }
  const TakeoffResult qs = quasi_static_takeoff(c_, to);
  res_.reynolds_solves += qs.reynolds_solves;
  // History rows for the monotone stepping points (the bracket refinement's points too, in
  // speed order; the time is where the spin-up reaches that speed).
  for (const TakeoffPoint& p : qs.sweep) {
    const double t = dyn_.start_time_s + spinup_time_for_rpm(c_.disk.spinup, p.rpm);
    if (!(t > rows_.back().time_s) || !std::isfinite(t)) continue;
    const EquilibriumResult& e = p.eq;
    HistoryRow r = attitude_row(t, p.rpm, p.speed_m_s, e.attitude, e.loads);
    r.rw_fly_height_m = e.poi_spacing_m.empty() ? e.min_spacing_m : e.poi_spacing_m[0];
    r.min_fly_height_m = e.min_spacing_m;
    r.phase = 1;
    rows_.push_back(r);
  }
  if (!qs.found) {
    res_.message = "quasi-static continuation: " + qs.message;
    return;
  }
  took_off_ = true;
  takeoff_t_ = dyn_.start_time_s + spinup_time_for_rpm(c_.disk.spinup, qs.take_off_rpm);
  takeoff_rw_ = qs.take_off_fly_height_m;
  res_.take_off_velocity_m_s = qs.take_off_velocity_m_s;
  res_.take_off_rpm = qs.take_off_rpm;
}

void TakeoffRun::finish_events() {
  TakeoffRunResult& r = res_;
  r.found = took_off_;
  if (took_off_) {
    r.take_off_time_s = takeoff_t_;
    if (r.take_off_rpm <= 0.0) {
      r.take_off_rpm = rpm_at(takeoff_t_);
      r.take_off_velocity_m_s = disk_speed(r.take_off_rpm);
    }
    r.take_off_fly_height_m = takeoff_rw_;
  }
  // Start-up maximum of the TE fly height: t <= start + startup_duration.
  const double t_su = dyn_.start_time_s + dyn_.startup_duration_s;
  r.max_te_fly_height_startup_m = -std::numeric_limits<double>::infinity();
  for (const HistoryRow& h : rows_)
    if (h.time_s <= t_su && h.te_fly_height_m > r.max_te_fly_height_startup_m)
      r.max_te_fly_height_startup_m = h.te_fly_height_m, r.max_te_fly_height_startup_time_s = h.time_s;
  // Minimum before take-off: after the start-up maximum, up to take-off.
  r.min_te_fly_height_m = std::numeric_limits<double>::infinity();
  const double t_end = took_off_ ? takeoff_t_ : std::numeric_limits<double>::infinity();
  for (const HistoryRow& h : rows_)
    if (h.time_s > r.max_te_fly_height_startup_time_s && h.time_s <= t_end &&
        h.te_fly_height_m < r.min_te_fly_height_m) {
      r.min_te_fly_height_m = h.te_fly_height_m;
      r.min_te_fly_height_speed_m_s = h.disk_speed_m_s;
      r.min_te_fly_height_time_s = h.time_s;
    }
  if (!std::isfinite(r.min_te_fly_height_m)) r.min_te_fly_height_m = r.min_te_fly_height_speed_m_s = 0.0;
  r.steps = steps_;
  r.rejected_steps = rejected_;
  r.reynolds_solves += solves_;
  r.jacobian_updates = jac_updates_;
  r.reynolds_iterations = solver_.reynolds_iteration_count();
  r.linear_cycles = solver_.linear_cycle_count();
  r.mean_coupling_iterations = steps_ > 0 ? static_cast<double>(iter_sum_) / steps_ : 0.0;
  r.snapshots = snaps_ ? static_cast<int>(snaps_->index().frames.size()) : 0;
  r.history = rows_;
}

void TakeoffRun::report_progress(bool force) {
  if (!opt_.progress) return;
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  if (!force && now - last_progress_s_ < 0.5) return;
  last_progress_s_ = now;
  const HistoryRow& r = rows_.back();
  double frac = -1.0;
  if (dyn_.mode == Dynamics::Mode::Hybrid)
    frac = std::min(1.0, t_ / (dyn_.start_time_s + dyn_.startup_duration_s));
  else if (dyn_.end_time_s > 0.0)
    frac = std::min(1.0, t_ / dyn_.end_time_s);
  char b[240];
  std::snprintf(b, sizeof b,
                "t %.4f ms  disk %.3f m/s  TE %.2f nm  pitch %.1f urad  contact %.3g of preload  "
                "dt %.2g s  steps %ld",
                r.time_s * 1e3, r.disk_speed_m_s, r.te_fly_height_m / kNm, r.pitch_rad / kUrad,
                r.contact_force_N / preload_, dt_, steps_);
  opt_.progress(frac, b);
}

void TakeoffRun::write_history() {
  if (dir_.empty()) return;
  std::string text = history_csv_header() + "\n";
  text.reserve(rows_.size() * 260);
  for (const HistoryRow& r : rows_) text += history_csv_row(r) + "\n";
  write_file_atomic((dir_ / "takeoff_history.csv").string(), text);
}

void TakeoffRun::write_checkpoint() {
  Blob b;
  b.raw(kCheckpointMagic, sizeof kCheckpointMagic);
  b.put(static_cast<std::int64_t>(case_hash_));
  b.put(static_cast<std::int64_t>(n_));
  b.put(static_cast<std::int64_t>(nx_));
  b.put(static_cast<std::int64_t>(ny_));
  for (double v : {t_, dt_, dt_prev_, kb_dt_, next_snapshot_t_, last_active_t_, takeoff_t_,
                   takeoff_rw_, prev_fc_, prev_rw_, prev_t_, wall_before_ + std::chrono::duration<double>(
                                                                   std::chrono::steady_clock::now() - t0_)
                                                                   .count()})
    b.put(v);
  for (long v : {steps_, rejected_, solves_, iter_sum_, jac_updates_, steps_since_kb_,
                 static_cast<long>(last_iters_), static_cast<long>(have_prev_level_),
                 static_cast<long>(have_kb_), static_cast<long>(took_off_)})
    b.put(static_cast<std::int64_t>(v));
  b.put_vec(s_.x);
  b.put_vec(s_.v);
  b.put_vec(s_.a);
  b.put_mat(Kb_);
  b.put_vec(st_.q0);
  for (const View2D& v : {P_n_, P_nm1_, h_n_, h_nm1_}) {
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) b.put(h(i, j));
  }
  // the at-rest row and the history
  auto put_row = [&](const HistoryRow& r) {
    for (double v : {r.time_s, r.disk_rpm, r.disk_speed_m_s, r.te_fly_height_m, r.rw_fly_height_m,
                     r.min_fly_height_m, r.pitch_rad, r.roll_rad, r.air_force_N, r.contact_force_N,
                     r.friction_force_N, r.contact_area_m2, r.dt_s})
      b.put(v);
    b.put(static_cast<std::int64_t>(r.coupling_iterations));
    b.put(static_cast<std::int64_t>(r.phase));
  };
  put_row(res_.at_rest);
  b.put(static_cast<std::int64_t>(rows_.size()));
  for (const HistoryRow& r : rows_) put_row(r);
  b.put(static_cast<std::int64_t>(snaps_ ? snaps_->index().frames.size() : 0));
  const std::uint64_t sum = fnv1a(b.bytes.data(), b.bytes.size());
  b.put(static_cast<std::int64_t>(sum));
  write_file_atomic((dir_ / "checkpoint.bin").string(), std::string(b.bytes.begin(), b.bytes.end()));
  write_history();
}

void TakeoffRun::read_checkpoint() {
  solver_.refresh_hierarchy();  // as the uninterrupted run did at this checkpoint step
  const fs::path path = dir_ / "checkpoint.bin";
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path.string(), 0, "checkpoint", "cannot read the checkpoint");  // run() checked it exists
  std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  Reader r(bytes, path.string());
  if (bytes.size() < 16 || std::memcmp(bytes.data(), kCheckpointMagic, 8) != 0) r.bad("not a liftoff checkpoint");
  {
    std::uint64_t stored = 0;
    std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
    if (fnv1a(bytes.data(), bytes.size() - 8) != stored) r.bad("checksum mismatch");
  }
  char magic[8];
  r.raw(magic, 8);
  if (static_cast<std::uint64_t>(r.i()) != case_hash_)
    throw InputError(path.string(), 0, "checkpoint",
                     "--resume: the checkpoint belongs to a different case (or different "
                     "settings): rerun without --resume, or restore the original case");
  if (r.i() != n_ || r.i() != nx_ || r.i() != ny_) r.bad("sizes differ");
  double* dv[] = {&t_, &dt_, &dt_prev_, &kb_dt_, &next_snapshot_t_, &last_active_t_, &takeoff_t_,
                  &takeoff_rw_, &prev_fc_, &prev_rw_, &prev_t_, &wall_before_};
  for (double* p : dv) *p = r.d();
  long lv[10];
  for (long& v : lv) v = static_cast<long>(r.i());
  steps_ = lv[0], rejected_ = lv[1], solves_ = lv[2], iter_sum_ = lv[3], jac_updates_ = lv[4];
  steps_since_kb_ = lv[5], last_iters_ = static_cast<int>(lv[6]);
  have_prev_level_ = lv[7] != 0, have_kb_ = lv[8] != 0, took_off_ = lv[9] != 0;
  s_.x = r.vec();
  s_.v = r.vec();
  s_.a = r.vec();
  Kb_ = r.mat();
  const Eigen::VectorXd q0 = r.vec();
  if (s_.x.size() != n_ || Kb_.rows() != 3 || q0.size() != 3) r.bad("state sizes");
  st_ = build_structure(c_, q0);
  for (const View2D& v : {P_n_, P_nm1_, h_n_, h_nm1_}) {
    auto h = Kokkos::create_mirror_view(Kokkos::HostSpace(), v);
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) h(i, j) = r.d();
    Kokkos::deep_copy(v, h);
  }
  auto get_row = [&]() {
    HistoryRow h;
    double* p[] = {&h.time_s, &h.disk_rpm, &h.disk_speed_m_s, &h.te_fly_height_m, &h.rw_fly_height_m,
                   &h.min_fly_height_m, &h.pitch_rad, &h.roll_rad, &h.air_force_N, &h.contact_force_N,
                   &h.friction_force_N, &h.contact_area_m2, &h.dt_s};
    for (double* q : p) *q = r.d();
    h.coupling_iterations = static_cast<int>(r.i());
    h.phase = static_cast<int>(r.i());
    return h;
  };
  res_.at_rest = get_row();
  const std::int64_t nrows = r.i();
  if (nrows < 1 || nrows > 100000000) r.bad("history size");
  rows_.clear();
  for (std::int64_t k = 0; k < nrows; ++k) rows_.push_back(get_row());
  const std::int64_t nframes = r.i();
  if (snapshots_on()) {  // the frames up to the checkpoint; later ones are written again
    SnapshotIndex idx = read_snapshot_index(dir_.string());
    if (static_cast<std::int64_t>(idx.frames.size()) < nframes) r.bad("fewer snapshots than the checkpoint says");
    idx.frames.resize(static_cast<size_t>(nframes));
    snaps_ = std::make_unique<SnapshotWriter>(dir_.string(), idx);
  }
  // the attitude of level n (the quasi-static continuation starts from it) and the warm start
  last_att_ = attitude_of(s_.x);
  solver_.set_disk_rpm(rpm_at(t_));
  solver_.set_pressure(P_n_);
  res_.resumed = true;
}

TakeoffRunResult TakeoffRun::run() {
  t0_ = std::chrono::steady_clock::now();
  setup();
  res_.mode = dyn_.mode == Dynamics::Mode::Hybrid ? "hybrid" : "dynamic";
  if (opt_.resume) {
    if (dir_.empty()) throw InputError("", 0, "--resume", "--resume needs a run directory");
    if (!fs::exists(dir_ / "checkpoint.bin"))
      throw InputError((dir_ / "checkpoint.bin").string(), 0, "checkpoint",
                       "--resume: no checkpoint in the run directory (was the run started with "
                       "checkpoints on: dynamics.checkpoint_every > 0?)");
  }
  if (!dir_.empty()) {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) throw Error("cannot create the run directory '" + dir_.string() + "': " + ec.message());
    if (snapshots_on() && !opt_.resume) {  // a resumed run re-opens its index in read_checkpoint
      write_file_atomic((dir_ / "case.toml").string(), write_case_toml(c_));
      SnapshotIndex idx;
      idx.case_name = c_.name;
      idx.case_file = "case.toml";
      idx.ambient_pressure_Pa = c_.air.ambient_pressure_Pa;
      idx.length_m = L_;
      idx.width_m = W_;
      snaps_ = std::make_unique<SnapshotWriter>(dir_.string(), idx);
    }
  }
  if (opt_.resume) {
    read_checkpoint();
  } else {
    rest_equilibrium();
    maybe_snapshot(0.0, 0.0, last_att_, last_loads_, solver_, true);
  }
  solver_.set_reynolds_tolerance(dyn_.reynolds_tolerance, /*quadratic_stop=*/true);
  // ---- dynamic phase
  const auto td0 = std::chrono::steady_clock::now();
  const double t_cap = dyn_.start_time_s + 4.0 * dyn_.startup_duration_s;
  const double rpm_final = c_.disk.spinup.kind == SpinUp::Kind::Table
                               ? *std::max_element(c_.disk.spinup.table_rpm.begin(), c_.disk.spinup.table_rpm.end())
                               : c_.disk.spinup.final_rpm;
  const double t_final = dyn_.start_time_s + spinup_time_for_rpm(c_.disk.spinup, rpm_final);
  bool stopped = false;
  while (!dynamic_phase_done(t_)) {
    if (opt_.stop_after_steps > 0 && steps_ >= opt_.stop_after_steps) {
      stopped = true;
      break;
    }
    if (dyn_.mode == Dynamics::Mode::Dynamic && dyn_.end_time_s <= 0.0 && !took_off_ &&
        t_ > t_final + 10e-3) {
      res_.message = "no take-off: the disk reached its final speed and the slider is still in "
                     "contact 10 ms later";
      break;
    }
    double dt = dyn_.adaptive ? dt_ : dyn_.dt_s;
    // land exactly on the disk's start (the friction and the bearing switch on there)
    if (t_ < dyn_.start_time_s && t_ + dt > dyn_.start_time_s) dt = dyn_.start_time_s - t_;
    if (dyn_.mode == Dynamics::Mode::Hybrid && t_ + dt > t_cap && t_ < t_cap) dt = t_cap - t_;
    if (dyn_.mode == Dynamics::Mode::Dynamic && dyn_.end_time_s > 0.0 && t_ + dt > dyn_.end_time_s)
      dt = dyn_.end_time_s - t_;
    std::string why;
    if (try_step(dt, why)) continue;
    ++rejected_;
    if (!dyn_.adaptive) {
      failed_ = true;
      fail_message_ = "fixed step " + std::to_string(dt) + " s at t = " + std::to_string(t_) +
                      " s failed: " + why + " (use adaptive = true or a smaller dt_s)";
      break;
    }
    if (why.rfind("local error", 0) != 0) dt_ = 0.25 * dt;
    if (dt_ < dyn_.dt_min_s) {
      failed_ = true;
      char b[256];
      std::snprintf(b, sizeof b, "the time step fell below dt_min_s = %.3g s at t = %.6g s: ", dyn_.dt_min_s, t_);
      fail_message_ = b + why;
      break;
    }
  }
  res_.dynamic_end_time_s = t_;
  res_.dynamic_wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - td0).count();
  // (a stop by stop_after_steps plays a killed run: no checkpoint at the stop)
  if (!dir_.empty() && dyn_.checkpoint_every > 0 && !stopped) write_checkpoint();
  if (failed_) {
    res_.message = fail_message_;
  } else if (!stopped) {
    if (dyn_.mode == Dynamics::Mode::Hybrid && !took_off_) quasi_static_continuation();
    res_.completed = true;
    report_progress(true);
  } else {
    res_.message = "stopped after " + std::to_string(steps_) + " steps (stop_after_steps)";
  }
  if (!took_off_ && res_.message.empty()) res_.message = "no take-off";
  finish_events();
  if (!stopped) write_history();
  res_.wall_time_s = wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  return res_;
}

}  // namespace

TakeoffRunResult run_takeoff(const Case& c, const TakeoffRunOptions& opt) {
  TakeoffRun run(c, opt);
  return run.run();
}

}  // namespace liftoff
