#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "daveml/model.hpp"
#include "dynamics/model_types.hpp"
#include "dynamics/state.hpp"
#include "vehicle/airframe_derivatives.hpp"

namespace rocket6::dynamics {

struct PlantEval;
struct PlantInputs;

/// A variable of a DAVE-ML model that the rocket sets or reads, with the factor from the
/// file's units to SI (value_SI = si_factor * value_file). variable -1: the file lacks it.
struct DaveMlSignal {
  int variable = -1;
  double si_factor = 1.0;
  bool present() const { return variable >= 0; }
};

/// The flight-condition inputs the rocket gives any of its DAVE-ML files that declares them,
/// by their AIAA S-119 standard names (DaveMlFlightInputName).
enum class DaveMlFlightInput {
  kAngleOfAttack,    ///< angleOfAttack: alpha
  kAngleOfSideslip,  ///< angleOfSideslip: beta
  kTrueAirspeed,     ///< trueAirspeed
  kMach,             ///< mach
  kDynamicPressure,  ///< dynamicPressure
  kAltitudeMsl,      ///< altitudeMSL: geodetic altitude
  kRollRate,         ///< bodyAngularRate_Roll: p (wrt inertial)
  kPitchRate,        ///< bodyAngularRate_Pitch: q
  kYawRate,          ///< bodyAngularRate_Yaw: r
  kCount
};
inline constexpr int kDaveMlFlightInputs = static_cast<int>(DaveMlFlightInput::kCount);
/// The S-119 name of a flight-condition input.
const char* DaveMlFlightInputName(int input);

/// One DAVE-ML file of the rocket: the compiled model, its starting values and the flight
/// condition inputs it declares.
struct DaveMlPart {
  std::shared_ptr<const daveml::Model> model;
  std::vector<double> initial;  ///< model->InitialValues()
  std::array<DaveMlSignal, kDaveMlFlightInputs> flight;
};

/// Most variables of one file the rocket evaluates (its evaluation buffer is on the stack).
inline constexpr int kDaveMlMaxVariables = 1024;

/// Parameters of a staged rocket whose aerodynamics, propulsion and mass properties are three
/// DAVE-ML (AIAA S-119) files (vehicle.model: daveml; docs/scenarios.md), as NASA's two-stage
/// rocket of NESC check case 17 is given.
struct DaveMlRocketParams {
  DaveMlPart aero, propulsion, inertia;
  struct Stage {
    DaveMlSignal firing;            ///< propulsion input: 1 while this stage burns, else 0
    DaveMlSignal fuel_used;         ///< inertia input: fuel burned from this stage, kg
    DaveMlSignal fuel_fraction;     ///< inertia output: fraction of its fuel left (0: depleted)
    double fuel_capacity_kg = 0.0;  ///< fuel used at which fuel_fraction reaches 0
    double fuel_flow_kgps = 0.0;    ///< massDot while it burns (depends on the flags only)
  };
  std::vector<Stage> stages;
  DaveMlSignal stages_dropped;  ///< inertia input: number of stages dropped (0 at lift-off)
  /// Aerodynamics: reference area and lengths; force coefficients in body axes, or as lift,
  /// drag and side force; moment coefficients about the moment reference centre.
  DaveMlSignal ref_area, ref_length_long, ref_length_lat;
  bool body_force_coefficients = false;
  std::array<DaveMlSignal, 3> force_coef;   ///< body X, Y, Z; or lift, side force, drag
  std::array<DaveMlSignal, 3> moment_coef;  ///< roll, pitch, yaw
  std::array<DaveMlSignal, 3> thrust_force, thrust_moment;  ///< body axes, N and N m
  DaveMlSignal mass_flow;                                   ///< massDot, kg/s
  DaveMlSignal mass;
  std::array<DaveMlSignal, 3> moment_of_inertia;   ///< roll, pitch, yaw
  std::array<DaveMlSignal, 3> product_of_inertia;  ///< XY, YZ, ZX (positive integrals)
  std::array<DaveMlSignal, 3> cm_wrt_mrc;          ///< centre of mass wrt the MRC, body axes

  /// Departures a reference simulation made from the files, to fly it for comparison
  /// (docs/scenarios.md, scenarios/nesc/atmos_17_as_sim06.yaml); the defaults follow the files.
  /// Reference area in place of the aero file's referenceArea, m^2 (0: the file's).
  double ref_area_override_m2 = 0.0;
  /// k of an added moment -k (dJ/dt) w_BE_B while a stage burns (0: none, as the case
  /// defines it). NESC sim 06's moments carry it with k = 1/2, rates wrt the Earth.
  double inertia_rate_moment_factor = 0.0;
};

/// The DAVE-ML rocket as a vehicle model (the interface is described in
/// dynamics/vehicle_model.hpp). Each evaluation runs the inertia file (mass properties and the
/// centre of mass relative to the moment reference centre, from the fuel each stage has
/// burned and the stages dropped), the propulsion file (thrust and mass flow from the firing
/// flags) and the aero file (coefficients from the flight condition); the aerodynamic force
/// and moment about the moment reference centre are transferred to the centre of mass,
/// M_cm = M_mrc - r_cm/mrc x F (the case's README, "Hooking up the models").
///
/// Its state, in the model segment of ContinuousState: [0] fuel burned from the active stage,
/// kg. Discontinuities: the active stage's depletion (BurnoutTime: the fuel flow is constant
/// while a stage burns, so the instant is exact); ignition of the next stage between steps,
/// which drops the spent one (its fuel goes with it: the inertia file is told the stages
/// dropped). Euler's equations with the full inertia tensor of the inertia file, without a
/// dI/dt or jet-damping term (as the SLV; params.inertia_rate_moment_factor adds a reference
/// simulation's). No controls and no RCS.
struct DaveMlRocketModel {
  DaveMlRocketParams params;

  static constexpr int kFuel = ContinuousState::kModel;  ///< fuel burned by the active stage

  /// What an evaluation adds for it.
  struct Eval {
    Eigen::Matrix3d J_B_kgm2 = Eigen::Matrix3d::Identity();  ///< about the centre of mass
    Eigen::Vector3d r_cm_mrc_B_m = Eigen::Vector3d::Zero();  ///< centre of mass wrt the MRC
    double thrust_n = 0.0;                                   ///< along body x
    double mass_flow_kgps = 0.0;
  };

  /// The lift and drag coefficients need alpha and beta inside the integrator too.
  static constexpr bool kAirDataAnglesInDerivatives = true;

  void Loads(const ContinuousState& s, const PlantInputs& u, PlantEval& e) const;
  void Derivatives(const PlantEval& e, const ContinuousState& s, const PlantInputs& u,
                   StateVector& dx) const;
  void Project(ContinuousState&) const {}

  int StageCount() const { return static_cast<int>(params.stages.size()); }
  RcsMomentLimits StageRcsLimits(int) const { return {}; }
  void StartStage(ContinuousState& s) const { s.x[kFuel] = 0.0; }
  std::optional<double> BurnoutTime(double t_s, const ContinuousState& s,
                                    const VehicleCommands& c) const;
  void Burnout(ContinuousState& s, const VehicleCommands& c) const {
    s.x[kFuel] = params.stages[c.stage].fuel_capacity_kg;
  }
  double FuelExpendedKg(const ContinuousState& s) const { return s.x[kFuel]; }
  double FuelRemainingKg(const ContinuousState& s, const VehicleCommands& c) const {
    return params.stages[c.stage].fuel_capacity_kg - s.x[kFuel];
  }
  std::optional<vehicle::AirframeDerivatives> ControlDerivatives(
      const PlantEval&, const PlantInputs&, const vehicle::AirframeDerivatives*) const {
    return std::nullopt;
  }
  VehicleTelemetry Telemetry(const PlantEval& e, const ContinuousState& s,
                             const PlantInputs& u) const;
  std::span<const StatePart> StateParts() const;

  /// The inertia file's inputs for stage `stage` active with fuel_used_kg burned from it:
  /// the stages below it dropped with all their fuel burned, the ones above it full. Writes
  /// into values (the inertia file's variables, from its initial values).
  void SetInertiaInputs(int stage, double fuel_used_kg, std::span<double> values) const;

  /// The inertia tensor about the centre of mass from the inertia file's outputs.
  Eigen::Matrix3d InertiaTensor(std::span<const double> values) const;
  /// dJ/dt while stage `stage` burns with fuel_used_kg burned: the inertia file's tensor
  /// differenced over fuel (central; one-sided at the ends of the load) times the fuel flow.
  Eigen::Matrix3d InertiaRate(int stage, double fuel_used_kg) const;
};

}  // namespace rocket6::dynamics
