#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>

#include "dynamics/model_types.hpp"
#include "dynamics/state.hpp"
#include "vehicle/airframe_derivatives.hpp"
#include "vehicle/slv.hpp"

namespace rocket6::dynamics {

struct PlantEval;
struct PlantInputs;

/// The Small Launch Vehicle (the original ROCKET6): stages whose mass properties follow the fuel
/// expended, aero tables per configuration, thrust through a gimballed first-stage nozzle with
/// second-order actuators, RCS moments. The model interface is described in
/// dynamics/vehicle_model.hpp.
///
/// Its states, in the model segment of ContinuousState (kModel + ...):
///   [0]    fuel expended by the active stage, kg
///   [1..4] nozzle pitch angle eta, its rate, nozzle yaw angle zeta, its rate (rad, rad/s)
/// Discontinuities: the active stage's burn-out (the fuel is gone), found inside a step at its
/// exact instant by BurnoutTime; ignition of the next stage (StartStage) between steps.
/// The thrust (and flow) after a cut-off, as a fraction of their values when burning:
/// impulse_scale exp(-t / time_constant), t the time since cut-off; 0 without termination.
double TailOffFraction(const vehicle::StageParams& stage, double since_cutoff_s);
/// The active stage's thrust and flow at t_s as a fraction of their full values: its thrust
/// curve while it burns, after a cut-off the curve's value then times TailOffFraction.
double FlowFraction(const vehicle::StageParams& stage, double t_s, const VehicleCommands& c);

struct SlvModel {
  vehicle::SlvParams params;

  static constexpr int kFuel = ContinuousState::kModel;        ///< fuel expended, kg
  static constexpr int kNozzle = ContinuousState::kModel + 1;  ///< eta, eta', zeta, zeta'
  static_assert(kNozzle + 4 <= ContinuousState::kModel + ContinuousState::kModelSize);

  /// What an evaluation adds for the SLV.
  struct Eval {
    double thrust_n = 0.0;
    /// FlowFraction at this evaluation where the thrust used it (a thrust curve, a tail-off):
    /// the fuel flow of Derivatives is the same fraction, not computed twice.
    double flow_fraction = 0.0;
    vehicle::SlvAeroCoefficients aero;
  };

  /// The aeroballistic tables read the total angle of attack and the load plane's sine and
  /// cosine only: alpha, beta and phi' are left out inside the integrator.
  static constexpr bool kAirDataAnglesInDerivatives = false;

  static double FuelExpended(const ContinuousState& s) { return s.x[kFuel]; }
  static double EtaRad(const ContinuousState& s) { return s.x[kNozzle]; }
  static double ZetaRad(const ContinuousState& s) { return s.x[kNozzle + 2]; }
  /// Whether the thrust and the flow are FlowFraction of their full values (a burning stage
  /// with a thrust curve, a terminated motor's tail-off while it has fuel) rather than full or
  /// none.
  static bool FlowFollowsFraction(const vehicle::StageParams& stage, const ContinuousState& s,
                                  const VehicleCommands& c);

  /// Loads: tables of the active configuration, thrust through the nozzle (mass, aero loads,
  /// loads without the RCS moment, and Eval).
  void Loads(const ContinuousState& s, const PlantInputs& u, PlantEval& e) const;
  /// Angular acceleration (axisymmetric body about the current centre of mass), fuel flow and
  /// nozzle actuator dynamics, into dx.
  void Derivatives(const PlantEval& e, const ContinuousState& s, const PlantInputs& u,
                   StateVector& dx) const;
  /// After a step: the nozzle states onto their limits (vehicle::Project).
  void Project(ContinuousState& s) const;

  int StageCount() const { return static_cast<int>(params.stages.size()); }
  RcsMomentLimits StageRcsLimits(int stage) const;
  /// At a stage's ignition: no fuel expended, the nozzle at rest in the centre.
  void StartStage(ContinuousState& s) const;
  /// The instant (s) the burning stage's fuel is gone, from t_s with the fuel flow constant;
  /// nullopt with no motor burning.
  std::optional<double> BurnoutTime(double t_s, const ContinuousState& s,
                                    const VehicleCommands& c) const;
  /// The state at burn-out: all the active stage's fuel expended.
  void Burnout(ContinuousState& s, const VehicleCommands& c) const;
  double FuelExpendedKg(const ContinuousState& s) const { return FuelExpended(s); }
  double FuelRemainingKg(const ContinuousState& s, const VehicleCommands& c) const;
  /// The autopilot's airframe derivatives at the evaluated flight condition
  /// (vehicle::ComputeAirframeDerivatives): at zero total alpha, or with
  /// params.original.autopilot_derivatives_at_alpha at the current one, keeping `held`'s slopes
  /// where the original does.
  std::optional<vehicle::AirframeDerivatives> ControlDerivatives(
      const PlantEval& e, const PlantInputs& u, const vehicle::AirframeDerivatives* held) const;
  VehicleTelemetry Telemetry(const PlantEval& e, const ContinuousState& s,
                             const PlantInputs& u) const;
  std::span<const StatePart> StateParts() const;
};

}  // namespace rocket6::dynamics
