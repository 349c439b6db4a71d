#pragma once

#include <Eigen/Core>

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

}  // namespace rocket6::gnc
