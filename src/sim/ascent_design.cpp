#include "sim/ascent_design.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <thread>
#include <vector>

#include "core/constants.hpp"
#include "sim/vehicle_sim.hpp"

namespace rocket6::sim {
namespace {

using core::kDegToRad;

// The pre-flight flights' setting: 5 ms Heun, the fast setting of docs/performance.md, whose
// ideal insertion agrees with 1 ms RK4 to 0.04 m (docs/deviations.md 33).
constexpr int64_t kDesignStepUs = 5000;
// A design flight that has not reached stage-2 ignition by then never will.
constexpr double kDesignFlightLimitS = 1000.0;

// What one design flight found: at stage-2 ignition, when guidance first steers, and at its
// end.
struct Probe {
  bool staged = false;  ///< guidance steered before the flight ended
  double steer_angle_rad = 0.0;
  double qbar_pa = 0.0;
  EnvelopeReport stage1;  ///< the envelope up to guidance's first command
  std::optional<double> zero_lift_time_s;
  /// Cut off inside the default guidance.tolerance.
  bool inserted = false;
  /// How far the flight went beyond the design's structural and rate limits (the larger
  /// ratio of peak to limit, less one; 0 inside them).
  double excess = 0.0;
  double fuel_left_kg = 0.0;
  /// The miss in units of the tolerances (the largest ratio), at cut-off or at the last stage's
  /// burn-out; infinite when the flight ended otherwise.
  double miss = std::numeric_limits<double>::infinity();
};

// The nominal scenario as the design flies it: the kick pitch given, the navigation ideal, no
// turbulence (its draws are not known before flight), at the fast setting when the scenario's
// periods allow it.
Scenario DesignScenario(const Scenario& base, double kick_pitch_rad) {
  Scenario s = base;
  s.control.gravity_turn.kick_pitch_rad = kick_pitch_rad;
  s.turbulence.model = TurbulenceModel::kNone;
  s.navigation = NavigationParams{};
  s.preflight_warnings.clear();
  if (s.guidance.kick) {
    // An orbital mission's design ends at the ascent's cut-off on the transfer orbit: the
    // kick's coast and burn do not depend on the kick pitch, its merit is the ascent's fuel.
    for (std::size_t i = 0; i < s.sequence.size(); ++i) {
      if (s.sequence[i].kind != ConditionKind::kBeco) continue;
      s.sequence[i].action = EventAction{};
      s.sequence[i].action.end_run = true;
      s.sequence.resize(i + 1);
      break;
    }
  }
  const core::SimTime fast = core::SimTime::FromMicroseconds(kDesignStepUs);
  if (s.run.step < fast && s.control.period == s.run.step && s.guidance.period.us % fast.us == 0) {
    s.run.step = fast;
    s.control.period = fast;
    s.run.integrator = dynamics::Integrator::kHeun;
  }
  return s;
}

double MissRatio(const Insertion& in, const GuidanceParams::Tolerance& tol) {
  return std::max({std::abs(in.radius_error_m) / tol.radius_m,
                   std::abs(in.speed_error_mps) / tol.speed_mps,
                   std::abs(in.flight_path_angle_error_deg) / tol.flight_path_angle_deg});
}

Probe Fly(const Scenario& base, double kick_pitch_rad) {
  const Scenario s = DesignScenario(base, kick_pitch_rad);
  VehicleSim sim(s, nullptr);
  Probe p;
  while (!sim.Done()) {
    sim.Step();
    if (p.staged) continue;
    if (sim.time().Seconds() > kDesignFlightLimitS) break;
    const std::optional<Eigen::Vector3d> u_I = sim.GuidanceDirection_I();
    if (!u_I) continue;
    const dynamics::PlantEval e = sim.EvaluatePlant();
    const Eigen::Vector3d up = sim.state().r_BI_I().normalized();
    const Eigen::Vector3d v_air_I = e.T_BI.transpose() * e.air_data.v_BA_B;
    const double v = v_air_I.norm();
    p.staged = true;
    p.steer_angle_rad = std::asin(std::clamp(u_I->dot(up), -1.0, 1.0)) -
                        (v > 0.0 ? std::asin(std::clamp(v_air_I.dot(up) / v, -1.0, 1.0)) : 0.0);
    p.qbar_pa = e.air_data.qbar_pa;
    p.stage1 = sim.envelope().Report();
  }
  p.zero_lift_time_s = sim.zero_lift_time_s();
  // The default tolerances, not the scenario's: a tolerance tightened to be told of a miss
  // does not change the ascent either.
  const GuidanceParams::Tolerance tol{};
  // The design's own limits, not the envelope's (which a user may tighten to be told, not to
  // fly another ascent): the structural and rate limits, the 20 deg goal while q-bar >= 1 kPa
  // and no incidence beyond the aero tables while q-bar >= 100 Pa.
  const EnvelopeReport env = sim.envelope().Report();
  p.excess = std::max({env.qbar_alpha_kpadeg.value / kDesignQbarAlphaMaxKpaDeg - 1.0,
                       env.body_rate_degps.value / kDesignBodyRateMaxDegps - 1.0,
                       env.alpha_total_high_qbar_deg.value / kDesignAlphaMaxDeg - 1.0,
                       env.alpha_outside_tables_s, 0.0});
  if (sim.status() == RunStatus::kCompleted && sim.insertion()) {
    p.miss = MissRatio(*sim.insertion(), tol);
    p.fuel_left_kg = sim.insertion()->fuel_remaining_kg;
    p.inserted = p.miss <= 1.0;
  } else if (sim.last_burnout()) {
    p.miss = MissRatio(*sim.last_burnout(), tol);
  }
  return p;
}

// Flies the design at each pitch (deg), on up to hardware_concurrency threads (each flight its
// own VehicleSim; the scenario is only read): the probes in the pitches' order, each the same
// as Fly alone gives.
std::vector<Probe> FlyAll(const Scenario& base, const std::vector<double>& pitches_deg) {
  std::vector<Probe> probes(pitches_deg.size());
  const std::size_t threads =
      std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()), probes.size());
  // A flight's error is raised here, the first pitch's first, as flying them in turn would.
  std::vector<std::exception_ptr> errors(pitches_deg.size());
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < probes.size(); i = next++) {
      try {
        probes[i] = Fly(base, pitches_deg[i] * kDegToRad);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return probes;
}

// The design's merit of a flight: an insertion inside the tolerances, the envelope and the
// design's limits ranks by the fuel it leaves (the payload it could carry), above insertions
// beyond the design's limits (ranked by how far beyond), above misses (ranked by how far they
// missed).
double Merit(const Probe& p) {
  if (p.inserted && p.excess == 0.0) return p.fuel_left_kg;
  if (p.inserted) return -1e5 - std::min(p.excess, 1e4);
  return -1e6 - std::min(p.miss, 1e5);
}

}  // namespace

bool NeedsGravityTurnDesign(const Scenario& s) {
  if (s.control.gravity_turn.kick_pitch_rad) return false;
  if (s.initial_mode.control == FlightControl::kGravityTurn) return true;
  return std::any_of(s.sequence.begin(), s.sequence.end(), [](const EventSpec& e) {
    return e.action.control == FlightControl::kGravityTurn;
  });
}

AscentDesignReport DesignGravityTurn(const Scenario& s) {
  AscentDesignReport r;
  // The best flight so far, and its pitch.
  double best_deg = 0.0, best = -std::numeric_limits<double>::infinity();
  Probe best_probe;
  const auto rank = [&](double pitch_deg, Probe p) {
    ++r.flights;
    const double m = Merit(p);
    if (m > best) best = m, best_deg = pitch_deg, best_probe = std::move(p);
    return m;
  };
  const auto merit_at = [&](double pitch_deg) {
    return rank(pitch_deg, Fly(s, pitch_deg * kDegToRad));
  };
  // A coarse grid over the whole range finds the region of the best (the merit is not
  // unimodal over all of it: lofted kicks rank by how long they fly beyond the tables, which
  // can lead a search away from the insertions), then a golden-section search narrows it:
  // near the best the merit is unimodal (docs/ascent.md's table).
  // The grid's flights do not depend on each other: they are flown on up to as many threads as
  // the machine has, and ranked in the grid's order, as one after the other would be.
  std::vector<double> grid_deg;
  for (double deg = kDesignKickPitchMinDeg; deg <= kDesignKickPitchMaxDeg + 1e-9;
       deg += kDesignGridStepDeg) {
    grid_deg.push_back(deg);
  }
  std::vector<Probe> grid = FlyAll(s, grid_deg);
  for (std::size_t i = 0; i < grid.size(); ++i) rank(grid_deg[i], std::move(grid[i]));
  double a = std::max(best_deg - kDesignGridStepDeg, kDesignKickPitchMinDeg);
  double b = std::min(best_deg + kDesignGridStepDeg, kDesignKickPitchMaxDeg);
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a);
  // The search's first two flights are independent too (flown together, ranked x1 first).
  std::vector<Probe> first = FlyAll(s, {x1, x2});
  double f1 = rank(x1, std::move(first[0]));
  double f2 = rank(x2, std::move(first[1]));
  while (b - a > kDesignKickPitchToleranceDeg) {
    if (f1 >= f2) {
      b = x2, x2 = x1, f2 = f1;
      x1 = b - ratio * (b - a);
      f1 = merit_at(x1);
    } else {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + ratio * (b - a);
      f2 = merit_at(x2);
    }
  }
  const Probe& p = best_probe;
  r.kick_pitch_rad = best_deg * kDegToRad;
  r.converged = p.inserted && p.excess == 0.0;
  r.fuel_left_kg = p.fuel_left_kg;
  r.staging_steer_angle_rad = p.staged ? p.steer_angle_rad : 0.0;
  r.staging_qbar_pa = p.qbar_pa;
  r.stage1_qbar_alpha_max_parad = p.stage1.qbar_alpha_kpadeg.value * 1e3 * kDegToRad;
  r.stage1_alpha_max_rad = p.stage1.alpha_total_high_qbar_deg.value * kDegToRad;
  r.zero_lift_time_s = p.zero_lift_time_s.value_or(0.0);
  if (!r.converged) {
    r.note = fmt::format(
        "no kick pitch from {:g} to {:g} deg flies the nominal vehicle to the target inside "
        "guidance.tolerance, {:g} kPa deg of q-bar x alpha, {:g} deg/s of body rate, {:g} deg "
        "of alpha while q-bar >= 1 kPa and the aero tables; the kick flown, {:.2f} deg, comes "
        "nearest",
        kDesignKickPitchMinDeg, kDesignKickPitchMaxDeg, kDesignQbarAlphaMaxKpaDeg,
        kDesignBodyRateMaxDegps, kDesignAlphaMaxDeg, best_deg);
  }
  return r;
}

}  // namespace rocket6::sim
