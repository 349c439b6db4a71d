#pragma once

#include <Eigen/Core>
#include <optional>

namespace rocket6::gnc {

/// Which pass of the target plane over the launch site is flown: the ascending (northbound)
/// or the descending (southbound) one.
enum class PlaneDirection { kNorthbound, kSouthbound };

/// An orbit plane to be met at cut-off. Inertial axes I have z along the Earth's spin axis
/// (frames::T_EI), so the inclination is that of the plane to I's x-y plane.
struct OrbitPlaneTarget {
  double inclination_rad = 0.0;
  PlaneDirection direction = PlaneDirection::kNorthbound;
  /// The unit normal (along the angular momentum r x v) of a plane fixed in I, when its node
  /// is given (guidance.target.ascending_node_deg with initial.epoch_utc); without it the node
  /// is free: the plane is the one of the inclination through the predicted cut-off point.
  std::optional<Eigen::Vector3d> normal_I;
  /// Greenwich's sidereal angle at lift-off (initial.epoch_utc), which turns angles in I into
  /// right ascensions; without an epoch nodes are reported as Earth-fixed longitudes only.
  std::optional<double> sidereal_angle_at_liftoff_rad;
  /// The node's right ascension asked for (with normal_I), for the outputs.
  std::optional<double> node_right_ascension_rad;
};

/// The unit normal (along r x v) of the plane of inclination inclination_rad containing the
/// direction u_r_I, for the given pass. Spherical trigonometry: at geocentric latitude phi the
/// plane's azimuth beta (from north towards east) has sin(beta) = cos(i) / cos(phi) (Vallado,
/// "Fundamentals of Astrodynamics and Applications", 4th ed., Eq. 6-19); northbound takes
/// cos(beta) >= 0. An inclination below the latitude (|cos i| > cos phi) is clamped to the
/// plane that comes closest (beta = +-90 deg); PlaneReachable says whether that happened.
Eigen::Vector3d PlaneNormalThrough(const Eigen::Vector3d& u_r_I, double inclination_rad,
                                   PlaneDirection direction);

/// Whether a plane of this inclination passes over geocentric latitude lat_rad.
bool PlaneReachable(double lat_rad, double inclination_rad);

/// The inertial azimuth (rad, from north towards east) of the plane's pass over the point u_r_I.
double InertialAzimuth(const Eigen::Vector3d& u_r_I, double inclination_rad,
                       PlaneDirection direction);

/// The launch azimuth wrt the rotating Earth (rad, from north towards east) that puts an
/// insertion at inertial speed speed_mps into the plane's pass over geocentric latitude
/// lat_rad at distance radius_m from the axis' centre: the inertial velocity
/// speed (cos b_I, sin b_I) (north, east) minus the site's eastward speed omega r cos(lat)
/// (Vallado Eq. 6-21's rotating-Earth correction).
double LaunchAzimuthOverRotatingEarth(double lat_rad, double radius_m, double inclination_rad,
                                      PlaneDirection direction, double speed_mps,
                                      double omega_radps);

/// The unit normal of the plane of inclination i whose ascending node lies at angle
/// node_rad in I's x-y plane from I's x axis: (sin i sin node, -sin i cos node, cos i).
Eigen::Vector3d PlaneNormalFromNode(double inclination_rad, double node_rad);

/// The angle (rad, in (-pi, pi]) of the ascending node of the orbit (r, v) in I's x-y plane
/// from I's x axis; 0 for an equatorial orbit.
double AscendingNodeAngle(const Eigen::Vector3d& r_I, const Eigen::Vector3d& v_I);

/// Greenwich mean sidereal time (rad, in [0, 2 pi)) at a UT1 instant given as days from
/// J2000.0 (2000-01-01 12:00 UT1): IAU 1982 (Vallado Eq. 3-47).
double GreenwichMeanSiderealTime(double days_from_j2000);

}  // namespace rocket6::gnc

namespace rocket6::gnc {

/// Days from J2000.0 (2000-01-01 12:00) of a civil date and time (proleptic Gregorian), by the
/// Julian day number (Vallado Algorithm 14, valid 1900-2100).
double DaysFromJ2000(int year, int month, int day, int hour, int minute, double second);

/// Radius, speed and flight path angle (rad, >= 0: climbing from perigee) at radius r_m on the
/// two-body orbit of perigee and apogee radii rp_m <= r_m <= ra_m: vis-viva and the angular
/// momentum sqrt(gm p), p = 2 rp ra / (rp + ra) (Vallado Eqs. 2-55, 2-79).
struct ApsidesPoint {
  double radius_m = 0.0;
  double speed_mps = 0.0;
  double flight_path_angle_rad = 0.0;
};
ApsidesPoint PointOnOrbit(double rp_m, double ra_m, double r_m, double gm_m3ps2);

}  // namespace rocket6::gnc
