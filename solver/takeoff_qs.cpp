// Quasi-static take-off velocity (solver/takeoff_qs.hpp).
#include "solver/takeoff_qs.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>

#include "solver/error.hpp"

namespace liftoff {

double rpm_for_speed(double speed_m_s, double radius_m) {
  return speed_m_s * 60.0 / (2.0 * M_PI * radius_m);
}

namespace {

double take_off_spacing(const EquilibriumResult& r) {
  return r.poi_spacing_m.empty() ? r.min_spacing_m : r.poi_spacing_m[0];
}

}  // namespace

TakeoffResult quasi_static_takeoff(const Case& c, const TakeoffOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  TakeoffResult out;
  if (c.contact.model == ContactModel::None)
    throw InputError(c.source_file, 0, "contact.model",
                     "the take-off velocity needs a contact model (it is 'none')");
  LIFTOFF_REQUIRE(opt.criterion > 0.0 && opt.criterion < 1.0 && opt.speed_tolerance > 0.0 && opt.steps >= 2,
                  "bad take-off options");
  std::vector<OperatingPoint> ops = operating_points(c);
  LIFTOFF_REQUIRE(!ops.empty(), "the case has no operating point");
  OperatingPoint op = ops[0];
  const double r = op.radius_m;
  double vmax = opt.max_speed_m_s;
  if (!(vmax > 0.0)) {
    double rpm = 0.0;
    for (const auto& o : ops) rpm = std::max(rpm, o.rpm);
    vmax = 2.0 * M_PI * r * rpm / 60.0;
  }
  LIFTOFF_REQUIRE(vmax > 0.0, "the take-off sweep needs a positive largest speed");
  const double f0 = c.suspension.preload_N;

  AttitudeSolver solver;
  AttitudeOptions ao = opt.attitude;
  op.rpm = 0.0;
  solver.setup(c, op, ao);
  int solves = 0;
  auto solve_at = [&](double v, const Attitude& start) {
    OperatingPoint o = op;
    o.rpm = rpm_for_speed(v, r);
    solver.set_operating_point(o);
    TakeoffPoint p;
    p.speed_m_s = v;
    p.rpm = o.rpm;
    p.eq = solver.solve(start);
    solves += p.eq.reynolds_solves;
    if (opt.on_solve) opt.on_solve(solver, p);
    out.sweep.push_back(p);
    return p;
  };
  // A failed attempt that a retry replaced leaves no row in the sweep.
  auto drop_failed_at = [&](double v) {
    for (auto it = out.sweep.begin(); it != out.sweep.end(); ++it)
      if (!it->eq.converged && it->speed_m_s == v) {
        out.sweep.erase(it);
        return;
      }
  };
  // Attempts that a retry can replace get fewer Newton iterations than the last one (a solve
  // from a good continuation start converges in a handful; one that has not in 20 rarely does).
  const int full_iterations = solver.max_iterations();
  const int retry_iterations = std::min(full_iterations, 20);
  auto attempt = [&](double v, const Attitude& start, bool last) {
    solver.set_max_iterations(last ? full_iterations : retry_iterations);
    TakeoffPoint p = solve_at(v, start);
    solver.set_max_iterations(full_iterations);
    return p;
  };
  // From each start in turn until one converges (the last attempt is kept either way).
  auto solve_from = [&](double v, const std::vector<Attitude>& starts) {
    TakeoffPoint p;
    for (size_t k = 0; k < starts.size(); ++k) {
      if (k > 0) drop_failed_at(v);
      p = attempt(v, starts[k], k + 1 == starts.size());
      if (p.eq.converged) break;
    }
    return p;
  };
  // Continuation from `from` to speed v; where the solve fails, halve the way (three times at
  // most) so that each solve starts from a nearer attitude.
  std::function<TakeoffPoint(const TakeoffPoint&, double, int)> advance =
      [&](const TakeoffPoint& from, double v, int depth) {
        TakeoffPoint p = attempt(v, from.eq.attitude, depth >= 3);
        if (p.eq.converged || depth >= 3) return p;
        const TakeoffPoint mid = advance(from, 0.5 * (from.speed_m_s + v), depth + 1);
        if (!mid.eq.converged) return mid;
        drop_failed_at(v);
        return advance(mid, v, depth + 1);
      };
  auto finish = [&]() {
    std::sort(out.sweep.begin(), out.sweep.end(),
              [](const TakeoffPoint& a, const TakeoffPoint& b) { return a.speed_m_s < b.speed_m_s; });
    out.reynolds_solves = solves;
    out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  };

  // At rest: contact alone. Start flat, the lowest point a few sigma from the disk. Or the
  // given continuation state.
  double v0 = 0.0;
  Attitude start;
  start.pitch_rad = 0.0;
  start.roll_rad = 0.0;
  if (opt.start_speed_m_s > 0.0) {
    v0 = opt.start_speed_m_s;
    start = opt.start_attitude;
  } else {
    double least = 0.0, x = 0.0, y = 0.0;
    Attitude zero;
    zero.fly_height_m = 0.0;
    zero.pitch_rad = 0.0;
    zero.roll_rad = 0.0;
    solver.min_spacing(zero, least, x, y);
    start.fly_height_m = 3.0 * c.contact.sigma_m - least;
  }
  TakeoffPoint prev = solve_at(v0, start);
  if (!prev.eq.converged) {
    out.message = (v0 > 0.0 ? "no steady attitude at the start speed: " : "no contact equilibrium at rest: ") +
                  prev.eq.message;
    return finish();
  }
  // g(v) = ln(F_c / f0) - ln(criterion): > 0 in contact, < 0 flying.
  auto g = [&](const TakeoffPoint& p) {
    return std::log(std::max(p.eq.loads.contact.force_N / f0, 1e-300)) - std::log(opt.criterion);
  };
  if (g(prev) <= 0.0) {
    out.message = "already flying at the start speed";
    return finish();
  }
  const double dv = opt.speed_step_m_s > 0.0 ? opt.speed_step_m_s : vmax / opt.steps;
  const int kmax = std::max(1, static_cast<int>(std::ceil((4.0 * vmax - v0) / dv)));
  TakeoffPoint hi;
  bool bracketed = false;
  for (int k = 1; k <= kmax; ++k) {
    const double v = v0 + k * dv;
    TakeoffPoint p = advance(prev, v, 0);
    if (!p.eq.converged) {
      char b[160];
      std::snprintf(b, sizeof b, "steady solve failed at %.4g m/s: ", v);
      out.message = b + p.eq.message;
      return finish();
    }
    if (g(p) <= 0.0) {
      hi = p;
      bracketed = true;
      break;
    }
    prev = p;
  }
  if (!bracketed) {
    char b[200];
    std::snprintf(b, sizeof b, "no take-off up to %.4g m/s: the contact force is still %.3g of the preload",
                  v0 + kmax * dv, prev.eq.loads.contact.force_N / f0);
    out.message = b;
    return finish();
  }
  // Illinois on [prev, hi]: g(prev) > 0 >= g(hi).
  TakeoffPoint lo = prev;
  double glo = g(lo), ghi = g(hi);
  int side = 0;
  for (int it = 0; it < 60 && hi.speed_m_s - lo.speed_m_s > opt.speed_tolerance * hi.speed_m_s; ++it) {
    double v = (lo.speed_m_s * ghi - hi.speed_m_s * glo) / (ghi - glo);
    const double w = hi.speed_m_s - lo.speed_m_s;
    // keep the trial inside the bracket, off its ends (bisection fallback)
    if (!(v > lo.speed_m_s + 0.02 * w && v < hi.speed_m_s - 0.02 * w)) v = lo.speed_m_s + 0.5 * w;
    // from the contact side, else from the flying side, else from the attitude interpolated
    // between them (near take-off the attitude can change fast with the speed)
    const double t = (v - lo.speed_m_s) / w;
    Attitude mix;
    mix.fly_height_m = (1 - t) * lo.eq.attitude.fly_height_m + t * hi.eq.attitude.fly_height_m;
    mix.pitch_rad = (1 - t) * lo.eq.attitude.pitch_rad + t * hi.eq.attitude.pitch_rad;
    mix.roll_rad = (1 - t) * lo.eq.attitude.roll_rad + t * hi.eq.attitude.roll_rad;
    TakeoffPoint p = solve_from(v, {lo.eq.attitude, hi.eq.attitude, mix});
    if (!p.eq.converged) {
      out.message = "steady solve failed while locating the take-off speed: " + p.eq.message;
      return finish();
    }
    const double gp = g(p);
    if (gp > 0.0) {
      lo = p, glo = gp;
      if (side == -1) ghi *= 0.5;
      side = -1;
    } else {
      hi = p, ghi = gp;
      if (side == 1) glo *= 0.5;
      side = 1;
    }
  }
  // The take-off point: the bracket end nearest the criterion, refined by interpolation.
  const TakeoffPoint& best = std::fabs(g(lo)) < std::fabs(g(hi)) ? lo : hi;
  out.found = true;
  out.take_off_velocity_m_s = best.speed_m_s;
  out.take_off_rpm = best.rpm;
  out.at_take_off = best.eq;
  out.take_off_fly_height_m = take_off_spacing(best.eq);
  return finish();
}

}  // namespace liftoff
