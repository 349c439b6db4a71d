#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/constants.hpp"
#include "frames/geodetic.hpp"
#include "frames/rotations.hpp"

namespace rocket6::frames {
namespace {

using core::kDegToRad;

const EarthParams kWgs84{};

// WGS84 semi-minor axis b = a (1 - f) = 6356752.314245 m (NIMA TR8350.2, Table 3.3).
constexpr double kB = 6356752.314245;

TEST(Geodetic, KnownPoints) {
  // Equator, prime meridian: (a, 0, 0).
  Eigen::Vector3d r = GeodeticToEcef({0.0, 0.0, 0.0}, kWgs84);
  EXPECT_NEAR(r.x(), 6378137.0, 1e-6);
  EXPECT_NEAR(r.y(), 0.0, 1e-6);
  EXPECT_NEAR(r.z(), 0.0, 1e-6);
  // North pole at 1000 m: (0, 0, b + 1000).
  r = GeodeticToEcef({90 * kDegToRad, 0.0, 1000.0}, kWgs84);
  EXPECT_NEAR(r.z(), kB + 1000.0, 1e-6);
  EXPECT_NEAR(std::hypot(r.x(), r.y()), 0.0, 1e-6);
  // Equator at 90 deg east, 30000 ft: NESC case 1 starts at gePosition_ft_X 2.09556463253e7 ft
  // at longitude 0; here the same radius along y.
  r = GeodeticToEcef({0.0, 90 * kDegToRad, 9144.0}, kWgs84);
  EXPECT_NEAR(r.y(), 2.09556463253e7 * 0.3048, 1e-3);
  // 45 deg N, 0 E, h = 0: x = N cos(lat), z = N (1 - e^2) sin(lat), with
  // N = a / sqrt(1 - e^2 / 2) = 6388838.29 m (hand value).
  r = GeodeticToEcef({45 * kDegToRad, 0.0, 0.0}, kWgs84);
  EXPECT_NEAR(r.x(), 4517590.879, 1e-3);
  EXPECT_NEAR(r.z(), 4487348.409, 1e-3);
}

TEST(Geodetic, RoundTripEverywhere) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> lat(-90.0, 90.0), lon(-180.0, 180.0), alt(-1e4, 2e6);
  for (int i = 0; i < 20000; ++i) {
    const Geodetic g{lat(rng) * kDegToRad, lon(rng) * kDegToRad, alt(rng)};
    const Geodetic back = EcefToGeodetic(GeodeticToEcef(g, kWgs84), kWgs84);
    ASSERT_NEAR(back.lat_rad, g.lat_rad, 1e-12);
    ASSERT_NEAR(back.alt_m, g.alt_m, 1e-6);
    if (std::abs(g.lat_rad) < 89.9 * kDegToRad) {
      ASSERT_NEAR(back.lon_rad, g.lon_rad, 1e-12);
    }
  }
  // Far out (GPS orbits) and deep inside, where the closed form hands over to the iteration:
  // the geodetic coordinates found map back onto the same point.
  for (const Eigen::Vector3d& r :
       {Eigen::Vector3d(2.0e7, -1.0e7, 1.5e7), Eigen::Vector3d(1.0e5, 2.0e4, 1.0e5),
        Eigen::Vector3d(3.0e3, 0.0, -2.0e3)}) {
    const Eigen::Vector3d back = GeodeticToEcef(EcefToGeodetic(r, kWgs84), kWgs84);
    ASSERT_NEAR((back - r).norm(), 0.0, 1e-6 * std::max(1.0, r.norm() / 1e6));
  }
  // The poles themselves.
  const Geodetic pole = EcefToGeodetic({0.0, 0.0, -kB - 50.0}, kWgs84);
  EXPECT_NEAR(pole.lat_rad, -90 * kDegToRad, 1e-12);
  EXPECT_NEAR(pole.alt_m, 50.0, 1e-6);
}

// Above half the Earth's radius (Bowring's two passes) the local level frame and the height
// are those of the geodetic point to rounding: sin and cos of latitude to a few 1e-16, the
// height to nanometres (GeodeticToEcef's own rounding of a 6e6 m position is 1e-9 m).
TEST(Geodetic, LocalLevelToRoundingAboveHalfTheRadius) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> lat(-90.0, 90.0), lon(-180.0, 180.0), alt(-3e6, 3e7);
  for (int i = 0; i < 20000; ++i) {
    const Geodetic g{lat(rng) * kDegToRad, lon(rng) * kDegToRad, alt(rng)};
    const Eigen::Vector3d r = GeodeticToEcef(g, kWgs84);
    const LocalLevel ll = EcefToLocalLevel(r, kWgs84);
    ASSERT_NEAR(-ll.T_DE(2, 2), std::sin(g.lat_rad), 2e-15) << i;
    ASSERT_NEAR(ll.T_DE(0, 2), std::cos(g.lat_rad), 2e-15) << i;
    ASSERT_NEAR(ll.geodetic.lat_rad, g.lat_rad, 2e-15) << i;
    ASSERT_NEAR(ll.geodetic.alt_m, g.alt_m, 1e-8 * std::max(1.0, r.norm() / 6.4e6)) << i;
  }
}

TEST(Geodetic, SphereReducesToSphericalCoordinates) {
  EarthParams sphere;
  sphere.shape = EarthShape::kSphere;
  sphere.flattening = 0.0;
  const Geodetic g{30 * kDegToRad, 60 * kDegToRad, 500.0};
  const Eigen::Vector3d r = GeodeticToEcef(g, sphere);
  EXPECT_NEAR(r.norm(), 6378137.0 + 500.0, 1e-6);
  EXPECT_NEAR(std::asin(r.z() / r.norm()), g.lat_rad, 1e-14);
}

TEST(Rotations, LocalLevelIsOrthonormalAndPointsDownAlongTheNormal) {
  const double lat = 34.68 * kDegToRad, lon = -120.49 * kDegToRad;
  const Eigen::Matrix3d t = T_DE(lat, lon);
  EXPECT_TRUE((t * t.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-14));
  EXPECT_NEAR(t.determinant(), 1.0, 1e-14);
  // Moving up along the normal by 1 m changes the position by -(down axis).
  const Eigen::Vector3d up =
      GeodeticToEcef({lat, lon, 1.0}, kWgs84) - GeodeticToEcef({lat, lon, 0.0}, kWgs84);
  EXPECT_TRUE((t * up).isApprox(Eigen::Vector3d(0, 0, -1), 1e-9));
}

TEST(Rotations, ChainRuleAndEulerRoundTrip) {
  const double t_s = 123.4;
  const EarthParams e;
  const Eigen::Matrix3d T_DI = T_DE(0.3, -2.0) * T_EI(t_s, e);
  const Euler321 eu{-83 * kDegToRad, 37 * kDegToRad, 12 * kDegToRad};
  const Eigen::Matrix3d T_BD = DcmFromEuler321(eu);
  const Eigen::Matrix3d T_BI = T_BD * T_DI;
  // Inner letters cancel: T_BD * T_DI == T_BI and hence T_BI * T_DI^T == T_BD.
  EXPECT_TRUE((T_BI * T_DI.transpose()).isApprox(T_BD, 1e-14));
  const Euler321 back = Euler321FromDcm(T_BD);
  EXPECT_NEAR(back.psi_rad, eu.psi_rad, 1e-14);
  EXPECT_NEAR(back.theta_rad, eu.theta_rad, 1e-14);
  EXPECT_NEAR(back.phi_rad, eu.phi_rad, 1e-14);
  // Each elementary rotation: yaw of 90 deg turns north into body -y.
  const Eigen::Matrix3d yaw90 = DcmFromEuler321({90 * kDegToRad, 0, 0});
  EXPECT_TRUE((yaw90 * Eigen::Vector3d(1, 0, 0)).isApprox(Eigen::Vector3d(0, -1, 0), 1e-14));
}

// On the pad (pitch 90 deg, the attitude built through the inertial frame as the simulation
// builds it) atan2 of rounding noise splits psi and phi arbitrarily: the recorded split must
// give the attitude back, as at any other pitch.
TEST(Rotations, RecoverableEulerAtGimbalLock) {
  const EarthParams e;
  const Eigen::Matrix3d T_DI = T_DE(0.5, 2.2) * T_EI(0.0, e);
  for (const double theta_deg : {90.0, -90.0, 89.0, 37.0}) {
    for (const double psi_deg : {0.0, 97.0, -120.0}) {
      const Euler321 eu{psi_deg * kDegToRad, theta_deg * kDegToRad, 12 * kDegToRad};
      const Eigen::Matrix3d T_BD = (DcmFromEuler321(eu) * T_DI) * T_DI.transpose();
      const Euler321 back = Euler321FromDcmRecoverable(T_BD);
      EXPECT_TRUE(DcmFromEuler321(back).isApprox(T_BD, 1e-9))
          << "theta " << theta_deg << " psi " << psi_deg;
      EXPECT_NEAR(back.theta_rad, eu.theta_rad, 1e-7);
      if (std::abs(theta_deg) < 89.5) {
        EXPECT_NEAR(back.psi_rad, eu.psi_rad, 1e-12);
      }
    }
  }
}

TEST(Rotations, EarthRotationAngle) {
  const EarthParams e;
  const Eigen::Matrix3d t = T_EI(86164.0905, e);  // one sidereal day (IERS)
  // 7.292115e-5 rad/s x 86164.0905 s = 2 pi + 1.6e-5 rad; within that of the identity.
  EXPECT_TRUE(t.isApprox(Eigen::Matrix3d::Identity(), 2e-5));
  const Eigen::Vector3d x_E = T_EI(1000.0, e) * Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR(std::atan2(-x_E.y(), x_E.x()), 7.292115e-5 * 1000.0, 1e-15);
}

}  // namespace
}  // namespace rocket6::frames
