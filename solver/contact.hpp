#pragma once
// Asperity contact between the slider and the disk: Chang-Etsion-Bogy (elastic-plastic,
// default) or Greenwood-Williamson, on a lookup table built once per run. See docs/contact.md
// for the model, the table, the asymptotes and the sign conventions.
#include <string>
#include <vector>

#include "kernels/contact.hpp"
#include "kernels/types.hpp"
#include "solver/case.hpp"

namespace liftoff {

struct Clearance;  // solver/geometry.hpp

/// Contact loads on the slider, SI units. Moments follow the air-bearing moments of the paper's
/// eq. (3): pitch M = sum p (x_g - x) dA (> 0 raises the leading edge, i.e. increases pitch),
/// roll M = sum p (y_g - y) dA (> 0 increases roll, bringing the y = W side closer to the disk).
struct ContactForces {
  double force_N = 0.0;                   ///< normal contact force (pushes the slider away)
  double pitch_moment_Nm = 0.0;           ///< of the normal force about the cg
  double roll_moment_Nm = 0.0;
  double friction_N = 0.0;                ///< |Coulomb friction| = mu force_N, along the disk velocity
  double friction_pitch_moment_Nm = 0.0;  ///< -mu cos(skew) sum p (h_cg + d) dA
  double friction_roll_moment_Nm = 0.0;   ///< +mu sin(skew) sum p (h_cg + d) dA
  double real_area_m2 = 0.0;              ///< real (asperity) contact area
  int cells_in_contact = 0;               ///< cells with p_c > 0 (d < h_hi sigma)
};

/// Owns the device table (and its host mirror) for one contact parameter set and evaluates the
/// contact pressure, forces and moments. Construct once at set-up; evaluate() allocates nothing.
class AsperityContact {
 public:
  /// Default target for the table's relative error (both integrals, whole table).
  static constexpr double kDefaultAccuracy = 1e-8;

  /// Builds the table for c (no table when c.model == None: then every load is zero).
  /// accuracy: target relative error of the table; the spacing is chosen from it by refining
  /// until the error measured at every interval midpoint is below it. Throws InputError naming
  /// source_file and the field for non-physical parameters.
  explicit AsperityContact(const Contact& c, double accuracy = kDefaultAccuracy,
                        const std::string& source_file = "");

  bool enabled() const { return enabled_; }

  /// Forces and moments of the contact pressure on control volumes with centres (cx, cy) and
  /// widths (wx, wy), m, for the separation field spacing_m (nx, ny), m. x_g_m, y_g_m: centre of
  /// gravity; cg_height_m: height of the cg above the slider surface at a contact (the friction
  /// arm is cg_height_m + d, the paper's eq. (4) h_cg); skew_rad: CML skew (disk velocity
  /// (cos, -sin) in slider axes); friction_coefficient >= 0. pressure_out, when not empty, must
  /// be (nx, ny) and receives the contact pressure (Pa). One parallel_reduce; only the sums come
  /// back to the host. Throws Error if any spacing is not finite.
  ContactForces evaluate(ConstView2D spacing_m, ConstView1D cx_m, ConstView1D cy_m,
                         ConstView1D wx_m, ConstView1D wy_m, double x_g_m, double y_g_m,
                         double cg_height_m, double skew_rad, double friction_coefficient,
                         View2D pressure_out = View2D()) const;
  /// The same with the control volumes of a Clearance.
  ContactForces evaluate(ConstView2D spacing_m, const Clearance& clearance, double x_g_m,
                         double y_g_m, double cg_height_m, double skew_rad,
                         double friction_coefficient, View2D pressure_out = View2D()) const;

  /// Per-cell contact pressure (Pa) and real-area fraction (area_fraction may be empty).
  void pressure_field(ConstView2D spacing_m, View2D pressure_Pa, View2D area_fraction) const;
  /// The same on 1-D Views (diagnostics and tests).
  void pressure_field(ConstView1D spacing_m, View1D pressure_Pa, View1D area_fraction) const;

  /// Host evaluation (host mirror of the table, same lookup code) of the nondimensional
  /// integrals G_p, G_a at h = d/sigma, and of the SI pressure and area fraction at d (m).
  void integrals_host(double h, double& gp, double& ga) const;
  double pressure_Pa(double d_m) const;
  double area_fraction(double d_m) const;

  /// The integrals by direct adaptive quadrature (what the table is built from; slow).
  void integrals_exact(double h, double& gp, double& ga) const;

  const ContactTableParams& table_params() const { return p_; }
  const ContactScales& scales() const { return s_; }
  TableView table() const { return coef_; }
  double table_spacing() const { return p_.n_intervals > 0 ? 1.0 / p_.inv_dh : 0.0; }
  /// Largest relative error measured at the interval midpoints of the final table.
  double table_error() const { return table_error_; }
  double accuracy_target() const { return accuracy_; }
  /// omega_c (m) and omega_c / sigma (infinite for GW).
  double critical_interference_m() const { return omega_c_m_; }
  double omega_c_over_sigma() const;

  /// omega_c = (pi K H / (2E))^2 R with H = 2.8 Y and K = 0.454 + 0.41 nu.
  static double critical_interference_m(const Contact& c);

 private:
  void build_table();

  Contact c_;
  bool enabled_ = false;
  double accuracy_ = kDefaultAccuracy;
  double omega_c_m_ = 0.0;
  double table_error_ = 0.0;
  ContactTableParams p_;
  ContactScales s_;
  TableView coef_;
  HostView1D coef_host_;
};

}  // namespace liftoff
