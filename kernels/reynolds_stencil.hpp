#pragma once
// Patankar control-volume discretisation of the nondimensional generalized Reynolds equation
//   dX(Q̂ P H^3 dX P - Lx P H) + dY(Q̂ P H^3 dY P - Ly P H) = sigma dT(P H)
// on node-centred control volumes. Written as a conservation law for zeta = P H with the flux
//   J = Lambda H P - Gamma grad P,  Gamma = Q̂(PH) P H^3,
// the residual of node P is R_P = sum_faces (outward J . n) length + squeeze(P) (= 0 when solved).
// Face flux from node L to node R (Patankar, Numerical Heat Transfer, ch. 5):
//   J = F P_L + a (P_L - P_R),   a = D A(|F|/D) + max(-F, 0),
//   F = Lambda_f H_f len,  D = Gamma_f len / delta,  Gamma_f at P_f = (P_L + P_R)/2, H_f = face spacing
// with A the scheme function (upwind 1, hybrid max(0, 1 - Pe/2), power law max(0,(1 - Pe/10)^5),
// exponential Pe/(e^Pe - 1), central 1 - Pe/2). The Jacobian (Newton) adds the dependence of
// Gamma on P through a; Picard drops it (frozen coefficients, an M-matrix).
// The assembled system is in delta form, Patankar convention (solver/stencil.hpp):
//   aP dP_P = aE dP_E + aW dP_W + aN dP_N + aS dP_S + b,  b = -R_P.
#include <type_traits>

#include "kernels/flow_factor.hpp"
#include "kernels/types.hpp"

namespace liftoff {

/// Scheme codes (same order as liftoff::DiffScheme).
enum ReynoldsSchemeCode : int { kUpwind = 0, kHybrid = 1, kPowerLaw = 2, kCentral = 3, kExponential = 4 };

/// The power law's A(Pe) = max(0, 1 - Pe/10)^5 and B(Pe) = (1 - Pe/10)^4 (1 + 0.4 Pe) (0 for
/// Pe >= 10), for double or DoublePair lanes.
template <class T>
KOKKOS_FORCEINLINE_FUNCTION void power_law_function(const T& pe, T& A, T& B) {
  const T zero = lanes_of<T>(0.0);
  const T t = lanes_of<T>(1.0) - lanes_of<T>(0.1) * pe;
  const T t2 = t * t, t4 = t2 * t2;
  A = select_greater(zero, t, zero, t4 * t);  // t <= 0 (Pe >= 10): 0
  B = select_greater(zero, t, zero, t4 * (lanes_of<T>(1.0) + lanes_of<T>(0.4) * pe));
}

/// Patankar scheme function A(Pe) (Pe >= 0) and B(Pe) = d(D A(|F|/D))/dD = A - Pe A'(Pe), for a
/// scheme known at compile time (the face-flux kernel is instantiated per scheme).
template <int Scheme>
KOKKOS_FORCEINLINE_FUNCTION void scheme_function(double pe, double& A, double& B) {
  if constexpr (Scheme == kUpwind) {
    A = 1.0;
    B = 1.0;
  } else if constexpr (Scheme == kHybrid) {
    A = kmath::fmax(0.0, 1.0 - 0.5 * pe);
    B = pe < 2.0 ? 1.0 : 0.0;
  } else if constexpr (Scheme == kCentral) {
    A = 1.0 - 0.5 * pe;
    B = 1.0;
  } else if constexpr (Scheme == kExponential) {
    if (pe < 1e-4) {
      A = 1.0 - 0.5 * pe + pe * pe / 12.0;
      B = 1.0 - pe * pe / 12.0;
    } else if (pe > 600.0) {
      A = 0.0;
      B = 0.0;
    } else {
      const double e = kmath::exp(pe);
      A = pe / (e - 1.0);
      B = pe * pe * e / ((e - 1.0) * (e - 1.0));
    }
  } else {  // power law
    static_assert(Scheme == kPowerLaw, "unknown scheme code");
    power_law_function(pe, A, B);
  }
}

/// The flux and its derivatives from the Couette strength F = lam H_f len, the diffusion
/// strength D = Gamma_f len / delta and g H3 (dGamma_f/dP_f) of a face (reynolds_face_flux),
/// for double or (power law) DoublePair lanes.
template <int Scheme, class T>
KOKKOS_FORCEINLINE_FUNCTION void face_flux_tail(bool newton, const T& PL, const T& PR,
                                                const T& F, const T& D, const T& geo,
                                                const T& g, const T& H3, T& J, T& dJdL,
                                                T& dJdR) {
  static_assert(std::is_same<T, double>::value || Scheme == kPowerLaw,
                "face pairs are written for the power law");
  const T zero = lanes_of<T>(0.0);
  const T pe = select_greater(D, zero, lane_fabs(F) / D, lanes_of<T>(1e300));
  T A, B;
  if constexpr (std::is_same<T, double>::value)
    scheme_function<Scheme>(pe, A, B);
  else
    power_law_function(pe, A, B);
  const T a = D * A + lane_fmax(-F, zero);
  J = F * PL + a * (PL - PR);
  dJdL = F + a;
  dJdR = -a;
  if (newton) {
    const T dadP = B * geo * g * H3 * lanes_of<T>(0.5);  // d a / d P_L = d a / d P_R
    dJdL = dJdL + (PL - PR) * dadP;
    dJdR = dJdR + (PL - PR) * dadP;
  }
}

/// reynolds_face_flux with the mean face rule, for one face (T = double) or two at once
/// (T = DoublePair lanes, the power law only: the same operations per lane, so the same bits as
/// two calls).
template <int Scheme, int Kind, class T>
KOKKOS_FORCEINLINE_FUNCTION void face_flux_mean(const FlowFactorDevice& ff, bool newton,
                                                const T& PL, const T& PR, const T& Hf,
                                                const T& lam, const T& len, const T& geo, T& J,
                                                T& dJdL, T& dJdR) {
  const T Pf = lanes_of<T>(0.5) * (PL + PR);
  T q, g;
  ff.evaluate_as<Kind>(Pf * Hf, q, g);
  const T H3 = Hf * Hf * Hf;
  const T D = geo * q * Pf * H3;
  face_flux_tail<Scheme>(newton, PL, PR, lam * Hf * len, D, geo, g, H3, J, dJdL, dJdR);
}

/// Flux from L to R through one face and its derivatives, for scheme code Scheme and flow
/// factor kind Kind (FlowFactorModel::evaluate_as).
/// lam: bearing number normal to the face; len: face length; geo = len / delta (nondim.).
/// Face coefficient Gamma_f = Q̂(P_f H_f) P_f H_f^3 at the mean face spacing H_f, or, with
/// extremes (CML Air's face rule), a two-point rule over the face's shallowest and deepest
/// spacing, Gamma_f = P_f ((1 - w_hi) Q̂(P_f H_lo) H_lo^3 + w_hi Q̂(P_f H_hi) H_hi^3), whose
/// weight w_hi = (H_f - H_lo) / (H_hi - H_lo) makes the weighted spacing the face mean H_f. The
/// Couette part (F = lam H_f len) uses the mean spacing either way.
template <int Scheme, int Kind>
KOKKOS_FORCEINLINE_FUNCTION void reynolds_face_flux(const FlowFactorDevice& ff, bool newton,
                                                    double PL, double PR, double Hf, double lam,
                                                    double len, double geo, double& J,
                                                    double& dJdL, double& dJdR,
                                                    bool extremes = false, double Hlo = 0.0,
                                                    double Hhi = 0.0, double w_hi = 0.5) {
  if (!extremes) {
    face_flux_mean<Scheme, Kind>(ff, newton, PL, PR, Hf, lam, len, geo, J, dJdL, dJdR);
    return;
  }
  const double Pf = 0.5 * (PL + PR);
  double q1, g1, q2, g2;
  ff.evaluate_as<Kind>(Pf * Hlo, q1, g1);
  ff.evaluate_as<Kind>(Pf * Hhi, q2, g2);
  const double l3 = Hlo * Hlo * Hlo, u3 = Hhi * Hhi * Hhi;
  // written as q H3 with H3 = 1 so that the Newton term in face_flux_tail, g H3, is the mean
  // of g H^3
  const double q = (1.0 - w_hi) * q1 * l3 + w_hi * q2 * u3;
  const double g = (1.0 - w_hi) * g1 * l3 + w_hi * g2 * u3;
  face_flux_tail<Scheme>(newton, PL, PR, lam * Hf * len, geo * q * Pf, geo, g, 1.0, J, dJdL,
                         dJdR);
}

/// Calls f(std::integral_constant<int, Scheme>(), std::integral_constant<int, Kind>()) for a
/// scheme code and flow-factor kind (static_cast<int>(FlowFactorKind)) known only at run time:
/// the one place that maps them onto the compile-time instantiations of the face flux. Codes
/// outside the enums take the power law and Fukui-Kaneko (callers that can see bad codes check
/// them first).
template <class F>
KOKKOS_INLINE_FUNCTION void with_face_flux_instance(int scheme, int kind, const F& f) {
  auto with_kind = [&](auto scheme_tag) {
    if (kind == static_cast<int>(FlowFactorKind::Continuum))
      f(scheme_tag, std::integral_constant<int, static_cast<int>(FlowFactorKind::Continuum)>());
    else if (kind == static_cast<int>(FlowFactorKind::Polynomial))
      f(scheme_tag, std::integral_constant<int, static_cast<int>(FlowFactorKind::Polynomial)>());
    else
      f(scheme_tag, std::integral_constant<int, static_cast<int>(FlowFactorKind::FukuiKaneko)>());
  };
  switch (scheme) {
    case kUpwind: with_kind(std::integral_constant<int, kUpwind>()); break;
    case kHybrid: with_kind(std::integral_constant<int, kHybrid>()); break;
    case kCentral: with_kind(std::integral_constant<int, kCentral>()); break;
    case kExponential: with_kind(std::integral_constant<int, kExponential>()); break;
    default: with_kind(std::integral_constant<int, kPowerLaw>());
  }
}

/// reynolds_face_flux with the scheme and the flow-factor kind (ff.kind) chosen at run time, for
/// single evaluations (tests, checks); the per-face kernel is instantiated per scheme and kind.
KOKKOS_INLINE_FUNCTION void reynolds_face_flux(const FlowFactorDevice& ff, int scheme, bool newton,
                                               double PL, double PR, double Hf, double lam,
                                               double len, double geo, double& J, double& dJdL,
                                               double& dJdR, bool extremes = false,
                                               double Hlo = 0.0, double Hhi = 0.0,
                                               double w_hi = 0.5) {
  with_face_flux_instance(scheme, ff.kind, [&](auto s, auto k) {
    reynolds_face_flux<decltype(s)::value, decltype(k)::value>(
        ff, newton, PL, PR, Hf, lam, len, geo, J, dJdL, dJdR, extremes, Hlo, Hhi, w_hi);
  });
}

/// Face fluxes, each face once: x-face i (between nodes i-1 and i, i = 1..nx-1, j < ny) into
/// Jx, dLx, dRx and y-face j (between nodes (i, j-1) and (i, j), j = 1..ny-1, i < nx) into
/// Jy, dLy, dRy (J, dJ/dP_L, dJ/dP_R of reynolds_face_flux, L the lower index). Boundary faces
/// (i = 0, nx; j = 0, ny) are not touched: no node's residual uses them. Run over
/// (nx + 1) x (ny + 1) through ReynoldsFaceFluxesFor. Without derivatives (a residual alone) only Jx, Jy are written.
/// extremes: CML's face rule (reynolds_face_flux), with the face's shallowest and deepest
/// spacing h_f + lo_x(i, j) and h_f + hi_x(i, j) (m; lo <= 0 <= hi, attitude independent:
/// Clearance's recess extremes about the face mean), likewise lo_y, hi_y. A shallowest spacing
/// is kept at or above 1e-3 h_f (a face point on the disk) so that Q̂ stays defined.
struct ReynoldsFaceFluxes {
  FlowFactorDevice ff;
  ConstView2D P, h_xf, h_yf;
  ConstView2D lam_x, lam_y, len_x, geo_x, len_y, geo_y;
  ConstView2D lo_x, hi_x, lo_y, hi_y;  ///< used only with extremes
  View2D Jx, dLx, dRx, Jy, dLy, dRy;
  double inv_hm = 1.0;
  int nx = 0, ny = 0, scheme = kPowerLaw;
  bool newton = true, derivatives = true, extremes = false;

  /// CML's two-point rule at a face of mean spacing h (m) with extremes h + lo, h + hi: the
  /// nondimensional spacings and the weight of the deepest. False (take the mean rule, one Q̂)
  /// when the spacing spreads by less than 1e-4 of h: the two rules then differ by about
  /// 3 (spread / h)^2 < 3e-8 relative.
  KOKKOS_INLINE_FUNCTION bool two_point(double h, double lo, double hi, double& Hlo, double& Hhi,
                                        double& w_hi) const {
    if (!(hi - lo > 1e-4 * h)) return false;
    Hlo = kmath::fmax(h + lo, 1e-3 * h) * inv_hm;
    Hhi = (h + hi) * inv_hm;
    w_hi = -lo / (hi - lo);
    return true;
  }

  /// Face (i, j) for scheme code Scheme and flow-factor kind Kind (which must be `scheme` and
  /// `ff.kind`): Dir 0 the x-face between nodes (i - 1, j) and (i, j) (1 <= i < nx, j < ny),
  /// Dir 1 the y-face between (i, j - 1) and (i, j) (i < nx, 1 <= j < ny).
  template <int Scheme, int Kind, int Dir>
  KOKKOS_FORCEINLINE_FUNCTION void face(const int i, const int j) const {
    constexpr bool xf = Dir == 0;
    double J, dL, dR;
    const double h = xf ? h_xf(i, j) : h_yf(i, j);
    double Hlo = 0.0, Hhi = 0.0, w_hi = 0.5;
    const bool spread =
        extremes && two_point(h, xf ? lo_x(i, j) : lo_y(i, j), xf ? hi_x(i, j) : hi_y(i, j), Hlo,
                              Hhi, w_hi);
    const double PL = xf ? P(i - 1, j) : P(i, j - 1);
    reynolds_face_flux<Scheme, Kind>(ff, newton, PL, P(i, j), h * inv_hm,
                                     xf ? lam_x(i, j) : lam_y(i, j), xf ? len_x(i, j) : len_y(i, j),
                                     xf ? geo_x(i, j) : geo_y(i, j), J, dL, dR, spread, Hlo, Hhi,
                                     w_hi);
    (xf ? Jx : Jy)(i, j) = J;
    if (derivatives) {
      (xf ? dLx : dLy)(i, j) = dL;
      (xf ? dRx : dRy)(i, j) = dR;
    }
  }

  /// Faces (i, j) and (i, j + 1) of direction Dir at once (face<Scheme, Kind, Dir> as
  /// DoublePair lanes, the same bits): mean face rule and a layout with j contiguous only.
  template <int Scheme, int Kind, int Dir>
  KOKKOS_FORCEINLINE_FUNCTION void face_pair(const int i, const int j) const {
    constexpr bool xf = Dir == 0;
    const double* PLp = xf ? &P(i - 1, j) : &P(i, j - 1);
    DoublePair J, dL, dR;
    face_flux_mean<Scheme, Kind>(
        ff, newton, load_pair(PLp), load_pair(&P(i, j)),
        splat(inv_hm) * load_pair(xf ? &h_xf(i, j) : &h_yf(i, j)),
        load_pair(xf ? &lam_x(i, j) : &lam_y(i, j)), load_pair(xf ? &len_x(i, j) : &len_y(i, j)),
        load_pair(xf ? &geo_x(i, j) : &geo_y(i, j)), J, dL, dR);
    store_pair(xf ? &Jx(i, j) : &Jy(i, j), J);
    if (derivatives) {
      store_pair(xf ? &dLx(i, j) : &dLy(i, j), dL);
      store_pair(xf ? &dRx(i, j) : &dRy(i, j), dR);
    }
  }

  /// Faces j0 .. j1 - 1 of direction Dir in row i: in pairs where written for (the power law,
  /// the mean face rule, j contiguous), one by one otherwise.
  template <int Scheme, int Kind, int Dir>
  KOKKOS_FORCEINLINE_FUNCTION void face_run(const int i, int j, const int j1) const {
    if constexpr (Scheme == kPowerLaw &&
                  std::is_same<View2D::array_layout, Kokkos::LayoutRight>::value) {
      if (!extremes)
        for (; j + 1 < j1; j += 2) face_pair<Scheme, Kind, Dir>(i, j);
    }
    for (; j < j1; ++j) face<Scheme, Kind, Dir>(i, j);
  }

  /// The two faces of index (i, j) (those that exist).
  template <int Scheme, int Kind>
  KOKKOS_FORCEINLINE_FUNCTION void faces(const int i, const int j) const {
    if (i >= 1 && i < nx && j < ny) face<Scheme, Kind, 0>(i, j);
    if (j >= 1 && j < ny && i < nx) face<Scheme, Kind, 1>(i, j);
  }

  /// The faces of index (i, j), j = 0 .. ny: the row's x-faces, then its y-faces (each face is
  /// written once, so the order does not matter). Two short loops instead of one with both
  /// faces in its body: fewer live values per loop.
  template <int Scheme, int Kind>
  KOKKOS_FORCEINLINE_FUNCTION void face_row(const int i) const {
    if (i >= 1 && i < nx) face_run<Scheme, Kind, 0>(i, 0, ny);
    if (i < nx) face_run<Scheme, Kind, 1>(i, 1, ny);
  }
};

/// ReynoldsFaceFluxes for one scheme and flow-factor kind, fixed at compile time (for_nodes
/// over (nx + 1) x (ny + 1)); the host picks the instantiation from f.scheme and f.ff.kind.
template <int Scheme, int Kind>
struct ReynoldsFaceFluxesFor {
  ReynoldsFaceFluxes f;
  KOKKOS_FORCEINLINE_FUNCTION void operator()(const int i, const int j) const {
    f.faces<Scheme, Kind>(i, j);
  }
  /// Row i whole (for_nodes on host backends; `n` = the range's ny + 1, unused).
  KOKKOS_FORCEINLINE_FUNCTION void row(const int i, const int) const {
    f.face_row<Scheme, Kind>(i);
  }
};

/// Per-node assembly and residual from the face fluxes of ReynoldsFaceFluxes (run that first
/// on the same P). Views: P, h_cv in metres (scaled by inv_hm); area (nx, ny); squeeze:
/// R += sq0 area H P - sold (sold precomputed). With assemble, x0 (where not empty) is set to
/// zero as well: the start of the linear solve for the step (one pass instead of a fill).
struct ReynoldsAssemble {
  ConstView2D P, h_cv, area, sold;
  ConstView2D Jx, dLx, dRx, Jy, dLy, dRy;
  View2D aP, aE, aW, aN, aS, b, R;
  View2D x0;
  double inv_hm = 1.0;
  double sq0 = 0.0;
  int nx = 0, ny = 0;
  bool y_zero_flux = false, assemble = true;

  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j) const {
    if (assemble && x0.data() != nullptr) x0(i, j) = 0.0;
    node_or_boundary(i, j);
  }
  KOKKOS_INLINE_FUNCTION void node_or_boundary(const int i, const int j) const {
    const bool dirichlet = i == 0 || i == nx - 1 || (!y_zero_flux && (j == 0 || j == ny - 1));
    if (dirichlet) {
      const double r = P(i, j) - 1.0;
      R(i, j) = r;
      if (assemble) {
        aP(i, j) = 1.0;
        aE(i, j) = aW(i, j) = aN(i, j) = aS(i, j) = 0.0;
        b(i, j) = -r;
      }
      return;
    }
    node<false>(i, j);
  }

  /// A node without a Dirichlet condition. Interior: known to have all four faces (0 < i <
  /// nx - 1, 0 < j < ny - 1), so the face tests fold away (the same operations otherwise).
  /// Flags 0 reads `assemble` and `sq0 != 0` at run time; kFixedFlags + kAssembleFlag /
  /// kSqueezeFlag fixes them at compile time (they must match), so that the row's loop has no
  /// branch and vectorises.
  static constexpr int kFixedFlags = 1, kAssembleFlag = 2, kSqueezeFlag = 4;
  template <bool Interior, int Flags = 0>
  KOKKOS_FORCEINLINE_FUNCTION void node(const int i, const int j) const {
    constexpr bool fixed = (Flags & kFixedFlags) != 0;
    const bool assemble_ = fixed ? (Flags & kAssembleFlag) != 0 : assemble;
    const bool squeeze = fixed ? (Flags & kSqueezeFlag) != 0 : sq0 != 0.0;
    const bool north = Interior || j + 1 < ny, south = Interior || j > 0;
    // east face (x-face i+1): flux from P to E, outward; west face (x-face i): inward
    double res = Jx(i + 1, j) - Jx(i, j);
    if (north) res += Jy(i, j + 1);  // north face (y-face j+1)
    if (south) res -= Jy(i, j);      // south face (y-face j)
    const double Hc = squeeze ? h_cv(i, j) * inv_hm : 0.0;
    if (squeeze) res += sq0 * area(i, j) * Hc * P(i, j) - sold(i, j);
    R(i, j) = res;
    if (!assemble_) return;
    double ap = dLx(i + 1, j) - dRx(i, j), an = 0.0, as = 0.0;
    if (north) {
      ap += dLy(i, j + 1);
      an = -dRy(i, j + 1);
    }
    if (south) {
      ap -= dRy(i, j);
      as = dLy(i, j);
    }
    if (squeeze) ap += sq0 * area(i, j) * Hc;
    aP(i, j) = ap;
    aE(i, j) = -dRx(i + 1, j);
    aW(i, j) = dLx(i, j);
    aN(i, j) = an;
    aS(i, j) = as;
    b(i, j) = -res;
  }

  /// Row i whole (for_nodes on host backends): its interior nodes through node<true>.
  KOKKOS_FORCEINLINE_FUNCTION void row(const int i, const int) const {
    if (assemble && x0.data() != nullptr)
      for (int j = 0; j < ny; ++j) x0(i, j) = 0.0;
    if (i == 0 || i == nx - 1 || ny < 3) {
      for (int j = 0; j < ny; ++j) node_or_boundary(i, j);
      return;
    }
    node_or_boundary(i, 0);
    if (assemble && sq0 != 0.0)
      interior_run<kFixedFlags | kAssembleFlag | kSqueezeFlag>(i);
    else if (assemble)
      interior_run<kFixedFlags | kAssembleFlag>(i);
    else
      interior_run<0>(i);
    node_or_boundary(i, ny - 1);
  }

  /// The interior nodes of row i (node<true, Flags>).
  template <int Flags>
  KOKKOS_FORCEINLINE_FUNCTION void interior_run(const int i) const {
    // each node reads the face fluxes and writes only its own entries
    LIFTOFF_INDEPENDENT_ITERATIONS
    for (int j = 1; j + 1 < ny; ++j) node<true, Flags>(i, j);
  }
};

/// sold(i,j) = sigma area (c1 (P H)^n - c2 (P H)^{n-1}) / dt  (implicit Euler: c2 = 0).
struct ReynoldsSqueezeHistory {
  ConstView2D P1, h1, P2, h2, area;
  View2D sold;
  double inv_hm = 1.0, k1 = 0.0, k2 = 0.0;  // k1 = sigma c1 / dt, k2 = sigma c2 / dt
  bool has2 = false;
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j) const {
    double s = k1 * P1(i, j) * h1(i, j) * inv_hm;
    if (has2) s -= k2 * P2(i, j) * h2(i, j) * inv_hm;
    sold(i, j) = s * area(i, j);
  }
};

/// rows(j) = sum_i R(i, j)^2, summed in i order (one row per work item: a deterministic
/// 2-norm whatever the number of threads; the host adds the rows in order).
struct ReynoldsResidualRows {
  ConstView2D R;
  View1D rows;
  int nx = 0;
  KOKKOS_INLINE_FUNCTION void operator()(const int j) const {
    double s = 0.0;
    for (int i = 0; i < nx; ++i) s += R(i, j) * R(i, j);
    rows(j) = s;
  }
};

/// What a Newton step needs before it moves, in one pass (use with Kokkos::MinMax<double>):
/// min_val = the largest alpha <= 1 with P + alpha dP >= keep * P (-1 for a NaN in dP),
/// max_val = max |P| (a NaN counts as 1e308, so that it wins).
struct ReynoldsStepLimits {
  ConstView2D P, dP;
  double keep = 0.5;
  /// One entry (T = double) or two neighbours (T = DoublePair) into the running min / max.
  /// Where d >= 0 the quotient is not used (the largest double leaves the min as it is: the
  /// min starts there); a NaN in d makes the min -1 (the quotients are >= 0 for P > 0).
  template <class T>
  KOKKOS_FORCEINLINE_FUNCTION void limits(const T p, const T d, T& mn, T& mx) const {
    const T a = select_greater(lanes_of<T>(0.0), d, lanes_of<T>(1.0 - keep) * p / (-d),
                               lanes_of<T>(kmath::kFiniteMax));
    mn = select_greater(mn, a, a, mn);
    mn = select_greater(lane_fabs(d), lanes_of<T>(-1.0), mn, lanes_of<T>(-1.0));  // NaN in dP
    const T v = lane_fabs(p);
    mx = lane_fmax(select_greater(v, lanes_of<T>(-1.0), v, lanes_of<T>(1e308)), mx);  // NaN wins
  }
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j,
                                         Kokkos::MinMaxScalar<double>& m) const {
    limits(P(i, j), dP(i, j), m.min_val, m.max_val);
  }
  /// Row i (host backends): two entries per pair where the rows are contiguous.
  KOKKOS_INLINE_FUNCTION void row(const int i, const int ny,
                                  Kokkos::MinMaxScalar<double>& m) const {
    int j = 0;
    if constexpr (std::is_same<View2D::array_layout, Kokkos::LayoutRight>::value) {
      DoublePair mn = splat(m.min_val), mx = splat(m.max_val);
      for (; j + 1 < ny; j += 2) limits(load_pair(&P(i, j)), load_pair(&dP(i, j)), mn, mx);
      m.min_val = kmath::fmin(mn.first(), mn.second());
      m.max_val = kmath::fmax(mx.first(), mx.second());
    }
    for (; j < ny; ++j) (*this)(i, j, m);
  }
};

/// Pt = P + alpha dP (use with Kokkos::MinMax<double>): max_val = max |alpha dP| (NaN counts as
/// 1e308), min_val = min Pt with each entry that is not positive and finite (NaN, +inf) taken
/// as -1: min_val <= 0 exactly when some entry is bad.
struct ReynoldsUpdate {
  ConstView2D P, dP;
  View2D Pt;
  double alpha = 1.0;
  /// One entry (T = double) or two neighbours (T = DoublePair): the trial t and the running
  /// max / min (the order of a max or min does not change it).
  template <class T>
  KOKKOS_FORCEINLINE_FUNCTION void trial(const T p, const T dp, T& t, T& mx, T& mn) const {
    const T d = lanes_of<T>(alpha) * dp;
    t = p + d;
    const T v = lane_fabs(d);
    mx = lane_fmax(select_greater(v, lanes_of<T>(-1.0), v, lanes_of<T>(1e308)), mx);  // NaN wins
    const T ok = select_greater(t, lanes_of<T>(kmath::kFiniteMax), lanes_of<T>(-1.0), t);
    const T q = select_greater(t, lanes_of<T>(0.0), ok, lanes_of<T>(-1.0));
    mn = select_greater(mn, q, q, mn);
  }
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j,
                                         Kokkos::MinMaxScalar<double>& m) const {
    double t;
    trial(P(i, j), dP(i, j), t, m.max_val, m.min_val);
    Pt(i, j) = t;
  }
  /// Row i (host backends): two entries per pair where the rows are contiguous.
  KOKKOS_INLINE_FUNCTION void row(const int i, const int ny,
                                  Kokkos::MinMaxScalar<double>& m) const {
    int j = 0;
    if constexpr (std::is_same<View2D::array_layout, Kokkos::LayoutRight>::value) {
      DoublePair mx = splat(m.max_val), mn = splat(m.min_val);
      for (; j + 1 < ny; j += 2) {
        DoublePair t;
        trial(load_pair(&P(i, j)), load_pair(&dP(i, j)), t, mx, mn);
        store_pair(&Pt(i, j), t);
      }
      m.max_val = kmath::fmax(mx.first(), mx.second());
      m.min_val = kmath::fmin(mn.first(), mn.second());
    }
    for (; j < ny; ++j) (*this)(i, j, m);
  }
};

/// The solve's inputs in one pass over the (nx + 1) x (ny + 1) range: entries of the three
/// spacing fields and, with_pressure, of the pressure that are not positive and finite (zero,
/// negative, NaN or +-inf).
struct ReynoldsInputBadCount {
  ConstView2D h_cv, h_xface, h_yface, P;
  int nx = 0, ny = 0;
  bool with_pressure = false;
  bool with_spacing = true;  ///< false: P alone, over the nx x ny range
  KOKKOS_INLINE_FUNCTION static int bad(const double v) {
    return static_cast<int>(kmath::not_positive_finite(v));
  }
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j, int& n) const {
    if (!with_spacing) {
      n += bad(P(i, j));
      return;
    }
    if (j < ny) n += bad(h_xface(i, j));
    if (i < nx) {
      n += bad(h_yface(i, j));
      if (j < ny) {
        n += bad(h_cv(i, j));
        if (with_pressure) n += bad(P(i, j));
      }
    }
  }
  /// Row i of the (nx + 1) x (ny + 1) range (host backends), field by field, counted in a
  /// double (kmath::not_positive_finite) so that the loops vectorise.
  KOKKOS_INLINE_FUNCTION void row(const int i, int, int& n) const {
    double c = 0.0;
    if (!with_spacing) {
      for (int j = 0; j < ny; ++j) c += kmath::not_positive_finite(P(i, j));
      n += static_cast<int>(c);
      return;
    }
    for (int j = 0; j < ny; ++j) c += kmath::not_positive_finite(h_xface(i, j));
    if (i < nx) {
      for (int j = 0; j <= ny; ++j) c += kmath::not_positive_finite(h_yface(i, j));
      for (int j = 0; j < ny; ++j) c += kmath::not_positive_finite(h_cv(i, j));
      if (with_pressure)
        for (int j = 0; j < ny; ++j) c += kmath::not_positive_finite(P(i, j));
    }
    n += static_cast<int>(c);
  }
};

/// out = scale * ref for the x-face (nx + 1, ny) and y-face (nx, ny + 1) fields at once, over
/// (nx + 1) x (ny + 1): the bearing numbers at a new disk speed (they are linear in the speed),
/// without a new set-up.
struct ReynoldsScaleFaces {
  View2D out_x, out_y;
  ConstView2D ref_x, ref_y;
  double scale;
  int nx = 0, ny = 0;
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j) const {
    if (j < ny) out_x(i, j) = scale * ref_x(i, j);
    if (i < nx) out_y(i, j) = scale * ref_y(i, j);
  }
  /// Row i whole (host backends): the two fields' rows as two loops.
  KOKKOS_INLINE_FUNCTION void row(const int i, const int) const {
    for (int j = 0; j < ny; ++j) out_x(i, j) = scale * ref_x(i, j);
    if (i < nx)
      for (int j = 0; j <= ny; ++j) out_y(i, j) = scale * ref_y(i, j);
  }
};

/// Warm start of a time step: P = P_n + w (P_n - P_{n-1}) (linear extrapolation in time,
/// w = dt / dt_prev), kept at or above half of P_n so that it stays positive.
struct ReynoldsExtrapolate {
  View2D out;
  ConstView2D Pn, Pnm1;
  double w;
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j) const {
    const double p = Pn(i, j) + w * (Pn(i, j) - Pnm1(i, j));
    out(i, j) = kmath::fmax(p, 0.5 * Pn(i, j));
  }
};

}  // namespace liftoff
