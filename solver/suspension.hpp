#pragma once
// The slider and its suspension as a linear structure with nonlinear bearing loads, for the
// take-off run (docs/takeoff.md, "equations of motion"):
//   M eta'' + C eta' + K eta = f0 + G^T Q(q),   q = q0 + G eta,
// q = (h_cg, pitch, roll): the reference-plane spacing under the centre of gravity and the
// attitude angles (CML signs, docs/conventions.md); Q = (F, M_pitch, M_roll) are the air-bearing,
// contact and friction loads about the centre of gravity with the paper's eq. (3) signs (the
// virtual work of an upward force f at (x, y) is f (dh_cg + (x_cg - x) dpitch + (y_cg - y) droll)).
//
// Lumped suspension (default): eta = q - q0, G = I, M = diag(m, I_pitch, I_roll);
//   the preload acts at the load point a = (1, x_cg - x_l, y_cg - y_l): f0 = -preload a + torques;
//   vertical stiffness and damping act on the load point's height: K = k_z a a^T, C = c_z a a^T;
//   pitch/roll damping diag(0, c_p, c_r); pitch/roll stiffness as in the static solver: with
//   use_stiffness the torques are k (PSA - pitch), k (RSA - roll) (in K and f0), otherwise the
//   static torques are constant (as the static solver has them). Springs act about q0, the
//   run's rest attitude; the static solver has no vertical spring (a 25 N/m spring over the
//   30 nm of a take-off changes the load by 2e-5 of a 3.5 gf preload).
// Modal suspension (suspension.modal_file): eta are the modal coordinates of the head-gimbal
//   assembly with the slider attached, M, C, K diagonal from the modal masses, frequencies and
//   damping ratios, G the participation of each mode in (h_cg, pitch, roll) (docs/modal-file.md);
//   the slider's own mass and inertia are part of the modes and not added again.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "solver/case.hpp"

namespace liftoff {

struct SuspensionMode {
  std::string name;
  double modal_mass_kg = 0.0;
  double frequency_Hz = 0.0;
  double damping_ratio = 0.0;
  double participation[3] = {0, 0, 0};  ///< (m, rad, rad) per unit modal coordinate
};

/// Reads a modal suspension file (TOML, docs/modal-file.md). InputError naming file, line and
/// field for anything wrong.
std::vector<SuspensionMode> read_modal_file(const std::string& path);

/// Mass, inertia and centre of gravity of the slider (the case's values or a uniform
/// Al2O3-TiC block, 4300 kg/m^3).
struct SliderInertia {
  double mass_kg = 0.0, pitch_kg_m2 = 0.0, roll_kg_m2 = 0.0;
  double cg_x_m = 0.0, cg_y_m = 0.0;
};
SliderInertia slider_inertia(const Slider& s);

struct StructureModel {
  int n = 3;                        ///< degrees of freedom (3 lumped, modes otherwise)
  bool modal = false;
  Eigen::MatrixXd M, C, K, G;       ///< n x n, n x n, n x n, 3 x n
  Eigen::VectorXd f0;               ///< n
  Eigen::Vector3d q0;               ///< rest attitude (h_cg, pitch, roll) at eta = 0
  SliderInertia inertia;
  double load_x_m = 0.0, load_y_m = 0.0;
  std::vector<SuspensionMode> modes;  ///< modal only
};

/// Builds the structure for case c about the rest attitude q0. The modal file path is taken
/// relative to the case file's folder when relative. Throws InputError for bad input.
StructureModel build_structure(const Case& c, const Eigen::Vector3d& q0);

/// q = (h_cg, pitch, roll) <-> the attitude (nominal fly height at the trailing-edge centre).
Eigen::Vector3d attitude_to_q(const Attitude& a, double length_m, double width_m, double cg_x_m,
                              double cg_y_m);
Attitude q_to_attitude(const Eigen::Vector3d& q, double length_m, double width_m, double cg_x_m,
                       double cg_y_m);

}  // namespace liftoff
