#include "frames/rotations.hpp"

#include <algorithm>
#include <cmath>

namespace rocket6::frames {

Eigen::Matrix3d DcmFromEuler321(const Euler321& e) {
  const double cps = std::cos(e.psi_rad), sps = std::sin(e.psi_rad);
  const double cth = std::cos(e.theta_rad), sth = std::sin(e.theta_rad);
  const double cph = std::cos(e.phi_rad), sph = std::sin(e.phi_rad);
  Eigen::Matrix3d t;
  t << cth * cps, cth * sps, -sth,                                          //
      sph * sth * cps - cph * sps, sph * sth * sps + cph * cps, sph * cth,  //
      cph * sth * cps + sph * sps, cph * sth * sps - sph * cps, cph * cth;
  return t;
}

Euler321 Euler321FromDcm(const Eigen::Matrix3d& t) {
  Euler321 e;
  e.theta_rad = std::asin(std::clamp(-t(0, 2), -1.0, 1.0));
  e.psi_rad = std::atan2(t(0, 1), t(0, 0));
  e.phi_rad = RollFromDcm(t);
  return e;
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0.0, -a.z(), a.y(),  //
      a.z(), 0.0, -a.x(),   //
      -a.y(), a.x(), 0.0;
  return s;
}

}  // namespace rocket6::frames
