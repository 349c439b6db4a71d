#include "vehicle/air_data.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rocket6::vehicle {
namespace {

// The cross flow's speed, sqrt(v^2 + w^2): the load plane is defined where it is > 0.
double CrossFlow(const Eigen::Vector3d& v) { return std::sqrt(v.y() * v.y() + v.z() * v.z()); }

}  // namespace

AirData ComputeAirData(const Eigen::Vector3d& v_BA_B, double density_kgpm3,
                       double speed_of_sound_mps, bool with_angles, double airspeed_lag_mps) {
  AirData a;
  a.v_BA_B = v_BA_B;
  a.airspeed_mps = v_BA_B.norm();
  if (a.airspeed_mps > 0.0) {
    const double cross = CrossFlow(v_BA_B);
    if (cross > 0.0) {
      a.sin_phi_aero = v_BA_B.y() / cross;
      a.cos_phi_aero = v_BA_B.z() / cross;
    }
    if (!with_angles) {
      constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
      a.alpha_rad = a.beta_rad = kNaN;
      if (cross > 0.0) a.phi_aero_rad = kNaN;
    }
  }
  // alpha, beta and phi' are those of the current airspeed, also where a lagging one follows.
  if (with_angles) AddAirDataAngles(a);
  // The original's lagging airspeed (docs/deviations.md 36), where it is positive, normalises
  // total alpha and gives Mach and q-bar.
  const double v_old = a.airspeed_mps - airspeed_lag_mps;
  if (airspeed_lag_mps != 0.0 && v_old > 0.0) a.airspeed_mps = v_old;
  if (a.airspeed_mps > 0.0) {
    a.alpha_total_rad = std::acos(std::clamp(v_BA_B.x() / a.airspeed_mps, -1.0, 1.0));
  }
  a.mach = speed_of_sound_mps > 0.0 ? a.airspeed_mps / speed_of_sound_mps : 0.0;
  a.qbar_pa = 0.5 * density_kgpm3 * a.airspeed_mps * a.airspeed_mps;
  return a;
}

void AddAirDataAngles(AirData& a) {
  const Eigen::Vector3d& v = a.v_BA_B;
  a.alpha_rad = a.beta_rad = a.phi_aero_rad = 0.0;
  if (a.airspeed_mps <= 0.0) return;
  a.alpha_rad = std::atan2(v.z(), v.x());
  a.beta_rad = std::asin(std::clamp(v.y() / a.airspeed_mps, -1.0, 1.0));
  if (CrossFlow(v) > 0.0) a.phi_aero_rad = std::atan2(v.y(), v.z());
}

}  // namespace rocket6::vehicle
