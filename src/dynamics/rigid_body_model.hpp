#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>

#include "dynamics/model_types.hpp"
#include "dynamics/state.hpp"
#include "vehicle/airframe_derivatives.hpp"
#include "vehicle/constant_aero.hpp"
#include "vehicle/rigid_body.hpp"

namespace rocket6::dynamics {

struct PlantEval;
struct PlantInputs;

/// A rigid body with constant mass properties (full inertia tensor) and constant aerodynamic
/// coefficients: the NESC check cases (NASA/TM-2015-218675). No states of its own (its segment
/// of the state stays zero), no stages, no motor, no controls: it ignores the vehicle commands.
/// The model interface is described in dynamics/vehicle_model.hpp.
struct RigidBodyModel {
  vehicle::MassParams mass;
  vehicle::ConstantAeroParams aero;

  /// Nothing beyond the common evaluation.
  struct Eval {};

  /// The constant-coefficient body needs alpha and beta in its derivatives too.
  static constexpr bool kAirDataAnglesInDerivatives = true;

  void Loads(const ContinuousState& s, const PlantInputs& u, PlantEval& e) const;
  void Derivatives(const PlantEval& e, const ContinuousState& s, const PlantInputs& u,
                   StateVector& dx) const;
  void Project(ContinuousState&) const {}

  int StageCount() const { return 0; }
  RcsMomentLimits StageRcsLimits(int) const { return {}; }
  void StartStage(ContinuousState&) const {}
  std::optional<double> BurnoutTime(double, const ContinuousState&, const VehicleCommands&) const {
    return std::nullopt;
  }
  void Burnout(ContinuousState&, const VehicleCommands&) const {}
  double FuelExpendedKg(const ContinuousState&) const { return 0.0; }
  double FuelRemainingKg(const ContinuousState&, const VehicleCommands&) const { return 0.0; }
  std::optional<vehicle::AirframeDerivatives> ControlDerivatives(
      const PlantEval&, const PlantInputs&, const vehicle::AirframeDerivatives*) const {
    return std::nullopt;
  }
  VehicleTelemetry Telemetry(const PlantEval&, const ContinuousState&, const PlantInputs&) const {
    return {};
  }
  std::span<const StatePart> StateParts() const { return {}; }
};

}  // namespace rocket6::dynamics
