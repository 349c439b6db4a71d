#pragma once

#include <Eigen/Core>

#include "frames/earth.hpp"

namespace rocket6::frames {

/// Geodetic coordinates on the scenario's ellipsoid (radians, metres above the ellipsoid).
struct Geodetic {
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  double alt_m = 0.0;
};

/// Earth-fixed (ECEF) position of a geodetic point. Exact closed form
/// (e.g. Zipfel, Modeling and Simulation of Aerospace Vehicle Dynamics, 3rd ed., sec. 3.2.2).
Eigen::Vector3d GeodeticToEcef(const Geodetic& g, const EarthParams& earth);

/// Geodetic coordinates of an Earth-fixed position, to rounding: from half the Earth's radius
/// outward two passes of Bowring's iteration, trigonometry-free; deeper, Vermeille's closed
/// form (one cube root), and about the centre, where that does not apply, a fixed-point
/// iteration on latitude, lat = atan2(z + e^2 N(lat) sin(lat), p), to 1e-14 rad.
Geodetic EcefToGeodetic(const Eigen::Vector3d& r_E, const EarthParams& earth);

/// Geodetic coordinates and the local-level frame of an Earth-fixed position together: the
/// frame's direction cosines come from the same geometry, without trigonometric functions.
struct LocalLevel {
  Geodetic geodetic;
  Eigen::Matrix3d T_DE;
};
/// Which angles EcefToLocalLevel computes: the others are left NaN (an atan2 call saved for
/// each where only the altitude and the frame, or the latitude too, are needed).
enum class GeodeticAngles { kNone, kLatitude, kLatitudeAndLongitude };
LocalLevel EcefToLocalLevel(const Eigen::Vector3d& r_E, const EarthParams& earth,
                            GeodeticAngles angles = GeodeticAngles::kLatitudeAndLongitude);

/// Direction cosine matrix of the geodetic local-level frame D (north, east, down) wrt the
/// Earth-fixed frame E: v_D = T_DE * v_E.
Eigen::Matrix3d T_DE(double lat_rad, double lon_rad);

/// Earth-fixed wrt inertial: v_E = T_EI(t) * v_I. I is aligned with E at t = 0 and E turns
/// about the common z axis at omega_radps.
Eigen::Matrix3d T_EI(double t_s, const EarthParams& earth);

}  // namespace rocket6::frames
