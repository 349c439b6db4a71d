// Tests of rocket6::env::Us76 against published U.S. Standard Atmosphere 1976 values.
//
// [US76]: NOAA/NASA/USAF, "U.S. Standard Atmosphere, 1976", NOAA-S/T 76-1562
// (NASA-TM-X-74335), Washington D.C., October 1976. "Table I" is its Part 4 main table of
// temperature, pressure and density at geometric altitude (metric units).
// [NESC]: NASA/TM-2015-218675, "Check-Cases for Verification of 6-Degree-of-Freedom Flight
// Vehicle Simulations" (NASA Engineering and Safety Center), atmosphere at 30000 ft.
//
// Tolerances follow the printed precision: Table I prints p and rho to 5 significant figures
// below 86 km (half a unit in the last place is at most 5e-5 relative; 1e-4 is used) and T to
// 3 decimals (0.002 K used) or 2 decimals (0.005 K used).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>

#include "env/atmosphere_us76.hpp"

namespace rocket6::env {
namespace {

/// Effective Earth radius of the standard's geopotential conversion [m].
constexpr double kR0M = 6356766.0;

/// Geometric altitude [m] of geopotential altitude h_m [m'] (inverse of [US76] eq. 18).
double GeometricFromGeopotentialM(double h_m) { return kR0M * h_m / (kR0M - h_m); }

/// Relative difference actual/expected - 1.
double Rel(double actual, double expected) { return actual / expected - 1.0; }

// --- Sea level ------------------------------------------------------------------------------

TEST(Us76Test, SeaLevel) {
  // [US76] Table I at 0 m, and the sea-level speed of sound 340.294 m/s.
  const AirState air = Us76(0.0);
  EXPECT_NEAR(air.temperature_k, 288.15, 1e-9);
  EXPECT_NEAR(Rel(air.pressure_pa, 101325.0), 0.0, 1e-12);
  EXPECT_NEAR(Rel(air.density_kgpm3, 1.2250), 0.0, 1e-4);
  EXPECT_NEAR(air.speed_of_sound_mps, 340.294, 5e-4);
}

// --- Layer boundaries -----------------------------------------------------------------------

struct LayerBase {
  double h_m;       // Geopotential altitude of the base [m'].
  double t_k;       // Molecular-scale temperature T_M,b [K].
  double p_pa;      // Base pressure P_b [Pa], 7 significant figures.
  double rho_kgm3;  // Density [kg/m^3], 5 significant figures (0 = not checked).
};

// [US76] layer bases (Table 4 heights; base temperatures and the 7-figure base pressures that
// follow from them). The 5-figure densities at 47, 51 and 71 km' are Table I values at those
// GEOPOTENTIAL altitudes (47.350, 51.413 and 71.802 km geometric): 270.65 K / 110.91 Pa /
// 1.4275e-3, 270.65 K / 66.939 Pa / 8.6160e-4 and 214.65 K / 3.9564 Pa / 6.4211e-5. At the
// geometric altitudes 47, 51 and 71 km the values are different (see TableIGeometricRows).
constexpr LayerBase kLayerBases[] = {
    {11000.0, 216.65, 22632.06, 0.0},       {20000.0, 216.65, 5474.889, 0.0},
    {32000.0, 228.65, 868.0187, 0.0},       {47000.0, 270.65, 110.9063, 1.4275e-3},
    {51000.0, 270.65, 66.93887, 8.6160e-4}, {71000.0, 214.65, 3.956420, 6.4211e-5},
};

TEST(Us76Test, LayerBasesMatchPublishedBaseValues) {
  for (const LayerBase& base : kLayerBases) {
    const double z_m = GeometricFromGeopotentialM(base.h_m);
    const AirState air = Us76(z_m);
    SCOPED_TRACE(testing::Message() << "H = " << base.h_m << " m'");
    // Below 80 km kinetic and molecular-scale temperatures coincide.
    EXPECT_NEAR(air.temperature_k, base.t_k, 1e-6);
    // Printed to 7 significant figures: tolerance 5e-7 relative.
    EXPECT_NEAR(Rel(air.pressure_pa, base.p_pa), 0.0, 5e-7);
    if (base.rho_kgm3 > 0.0) {
      EXPECT_NEAR(Rel(air.density_kgpm3, base.rho_kgm3), 0.0, 1e-4);
    }
  }
}

TEST(Us76Test, TopOfLayerModel) {
  // [US76]: top of the layer model H = 84852 m' (86 km geometric): T_M = 186.946 K,
  // P = 0.3733836 Pa; kinetic temperature T7 = 186.8673 K = T_M * 0.999579 (Table 8).
  const AirState air = Us76(GeometricFromGeopotentialM(84852.0));
  EXPECT_NEAR(Rel(air.pressure_pa, 0.3733836), 0.0, 5e-7);
  EXPECT_NEAR(air.temperature_k, 186.8673, 1e-3);
  // Speed of sound from T_M ([US76] eq. 50): sqrt(1.4 * 8314.32 * 186.946 / 28.9644).
  EXPECT_NEAR(air.speed_of_sound_mps, 274.096, 1e-3);
}

TEST(Us76Test, ContinuousAcrossLayerBoundaries) {
  // Each layer's base values are the previous layer's top values: no jump at the bases
  // (1 mm either side; the physical gradient over 2 mm is < 4e-7 relative).
  for (const LayerBase& base : kLayerBases) {
    const double z_m = GeometricFromGeopotentialM(base.h_m);
    const AirState below = Us76(z_m - 1e-3);
    const AirState above = Us76(z_m + 1e-3);
    SCOPED_TRACE(testing::Message() << "H = " << base.h_m << " m'");
    EXPECT_NEAR(Rel(above.pressure_pa, below.pressure_pa), 0.0, 1e-6);
    EXPECT_NEAR(Rel(above.density_kgpm3, below.density_kgpm3), 0.0, 1e-6);
    EXPECT_NEAR(above.temperature_k - below.temperature_k, 0.0, 1e-5);
  }
}

// --- Table I rows at geometric altitude, below 86 km -----------------------------------------

struct TableRow {
  double z_m;       // Geometric altitude [m].
  double t_k;       // Kinetic temperature [K] (0 = not checked).
  double t_tol_k;   // Tolerance on T [K].
  double p_pa;      // Pressure [Pa].
  double rho_kgm3;  // Density [kg/m^3].
};

// [US76] Table I, geometric altitudes. 11, 20, 32 and 86 km with 2-decimal temperatures are the
// commonly quoted values; the others are Table I rows with 3-decimal temperatures. At 85 km the
// temperature is not checked: the transcription available prints 188.893 K, the molecular-scale
// temperature, whereas the kinetic temperature T_M * M/M0 (Table 8) is 188.835 K.
constexpr TableRow kTableIRows[] = {
    {1000.0, 281.651, 0.002, 89876.0, 1.1117},    {2000.0, 275.154, 0.002, 79501.0, 1.0066},
    {5000.0, 255.676, 0.002, 54048.0, 0.73643},   {10000.0, 223.252, 0.002, 26499.0, 0.41351},
    {11000.0, 216.77, 0.005, 22699.9, 0.36480},   {15000.0, 216.650, 0.002, 12111.0, 0.19476},
    {20000.0, 216.65, 0.005, 5529.3, 0.088910},   {25000.0, 221.552, 0.002, 2549.2, 0.040084},
    {30000.0, 226.509, 0.002, 1197.0, 0.018410},  {32000.0, 228.49, 0.005, 889.06, 0.013555},
    {36000.0, 239.282, 0.002, 498.52, 7.2579e-3}, {40000.0, 250.350, 0.002, 287.14, 3.9957e-3},
    {45000.0, 264.164, 0.002, 149.10, 1.9663e-3}, {47400.0, 270.650, 0.002, 110.22, 1.4187e-3},
    {50000.0, 270.650, 0.002, 79.779, 1.0269e-3}, {55000.0, 260.771, 0.002, 42.525, 5.6810e-4},
    {60000.0, 247.021, 0.002, 21.958, 3.0968e-4}, {65000.0, 233.292, 0.002, 10.929, 1.6321e-4},
    {70000.0, 219.585, 0.002, 5.2209, 8.2829e-5}, {75000.0, 208.399, 0.002, 2.3881, 3.9921e-5},
    {80000.0, 198.639, 0.002, 1.0524, 1.8458e-5}, {85000.0, 0.0, 0.0, 0.44568, 8.2196e-6},
    {86000.0, 186.87, 0.005, 0.37338, 6.958e-6},
};

TEST(Us76Test, TableIGeometricRows) {
  double worst_rel = 0.0;
  for (const TableRow& row : kTableIRows) {
    const AirState air = Us76(row.z_m);
    SCOPED_TRACE(testing::Message() << "Z = " << row.z_m << " m");
    if (row.t_k > 0.0) {
      EXPECT_NEAR(air.temperature_k, row.t_k, row.t_tol_k);
    }
    EXPECT_NEAR(Rel(air.pressure_pa, row.p_pa), 0.0, 1e-4);
    EXPECT_NEAR(Rel(air.density_kgpm3, row.rho_kgm3), 0.0, 1e-4);
    worst_rel = std::max({worst_rel, std::abs(Rel(air.pressure_pa, row.p_pa)),
                          std::abs(Rel(air.density_kgpm3, row.rho_kgm3))});
  }
  RecordProperty("worst_relative_error_below_86km", testing::PrintToString(worst_rel));
}

TEST(Us76Test, NescCheckCase30000Ft) {
  // [NESC] 30000 ft = 9144 m: rho 8.9068e-4 slug/ft^3, T 411.84 degR, p 629.67 lbf/ft^2,
  // a 994.85 ft/s. Conversions: 1 slug/ft^3 = 515.378818 kg/m^3, 1 lbf/ft^2 = 47.880259 Pa,
  // 1 K = 1.8 degR, 1 ft = 0.3048 m.
  const AirState air = Us76(9144.0);
  EXPECT_NEAR(Rel(air.density_kgpm3 / 515.378818, 8.9068e-4), 0.0, 1e-4);
  EXPECT_NEAR(air.temperature_k * 1.8, 411.84, 0.005);
  EXPECT_NEAR(Rel(air.pressure_pa / 47.880259, 629.67), 0.0, 2e-5);
  EXPECT_NEAR(Rel(air.speed_of_sound_mps / 0.3048, 994.85), 0.0, 1e-5);
  EXPECT_NEAR(air.density_kgpm3, 0.459, 5e-4);
}

TEST(Us76Test, KineticTemperatureBetween80And86Km) {
  // [US76] Table 8: T = T_M * M/M0 above 80 km; at 83 km M/M0 = 0.999870.
  const double h_m = kR0M * 83000.0 / (kR0M + 83000.0);
  const double tm_k = 214.65 - 2.0e-3 * (h_m - 71000.0);
  EXPECT_NEAR(Us76(83000.0).temperature_k, tm_k * 0.999870, 1e-9);
  EXPECT_NEAR(Us76(80000.0).temperature_k, 198.639, 0.002);
}

// --- 86 km join -----------------------------------------------------------------------------

TEST(Us76Test, ContinuousAt86Km) {
  const AirState below = Us76(std::nextafter(86000.0, 0.0));
  const AirState above = Us76(86000.0);
  EXPECT_NEAR(Rel(above.density_kgpm3, below.density_kgpm3), 0.0, 1e-9);
  EXPECT_NEAR(Rel(above.pressure_pa, below.pressure_pa), 0.0, 1e-9);
  // T7 = 186.8673 K against T_M * 0.999579 = 186.86720 K: 1e-4 K apart.
  EXPECT_NEAR(above.temperature_k - below.temperature_k, 0.0, 1e-3);
  // Documented convention: sqrt(1.4 R* T / M0) with kinetic T above, with T_M below; the step is
  // sqrt(0.999579) - 1 = -2.1e-4.
  EXPECT_NEAR(Rel(above.speed_of_sound_mps, below.speed_of_sound_mps), -2.1e-4, 1e-5);
  // And monotone through the join.
  EXPECT_GT(Us76(85000.0).density_kgpm3, above.density_kgpm3);
  EXPECT_GT(above.density_kgpm3, Us76(87000.0).density_kgpm3);
}

// --- 86 to 1000 km --------------------------------------------------------------------------

struct UpperRow {
  double z_km;
  double t_k;
  double p_pa;
  double p_tol;  // Relative.
  double rho_kgm3;
  double rho_tol;  // Relative.
};

// [US76] Table I, 86-1000 km (commonly quoted rows). T tolerance 0.01 K (2 decimals printed,
// the model uses the analytic defining profile). Rows that are interpolation nodes of the model
// are reproduced to rounding (1e-9); the 86 km row is the layer model's own value (printed
// rounding, 1e-4). Departures, explained in atmosphere_us76.cpp:
//  * 180 km: T 790.07 K (defining profile) instead of the 788.2 K sometimes quoted; p checked
//    against the quoted 1.5166e-4 Pa only to 1 % (hydrostatically it is 1.527e-4 Pa).
//  * 350 km: rho against 7.014e-12 kg/m^3 (not 6.967e-12), 0.3 %; p (not a node) 3e-4.
//  * 450 km: neither p nor rho is a node; rho 0.3 %, p 3e-4.
constexpr UpperRow kUpperRows[] = {
    {86, 186.87, 0.37338, 1e-4, 6.958e-6, 1e-4},
    {90, 186.87, 0.18359, 1e-9, 3.416e-6, 1e-9},
    {95, 188.42, 0.075966, 1e-9, 1.393e-6, 1e-9},
    {100, 195.08, 0.032011, 1e-9, 5.604e-7, 1e-9},
    {110, 240.00, 0.0071042, 1e-9, 9.708e-8, 1e-9},
    {120, 360.00, 0.0025382, 1e-9, 2.222e-8, 1e-9},
    {130, 469.27, 1.2505e-3, 1e-9, 8.152e-9, 1e-9},
    {140, 559.63, 7.2028e-4, 1e-9, 3.831e-9, 1e-9},
    {150, 634.39, 4.5422e-4, 1e-9, 2.076e-9, 1e-9},
    {160, 696.29, 3.0395e-4, 1e-9, 1.233e-9, 1e-9},
    {180, 790.07, 1.5166e-4, 1e-2, 5.194e-10, 1e-9},
    {200, 854.56, 8.4736e-5, 1e-9, 2.541e-10, 1e-9},
    {250, 941.33, 2.4767e-5, 1e-9, 6.073e-11, 1e-9},
    {300, 976.01, 8.7704e-6, 1e-9, 1.916e-11, 1e-9},
    {350, 990.06, 3.4498e-6, 3e-4, 7.014e-12, 3e-3},
    {400, 995.83, 1.4518e-6, 1e-9, 2.803e-12, 1e-9},
    {450, 998.22, 6.4468e-7, 3e-4, 1.184e-12, 3e-3},
    {500, 999.24, 3.0236e-7, 1e-9, 5.215e-13, 1e-9},
    {600, 999.85, 8.2130e-8, 1e-9, 1.137e-13, 1e-9},
    {700, 999.97, 3.1908e-8, 1e-9, 3.070e-14, 1e-9},
    {800, 999.99, 1.7036e-8, 1e-9, 1.136e-14, 1e-9},
    {900, 1000.0, 1.0873e-8, 1e-9, 5.759e-15, 1e-9},
    {1000, 1000.0, 7.5138e-9, 1e-9, 3.561e-15, 1e-9},
};

TEST(Us76Test, UpperTableRows) {
  for (const UpperRow& row : kUpperRows) {
    const AirState air = Us76(row.z_km * 1000.0);
    SCOPED_TRACE(testing::Message() << "Z = " << row.z_km << " km");
    EXPECT_NEAR(air.temperature_k, row.t_k, 0.01);
    EXPECT_NEAR(Rel(air.pressure_pa, row.p_pa), 0.0, row.p_tol);
    EXPECT_NEAR(Rel(air.density_kgpm3, row.rho_kgm3), 0.0, row.rho_tol);
  }
}

TEST(Us76Test, UpperTemperatureSegments) {
  // [US76] defining kinetic-temperature profile: 186.8673 K to 91 km, ellipse to 240 K at
  // 110 km, +12 K/km to 360 K at 120 km, exponential towards 1000 K; continuous at the joins
  // up to the rounding of the printed ellipse constants (the ellipse gives 239.9997 K at 110 km,
  // hence 5e-4 K; 1 mm either side adds 2.4e-5 K of slope).
  EXPECT_NEAR(Us76(91000.0).temperature_k, 186.8673, 1e-9);
  EXPECT_NEAR(Us76(110000.0).temperature_k, 240.0, 1e-9);
  EXPECT_NEAR(Us76(115000.0).temperature_k, 300.0, 1e-9);
  EXPECT_NEAR(Us76(120000.0).temperature_k, 360.0, 1e-9);
  for (const double z_m : {91000.0, 110000.0, 120000.0}) {
    EXPECT_NEAR(Us76(z_m - 1e-3).temperature_k, Us76(z_m + 1e-3).temperature_k, 5e-4) << z_m;
  }
}

TEST(Us76Test, UpperPressureIsHydrostatic) {
  // Above 110 km the standard's rows balance dp = -rho g dz to 0.2 % (anchor scale factors); the
  // model's pressure must balance its own density to that over any 20-km window (midpoint rule on
  // 100 m steps). Tolerance 0.3 %.
  for (double z_lo = 110000.0; z_lo < 980000.0; z_lo += 10000.0) {
    const double z_hi = z_lo + 20000.0;
    double weight_pa = 0.0;
    for (double z = z_lo + 50.0; z < z_hi; z += 100.0) {
      const double ratio = kR0M / (kR0M + z);
      weight_pa += Us76(z).density_kgpm3 * 9.80665 * ratio * ratio * 100.0;
    }
    const double dp_pa = Us76(z_lo).pressure_pa - Us76(z_hi).pressure_pa;
    EXPECT_NEAR(Rel(dp_pa, weight_pa), 0.0, 3e-3) << "window from " << z_lo << " m";
  }
}

// --- Global properties ----------------------------------------------------------------------

TEST(Us76Test, DensityAndPressureDecreaseMonotonically) {
  AirState prev = Us76(0.0);
  for (int km = 1; km <= 1000; ++km) {
    const AirState air = Us76(km * 1000.0);
    EXPECT_LT(air.density_kgpm3, prev.density_kgpm3) << km << " km";
    EXPECT_LT(air.pressure_pa, prev.pressure_pa) << km << " km";
    prev = air;
  }
}

TEST(Us76Test, ZeroAbove1000Km) {
  const double a_mps = std::sqrt(1.4 * 8314.32 * 1000.0 / 28.9644);
  for (const double z_m : {std::nextafter(1.0e6, 2.0e6), 1.0001e6, 2.0e6, 4.2e7,
                           std::numeric_limits<double>::infinity()}) {
    const AirState air = Us76(z_m);
    EXPECT_EQ(air.density_kgpm3, 0.0) << z_m;
    EXPECT_EQ(air.pressure_pa, 0.0) << z_m;
    EXPECT_EQ(air.temperature_k, 1000.0) << z_m;
    EXPECT_NEAR(air.speed_of_sound_mps, a_mps, 1e-9) << z_m;
  }
  // At 1000 km itself the table's last row still applies.
  EXPECT_GT(Us76(1.0e6).density_kgpm3, 0.0);
}

TEST(Us76Test, FiniteAndPhysicalEverywhere) {
  for (double z_m = -5000.0; z_m <= 1.2e6; z_m += 50.0) {
    const AirState air = Us76(z_m);
    ASSERT_TRUE(std::isfinite(air.density_kgpm3)) << z_m;
    ASSERT_TRUE(std::isfinite(air.pressure_pa)) << z_m;
    ASSERT_TRUE(std::isfinite(air.temperature_k)) << z_m;
    ASSERT_TRUE(std::isfinite(air.speed_of_sound_mps)) << z_m;
    ASSERT_GT(air.temperature_k, 0.0) << z_m;
    ASSERT_GT(air.speed_of_sound_mps, 0.0) << z_m;
    if (z_m <= 1.0e6) {
      ASSERT_GT(air.density_kgpm3, 0.0) << z_m;
      ASSERT_GT(air.pressure_pa, 0.0) << z_m;
    }
  }
}

TEST(Us76Test, BelowMinus5KmExtrapolatesFirstLayer) {
  // Not clamped: the first layer's formulas continue below the standard's -5 km limit.
  const double z_m = -8000.0;
  const double h_m = kR0M * z_m / (kR0M + z_m);
  const double t_k = 288.15 - 6.5e-3 * h_m;
  const double exponent = 9.80665 * 28.9644 / (8314.32 * 6.5e-3);
  const double p_pa = 101325.0 * std::pow(t_k / 288.15, exponent);
  const AirState air = Us76(z_m);
  EXPECT_NEAR(air.temperature_k, t_k, 1e-9);
  EXPECT_NEAR(Rel(air.pressure_pa, p_pa), 0.0, 1e-12);
  EXPECT_GT(air.density_kgpm3, Us76(-5000.0).density_kgpm3);
  // -5 km itself: T = 288.15 + 6.5e-3 * 5003.9 = 320.676 K ([US76] Table I).
  EXPECT_NEAR(Us76(-5000.0).temperature_k, 320.676, 0.002);
  const AirState deep = Us76(-100000.0);
  EXPECT_TRUE(std::isfinite(deep.density_kgpm3) && std::isfinite(deep.pressure_pa));
}

TEST(Us76Test, NanPropagates) {
  const AirState air = Us76(std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(std::isnan(air.density_kgpm3));
  EXPECT_TRUE(std::isnan(air.pressure_pa));
  EXPECT_TRUE(std::isnan(air.temperature_k));
  EXPECT_TRUE(std::isnan(air.speed_of_sound_mps));
}

}  // namespace
}  // namespace rocket6::env

namespace rocket6::env {
namespace {

// The seven layers continued isothermally above 86 km (NESC sim 06's atmosphere in case 17):
// by hand from [US76]'s top of the layer model, T_M = 186.946 K and P = 0.3733836 Pa at
// H = 84852 m', and its eqs. 33b (isothermal layer) and 42 (density).
TEST(Us76Test, IsothermalTopByHand) {
  const double k = 9.80665 * 28.9644 / 8314.32;  // g0 M0 / R*, K/m'
  for (const double z_m : {100000.0, 200000.0}) {
    const double h_m = kR0M * z_m / (kR0M + z_m);
    const double p_pa = 0.3733836 * std::exp(-k * (h_m - 84852.0) / 186.946);
    const AirState air = Us76IsothermalTop(z_m);
    EXPECT_NEAR(Rel(air.pressure_pa, p_pa), 0.0, 1e-5) << z_m;
    EXPECT_NEAR(Rel(air.density_kgpm3, p_pa * 28.9644 / (8314.32 * 186.946)), 0.0, 1e-5) << z_m;
    EXPECT_NEAR(air.temperature_k, 186.946, 1e-3);
    EXPECT_NEAR(air.speed_of_sound_mps, 274.096, 1e-3);
  }
  // 100 km: 0.031107 Pa, where the full standard has 0.032011 Pa (Table I).
  EXPECT_NEAR(Us76IsothermalTop(100000.0).pressure_pa, 0.031107, 1e-6);
  // Below 86 km it is the standard.
  for (const double z_m : {0.0, 11000.0, 50000.0, 85999.0}) {
    EXPECT_EQ(Us76IsothermalTop(z_m).density_kgpm3, Us76(z_m).density_kgpm3) << z_m;
  }
  EXPECT_TRUE(std::isnan(Us76IsothermalTop(std::numeric_limits<double>::quiet_NaN()).pressure_pa));
}

}  // namespace
}  // namespace rocket6::env
