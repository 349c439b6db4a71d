#include "scenario/scenario_loader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <tuple>

#include "config/csv.hpp"
#include "config/text_file.hpp"
#include "config/yaml_reader.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "frames/geodetic.hpp"
#include "gnc/orbit_plane.hpp"
#include "scenario/daveml_vehicle.hpp"
#include "scenario/table_files.hpp"
#include "sim/mission.hpp"

namespace rocket6::scenario {
namespace {

using config::Between;
using config::MapReader;
using config::NonNegative;
using config::Positive;
using config::Range;
using config::ReaderContext;
using core::kDegToRad;
using core::SimTime;

// A duration for messages: us / 1e6 is the double nearest the decimal value, so that it
// prints as written (0.0105, where us * 1e-6 gives 0.010499999999999999).
double SecondsText(SimTime t) { return static_cast<double>(t.us) / 1e6; }

// A duration in seconds that must be a whole number of microseconds.
SimTime ReadDuration(MapReader& r, const std::string& key, double default_s, const Range& range,
                     bool required) {
  const double t_s = required ? r.RequiredNumber(key, range) : r.Number(key, default_s, range);
  const double us = t_s * 1e6;
  if (std::abs(us - std::round(us)) > 1e-6 * std::max(1.0, std::abs(us))) {
    r.Fail(key, fmt::format("{} s is not a whole number of microseconds", t_s));
  }
  return SimTime::FromSeconds(t_s);
}

// The table with every value multiplied by factor.
core::Table1D Scaled(const core::Table1D& t, double factor) {
  std::vector<double> y = t.y();
  for (double& v : y) v *= factor;
  return core::Table1D(t.x(), y);
}

// A profile's perturbation in altitude (wind.perturbation, atmosphere.density_perturbation):
// a first-order Gauss-Markov process in altitude of stationary sigma and correlation length L,
// exponential correlation exp(-|dh| / L), sampled exactly (core::GaussMarkovStep over dh) on
// `alt` from its own stream of the run seed. Read from `m` (absent or sigma 0: none).
struct ProfilePerturbation {
  double sigma = 0.0;
  double correlation_altitude_m = 1000.0;
  double top_altitude_m = 50000.0;
};
ProfilePerturbation ReadPerturbation(MapReader m, const char* sigma_key, const char* sigma_unit,
                                     double sigma_max) {
  ProfilePerturbation p;
  p.sigma = m.Number(sigma_key, 0.0, Between(0.0, sigma_max, sigma_unit));
  p.correlation_altitude_m = m.Number("correlation_altitude_m", p.correlation_altitude_m,
                                      Range{0.0, 1e6, true, false, "m"});
  p.top_altitude_m =
      m.Number("top_altitude_m", p.top_altitude_m, Range{0.0, 1e6, true, false, "m"});
  m.Finish();
  return p;
}

// The altitudes a perturbed table is given at: the table's own breakpoints and every 100 m
// up to the top (a refinement: a piecewise linear table takes the same values on it).
std::vector<double> PerturbationGrid(const std::vector<double>& breakpoints, double top_m) {
  constexpr double kSpacingM = 100.0;
  std::vector<double> alt = breakpoints;
  for (double h = 0.0; h <= top_m; h += kSpacingM) alt.push_back(h);
  std::sort(alt.begin(), alt.end());
  alt.erase(std::unique(alt.begin(), alt.end()), alt.end());
  return alt;
}

std::vector<double> PerturbationProfile(const ProfilePerturbation& p,
                                        const std::vector<double>& alt, uint64_t run_seed,
                                        const char* stream_name) {
  core::RandomStream stream(core::StreamSeed(run_seed, stream_name));
  std::vector<double> x(alt.size(), 0.0);
  double value = stream.Gaussian(0.0, p.sigma);
  for (std::size_t i = 0; i < alt.size(); ++i) {
    if (i > 0) {
      value = core::GaussMarkovStep(value, p.sigma, p.correlation_altitude_m, alt[i] - alt[i - 1],
                                    stream);
    }
    // Above the top it decays as exp(-(h - top) / L) at the grid's nodes, which there are the
    // table's own breakpoints only (linear between them: the fade spans to the next one).
    const double fade = alt[i] <= p.top_altitude_m
                            ? 1.0
                            : std::exp(-(alt[i] - p.top_altitude_m) / p.correlation_altitude_m);
    x[i] = value * fade;
  }
  return x;
}

// A 1-D table whose values must be physical (a weather deck's temperature above absolute zero,
// its density and pressure positive, its wind no gale beyond any on Earth): a value outside is
// refused at the table's line, with the breakpoint it belongs to, before it flies into a NaN
// speed of sound.
const core::Table1D& PhysicalTable(const TableSet& t, std::string_view name, AxisSpec x,
                                   std::string_view unit, const Range& allowed) {
  const core::Table1D& table = t.Require1D(name, x, unit);
  for (std::size_t i = 0; i < table.y().size(); ++i) {
    if (allowed.Contains(table.y()[i])) continue;
    const TableRecord* rec = t.Find(name);
    throw core::InputError(
        {t.file(), rec->line, rec->column, fmt::format("tables.{}.values[{}]", name, i)},
        fmt::format("{} at {} {} is not physical: expected {}", table.y()[i], x.name, table.x()[i],
                    allowed.Describe()));
  }
  return table;
}

// The fastest wind rocket6 accepts, m/s: above the strongest jet streams (about 110 m/s) and
// the fastest gust measured (113 m/s) with room to spare.
constexpr double kMaxWindMps = 300.0;

void ReadEarth(MapReader r, frames::EarthParams& e) {
  const std::string shape = r.Choice("shape", "ellipsoid", {"ellipsoid", "sphere"});
  e.shape = shape == "sphere" ? frames::EarthShape::kSphere : frames::EarthShape::kEllipsoid;
  e.semi_major_axis_m = r.Number("semi_major_axis_m", e.semi_major_axis_m, Positive("m"));
  if (e.shape == frames::EarthShape::kEllipsoid) {
    e.flattening = 1.0 / r.Number("inverse_flattening", 1.0 / e.flattening,
                                  Range{1.0, 1e12, true, false, "-"});
  } else {
    e.flattening = 0.0;
  }
  e.gm_m3ps2 = r.Number("gm_m3ps2", e.gm_m3ps2, Positive("m^3/s^2"));
  const std::string gravity = r.Choice("gravity", "j2", {"j2", "point_mass"});
  e.gravity = gravity == "j2" ? frames::GravityModel::kJ2 : frames::GravityModel::kPointMass;
  if (e.gravity == frames::GravityModel::kJ2) {
    e.j2 = r.Number("j2", e.j2, Between(-0.1, 0.1, "-"));
  } else {
    e.j2 = 0.0;
  }
  const bool rotating = r.Bool("rotating", true);
  if (rotating) {
    e.omega_radps = r.Number("omega_radps", e.omega_radps, Between(-1e-2, 1e-2, "rad/s"));
  } else {
    e.omega_radps = 0.0;
  }
  r.Finish();
}

// The run's wind profile: the table's wind plus a north and an east perturbation of the run's
// seed, as an NED table on the refined altitudes.
void PerturbWind(env::WindParams& w, const ProfilePerturbation& p, uint64_t seed) {
  if (p.sigma <= 0.0) return;
  const std::vector<double> alt = PerturbationGrid(
      w.model == env::WindModel::kTable ? w.north_mps.x() : w.weather.speed_mps.x(),
      p.top_altitude_m);
  const std::vector<double> dn = PerturbationProfile(p, alt, seed, "wind.perturbation_north");
  const std::vector<double> de = PerturbationProfile(p, alt, seed, "wind.perturbation_east");
  std::vector<double> north(alt.size()), east(alt.size()), down(alt.size());
  for (std::size_t i = 0; i < alt.size(); ++i) {
    const Eigen::Vector3d v = env::WindNed(w, alt[i]);
    north[i] = v.x() + dn[i];
    east[i] = v.y() + de[i];
    down[i] = v.z();
  }
  w.north_mps = core::Table1D(alt, north);
  w.east_mps = core::Table1D(alt, east);
  w.down_mps = core::Table1D(alt, down);
  env::FindSharedWindAxis(w);
  w.model = env::WindModel::kTable;
}

// The run's density: the table's times 1 + a perturbation of the run's seed.
void PerturbDensity(core::Table1D& rho, const ProfilePerturbation& d, uint64_t seed) {
  if (d.sigma <= 0.0) return;
  const std::vector<double> alt = PerturbationGrid(rho.x(), d.top_altitude_m);
  const std::vector<double> dp =
      PerturbationProfile(d, alt, seed, "atmosphere.density_perturbation");
  std::vector<double> v(alt.size());
  for (std::size_t i = 0; i < alt.size(); ++i) v[i] = rho.Eval(alt[i]) * std::max(0.0, 1.0 + dp[i]);
  rho = core::Table1D(alt, v);
}

void ReadWind(MapReader r, env::WindParams& w, DataFiles& files,
              ProfilePerturbation& perturbation) {
  const std::string model =
      r.Choice("model", "none", {"none", "constant", "table", "weather_deck"});
  if (model == "constant") {
    w.model = env::WindModel::kConstant;
    if (!r.Has("ned_mps")) r.Fail("ned_mps", "missing required key 'ned_mps' for model constant");
    w.v_WE_D_mps = r.Vector3("ned_mps", Eigen::Vector3d::Zero(), Between(-300, 300, "m/s"));
  } else if (model == "table") {
    w.model = env::WindModel::kTable;
    const std::string file = r.ExistingFile("file");
    const config::NumericCsv& csv = files.Csv(file);
    const std::vector<double> alt = csv.Values("alt_m");
    for (const char* column : {"north_mps", "east_mps", "down_mps"}) {
      const std::vector<double> v = csv.Values(column);
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (std::abs(v[i]) > kMaxWindMps) {
          throw core::InputError({file, csv.row_lines[i], 0, column},
                                 fmt::format("{} m/s is not physical: expected in [-{}, {}] (m/s)",
                                             v[i], kMaxWindMps, kMaxWindMps));
        }
      }
    }
    for (std::size_t i = 1; i < alt.size(); ++i) {
      if (!(alt[i] > alt[i - 1])) {
        throw core::InputError(
            {file, csv.row_lines[i], 0, "alt_m"},
            fmt::format("altitudes must increase strictly ({} after {})", alt[i], alt[i - 1]));
      }
    }
    w.north_mps = core::Table1D(alt, csv.Values("north_mps"));
    w.east_mps = core::Table1D(alt, csv.Values("east_mps"));
    w.down_mps = core::Table1D(alt, csv.Values("down_mps"));
    env::FindSharedWindAxis(w);
  } else if (model == "weather_deck") {
    // Speed and direction-from vs altitude, the original's tabular wind (mwind 2).
    w.model = env::WindModel::kWeatherDeck;
    const TableSet& t = files.Tables(r.ExistingFile("file"));
    // A factor on the deck's speeds, so that the wind can be dispersed (1: the deck's wind).
    const double speed_scale = r.Number("speed_scale", 1.0, Between(0.0, 10.0, "-"));
    w.weather.speed_mps =
        Scaled(PhysicalTable(t, "speed", {"alt_m", "m"}, "m/s", Between(0.0, kMaxWindMps, "m/s")),
               speed_scale);
    const core::Table1D& dir = t.Require1D("direction", {"alt_m", "m"}, "deg");
    // The whole profile turned by an offset, so that its direction can be dispersed.
    const double offset_deg = r.Number("direction_offset_deg", 0.0, Between(-360.0, 360.0, "deg"));
    std::vector<double> dir_rad = dir.y();
    for (double& d : dir_rad) d = (d + offset_deg) * kDegToRad;
    w.weather.direction_from_rad = core::Table1D(dir.x(), dir_rad);
  } else {
    w.model = env::WindModel::kNone;
  }
  r.Known({"perturbation"});
  if (r.Has("perturbation")) {
    perturbation = ReadPerturbation(r.Map("perturbation"), "sigma_mps", "m/s", 50.0);
    if (w.model != env::WindModel::kTable && w.model != env::WindModel::kWeatherDeck) {
      r.Fail("perturbation",
             "a perturbation of the wind profile needs model: table or weather_deck");
    }
  }
  w.smoothing_time_s = r.Number("smoothing_time_s", w.smoothing_time_s, Between(0, 1e4, "s"));
  w.weather.smoothing_time_s = w.smoothing_time_s;
  r.Finish();
}

void ReadAtmosphere(MapReader a, dynamics::PlantParams& p, DataFiles& files,
                    ProfilePerturbation& perturbation) {
  const std::string model = a.Choice("model", "us76", {"us76", "table", "none"});
  if (model == "us76") {
    p.atmosphere = dynamics::AtmosphereModel::kUs76;
    // standard: the full 1976 standard to 1000 km; isothermal: its seven layers alone, the top
    // one held at 186.946 K above 86 km (as NESC sim 06 flies case 17).
    p.us76_isothermal_top =
        a.Choice("above_86km", "standard", {"standard", "isothermal"}) == "isothermal";
  } else if (model == "table") {
    p.atmosphere = dynamics::AtmosphereModel::kTable;
    const TableSet& t = files.Tables(a.ExistingFile("file"));
    // A factor on the deck's density, so that it can be dispersed (1: the deck's density).
    const double density_scale = a.Number("density_scale", 1.0, Between(0.5, 2.0, "-"));
    p.table_atmosphere.density_kgpm3 =
        Scaled(PhysicalTable(t, "density", {"alt_m", "m"}, "kg/m^3", Between(0.0, 100.0, "kg/m^3")),
               density_scale);
    // Zero is vacuum: the Wallops deck ends with density and pressure 0 at 50 km.
    p.table_atmosphere.pressure_pa =
        PhysicalTable(t, "pressure", {"alt_m", "m"}, "Pa", Between(0.0, 1e7, "Pa"));
    // Above absolute zero, so that the speed of sound is real and positive.
    p.table_atmosphere.temperature_degc = PhysicalTable(
        t, "temperature", {"alt_m", "m"}, "degC", Range{-273.15, 1000.0, true, false, "degC"});
  } else {
    p.atmosphere = dynamics::AtmosphereModel::kNone;
  }
  a.Known({"density_perturbation"});
  if (a.Has("density_perturbation")) {
    perturbation =
        ReadPerturbation(a.Map("density_perturbation"), "sigma", "fraction of the density", 0.3);
    if (p.atmosphere != dynamics::AtmosphereModel::kTable) {
      a.Fail("density_perturbation", "a perturbation of the density profile needs model: table");
    }
  }
  a.Finish();
}

void ReadTurbulence(MapReader r, sim::TurbulenceParams& t, const sim::RunParams& run) {
  const std::string model = r.Choice("model", "none", {"none", "dryden", "mil_dryden"});
  const auto period = [&](double default_s) {
    const SimTime p =
        ReadDuration(r, "period_s", default_s, Range{0.0, 10.0, true, false, "s"}, false);
    if (p.us % run.step.us != 0) {
      r.Fail("period_s", fmt::format("{} s is not a whole multiple of simulation.step_s = {} s",
                                     SecondsText(p), SecondsText(run.step)));
    }
    return core::Rate{p, SimTime{0}};
  };
  if (model == "dryden") {
    t.model = sim::TurbulenceModel::kDryden;
    t.dryden.sigma_mps = r.Number("sigma_mps", t.dryden.sigma_mps, NonNegative("m/s"));
    t.dryden.length_m = r.Number("length_m", t.dryden.length_m, Positive("m"));
    t.dryden.stationary_start = r.Bool("stationary_start", t.dryden.stationary_start);
    t.dryden.rate = period(t.dryden.rate.period.Seconds());
  } else if (model == "mil_dryden") {
    t.model = sim::TurbulenceModel::kMilDryden;
    t.mil.wind_at_20ft_mps =
        r.Number("wind_at_20ft_mps", t.mil.wind_at_20ft_mps, Between(0, 100, "m/s"));
    const double sigma_high = r.Number("sigma_high_mps", env::MilDrydenParams::kDefaultSigmaHighMps,
                                       Between(0, 100, "m/s"));
    t.mil.sigma_high_mps = core::Table1D({0.0}, {sigma_high});
    t.mil.stationary_start = r.Bool("stationary_start", t.mil.stationary_start);
    t.mil.rate = period(t.mil.rate.period.Seconds());
  } else {
    t.model = sim::TurbulenceModel::kNone;
  }
  r.Finish();
}

void ReadRun(MapReader r, sim::RunParams& run) {
  run.step =
      ReadDuration(r, "step_s", run.step.Seconds(), Range{0.0, 1.0, true, false, "s"}, false);
  const std::string integrator = r.Choice("integrator", "rk4", {"rk4", "heun", "ab2"});
  run.integrator = integrator == "heun"  ? dynamics::Integrator::kHeun
                   : integrator == "ab2" ? dynamics::Integrator::kAb2
                                         : dynamics::Integrator::kRk4;
  run.record_period = ReadDuration(r, "record_period_s", sim::RunParams::kDefaultRecordPeriodS,
                                   Range{0.0, 1e6, true, false, "s"}, false);
  if (run.record_period.us % run.step.us != 0) {
    r.Fail("record_period_s", fmt::format("{} s is not a whole multiple of step_s = {} s",
                                          SecondsText(run.record_period), SecondsText(run.step)));
  }
  run.end_time = ReadDuration(r, "end_time_s", 0.0, Range{0.0, 1e7, true, false, "s"}, true);
  if (run.end_time.us % run.step.us != 0) {
    r.Fail("end_time_s", fmt::format("{} s is not a whole multiple of step_s = {} s",
                                     SecondsText(run.end_time), SecondsText(run.step)));
  }
  run.stop_at_ground = r.Bool("stop_at_ground", run.stop_at_ground);
  run.seed = r.Unsigned64("seed", run.seed);
  r.Finish();
}

// initial.epoch_utc: "YYYY-MM-DDTHH:MM:SS[.s]Z", as days from J2000 (UTC taken for UT1).
double ReadEpoch(MapReader& r) {
  const std::string text = r.String("epoch_utc", "");
  std::string why;
  const std::optional<UtcTime> t = ParseUtc(text, &why);
  if (!t && !why.empty()) r.Fail("epoch_utc", fmt::format("'{}' is no UTC time: {}", text, why));
  if (!t) {
    r.Fail("epoch_utc", fmt::format("'{}' is no UTC time: expected YYYY-MM-DDTHH:MM:SSZ, years "
                                    "1900-2100 (for example 2026-12-17T20:00:00Z)",
                                    text));
  }
  return gnc::DaysFromJ2000(t->year, t->month, t->day, t->hour, t->minute, t->second);
}

// The launch heading is read as written (psi_deg, launch_azimuth_deg, epoch_utc): the mission
// step resolves it (sim/mission.hpp).
void ReadInitial(MapReader r, sim::InitialParams& ini, sim::MissionRequest::Heading& heading) {
  // Declared first: lon_deg is no misspelling of a missing lat_deg.
  r.Known({"lat_deg", "lon_deg", "alt_m", "velocity_ned_mps", "psi_deg", "theta_deg", "phi_deg",
           "body_rates_degps", "body_rates_frame", "launch_azimuth_deg", "epoch_utc"});
  ini.lat_rad = r.RequiredNumber("lat_deg", Between(-90, 90, "deg")) * kDegToRad;
  ini.lon_rad = r.RequiredNumber("lon_deg", Between(-360, 360, "deg")) * kDegToRad;
  ini.alt_m = r.RequiredNumber("alt_m", Between(-1e4, 1e9, "m"));
  ini.v_BE_D_mps = r.Vector3("velocity_ned_mps", ini.v_BE_D_mps, Between(-1e5, 1e5, "m/s"));
  ini.euler_BD.psi_rad =
      r.Number("psi_deg", sim::InitialParams::kDefaultEulerDeg, Between(-360, 360, "deg")) *
      kDegToRad;
  if (r.Has("psi_deg")) heading.psi_rad = ini.euler_BD.psi_rad;
  heading.psi_from_set = r.FromOverride("psi_deg");
  if (r.Has("launch_azimuth_deg")) {
    heading.azimuth_rad =
        r.Number("launch_azimuth_deg", 0.0, Between(-360, 360, "deg")) * kDegToRad;
    heading.azimuth_from_set = r.FromOverride("launch_azimuth_deg");
    heading.azimuth_at = r.Where("launch_azimuth_deg");
  }
  if (r.Has("epoch_utc")) heading.epoch_days_j2000 = ReadEpoch(r);
  ini.euler_BD.theta_rad =
      r.Number("theta_deg", sim::InitialParams::kDefaultEulerDeg, Between(-90, 90, "deg")) *
      kDegToRad;
  ini.euler_BD.phi_rad =
      r.Number("phi_deg", sim::InitialParams::kDefaultEulerDeg, Between(-360, 360, "deg")) *
      kDegToRad;
  ini.w_B_radps = r.Vector3("body_rates_degps",
                            Eigen::Vector3d::Constant(sim::InitialParams::kDefaultBodyRateDegps),
                            Between(-1e5, 1e5, "deg/s")) *
                  kDegToRad;
  const std::string frame = r.Choice("body_rates_frame", "earth", {"earth", "inertial"});
  ini.rate_frame = frame == "inertial" ? sim::RateFrame::kInertial : sim::RateFrame::kEarth;
  r.Finish();
}

vehicle::AeroTables ReadAeroConfig(const TableSet& t, const std::string& config) {
  const AxisSpec mach{"mach", "-"};
  const AxisSpec alpha{"alpha_deg", "deg"};
  vehicle::AeroTables a;
  a.ca0 = t.Require1D("ca0" + config + "_vs_mach", mach, "-");
  a.caa_per_deg = t.Require1D("caa" + config + "_vs_mach", mach, "per_deg");
  a.ca0b = t.Require1D("ca0b" + config + "_vs_mach", mach, "-");
  a.cn0 = t.Require2D("cn0" + config + "_vs_mach_alpha", mach, alpha, "-");
  a.clm0 = t.Require2D("clm0" + config + "_vs_mach_alpha", mach, alpha, "-");
  a.clmq_per_rad = t.Require1D("clmq" + config + "_vs_mach", mach, "per_rad");
  vehicle::FindSharedAxes(a);
  return a;
}

// The stages as written: the payload and thrust scales are the mission step's (sim/mission.hpp).
void ReadSlv(MapReader& r, vehicle::SlvParams& slv, DataFiles& files, sim::MissionRequest& req) {
  const TableSet& aero = files.Tables(r.ExistingFile("aero_deck"));
  slv.ref_area_m2 = r.RequiredNumber("ref_area_m2", Range{0.0, 1e3, true, false, "m^2"});
  slv.ref_length_m = r.RequiredNumber("ref_length_m", Range{0.0, 100.0, true, false, "m"});
  slv.nozzle_station_m = r.RequiredNumber("nozzle_station_m", Between(0.0, 1000.0, "m"));
  slv.sea_level_pressure_pa =
      r.Number("sea_level_pressure_pa", slv.sea_level_pressure_pa, Positive("Pa"));
  slv.alpha_limit_rad = r.Number("alpha_limit_deg", vehicle::SlvParams::kDefaultAlphaLimitDeg,
                                 Range{3.0, 90.0, true, false, "deg"}) *
                        kDegToRad;
  slv.load_limit_g = r.Number("load_limit_g", slv.load_limit_g, Positive("g"));
  r.Known({"aero_scale"});
  if (r.Has("aero_scale")) {
    // The true airframe off its tables (docs/scenarios.md): read only when given.
    MapReader a = r.Map("aero_scale");
    auto& s = slv.aero_scale;
    const Range scale{0.0, 10.0, true, false, "-"};
    s.axial = a.Number("axial", s.axial, scale);
    s.normal = a.Number("normal", s.normal, scale);
    s.pitch_moment = a.Number("pitch_moment", s.pitch_moment, scale);
    s.pitch_damping = a.Number("pitch_damping", s.pitch_damping, scale);
    a.Finish();
  }
  {
    MapReader t = r.Map("tvc");
    slv.tvc.natural_frequency_radps =
        t.Number("natural_frequency_radps", slv.tvc.natural_frequency_radps,
                 Range{0.0, 1e4, true, false, "rad/s"});
    slv.tvc.damping = t.Number("damping", slv.tvc.damping, Between(0.0, 10.0, "-"));
    slv.tvc.position_limit_rad =
        t.Number("limit_deg", vehicle::ActuatorParams::kDefaultPositionLimitDeg,
                 Range{0.0, 45.0, true, false, "deg"}) *
        kDegToRad;
    slv.tvc.rate_limit_radps =
        t.Number("rate_limit_degps", vehicle::ActuatorParams::kDefaultRateLimitDegps,
                 Range{0.0, 1e4, true, false, "deg/s"}) *
        kDegToRad;
    slv.tvc_gain = t.Number("gain", slv.tvc_gain, Between(0.0, 10.0, "-"));
    t.Finish();
  }
  // A payload on top of the stack is carried by every stage: it adds to each gross mass (its
  // place in the centre of mass and inertia is not modelled: docs/deviations.md, "Beyond the
  // original").
  // Read with its default, so that the effective scenario shows it (and Python's get finds it).
  req.payload_mass_kg = r.Number("payload_mass_kg", 0.0, Between(0.0, 1e6, "kg"));
  const double payload_kg = req.payload_mass_kg;
  std::vector<MapReader> stages = r.MapList("stages");
  if (stages.empty()) r.Fail("stages", "expected a list of at least one stage");
  for (MapReader& st : stages) {
    vehicle::StageParams p;
    st.Known({"aero_config", "gross_mass_kg", "fuel_mass_kg", "isp_s", "fuel_flow_kgps",
              "nozzle_exit_area_m2", "xcg_full_m", "xcg_empty_m", "roll_moi_full_kgm2",
              "roll_moi_empty_kgm2", "trans_moi_full_kgm2", "trans_moi_empty_kgm2", "xcg_ref_m",
              "rcs_roll_moment_max_nm", "rcs_pitch_yaw_moment_max_nm"});
    // The motor as built (docs/scenarios.md).
    st.Known({"nozzle_station_m", "thrust_misalignment_pitch_deg", "thrust_misalignment_yaw_deg"});
    st.Known({"cg_offset_y_m", "cg_offset_z_m", "roll_torque_nm"});
    st.Known({"termination_time_constant_s", "termination_impulse_scale"});
    st.Known({"isp_vacuum_s", "thrust_curve"});
    const std::string config = st.RequiredString("aero_config");
    p.aero = ReadAeroConfig(aero, config);
    p.gross_mass_kg = st.RequiredNumber("gross_mass_kg", Range{0.0, 1e7, true, false, "kg"});
    p.fuel_mass_kg = st.RequiredNumber("fuel_mass_kg", Range{0.0, 1e7, true, false, "kg"});
    if (p.fuel_mass_kg >= p.gross_mass_kg + payload_kg) {
      st.Fail("fuel_mass_kg", fmt::format("{} kg of fuel is not less than the gross mass {} kg",
                                          p.fuel_mass_kg, p.gross_mass_kg + payload_kg));
    }
    // The specific impulse at sea level (the deck's), or in vacuum with the nozzle's exit area.
    if (st.Has("isp_vacuum_s")) {
      if (st.Has("isp_s")) st.Fail("isp_vacuum_s", "give either isp_s or isp_vacuum_s, not both");
      p.isp_vacuum_s = st.Number("isp_vacuum_s", 0.0, Range{0.0, 1e4, true, false, "s"});
    } else {
      p.isp_s = st.RequiredNumber("isp_s", Range{0.0, 1e4, true, false, "s"});
    }
    p.fuel_flow_kgps = st.RequiredNumber("fuel_flow_kgps", Range{0.0, 1e6, true, false, "kg/s"});
    // A thrust-time curve: points of time from ignition and fraction of the full thrust (read
    // only when given: an absent curve is not echoed as an empty list).
    std::vector<MapReader> curve;
    if (st.Has("thrust_curve")) curve = st.MapList("thrust_curve");
    for (MapReader& pt : curve) {
      pt.Known({"time_s", "fraction"});
      const double t = pt.RequiredNumber("time_s", Between(0.0, 1e5, "s"));
      const double f = pt.RequiredNumber("fraction", Between(0.0, 10.0, "-"));
      if (p.thrust_curve_time_s.empty() && t != 0.0) {
        pt.Fail("time_s", fmt::format("a thrust curve starts at ignition, time_s 0, not {}", t));
      }
      if (!p.thrust_curve_time_s.empty() && !(t > p.thrust_curve_time_s.back())) {
        pt.Fail("time_s", fmt::format("{} s does not follow the previous point's {} s", t,
                                      p.thrust_curve_time_s.back()));
      }
      pt.Finish();
      p.thrust_curve_time_s.push_back(t);
      p.thrust_curve_fraction.push_back(f);
    }
    if (st.Has("thrust_curve")) {
      if (p.thrust_curve_time_s.size() < 2) {
        st.Fail("thrust_curve", "expected at least two points {time_s, fraction}");
      }
      if (!(p.fuel_mass_kg > 0.0 && std::isfinite(p.ThrustCurveTimeScale()))) {
        st.Fail("thrust_curve", "the curve gives no thrust (its fractions are all zero)");
      }
    }
    // A trade or a dispersion of the motor's thrust (the mission step scales the flow).
    st.Known({"thrust_scale"});
    if (st.Has("thrust_scale")) {
      const double scale = st.Number("thrust_scale", 1.0, Range{0.1, 10.0, false, false, "-"});
      req.thrust_scales.resize(slv.stages.size() + 1, 1.0);
      req.thrust_scales.back() = scale;
    }
    p.nozzle_exit_area_m2 =
        st.Number("nozzle_exit_area_m2", p.nozzle_exit_area_m2, Between(0.0, 100.0, "m^2"));
    const Range station = Between(0.0, 1000.0, "m");
    p.xcg_full_m = st.RequiredNumber("xcg_full_m", station);
    p.xcg_empty_m = st.RequiredNumber("xcg_empty_m", station);
    const Range moi{0.0, 1e12, true, false, "kg m^2"};
    p.roll_moi_full_kgm2 = st.RequiredNumber("roll_moi_full_kgm2", moi);
    p.roll_moi_empty_kgm2 = st.RequiredNumber("roll_moi_empty_kgm2", moi);
    p.trans_moi_full_kgm2 = st.RequiredNumber("trans_moi_full_kgm2", moi);
    p.trans_moi_empty_kgm2 = st.RequiredNumber("trans_moi_empty_kgm2", moi);
    // The principal moments (roll, transverse, transverse) of a physical body satisfy the
    // triangle inequality, as the rigid body's tensor must: roll <= 2 transverse.
    for (const auto& [roll_key, roll, trans_key, trans] :
         {std::tuple{"roll_moi_full_kgm2", p.roll_moi_full_kgm2, "trans_moi_full_kgm2",
                     p.trans_moi_full_kgm2},
          std::tuple{"roll_moi_empty_kgm2", p.roll_moi_empty_kgm2, "trans_moi_empty_kgm2",
                     p.trans_moi_empty_kgm2}}) {
      if (roll > 2.0 * trans * (1.0 + 1e-9)) {
        st.Fail(roll_key,
                fmt::format("not a physical inertia: principal moments {:g}, {:g}, {:g} (roll, "
                            "{} twice) must satisfy the triangle inequality (roll at most twice "
                            "the transverse moment)",
                            roll, trans, trans, trans_key));
      }
    }
    p.xcg_ref_m = st.RequiredNumber("xcg_ref_m", station);
    p.rcs_roll_moment_max_nm =
        st.Number("rcs_roll_moment_max_nm", p.rcs_roll_moment_max_nm, Between(0, 1e8, "N m"));
    p.rcs_pitch_yaw_moment_max_nm = st.Number(
        "rcs_pitch_yaw_moment_max_nm", p.rcs_pitch_yaw_moment_max_nm, Between(0, 1e8, "N m"));
    if (st.Has("nozzle_station_m")) {
      p.nozzle_station_m = st.Number("nozzle_station_m", 0.0, station);
    }
    // The motor as built (docs/scenarios.md): a few tenths of a degree, millimetres, tens of N m.
    p.thrust_misalignment_pitch_rad =
        st.Number("thrust_misalignment_pitch_deg", 0.0, Between(-5.0, 5.0, "deg")) * kDegToRad;
    p.thrust_misalignment_yaw_rad =
        st.Number("thrust_misalignment_yaw_deg", 0.0, Between(-5.0, 5.0, "deg")) * kDegToRad;
    p.cg_offset_y_m = st.Number("cg_offset_y_m", 0.0, Between(-1.0, 1.0, "m"));
    p.cg_offset_z_m = st.Number("cg_offset_z_m", 0.0, Between(-1.0, 1.0, "m"));
    p.roll_torque_nm = st.Number("roll_torque_nm", 0.0, Between(-1e6, 1e6, "N m"));
    // Thrust termination (docs/scenarios.md): the decay's time constant and residual's scale.
    p.termination_time_constant_s =
        st.Number("termination_time_constant_s", 0.0, Between(0.0, 10.0, "s"));
    p.termination_impulse_scale =
        st.Number("termination_impulse_scale", 1.0, Between(0.0, 10.0, "-"));
    st.Finish();
    slv.stages.push_back(std::move(p));
  }
  // Compared as flown, the payload in every stage.
  for (std::size_t i = 1; i < slv.stages.size(); ++i) {
    const auto& prev = slv.stages[i - 1];
    const double gross_kg = slv.stages[i].gross_mass_kg + payload_kg;
    const double prev_burnout_kg = prev.gross_mass_kg + payload_kg - prev.fuel_mass_kg;
    if (gross_kg > prev_burnout_kg) {
      r.Fail("stages", fmt::format("stage {} gross mass {} kg exceeds stage {} burn-out mass {} kg "
                                   "(a stage carries the stages above it, not more)",
                                   i + 1, gross_kg, i, prev_burnout_kg));
    }
  }
}

void ReadRigidBody(MapReader& r, dynamics::RigidBodyModel& p) {
  p.mass.mass_kg = r.RequiredNumber("mass_kg", Range{0.0, 1e9, true, false, "kg"});
  {
    MapReader j = r.RequiredMap("inertia_kgm2");
    j.Known({"ixx", "iyy", "izz", "ixy", "ixz", "iyz"});
    const Range moment{0.0, 1e12, true, false, "kg m^2"};
    const Range product = Between(-1e12, 1e12, "kg m^2");
    const double ixx = j.RequiredNumber("ixx", moment);
    const double iyy = j.RequiredNumber("iyy", moment);
    const double izz = j.RequiredNumber("izz", moment);
    const double ixy = j.Number("ixy", 0.0, product);
    const double ixz = j.Number("ixz", 0.0, product);
    const double iyz = j.Number("iyz", 0.0, product);
    j.Finish();
    // Products of inertia are the positive integrals (Ixy = int x y dm); the tensor carries
    // them with a minus sign.
    Eigen::Matrix3d t;
    t << ixx, -ixy, -ixz,  //
        -ixy, iyy, -iyz,   //
        -ixz, -iyz, izz;
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(t).eigenvalues();
    const bool triangle = ev[0] + ev[1] >= ev[2] * (1.0 - 1e-9);
    if (ev.minCoeff() <= 0.0 || !triangle) {
      r.Fail(
          "inertia_kgm2",
          fmt::format("not a physical inertia tensor: principal moments {:g}, {:g}, {:g} must be "
                      "positive and satisfy the triangle inequality",
                      ev[0], ev[1], ev[2]));
    }
    p.mass.J_B_kgm2 = t;
    p.mass.J_B_inv = t.inverse();
  }
  {
    MapReader a = r.Map("aero");
    auto& c = p.aero;
    c.ref_area_m2 = a.Number("ref_area_m2", c.ref_area_m2, Between(0, 1e4, "m^2"));
    c.span_m = a.Number("span_m", c.span_m, Between(0, 1e3, "m"));
    c.chord_m = a.Number("chord_m", c.chord_m, Between(0, 1e3, "m"));
    const Range coef = Between(-100, 100, "-");
    const Range damp = Between(-1e3, 1e3, "per rad");
    c.cd = a.Number("cd", c.cd, coef);
    c.cl = a.Number("cl", c.cl, coef);
    c.cy = a.Number("cy", c.cy, coef);
    c.c_roll = a.Number("c_roll", c.c_roll, coef);
    c.c_pitch = a.Number("c_pitch", c.c_pitch, coef);
    c.c_yaw = a.Number("c_yaw", c.c_yaw, coef);
    c.clp = a.Number("clp", c.clp, damp);
    c.cmq = a.Number("cmq", c.cmq, damp);
    c.cnr = a.Number("cnr", c.cnr, damp);
    a.Finish();
  }
}

void ReadVehicle(MapReader r, dynamics::PlantParams& p, DataFiles& files,
                 sim::MissionRequest& req) {
  const std::string model = r.Choice("model", "rigid_body", {"rigid_body", "slv", "daveml"});
  if (model == "slv") {
    ReadSlv(r, p.vehicle.emplace<dynamics::SlvModel>().params, files, req);
  } else if (model == "daveml") {
    ReadDaveMlVehicle(r, p.vehicle.emplace<dynamics::DaveMlRocketModel>(), files);
  } else {
    ReadRigidBody(r, p.vehicle.emplace<dynamics::RigidBodyModel>());
  }
  r.Finish();
}

sim::FlightControl ReadControlMode(MapReader& r, const std::string& key, const std::string& def) {
  const std::string c = r.Choice(key, def,
                                 {"none", "rcs_attitude", "tvc_acceleration",
                                  "rcs_thrust_direction", "gravity_turn", "rcs_horizontal"});
  if (c == "rcs_attitude") return sim::FlightControl::kRcsAttitude;
  if (c == "rcs_thrust_direction") return sim::FlightControl::kRcsThrustDirection;
  if (c == "tvc_acceleration") return sim::FlightControl::kTvcAcceleration;
  if (c == "gravity_turn") return sim::FlightControl::kGravityTurn;
  if (c == "rcs_horizontal") return sim::FlightControl::kRcsHorizontal;
  return sim::FlightControl::kNone;
}

frames::Euler321 ToEuler(const Eigen::Vector3d& psi_theta_phi_deg) {
  return {psi_theta_phi_deg[0] * kDegToRad, psi_theta_phi_deg[1] * kDegToRad,
          psi_theta_phi_deg[2] * kDegToRad};
}

// compatibility: the profile, then each switch as given (the mission step sets them into the
// parameters of the modules they change).
// A switch given on by name that cannot apply to the scenario read so far (its vehicle and
// atmosphere), or contradicts it, is refused: it would be accepted and do nothing.
sim::CompatibilitySettings ReadCompatibility(MapReader r, const sim::Scenario& read) {
  const std::string profile = r.Choice("profile", "none", {"none", "rocket6g"});
  sim::CompatibilitySettings c =
      profile == "rocket6g" ? sim::OriginalProfile() : sim::CompatibilitySettings{};
  for (std::size_t i = 0; i < sim::kCompatibilitySwitches.size(); ++i) {
    const sim::CompatibilitySwitch& sw = sim::kCompatibilitySwitches[i];
    const std::string key(sw.key);
    const bool named = r.Has(key);
    c[i] = r.Bool(key, c[i]);
    if (named && c[i] && sw.inapplicable != nullptr) {
      if (const char* why = sw.inapplicable(read))
        r.Fail(key, fmt::format("cannot be true here: it {}", why));
    }
  }
  r.Finish();
  return c;
}

void ReadControl(MapReader r, sim::ControlParams& c, const sim::RunParams& run) {
  c.period =
      ReadDuration(r, "period_s", run.step.Seconds(), Range{0.0, 10.0, true, false, "s"}, false);
  if (c.period.us % run.step.us != 0) {
    r.Fail("period_s", fmt::format("{} s is not a whole multiple of simulation.step_s = {} s",
                                   SecondsText(c.period), SecondsText(run.step)));
  }
  {
    MapReader a = r.Map("autopilot");
    auto& p = c.autopilot;
    p.zeta_pitch = a.Number("zeta_pitch", p.zeta_pitch, Range{0.0, 10.0, true, false, "-"});
    p.zeta_yaw = a.Number("zeta_yaw", p.zeta_yaw, Range{0.0, 10.0, true, false, "-"});
    p.freq_factor_pitch =
        a.Number("freq_factor_pitch", p.freq_factor_pitch, Between(-0.9, 10.0, "-"));
    p.freq_factor_yaw = a.Number("freq_factor_yaw", p.freq_factor_yaw, Between(-0.9, 10.0, "-"));
    p.gain_pitch = a.Number("gain_pitch", p.gain_pitch, Between(-100, 100, "rad per m/s^2"));
    p.gain_yaw = a.Number("gain_yaw", p.gain_yaw, Between(-100, 100, "rad per m/s^2"));
    p.delta_limit_rad =
        a.Number("delta_limit_deg", gnc::AccelAutopilotParams::kDefaultDeltaLimitDeg,
                 Range{0.0, 45.0, true, false, "deg"}) *
        kDegToRad;
    a.Finish();
  }
  {
    MapReader q = r.Map("rcs");
    c.rcs_trigger.dead_zone_rad =
        q.Number("dead_zone_deg", gnc::SchmittTriggerParams::kDefaultDeadZoneDeg,
                 Between(0.0, 90.0, "deg")) *
        kDegToRad;
    c.rcs_trigger.hysteresis_rad =
        q.Number("hysteresis_deg", gnc::SchmittTriggerParams::kDefaultHysteresisDeg,
                 Between(0.0, 90.0, "deg")) *
        kDegToRad;
    if (c.rcs_trigger.hysteresis_rad > c.rcs_trigger.dead_zone_rad) {
      q.Fail("hysteresis_deg", "must not exceed dead_zone_deg");
    }
    c.rcs_lead_time_s = q.Number("lead_time_s", c.rcs_lead_time_s, Between(0.0, 100.0, "s"));
    if (q.Has("thrusters")) {
      // The thrusters as hardware (gnc/rcs.hpp, RcsThrusterParams).
      MapReader t = q.Map("thrusters");
      auto& h = c.rcs_thrusters;
      h.enabled = t.Bool("enabled", true);
      h.min_on_time_s = t.Number("min_on_time_s", 0.0, Between(0.0, 10.0, "s"));
      h.valve_delay_s = t.Number("valve_delay_s", 0.0, Between(0.0, 10.0, "s"));
      if (std::llround(h.valve_delay_s / c.period.Seconds()) >
          gnc::RcsThrusterParams::kMaxDelayTicks) {
        t.Fail("valve_delay_s",
               fmt::format("{} s is more than {} control periods of {} s", h.valve_delay_s,
                           gnc::RcsThrusterParams::kMaxDelayTicks, SecondsText(c.period)));
      }
      h.isp_s = t.RequiredNumber("isp_s", Range{1.0, 1e4, false, false, "s"});
      h.arm_m[0] = t.RequiredNumber("roll_arm_m", Range{0.0, 100.0, true, false, "m"});
      h.arm_m[1] = h.arm_m[2] =
          t.RequiredNumber("pitch_yaw_arm_m", Range{0.0, 100.0, true, false, "m"});
      t.Finish();
    }
    q.Finish();
  }
  if (r.Has("nozzle_steering")) {
    // The nozzle steers the burning stages in pitch and yaw (gnc/nozzle_steering.hpp).
    using N = gnc::NozzleSteeringParams;
    MapReader n = r.Map("nozzle_steering");
    auto& p = c.nozzle_steering;
    p.enabled = n.Bool("enabled", true);
    p.bandwidth_radps = n.Number("bandwidth_radps", N::kDefaultBandwidthRadps,
                                 Range{0.0, 100.0, true, false, "rad/s"});
    p.damping = n.Number("damping", N::kDefaultDamping, Range{0.0, 10.0, true, false, "-"});
    p.integral_time_s =
        n.Number("integral_time_s", N::kDefaultIntegralTimeS, Range{0.0, 1e4, true, false, "s"});
    n.Finish();
  }
  {
    // Stage 1's gravity turn (control: gravity_turn); read whether or not a mode flies it.
    using G = sim::ControlParams::GravityTurn;
    MapReader g = r.Map("gravity_turn");
    auto& p = c.gravity_turn;
    p.kick_start_s =
        g.Number("kick_start_s", G::kDefaultKickStartS, Range{0.0, 1e4, false, false, "s"});
    p.kick_rate_radps = g.Number("kick_rate_degps", G::kDefaultKickRateDegps,
                                 Range{0.0, 90.0, true, false, "deg/s"}) *
                        kDegToRad;
    if (g.Has("kick_pitch_deg")) {
      p.kick_pitch_rad = g.Number("kick_pitch_deg", 0.0, Between(0.0, 90.0, "deg")) * kDegToRad;
    }
    if (g.Has("pad_clearance_m")) {
      p.pad_clearance_m = g.Number("pad_clearance_m", 0.0, Between(0.0, 1e4, "m"));
    }
    p.hold_launch_plane = g.Bool("hold_launch_plane", p.hold_launch_plane);
    p.optimise = g.Bool("optimise", false);
    p.optimise_max_flights = static_cast<int>(
        g.Integer("optimise_max_flights", G::kDefaultOptimiseMaxFlights, 1, 100'000));
    if (p.optimise && p.kick_pitch_rad) {
      g.Fail("optimise",
             "the optimised ascent chooses the kick pitch: remove kick_pitch_deg, or optimise: "
             "false to fly the pitch given");
    }
    p.plane_hold_bandwidth_radps =
        g.Number("plane_hold_bandwidth_radps", G::kDefaultPlaneHoldBandwidthRadps,
                 Range{0.0, 10.0, false, false, "rad/s"});
    p.qbar_beta_max_pa_rad = g.Number("qbar_beta_max_kpa_deg", G::kDefaultQbarBetaMaxKpaDeg,
                                      Range{0.0, 1e5, true, false, "kPa deg"}) *
                             1e3 * kDegToRad;
    g.Finish();
  }
  r.Finish();
}

// Perigee and apogee altitudes (above the equatorial radius, as summary.json reports them)
// and the insertion altitude (default: the perigee), instead of radius, speed and angle.
// The mission step converts them (sim/mission.hpp); the Earth's radius bounds them here.
void ReadApsidesTarget(MapReader& t, sim::MissionRequest& req, const frames::EarthParams& earth) {
  for (const char* key : {"radius_m", "inertial_speed_mps", "flight_path_angle_deg"}) {
    if (t.Has(key)) {
      t.Fail(key,
             "give either radius_m, inertial_speed_mps and flight_path_angle_deg or "
             "perigee_altitude_m and apogee_altitude_m, not both");
    }
  }
  // A suborbital target (the paper's) has its perigee inside the Earth: down to its centre.
  const double a = earth.semi_major_axis_m;
  const Range alt{-a, 1e8, false, false, "m"};
  const double hp = t.RequiredNumber("perigee_altitude_m", alt);
  const double ha = t.RequiredNumber("apogee_altitude_m", alt);
  if (ha < hp) {
    t.Fail("apogee_altitude_m", fmt::format("{} m is below perigee_altitude_m = {} m", ha, hp));
  }
  const double hi = t.Number("insertion_altitude_m", hp, alt);
  if (hi < hp || hi > ha) {
    t.Fail("insertion_altitude_m",
           fmt::format("{} m is not on the orbit: expected [{}, {}] m (perigee to apogee)", hi, hp,
                       ha));
  }
  req.apsides = sim::MissionRequest::Apsides{hp, ha, hi};
}

// guidance.target.circular_altitude_m and guidance.kick: an orbital mission (sim/kick.hpp).
void ReadCircularTarget(MapReader& t, MapReader& g, sim::MissionRequest& req) {
  for (const char* key : {"radius_m", "inertial_speed_mps", "flight_path_angle_deg",
                          "perigee_altitude_m", "apogee_altitude_m", "insertion_altitude_m"}) {
    if (t.Has(key)) {
      t.Fail(key,
             "give either circular_altitude_m (an orbital mission with a kick stage) or "
             "the ascent's own target, not both");
    }
  }
  sim::MissionRequest::Circular c;
  c.altitude_m = t.RequiredNumber("circular_altitude_m", Range{1e5, 4e7, false, false, "m"});
  c.at = t.Where("circular_altitude_m");
  if (!g.Has("kick")) {
    t.Fail("circular_altitude_m", "needs guidance.kick (the kick stage's transfer and reserve)");
  }
  MapReader k = g.Map("kick");
  k.Known({"insertion_altitude_m", "reserve_mps", "cutoff_lead_s", "max_insertion_fpa_deg"});
  c.insertion_altitude_m =
      k.RequiredNumber("insertion_altitude_m", Range{0.0, c.altitude_m, false, true, "m"});
  c.reserve_mps = k.Number("reserve_mps", 0.0, Between(0.0, 1e4, "m/s"));
  c.max_insertion_fpa_rad =
      k.Number("max_insertion_fpa_deg", sim::MissionRequest::Circular::kDefaultMaxInsertionFpaDeg,
               Range{0.0, 60.0, false, true, "deg"}) *
      kDegToRad;
  if (k.Has("cutoff_lead_s")) c.cutoff_lead_s = k.Number("cutoff_lead_s", 0.0, Between(0, 10, "s"));
  k.Finish();
  req.circular = c;
}

// guidance.target.inclination_deg, direction, ascending_node_deg: the plane to be met (the
// mission step gives the launch azimuth it asks for).
void ReadPlaneTarget(MapReader& t, sim::MissionRequest& req) {
  sim::MissionRequest::Plane plane;
  plane.inclination_rad = t.Number("inclination_deg", 0.0, Between(0, 180, "deg")) * kDegToRad;
  plane.direction =
      t.Choice("direction", "northbound", {"northbound", "southbound"}) == "southbound"
          ? gnc::PlaneDirection::kSouthbound
          : gnc::PlaneDirection::kNorthbound;
  plane.from_set = t.FromOverride("inclination_deg");
  plane.inclination_at = t.Where("inclination_deg");
  plane.node_at = t.Where("ascending_node_deg");
  if (t.Has("ascending_node_deg")) {
    plane.node_right_ascension_rad =
        t.Number("ascending_node_deg", 0.0, Between(-360, 360, "deg")) * kDegToRad;
  }
  req.plane = plane;
}

// Validated against the step (periods) and the Earth (the apsides' bound): no value of them is
// taken.
void ReadGuidance(MapReader r, sim::GuidanceParams& g, const sim::RunParams& run,
                  const frames::EarthParams& earth, sim::MissionRequest& req) {
  if (!r.Has("target") && !r.Has("stages")) {
    r.Known({"period_s", "target", "stages", "ignition_delay_s", "min_accel_mps2",
             "turn_rate_limit_radps", "settle_cycles", "freeze_tgo_s", "aero_steering_limit",
             "steering_bound", "tolerance", "cutoff_lead_s", "epochs_from_ignitions", "kick"});
    r.Finish();
    return;
  }
  g.configured = true;
  g.period =
      ReadDuration(r, "period_s", g.period.Seconds(), Range{0.0, 10.0, true, false, "s"}, false);
  if (g.period.us % run.step.us != 0) {
    r.Fail("period_s", fmt::format("{} s is not a whole multiple of simulation.step_s = {} s",
                                   SecondsText(g.period), SecondsText(run.step)));
  }
  auto& l = g.ltg;
  {
    if (!r.Has("target")) r.Fail("target", "missing required key 'target'");
    MapReader t = r.Map("target");
    t.Known({"radius_m", "inertial_speed_mps", "flight_path_angle_deg", "perigee_altitude_m",
             "apogee_altitude_m", "insertion_altitude_m", "inclination_deg", "direction",
             "ascending_node_deg", "circular_altitude_m"});
    if (t.Has("circular_altitude_m")) {
      ReadCircularTarget(t, r, req);
    } else if (r.Has("kick")) {
      r.Fail("kick", "needs guidance.target.circular_altitude_m (the orbit the kick circularises)");
    } else if (t.Has("perigee_altitude_m") || t.Has("apogee_altitude_m")) {
      ReadApsidesTarget(t, req, earth);
    } else {
      l.target.radius_m = t.RequiredNumber("radius_m", Range{1e6, 1e9, false, false, "m"});
      l.target.speed_mps =
          t.RequiredNumber("inertial_speed_mps", Range{0.0, 2e4, true, false, "m/s"});
      l.target.flight_path_angle_rad =
          t.RequiredNumber("flight_path_angle_deg", Range{-89.0, 89.0, false, false, "deg"}) *
          kDegToRad;
    }
    req.target_at = t.Where("radius_m");
    if (t.Has("inclination_deg")) {
      ReadPlaneTarget(t, req);
    } else if (t.Has("direction") || t.Has("ascending_node_deg")) {
      t.Fail(t.Has("direction") ? "direction" : "ascending_node_deg",
             "needs guidance.target.inclination_deg (the plane it is of)");
    }
    t.Finish();
  }
  double previous_epoch = 0.0;
  for (MapReader& st : r.MapList("stages")) {
    gnc::LtgStageParams p;
    st.Known({"exhaust_velocity_mps", "characteristic_time_s", "burnout_epoch_s", "burn_time_s"});
    p.exhaust_velocity_mps =
        st.RequiredNumber("exhaust_velocity_mps", Range{0.0, 1e5, true, false, "m/s"});
    p.characteristic_time_s =
        st.RequiredNumber("characteristic_time_s", Range{0.0, 1e5, true, false, "s"});
    p.burnout_epoch_s = st.RequiredNumber("burnout_epoch_s", Range{0.0, 1e5, true, false, "s"});
    if (p.burnout_epoch_s <= previous_epoch) {
      st.Fail("burnout_epoch_s", fmt::format("{} s is not after the previous stage's {} s",
                                             p.burnout_epoch_s, previous_epoch));
    }
    // Absent: the mission step gives the SLV's (fuel / flow), or the stage burns to its epoch.
    p.burn_time_s = st.Number("burn_time_s", 0.0, Range{0.0, 1e5, false, false, "s"});
    previous_epoch = p.burnout_epoch_s;
    st.Finish();
    l.stages.push_back(p);
  }
  if (l.stages.empty()) r.Fail("stages", "expected a list of the guided stages, at least one");
  req.guided_stages_at = r.Where("stages");
  l.ignition_delay_s = r.Number("ignition_delay_s", l.ignition_delay_s, Between(0, 100, "s"));
  l.min_accel_mps2 = r.Number("min_accel_mps2", l.min_accel_mps2, Between(0, 1000, "m/s^2"));
  l.turn_rate_limit_radps = r.Number("turn_rate_limit_radps", l.turn_rate_limit_radps,
                                     Range{0, 10, true, false, "rad/s"});
  l.settle_cycles = static_cast<int>(r.Integer("settle_cycles", l.settle_cycles, 0, 10000));
  l.freeze_tgo_s = r.Number("freeze_tgo_s", l.freeze_tgo_s, Between(0, 1000, "s"));
  // The thrust termination's residual, anticipated: cut off this much before LTG's time to go
  // runs out (the nominal termination time constant; docs/scenarios.md, "Thrust termination").
  g.cutoff_lead_s = r.Number("cutoff_lead_s", g.cutoff_lead_s, Between(0, 10, "s"));
  r.Known({"epochs_from_ignitions"});
  g.epochs_from_ignitions = r.Bool("epochs_from_ignitions", g.epochs_from_ignitions);
  {
    MapReader tol = r.Map("tolerance");
    auto& x = g.tolerance;
    x.radius_m = tol.Number("radius_m", x.radius_m, Range{0.0, 1e7, true, false, "m"});
    x.speed_mps = tol.Number("speed_mps", x.speed_mps, Range{0.0, 1e4, true, false, "m/s"});
    x.flight_path_angle_deg = tol.Number("flight_path_angle_deg", x.flight_path_angle_deg,
                                         Range{0.0, 90.0, true, false, "deg"});
    tol.Known({"inclination_deg"});
    if (req.plane) {
      x.inclination_deg =
          tol.Number("inclination_deg", x.inclination_deg, Range{0.0, 180.0, true, false, "deg"});
    } else if (tol.Has("inclination_deg")) {
      tol.Fail("inclination_deg", "needs guidance.target.inclination_deg");
    }
    tol.Finish();
  }
  if (r.Has("aero_steering_limit")) {
    // The attitude control's cone about the air-relative velocity (gnc/attitude_control.hpp).
    MapReader a = r.Map("aero_steering_limit");
    auto& lim = g.aero_limit;
    lim.enabled = true;
    lim.qbar_alpha_max_pa_rad =
        a.Number("qbar_alpha_max_kpa_deg", gnc::AeroSteeringLimit::kDefaultQbarAlphaMaxKpaDeg,
                 Range{0.0, 1e5, true, false, "kPa deg"}) *
        1e3 * kDegToRad;
    lim.alpha_max_rad = a.Number("alpha_max_deg", gnc::AeroSteeringLimit::kDefaultAlphaMaxDeg,
                                 Range{0.0, 90.0, true, false, "deg"}) *
                        kDegToRad;
    lim.qbar_high_pa = a.Number("qbar_high_pa", lim.qbar_high_pa, Between(0.0, 1e6, "Pa"));
    lim.alpha_max_low_rad =
        a.Number("alpha_max_low_deg", gnc::AeroSteeringLimit::kDefaultAlphaMaxLowDeg,
                 Range{0.0, 90.0, true, false, "deg"}) *
        kDegToRad;
    lim.release_qbar_pa = a.Number("release_qbar_pa", lim.release_qbar_pa, Between(0.0, 1e6, "Pa"));
    if (lim.release_qbar_pa > lim.qbar_high_pa) {
      a.Fail("release_qbar_pa", fmt::format("{} Pa is above qbar_high_pa = {} Pa",
                                            lim.release_qbar_pa, lim.qbar_high_pa));
    }
    a.Finish();
  }
  if (r.Has("steering_bound")) {
    // The continuous bound on the same angle, with its slew-rate limit
    // (gnc/attitude_control.hpp).
    using B = gnc::SteeringBound;
    MapReader a = r.Map("steering_bound");
    auto& b = g.steering_bound;
    b.enabled = a.Bool("enabled", true);
    b.qbar_alpha_max_pa_rad = a.Number("qbar_alpha_max_kpa_deg", B::kDefaultQbarAlphaMaxKpaDeg,
                                       Range{0.0, 1e5, false, false, "kPa deg"}) *
                              1e3 * kDegToRad;
    b.alpha_max_rad =
        a.Number("alpha_max_deg", B::kDefaultAlphaMaxDeg, Range{0.0, 90.0, false, false, "deg"}) *
        kDegToRad;
    b.release_qbar_pa =
        a.Number("release_qbar_pa", B::kDefaultReleaseQbarPa, Range{0.0, 1e6, false, false, "Pa"});
    b.slew_rate_max_radps = a.Number("slew_rate_max_degps", B::kDefaultSlewRateMaxDegps,
                                     Range{0.0, 360.0, false, false, "deg/s"}) *
                            kDegToRad;
    a.Finish();
  }
  r.Finish();
}

// A duration that is a whole multiple of the integration step.
SimTime ReadTaskTime(MapReader& r, const std::string& key, double default_s, const Range& range,
                     const sim::RunParams& run) {
  const SimTime t = ReadDuration(r, key, default_s, range, false);
  if (t.us % run.step.us != 0) {
    r.Fail(key, fmt::format("{} s is not a whole multiple of simulation.step_s = {} s",
                            SecondsText(t), SecondsText(run.step)));
  }
  return t;
}

void ReadInstruments(MapReader r, gnc::InstrumentSigmas& s, const char* bias_key,
                     const char* bias_unit, const char* walk_key, const char* walk_unit) {
  s.misalignment_rad = r.Vector3("misalignment_rad", s.misalignment_rad, Between(0, 0.1, "rad"));
  s.scale_factor = r.Vector3("scale_factor", s.scale_factor, Between(0, 0.1, ""));
  s.bias = r.Vector3(bias_key, s.bias, Between(0, 1e3, bias_unit));
  s.random_walk = r.Vector3(walk_key, s.random_walk, Between(0, 1e3, walk_unit));
  r.Finish();
}

// The GPS error budget (docs/navigation.md, "The GPS error budget"). The time of day comes
// from the launch epoch when there is one, else it is 14:00 local solar time at the site.
void ReadGpsErrorBudget(MapReader b, gnc::GpsErrorBudget& e, const sim::InitialParams& ini,
                        const frames::EarthParams& earth, std::optional<double> epoch_days) {
  e.enabled = b.Bool("enabled", true);
  e.signal_in_space_sigma_m =
      b.Number("signal_in_space_sigma_m", e.signal_in_space_sigma_m, Between(0, 1e3, "m"));
  const std::vector<double> alpha(e.klobuchar.alpha.begin(), e.klobuchar.alpha.end());
  const std::vector<double> beta(e.klobuchar.beta.begin(), e.klobuchar.beta.end());
  const auto a = b.NumberList("klobuchar_alpha_s", alpha, Between(-1e-3, 1e-3, "s/semicircle^n"));
  const auto be = b.NumberList("klobuchar_beta_s", beta, Between(-1e7, 1e7, "s/semicircle^n"));
  std::copy(a.begin(), a.end(), e.klobuchar.alpha.begin());
  std::copy(be.begin(), be.end(), e.klobuchar.beta.begin());
  e.iono_residual_fraction =
      b.Number("iono_residual_fraction", e.iono_residual_fraction, Between(0, 10, ""));
  e.iono_peak_altitude_m =
      b.Number("iono_peak_altitude_m", e.iono_peak_altitude_m, Between(0, 2e6, "m"));
  e.iono_scale_height_m =
      b.Number("iono_scale_height_m", e.iono_scale_height_m, Range{0.0, 1e6, true, false, "m"});
  double tod = 50'400.0 - ini.lon_rad * core::kRadToDeg * 240.0;
  if (epoch_days) tod = (*epoch_days + 0.5) * 86'400.0;
  tod = std::fmod(tod, 86'400.0);
  if (tod < 0.0) tod += 86'400.0;
  e.gps_time_of_day_s = b.Number("gps_time_of_day_s", tod, Between(0, 86'400, "s"));
  e.earth_rate_radps = earth.omega_radps;
  e.tropo_zenith_sigma_m =
      b.Number("tropo_zenith_sigma_m", e.tropo_zenith_sigma_m, Between(0, 100, "m"));
  e.tropo_scale_height_m =
      b.Number("tropo_scale_height_m", e.tropo_scale_height_m, Range{0.0, 1e6, true, false, "m"});
  e.multipath = b.Bool("multipath", e.multipath);
  e.keep_satellites = b.Bool("keep_satellites", e.keep_satellites);
  e.pll_bandwidth_hz = b.Number("pll_bandwidth_hz", e.pll_bandwidth_hz, Between(0, 1e3, "Hz"));
  e.pll_stress_limit_deg = b.Number("pll_stress_limit_deg", e.pll_stress_limit_deg,
                                    Range{0.0, 180.0, true, false, "deg"});
  e.reacquisition_time_s =
      b.Number("reacquisition_time_s", e.reacquisition_time_s, Between(0, 1e4, "s"));
  b.Finish();
}

void ReadNavigation(MapReader r, sim::NavigationParams& n, const sim::RunParams& run,
                    const sim::InitialParams& ini, const frames::EarthParams& earth,
                    std::optional<double> epoch_days) {
  {
    MapReader i = r.Map("ins");
    auto& ins = n.ins;
    ins.ideal = i.Choice("mode", "ideal", {"ideal", "errors"}) == "ideal";
    ReadInstruments(i.Map("gyro"), ins.gyro, "bias_radps", "rad/s", "random_walk_radprs",
                    "rad/sqrt(s)");
    ReadInstruments(i.Map("accel"), ins.accel, "bias_mps2", "m/s^2", "random_walk_mpsprs",
                    "m/s/sqrt(s)");
    MapReader e = i.Map("initial_sigma");
    ins.initial_position_sigma_m =
        e.Vector3("position_m", ins.initial_position_sigma_m, Between(0, 1e5, "m"));
    ins.initial_velocity_sigma_mps =
        e.Vector3("velocity_mps", ins.initial_velocity_sigma_mps, Between(0, 1e3, "m/s"));
    ins.initial_tilt_sigma_rad =
        e.Vector3("tilt_rad", ins.initial_tilt_sigma_rad, Between(0, 0.1, "rad"));
    e.Finish();
    // The random-walk clock matters only when there is a random walk.
    ins.noise_period = ReadDuration(i, "noise_period_s", ins.noise_period.Seconds(),
                                    Range{0.0, 1.0, true, false, "s"}, false);
    const bool walks = ins.gyro.random_walk.squaredNorm() + ins.accel.random_walk.squaredNorm() > 0;
    if (!ins.ideal && walks && ins.noise_period.us % run.step.us != 0) {
      i.Fail("noise_period_s",
             fmt::format("{} s is not a whole multiple of simulation.step_s = {} s",
                         ins.noise_period.Seconds(), run.step.Seconds()));
    }
    i.Finish();
  }
  {
    MapReader g = r.Map("gps");
    auto& p = n.gps;
    p.enabled = g.Bool("enabled", p.enabled);
    p.almanac_time_s = g.Number("almanac_time_s", p.almanac_time_s, Between(0, 1e7, "s"));
    p.clear_altitude_m = g.Number("clear_altitude_m", p.clear_altitude_m, Between(0, 2e7, "m"));
    p.acquisition_time = ReadTaskTime(g, "acquisition_time_s", p.acquisition_time.Seconds(),
                                      Between(0, 1e5, "s"), run);
    p.update_period = ReadTaskTime(g, "update_period_s", p.update_period.Seconds(),
                                   Range{0.0, 1e4, true, false, "s"}, run);
    const auto num = [&](const char* key, double& v, const char* unit) {
      v = g.Number(key, v, Between(0, 1e6, unit));
    };
    const auto pos = [&](const char* key, double& v, const char* unit) {
      v = g.Number(key, v, Range{0.0, 1e6, true, false, unit});
    };
    num("clock_bias_sigma_m", p.clock_bias_sigma_m, "m");
    num("clock_freq_sigma_mps", p.clock_freq_sigma_mps, "m/s");
    pos("clock_freq_tau_s", p.clock_freq_tau_s, "s");
    num("pseudorange_bias_sigma_m", p.pseudorange_bias_sigma_m, "m");
    num("pseudorange_noise_sigma_m", p.pseudorange_noise_sigma_m, "m");
    pos("pseudorange_noise_tau_s", p.pseudorange_noise_tau_s, "s");
    num("range_rate_noise_sigma_mps", p.range_rate_noise_sigma_mps, "m/s");
    pos("range_rate_noise_tau_s", p.range_rate_noise_tau_s, "s");
    MapReader f = g.Map("filter");
    const auto fpos = [&](const char* key, double& v, const char* unit) {
      v = f.Number(key, v, Range{0.0, 1e6, true, false, unit});
    };
    fpos("p_position_m", p.p_position_m, "m");
    fpos("p_velocity_mps", p.p_velocity_mps, "m/s");
    fpos("p_clock_bias_m", p.p_clock_bias_m, "m");
    fpos("p_clock_freq_mps", p.p_clock_freq_mps, "m/s");
    fpos("q_position_m", p.q_position_m, "m");
    // Zero allowed: with q_velocity_from_imu the IMU's budget is the velocity's process noise.
    p.q_velocity_mps = f.Number("q_velocity_mps", p.q_velocity_mps, Between(0, 1e6, "m/s"));
    fpos("q_clock_bias_m", p.q_clock_bias_m, "m");
    fpos("q_clock_freq_mps", p.q_clock_freq_mps, "m/s");
    // Zero allowed: with the error budget its multipath is the white part of the range error.
    p.r_pseudorange_m = f.Number("r_pseudorange_m", p.r_pseudorange_m, Between(0, 1e6, "m"));
    fpos("r_range_rate_mps", p.r_range_rate_mps, "m/s");
    fpos("clock_corr_time_s", p.clock_corr_time_s, "s");
    p.factor_p = f.Number("factor_p", p.factor_p, Range{-1.0, 100.0, true, false, ""});
    p.factor_q = f.Number("factor_q", p.factor_q, Range{-1.0, 100.0, true, false, ""});
    p.factor_r = f.Number("factor_r", p.factor_r, Range{-1.0, 100.0, true, false, ""});
    p.channel_error_states = f.Bool("channel_error_states", p.channel_error_states);
    p.accel_scale_state = f.Bool("accel_scale_state", p.accel_scale_state);
    p.tilt_states = f.Bool("tilt_states", p.tilt_states);
    const bool q_from_imu = f.Bool("q_velocity_from_imu", false);
    const bool p_from_ins = f.Bool("p_from_ins", false);
    f.Finish();
    // The filter's model of the IMU, from the INS's own error sigmas (docs/navigation.md).
    const gnc::InsParams& ins = n.ins;
    if (p.accel_scale_state) p.accel_scale_sigma = ins.accel.scale_factor.x();
    if (p_from_ins) {
      p.p_position_axes_m = ins.initial_position_sigma_m;
      p.p_velocity_axes_mps = ins.initial_velocity_sigma_mps;
    }
    if (p.tilt_states) {
      // The tilt starts with the INS's initial sigmas and grows by the gyros' errors: per
      // axis, a turn about one body axis meets that axis' scale factor and two of the
      // misalignments (the mean of each over the axes), and the bias acts all the time.
      const Eigen::Vector3d& sg = ins.gyro.scale_factor;
      const Eigen::Vector3d& mg = ins.gyro.misalignment_rad;
      p.tilt_sigma_rad = ins.initial_tilt_sigma_rad;
      p.q_tilt_per_angle = std::sqrt((sg.squaredNorm() / 3.0 + 2.0 * mg.squaredNorm() / 3.0) / 3.0);
      p.q_tilt_rate_radps = std::sqrt(ins.gyro.bias.squaredNorm() / 3.0);
    }
    if (q_from_imu) {
      // The velocity error the errors not carried grow per unit specific force, thrust along
      // body x: its variance over the three axes, per axis (scale sx unless it is a state,
      // misalignment about y and z, the tilt across the thrust: two thirds of its total).
      const Eigen::Vector3d& sf = ins.accel.scale_factor;
      const Eigen::Vector3d& ma = ins.accel.misalignment_rad;
      const double scale2 = p.accel_scale_state ? 0.0 : sf.x() * sf.x();
      // A tilt the filter carries is not noise.
      const double tilt2 =
          p.tilt_states ? 0.0 : 2.0 / 3.0 * ins.initial_tilt_sigma_rad.squaredNorm();
      const double k2 = (scale2 + ma.y() * ma.y() + ma.z() * ma.z() + tilt2) / 3.0;
      p.q_velocity_specific_force = std::sqrt(k2);
      p.q_velocity_bias_mps2 = std::sqrt(ins.accel.bias.squaredNorm() / 3.0);
    }
    g.Known({"error_budget"});
    if (g.Has("error_budget")) {
      ReadGpsErrorBudget(g.Map("error_budget"), p.budget, ini, earth, epoch_days);
    }
    if (p.enabled && n.ins.ideal) {
      g.Fail("enabled", "the GPS filter corrects the INS errors: set navigation.ins.mode: errors");
    }
    g.Finish();
  }
  {
    MapReader t = r.Map("star_tracker");
    auto& p = n.star_tracker;
    p.enabled = t.Bool("enabled", p.enabled);
    p.min_altitude_m = t.Number("min_altitude_m", p.min_altitude_m, Between(-1e4, 1e7, "m"));
    p.acquisition_time = ReadTaskTime(t, "acquisition_time_s", p.acquisition_time.Seconds(),
                                      Between(0, 1e5, "s"), run);
    p.update_period = ReadTaskTime(t, "update_period_s", p.update_period.Seconds(),
                                   Range{0.0, 1e4, true, false, "s"}, run);
    p.min_elevation_rad =
        t.Number("min_elevation_deg", gnc::StarTrackerParams::kDefaultMinElevationDeg,
                 Between(-90, 90, "deg")) *
        kDegToRad;
    p.bias_sigma_rad = t.Number("bias_sigma_rad", p.bias_sigma_rad, Between(0, 0.1, "rad"));
    p.noise_sigma_rad = t.Number("noise_sigma_rad", p.noise_sigma_rad, Between(0, 0.1, "rad"));
    p.noise_tau_s = t.Number("noise_tau_s", p.noise_tau_s, Range{0.0, 1e6, true, false, "s"});
    t.Known({"max_rate_degps"});
    if (t.Has("max_rate_degps")) {
      p.max_rate_radps =
          t.Number("max_rate_degps", 0.0, Range{0.0, 1e4, true, false, "deg/s"}) * kDegToRad;
    }
    p.availability = t.Number("availability", p.availability, Range{0.0, 1.0, true, false, ""});
    if (p.enabled && n.ins.ideal) {
      t.Fail("enabled", "the star tracker corrects the INS tilt: set navigation.ins.mode: errors");
    }
    t.Finish();
  }
  r.Finish();
}

// What an event (or the initial flight mode) sets; `stages` for validating stage numbers.
sim::EventAction ReadAction(MapReader& r, int stages, bool in_event) {
  sim::EventAction a;
  r.Known({"ignite_stage", "control", "normal_accel_cmd_g", "lateral_accel_cmd_g",
           "attitude_cmd_deg", "rcs_roll_moment_max_nm", "rcs_pitch_yaw_moment_max_nm",
           "rcs_dead_zone_deg", "rcs_hysteresis_deg", "rcs_lead_time_s"});
  if (in_event) r.Known({"separate_stage", "start_guidance", "start_kick_guidance", "end_run"});
  // Each key below is read only when given (r.Has): an unset one leaves the mode as it is, so
  // the defaults passed to the reader are never used and are no defaults.
  if (r.Has("rcs_dead_zone_deg")) {
    a.rcs_dead_zone_rad = r.Number("rcs_dead_zone_deg", 0.0, Between(0.0, 90.0, "deg")) * kDegToRad;
  }
  if (r.Has("rcs_hysteresis_deg")) {
    a.rcs_hysteresis_rad =
        r.Number("rcs_hysteresis_deg", 0.0, Between(0.0, 90.0, "deg")) * kDegToRad;
  }
  if (r.Has("rcs_lead_time_s")) {
    a.rcs_lead_time_s = r.Number("rcs_lead_time_s", 0.0, Between(0.0, 100.0, "s"));
  }
  if (in_event && r.Has("start_guidance")) a.start_guidance = r.Bool("start_guidance", false);
  if (in_event && r.Has("end_run")) a.end_run = r.Bool("end_run", false);
  if (in_event && r.Has("start_kick_guidance")) {
    a.start_kick_guidance = r.Bool("start_kick_guidance", false);
  }
  if (r.Has("ignite_stage")) {
    a.ignite_stage = static_cast<int>(r.Integer("ignite_stage", 1, 1, std::max(stages, 1)));
  }
  if (in_event && r.Has("separate_stage")) {
    if (a.ignite_stage) {
      r.Fail("separate_stage",
             "give either separate_stage or ignite_stage (which separates the spent stage too)");
    }
    a.separate_stage = static_cast<int>(r.Integer("separate_stage", 1, 1, std::max(stages - 1, 1)));
  }
  if (r.Has("control")) a.control = ReadControlMode(r, "control", "none");
  if (r.Has("normal_accel_cmd_g")) {
    a.normal_accel_cmd_mps2 =
        r.Number("normal_accel_cmd_g", 0.0, Between(-50, 50, "g")) * core::kG0;
  }
  if (r.Has("lateral_accel_cmd_g")) {
    a.lateral_accel_cmd_mps2 =
        r.Number("lateral_accel_cmd_g", 0.0, Between(-50, 50, "g")) * core::kG0;
  }
  if (r.Has("attitude_cmd_deg")) {
    a.attitude_cmd =
        ToEuler(r.Vector3("attitude_cmd_deg", Eigen::Vector3d::Zero(), Between(-360, 360, "deg")));
  }
  a.hold_current_attitude = r.Bool("hold_attitude", a.hold_current_attitude);
  if (a.hold_current_attitude && a.attitude_cmd) {
    r.Fail("hold_attitude", "give either hold_attitude or attitude_cmd_deg, not both");
  }
  if (r.Has("rcs_roll_moment_max_nm")) {
    a.rcs_roll_moment_max_nm = r.Number("rcs_roll_moment_max_nm", 0.0, Between(0, 1e8, "N m"));
  }
  if (r.Has("rcs_pitch_yaw_moment_max_nm")) {
    a.rcs_pitch_yaw_moment_max_nm =
        r.Number("rcs_pitch_yaw_moment_max_nm", 0.0, Between(0, 1e8, "N m"));
  }
  return a;
}

// The events as written (their attitude commands follow the launch heading in the mission step).
void ReadSequence(MapReader& top, sim::Scenario& s, const sim::MissionRequest& req) {
  const sim::EventAction& flight = req.flight;
  const bool g_has_kick = req.circular.has_value();
  const int stages = dynamics::StageCount(s.plant.vehicle);
  int last_stage = flight.ignite_stage.value_or(0);
  bool separated = false;  // last_stage dropped, its successor not yet lit
  for (MapReader& ev : top.MapList("sequence")) {
    sim::EventSpec spec;
    ev.Known({"name", "when", "set"});
    spec.name = ev.RequiredString("name");
    {
      if (!ev.Has("when")) ev.Fail("when", "missing required key 'when' (its condition)");
      MapReader w = ev.Map("when");
      int conditions = 0;
      // Read only when given: the defaults passed below are never used.
      if (w.Has("time_s")) {
        spec.kind = sim::ConditionKind::kTime;
        spec.value_s = w.Number("time_s", 0.0, Between(0.0, 1e7, "s"));
        ++conditions;
      }
      if (w.Has("after_previous_s")) {
        spec.kind = sim::ConditionKind::kAfterPrevious;
        spec.value_s = w.Number("after_previous_s", 0.0, Between(0.0, 1e7, "s"));
        ++conditions;
      }
      if (w.Has("burnout")) {
        spec.kind = sim::ConditionKind::kBurnout;
        if (!w.Bool("burnout", true)) w.Fail("burnout", "only 'burnout: true' is a condition");
        ++conditions;
      }
      if (w.Has("beco")) {
        spec.kind = sim::ConditionKind::kBeco;
        if (!w.Bool("beco", true)) w.Fail("beco", "only 'beco: true' is a condition");
        ++conditions;
      }
      if (w.Has("after_burnout_s")) {
        spec.kind = sim::ConditionKind::kAfterBurnout;
        spec.value_s = w.Number("after_burnout_s", 0.0, Between(0.0, 1e7, "s"));
        ++conditions;
      }
      if (w.Has("kick_ignition")) {
        spec.kind = sim::ConditionKind::kKickIgnition;
        if (!w.Bool("kick_ignition", true)) {
          w.Fail("kick_ignition", "only 'kick_ignition: true' is a condition");
        }
        if (!s.guidance.configured || !g_has_kick) {
          w.Fail("kick_ignition", "needs guidance.kick (an orbital mission)");
        }
        ++conditions;
      }
      w.Known(
          {"time_s", "after_previous_s", "burnout", "beco", "after_burnout_s", "kick_ignition"});
      w.Finish();
      if (conditions != 1) {
        ev.Fail("when",
                "expected exactly one condition: time_s, after_previous_s, burnout, "
                "after_burnout_s, beco or kick_ignition");
      }
    }
    MapReader set = ev.Map("set");
    spec.action = ReadAction(set, stages, true);
    set.Finish();
    if (spec.action.start_kick_guidance && !g_has_kick) {
      ev.Fail("set", "start_kick_guidance needs guidance.kick (an orbital mission)");
    }
    if ((spec.action.start_guidance ||
         spec.action.control == sim::FlightControl::kRcsThrustDirection) &&
        !s.guidance.configured) {
      ev.Fail("set", "needs a guidance section (target and stages)");
    }
    if (spec.action.separate_stage) {
      if (stages == 0) {
        ev.Fail("set", "separate_stage needs a vehicle with stages (vehicle.model: slv or daveml)");
      }
      if (*spec.action.separate_stage != last_stage || separated) {
        ev.Fail("set",
                fmt::format("stage {} cannot be separated: the active stage is {}{}",
                            *spec.action.separate_stage, separated ? last_stage + 1 : last_stage,
                            separated ? " (not yet lit)" : ""));
      }
      separated = true;
    }
    if (spec.action.ignite_stage) {
      if (stages == 0) {
        ev.Fail("set", "ignite_stage needs a vehicle with stages (vehicle.model: slv or daveml)");
      }
      if (*spec.action.ignite_stage <= last_stage) {
        ev.Fail("set", fmt::format("stage {} cannot be ignited after stage {}",
                                   *spec.action.ignite_stage, last_stage));
      }
      if (separated && *spec.action.ignite_stage != last_stage + 1) {
        ev.Fail("set", fmt::format("stage {} cannot be ignited: stage {} was separated, stage {} "
                                   "is the active one",
                                   *spec.action.ignite_stage, last_stage, last_stage + 1));
      }
      last_stage = *spec.action.ignite_stage;
      separated = false;
    }
    ev.Finish();
    s.sequence.push_back(std::move(spec));
  }
}

// The flight envelope the run is checked against (sim/envelope.hpp). A limit not given is
// left to the mission step: the SLV's defaults are its own (the deck's alplimx and alimitx) and
// docs/scenarios.md's; a model without stages is checked only against the limits given.
void ReadEnvelope(MapReader r, sim::EnvelopeLimits& e, sim::MissionRequest::Envelope& given) {
  r.Known({"alpha_limit_deg", "qbar_alpha_limit_kpa_deg", "load_limit_g", "body_rate_limit_degps",
           "axial_load_limit_g"});
  const auto limit = [&](const char* key, const Range& range) {
    std::optional<double> v;
    if (r.Has(key)) v = r.Number(key, 0.0, range);
    return v;
  };
  if (const auto v = limit("alpha_limit_deg", Range{0.0, 180.0, true, false, "deg"})) {
    given.alpha_total_max_rad = *v * kDegToRad;
  }
  e.alpha_qbar_threshold_pa =
      r.Number("alpha_limit_min_qbar_pa", e.alpha_qbar_threshold_pa, Between(0.0, 1e9, "Pa"));
  if (const auto v = limit("qbar_alpha_limit_kpa_deg", Range{0.0, 1e9, true, false, "kPa deg"})) {
    given.qbar_alpha_max_parad = *v * 1e3 * kDegToRad;
  }
  given.load_factor_max_g = limit("load_limit_g", Range{0.0, 1e4, true, false, "g"});
  // The axial load has no default: the deck has none, and no sourced figure for the SLV.
  e.axial_load_max_g = limit("axial_load_limit_g", Range{0.0, 1e4, true, false, "g"});
  if (const auto v = limit("body_rate_limit_degps", Range{0.0, 1e6, true, false, "deg/s"})) {
    given.body_rate_max_radps = *v * kDegToRad;
  }
  e.table_qbar_threshold_pa =
      r.Number("table_range_min_qbar_pa", e.table_qbar_threshold_pa, Between(0.0, 1e9, "Pa"));
  r.Finish();
}

// What the flight section sets at t = 0 (the mission step makes the initial mode of it).
sim::EventAction ReadFlight(MapReader r, const sim::Scenario& s) {
  // Only the SLV has stages, nozzle and RCS (vehicle.model: slv).
  const int stages = dynamics::StageCount(s.plant.vehicle);
  sim::EventAction a = ReadAction(r, stages, false);
  r.Finish();
  if (a.ignite_stage && stages == 0) {
    r.Fail("ignite_stage", "needs a vehicle with stages (vehicle.model: slv or daveml)");
  }
  if (a.control && *a.control != sim::FlightControl::kNone &&
      !std::holds_alternative<dynamics::SlvModel>(s.plant.vehicle)) {
    r.Fail("control", "flight control needs vehicle.model: slv");
  }
  return a;
}

// Writes a value the mission step set into the effective scenario, at its dotted key
// ("sequence[2].set.attitude_cmd_deg[0]").
void SetEffective(YAML::Node root, const std::string& key, double value) {
  YAML::Node node = root;
  std::size_t pos = 0;
  while (pos < key.size()) {
    const std::size_t end = key.find_first_of(".[", pos);
    const std::string name = key.substr(pos, end - pos);
    if (!name.empty()) node.reset(node[name]);
    if (end == std::string::npos) break;
    if (key[end] == '[') {
      const std::size_t close = key.find(']', end);
      node.reset(node[std::stoul(key.substr(end + 1, close - end - 1))]);
      pos = close + 1;
      if (pos < key.size() && key[pos] == '.') ++pos;
    } else {
      pos = end + 1;
    }
  }
  node = value;
}

// data_path: directories where data files are looked for after the scenario's folder, before
// ROCKET6_DATA_PATH and rocket6's data/. Read first: every file key uses it. The effective
// scenario lists them absolute, as it does the files.
void ReadDataPath(MapReader& top, ReaderContext& ctx, YAML::Node effective) {
  top.Known({"data_path"});
  if (!top.Has("data_path")) return;
  std::vector<std::string> dirs;
  YAML::Node listed(YAML::NodeType::Sequence);
  for (const auto& [given, where] : top.StringList("data_path", {})) {
    std::filesystem::path dir(given);
    if (dir.is_relative()) dir = std::filesystem::path(ctx.directory) / dir;
    std::error_code ec;
    if (!ctx.files_checked && !std::filesystem::is_directory(dir, ec)) {
      throw core::InputError(where, fmt::format("{}: not a directory (data_path lists the "
                                                "directories where data files are looked for)",
                                                dir.string()));
    }
    dirs.push_back(dir.string());
    listed.push_back(std::filesystem::absolute(dir).lexically_normal().string());
  }
  effective["data_path"] = listed;
  ctx.data_path.insert(ctx.data_path.begin(), dirs.begin(), dirs.end());
}

// Reads the whole scenario from its tree: the one schema, for a template's load and for each
// run sampled from it. With a run seed the run flies with it (shown in the effective
// configuration); without, with simulation.seed.
LoadedScenario ReadScenario(ReaderContext& ctx, const YAML::Node& root, DataFiles& files,
                            std::optional<uint64_t> run_seed,
                            const std::optional<sim::AscentDesignReport>& ascent_design,
                            bool design_ascent, const sim::GuidanceParams* nominal_guidance) {
  LoadedScenario out;
  out.effective = YAML::Node(YAML::NodeType::Map);
  sim::Scenario& s = out.scenario;
  MapReader top(ctx, root, "", out.effective);
  ReadDataPath(top, ctx, out.effective);
  s.name = top.RequiredString("name");
  s.description = top.String("description", "");
  ReadEarth(top.Map("earth"), s.plant.earth);
  ProfilePerturbation density_perturbation, wind_perturbation;
  ReadAtmosphere(top.Map("atmosphere"), s.plant, files, density_perturbation);
  ReadWind(top.Map("wind"), s.plant.wind, files, wind_perturbation);
  ReadRun(top.Map("simulation"), s.run);
  {
    MapReader record = top.Map("record");
    s.record.columns = record.StringList("columns", {"all"});
    if (s.record.columns.empty()) {
      record.Fail("columns", "expected at least one column or group ('all': every column)");
    }
    record.Finish();
  }
  // The smoothed wind is a first-order lag integrated with the step: a time constant below the
  // step makes the explicit integration diverge (1e14 m/s within a tenth of a second).
  if (s.plant.wind.smoothing_time_s > 0.0 && s.plant.wind.smoothing_time_s < s.run.step.Seconds()) {
    const YAML::Node wind = root["wind"];
    throw core::InputError(
        ctx.Locate(wind.IsMap() ? wind["smoothing_time_s"] : wind, "wind.smoothing_time_s"),
        fmt::format("{} s is shorter than simulation.step_s = {} s: the smoothing lag would not "
                    "be integrated stably (0 turns it off)",
                    s.plant.wind.smoothing_time_s, s.run.step.Seconds()));
  }
  if (run_seed) {
    s.run.seed = *run_seed;
    out.effective["simulation"]["seed"] = *run_seed;
  }
  // The profiles' perturbations are random processes of the run's seed, as its turbulence.
  PerturbDensity(s.plant.table_atmosphere.density_kgpm3, density_perturbation, s.run.seed);
  PerturbWind(s.plant.wind, wind_perturbation, s.run.seed);
  // Each section is read on its own: no value read depends on another section, what one gives
  // another is the mission step's. Sections read earlier only validate later ones (periods
  // against simulation.step_s, events against the vehicle's stages and the guidance section).
  sim::MissionRequest request;
  ReadInitial(top.RequiredMap("initial"), s.initial, request.heading);
  ReadVehicle(top.RequiredMap("vehicle"), s.plant, files, request);
  ReadTurbulence(top.Map("turbulence"), s.turbulence, s.run);
  ReadControl(top.Map("control"), s.control, s.run);
  ReadGuidance(top.Map("guidance"), s.guidance, s.run, s.plant.earth, request);
  request.compatibility = ReadCompatibility(top.Map("compatibility"), s);
  ReadNavigation(top.Map("navigation"), s.navigation, s.run, s.initial, s.plant.earth,
                 request.heading.epoch_days_j2000);
  ReadEnvelope(top.Map("envelope"), s.envelope, request.envelope);
  request.flight = ReadFlight(top.Map("flight"), s);
  ReadSequence(top, s, request);
  {
    // Keys drawn together: checked against the distributions once the template has found them.
    MapReader d = top.Map("dispersion");
    for (MapReader& c : d.MapList("correlations")) {
      const auto keys = c.StringList("keys", {});
      if (keys.size() != 2 || keys[0].first == keys[1].first) {
        c.Fail("keys",
               "expected two different dispersed keys, e.g. [vehicle.stages[0].gross_mass_kg, "
               "vehicle.stages[0].fuel_mass_kg]");
      }
      const double rho = c.RequiredNumber("coefficient", Range{-1.0, 1.0, true, true, ""});
      const core::InputLocation where = c.Where("keys");
      c.Finish();
      out.correlations.push_back({{keys[0].first, keys[1].first}, rho, where});
    }
    if (d.Choice("sampling", "random", {"random", "latin_hypercube"}) == "latin_hypercube") {
      out.latin_hypercube_strata = d.Integer("strata", 100, 2, 1'000'000);
    } else if (d.Has("strata")) {
      d.Fail("strata",
             "strata are the Latin hypercube's: set dispersion.sampling: latin_hypercube");
    }
    d.Finish();
    // The effective scenario holds every dispersed value as the number flown: how they were
    // drawn is no part of it (and its correlations would name keys no longer dispersed).
    out.effective.remove("dispersion");
  }
  top.Finish();
  request.ascent_design = ascent_design;
  request.design_ascent = design_ascent;
  if (nominal_guidance != nullptr && nominal_guidance->kick) {
    request.kick_design = nominal_guidance->kick;
    request.transfer_design = nominal_guidance->ltg.target;
  }
  sim::Mission mission = sim::ResolveMission(request, std::move(s));
  out.scenario = std::move(mission.scenario);
  // The effective scenario shows what the mission step set, as flown.
  for (const sim::MissionChange& c : mission.changes) SetEffective(out.effective, c.key, c.value);
  out.known_keys = std::move(ctx.known_keys);
  out.key_specs = std::move(ctx.key_specs);
  return out;
}

// Whether `key` (a dotted path) is `path` or inside it.
bool Within(const std::string& key, const std::string& path) {
  return key == path || (key.size() > path.size() && key.compare(0, path.size(), path) == 0 &&
                         (key[path.size()] == '.' || key[path.size()] == '['));
}

// A target has two forms: its apsides, or the radius, speed and angle at insertion. A
// `--set guidance.target.K=V` of one form over a file whose target has the other replaces
// the file's keys of that form (removed from `root` before the override is applied), so that
// it reads as a new target rather than a contradiction; returns the note that says so.
// Keys of the other form that an earlier --set gave (`set`) stay: both forms given on the
// command line, as both in the file, are refused by the reader.
std::optional<std::string> ReplaceTargetForm(YAML::Node& root, const std::string& override,
                                             const std::map<std::string, std::string>& set) {
  static const std::vector<std::string> kApsides = {"perigee_altitude_m", "apogee_altitude_m",
                                                    "insertion_altitude_m"};
  static const std::vector<std::string> kState = {"radius_m", "inertial_speed_mps",
                                                  "flight_path_angle_deg"};
  const std::string prefix = "guidance.target.";
  const std::size_t eq = override.find('=');
  if (eq == std::string::npos || override.compare(0, prefix.size(), prefix) != 0) {
    return std::nullopt;
  }
  const std::string key = override.substr(prefix.size(), eq - prefix.size());
  const auto in = [&](const std::vector<std::string>& form) {
    return std::find(form.begin(), form.end(), key) != form.end();
  };
  if (!in(kApsides) && !in(kState)) return std::nullopt;
  const std::vector<std::string>& other = in(kApsides) ? kState : kApsides;
  // Const look-ups: operator[] of a non-const node would add the keys it looks for.
  const YAML::Node& croot = root;
  // IsDefined first: a const look-up of a missing key gives an invalid node.
  const auto map = [](const YAML::Node& n) { return n.IsDefined() && n.IsMap(); };
  if (!map(croot) || !map(croot["guidance"]) || !map(croot["guidance"]["target"])) {
    return std::nullopt;
  }
  YAML::Node target = root["guidance"]["target"];
  const YAML::Node& ctarget = target;
  std::vector<std::string> removed;
  for (const std::string& k : other) {
    if (!ctarget[k].IsDefined()) continue;
    for (const auto& [path, origin] : set) {
      if (Within(prefix + k, path)) return std::nullopt;
    }
    removed.push_back(k);
  }
  if (removed.empty()) return std::nullopt;
  for (const std::string& k : removed) target.remove(k);
  return fmt::format("--set {}{} replaces the file's {}", prefix, key, fmt::join(removed, ", "));
}

// A distribution given by --set without its mean ('KEY={gauss: {sigma: 2}}', likewise
// gauss_pct and uniform_pct) is centred on the value it replaces: the file's number, or the
// mean of the file's distribution. Without one (a key the file does not give) the reader
// asks for the mean as in a file.
void CentreOnReplaced(const YAML::Node& before, YAML::Node& value) {
  if (!before.IsDefined() || !value.IsMap() || value.size() != 1 ||
      !value.begin()->first.IsScalar()) {
    return;
  }
  const std::string kind = value.begin()->first.Scalar();
  if (kind != "gauss" && kind != "gauss_pct" && kind != "uniform_pct") return;
  YAML::Node params = value.begin()->second;
  const YAML::Node& cparams = params;
  if (!params.IsMap() || cparams["mean"].IsDefined()) return;
  if (before.IsScalar()) {
    params["mean"] = YAML::Clone(before);
  } else if (before.IsMap() && before.size() == 1 && before.begin()->second.IsMap()) {
    const YAML::Node& mean = static_cast<const YAML::Node&>(before.begin()->second)["mean"];
    if (mean.IsDefined() && mean.IsScalar()) params["mean"] = YAML::Clone(mean);
  }
}

}  // namespace

ScenarioTemplate ScenarioTemplate::FromText(const std::string& text, const std::string& file,
                                            const std::string& directory,
                                            const std::vector<std::string>& overrides,
                                            const TemplateOptions& options) {
  ScenarioTemplate t;
  t.design_ascent_ = options.design_ascent;
  t.file_ = file;
  t.directory_ = directory;
  t.data_path_ = DefaultDataPath(options.data_dir);
  t.files_ = DataFiles(options.tables);
  ReaderContext ctx = t.Context();
  t.root_ = config::ParseScenarioText(text, file);
  for (const std::string& o : overrides) {
    if (auto note = ReplaceTargetForm(t.root_, o, ctx.overrides)) t.notes_.push_back(*note);
    config::ApplyOverrides(t.root_, {o}, ctx, CentreOnReplaced);
  }
  t.overrides_ = ctx.overrides;
  DispersionFinder finder;
  ctx.numbers = &finder;
  t.nominal_ =
      ReadScenario(ctx, t.root_, t.files_, std::nullopt, std::nullopt, t.design_ascent_, nullptr);
  t.found_files_ = ctx.found_files;
  t.dispersions_ = finder.found();
  t.correlated_ = CorrelateDraws(t.dispersions_, t.nominal_.correlations);
  for (const Dispersion& d : t.dispersions_) {
    t.nominal_.dispersed.push_back({d.key, d.distribution.Mean()});
  }
  return t;
}

ScenarioTemplate ScenarioTemplate::FromFile(const std::string& file,
                                            const std::vector<std::string>& overrides,
                                            const TemplateOptions& options) {
  return FromText(config::ReadUserFile(file, "scenario file", config::kMaxScenarioFileBytes), file,
                  std::filesystem::path(file).parent_path().string(), overrides, options);
}

ReaderContext ScenarioTemplate::Context() const {
  ReaderContext ctx;
  ctx.file = file_;
  ctx.directory = directory_;
  ctx.data_path = data_path_;
  ctx.found_files = found_files_;
  ctx.overrides = overrides_;
  return ctx;
}

LoadedScenario ScenarioTemplate::Sample(std::optional<uint64_t> run_seed) const {
  if (!run_seed) return nominal_;
  if (latin_hypercube_strata() > 0 && !dispersions_.empty()) {
    throw core::InputError(
        {file_, 0, 0, "dispersion.sampling"},
        "a Latin hypercube run is drawn by its index in the campaign: give --mc-run K (and "
        "--seed S), or replay it with 'rocket6 replay CAMPAIGN_DIR K'");
  }
  return Draw(*run_seed, nullptr);
}

LoadedScenario ScenarioTemplate::SampleRun(uint64_t master_seed, int64_t index) const {
  const uint64_t run_seed = core::MixSeed(master_seed, static_cast<uint64_t>(index));
  if (latin_hypercube_strata() == 0) return Draw(run_seed, nullptr);
  const LatinHypercube lhs{master_seed, index, latin_hypercube_strata()};
  return Draw(run_seed, &lhs);
}

LoadedScenario ScenarioTemplate::Draw(uint64_t run_seed_value, const LatinHypercube* lhs) const {
  const std::optional<uint64_t> run_seed = run_seed_value;
  const std::vector<DispersedValue> draws =
      DrawDispersions(dispersions_, *run_seed, correlated_, lhs);
  DrawnValues values(dispersions_, draws, *run_seed);
  ReaderContext ctx = Context();
  ctx.numbers = &values;
  ctx.files_checked = true;      // the template's load checked and read them: no file is opened
  ctx.record_key_specs = false;  // the template's reading recorded them (rocket6 keys reads those)
  DataFiles files = files_;
  LoadedScenario out;
  {
    // yaml-cpp's nodes are not safe to read from several threads at once.
    const std::lock_guard lock(*tree_mutex_);
    // A dispersed run flies the nominal's ascent design, as a vehicle flies its pre-flight one.
    out = ReadScenario(ctx, root_, files, run_seed, nominal_.scenario.ascent_design, design_ascent_,
                       &nominal_.scenario.guidance);
  }
  out.dispersed = draws;
  return out;
}

LoadedScenario LoadScenario(const std::string& file, const std::vector<std::string>& overrides,
                            const LoadOptions& options) {
  TemplateOptions load;
  load.design_ascent = options.design_ascent;
  return ScenarioTemplate::FromFile(file, overrides, load).Sample(options.run_seed);
}

std::vector<std::string> DefaultDataPath(const std::string& data_dir) {
  std::vector<std::string> dirs;
  // Read once per scenario load (the template keeps it), never by a run.
  if (const char* env = std::getenv("ROCKET6_DATA_PATH"); env != nullptr) {
    const std::string text(env);
    std::size_t begin = 0;
    while (begin <= text.size()) {
      const std::size_t end = std::min(text.find(':', begin), text.size());
      if (end > begin) dirs.push_back(text.substr(begin, end - begin));
      begin = end + 1;
    }
  }
  dirs.emplace_back(data_dir.empty() ? std::string(ROCKET6_DATA_DIR) : data_dir);
  return dirs;
}

std::optional<UtcTime> ParseUtc(std::string_view text, std::string* why) {
  // Digits where digits belong, read by hand: sscanf would take "-1" for an hour, "1e1" for
  // seconds and "2023-02-29" for March 1 once converted.
  const auto digits = [&](std::size_t at, std::size_t n, int& v) {
    if (at + n > text.size()) return false;
    v = 0;
    for (std::size_t i = at; i < at + n; ++i) {
      if (text[i] < '0' || text[i] > '9') return false;
      v = 10 * v + (text[i] - '0');
    }
    return true;
  };
  const auto is = [&](std::size_t at, char c) { return at < text.size() && text[at] == c; };
  UtcTime t;
  int sec = 0;
  if (!digits(0, 4, t.year) || !is(4, '-') || !digits(5, 2, t.month) || !is(7, '-') ||
      !digits(8, 2, t.day) || !is(10, 'T') || !digits(11, 2, t.hour) || !is(13, ':') ||
      !digits(14, 2, t.minute) || !is(16, ':') || !digits(17, 2, sec)) {
    return std::nullopt;
  }
  std::size_t at = 19;
  double fraction = 0.0, scale = 0.1;
  if (is(at, '.')) {
    ++at;
    const std::size_t first = at;
    for (; at < text.size() && text[at] >= '0' && text[at] <= '9'; ++at, scale *= 0.1) {
      fraction += scale * (text[at] - '0');
    }
    if (at == first) return std::nullopt;
  }
  if (!is(at, 'Z') || at + 1 != text.size()) return std::nullopt;
  const auto out_of_range = [&](std::string reason) -> std::optional<UtcTime> {
    if (why != nullptr) *why = std::move(reason);
    return std::nullopt;
  };
  if (t.year < 1900 || t.year > 2100 || t.month < 1 || t.month > 12) return std::nullopt;
  const bool leap = (t.year % 4 == 0 && t.year % 100 != 0) || t.year % 400 == 0;
  constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  constexpr const char* kMonths[] = {"January",   "February", "March",    "April",
                                     "May",       "June",     "July",     "August",
                                     "September", "October",  "November", "December"};
  const int days = kDays[t.month - 1] + (t.month == 2 && leap ? 1 : 0);
  if (t.day < 1 || t.day > days) {
    return out_of_range(fmt::format("{} {} has days 1 to {}", kMonths[t.month - 1], t.year, days));
  }
  if (t.hour > 23) return out_of_range("expected hours 00 to 23");
  if (t.minute > 59) return out_of_range("expected minutes 00 to 59");
  if (sec > 60) return out_of_range("expected seconds below 61 (60 for a leap second)");
  t.second = sec + fraction;
  return t;
}

std::string EmitYaml(const YAML::Node& node) {
  YAML::Emitter em;
  em.SetDoublePrecision(17);
  em << node;
  return std::string(em.c_str()) + "\n";
}

}  // namespace rocket6::scenario
