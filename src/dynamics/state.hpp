#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rocket6::dynamics {

/// The one continuous state the integrator advances. Layout (SI):
///   [0..2]   r_BI_I   position of the centre of mass wrt Earth's centre, inertial axes, m
///   [3..5]   v_BI_I   inertial velocity, inertial axes, m/s
///   [6..9]   q_IB     attitude quaternion (w, x, y, z), v_I = q_IB v_B q_IB*, unit norm
///   [10..12] w_BI_B   body angular velocity wrt inertial, body axes, rad/s
///   [13..17] the vehicle model's own states, a segment of fixed size that the model interprets
///            (dynamics/vehicle_model.hpp; SLV: fuel expended by the active stage, the nozzle
///            states; the rigid body has none and leaves it zero). Fixed so that the state stays
///            one fixed-size vector for every model: no allocation, no per-model integrator.
///   [18..20] v_WE_D   smoothed mean wind wrt Earth, NED, m/s (when the wind is smoothed)
///   [21..23] dv_sensed_I  integral of the specific force, inertial axes, m/s (what ideal
///                         accelerometers accumulate; guidance and navigation difference it)
inline constexpr int kStateSize = 24;
using StateVector = Eigen::Matrix<double, kStateSize, 1>;

struct ContinuousState {
  static constexpr int kR = 0, kV = 3, kQ = 6, kW = 10, kModel = 13, kWind = 18, kDv = 21;
  static constexpr int kModelSize = kWind - kModel;  ///< size of the vehicle model's segment
  StateVector x = StateVector::Zero();

  auto r_BI_I() { return x.segment<3>(kR); }
  auto r_BI_I() const { return x.segment<3>(kR); }
  auto v_BI_I() { return x.segment<3>(kV); }
  auto v_BI_I() const { return x.segment<3>(kV); }
  auto w_BI_B() { return x.segment<3>(kW); }
  auto w_BI_B() const { return x.segment<3>(kW); }
  auto v_WE_D() { return x.segment<3>(kWind); }
  auto v_WE_D() const { return x.segment<3>(kWind); }
  auto dv_sensed_I() const { return x.segment<3>(kDv); }
  Eigen::Quaterniond q_IB() const { return {x[kQ], x[kQ + 1], x[kQ + 2], x[kQ + 3]}; }
  void set_q_IB(const Eigen::Quaterniond& q) { x.segment<4>(kQ) << q.w(), q.x(), q.y(), q.z(); }
  /// T_BI = T_IB^T (v_B = T_BI v_I).
  Eigen::Matrix3d T_BI() const { return q_IB().toRotationMatrix().transpose(); }
};

}  // namespace rocket6::dynamics
