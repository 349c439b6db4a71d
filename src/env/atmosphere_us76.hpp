// U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562, NASA-TM-X-74335), sea level to 1000 km.
#pragma once

namespace rocket6::env {

/// Ambient air at one point.
struct AirState {
  /// Mass density [kg/m^3].
  double density_kgpm3;
  /// Static pressure [Pa].
  double pressure_pa;
  /// Kinetic temperature [K].
  double temperature_k;
  /// Speed of sound [m/s]; above 86 km only a convention (see Us76()).
  double speed_of_sound_mps;
};

/// U.S. Standard Atmosphere 1976 at geometric altitude alt_m [m above mean sea level].
///
/// Source: NOAA/NASA/USAF, "U.S. Standard Atmosphere, 1976", NOAA-S/T 76-1562 (NASA-TM-X-74335),
/// U.S. Government Printing Office, Washington D.C., October 1976.
///
/// * alt_m in [-5000 m, 86000 m): the standard's seven-layer model in geopotential altitude
///   (r0 = 6356.766 km, g0 = 9.80665 m/s^2, R* = 8314.32 J/(kmol K), M0 = 28.9644 kg/kmol,
///   gamma = 1.4). Layer base temperatures and pressures are derived hydrostatically from the
///   sea-level values 288.15 K and 101325 Pa. Between 80 and 86 km the kinetic temperature is the
///   molecular-scale temperature times the standard's M/M0 ratio table; density and speed of
///   sound use the molecular-scale temperature, as the standard does.
/// * alt_m < -5000 m: outside the standard. The first layer's formulas are simply continued
///   (extrapolated, not clamped); the result stays finite far below (tested to -100 km) but has
///   no physical meaning there.
/// * alt_m in [86 km, 1000 km]: the kinetic temperature is the standard's defining analytic
///   profile (isothermal, elliptical, linear, exponential segments). Density is a log-linear
///   interpolation in the standard's Table I; pressure is the hydrostatic column weight of that
///   density, scaled to meet the published Table I pressures (see atmosphere_us76.cpp for the
///   table, its citation and the deviations from plain interpolation). The table starts from the
///   layer model's own value at 86 km, so density, pressure and temperature are continuous
///   there. The speed of sound is sqrt(1.4 R* T / M0) with the sea-level molecular weight: a
///   convention only (the gas is neither of molecular weight M0 nor a continuum up there, so
///   Mach number is meaningless); it steps by -0.021 % at 86 km because the layer model's sound
///   speed uses the molecular-scale temperature.
/// * alt_m > 1000 km: density and pressure 0, temperature 1000 K, speed of sound by the same
///   convention (633.9 m/s).
/// * NaN in, NaN out (all four fields).
///
/// Thread-safe; no allocation. The first call builds a small static table (about 5 kB).
AirState Us76(double alt_m);

/// The original's atmosphere76 above its last layer (docs/deviations.md 3): from 84.852 km
/// geometric altitude no air (density and pressure 0) at its top temperature, 186.946 K (its
/// speed of sound, sqrt(1.4 287.053 T), for Mach); below, Us76.
AirState Us76OriginalTop(double alt_m);

/// The seven-layer model alone, its top layer continued isothermally above 86 km (84.852 km
/// geopotential) at 186.946 K, pressure hydrostatic in geopotential altitude: what many
/// simulations without the upper standard do (NESC sim 06 in check case 17). Below 86 km, Us76.
AirState Us76IsothermalTop(double alt_m);

}  // namespace rocket6::env
