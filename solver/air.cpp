// Standard air as CML Air computes it (docs/case-format.md, [air]): pressure from the 1976 U.S.
// Standard Atmosphere (troposphere layer), viscosity from Sutherland's law and the mean free path
// of a hard-sphere gas, both at the given air temperature.
#include <cmath>

#include "solver/case_io.hpp"
#include "solver/error.hpp"

namespace liftoff {

namespace {
// 1976 standard atmosphere, layer 0 (0 .. 11 km geopotential altitude).
constexpr double kSeaLevelPressure_Pa = 101325.0;
constexpr double kSeaLevelTemperature_K = 288.15;
constexpr double kLapseRate_K_per_m = 0.0065;
constexpr double kGravity = 9.80665;
constexpr double kMolarMassAir = 0.0289644;     // kg/mol (1976 standard)
constexpr double kGasConstant1976 = 8.3144598;  // J/(mol K), the standard's value
// Sutherland's law for air.
constexpr double kSutherlandB = 1.458e-6;  // kg/(m s K^0.5)
constexpr double kSutherlandS = 110.4;     // K
// Hard-sphere mean free path lambda = R T / (sqrt(2) pi d^2 N_A p). R = 8.314 J/(mol K) (four
// digits) reproduces CML Air's 68.63 nm at 25 C; the exact SI value 8.314462618 would give 68.636.
constexpr double kGasConstant = 8.314;           // J/(mol K)
constexpr double kAvogadro = 6.02214076e23;      // 1/mol
constexpr double kMolecularDiameter = 3.65e-10;  // m
constexpr double kPi = 3.14159265358979323846;
}  // namespace

void apply_standard_air(Air& air, double altitude_m) {
  LIFTOFF_REQUIRE(std::isfinite(altitude_m) && altitude_m > -5000.0 && altitude_m <= 11000.0,
                  "standard air: altitude outside the troposphere model");
  LIFTOFF_REQUIRE(std::isfinite(air.temperature_C) && air.temperature_C > -273.15,
                  "standard air: temperature below absolute zero");
  const double exponent = kGravity * kMolarMassAir / (kGasConstant1976 * kLapseRate_K_per_m);
  const double ratio = 1.0 - kLapseRate_K_per_m * altitude_m / kSeaLevelTemperature_K;
  air.ambient_pressure_Pa = kSeaLevelPressure_Pa * std::pow(ratio, exponent);
  const double T = 273.15 + air.temperature_C;
  air.viscosity_Pa_s = kSutherlandB * T * std::sqrt(T) / (T + kSutherlandS);
  air.mean_free_path_m = kGasConstant * T /
                         (std::sqrt(2.0) * kPi * kMolecularDiameter * kMolecularDiameter *
                          kAvogadro * air.ambient_pressure_Pa);
}

}  // namespace liftoff
