#include "sim/mission.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/constants.hpp"
#include "frames/geodetic.hpp"
#include "sim/ascent_design.hpp"
#include "sim/kick.hpp"

namespace rocket6::sim {
namespace {

using core::kDegToRad;
using core::kRadToDeg;

// Agreement of two headings (a reloaded effective scenario repeats them in text), modulo a
// turn: psi_deg -83 and a launch azimuth of 277 deg are one heading.
bool SameHeading(double a_rad, double b_rad) {
  const double d = std::remainder(a_rad - b_rad, 2.0 * core::kPi);
  return std::abs(d) < 1e-9;
}

// The launch heading as resolved: the flown psi, and how far it moved from the written one.
struct Heading {
  bool psi_given = false;
  double written_psi_rad = 0.0;
  double shift_rad = 0.0;  ///< flown heading minus the written psi_deg
  // The heading psi_rad of an attitude command: it follows the launch heading when it repeats
  // the written one (it was derived from it).
  double Follow(double psi_rad) const {
    return psi_given && SameHeading(psi_rad, written_psi_rad) ? psi_rad + shift_rad : psi_rad;
  }
};

// The target from its apsides, and the refusal of one below the surface everywhere.
void ResolveTarget(const MissionRequest& req, const frames::EarthParams& earth, gnc::LtgParams& l) {
  if (req.apsides) {
    const double a = earth.semi_major_axis_m;
    const auto& x = *req.apsides;
    const gnc::ApsidesPoint pt =
        gnc::PointOnOrbit(a + x.perigee_altitude_m, a + x.apogee_altitude_m,
                          a + x.insertion_altitude_m, earth.gm_m3ps2);
    l.target = {pt.radius_m, pt.speed_mps, pt.flight_path_angle_rad};
  }
  // A target radius below the semi-minor axis is below the Earth's surface everywhere: no
  // ascent reaches it, so it is refused before flight.
  const double b_m = earth.semi_major_axis_m * (1.0 - earth.flattening);
  if (l.target.radius_m < b_m) {
    throw core::InputError(req.target_at,
                           fmt::format("{} m is below the Earth's surface (its smallest radius, "
                                       "the semi-minor axis, is {:.1f} m): no ascent reaches it",
                                       l.target.radius_m, b_m));
  }
}

// An orbital mission: the transfer the kick circularises, as the ascent's target, and the kick's
// guidance (sim/kick.hpp), for the last stage as it flies (the payload and its thrust scale).
void ResolveKick(const MissionRequest& req, Scenario& s) {
  if (req.kick_design) {
    s.guidance.ltg.target = req.transfer_design;
    s.guidance.kick = req.kick_design;
    return;
  }
  const MissionRequest::Circular& c = *req.circular;
  const auto* slv = std::get_if<dynamics::SlvModel>(&s.plant.vehicle);
  if (slv == nullptr || slv->params.stages.size() < 2) {
    throw core::InputError(c.at,
                           "needs vehicle.model: slv with a kick stage (the last of two "
                           "or more stages)");
  }
  if (s.guidance.ltg.stages.size() + 1 > slv->params.stages.size()) {
    throw core::InputError(
        req.guided_stages_at,
        fmt::format("{} guided stages and the kick, but the vehicle has {} stages",
                    s.guidance.ltg.stages.size(), slv->params.stages.size()));
  }
  vehicle::StageParams kick = slv->params.stages.back();
  kick.gross_mass_kg += req.payload_mass_kg;
  const std::size_t last = slv->params.stages.size() - 1;
  if (last < req.thrust_scales.size()) kick.fuel_flow_kgps *= req.thrust_scales[last];
  const double a = s.plant.earth.semi_major_axis_m;
  KickRequest kr;
  kr.circular_radius_m = a + c.altitude_m;
  kr.insertion_radius_m = a + c.insertion_altitude_m;
  kr.reserve_mps = c.reserve_mps;
  kr.max_insertion_fpa_rad = c.max_insertion_fpa_rad;
  kr.cutoff_lead_s = c.cutoff_lead_s;
  KickDesign d = DesignKick(kr, kick, slv->params.sea_level_pressure_pa, s.guidance.ltg,
                            s.plant.earth.gm_m3ps2, c.at);
  s.guidance.ltg.target = d.transfer;
  s.guidance.kick = std::move(d.kick);
}

// initial.launch_azimuth_deg against the written psi_deg.
void ResolveAzimuth(const MissionRequest::Heading& h, Heading& heading, double& psi_rad) {
  if (!h.azimuth_rad) return;
  const double az = *h.azimuth_rad;
  if (heading.psi_given && h.psi_from_set == h.azimuth_from_set &&
      !SameHeading(az, heading.written_psi_rad)) {
    throw core::InputError(
        h.azimuth_at,
        fmt::format("{:g} deg contradicts initial.psi_deg = {:g} deg given beside it (give "
                    "one; --set initial.launch_azimuth_deg supersedes the file's psi_deg)",
                    az / kDegToRad, heading.written_psi_rad / kDegToRad));
  }
  // A psi_deg given by --set supersedes an azimuth written in the file.
  if (!(h.psi_from_set && !h.azimuth_from_set)) {
    psi_rad = az;
    heading.shift_rad = az - heading.written_psi_rad;
  }
}

// The plane to be met, and the launch azimuth it asks for over the rotating Earth.
void ResolvePlane(const MissionRequest& req, Scenario& s, Heading& heading) {
  const MissionRequest::Plane& p = *req.plane;
  gnc::OrbitPlaneTarget plane;
  plane.inclination_rad = p.inclination_rad;
  plane.direction = p.direction;
  const auto& earth = s.plant.earth;
  const Eigen::Vector3d r_site_E =
      frames::GeodeticToEcef({s.initial.lat_rad, s.initial.lon_rad, s.initial.alt_m}, earth);
  const double lat_gc = std::asin(r_site_E.z() / r_site_E.norm());
  if (!gnc::PlaneReachable(lat_gc, plane.inclination_rad)) {
    throw core::InputError(
        p.inclination_at,
        // Shortest round-trip digits for the inclination, and enough for the bounds that the
        // refused value is visibly outside them (34.5 against 34.500 would read as a
        // contradiction).
        fmt::format("{} deg is not reachable from the launch site: no plane of it passes "
                    "over geocentric latitude {:.6f} deg (inclinations from {:.6f} to {:.6f} "
                    "deg do)",
                    plane.inclination_rad / kDegToRad, lat_gc / kDegToRad,
                    std::abs(lat_gc) / kDegToRad, 180.0 - std::abs(lat_gc) / kDegToRad));
  }
  const auto& epoch = req.heading.epoch_days_j2000;
  if (epoch) plane.sidereal_angle_at_liftoff_rad = gnc::GreenwichMeanSiderealTime(*epoch);
  if (p.node_right_ascension_rad) {
    if (!epoch) {
      throw core::InputError(p.node_at,
                             "needs initial.epoch_utc (the launch epoch places the node)");
    }
    // Right ascension of the node, less Greenwich's at lift-off: I is Earth-fixed at t = 0.
    const double raan = *p.node_right_ascension_rad;
    plane.node_right_ascension_rad = raan;
    plane.normal_I = gnc::PlaneNormalFromNode(plane.inclination_rad,
                                              raan - *plane.sidereal_angle_at_liftoff_rad);
  }
  if (req.heading.azimuth_rad) {
    throw core::InputError(p.inclination_at,
                           "initial.launch_azimuth_deg is given too: the inclination sets the "
                           "launch azimuth (give one of them)");
  }
  auto& l = s.guidance.ltg;
  const double az =
      gnc::LaunchAzimuthOverRotatingEarth(lat_gc, r_site_E.norm(), plane.inclination_rad,
                                          plane.direction, l.target.speed_mps, earth.omega_radps);
  // A psi_deg by --set beside an inclination in the file, or beside it by --set, is a second
  // heading: refused unless it agrees (as in a reloaded effective scenario).
  if (heading.psi_given && (req.heading.psi_from_set || !p.from_set) &&
      !SameHeading(az, heading.written_psi_rad)) {
    throw core::InputError(
        p.inclination_at,
        fmt::format("asks for the launch azimuth {:.6f} deg, but initial.psi_deg = {:g} deg is "
                    "given beside it (leave psi_deg out, or --set the inclination)",
                    az / kDegToRad, heading.written_psi_rad / kDegToRad));
  }
  s.initial.euler_BD.psi_rad = az;
  heading.shift_rad = az - heading.written_psi_rad;
  l.plane = plane;
}

// The payload and the thrust scales, given for the stack: in each stage's gross mass and flow
// (the flow scaled with the fuel and Isp kept, so the burn shortens as the thrust grows and the
// impulse stays), and in what guidance expects of its stages (the stack's last ones): the
// characteristic time m0 / flow, and with the flow scaled by k the burn fuel / flow, so each
// burn-out epoch moves by the burns' changes so far (a sequence staging on burn-out,
// `after_burnout_s`, follows them).
void ResolvePayloadAndThrust(const MissionRequest& req, Scenario& s) {
  auto* slv = std::get_if<dynamics::SlvModel>(&s.plant.vehicle);
  if (slv == nullptr) return;
  auto& stages = slv->params.stages;
  for (std::size_t k = 0; k < stages.size(); ++k) {
    stages[k].gross_mass_kg += req.payload_mass_kg;
    if (k < req.thrust_scales.size()) stages[k].fuel_flow_kgps *= req.thrust_scales[k];
  }
  if (!s.guidance.configured || (req.payload_mass_kg <= 0.0 && req.thrust_scales.empty())) return;
  auto& guided = s.guidance.ltg.stages;
  if (guided.size() > stages.size()) {
    throw core::InputError(
        req.guided_stages_at,
        fmt::format("{} guided stages, but the vehicle has {}", guided.size(), stages.size()));
  }
  double epoch_shift_s = 0.0;
  const auto first =
      static_cast<std::size_t>(FirstGuidedStage(static_cast<int>(stages.size()), s.guidance));
  for (std::size_t j = 0; j < guided.size(); ++j) {
    const std::size_t k = first + j;
    const auto& v = stages[k];
    const double scale = k < req.thrust_scales.size() ? req.thrust_scales[k] : 1.0;
    guided[j].characteristic_time_s =
        guided[j].characteristic_time_s / scale + req.payload_mass_kg / v.fuel_flow_kgps;
    epoch_shift_s += v.BurnTime() * (1.0 - scale);
    guided[j].burnout_epoch_s += epoch_shift_s;
  }
}

// The guided stages' burn times not given (guidance.stages[].burn_time_s), from the SLV's
// stages as they fly (after the payload and thrust scales): fuel / flow, so that LTG's stage
// model coasts where the vehicle does (stage 2 burns 50.51 s of its 51.5 s interval). Not
// under ltg_coast_as_burn, the original's model, which has no burn times (deviation 38). The
// guided stages are the stack's last ones; the last one's burn time is written for the reader,
// LTG does not use it (it asks the last stage for what is left).
void ResolveGuidedBurnTimes(const MissionRequest& req, Scenario& s,
                            std::vector<MissionChange>& changes) {
  const auto* slv = std::get_if<dynamics::SlvModel>(&s.plant.vehicle);
  if (slv == nullptr || !s.guidance.configured || s.guidance.ltg.ltg_coast_as_burn) return;
  const auto& stages = slv->params.stages;
  auto& guided = s.guidance.ltg.stages;
  if (guided.size() > stages.size()) {
    throw core::InputError(
        req.guided_stages_at,
        fmt::format("{} guided stages, but the vehicle has {}", guided.size(), stages.size()));
  }
  const auto first =
      static_cast<std::size_t>(FirstGuidedStage(static_cast<int>(stages.size()), s.guidance));
  for (std::size_t j = 0; j < guided.size(); ++j) {
    if (guided[j].burn_time_s > 0.0) continue;  // given: flown as written
    const auto& v = stages[first + j];
    guided[j].burn_time_s = v.BurnTime();
    changes.push_back({fmt::format("guidance.stages[{}].burn_time_s", j), guided[j].burn_time_s});
  }
}

// The limits not given take the vehicle's: the SLV is checked against every limit (its alpha
// and load limits the deck's alplimx and alimitx, the others docs/scenarios.md's defaults); a
// model without stages (the NESC rigid bodies, a tumbling brick among them) only against the
// limits given.
void ResolveEnvelope(const MissionRequest& req, Scenario& s, std::vector<MissionChange>& changes) {
  EnvelopeLimits& e = s.envelope;
  const auto& given = req.envelope;
  if (given.alpha_total_max_rad) e.alpha_total_max_rad = *given.alpha_total_max_rad;
  if (given.qbar_alpha_max_parad) e.qbar_alpha_max_parad = *given.qbar_alpha_max_parad;
  if (given.load_factor_max_g) e.load_factor_max_g = *given.load_factor_max_g;
  if (given.body_rate_max_radps) e.body_rate_max_radps = *given.body_rate_max_radps;
  const auto* slv = std::get_if<dynamics::SlvModel>(&s.plant.vehicle);
  if (slv == nullptr) return;
  // Each default passes through its key's unit, as a value written there would.
  if (!given.alpha_total_max_rad) {
    const double deg = slv->params.alpha_limit_rad * kRadToDeg;
    e.alpha_total_max_rad = deg * kDegToRad;
    changes.push_back({"envelope.alpha_limit_deg", deg});
  }
  if (!given.qbar_alpha_max_parad) {
    constexpr double kDefaultKpaDeg = 1000.0;
    e.qbar_alpha_max_parad = kDefaultKpaDeg * 1e3 * kDegToRad;
    changes.push_back({"envelope.qbar_alpha_limit_kpa_deg", kDefaultKpaDeg});
  }
  if (!given.load_factor_max_g) {
    e.load_factor_max_g = slv->params.load_limit_g;
    changes.push_back({"envelope.load_limit_g", slv->params.load_limit_g});
  }
  if (!given.body_rate_max_radps) {
    constexpr double kDefaultDegps = 30.0;
    e.body_rate_max_radps = kDefaultDegps * kDegToRad;
    changes.push_back({"envelope.body_rate_limit_degps", kDefaultDegps});
  }
  for (const auto& st : slv->params.stages) {
    const auto& alpha = st.aero.cn0.x2();
    const auto& mach = st.aero.cn0.x1();
    e.aero_range_by_stage.push_back(
        {alpha.front() * kDegToRad, alpha.back() * kDegToRad, mach.front(), mach.back()});
  }
}

// The mode at t = 0: the control's RCS settings, the initial attitude held, then what the
// flight section sets (its attitude command following the launch heading).
void ResolveInitialMode(const MissionRequest& req, const Heading& heading, Scenario& s,
                        std::vector<MissionChange>& changes) {
  FlightMode& m = s.initial_mode;
  m.rcs_trigger = s.control.rcs_trigger;
  m.rcs_lead_time_s = s.control.rcs_lead_time_s;
  m.attitude_cmd = s.initial.euler_BD;
  EventAction a = req.flight;
  if (a.attitude_cmd) {
    const double psi = heading.Follow(a.attitude_cmd->psi_rad);
    if (psi != a.attitude_cmd->psi_rad) {
      a.attitude_cmd->psi_rad = psi;
      changes.push_back({"flight.attitude_cmd_deg[0]", psi / kDegToRad});
    }
  }
  ApplyToMode(a, s.plant.vehicle, m);
}

}  // namespace

Mission ResolveMission(const MissionRequest& req, Scenario read) {
  Mission out;
  out.scenario = std::move(read);
  Scenario& s = out.scenario;
  std::vector<MissionChange>& changes = out.changes;
  if (s.guidance.configured) {
    s.guidance.ltg.gm_m3ps2 = s.plant.earth.gm_m3ps2;
    if (req.circular) ResolveKick(req, s);
    ResolveTarget(req, s.plant.earth, s.guidance.ltg);
  }
  Heading heading;
  heading.psi_given = req.heading.psi_rad.has_value();
  heading.written_psi_rad = s.initial.euler_BD.psi_rad;
  ResolveAzimuth(req.heading, heading, s.initial.euler_BD.psi_rad);
  if (s.guidance.configured && req.plane) ResolvePlane(req, s, heading);
  // The kick meets the plane the ascent was aimed at.
  if (s.guidance.kick) s.guidance.kick->ltg.plane = s.guidance.ltg.plane;
  if (s.initial.euler_BD.psi_rad != heading.written_psi_rad) {
    changes.push_back({"initial.psi_deg", s.initial.euler_BD.psi_rad / kDegToRad});
  }
  ResolvePayloadAndThrust(req, s);
  ApplyCompatibility(req.compatibility, s);
  ResolveGuidedBurnTimes(req, s, changes);
  ResolveEnvelope(req, s, changes);
  ResolveInitialMode(req, heading, s, changes);
  for (std::size_t i = 0; i < s.sequence.size(); ++i) {
    auto& cmd = s.sequence[i].action.attitude_cmd;
    if (!cmd) continue;
    const double psi = heading.Follow(cmd->psi_rad);
    if (psi == cmd->psi_rad) continue;
    cmd->psi_rad = psi;
    changes.push_back({fmt::format("sequence[{}].set.attitude_cmd_deg[0]", i), psi / kDegToRad});
  }
  // The gravity turn's kick pitch (and with optimise, its start and rate and the staging
  // coasts): the nominal's design, or one made now on this scenario.
  if (req.design_ascent && s.guidance.configured && NeedsGravityTurnDesign(s)) {
    AscentDesignReport design;
    if (req.ascent_design) {
      design = *req.ascent_design;
    } else {
      design = DesignGravityTurn(s);
      if (s.control.gravity_turn.optimise) design = OptimiseAscent(s, design);
    }
    ApplyDesignPoint(DesignPointOf(design), s);
    changes.push_back({"control.gravity_turn.kick_pitch_deg", design.kick_pitch_rad / kDegToRad});
    if (const auto& o = design.optimised) {
      changes.push_back({"control.gravity_turn.kick_start_s", o->kick_start_s});
      changes.push_back({"control.gravity_turn.kick_rate_degps", o->kick_rate_radps / kDegToRad});
      for (const auto& c : o->coasts) {
        for (std::size_t k = 0; k < c.events.size(); ++k) {
          const std::size_t i = c.events[k];
          const bool after_burnout = s.sequence[i].kind == ConditionKind::kAfterBurnout;
          changes.push_back({fmt::format("sequence[{}].when.{}", i,
                                         after_burnout ? "after_burnout_s" : "after_previous_s"),
                             c.delays_s[k]});
        }
      }
    }
    if (!design.converged) {
      s.preflight_warnings.push_back("ascent design: " + design.note);
    }
    s.ascent_design = std::move(design);
  }
  // A target the stack is not estimated to reach is said before the flight.
  out.feasibility = EstimateFeasibility(s);
  if (std::string w = FeasibilityWarning(out.feasibility); !w.empty()) {
    s.preflight_warnings.push_back(std::move(w));
  }
  return out;
}

}  // namespace rocket6::sim
