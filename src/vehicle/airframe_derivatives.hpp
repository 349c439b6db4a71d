#pragma once

namespace rocket6::vehicle {

/// Dimensional airframe and control derivatives at one flight condition, as the acceleration
/// autopilot's gain schedule needs them (Zipfel, Modeling and Simulation of Aerospace Vehicle
/// Dynamics, sec. 9.2; MODELS.md 10.5). SI per radian. A vehicle model with a controllable
/// nozzle or fins computes them from its own tables; the autopilot reads only this struct.
struct AirframeDerivatives {
  double cla_per_deg = 0.0;  ///< normal-force slope
  double cma_per_deg = 0.0;  ///< pitching-moment slope about the centre of mass
  double dla = 0.0;          ///< normal acceleration per alpha, m/s^2
  double dma = 0.0;          ///< pitch acceleration per alpha, 1/s^2
  double dmq = 0.0;          ///< pitch damping, 1/s
  double dmde = 0.0;         ///< pitch acceleration per control deflection command, 1/s^2
  double dyb = 0.0, dnb = 0.0, dnr = 0.0, dndr = 0.0;  ///< yaw counterparts
  double static_margin_cal = 0.0;  ///< -cma/cla, calibres; > 0 is statically stable
  double load_limit_mps2 = 0.0;    ///< min(normal force at alpha limit, structural limit)
};

}  // namespace rocket6::vehicle
