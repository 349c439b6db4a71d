#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/constants.hpp"
#include "env/weather_atmosphere.hpp"
#include "env/wind.hpp"

namespace rocket6::env {
namespace {

// The Wallops Island January deck (../shared/reference/rocket6g/weather_deck_Wallops.asc,
// transcribed in MODELS.md 9.4); the temperature table's repeated 30000 m breakpoint (a step of
// zero height) is written once here, so this test does not depend on how tables treat steps.
WeatherAtmosphereParams Wallops() {
  const std::vector<double> alt{0, 2000, 5000, 10000, 20000, 30000, 40000, 50000};
  return {
      core::Table1D(alt, {1.10, 0.90, 0.70, 0.40, 0.08, 0.018, 0.004, 0.0}),
      core::Table1D(alt, {102000, 79000, 55000, 27000, 5500, 1086, 200, 0}),
      core::Table1D({0, 2000, 5000, 10000, 20000, 30000, 40000, 50000, 60000, 70000, 80000, 100000},
                    {18, 5, -15, -48, -58, -46.5, -25, -5, -28, -55, -75, -90})};
}

// Reference: hand values of the deck's breakpoints and of linear interpolation between them;
// T = tempc + 273.16 and a = sqrt(1.4 * 287.053 * T) as the original (MODELS.md 10.3).
// Tolerance: a few ulps (1e-12 relative).
TEST(WeatherAtmosphere, DeckValuesAndInterpolation) {
  const WeatherAtmosphereParams p = Wallops();
  const AirState sl = WeatherAtmosphere(p, 0.0);
  EXPECT_NEAR(sl.density_kgpm3, 1.10, 1e-12);
  EXPECT_NEAR(sl.pressure_pa, 102000.0, 1e-9);
  EXPECT_NEAR(sl.temperature_k, 291.16, 1e-12);
  EXPECT_NEAR(sl.speed_of_sound_mps, std::sqrt(1.4 * 287.053 * 291.16), 1e-10);

  // Midway between 2000 and 5000 m.
  const AirState mid = WeatherAtmosphere(p, 3500.0);
  EXPECT_NEAR(mid.density_kgpm3, 0.80, 1e-12);
  EXPECT_NEAR(mid.pressure_pa, 67000.0, 1e-9);
  EXPECT_NEAR(mid.temperature_k, -5.0 + 273.16, 1e-12);
  EXPECT_NEAR(mid.speed_of_sound_mps, std::sqrt(1.4 * 287.053 * 268.16), 1e-10);

  // Above the density/pressure tables (held at 0); temperature still from its longer table:
  // 60 km, -28 deg C.
  const AirState high = WeatherAtmosphere(p, 60000.0);
  EXPECT_EQ(high.density_kgpm3, 0.0);
  EXPECT_EQ(high.pressure_pa, 0.0);
  EXPECT_NEAR(high.temperature_k, 245.16, 1e-12);
  // Beyond the last temperature breakpoint the value is held: -90 deg C.
  EXPECT_NEAR(WeatherAtmosphere(p, 2e5).temperature_k, 183.16, 1e-12);
}

TableWindParams WallopsWind() {
  constexpr double d = core::kDegToRad;
  return {core::Table1D({0, 2000, 5000, 10000, 20000, 30000, 40000, 50000, 60000, 70000, 80000},
                        {0, 10, 20, 32, 14, 20, 20, 50, 70, 10, 0}),
          core::Table1D({0, 2000, 5000, 10000, 20000, 30000, 80000},
                        {0, -70 * d, -80 * d, -90 * d, -90 * d, -90 * d, -90 * d}),
          1.0};
}

// Reference: v = [-speed cos(dir), -speed sin(dir), 0] by hand: the air moves away from the
// direction it comes from. Tolerance 1e-12 m/s.
TEST(TableWind, NedVectorPointsAwayFromTheFromDirection) {
  const double d = core::kDegToRad;
  TableWindParams from_north{core::Table1D({0.0}, {10.0}), core::Table1D({0.0}, {0.0}), 1.0};
  EXPECT_NEAR((TableWindNed(from_north, 100.0) - Eigen::Vector3d(-10, 0, 0)).norm(), 0, 1e-12);
  TableWindParams from_east{core::Table1D({0.0}, {10.0}), core::Table1D({0.0}, {90 * d}), 1.0};
  EXPECT_NEAR((TableWindNed(from_east, 100.0) - Eigen::Vector3d(0, -10, 0)).norm(), 0, 1e-12);

  const TableWindParams w = WallopsWind();
  // 2000 m: 10 m/s from -70 deg (west-north-west), blowing toward east-south-east:
  // north -10 cos(-70 deg) = -3.42, east -10 sin(-70 deg) = +9.40 m/s.
  const Eigen::Vector3d v2 = TableWindNed(w, 2000.0);
  EXPECT_NEAR(v2.x(), -10 * std::cos(-70 * d), 1e-12);
  EXPECT_NEAR(v2.y(), 10 * std::sin(70 * d), 1e-12);
  EXPECT_EQ(v2.z(), 0.0);
  // 7500 m: speed 26 m/s, direction -85 deg (both interpolated linearly).
  const Eigen::Vector3d v75 = TableWindNed(w, 7500.0);
  EXPECT_NEAR(v75.x(), -26 * std::cos(-85 * d), 1e-12);
  EXPECT_NEAR(v75.y(), -26 * std::sin(-85 * d), 1e-12);
  // 40 km: 20 m/s from the west: blowing east.
  EXPECT_NEAR((TableWindNed(w, 40000.0) - Eigen::Vector3d(0, 20, 0)).norm(), 0, 1e-12);
}

// Reference: the first-order lag's step response v_s(t) = v_raw (1 - e^{-t/twind}) in closed
// form, integrated here with classical RK4 at h = 0.01 s (global error ~ (h/twind)^4 / 120 of
// the step, ~1e-10); tolerance 1e-9 m/s.
TEST(TableWind, SmoothingLagFollowsTheFirstOrderStepResponse) {
  const Eigen::Vector3d raw(-3.0, 9.0, 0.5);
  const double twind = 1.0;
  EXPECT_NEAR((SmoothedWindDerivative(raw, Eigen::Vector3d::Zero(), 2.0) - raw / 2.0).norm(), 0.0,
              1e-15);
  Eigen::Vector3d vs = Eigen::Vector3d::Zero();
  const double h = 0.01;
  for (int k = 1; k <= 300; ++k) {
    const Eigen::Vector3d k1 = SmoothedWindDerivative(raw, vs, twind);
    const Eigen::Vector3d k2 = SmoothedWindDerivative(raw, vs + 0.5 * h * k1, twind);
    const Eigen::Vector3d k3 = SmoothedWindDerivative(raw, vs + 0.5 * h * k2, twind);
    const Eigen::Vector3d k4 = SmoothedWindDerivative(raw, vs + h * k3, twind);
    vs += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    const double t = k * h;
    ASSERT_NEAR((vs - raw * (1 - std::exp(-t / twind))).norm(), 0.0, 1e-9) << t;
  }
}

// A kTable wind on one altitude axis, located once (table_axis_shared), is each component's
// own Eval bit for bit: at the breakpoints, between them, outside the axis and at NaN.
TEST(TableWind, SharedAxisIsLocatedOnceAndGivesEachTablesOwnValue) {
  const std::vector<double> alt{0, 500, 1000, 1000, 3000, 12000, 30000};  // 1000 m repeated
  WindParams w;
  w.model = WindModel::kTable;
  w.north_mps = core::Table1D(alt, {1.5, -2.25, 3.125, 7.0, -4.5, 20.75, 0.0});
  w.east_mps = core::Table1D(alt, {0.1, 0.2, 0.3, -0.4, 5.5, 33.3, 12.0});
  w.down_mps = core::Table1D(alt, {0.0, 0.01, -0.02, 0.0, 0.5, -1.0, 0.0});
  std::vector<double> at{-10.0,    0.0,    250.0,   999.999, 1000.0,
                         1000.001, 2999.0, 30000.0, 1e6,     std::nan("")};
  for (int k = 0; k < 2000; ++k) at.push_back(15.37 * k - 100.0);
  FindSharedWindAxis(w);
  ASSERT_TRUE(w.table_axis_shared);
  WindParams shared = w;
  w.table_axis_shared = false;
  for (const double h : at) {
    const Eigen::Vector3d a = WindNed(w, h), b = WindNed(shared, h);
    for (int i = 0; i < 3; ++i) {
      if (std::isnan(a[i])) {
        EXPECT_TRUE(std::isnan(b[i])) << h;
      } else {
        EXPECT_EQ(std::bit_cast<std::uint64_t>(a[i]), std::bit_cast<std::uint64_t>(b[i])) << h;
      }
    }
  }
  // Another axis for one component: not shared.
  w.down_mps = core::Table1D({0, 30000}, {0.0, 1.0});
  FindSharedWindAxis(w);
  EXPECT_FALSE(w.table_axis_shared);
}

}  // namespace
}  // namespace rocket6::env
