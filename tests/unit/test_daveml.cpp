// The DAVE-ML (AIAA S-119) reader and evaluator: the F-16 models' own check cases (NASA's
// checkData, inputs and expected outputs with tolerances), NASA's two-stage rocket files
// against their README's numbers, and small documents against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "daveml/reader.hpp"
#include "daveml/units.hpp"
#include "dynamics/daveml_model.hpp"
#include "dynamics/plant.hpp"
#include "scenario/scenario_loader.hpp"
#include "sim/scenario.hpp"

namespace rocket6 {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

daveml::Model Load(const fs::path& p) { return daveml::ParseModel(ReadText(p), p.string()); }

// Evaluates every staticShot of a model and checks each output against its tolerance; the
// signals are in the units the file declares (checked). Returns the number of outputs checked.
int RunCheckCases(const daveml::Model& m) {
  int checked = 0;
  for (const daveml::StaticShot& shot : m.check_cases()) {
    SCOPED_TRACE("staticShot '" + shot.name + "' (line " + std::to_string(shot.line) + ")");
    std::vector<double> v = m.InitialValues();
    for (const daveml::CheckSignal& in : shot.inputs) {
      const int i = *m.Find(in.name);
      EXPECT_EQ(in.units, m.variables()[i].units) << in.name;
      v[i] = in.value;
    }
    m.Evaluate(v);
    for (const daveml::CheckSignal& out : shot.outputs) {
      const int i = *m.Find(out.name);
      EXPECT_EQ(out.units, m.variables()[i].units) << out.name;
      EXPECT_TRUE(out.tolerance.has_value()) << out.name;
      if (!out.tolerance) continue;
      EXPECT_NEAR(v[i], out.value, *out.tolerance) << out.name << " (line " << out.line << ")";
      ++checked;
    }
  }
  return checked;
}

const fs::path kNesc = fs::path(ROCKET6_SHARED_DIR) / "reference" / "nesc" / "models";

// NASA's F-16 aerodynamics (Stevens & Lewis via Garza & Morelli, NASA TM-2003-212145): 16
// static check cases of 9 outputs each, tolerance 1e-6, inside the file.
TEST(DaveMl, F16AeroCheckCasesPass) {
  const fs::path f = kNesc / "f16" / "F16_aero.dml";
  if (!fs::exists(f)) GTEST_SKIP() << f << " not found";
  const daveml::Model m = Load(f);
  EXPECT_EQ(m.check_cases().size(), 16u);
  EXPECT_EQ(RunCheckCases(m), 16 * 9);
}

// Its internal values too (the file's internalValues, printed to about 4 significant digits):
// every intermediate variable of every case within 1e-6 of them.
TEST(DaveMl, F16AeroInternalValuesMatch) {
  const fs::path f = kNesc / "f16" / "F16_aero.dml";
  if (!fs::exists(f)) GTEST_SKIP() << f << " not found";
  const daveml::Model m = Load(f);
  int checked = 0;
  for (const daveml::StaticShot& shot : m.check_cases()) {
    SCOPED_TRACE(shot.name);
    std::vector<double> v = m.InitialValues();
    for (const daveml::CheckSignal& in : shot.inputs) v[*m.Find(in.name)] = in.value;
    m.Evaluate(v);
    for (const daveml::CheckSignal& iv : shot.internal) {
      EXPECT_NEAR(v[*m.Find(iv.name)], iv.value, 1e-6) << iv.name;
      ++checked;
    }
  }
  EXPECT_GT(checked, 16 * 40);
}

// NASA's F-16 propulsion (Stevens & Lewis): 9 static check cases over the envelope's corners,
// 6 outputs each, tolerances 1e-5 to 1e-3 lbf.
TEST(DaveMl, F16PropCheckCasesPass) {
  const fs::path f = kNesc / "f16" / "F16_prop.dml";
  if (!fs::exists(f)) GTEST_SKIP() << f << " not found";
  const daveml::Model m = Load(f);
  EXPECT_EQ(m.check_cases().size(), 9u);
  EXPECT_EQ(RunCheckCases(m), 9 * 6);
}

const fs::path kTwoStage = fs::path(ROCKET6_SOURCE_DIR) / "data" / "nesc" / "two_stage";

// The two-stage rocket's inertia file against its README: lift-off mass 314,000 kg, stage 1
// burn-out 134,000 kg (180,000 kg of propellant), stage 2 ignition 99,000 kg and burn-out
// 19,000 kg; the moment reference centre moves from 16.91879 m to 4.79798 m aft of the nose
// at staging; the centre of mass lies on it at lift-off and at stage 2 ignition.
TEST(DaveMl, TwoStageInertiaFollowsItsReadme) {
  const daveml::Model m = Load(kTwoStage / "twostage_inertia.dml");
  const auto at = [&](double staged, double used1, double used2) {
    std::vector<double> v = m.InitialValues();
    v[*m.Find("rocketHasStaged")] = staged;
    v[*m.Find("stage1fuelConsumed")] = used1;
    v[*m.Find("stage2fuelConsumed")] = used2;
    m.Evaluate(v);
    return v;
  };
  const int mass = *m.Find("totalMass"), dx = *m.Find("bodyPositionOfCmWrtMrc_X");
  const int frac1 = *m.Find("stage1FuelRemainingFrac"), mrc = *m.Find("vrsPositionOfMrc");
  EXPECT_DOUBLE_EQ(at(0, 0, 0)[mass], 314000.0);
  EXPECT_NEAR(at(0, 0, 0)[dx], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(at(0, 0, 0)[mrc], 16.918790);
  EXPECT_DOUBLE_EQ(at(0, 180000, 0)[mass], 134000.0);
  EXPECT_DOUBLE_EQ(at(0, 180000, 0)[frac1], 0.0);
  EXPECT_DOUBLE_EQ(at(0, 90000, 0)[frac1], 0.5);
  // Centre of mass 16.91879 - 9.421642 m ahead of the MRC at burn-out: 7.497148 m forward.
  EXPECT_NEAR(at(0, 180000, 0)[dx], 16.91879 - 9.421642, 1e-9);
  EXPECT_DOUBLE_EQ(at(1, 180000, 0)[mass], 99000.0);
  EXPECT_DOUBLE_EQ(at(1, 180000, 0)[mrc], 4.797980);
  EXPECT_DOUBLE_EQ(at(1, 180000, 80000)[mass], 19000.0);
  // More fuel burned than there is: the fraction is held at its minValue 0.
  EXPECT_DOUBLE_EQ(at(0, 200000, 0)[frac1], 0.0);
  EXPECT_DOUBLE_EQ(at(0, 0, 0)[*m.Find("bodyMomentOfInertia_Yaw")], 33501637.473461);
}

// The propulsion file: 17 MN at Isp 360 s, 5 MN at 390 s, mass flow F / (Isp 9.8066).
TEST(DaveMl, TwoStagePropulsionFollowsItsReadme) {
  const daveml::Model m = Load(kTwoStage / "twostage_prop.dml");
  const auto at = [&](double f1, double f2) {
    std::vector<double> v = m.InitialValues();
    v[*m.Find("stage1firing_flag")] = f1;
    v[*m.Find("stage2firing_flag")] = f2;
    m.Evaluate(v);
    return std::pair{v[*m.Find("bodyThrustForce_X")], v[*m.Find("massDot")]};
  };
  EXPECT_EQ(at(1, 0).first, 17e6);
  EXPECT_DOUBLE_EQ(at(1, 0).second, 17e6 / (360 * 9.8066));
  EXPECT_EQ(at(0, 1).first, 5e6);
  EXPECT_DOUBLE_EQ(at(0, 1).second, 5e6 / (390 * 9.8066));
  EXPECT_EQ(at(0, 0).first, 0.0);
  EXPECT_EQ(at(0, 0).second, 0.0);
}

// The aero file: the lift table at its breakpoints and between them, drag on the total angle
// of attack, and held at the table's ends (extrapolate="neither").
TEST(DaveMl, TwoStageAeroTables) {
  const daveml::Model m = Load(kTwoStage / "twostage_aero.dml");
  const auto at = [&](double alpha, double beta, const char* out) {
    std::vector<double> v = m.InitialValues();
    v[*m.Find("angleOfAttack")] = alpha;
    v[*m.Find("angleOfSideslip")] = beta;
    m.Evaluate(v);
    return v[*m.Find(out)];
  };
  EXPECT_DOUBLE_EQ(at(4, 0, "liftCoefficient"), 0.49);
  EXPECT_DOUBLE_EQ(at(5, 0, "liftCoefficient"), 0.5 * (0.49 + 0.73));
  EXPECT_DOUBLE_EQ(at(-30, 0, "liftCoefficient"), -1.6);
  EXPECT_DOUBLE_EQ(at(3, 4, "dragCoefficient"), 0.25 + 0.5 * (0.31 - 0.25));  // alphaT = 5
  EXPECT_DOUBLE_EQ(at(10, 0, "pitchingMomentCoefficient"), -0.3);
  EXPECT_DOUBLE_EQ(at(0, -10, "yawingMomentCoefficient"), -0.3);
  EXPECT_DOUBLE_EQ(at(0, 6, "sideforceCoefficient"), -0.73);
  EXPECT_EQ(at(1, 1, "rollingMomentCoefficient"), 0.0);
}

// A document of its own for what the NASA files do not use: 2-D interpolation, extrapolation,
// floor, independent/dependent points, the MathML operators.
const char* const kDoc = R"(<?xml version="1.0"?>
<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">
  <fileHeader name="test"/>
  <variableDef name="x" varID="x" units="deg"><isInput/></variableDef>
  <variableDef name="y" varID="y" units="nd" initialValue="0.5"/>
  <variableDef name="grid" varID="grid" units="nd"/>
  <variableDef name="extra" varID="extra" units="nd"/>
  <variableDef name="stair" varID="stair" units="nd"/>
  <variableDef name="pts" varID="pts" units="nd"/>
  <variableDef name="ops" varID="ops" units="nd" maxValue="100">
    <calculation><math xmlns="http://www.w3.org/1998/Math/MathML">
      <apply><plus/>
        <apply><root/><cn>16</cn></apply>
        <apply><root/><degree><cn>3</cn></degree><cn>27</cn></apply>
        <apply><log/><logbase><cn>2</cn></logbase><cn>8</cn></apply>
        <apply><csymbol>atan2</csymbol><cn>1</cn><cn>1</cn></apply>
        <apply><quotient/><cn>7</cn><cn>2</cn></apply>
        <apply><max/><cn>1</cn><cn>5</cn><cn>2</cn></apply>
        <apply><and/><true/><apply><not/><false/></apply></apply>
        <apply><minus/><apply><cos/><pi/></apply></apply>
        <cn type="e-notation">2.5<sep/>1</cn>
      </apply>
    </math></calculation>
  </variableDef>
  <variableDef name="capped" varID="capped" units="nd" maxValue="3">
    <calculation><math xmlns="http://www.w3.org/1998/Math/MathML">
      <apply><times/><ci>x</ci><cn>1</cn></apply></math></calculation>
  </variableDef>
  <breakpointDef bpID="BX" units="deg"><bpVals>0, 10, 20</bpVals></breakpointDef>
  <breakpointDef bpID="BY" units="nd"><bpVals>0 1</bpVals></breakpointDef>
  <griddedTableDef gtID="G">
    <breakpointRefs><bpRef bpID="BX"/><bpRef bpID="BY"/></breakpointRefs>
    <dataTable>0, 1, <!-- x = 10 --> 10, 11,
      20, 21</dataTable>
  </griddedTableDef>
  <function name="grid_fn">
    <independentVarRef varID="x" extrapolate="neither"/>
    <independentVarRef varID="y"/>
    <dependentVarRef varID="grid"/>
    <functionDefn><griddedTableRef gtID="G"/></functionDefn>
  </function>
  <function name="extra_fn">
    <independentVarRef varID="x" extrapolate="both" max="25"/>
    <independentVarRef varID="y"/>
    <dependentVarRef varID="extra"/>
    <functionDefn><griddedTableRef gtID="G"/></functionDefn>
  </function>
  <function name="stair_fn">
    <independentVarRef varID="x" interpolate="floor"/>
    <independentVarRef varID="y"/>
    <dependentVarRef varID="stair"/>
    <functionDefn><griddedTableRef gtID="G"/></functionDefn>
  </function>
  <function name="pts_fn">
    <independentVarPts varID="x">0 4</independentVarPts>
    <dependentVarPts varID="pts">1 3</dependentVarPts>
  </function>
</DAVEfunc>
)";

TEST(DaveMl, TablesAndOperatorsAgainstHandValues) {
  const daveml::Model m = daveml::ParseModel(kDoc, "test.dml");
  const auto at = [&](double x, const char* out) {
    std::vector<double> v = m.InitialValues();
    v[*m.Find("x")] = x;
    m.Evaluate(v);
    return v[*m.Find(out)];
  };
  EXPECT_DOUBLE_EQ(at(15, "grid"), 15.5);   // between x = 10 and 20, y = 0.5
  EXPECT_DOUBLE_EQ(at(-5, "grid"), 0.5);    // held at x = 0
  EXPECT_DOUBLE_EQ(at(30, "grid"), 20.5);   // held at x = 20
  EXPECT_DOUBLE_EQ(at(-5, "extra"), -4.5);  // extrapolated below
  EXPECT_DOUBLE_EQ(at(30, "extra"), 25.5);  // limited to max = 25, then extrapolated
  EXPECT_DOUBLE_EQ(at(15, "stair"), 10.5);  // floor: x = 10
  EXPECT_DOUBLE_EQ(at(1, "pts"), 1.5);
  // 4 + 3 + 3 + pi/4 + 3 + 5 + 1 + 1 + 25
  EXPECT_NEAR(at(0, "ops"), 45.0 + std::atan(1.0), 1e-12);
  EXPECT_DOUBLE_EQ(at(7, "capped"), 3.0);
  EXPECT_DOUBLE_EQ(at(2, "capped"), 2.0);
}

// Bad documents: one message with the file and the line of the offending element.
std::string ErrorOf(const std::string& text) {
  try {
    daveml::ParseModel(text, "bad.dml");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DaveMl, BadDocumentsAreRefusedWithFileAndLine) {
  const std::string head = "<DAVEfunc>\n";
  EXPECT_EQ(ErrorOf("<DAVEfunc>\n<variableDef name='a' varID='a'>\n</DAVEfunc>"),
            "bad.dml:3: not well-formed XML: Start-end tags mismatch");
  EXPECT_EQ(ErrorOf("<other/>"),
            "bad.dml:1: not a DAVE-ML model: the root element is <other>, expected <DAVEfunc>");
  EXPECT_EQ(ErrorOf(head + "<variableDef name='a' varID='a'>\n<calculation><math><apply><plus/>"
                           "<ci>b</ci></apply></math></calculation></variableDef></DAVEfunc>"),
            "bad.dml:3: unknown variable 'b' (no varID)");
  EXPECT_EQ(
      ErrorOf(head +
              "<variableDef name='a' varID='a'><calculation><math><ci>b</ci></math></calculation>"
              "</variableDef>\n<variableDef name='b' varID='b'><calculation><math><ci>a</ci>"
              "</math></calculation></variableDef></DAVEfunc>"),
      "bad.dml:2: variable 'a' depends on itself: a -> b -> a");
  EXPECT_EQ(ErrorOf(head + "<breakpointDef bpID='B'><bpVals>0, 2, 1</bpVals></breakpointDef>\n"
                           "</DAVEfunc>"),
            "bad.dml:2: breakpoints of 'B' must increase strictly (1 after 2)");
  EXPECT_EQ(ErrorOf(head + "<breakpointDef bpID='B'>\n<bpVals>0,\n 1e999</bpVals>"
                           "</breakpointDef></DAVEfunc>"),
            "bad.dml:4: bpVals: '1e999' is not a finite decimal number");
  EXPECT_EQ(ErrorOf(head + "<breakpointDef bpID='B'><bpVals>0, 1</bpVals></breakpointDef>\n"
                           "<griddedTableDef gtID='G'><breakpointRefs><bpRef bpID='B'/>"
                           "</breakpointRefs>\n<dataTable>1 2 3</dataTable></griddedTableDef>"
                           "</DAVEfunc>"),
            "bad.dml:4: the table has 3 values; its breakpoints (2) need 2");
  EXPECT_EQ(ErrorOf(head + "<variableDef name='a' varID='a'><calculation><math>\n<apply><sinh/>"
                           "<cn>1</cn></apply></math></calculation></variableDef></DAVEfunc>"),
            "bad.dml:3: unsupported MathML operator <sinh>");
  EXPECT_EQ(ErrorOf(head + "<variableDef name='a' varID='a'><calculation><math>\n<apply><divide/>"
                           "<cn>1</cn></apply></math></calculation></variableDef></DAVEfunc>"),
            "bad.dml:3: <divide> takes 2 arguments, not 1");
  EXPECT_EQ(ErrorOf(head + "\n<ungriddedTableDef utID='U'/></DAVEfunc>"),
            "bad.dml:3: ungridded tables are not supported (gridded tables only)");
  std::string deep = head + "<variableDef name='a' varID='a'><calculation><math>";
  for (int i = 0; i < 100; ++i) deep += "<apply><minus/>";
  deep += "<cn>1</cn>";
  for (int i = 0; i < 100; ++i) deep += "</apply>";
  deep += "</math></calculation></variableDef></DAVEfunc>";
  EXPECT_EQ(ErrorOf(deep), "bad.dml:2: MathML nested deeper than 64 levels");
}

TEST(DaveMl, UnitsToSi) {
  EXPECT_DOUBLE_EQ(*daveml::SiFactor("ft"), 0.3048);
  EXPECT_DOUBLE_EQ(*daveml::SiFactor("deg"), M_PI / 180.0);
  EXPECT_DOUBLE_EQ(*daveml::SiFactor("slugft2"), 1.3558179483314004);  // kg m^2
  EXPECT_DOUBLE_EQ(*daveml::SiFactor("lbf"), 4.4482216152605);
  EXPECT_DOUBLE_EQ(*daveml::SiFactor("_deg"), 180.0 / M_PI);  // per degree, in per radian
  EXPECT_FALSE(daveml::SiFactor("furlong").has_value());
}

// Sim 06's departures as the as_sim06 scenario flies them, against hand values from NASA's
// files: dJ/dt in stage 1 is (33501637.473461 - 10886636.572139) kg m^2 over 180000 kg of fuel
// times 17e6 / (360 9.8066) kg/s; the added moment is -1/2 dJ/dt w_BE; the forces scale by the
// area, pi 1.5^2 / 7.
TEST(DaveMl, TwoStageAsSim06DeparturesByHand) {
  const scenario::LoadedScenario l = scenario::LoadScenario(
      std::string(ROCKET6_SOURCE_DIR) + "/scenarios/nesc/atmos_17_as_sim06.yaml", {});
  const dynamics::PlantParams& plant = l.scenario.plant;
  const auto& model = std::get<dynamics::DaveMlRocketModel>(plant.vehicle);
  const double jdot = (33501637.473461 - 10886636.572139) / 180000.0 * 17e6 / (360 * 9.8066);
  for (const double fuel_kg : {0.0, 50000.0, 180000.0}) {
    const Eigen::Matrix3d r = model.InertiaRate(0, fuel_kg);
    EXPECT_NEAR(r(1, 1) / -jdot - 1.0, 0.0, 1e-9) << fuel_kg;
    EXPECT_NEAR(r(2, 2) / -jdot - 1.0, 0.0, 1e-9) << fuel_kg;
    EXPECT_NEAR(r(0, 0) / (-(353250.0 - 150750.0) / 180000.0 * 17e6 / (360 * 9.8066)) - 1.0, 0.0,
                1e-9);
  }
  // Pitching down at 0.01 rad/s wrt the Earth at lift-off, stage 1 burning.
  dynamics::ContinuousState s = sim::InitialState(l.scenario);
  s.x[dynamics::ContinuousState::kW + 1] -= 0.01;
  dynamics::PlantInputs u;
  u.vehicle.stage = 0;
  u.vehicle.burning = true;
  dynamics::PlantParams as_files = plant;
  auto& files_model = std::get<dynamics::DaveMlRocketModel>(as_files.vehicle);
  files_model.params.inertia_rate_moment_factor = 0.0;
  files_model.params.ref_area_override_m2 = 0.0;
  const dynamics::PlantEval e = dynamics::Evaluate(0.0, s, plant, u);
  const dynamics::PlantEval f = dynamics::Evaluate(0.0, s, as_files, u);
  EXPECT_NEAR((e.w_BE_B - Eigen::Vector3d(0.0, -0.01, 0.0)).norm(), 0.0, 1e-12);
  const Eigen::Vector3d dm = e.m_without_rcs_B_Nm - f.m_without_rcs_B_Nm;
  const Eigen::Vector3d dm_aero = e.aero_loads.m_B_Nm - f.aero_loads.m_B_Nm;
  // -1/2 (-jdot) (-0.01): a moment pitching down, the way it turns (anti-damping).
  EXPECT_NEAR((dm - dm_aero).y(), -0.5 * jdot * 0.01, 1e-6 * jdot * 0.01);
  EXPECT_NEAR((dm - dm_aero).x(), 0.0, 1e-9);
  EXPECT_NEAR((dm - dm_aero).z(), 0.0, 1e-9);
  const double area_ratio = M_PI * 1.5 * 1.5 / 7.0;
  ASSERT_GT(f.aero_loads.f_B_N.norm(), 0.0);
  EXPECT_NEAR((e.aero_loads.f_B_N - area_ratio * f.aero_loads.f_B_N).norm(), 0.0,
              1e-12 * f.aero_loads.f_B_N.norm());
  // No added moment once the stage is out.
  u.vehicle.burning = false;
  EXPECT_EQ(dynamics::Evaluate(0.0, s, plant, u).m_without_rcs_B_Nm,
            dynamics::Evaluate(0.0, s, plant, u).aero_loads.m_B_Nm);
}

}  // namespace
}  // namespace rocket6
