#pragma once

#include <Eigen/Core>
#include <optional>

#include "frames/earth.hpp"

namespace rocket6::gnc {

/// A position and velocity, Earth-centred inertial axes (m, m/s).
struct OrbitState {
  Eigen::Vector3d r_m;
  Eigen::Vector3d v_mps;
};

/// Two-body (Keplerian) propagation over dt_s (either sign) about a centre of gravitational
/// parameter gm: universal-variable formulation with Stumpff functions, Newton iteration on
/// the universal anomaly (Vallado, Fundamentals of Astrodynamics and Applications, 4th ed.,
/// algorithm 8, "KEPLER"; Curtis, Orbital Mechanics, sec. 3.7). Valid for elliptic, parabolic
/// and hyperbolic orbits. No allocation.
OrbitState KeplerPropagate(const OrbitState& s0, double dt_s, double gm);

/// Elements of the osculating two-body orbit of a position and velocity.
struct OsculatingElements {
  double semi_major_axis_m = 0.0;  ///< a = -gm / (2 energy); negative for a hyperbola
  double eccentricity = 0.0;
  double perigee_radius_m = 0.0;  ///< a (1 - e)
  double apogee_radius_m = 0.0;   ///< a (1 + e)
  double inclination_rad = 0.0;   ///< of the orbit plane to the inertial x-y (equatorial) plane
};

/// The osculating orbit of r_m, v_mps (Earth-centred inertial axes, m, m/s) about a point mass
/// of gravitational parameter gm (m^3/s^2): from the specific energy and angular momentum
/// (Vallado, Fundamentals of Astrodynamics and Applications, 4th ed., algorithm 9, "RV2COE").
/// Precondition: r, v not parallel (h != 0).
OsculatingElements OsculatingOrbit(const Eigen::Vector3d& r_m, const Eigen::Vector3d& v_mps,
                                   double gm);

/// Where a two-body (vacuum, point-mass) trajectory meets the ellipsoid.
struct Impact {
  double time_s = 0.0;   ///< since the run's start (the same clock as the state's t_s)
  double lat_rad = 0.0;  ///< geodetic, on the rotating Earth at that time
  double lon_rad = 0.0;
};

/// The orbit figures of a state, with the apsides placed over the ellipsoid.
struct OrbitFigures {
  OsculatingElements elements;
  /// Geodetic altitude of the apsis points themselves (the ellipsoid under each apsis, not the
  /// equatorial radius): a (1 -+ e) along the eccentricity vector, +-.
  double perigee_altitude_m = 0.0;
  double apogee_altitude_m = 0.0;
  /// The perigee lies below the ellipsoid: the trajectory comes back down (it is no orbit).
  bool suborbital = false;
  /// For a suborbital state: the first descent through the ellipsoid on the two-body
  /// trajectory (no drag, no J2, no thrust), found by propagation and bisection to 1 us.
  std::optional<Impact> impact;
};

/// Orbit figures of position r_BI_I and velocity v_BI_I (Earth-centred inertial, m, m/s) at
/// time t_s of the run, over the scenario's ellipsoid (which turns with earth.omega_radps, as
/// frames::T_EI). The apsides' altitudes are geodetic; for a circular orbit (e = 0) the
/// perigee is taken at the state's own position. Precondition: r, v not parallel.
OrbitFigures OrbitFiguresOf(const Eigen::Vector3d& r_BI_I, const Eigen::Vector3d& v_BI_I,
                            double t_s, const frames::EarthParams& earth);

}  // namespace rocket6::gnc
