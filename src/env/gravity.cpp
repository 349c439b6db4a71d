#include "env/gravity.hpp"

#include <cmath>

namespace rocket6::env {

Eigen::Vector3d Gravitation(const Eigen::Vector3d& r, const frames::EarthParams& earth) {
  const double r2 = r.squaredNorm();
  const double rn = std::sqrt(r2);
  const double mu_r3 = earth.gm_m3ps2 / (r2 * rn);
  if (earth.gravity == frames::GravityModel::kPointMass) return -mu_r3 * r;
  const double k = 1.5 * earth.j2 * earth.semi_major_axis_m * earth.semi_major_axis_m / r2;
  const double z2_r2 = r.z() * r.z() / r2;
  const double f_xy = 1.0 + k * (1.0 - 5.0 * z2_r2);
  const double f_z = 1.0 + k * (3.0 - 5.0 * z2_r2);
  return {-mu_r3 * f_xy * r.x(), -mu_r3 * f_xy * r.y(), -mu_r3 * f_z * r.z()};
}

Eigen::Vector3d GravitationOriginalNorthSign(const Eigen::Vector3d& r,
                                             const frames::EarthParams& earth) {
  const Eigen::Vector3d g = Gravitation(r, earth);
  // Split the field into its radial part and the rest, which lies along the meridian (the J2
  // field has no east component), and reverse the rest.
  const Eigen::Vector3d u_r = r.normalized();
  const Eigen::Vector3d g_radial = g.dot(u_r) * u_r;
  return g_radial - (g - g_radial);
}

}  // namespace rocket6::env
