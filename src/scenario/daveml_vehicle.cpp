#include "scenario/daveml_vehicle.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "daveml/units.hpp"

namespace rocket6::scenario {
namespace {

using config::MapReader;
using dynamics::DaveMlPart;
using dynamics::DaveMlSignal;

std::string Where(const daveml::Model& m, int variable) {
  return fmt::format("{}:{}", m.file(), m.variables()[variable].line);
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// A file and what the rocket has connected of it.
struct Part {
  std::string key;  // the scenario key that names the file
  DaveMlPart* part;
  std::vector<bool> connected;
  const daveml::Model& model() const { return *part->model; }
};

// The signal for a variable, with its units' factor to SI; refused when rocket6 does not know
// the units.
DaveMlSignal Signal(MapReader& r, const Part& p, int variable, const std::string& key) {
  const daveml::Variable& v = p.model().variables()[variable];
  const auto factor = daveml::SiFactor(v.units);
  if (!factor) {
    r.Fail(key, fmt::format("{}: variable '{}' has units '{}', which rocket6 does not know",
                            Where(p.model(), variable), v.name, v.units));
  }
  return {variable, *factor};
}

// A variable by an S-119 standard name: its name attribute, or when no name matches exactly, the
// one name that differs only in case (twostage_aero.dml writes lateralReferencelength).
std::optional<int> FindStandard(const daveml::Model& m, const std::string& name) {
  const auto& vars = m.variables();
  for (std::size_t i = 0; i < vars.size(); ++i) {
    if (vars[i].name == name) return static_cast<int>(i);
  }
  std::optional<int> found;
  for (std::size_t i = 0; i < vars.size(); ++i) {
    if (Lower(vars[i].name) == Lower(name)) {
      if (found) return std::nullopt;
      found = static_cast<int>(i);
    }
  }
  return found;
}

// An output the rocket reads by its standard name; absent: not present, or refused if required.
DaveMlSignal Output(MapReader& r, Part& p, const std::string& name, bool required) {
  const auto v = FindStandard(p.model(), name);
  if (!v) {
    if (required) {
      r.Fail(p.key, fmt::format("{}: the model has no variable named '{}' (AIAA S-119), which the "
                                "rocket needs",
                                p.model().file(), name));
    }
    return {};
  }
  return Signal(r, p, *v, p.key);
}

// An input named in the scenario (by name or varID); it must be one the file lets be set.
DaveMlSignal NamedInput(MapReader& r, Part& p, const std::string& key) {
  const std::string name = r.RequiredString(key);
  const auto v = p.model().Find(name);
  if (!v) {
    r.Fail(key, fmt::format("{} has no variable named '{}'", p.model().file(), name));
  }
  if (!p.model().variables()[*v].Settable()) {
    r.Fail(key, fmt::format("{}: '{}' is calculated by the model, not an input",
                            Where(p.model(), *v), name));
  }
  p.connected[*v] = true;
  return Signal(r, p, *v, key);
}

DaveMlSignal NamedOutput(MapReader& r, Part& p, const std::string& key) {
  const std::string name = r.RequiredString(key);
  const auto v = p.model().Find(name);
  if (!v) r.Fail(key, fmt::format("{} has no variable named '{}'", p.model().file(), name));
  return Signal(r, p, *v, key);
}

// Connects the flight-condition inputs the file declares.
void ConnectFlight(MapReader& r, Part& p) {
  for (int i = 0; i < dynamics::kDaveMlFlightInputs; ++i) {
    const auto v = FindStandard(p.model(), dynamics::DaveMlFlightInputName(i));
    if (v && p.model().variables()[*v].Settable()) {
      p.part->flight[i] = Signal(r, p, *v, p.key);
      p.connected[*v] = true;
    }
  }
}

// Every input of the file without an initial value must be one the rocket sets.
void CheckInputsConnected(MapReader& r, const Part& p) {
  const auto& vars = p.model().variables();
  for (std::size_t i = 0; i < vars.size(); ++i) {
    if (!vars[i].Settable() || vars[i].has_initial || p.connected[i]) continue;
    std::string provided;
    for (int k = 0; k < dynamics::kDaveMlFlightInputs; ++k) {
      provided += fmt::format("{}{}", k == 0 ? "" : ", ", dynamics::DaveMlFlightInputName(k));
    }
    r.Fail(p.key, fmt::format("{}: input '{}' has no initial value and rocket6 does not set it "
                              "(it sets {} and the stage signals the vehicle names)",
                              Where(p.model(), static_cast<int>(i)), vars[i].name, provided));
  }
}

Part Open(MapReader& r, const std::string& key, DaveMlPart& part, DataFiles& files) {
  part.model = files.DaveMl(r.ExistingFile(key));
  if (part.model->VariableCount() > dynamics::kDaveMlMaxVariables) {
    r.Fail(key, fmt::format("{} has {} variables; the rocket evaluates at most {} per file",
                            part.model->file(), part.model->VariableCount(),
                            dynamics::kDaveMlMaxVariables));
  }
  part.initial = part.model->InitialValues();
  return Part{key, &part, std::vector<bool>(part.model->VariableCount(), false)};
}

// The inertia file's value of `signal` with stage `stage` active and fuel_kg burned from it.
double InertiaValue(const dynamics::DaveMlRocketModel& m, int stage, double fuel_kg,
                    const DaveMlSignal& signal) {
  std::vector<double> v = m.params.inertia.initial;
  m.SetInertiaInputs(stage, fuel_kg, v);
  m.params.inertia.model->Evaluate(v);
  return v[signal.variable] * signal.si_factor;
}

}  // namespace

void ReadDaveMlVehicle(MapReader& r, dynamics::DaveMlRocketModel& model, DataFiles& files) {
  r.Known({"aero_file", "propulsion_file", "inertia_file", "stages_dropped_input", "stages",
           "reference_area_m2", "inertia_rate_moment_factor"});
  dynamics::DaveMlRocketParams& p = model.params;
  // A reference simulation's departures from the files, to fly it for comparison (absent: the
  // files as they are).
  if (r.Has("reference_area_m2")) {
    p.ref_area_override_m2 = r.Number("reference_area_m2", 0.0, config::Positive("m^2"));
  }
  p.inertia_rate_moment_factor =
      r.Number("inertia_rate_moment_factor", 0.0, config::Between(-1.0, 1.0, "-"));
  Part aero = Open(r, "aero_file", p.aero, files);
  Part prop = Open(r, "propulsion_file", p.propulsion, files);
  Part inertia = Open(r, "inertia_file", p.inertia, files);

  std::vector<MapReader> stages = r.MapList("stages");
  if (stages.empty()) r.Fail("stages", "expected a list of at least one stage");
  for (MapReader& st : stages) {
    st.Known({"firing_input", "fuel_used_input", "fuel_fraction_output"});
    dynamics::DaveMlRocketParams::Stage s;
    s.firing = NamedInput(st, prop, "firing_input");
    s.fuel_used = NamedInput(st, inertia, "fuel_used_input");
    s.fuel_fraction = NamedOutput(st, inertia, "fuel_fraction_output");
    st.Finish();
    p.stages.push_back(s);
  }
  if (stages.size() > 1 || r.Has("stages_dropped_input")) {
    p.stages_dropped = NamedInput(r, inertia, "stages_dropped_input");
  }
  for (Part* part : {&aero, &prop, &inertia}) ConnectFlight(r, *part);

  // Aerodynamics: force coefficients in body axes, or lift, side force and drag.
  p.ref_area = Output(r, aero, "referenceArea", true);
  p.ref_length_long = Output(r, aero, "longitudinalReferenceLength", true);
  p.ref_length_lat = Output(r, aero, "lateralReferenceLength", true);
  p.body_force_coefficients = FindStandard(aero.model(), "aeroBodyForceCoefficient_X").has_value();
  if (p.body_force_coefficients) {
    p.force_coef = {Output(r, aero, "aeroBodyForceCoefficient_X", true),
                    Output(r, aero, "aeroBodyForceCoefficient_Y", false),
                    Output(r, aero, "aeroBodyForceCoefficient_Z", false)};
    p.moment_coef = {Output(r, aero, "aeroBodyMomentCoefficient_Roll", false),
                     Output(r, aero, "aeroBodyMomentCoefficient_Pitch", false),
                     Output(r, aero, "aeroBodyMomentCoefficient_Yaw", false)};
  } else {
    p.force_coef = {Output(r, aero, "liftCoefficient", true),
                    Output(r, aero, "sideforceCoefficient", false),
                    Output(r, aero, "dragCoefficient", true)};
    p.moment_coef = {Output(r, aero, "rollingMomentCoefficient", false),
                     Output(r, aero, "pitchingMomentCoefficient", false),
                     Output(r, aero, "yawingMomentCoefficient", false)};
  }
  // Propulsion.
  p.thrust_force = {Output(r, prop, "bodyThrustForce_X", true),
                    Output(r, prop, "bodyThrustForce_Y", false),
                    Output(r, prop, "bodyThrustForce_Z", false)};
  p.thrust_moment = {Output(r, prop, "bodyThrustMoment_Roll", false),
                     Output(r, prop, "bodyThrustMoment_Pitch", false),
                     Output(r, prop, "bodyThrustMoment_Yaw", false)};
  p.mass_flow = Output(r, prop, "massDot", true);
  // Mass properties.
  p.mass = Output(r, inertia, "totalMass", true);
  p.moment_of_inertia = {Output(r, inertia, "bodyMomentOfInertia_Roll", true),
                         Output(r, inertia, "bodyMomentOfInertia_Pitch", true),
                         Output(r, inertia, "bodyMomentOfInertia_Yaw", true)};
  p.product_of_inertia = {Output(r, inertia, "bodyProductOfInertia_XY", false),
                          Output(r, inertia, "bodyProductOfInertia_YZ", false),
                          Output(r, inertia, "bodyProductOfInertia_ZX", false)};
  p.cm_wrt_mrc = {Output(r, inertia, "bodyPositionOfCmWrtMrc_X", false),
                  Output(r, inertia, "bodyPositionOfCmWrtMrc_Y", false),
                  Output(r, inertia, "bodyPositionOfCmWrtMrc_Z", false)};
  for (const Part* part : {&aero, &prop, &inertia}) CheckInputsConnected(r, *part);

  // The burn-out instant is found inside a step from a constant fuel flow: the mass flow may
  // depend on the firing flags only.
  for (int i = 0; i < dynamics::kDaveMlFlightInputs; ++i) {
    const DaveMlSignal& in = p.propulsion.flight[i];
    if (in.present() && prop.model().DependsOn(p.mass_flow.variable, in.variable)) {
      r.Fail("propulsion_file",
             fmt::format("{}: massDot depends on {}; rocket6 needs a mass flow that depends on "
                         "the firing flags only (burn-out is found from it inside the step)",
                         Where(prop.model(), p.mass_flow.variable),
                         dynamics::DaveMlFlightInputName(i)));
    }
  }
  for (std::size_t k = 0; k < p.stages.size(); ++k) {
    auto& st = p.stages[k];
    const int stage = static_cast<int>(k);
    {
      std::vector<double> v = p.propulsion.initial;
      for (std::size_t j = 0; j < p.stages.size(); ++j) {
        v[p.stages[j].firing.variable] = (j == k ? 1.0 : 0.0) / p.stages[j].firing.si_factor;
      }
      prop.model().Evaluate(v);
      st.fuel_flow_kgps = v[p.mass_flow.variable] * p.mass_flow.si_factor;
    }
    if (!(st.fuel_flow_kgps > 0.0) || !std::isfinite(st.fuel_flow_kgps)) {
      stages[k].Fail("firing_input",
                     fmt::format("{}: massDot is {} kg/s with this stage firing; it must be "
                                 "positive",
                                 Where(prop.model(), p.mass_flow.variable), st.fuel_flow_kgps));
    }
    // The fuel load: the least fuel burned at which the remaining fraction reaches 0 (the
    // fraction falls as fuel burns), by doubling and then bisection.
    const auto fraction = [&](double fuel_kg) {
      return InertiaValue(model, stage, fuel_kg, st.fuel_fraction);
    };
    if (!(fraction(0.0) > 0.0)) {
      stages[k].Fail("fuel_fraction_output",
                     fmt::format("{}: the fraction of fuel left is {} before any is burned",
                                 Where(inertia.model(), st.fuel_fraction.variable), fraction(0.0)));
    }
    double lo = 0.0, hi = 1.0;
    while (fraction(hi) > 0.0) {
      lo = hi;
      hi *= 2.0;
      if (hi > 1e12) {
        stages[k].Fail("fuel_fraction_output",
                       fmt::format("{}: the fraction of fuel left does not reach 0 within 1e12 kg",
                                   Where(inertia.model(), st.fuel_fraction.variable)));
      }
    }
    for (int i = 0; i < 200 && hi - lo > 0.0; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      (fraction(mid) > 0.0 ? lo : hi) = mid;
    }
    st.fuel_capacity_kg = hi;
    // The mass properties must be physical over the burn.
    for (const double fuel : {0.0, hi}) {
      const double mass = InertiaValue(model, stage, fuel, p.mass);
      bool ok = mass > 0.0 && std::isfinite(mass);
      for (const auto& j : p.moment_of_inertia) {
        const double moi = InertiaValue(model, stage, fuel, j);
        ok = ok && moi > 0.0 && std::isfinite(moi);
      }
      if (!ok) {
        r.Fail("inertia_file",
               fmt::format("{}: stage {} with {} kg of fuel burned has mass {} kg, or a moment "
                           "of inertia, that is not positive",
                           inertia.model().file(), k + 1, fuel, mass));
      }
    }
  }
}

}  // namespace rocket6::scenario
