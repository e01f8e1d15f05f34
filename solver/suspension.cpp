// Slider + suspension structure for the take-off run (solver/suspension.hpp).
#include "solver/suspension.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <filesystem>

#include "solver/case_internal.hpp"
#include "solver/error.hpp"
#include "solver/toml_parse.hpp"

namespace liftoff {

namespace {

constexpr double kDensity = 4300.0;  // Al2O3-TiC, kg/m^3

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

double modal_number(const std::string& path, const toml::table& t, const std::string& field,
                    const char* key, bool required, double fallback) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (required) throw InputError(path, line_of(t), field + "." + key, "required field missing");
    return fallback;
  }
  double v = 0.0;
  if (auto f = n->as_floating_point())
    v = f->get();
  else if (auto i = n->as_integer())
    v = static_cast<double>(i->get());
  else
    throw InputError(path, line_of(*n), field + "." + key, "expected a number");
  if (!std::isfinite(v)) throw InputError(path, line_of(*n), field + "." + key, "not a finite number");
  return v;
}

}  // namespace

std::vector<SuspensionMode> read_modal_file(const std::string& path) {
  const std::string text = detail::read_text_file(path);
  const toml::table root = detail::parse_toml(text, path);
  for (const auto& [k, v] : root)
    if (k.str() != "mode")
      throw InputError(path, line_of(v), std::string(k.str()), "unknown key (expected [[mode]] tables)");
  const toml::array* modes = root["mode"].as_array();
  if (!modes || modes->empty())
    throw InputError(path, 0, "mode", "no [[mode]] table: a modal suspension needs at least one mode");
  std::vector<SuspensionMode> out;
  for (size_t k = 0; k < modes->size(); ++k) {
    const std::string field = "mode[" + std::to_string(k + 1) + "]";
    const toml::table* t = (*modes)[k].as_table();
    if (!t) throw InputError(path, line_of((*modes)[k]), field, "expected a table");
    for (const auto& [key, v] : *t) {
      const std::string ks(key.str());
      if (ks != "name" && ks != "modal_mass_kg" && ks != "frequency_Hz" && ks != "damping_ratio" &&
          ks != "participation")
        throw InputError(path, line_of(v), field + "." + ks,
                         "unknown key (known: name, modal_mass_kg, frequency_Hz, damping_ratio, "
                         "participation)");
    }
    SuspensionMode m;
    if (const toml::node* n = t->get("name")) {
      if (!n->is_string()) throw InputError(path, line_of(*n), field + ".name", "expected a string");
      m.name = n->as_string()->get();
    }
    m.modal_mass_kg = modal_number(path, *t, field, "modal_mass_kg", true, 0.0);
    m.frequency_Hz = modal_number(path, *t, field, "frequency_Hz", true, 0.0);
    m.damping_ratio = modal_number(path, *t, field, "damping_ratio", false, 0.0);
    if (!(m.modal_mass_kg > 0.0))
      throw InputError(path, line_of(*t->get("modal_mass_kg")), field + ".modal_mass_kg", "must be > 0");
    if (!(m.frequency_Hz >= 0.0))
      throw InputError(path, line_of(*t->get("frequency_Hz")), field + ".frequency_Hz", "must be >= 0");
    if (!(m.damping_ratio >= 0.0 && m.damping_ratio < 10.0))
      throw InputError(path, line_of(*t), field + ".damping_ratio", "must lie in [0, 10)");
    const toml::node* pn = t->get("participation");
    if (!pn) throw InputError(path, line_of(*t), field + ".participation", "required field missing");
    const toml::array* pa = pn->as_array();
    if (!pa || pa->size() != 3)
      throw InputError(path, line_of(*pn), field + ".participation",
                       "expected 3 numbers: [vertical m, pitch rad, roll rad] per unit modal coordinate");
    for (int d = 0; d < 3; ++d) {
      const toml::node& e = (*pa)[d];
      double v = 0.0;
      if (auto f = e.as_floating_point())
        v = f->get();
      else if (auto i = e.as_integer())
        v = static_cast<double>(i->get());
      else
        throw InputError(path, line_of(e), field + ".participation", "expected numbers");
      if (!std::isfinite(v)) throw InputError(path, line_of(e), field + ".participation", "not finite");
      m.participation[d] = v;
    }
    out.push_back(m);
  }
  return out;
}

SliderInertia slider_inertia(const Slider& s) {
  SliderInertia in;
  const double L = s.length_m, W = s.width_m, T = s.thickness_m;
  in.mass_kg = s.mass_kg > 0.0 ? s.mass_kg : kDensity * L * W * T;
  in.pitch_kg_m2 = s.pitch_inertia_kg_m2 > 0.0 ? s.pitch_inertia_kg_m2 : in.mass_kg * (L * L + T * T) / 12.0;
  in.roll_kg_m2 = s.roll_inertia_kg_m2 > 0.0 ? s.roll_inertia_kg_m2 : in.mass_kg * (W * W + T * T) / 12.0;
  in.cg_x_m = s.cg_x_m >= 0.0 ? s.cg_x_m : 0.5 * L;
  in.cg_y_m = s.cg_y_m >= 0.0 ? s.cg_y_m : 0.5 * W;
  return in;
}

Eigen::Vector3d attitude_to_q(const Attitude& a, double L, double W, double xc, double yc) {
  return {a.fly_height_m + a.pitch_rad * (L - xc) - a.roll_rad * (yc - 0.5 * W), a.pitch_rad,
          a.roll_rad};
}

Attitude q_to_attitude(const Eigen::Vector3d& q, double L, double W, double xc, double yc) {
  Attitude a;
  a.pitch_rad = q[1];
  a.roll_rad = q[2];
  a.fly_height_m = q[0] - q[1] * (L - xc) + q[2] * (yc - 0.5 * W);
  return a;
}

StructureModel build_structure(const Case& c, const Eigen::Vector3d& q0) {
  StructureModel s;
  s.inertia = slider_inertia(c.slider);
  s.q0 = q0;
  const Suspension& u = c.suspension;
  s.load_x_m = u.load_x_m >= 0.0 ? u.load_x_m : 0.5 * c.slider.length_m;
  s.load_y_m = u.load_y_m >= 0.0 ? u.load_y_m : 0.5 * c.slider.width_m;
  const Eigen::Vector3d a(1.0, s.inertia.cg_x_m - s.load_x_m, s.inertia.cg_y_m - s.load_y_m);
  // Constant loads of the suspension on the slider, in q.
  Eigen::Vector3d fq = -u.preload_N * a;
  if (u.modal_file.empty()) {
    s.n = 3;
    s.modal = false;
    s.M = Eigen::Vector3d(s.inertia.mass_kg, s.inertia.pitch_kg_m2, s.inertia.roll_kg_m2).asDiagonal();
    s.K = u.vertical_stiffness_N_per_m * a * a.transpose();
    s.C = u.vertical_damping_N_s_per_m * a * a.transpose();
    s.C(1, 1) += u.pitch_damping_Nm_s_per_rad;
    s.C(2, 2) += u.roll_damping_Nm_s_per_rad;
    if (u.use_stiffness) {
      s.K(1, 1) += u.pitch_stiffness_Nm_per_rad;
      s.K(2, 2) += u.roll_stiffness_Nm_per_rad;
      fq[1] += u.pitch_stiffness_Nm_per_rad * (u.static_pitch_rad - q0[1]);
      fq[2] += u.roll_stiffness_Nm_per_rad * (u.static_roll_rad - q0[2]);
    } else {
      fq[1] += u.pitch_torque_Nm;
      fq[2] += u.roll_torque_Nm;
    }
    s.G = Eigen::Matrix3d::Identity();
    s.f0 = fq;
    return s;
  }
  if (u.use_stiffness)
    throw InputError(c.source_file, 0, "suspension.use_stiffness",
                     "a modal suspension carries its own stiffness: use the static torques "
                     "(use_stiffness = false) with modal_file");
  const std::string p = detail::path_beside(c.source_file, u.modal_file);
  if (!std::filesystem::exists(p))
    throw InputError(c.source_file, 0, "suspension.modal_file",
                     "the modal suspension file '" + p + "' does not exist");
  s.modes = read_modal_file(p);
  s.modal = true;
  s.n = static_cast<int>(s.modes.size());
  s.M = Eigen::MatrixXd::Zero(s.n, s.n);
  s.C = Eigen::MatrixXd::Zero(s.n, s.n);
  s.K = Eigen::MatrixXd::Zero(s.n, s.n);
  s.G = Eigen::MatrixXd::Zero(3, s.n);
  for (int k = 0; k < s.n; ++k) {
    const SuspensionMode& m = s.modes[k];
    const double w = 2.0 * M_PI * m.frequency_Hz;
    s.M(k, k) = m.modal_mass_kg;
    s.K(k, k) = m.modal_mass_kg * w * w;
    s.C(k, k) = 2.0 * m.damping_ratio * m.modal_mass_kg * w;
    for (int d = 0; d < 3; ++d) s.G(d, k) = m.participation[d];
  }
  // The modes must move every slider degree of freedom, or the air bearing cannot hold it.
  Eigen::MatrixXd Gs = s.G;  // rows scaled to unit size: metres and radians do not compare
  bool zero_row = false;
  for (int d = 0; d < 3; ++d) {
    const double r = Gs.row(d).cwiseAbs().maxCoeff();
    if (r > 0.0) Gs.row(d) /= r; else zero_row = true;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Gs);
  svd.setThreshold(1e-9);
  if (zero_row || svd.rank() < 3)
    throw InputError(p, 0, "mode[*].participation",
                     "the modes' participations do not span (vertical, pitch, roll): the slider "
                     "needs at least three independent modes");
  fq[1] += u.pitch_torque_Nm;  // the static torques act on the slider as in the static solver
  fq[2] += u.roll_torque_Nm;
  s.f0 = s.G.transpose() * fq;
  return s;
}

}  // namespace liftoff
