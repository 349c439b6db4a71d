#pragma once

#include <Eigen/Core>

namespace rocket6::vehicle {

/// Flow quantities of the body relative to the air mass.
struct AirData {
  Eigen::Vector3d v_BA_B = Eigen::Vector3d::Zero();  ///< velocity wrt air, body axes, m/s
  double airspeed_mps = 0.0;
  double alpha_rad = 0.0;        ///< atan2(w, u)
  double beta_rad = 0.0;         ///< asin(v / V)
  double alpha_total_rad = 0.0;  ///< angle between body x and the relative wind, acos(u / V)
  /// Aerodynamic roll angle, atan2(v, w): the load plane's angle about body x (0 with no
  /// cross flow). Defined for every direction of the cross flow (the original forced 180 deg
  /// whenever w < 0, MODELS.md 12 item 1).
  double phi_aero_rad = 0.0;
  double sin_phi_aero = 0.0;  ///< v / sqrt(v^2 + w^2), without a trigonometric call
  double cos_phi_aero = 1.0;  ///< w / sqrt(v^2 + w^2)
  double mach = 0.0;
  double qbar_pa = 0.0;
};

/// Air data from the air-relative velocity in body axes and the ambient density and speed of
/// sound. At zero airspeed alpha = beta = 0 (the angles are undefined there).
/// with_angles = false computes only what the SLV's aeroballistic tables use (total angle of
/// attack, the load plane's sine and cosine) and leaves alpha, beta and phi' NaN.
/// airspeed_lag_mps != 0 gives the original's air data with its airspeed one step old
/// (docs/deviations.md 36): the airspeed lowered by the lag (the change over one step), where
/// that is positive, normalises the total angle of attack, acos(min(u / V_old, 1)), so that it
/// reads 0 below a threshold while the vehicle accelerates (about 0.9 deg at 11 s of the SLV's
/// boost), and it gives airspeed_mps, Mach and dynamic pressure; v_BA_B, alpha, beta and phi'
/// stay those of the current velocity.
AirData ComputeAirData(const Eigen::Vector3d& v_BA_B, double density_kgpm3,
                       double speed_of_sound_mps, bool with_angles = true,
                       double airspeed_lag_mps = 0.0);

/// Fills in alpha, beta and phi' of air data computed without them: the same values as
/// ComputeAirData with with_angles = true.
void AddAirDataAngles(AirData& a);

}  // namespace rocket6::vehicle
