#include "gnc/ins.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>

#include "env/gravity.hpp"

namespace rocket6::gnc {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& v) {
  const double a = v.norm();
  if (a == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, v / a).toRotationMatrix();
}

namespace {

Eigen::Vector3d Draw(core::RandomStream& s, const Eigen::Vector3d& sigma) {
  // Fixed order x, y, z: the axes a draw lands on do not depend on the compiler.
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = s.Gaussian(0.0, sigma[i]);
  return out;
}

}  // namespace

Ins::Ins(const InsParams& params, const frames::EarthParams& earth, uint64_t run_seed)
    : params_(params),
      earth_(earth),
      walk_stream_(core::StreamSeed(run_seed, "ins.random_walk")),
      noise_rate_{params.noise_period, core::SimTime{0}} {
  if (params_.ideal) return;
  // Each error kind from its own stream, so that changing one sigma leaves the others' draws.
  const auto draw = [&](const char* name, const Eigen::Vector3d& sigma) {
    core::RandomStream s(core::StreamSeed(run_seed, name));
    return Draw(s, sigma);
  };
  inst_.gyro_misalignment_rad = draw("ins.gyro_misalignment", params_.gyro.misalignment_rad);
  inst_.gyro_scale = draw("ins.gyro_scale", params_.gyro.scale_factor);
  inst_.gyro_bias_radps = draw("ins.gyro_bias", params_.gyro.bias);
  inst_.accel_misalignment_rad = draw("ins.accel_misalignment", params_.accel.misalignment_rad);
  inst_.accel_scale = draw("ins.accel_scale", params_.accel.scale_factor);
  inst_.accel_bias_mps2 = draw("ins.accel_bias", params_.accel.bias);
  core::RandomStream initial(core::StreamSeed(run_seed, "ins.initial_errors"));
  dr_ = Draw(initial, params_.initial_position_sigma_m);
  dv_ = Draw(initial, params_.initial_velocity_sigma_mps);
  psi_ = Draw(initial, params_.initial_tilt_sigma_rad);
  gyro_matrix_ = inst_.gyro_scale.asDiagonal().toDenseMatrix() + Skew(inst_.gyro_misalignment_rad);
  accel_matrix_ =
      inst_.accel_scale.asDiagonal().toDenseMatrix() + Skew(inst_.accel_misalignment_rad);
}

Eigen::Vector3d Ins::GyroError(const InsTruth& t) const {
  return inst_.gyro_bias_radps + gyro_matrix_ * t.w_BI_B + gyro_walk_;
}

Eigen::Vector3d Ins::AccelError(const InsTruth& t) const {
  Eigen::Vector3d e = inst_.accel_bias_mps2 + accel_matrix_ * t.f_sp_B + accel_walk_;
  // The calibrated part of the x scale factor (zero unless the GPS filter estimates it).
  if (accel_scale_correction_x_ != 0.0) e.x() -= accel_scale_correction_x_ * t.f_sp_B.x();
  return e;
}

const Eigen::Matrix3d& Ins::TiltRotation(const Eigen::Vector3d& psi) const {
  // Bitwise, so that a -0 and a +0 are not taken for each other.
  if (std::memcmp(psi.data(), tilt_memo_psi_.data(), sizeof(double) * 3) != 0) {
    tilt_memo_psi_ = psi;
    tilt_memo_ = RotationFromVector(-psi);
  }
  return tilt_memo_;
}

Ins::Rates Ins::ErrorRates(const InsTruth& t, const Eigen::Vector3d& g_t_I,
                           const Eigen::Vector3d& psi, const Eigen::Vector3d& dv,
                           const Eigen::Vector3d& dr) const {
  Rates r;
  r.psi_dot = t.T_BI.transpose() * GyroError(t);
  const Eigen::Matrix3d T_BIC = t.T_BI * TiltRotation(psi);
  r.df_I = T_BIC.transpose() * (t.f_sp_B + AccelError(t)) - t.T_BI.transpose() * t.f_sp_B;
  const Eigen::Vector3d dg = env::Gravitation(t.r_BI_I + dr, earth_) - g_t_I;
  r.dv_dot = r.df_I + dg;
  r.dr_dot = dv;
  return r;
}

void Ins::Initialize(const InsTruth& truth) {
  last_ = truth;
  if (!params_.ideal) g_last_I_ = env::Gravitation(truth.r_BI_I, earth_);
}

void Ins::Propagate(const InsTruth& truth) {
  if (params_.ideal) {
    last_ = truth;
    return;
  }
  const double h = truth.t_s - last_.t_s;
  if (h <= 0.0) {
    last_ = truth;
    g_last_I_ = env::Gravitation(truth.r_BI_I, earth_);
    return;
  }
  // Heun: Euler predictor with the rates at the previous instant, trapezoid corrector with
  // the rates at the predicted state and the new truth. The white noise of the random walks
  // is drawn on its own clock and held over its period.
  const core::SimTime now = core::SimTime::FromSeconds(truth.t_s);
  if ((params_.gyro.random_walk.squaredNorm() > 0.0 ||
       params_.accel.random_walk.squaredNorm() > 0.0) &&
      noise_rate_.Due(now)) {
    const double root_h = std::sqrt(params_.noise_period.Seconds());
    gyro_walk_ = Draw(walk_stream_, params_.gyro.random_walk) / root_h;
    accel_walk_ = Draw(walk_stream_, params_.accel.random_walk) / root_h;
  }
  // Gravity at the true positions: the previous instant's from the last step (the same
  // function of the same position), the new one's kept for the next.
  const Eigen::Vector3d g_I = env::Gravitation(truth.r_BI_I, earth_);
  const Rates k1 = ErrorRates(last_, g_last_I_, psi_, dv_, dr_);
  const Eigen::Vector3d psi1 = psi_ + h * k1.psi_dot;
  const Eigen::Vector3d dv1 = dv_ + h * k1.dv_dot;
  const Eigen::Vector3d dr1 = dr_ + h * k1.dr_dot;
  const Rates k2 = ErrorRates(truth, g_I, psi1, dv1, dr1);
  psi_ += 0.5 * h * (k1.psi_dot + k2.psi_dot);
  dv_ += 0.5 * h * (k1.dv_dot + k2.dv_dot);
  dr_ += 0.5 * h * (k1.dr_dot + k2.dr_dot);
  dv_sensed_err_ += 0.5 * h * (k1.df_I + k2.df_I);
  turned_rad_ += 0.5 * h * (last_.w_BI_B.norm() + truth.w_BI_B.norm());
  last_ = truth;
  g_last_I_ = g_I;
}

NavSolution Ins::Solution() const {
  NavSolution n;
  n.r_BI_I = last_.r_BI_I + dr_;
  n.v_BI_I = last_.v_BI_I + dv_;
  n.T_BI = params_.ideal ? last_.T_BI : Eigen::Matrix3d(last_.T_BI * TiltRotation(psi_));
  n.w_BI_B = params_.ideal ? last_.w_BI_B : Eigen::Vector3d(last_.w_BI_B + GyroError(last_));
  n.f_sp_B = params_.ideal ? last_.f_sp_B : Eigen::Vector3d(last_.f_sp_B + AccelError(last_));
  return n;
}

Eigen::Matrix3d Ins::ComputedAttitude(const Eigen::Matrix3d& T_BI) const {
  return params_.ideal ? T_BI : Eigen::Matrix3d(T_BI * TiltRotation(psi_));
}

void Ins::CorrectPositionVelocity(const Eigen::Vector3d& dr_m, const Eigen::Vector3d& dv_mps) {
  dr_ -= dr_m;
  dv_ -= dv_mps;
}

void Ins::CorrectTilt(const Eigen::Vector3d& dpsi_rad) { psi_ -= dpsi_rad; }

void Ins::CorrectAccelScaleX(double ds) { accel_scale_correction_x_ += ds; }

}  // namespace rocket6::gnc
