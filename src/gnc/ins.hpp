#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "core/random.hpp"
#include "frames/earth.hpp"

namespace rocket6::gnc {

/// One-sigma errors of a triad of inertial instruments, per axis (drawn once per run).
struct InstrumentSigmas {
  Eigen::Vector3d misalignment_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale_factor = Eigen::Vector3d::Zero();  ///< dimensionless
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();          ///< gyro rad/s, accelerometer m/s^2
  /// White noise density: gyro rad/sqrt(s) (angle random walk), accelerometer m/s/sqrt(s).
  Eigen::Vector3d random_walk = Eigen::Vector3d::Zero();
};

/// A space-stabilised strapdown INS described by its error model (Zipfel, Modeling and
/// Simulation of Aerospace Vehicle Dynamics, ch. 10; MODELS.md 10.9).
struct InsParams {
  bool ideal = true;  ///< true: the computed state is the truth exactly
  InstrumentSigmas gyro, accel;
  /// One-sigma initial errors: position (m), velocity (m/s), tilt (rad), inertial axes.
  Eigen::Vector3d initial_position_sigma_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d initial_velocity_sigma_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d initial_tilt_sigma_rad = Eigen::Vector3d::Zero();
  /// Random-walk noise is drawn on this clock (so the realisation does not depend on the
  /// integration step).
  core::SimTime noise_period = core::SimTime::FromMicroseconds(1000);
};

/// The instrument errors of one run.
struct InsInstrumentErrors {
  Eigen::Vector3d gyro_misalignment_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_misalignment_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
};

/// The true motion the instruments sense at one instant.
struct InsTruth {
  double t_s = 0.0;
  Eigen::Matrix3d T_BI = Eigen::Matrix3d::Identity();
  Eigen::Vector3d w_BI_B = Eigen::Vector3d::Zero();  ///< body rate wrt inertial, body axes
  Eigen::Vector3d f_sp_B = Eigen::Vector3d::Zero();  ///< specific force, body axes
  Eigen::Vector3d r_BI_I = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_BI_I = Eigen::Vector3d::Zero();
};

/// What the navigation computer believes: the state guidance and control fly on.
struct NavSolution {
  Eigen::Vector3d r_BI_I, v_BI_I;
  Eigen::Matrix3d T_BI;
  Eigen::Vector3d w_BI_B, f_sp_B;
};

/// The INS error state, propagated alongside the true trajectory (inertial axes):
///   gyro error  e_w = b_g + (diag(s_g) + [m_g x]) w_BI_B (+ angle random walk),
///   tilt        psi' = T_BI^T e_w, and the computed attitude T_BIC = T_BI exp(-[psi x]),
///   accel error e_f = b_a + (diag(s_a) + [m_a x]) f_B (+ velocity random walk),
///   velocity    dv' = (T_BIC^T (f_B + e_f) - T_BI^T f_B) + (g(r + dr) - g(r)),
///   position    dr' = dv.
/// The specific-force error is formed from both attitudes exactly, rather than linearised,
/// so it is consistent with T_BIC by construction, and the gravity error is the difference of
/// the gravity model at the computed and the true position. Heun's method between the task's
/// instants with the truth at both ends.
class Ins {
 public:
  Ins(const InsParams& params, const frames::EarthParams& earth, uint64_t run_seed);

  /// Start at the truth of t = 0 (draws nothing; the errors were drawn at construction).
  void Initialize(const InsTruth& truth);
  /// Propagate the errors from the previous instant to truth.t_s.
  void Propagate(const InsTruth& truth);
  /// The navigation solution at the instant of the last Propagate/Initialize.
  NavSolution Solution() const;

  /// The attitude the INS computes when the true one is T_BI (with the current tilt).
  Eigen::Matrix3d ComputedAttitude(const Eigen::Matrix3d& T_BI) const;

  /// External fixes: subtract the estimated errors (GPS: position and velocity; star
  /// tracker: tilt).
  void CorrectPositionVelocity(const Eigen::Vector3d& dr_m, const Eigen::Vector3d& dv_mps);
  void CorrectTilt(const Eigen::Vector3d& dpsi_rad);
  /// Calibration in flight: subtract an estimate of the accelerometers' x-axis scale-factor
  /// error (the GPS filter's accel_scale_state). instrument_errors() keeps the drawn errors.
  void CorrectAccelScaleX(double ds);
  /// The x-axis scale-factor estimate subtracted so far.
  double accel_scale_correction_x() const { return accel_scale_correction_x_; }

  const Eigen::Vector3d& position_error_I() const { return dr_; }
  const Eigen::Vector3d& velocity_error_I() const { return dv_; }
  const Eigen::Vector3d& tilt_I() const { return psi_; }
  /// Error of the integral of the computed specific force (inertial axes) since the start:
  /// what guidance's sensed velocity increments are off by.
  const Eigen::Vector3d& sensed_dv_error_I() const { return dv_sensed_err_; }
  /// The angle the body has turned through since t = 0, the integral of |w_BI| (rad): what
  /// the gyros' scale and misalignment errors act on (errors mode only).
  double turned_rad() const { return turned_rad_; }
  const InsInstrumentErrors& instrument_errors() const { return inst_; }
  bool ideal() const { return params_.ideal; }

 private:
  struct Rates {
    Eigen::Vector3d psi_dot, dv_dot, dr_dot, df_I;
  };
  /// The rates at truth t (g_t_I: gravity at its position) with the errors psi, dv, dr.
  Rates ErrorRates(const InsTruth& t, const Eigen::Vector3d& g_t_I, const Eigen::Vector3d& psi,
                   const Eigen::Vector3d& dv, const Eigen::Vector3d& dr) const;
  /// exp(-[psi x]), remembered for the last psi asked for: each step's first rates use the
  /// tilt the last solution used, bit for bit unless a fix has corrected it since.
  const Eigen::Matrix3d& TiltRotation(const Eigen::Vector3d& psi) const;
  Eigen::Vector3d GyroError(const InsTruth& t) const;
  Eigen::Vector3d AccelError(const InsTruth& t) const;

  InsParams params_;
  frames::EarthParams earth_;
  InsInstrumentErrors inst_;
  /// diag(scale) + [misalignment x] of the gyros and the accelerometers, formed once from the
  /// drawn errors (GyroError and AccelError apply them at every step).
  Eigen::Matrix3d gyro_matrix_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d accel_matrix_ = Eigen::Matrix3d::Zero();
  core::RandomStream walk_stream_;
  Eigen::Vector3d gyro_walk_ = Eigen::Vector3d::Zero();  ///< held white noise, rad/s
  Eigen::Vector3d accel_walk_ = Eigen::Vector3d::Zero();
  core::Rate noise_rate_;
  InsTruth last_;
  Eigen::Vector3d g_last_I_ = Eigen::Vector3d::Zero();  ///< gravity at last_.r_BI_I
  mutable Eigen::Vector3d tilt_memo_psi_ = Eigen::Vector3d::Zero();
  mutable Eigen::Matrix3d tilt_memo_ = Eigen::Matrix3d::Identity();  ///< exp(-[0 x])
  Eigen::Vector3d psi_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dv_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dr_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dv_sensed_err_ = Eigen::Vector3d::Zero();
  double turned_rad_ = 0.0;
  double accel_scale_correction_x_ = 0.0;
};

/// The skew-symmetric matrix [v x] with [v x] w = v x w.
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);
/// The rotation matrix exp([v x]) of the rotation vector v.
Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& v);

}  // namespace rocket6::gnc
