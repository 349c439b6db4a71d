#include "gnc/orbit_plane.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace rocket6::gnc {
namespace {

// sin(beta) of the plane's pass at a point of geocentric latitude with cosine cos_lat.
double SinAzimuth(double cos_lat, double inclination_rad) {
  if (cos_lat <= 0.0) return 0.0;  // at a pole every plane through it is polar
  return std::clamp(std::cos(inclination_rad) / cos_lat, -1.0, 1.0);
}

}  // namespace

bool PlaneReachable(double lat_rad, double inclination_rad) {
  return std::abs(std::cos(inclination_rad)) <= std::cos(lat_rad) + 1e-12;
}

double InertialAzimuth(const Eigen::Vector3d& u_r_I, double inclination_rad,
                       PlaneDirection direction) {
  const Eigen::Vector3d u = u_r_I.normalized();
  const double cos_lat = std::hypot(u.x(), u.y());
  const double sb = SinAzimuth(cos_lat, inclination_rad);
  const double cb = std::sqrt(std::max(1.0 - sb * sb, 0.0));
  return std::atan2(sb, direction == PlaneDirection::kNorthbound ? cb : -cb);
}

Eigen::Vector3d PlaneNormalThrough(const Eigen::Vector3d& u_r_I, double inclination_rad,
                                   PlaneDirection direction) {
  const Eigen::Vector3d up = u_r_I.normalized();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d east = z.cross(up);
  if (east.norm() < 1e-12) east = Eigen::Vector3d::UnitY();  // at a pole: any horizontal
  east.normalize();
  const Eigen::Vector3d north = up.cross(east);
  const double beta = InertialAzimuth(up, inclination_rad, direction);
  // Velocity direction along the pass, then the normal along r x v.
  const Eigen::Vector3d u_v = north * std::cos(beta) + east * std::sin(beta);
  return up.cross(u_v).normalized();
}

double LaunchAzimuthOverRotatingEarth(double lat_rad, double radius_m, double inclination_rad,
                                      PlaneDirection direction, double speed_mps,
                                      double omega_radps) {
  const Eigen::Vector3d u{std::cos(lat_rad), 0.0, std::sin(lat_rad)};
  const double beta_i = InertialAzimuth(u, inclination_rad, direction);
  const double v_site = omega_radps * radius_m * std::cos(lat_rad);
  return std::atan2(speed_mps * std::sin(beta_i) - v_site, speed_mps * std::cos(beta_i));
}

Eigen::Vector3d PlaneNormalFromNode(double inclination_rad, double node_rad) {
  const double si = std::sin(inclination_rad);
  return {si * std::sin(node_rad), -si * std::cos(node_rad), std::cos(inclination_rad)};
}

double AscendingNodeAngle(const Eigen::Vector3d& r_I, const Eigen::Vector3d& v_I) {
  const Eigen::Vector3d h = r_I.cross(v_I);
  // The node line points along z x h.
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ().cross(h);
  if (n.norm() < 1e-12 * h.norm()) return 0.0;
  return std::atan2(n.y(), n.x());
}

double GreenwichMeanSiderealTime(double days_from_j2000) {
  const double t = days_from_j2000 / 36525.0;  // Julian centuries of UT1
  // Seconds of time: 67310.54841 + (876600 h + 8640184.812866) T + 0.093104 T^2 - 6.2e-6 T^3.
  const double sec = 67310.54841 + (876600.0 * 3600.0 + 8640184.812866) * t + 0.093104 * t * t -
                     6.2e-6 * t * t * t;
  const double turns = sec / 86400.0;
  double frac = turns - std::floor(turns);
  return frac * 2.0 * std::numbers::pi;
}

}  // namespace rocket6::gnc

namespace rocket6::gnc {

double DaysFromJ2000(int year, int month, int day, int hour, int minute, double second) {
  // Vallado Algorithm 14: the Julian date, then the offset from JD 2451545.0.
  const double jd = 367.0 * year - std::floor(7.0 * (year + std::floor((month + 9) / 12.0)) / 4.0) +
                    std::floor(275.0 * month / 9.0) + day + 1721013.5 +
                    ((second / 60.0 + minute) / 60.0 + hour) / 24.0;
  return jd - 2451545.0;
}

ApsidesPoint PointOnOrbit(double rp_m, double ra_m, double r_m, double gm_m3ps2) {
  const double a = 0.5 * (rp_m + ra_m);
  const double p = 2.0 * rp_m * ra_m / (rp_m + ra_m);
  ApsidesPoint out;
  out.radius_m = r_m;
  out.speed_mps = std::sqrt(gm_m3ps2 * (2.0 / r_m - 1.0 / a));
  const double cos_g = std::sqrt(gm_m3ps2 * p) / (r_m * out.speed_mps);
  out.flight_path_angle_rad = std::acos(std::clamp(cos_g, -1.0, 1.0));
  return out;
}

}  // namespace rocket6::gnc
