#pragma once
// The case: everything that defines one liftoff run, in SI units throughout (m, kg, s, Pa, rad,
// N). Readers (TOML: solver/case_toml.cpp, CML: solver/cml_reader.cpp) fill it; the solvers read
// it. Coordinates follow CML Air (docs/conventions.md): x from the leading edge (x = 0) to the
// trailing edge (x = length), y from the y = 0 edge to y = width (+y toward the disk's outer
// diameter); recess > 0 is farther from the disk.
#include <array>
#include <string>
#include <vector>

namespace liftoff {

struct Vec2 {
  double x = 0.0, y = 0.0;
};

/// Wall profile: recess depth as a function of the distance normal to a rail edge, measured
/// outward (the first distance may be negative: the wall then starts inside the polygon).
struct WallProfile {
  std::vector<double> distance_m;
  std::vector<double> depth_m;  ///< absolute recess depth, same datum as rail depths
};

enum class RailType {
  Step,   ///< flat rail at one recess depth
  Plane,  ///< recess is the plane through the depths given at the first three vertices
};

struct Rail {
  std::string name;
  RailType type = RailType::Step;
  std::vector<Vec2> vertices_m;  ///< polygon, either orientation, >= 3 vertices
  /// Wall profile of the edge from vertex k to vertex k+1 (wrapping): 0 = sharp step, else a
  /// 1-based index into Slider::walls. Empty means all zero.
  std::vector<int> edge_wall;
  double depth_m = 0.0;                       ///< Step rails
  std::array<double, 3> plane_depth_m{0, 0, 0};  ///< Plane rails: depth at vertices 0, 1, 2
};

struct PointOfInterest {
  std::string name;
  double x_m = 0.0, y_m = 0.0;
};

struct Slider {
  double length_m = 0.0;     ///< xl
  double width_m = 0.0;      ///< yl
  double thickness_m = 0.0;  ///< zl: also the moment arm of the friction force
  double mass_kg = 0.0;                ///< 0: computed from the size and density 4300 kg/m^3 (Al2O3-TiC)
  double pitch_inertia_kg_m2 = 0.0;    ///< 0: computed as a uniform block
  double roll_inertia_kg_m2 = 0.0;     ///< 0: computed as a uniform block
  double cg_x_m = -1.0, cg_y_m = -1.0; ///< centre of gravity; negative: the geometric centre
  std::vector<Rail> rails;             ///< later rails paint over earlier ones
  std::vector<WallProfile> walls;
  double base_recess_m = 0.0;          ///< recess wherever no rail covers the point
  double taper_length_m = 0.0;
  double taper_angle_rad = 0.0;
  double crown_m = 0.0;   ///< + moves mid-length toward the disk
  double camber_m = 0.0;  ///< + moves the centreline y = W/2 toward the disk
  double twist_m = 0.0;   ///< + moves corners (L, W) and (0, 0) toward the disk
  std::vector<PointOfInterest> poi;  ///< poi[0] is the read/write element by convention
};

/// Disk speed against time, for the take-off run.
struct SpinUp {
  enum class Kind { Ramp, Table, Exponential };
  Kind kind = Kind::Ramp;
  double acceleration_rpm_per_s = 0.0;  ///< Ramp: rpm(t) = min(a t, final_rpm)
  double final_rpm = 0.0;               ///< Ramp and Exponential
  double time_constant_s = 0.0;         ///< Exponential: rpm(t) = final (1 - exp(-t/tau))
  std::vector<double> table_time_s, table_rpm;  ///< Table: piecewise linear
};

struct Disk {
  /// Operating points: radius and skew go in pairs; each rpm is run at each radius (CML Air).
  std::vector<double> radius_m;
  std::vector<double> skew_rad;  ///< + : the flow has a component toward -y (CML Air)
  std::vector<double> rpm;
  SpinUp spinup;
};

enum class SlipModel { Continuum, FirstOrder, SecondOrder, FukuiKaneko, UserPolynomial };

struct Air {
  bool standard_air = false;      ///< true: p, mu, lambda from temperature and altitude (CML rule)
  double temperature_C = 25.0;
  std::vector<double> altitude_m{0.0};
  double ambient_pressure_Pa = 101325.0;
  double viscosity_Pa_s = 1.806e-5;
  double mean_free_path_m = 63.5e-9;
  SlipModel slip = SlipModel::FukuiKaneko;
  double accommodation = 1.0;        ///< first-order slip: a = (2 - alpha)/alpha
  double user_beta = 6.0, user_gamma = 6.0;  ///< UserPolynomial: Q = 1 + beta Kn + gamma Kn^2
};

struct Suspension {
  double preload_N = 0.0;
  double load_x_m = -1.0, load_y_m = -1.0;  ///< load point; negative: the geometric centre
  double pitch_torque_Nm = 0.0;   ///< applied static torque (used when !use_stiffness)
  double roll_torque_Nm = 0.0;
  double static_pitch_rad = 0.0;  ///< pitch static attitude (PSA)
  double static_roll_rad = 0.0;   ///< roll static attitude (RSA)
  bool use_stiffness = false;     ///< torques = (PSA - pitch) k_pitch, (RSA - roll) k_roll
  double vertical_stiffness_N_per_m = 0.0;
  double pitch_stiffness_Nm_per_rad = 0.0;
  double roll_stiffness_Nm_per_rad = 0.0;
  double vertical_damping_N_s_per_m = 0.0;
  double pitch_damping_Nm_s_per_rad = 0.0;
  double roll_damping_Nm_s_per_rad = 0.0;
  std::string modal_file;  ///< optional modal suspension (docs/case-format.md); empty: lumped
};

enum class ContactModel { None, GreenwoodWilliamson, ChangEtsionBogy };

struct Contact {
  ContactModel model = ContactModel::None;
  double sigma_m = 0.0;             ///< std. dev. of asperity summit heights
  double density_per_m2 = 0.0;      ///< eta
  double asperity_radius_m = 0.0;   ///< R
  double elastic_modulus_Pa = 0.0;  ///< composite E, used as given (as CML Air does)
  double poisson_ratio = 0.3;
  double yield_strength_Pa = 0.0;   ///< Y; hardness H = 2.8 Y
  double friction_coefficient = 0.0;
  // Present in CML inputs; liftoff refuses to run with these switched on (not modelled).
  bool intermolecular = false;
  double hamaker_A = 0.0, hamaker_B = 0.0;
  double electrostatic_potential_V = 0.0;
};

enum class DiffScheme { Upwind, Hybrid, PowerLaw, Central, Exponential };

/// Reynolds face coefficient Q̂ P H^3: at the face's mean spacing (liftoff's default for TOML
/// cases), or CML Air's two-point rule over the face's shallowest and deepest sampled spacing,
/// weighted so that the weighted spacing is the face mean (kernels/reynolds_stencil.hpp
/// reynolds_face_flux; the default for CML run.dat input). TOML numerics.face_rule "mean" | "cml".
enum class FaceRule { Mean, CmlExtremes };

struct GridSection {
  double end_m = 0.0;  ///< section end position (last section ends at the slider edge)
  int end_index = 0;   ///< index of the last node of the section
  double ratio = 1.0;  ///< geometric expansion ratio of the cell sizes in the section
};

struct RefineRegion {
  double lower_m = 0.0, upper_m = 0.0, amount = 1.0;
};

enum class AdaptRule { Liftoff, Cml };

struct GridSpec {
  int nx = 129, ny = 129;
  /// Graded tensor-product grid: sections along x and y; empty = uniform.
  std::vector<GridSection> x_sections, y_sections;
  bool symmetric_y = false;
  // Pressure-adapted grid (CML's iadpt/difmax/decay...)
  int adapt = 0;  ///< 0 none; 1 adapt (first case); 2 adapt for every case
  double difmax_x = 100.0, decay_x = 50.0, difmax_y = 40.0, decay_y = 50.0;
  int ipmax_x = 0, ipmax_y = 0;
  int adapt_mode_x = 1;  ///< 0: spacing gradient, other: pressure gradient (as CML code does)
  std::vector<RefineRegion> x_regions, y_regions;
  /// Adaptation rule (docs/grid-adaptation.md): liftoff's (square-root density, smoothed) or
  /// CML Air's (gradient density, nodes snapped to rail vertices); CML run.dat input uses "cml".
  AdaptRule adapt_rule = AdaptRule::Liftoff;
  int geometry_subsamples = 4;  ///< sub-cell samples per direction for area-averaged recess
};

/// A uniform nx x ny grid: the graded sections, which refer to node indices of the old size,
/// are cleared (adaptation settings are kept).
inline void set_uniform_grid(GridSpec& g, int nx, int ny) {
  g.nx = nx;
  g.ny = ny;
  g.x_sections.clear();
  g.y_sections.clear();
}

struct Numerics {
  GridSpec grid;
  DiffScheme scheme = DiffScheme::PowerLaw;
  FaceRule face_rule = FaceRule::Mean;
  double reynolds_tolerance = 1e-7;
  double equilibrium_tolerance = 1e-4;
  int multigrid_levels = 0;  ///< 0 = as many as the grid allows
  bool compute_stiffness = true;
};

/// Initial or prescribed attitude, CML's reference plane (docs/conventions.md).
struct Attitude {
  double fly_height_m = 10e-9;  ///< nominal fly height: reference-plane spacing at TE centre
  double pitch_rad = 1e-4;      ///< + : leading edge farther from the disk
  double roll_rad = 0.0;        ///< + : the y = W side closer to the disk
};

struct Outputs {
  std::string directory = "liftoff-out";
  bool write_vtk = true;
  bool write_png = true;
};

/// Values of a CML Air run.dat that have no other home in the case, kept so that a converted
/// case says everything the run.dat said (docs/cml-compatibility.md: what liftoff honours).
/// istiff lives in Numerics::compute_stiffness, iadpt in GridSpec::adapt.
struct CmlRunControl {
  bool present = false;  ///< the case came from a run.dat (or a TOML [cml] section)
  int isolv = 1;  ///< 0 fixed attitude, 1 equilibrium, 2 geometry only, 3 gap extrapolation
  int ioldg = 0;  ///< 1: CML reads x.dat/y.dat (liftoff does not)
  int isave = 0;  ///< 0 none, 1 first case, 2 every case
  int sort = 0;   ///< 1: runs sorted by radius (else by |skew|)
  /// CML's own grid size (16k+1, clamped to 33..993); liftoff uses GridSpec::nx/ny as given.
  int nx_rounded = 0, ny_rounded = 0;
  bool output_shear = false;
  bool do_humidity = false;
  double humidity_percent = 0.0;
  // Sensitivity increments (any non-zero one makes CML add +/- runs; liftoff does not).
  double crown_inc_m = 0.0, camber_inc_m = 0.0, twist_inc_m = 0.0;
  double taper_length_inc_m = 0.0, taper_angle_inc_rad = 0.0, load_inc_N = 0.0;
  double pitch_torque_inc_Nm = 0.0, roll_torque_inc_Nm = 0.0, recess_inc_m = 0.0;
  int iwscale = 0;
};

/// The take-off run (liftoff takeoff, solver/takeoff.hpp; docs/takeoff.md).
struct Dynamics {
  enum class Mode {
    Hybrid,  ///< dynamic start-up, then the quasi-static continuation to take-off (default)
    Dynamic  ///< time integration all the way to take-off (validation)
  };
  Mode mode = Mode::Hybrid;
  double newmark_beta = 0.25;   ///< Newmark-beta (1/4, 1/2: average acceleration)
  double newmark_gamma = 0.5;
  double start_time_s = 1e-5;   ///< the disk starts turning here (the paper: 0.01 ms)
  /// Hybrid: the dynamic phase lasts at least this long, then until the start-up transient has
  /// decayed (|pitch rate| below decay_pitch_rate over decay_window), at most 4x this long.
  double startup_duration_s = 1e-3;
  double decay_pitch_rate_rad_per_s = 0.05;
  double decay_window_s = 2e-4;
  /// Dynamic mode: the run stops at take-off plus this, or at end_time_s (0: no limit).
  double after_takeoff_s = 1e-4;
  double end_time_s = 0.0;
  double dt_s = 1e-7;           ///< fixed step, or the first step with adaptive
  bool adaptive = true;
  double dt_min_s = 1e-10, dt_max_s = 2e-5;
  /// Adaptive: local error bound on the displacement (angles times the slider length), m.
  double error_tolerance_m = 5e-12;
  /// Coupling iteration per step: converged when the displacement change (fly height in nm,
  /// angles in urad) is at most this relative to max(|value|, 1 nm or 1 urad).
  double coupling_tolerance = 1e-4;
  int max_coupling_iterations = 25;
  /// Nonlinear tolerance of each time step's Reynolds solve (relative pressure update; the
  /// steady solves keep numerics.reynolds_tolerance): 1e-6 lets a well warm-started step
  /// converge in one Newton iteration while the forces stay 100x finer than the coupling.
  double reynolds_tolerance = 1e-6;
  /// Hybrid: speed step of the quasi-static continuation (m/s).
  double qs_speed_step_m_s = 0.05;
  double snapshot_interval_s = 2.5e-5;  ///< field snapshots (0: none)
  int checkpoint_every = 500;         ///< steps between checkpoints (0: none)
};

struct Case {
  std::string name;
  std::string source_file;  ///< where it was read from (for messages)
  Slider slider;
  Disk disk;
  Air air;
  Suspension suspension;
  Contact contact;
  Numerics numerics;
  Attitude initial;
  /// Normalisation height h_m of the nondimensional Reynolds equation (CML: the initial hm,
  /// at least 5 nm).
  double reference_height_m = 10e-9;
  Outputs outputs;
  Dynamics dynamics;
  CmlRunControl cml;  ///< only meaningful when cml.present
};

/// Checks ranges and consistency; throws InputError naming case.source_file and the field.
void validate(const Case& c);

}  // namespace liftoff
