// U.S. Standard Atmosphere 1976, sea level to 1000 km.
//
// Reference ([US76]): NOAA/NASA/USAF, "U.S. Standard Atmosphere, 1976", NOAA-S/T 76-1562
// (NASA-TM-X-74335), U.S. Government Printing Office, Washington D.C., October 1976.
// Equation numbers below are those of [US76] Part 1.

#include "env/atmosphere_us76.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace rocket6::env {
namespace {

// ---------------------------------------------------------------------------------------------
// Defining constants, [US76] Part 1, Table 2.
// ---------------------------------------------------------------------------------------------

/// Effective Earth radius used for the geopotential conversion [m].
constexpr double kR0M = 6356766.0;
/// Standard sea-level gravity, also g0' of the geopotential metre [m/s^2].
constexpr double kG0Mps2 = 9.80665;
/// Universal gas constant as adopted by the standard [J/(kmol K)].
constexpr double kRStarJpkmolK = 8314.32;
/// Sea-level mean molecular weight [kg/kmol].
constexpr double kM0KgpKmol = 28.9644;
/// Ratio of specific heats of air [-].
constexpr double kGamma = 1.4;
/// Sea-level temperature [K].
constexpr double kT0K = 288.15;
/// Sea-level pressure [Pa].
constexpr double kP0Pa = 101325.0;
/// Hydrostatic constant g0 M0 / R* [K/m].
constexpr double kHydrostaticKpm = kG0Mps2 * kM0KgpKmol / kRStarJpkmolK;

// ---------------------------------------------------------------------------------------------
// Below 86 km: seven layers in geopotential altitude, [US76] Table 4.
// ---------------------------------------------------------------------------------------------

constexpr std::size_t kNumLayers = 7;
/// Layer base geopotential altitudes H_b [m']; the last entry is the top of the model
/// (84852 m' = 86 km geometric).
constexpr std::array<double, kNumLayers + 1> kLayerBaseGeopotM = {
    0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0, 84852.0};
/// Molecular-scale temperature gradients L_M,b [K/m'].
constexpr std::array<double, kNumLayers> kLayerLapseKpm = {-6.5e-3, 0.0,     1.0e-3, 2.8e-3,
                                                           0.0,     -2.8e-3, -2.0e-3};
/// Geometric altitude at which the layer model hands over to the upper tables [m].
constexpr double kUpperStartM = 86000.0;

/// M/M0, ratio of the mean molecular weight to its sea-level value, from 80 to 86 km geometric
/// altitude in steps of 0.5 km, [US76] Table 8. The kinetic temperature is T = T_M * M/M0;
/// below 80 km the ratio is 1.
constexpr double kMolWeightRatioStartM = 80000.0;
constexpr double kMolWeightRatioStepM = 500.0;
constexpr std::array<double, 13> kMolWeightRatio = {
    1.000000, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870,
    0.999829, 0.999786, 0.999741, 0.999694, 0.999641, 0.999579};

// ---------------------------------------------------------------------------------------------
// 86 to 1000 km: kinetic temperature, the defining profile of [US76] Part 1.
// ---------------------------------------------------------------------------------------------

/// Isothermal segment, 86 to 91 km [K].
constexpr double kT7K = 186.8673;
constexpr double kZ8M = 91000.0;
/// Elliptical segment, 91 to 110 km: T = Tc + A sqrt(1 - ((Z - Z8)/a)^2).
constexpr double kTcK = 263.1905;
constexpr double kEllipseAK = -76.3232;
constexpr double kEllipseSemiAxisM = -19942.9;
/// Linear segment, 110 to 120 km.
constexpr double kZ9M = 110000.0;
constexpr double kT9K = 240.0;
constexpr double kLapse9Kpm = 12.0e-3;
/// Exponential segment, 120 to 1000 km: T = Tinf - (Tinf - T10) exp(-lambda xi),
/// xi = (Z - Z10)(r0 + Z10)/(r0 + Z).
constexpr double kZ10M = 120000.0;
constexpr double kT10K = 360.0;
constexpr double kTInfK = 1000.0;
constexpr double kLambdaPm = 0.01875e-3;
/// Top of the standard [m].
constexpr double kTopM = 1000000.0;

// ---------------------------------------------------------------------------------------------
// 86 to 1000 km: density and pressure nodes, geometric altitude.
//
// Density: every row is a Table I value of [US76] Part 4 (geometric-altitude pages, metric
// units). The rows at 86, 90, 95, 100, 110, 120, 130, 140, 150, 160, 180, 200, 250, 300, 400,
// 500, 600, 700, 800, 900 and 1000 km are the commonly quoted subset; the rows in between (1 km
// steps to 100 km, 2 km to 150 km, 5 km to 300 km, 10 to 25 km above) come from a secondary
// transcription of the same Table I and were not re-read from a scan of the primary document. They
// were screened instead: they agree with every commonly quoted row, ln(rho) is smooth across them,
// and integrating dp = -rho g dz over them reproduces the published pressure rows to 0.05..0.2 %
// wherever the standard itself is hydrostatic (see below).
//
// Pressure: kNoAnchor means "not published here, derived". Where a row carries a pressure it is
// the Table I value. Between two such anchors the pressure at the intermediate rows is filled in
// by the hydrostatic equation dp = -rho g(Z) dz (g falling with the inverse square of r0 + Z),
// integrated over the density rows and scaled so that it meets both anchors exactly. The scale
// factor is within 0.2 % of unity above 110 km and below 95 km; it is 1.010 on 95-100 km and
// 0.994 on 100-110 km, i.e. the published rows there are themselves not in total hydrostatic
// balance (presumably the standard's diffusion and flux terms; not investigated further).
//
// Between rows, ln(rho) is interpolated linearly in Z and the pressure follows the same scaled
// hydrostatic integral, so p is hydrostatic with the model's own density everywhere (up to the
// anchor interval's scale factor). The kinetic temperature is the analytic defining profile, not
// an interpolation. Compared with this, plain log-linear interpolation between the commonly
// quoted rows alone would be off by up to 6 % in pressure and 8 % in density (near 114 km), and
// linear interpolation of the tabulated temperatures by up to 10 K (near 223 km). The remaining
// interpolation error is estimated at a few 0.1 % (from the curvature of ln(rho) over the row
// spacing).
//
// Deliberate departures from commonly quoted values:
//  * 180 km: T is sometimes quoted as 788.2 K; the defining profile above gives 790.07 K (it
//    reproduces every other tabulated temperature to 0.005 K), so the tests use 790.07 K. The
//    quoted pressure 1.5166e-4 Pa is not used as an anchor: with the published densities it breaks
//    hydrostatic balance by +0.6 % on 160-180 km and -1.6 % on 180-200 km, while every other
//    interval above 110 km balances to 0.2 %; both neighbours consistently put it at 1.527e-4 Pa,
//    which is what the model yields.
//  * 350 km: the quoted density 6.967e-12 kg/m^3 is not used (its mean molecular weight breaks
//    the smooth M(Z) trend of its neighbours by 0.8 %); the 340 and 360 km rows bracket it and
//    give 7.03e-12, in line with the 7.014e-12 printed in other USSA76 transcriptions. The 350
//    and 450 km pressures are reproduced to 1e-4 without being anchors.
// ---------------------------------------------------------------------------------------------

constexpr double kNoAnchor = 0.0;

struct UpperRow {
  double alt_m;
  double density_kgpm3;
  double pressure_pa;  // kNoAnchor unless published pressure anchor.
};

// clang-format off
constexpr auto kUpperRows = std::to_array<UpperRow>({
    // The 86 km row is replaced at start-up by the layer model's value (continuity); Table I
    // prints 6.958e-6 kg/m^3 and 3.7338e-1 Pa.
    {86000.0, 6.958e-6, 3.7338e-1},
    {87000.0, 5.824e-6, kNoAnchor},
    {88000.0, 4.875e-6, kNoAnchor},
    {89000.0, 4.081e-6, kNoAnchor},
    {90000.0, 3.416e-6, 1.8359e-1},
    {91000.0, 2.860e-6, kNoAnchor},
    {92000.0, 2.393e-6, kNoAnchor},
    {93000.0, 2.000e-6, kNoAnchor},
    {94000.0, 1.670e-6, kNoAnchor},
    {95000.0, 1.393e-6, 7.5966e-2},
    {96000.0, 1.162e-6, kNoAnchor},
    {97000.0, 9.685e-7, kNoAnchor},
    {98000.0, 8.071e-7, kNoAnchor},
    {99000.0, 6.725e-7, kNoAnchor},
    {100000.0, 5.604e-7, 3.2011e-2},
    {102000.0, 3.935e-7, kNoAnchor},
    {104000.0, 2.769e-7, kNoAnchor},
    {106000.0, 1.954e-7, kNoAnchor},
    {108000.0, 1.381e-7, kNoAnchor},
    {110000.0, 9.708e-8, 7.1042e-3},
    {112000.0, 6.838e-8, kNoAnchor},
    {114000.0, 4.975e-8, kNoAnchor},
    {116000.0, 3.720e-8, kNoAnchor},
    {118000.0, 2.847e-8, kNoAnchor},
    {120000.0, 2.222e-8, 2.5382e-3},
    {122000.0, 1.767e-8, kNoAnchor},
    {124000.0, 1.428e-8, kNoAnchor},
    {126000.0, 1.171e-8, kNoAnchor},
    {128000.0, 9.717e-9, kNoAnchor},
    {130000.0, 8.152e-9, 1.2505e-3},
    {132000.0, 6.904e-9, kNoAnchor},
    {134000.0, 5.897e-9, kNoAnchor},
    {136000.0, 5.074e-9, kNoAnchor},
    {138000.0, 4.396e-9, kNoAnchor},
    {140000.0, 3.831e-9, 7.2028e-4},
    {142000.0, 3.358e-9, kNoAnchor},
    {144000.0, 2.958e-9, kNoAnchor},
    {146000.0, 2.618e-9, kNoAnchor},
    {148000.0, 2.326e-9, kNoAnchor},
    {150000.0, 2.076e-9, 4.5422e-4},
    {155000.0, 1.585e-9, kNoAnchor},
    {160000.0, 1.233e-9, 3.0395e-4},
    {165000.0, 9.750e-10, kNoAnchor},
    {170000.0, 7.815e-10, kNoAnchor},
    {175000.0, 6.339e-10, kNoAnchor},
    {180000.0, 5.194e-10, kNoAnchor},  // See the 180 km note above.
    {185000.0, 4.295e-10, kNoAnchor},
    {190000.0, 3.581e-10, kNoAnchor},
    {195000.0, 3.006e-10, kNoAnchor},
    {200000.0, 2.541e-10, 8.4736e-5},
    {205000.0, 2.160e-10, kNoAnchor},
    {210000.0, 1.846e-10, kNoAnchor},
    {215000.0, 1.585e-10, kNoAnchor},
    {220000.0, 1.367e-10, kNoAnchor},
    {225000.0, 1.184e-10, kNoAnchor},
    {230000.0, 1.029e-10, kNoAnchor},
    {235000.0, 8.979e-11, kNoAnchor},
    {240000.0, 7.858e-11, kNoAnchor},
    {245000.0, 6.898e-11, kNoAnchor},
    {250000.0, 6.073e-11, 2.4767e-5},
    {255000.0, 5.360e-11, kNoAnchor},
    {260000.0, 4.742e-11, kNoAnchor},
    {265000.0, 4.206e-11, kNoAnchor},
    {270000.0, 3.738e-11, kNoAnchor},
    {275000.0, 3.329e-11, kNoAnchor},
    {280000.0, 2.971e-11, kNoAnchor},
    {285000.0, 2.656e-11, kNoAnchor},
    {290000.0, 2.378e-11, kNoAnchor},
    {295000.0, 2.133e-11, kNoAnchor},
    {300000.0, 1.916e-11, 8.7704e-6},
    {310000.0, 1.552e-11, kNoAnchor},
    {320000.0, 1.264e-11, kNoAnchor},
    {340000.0, 8.503e-12, kNoAnchor},
    {360000.0, 5.805e-12, kNoAnchor},
    {380000.0, 4.013e-12, kNoAnchor},
    {400000.0, 2.803e-12, 1.4518e-6},
    {420000.0, 1.975e-12, kNoAnchor},
    {440000.0, 1.402e-12, kNoAnchor},
    {460000.0, 1.002e-12, kNoAnchor},
    {480000.0, 7.208e-13, kNoAnchor},
    {500000.0, 5.215e-13, 3.0236e-7},
    {525000.0, 3.509e-13, kNoAnchor},
    {550000.0, 2.384e-13, kNoAnchor},
    {575000.0, 1.637e-13, kNoAnchor},
    {600000.0, 1.137e-13, 8.2130e-8},
    {625000.0, 7.998e-14, kNoAnchor},
    {650000.0, 5.712e-14, kNoAnchor},
    {675000.0, 4.148e-14, kNoAnchor},
    {700000.0, 3.070e-14, 3.1908e-8},
    {725000.0, 2.318e-14, kNoAnchor},
    {750000.0, 1.788e-14, kNoAnchor},
    {775000.0, 1.410e-14, kNoAnchor},
    {800000.0, 1.136e-14, 1.7036e-8},
    {825000.0, 9.339e-15, kNoAnchor},
    {850000.0, 7.824e-15, kNoAnchor},
    {875000.0, 6.664e-15, kNoAnchor},
    {900000.0, 5.759e-15, 1.0873e-8},
    {925000.0, 5.038e-15, kNoAnchor},
    {950000.0, 4.453e-15, kNoAnchor},
    {975000.0, 3.968e-15, kNoAnchor},
    {1000000.0, 3.561e-15, 7.5138e-9},
});
// clang-format on

constexpr std::size_t kNumUpper = kUpperRows.size();

static_assert(kUpperRows.front().alt_m == kUpperStartM);
static_assert(kUpperRows.back().alt_m == kTopM);
static_assert(kUpperRows.front().pressure_pa != kNoAnchor);
static_assert(kUpperRows.back().pressure_pa != kNoAnchor);

// ---------------------------------------------------------------------------------------------
// Helpers.
// ---------------------------------------------------------------------------------------------

/// Geopotential altitude [m'] of geometric altitude z_m [m], eq. 18.
double GeopotentialM(double z_m) { return kR0M * z_m / (kR0M + z_m); }

/// Acceleration of gravity at geometric altitude z_m [m/s^2], inverse-square law about r0.
double GravityMps2(double z_m) {
  const double ratio = kR0M / (kR0M + z_m);
  return kG0Mps2 * ratio * ratio;
}

/// Speed of sound [m/s] for temperature t_k [K] and sea-level molecular weight, eq. 50.
double SpeedOfSoundMps(double t_k) { return std::sqrt(kGamma * kRStarJpkmolK * t_k / kM0KgpKmol); }

/// Kinetic temperature [K] above 86 km, geometric altitude z_m [m].
double UpperKineticTemperatureK(double z_m) {
  if (z_m < kZ8M) return kT7K;
  if (z_m < kZ9M) {
    const double x = (z_m - kZ8M) / kEllipseSemiAxisM;
    return kTcK + kEllipseAK * std::sqrt(1.0 - x * x);
  }
  if (z_m < kZ10M) return kT9K + kLapse9Kpm * (z_m - kZ9M);
  const double xi = (z_m - kZ10M) * (kR0M + kZ10M) / (kR0M + z_m);
  return kTInfK - (kTInfK - kT10K) * std::exp(-kLambdaPm * xi);
}

/// M/M0 at geometric altitude z_m [m], linear between the Table 8 entries; 1 below 80 km.
double MolWeightRatio(double z_m) {
  if (z_m <= kMolWeightRatioStartM) return 1.0;
  const double s = (z_m - kMolWeightRatioStartM) / kMolWeightRatioStepM;
  const std::size_t i = std::min(static_cast<std::size_t>(s), kMolWeightRatio.size() - 2);
  const double f = s - static_cast<double>(i);
  return kMolWeightRatio[i] + f * (kMolWeightRatio[i + 1] - kMolWeightRatio[i]);
}

struct Tables {
  /// Base molecular-scale temperature T_M,b [K] and pressure P_b [Pa] of each layer; index
  /// kNumLayers is the top of the layer model (84852 m').
  std::array<double, kNumLayers + 1> base_t_k;
  std::array<double, kNumLayers + 1> base_p_pa;
  /// Upper rows k: geometric altitude [m], density [kg/m^3], its logarithm, pressure [Pa].
  std::array<double, kNumUpper> alt_m;
  std::array<double, kNumUpper> rho_kgpm3;
  std::array<double, kNumUpper> ln_rho;
  std::array<double, kNumUpper> p_pa;
  /// Upper segments k (rows k to k + 1): density decay rate -d ln(rho)/dZ [1/m] and the
  /// hydrostatic scale factor of the anchor interval that contains the segment [-].
  std::array<double, kNumUpper - 1> decay_pm;
  std::array<double, kNumUpper - 1> scale;
};

/// Pressure [Pa] after rising dh_m [m'] from a base with temperature tb_k [K], pressure pb_pa
/// [Pa] and gradient lapse_kpm [K/m'], eqs. 33a and 33b.
double LayerPressurePa(double pb_pa, double tb_k, double lapse_kpm, double dh_m) {
  if (lapse_kpm == 0.0) return pb_pa * std::exp(-kHydrostaticKpm * dh_m / tb_k);
  const double t_k = tb_k + lapse_kpm * dh_m;
  return pb_pa * std::pow(tb_k / t_k, kHydrostaticKpm / lapse_kpm);
}

/// Layer model at geometric altitude z_m [m] (valid below 86 km; extrapolates below -5 km).
AirState LayerModel(const Tables& tables, double z_m) {
  const double h_m = GeopotentialM(z_m);
  std::size_t b = 0;
  while (b + 1 < kNumLayers && h_m >= kLayerBaseGeopotM[b + 1]) ++b;
  const double dh_m = h_m - kLayerBaseGeopotM[b];
  const double tm_k = tables.base_t_k[b] + kLayerLapseKpm[b] * dh_m;
  const double p_pa =
      LayerPressurePa(tables.base_p_pa[b], tables.base_t_k[b], kLayerLapseKpm[b], dh_m);
  AirState air;
  air.pressure_pa = p_pa;
  air.density_kgpm3 = p_pa * kM0KgpKmol / (kRStarJpkmolK * tm_k);  // eq. 42
  air.temperature_k = tm_k * MolWeightRatio(z_m);
  air.speed_of_sound_mps = SpeedOfSoundMps(tm_k);  // eq. 50
  return air;
}

/// Column weight, the integral of rho g dZ [Pa], from z_a_m to z_m [m] within one upper segment:
/// rho falls exponentially at decay_pm [1/m] from rho_a_kgpm3 to rho_kgpm3 [kg/m^3], and g is
/// taken at the mid-altitude (its variation over a segment is < 0.8 %, and the error of this
/// midpoint value is second order and is absorbed in the anchor scale factor anyway).
double ColumnWeightPa(double z_a_m, double z_m, double rho_a_kgpm3, double rho_kgpm3,
                      double decay_pm) {
  return GravityMps2(0.5 * (z_a_m + z_m)) * (rho_a_kgpm3 - rho_kgpm3) / decay_pm;
}

Tables BuildTables() {
  Tables t{};
  // Layer bases, hydrostatic from sea level.
  t.base_t_k[0] = kT0K;
  t.base_p_pa[0] = kP0Pa;
  for (std::size_t b = 0; b < kNumLayers; ++b) {
    const double dh_m = kLayerBaseGeopotM[b + 1] - kLayerBaseGeopotM[b];
    t.base_t_k[b + 1] = t.base_t_k[b] + kLayerLapseKpm[b] * dh_m;
    t.base_p_pa[b + 1] = LayerPressurePa(t.base_p_pa[b], t.base_t_k[b], kLayerLapseKpm[b], dh_m);
  }

  // Upper rows. Row 0 takes the layer model's value at 86 km so the two parts join exactly.
  for (std::size_t k = 0; k < kNumUpper; ++k) {
    t.alt_m[k] = kUpperRows[k].alt_m;
    t.rho_kgpm3[k] = kUpperRows[k].density_kgpm3;
    t.p_pa[k] = kUpperRows[k].pressure_pa;
  }
  const AirState at_86 = LayerModel(t, kUpperStartM);
  t.rho_kgpm3[0] = at_86.density_kgpm3;
  t.p_pa[0] = at_86.pressure_pa;
  for (std::size_t k = 0; k < kNumUpper; ++k) t.ln_rho[k] = std::log(t.rho_kgpm3[k]);
  for (std::size_t k = 0; k + 1 < kNumUpper; ++k) {
    t.decay_pm[k] = (t.ln_rho[k] - t.ln_rho[k + 1]) / (t.alt_m[k + 1] - t.alt_m[k]);
  }

  // Pressure between anchors a < c: p_k = p_a - s W(a, k) with W the column weight from row a
  // and s = (p_a - p_c) / W(a, c), so p meets both anchors and falls monotonically.
  std::size_t a = 0;
  while (a + 1 < kNumUpper) {
    std::size_t c = a + 1;
    while (t.p_pa[c] == kNoAnchor) ++c;
    std::array<double, kNumUpper> weight{};
    for (std::size_t k = a + 1; k <= c; ++k) {
      weight[k] = weight[k - 1] + ColumnWeightPa(t.alt_m[k - 1], t.alt_m[k], t.rho_kgpm3[k - 1],
                                                 t.rho_kgpm3[k], t.decay_pm[k - 1]);
    }
    const double s = (t.p_pa[a] - t.p_pa[c]) / weight[c];
    for (std::size_t k = a; k < c; ++k) {
      t.scale[k] = s;
      if (k > a) t.p_pa[k] = t.p_pa[a] - s * weight[k];
    }
    a = c;
  }
  return t;
}

const Tables& GetTables() {
  static const Tables kTables = BuildTables();
  return kTables;
}

}  // namespace

AirState Us76IsothermalTop(double alt_m) {
  const double h_m = GeopotentialM(alt_m);
  if (!(h_m >= kLayerBaseGeopotM[kNumLayers])) return Us76(alt_m);  // and NaN
  const Tables& tables = GetTables();
  const double t_k = tables.base_t_k[kNumLayers];
  const double p_pa =
      LayerPressurePa(tables.base_p_pa[kNumLayers], t_k, 0.0, h_m - kLayerBaseGeopotM[kNumLayers]);
  return AirState{p_pa * kM0KgpKmol / (kRStarJpkmolK * t_k), p_pa, t_k, SpeedOfSoundMps(t_k)};
}

AirState Us76(double alt_m) {
  if (std::isnan(alt_m)) {
    constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
    return AirState{kNan, kNan, kNan, kNan};
  }
  const Tables& tables = GetTables();
  if (alt_m < kUpperStartM) return LayerModel(tables, alt_m);
  if (alt_m > kTopM) return AirState{0.0, 0.0, kTInfK, SpeedOfSoundMps(kTInfK)};

  // Bracketing rows k, k + 1 with alt[k] <= alt_m <= alt[k + 1].
  const auto it = std::upper_bound(tables.alt_m.begin(), tables.alt_m.end(), alt_m);
  const std::size_t k =
      std::min(static_cast<std::size_t>(it - tables.alt_m.begin()) - 1, kNumUpper - 2);
  const double f = (alt_m - tables.alt_m[k]) / (tables.alt_m[k + 1] - tables.alt_m[k]);
  AirState air;
  air.density_kgpm3 = std::exp(tables.ln_rho[k] + f * (tables.ln_rho[k + 1] - tables.ln_rho[k]));
  // Same scaled column weight as in BuildTables(), so p is continuous at the rows.
  air.pressure_pa =
      tables.p_pa[k] - tables.scale[k] * ColumnWeightPa(tables.alt_m[k], alt_m, tables.rho_kgpm3[k],
                                                        air.density_kgpm3, tables.decay_pm[k]);
  air.temperature_k = UpperKineticTemperatureK(alt_m);
  air.speed_of_sound_mps = SpeedOfSoundMps(air.temperature_k);
  return air;
}

}  // namespace rocket6::env

namespace rocket6::env {

AirState Us76OriginalTop(double alt_m) {
  // atmosphere76's last layer ends at 84.852 km (geometric, as its test reads it).
  constexpr double kTopAltM = 84852.0;
  constexpr double kTopTemperatureK = 186.946;
  constexpr double kOriginalGasConstant = 287.053;  // RGAS of global_constants.hpp
  if (alt_m < kTopAltM) return Us76(alt_m);
  return AirState{0.0, 0.0, kTopTemperatureK,
                  std::sqrt(kGamma * kOriginalGasConstant * kTopTemperatureK)};
}

}  // namespace rocket6::env
