#include "sim/ascent_design.hpp"

#include <fmt/format.h>
#include <nlopt.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <thread>
#include <vector>

#include "core/constants.hpp"
#include "sim/vehicle_sim.hpp"

namespace rocket6::sim {
namespace {

using core::kDegToRad;

// The pre-flight flights' setting: 10 ms Heun, the guidance cycle. On nine missions its designs
// are within 0.05 deg of the kick a design at 1 ms RK4 finds (the search's own bracket is
// 0.25 deg) and within 0.03 kg of its fuel left, flown at 1 ms RK4; the 5 ms design was within
// 0.02 deg and 0.007 kg, at 1.5 times the cost (docs/performance.md, "The design's flights at
// 10 ms").
constexpr int64_t kDesignStepUs = 10000;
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
  /// Stopped once beyond the design's limits (Fly's stop_beyond_limits): it ranks below every
  /// clean insertion, but its excess and miss are those of the flight so far.
  bool truncated = false;
};

// How far an envelope went beyond the design's own limits, not the envelope's (which a user
// may tighten to be told, not to fly another ascent): the structural and rate limits, the
// 20 deg goal while q-bar >= 1 kPa and no incidence beyond the aero tables while q-bar >= 100
// Pa. The larger ratio of peak to limit, less one; 0 inside them. It never falls during a
// flight: its terms are peaks and a time outside.
double ExcessOf(const EnvelopeReport& env) {
  return std::max({env.qbar_alpha_kpadeg.value / kDesignQbarAlphaMaxKpaDeg - 1.0,
                   env.body_rate_degps.value / kDesignBodyRateMaxDegps - 1.0,
                   env.alpha_total_high_qbar_deg.value / kDesignAlphaMaxDeg - 1.0,
                   env.alpha_outside_tables_s, 0.0});
}

// A clean insertion: inside the tolerances and the design's limits (Merit's top class).
bool Clean(const Probe& p) { return p.inserted && p.excess == 0.0; }

// The nominal scenario as the design flies it: the kick pitch given, the navigation ideal, no
// turbulence (its draws are not known before flight), at 10 ms Heun (kDesignStepUs) when the
// scenario's periods allow it.
Scenario DesignScenario(const Scenario& base, const DesignPoint& x) {
  Scenario s = base;
  ApplyDesignPoint(x, s);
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

// How often a flight that may stop beyond the limits looks at its envelope (its report
// allocates): once a simulated second.
constexpr int64_t kExcessCheckUs = 1'000'000;

// One design flight at x. With stop_beyond_limits, the flight stops as soon as it is beyond the
// design's limits (truncated): it can then only rank below a clean insertion, which is all a
// caller that compares it with one needs to know.
Probe Fly(const Scenario& base, const DesignPoint& x, bool stop_beyond_limits = false) {
  const Scenario s = DesignScenario(base, x);
  VehicleSim sim(s, nullptr);
  Probe p;
  int64_t next_check_us = kExcessCheckUs;
  while (!sim.Done()) {
    sim.Step();
    if (stop_beyond_limits && sim.time().us >= next_check_us) {
      next_check_us += kExcessCheckUs;
      if (ExcessOf(sim.envelope().Report()) > 0.0) {
        p.truncated = true;
        break;
      }
    }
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
  p.excess = ExcessOf(sim.envelope().Report());
  if (p.truncated) return p;
  if (sim.status() == RunStatus::kCompleted && sim.insertion()) {
    p.miss = MissRatio(*sim.insertion(), tol);
    p.fuel_left_kg = sim.insertion()->fuel_remaining_kg;
    p.inserted = p.miss <= 1.0;
  } else if (sim.last_burnout()) {
    p.miss = MissRatio(*sim.last_burnout(), tol);
  }
  return p;
}

// The default design's points: the kick pitch alone, the rest as written.
DesignPoint PitchOnly(double pitch_deg) {
  DesignPoint x;
  x.kick_pitch_rad = pitch_deg * kDegToRad;
  return x;
}

// Flies the design at each pitch (deg), on up to hardware_concurrency threads (each flight its
// own VehicleSim; the scenario is only read): the probes in the pitches' order, each the same
// as Fly alone gives.
std::vector<Probe> FlyAll(const Scenario& base, const std::vector<double>& pitches_deg,
                          bool stop_beyond_limits) {
  std::vector<Probe> probes(pitches_deg.size());
  const std::size_t threads =
      std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()), probes.size());
  // A flight's error is raised here, the first pitch's first, as flying them in turn would.
  std::vector<std::exception_ptr> errors(pitches_deg.size());
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < probes.size(); i = next++) {
      try {
        probes[i] = Fly(base, PitchOnly(pitches_deg[i]), stop_beyond_limits);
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

// The report's figures of the flight it chose.
void DescribeBest(const Probe& p, AscentDesignReport& r) {
  r.converged = p.inserted && p.excess == 0.0;
  r.fuel_left_kg = p.fuel_left_kg;
  r.staging_steer_angle_rad = p.staged ? p.steer_angle_rad : 0.0;
  r.staging_qbar_pa = p.qbar_pa;
  r.stage1_qbar_alpha_max_parad = p.stage1.qbar_alpha_kpadeg.value * 1e3 * kDegToRad;
  r.stage1_alpha_max_rad = p.stage1.alpha_total_high_qbar_deg.value * kDegToRad;
  r.zero_lift_time_s = p.zero_lift_time_s.value_or(0.0);
}

// The optimiser's variables, each scaled to [0, 1] over its bounds (Subplex's steps are then
// alike in every direction): kick pitch, kick start, kick rate, then one per coast.
struct Variables {
  std::vector<double> lo, hi;
  double Value(std::size_t i, double x) const { return lo[i] + x * (hi[i] - lo[i]); }
  double Scaled(std::size_t i, double v) const { return (v - lo[i]) / (hi[i] - lo[i]); }
};

Variables BoundsOf(const Scenario& s, const std::vector<AscentDesignReport::Coast>& coasts) {
  const auto& g = s.control.gravity_turn;
  Variables v;
  v.lo = {kDesignKickPitchMinDeg * kDegToRad, g.kick_start_s,
          kOptimiseKickRateMinDegps * kDegToRad};
  v.hi = {kDesignKickPitchMaxDeg * kDegToRad, g.kick_start_s + kOptimiseKickStartSpanS,
          kDesignBodyRateMaxDegps * kDegToRad};
  for (const auto& c : coasts) {
    v.lo.push_back(c.written_s);
    v.hi.push_back(c.written_s + kOptimiseCoastSpanS);
  }
  return v;
}

DesignPoint PointAt(const Variables& v, std::vector<AscentDesignReport::Coast> coasts,
                    const double* x) {
  DesignPoint p;
  p.kick_pitch_rad = v.Value(0, x[0]);
  p.kick_start_s = v.Value(1, x[1]);
  p.kick_rate_radps = v.Value(2, x[2]);
  for (std::size_t k = 0; k < coasts.size(); ++k) {
    auto& c = coasts[k];
    c.coast_s = v.Value(3 + k, x[3 + k]);
    // Each entry keeps its share of the written coast (a jettison stays before the ignition).
    for (double& d : c.delays_s) d *= c.coast_s / c.written_s;
  }
  p.coasts = std::move(coasts);
  return p;
}

struct OptimiserState {
  const Scenario* scenario = nullptr;
  Variables vars;
  std::vector<AscentDesignReport::Coast> coasts;  ///< as written
  int flights = 0;
  double best = -std::numeric_limits<double>::infinity();
  DesignPoint best_point;
  Probe best_probe;
};

// NLopt's objective: one design flight at x.
double Objective(unsigned /*n*/, const double* x, double* /*grad*/, void* data) {
  auto& st = *static_cast<OptimiserState*>(data);
  DesignPoint p = PointAt(st.vars, st.coasts, x);
  ++st.flights;
  Probe probe = Fly(*st.scenario, p);
  const double m = Merit(probe);
  // Strictly better only: of equal flights the first is kept, so the start (the default
  // design) wins ties and the result never falls below it.
  if (m > st.best) st.best = m, st.best_point = std::move(p), st.best_probe = std::move(probe);
  return m;
}

// A point of a search and its value.
struct SearchPoint {
  double x = 0.0;
  double f = 0.0;
};

// Brent's search (R. P. Brent, Algorithms for Minimization without Derivatives, 1973, ch. 5)
// for the least f on [a, b]: a parabola through the three best points where it falls inside
// and moves less than half the step before last, a golden-section step otherwise; it stops
// when the bracket about the best is within kDesignKickPitchToleranceDeg, or after
// kDesignSearchMaxFlights evaluations. It starts from the best point so far, the second best
// and the one the second was before (all three the best when nothing else is known; a
// step_before_last of 0 then makes the first step golden).
// It also stops where Brent's would only confirm the bracket: when the parabola through the
// three best, all of them values where f is smooth (`smooth`) and two of them the search's own
// (not the grid's, 5 deg apart), puts its vertex within tol1 of the best. Brent's would fly
// x -+ tol1 next; near the best the merit is that parabola (docs/ascent.md), whose value tol1
// away is 0.01 kg below the best's.
void BrentSearch(double a, double b, SearchPoint best, SearchPoint second, SearchPoint third,
                 double step_before_last, const std::function<double(double)>& f,
                 const std::function<bool(double)>& smooth) {
  double x = best.x, fx = best.f, w = second.x, fw = second.f, v = third.x, fv = third.f;
  double e = step_before_last, d = 0.0;           // the step before last, and the last
  constexpr double kGolden = 0.3819660112501051;  // (3 - sqrt 5) / 2
  const double tol1 = kDesignKickPitchToleranceDeg / 4.0, tol2 = 2.0 * tol1;
  for (int it = 0; it < kDesignSearchMaxFlights; ++it) {
    const double xm = 0.5 * (a + b);
    if (std::abs(x - xm) <= tol2 - 0.5 * (b - a)) break;
    bool parabolic = false;
    if (std::abs(e) > tol1) {
      double r1 = (x - w) * (fx - fv), q = (x - v) * (fx - fw);
      double p = (x - v) * q - (x - w) * r1;
      q = 2.0 * (q - r1);
      if (q > 0.0) p = -p;
      q = std::abs(q);
      const double e_before = e;
      if (std::abs(p) < std::abs(0.5 * q * e_before) && p > q * (a - x) && p < q * (b - x)) {
        if (it >= 2 && std::abs(p) < tol1 * q && smooth(fx) && smooth(fw) && smooth(fv)) break;
        e = d;
        d = p / q;
        const double u = x + d;
        if (u - a < tol2 || b - u < tol2) d = xm >= x ? tol1 : -tol1;
        parabolic = true;
      }
    }
    if (!parabolic) {
      e = x >= xm ? a - x : b - x;
      d = kGolden * e;
    }
    const double u = std::abs(d) >= tol1 ? x + d : x + (d >= 0.0 ? tol1 : -tol1);
    const double fu = f(u);
    if (fu <= fx) {
      (u >= x ? a : b) = x;
      v = w, fv = fw, w = x, fw = fx, x = u, fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w, fv = fw, w = u, fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u, fv = fu;
      }
    }
  }
}

}  // namespace

DesignPoint DesignPointOf(const AscentDesignReport& r) {
  DesignPoint p;
  p.kick_pitch_rad = r.kick_pitch_rad;
  if (r.optimised) {
    p.kick_start_s = r.optimised->kick_start_s;
    p.kick_rate_radps = r.optimised->kick_rate_radps;
    p.coasts = r.optimised->coasts;
  }
  return p;
}

void ApplyDesignPoint(const DesignPoint& x, Scenario& s) {
  auto& g = s.control.gravity_turn;
  g.kick_pitch_rad = x.kick_pitch_rad;
  if (x.kick_start_s) g.kick_start_s = *x.kick_start_s;
  if (x.kick_rate_radps) g.kick_rate_radps = *x.kick_rate_radps;
  for (const auto& c : x.coasts) {
    for (std::size_t k = 0; k < c.events.size(); ++k)
      s.sequence[c.events[k]].value_s = c.delays_s[k];
  }
}

std::vector<AscentDesignReport::Coast> FindCoasts(const Scenario& s) {
  std::vector<AscentDesignReport::Coast> out;
  const auto& seq = s.sequence;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const EventSpec& ign = seq[i];
    if (!ign.action.ignite_stage || *ign.action.ignite_stage < 2) continue;
    // Only coasts between guided stages: the one before guidance's first stage lies in the
    // air, where the RCS alone holds the SLV's unstable stack only briefly (deviation 45: at
    // 0.5 s, 65 of 100 dispersed runs beyond 200 kPa deg), which a design flight without
    // dispersions does not see.
    if (ign.action.start_guidance || !s.guidance.epochs_from_ignitions) continue;
    AscentDesignReport::Coast c;
    c.ignite_stage = *ign.action.ignite_stage;
    bool from_burnout = false;
    for (std::size_t j = i + 1; j-- > 0;) {
      const ConditionKind kind = seq[j].kind;
      if (kind == ConditionKind::kBurnout && j < i) {
        from_burnout = true;
        break;
      }
      if (kind != ConditionKind::kAfterPrevious && kind != ConditionKind::kAfterBurnout) break;
      c.events.insert(c.events.begin(), j);
      c.delays_s.insert(c.delays_s.begin(), seq[j].value_s);
      if (kind == ConditionKind::kAfterBurnout) {
        from_burnout = true;
        break;
      }
    }
    for (double d : c.delays_s) c.written_s += d;
    c.coast_s = c.written_s;
    if (from_burnout && c.written_s > 0.0) out.push_back(std::move(c));
  }
  return out;
}

AscentDesignReport OptimiseAscent(const Scenario& s, const AscentDesignReport& start) {
  OptimiserState st;
  st.scenario = &s;
  st.coasts = FindCoasts(s);
  st.vars = BoundsOf(s, st.coasts);
  const auto& g = s.control.gravity_turn;
  std::vector<double> x = {
      st.vars.Scaled(0, start.kick_pitch_rad), st.vars.Scaled(1, g.kick_start_s),
      st.vars.Scaled(2, std::clamp(g.kick_rate_radps, st.vars.lo[2], st.vars.hi[2]))};
  for (std::size_t k = 0; k < st.coasts.size(); ++k) x.push_back(0.0);  // as written
  const auto n = static_cast<unsigned>(x.size());
  std::unique_ptr<nlopt_opt_s, decltype(&nlopt_destroy)> opt(nlopt_create(NLOPT_LN_SBPLX, n),
                                                             &nlopt_destroy);
  const std::vector<double> zeros(n, 0.0), ones(n, 1.0);
  nlopt_set_lower_bounds(opt.get(), zeros.data());
  nlopt_set_upper_bounds(opt.get(), ones.data());
  nlopt_set_max_objective(opt.get(), &Objective, &st);
  nlopt_set_maxeval(opt.get(), g.optimise_max_flights);
  // First steps of 5 % of each range (2 deg of kick pitch, 0.5 s of kick start or coast);
  // stops when a step moves no variable by more than 0.1 % of its range (0.04 deg, 10 ms).
  nlopt_set_initial_step1(opt.get(), 0.05);
  nlopt_set_xtol_abs1(opt.get(), 1e-3);
  double merit = 0.0;
  nlopt_optimize(opt.get(), x.data(), &merit);  // its result is st's best, whatever it returns

  AscentDesignReport r = start;
  AscentDesignReport::Optimised o;
  o.default_kick_pitch_rad = start.kick_pitch_rad;
  o.default_fuel_left_kg = start.fuel_left_kg;
  o.default_converged = start.converged;
  o.default_flights = start.flights;
  o.flights = st.flights;
  const DesignPoint& b = st.best_point;
  r.kick_pitch_rad = b.kick_pitch_rad;
  o.kick_start_s = b.kick_start_s.value_or(g.kick_start_s);
  o.kick_rate_radps = b.kick_rate_radps.value_or(g.kick_rate_radps);
  o.coasts = b.coasts;
  r.flights = start.flights + st.flights;
  DescribeBest(st.best_probe, r);
  if (r.converged) r.note.clear();
  r.optimised = std::move(o);
  return r;
}

bool NeedsGravityTurnDesign(const Scenario& s) {
  if (s.control.gravity_turn.kick_pitch_rad) return false;
  if (s.initial_mode.control == FlightControl::kGravityTurn) return true;
  return std::any_of(s.sequence.begin(), s.sequence.end(), [](const EventSpec& e) {
    return e.action.control == FlightControl::kGravityTurn;
  });
}

AscentDesignReport DesignGravityTurn(const Scenario& s, DesignShortcuts shortcuts) {
  const bool stop_beyond_limits = shortcuts.stop_beyond_limits;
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
  // A coarse grid over the whole range finds the region of the best (the merit is not
  // unimodal over all of it: lofted kicks rank by how long they fly beyond the tables, which
  // can lead a search away from the insertions), then Brent's search narrows it: near the
  // best the merit is smooth and unimodal (docs/ascent.md's table).
  // The grid's flights do not depend on each other: they are flown on up to as many threads as
  // the machine has, and ranked in the grid's order, as one after the other would be.
  std::vector<double> grid_deg;
  for (double deg = kDesignKickPitchMinDeg; deg <= kDesignKickPitchMaxDeg + 1e-9;
       deg += kDesignGridStepDeg) {
    grid_deg.push_back(deg);
  }
  // Flights beyond the limits stop there (six of the ideal ascent's nine do) when the grid
  // holds a clean insertion, which only then decides; without one, they fly on to
  // rank by how far beyond and how far off they end, as the rest of the search needs.
  std::vector<Probe> grid = FlyAll(s, grid_deg, stop_beyond_limits);
  if (std::none_of(grid.begin(), grid.end(), Clean)) {
    std::vector<double> again_deg;
    for (std::size_t i = 0; i < grid.size(); ++i) {
      if (grid[i].truncated) again_deg.push_back(grid_deg[i]);
    }
    std::vector<Probe> again = FlyAll(s, again_deg, false);
    for (std::size_t i = 0, k = 0; i < grid.size(); ++i) {
      if (grid[i].truncated) grid[i] = std::move(again[k++]);
    }
  }
  std::vector<Probe> grid_probes = grid;
  for (std::size_t i = 0; i < grid.size(); ++i) rank(grid_deg[i], std::move(grid[i]));
  // Brent's search about the grid's best, between its neighbours (BrentSearch, on -merit). The
  // merit is smooth about its best (docs/ascent.md), so the parabola through the grid's best
  // and its neighbours starts it near the best.
  const auto index_of = [&](double deg) {
    return static_cast<std::size_t>(
        std::lround((deg - kDesignKickPitchMinDeg) / kDesignGridStepDeg));
  };
  const double a = std::max(best_deg - kDesignGridStepDeg, kDesignKickPitchMinDeg);
  const double b = std::min(best_deg + kDesignGridStepDeg, kDesignKickPitchMaxDeg);
  // The search minimises -merit: the grid's best, and its neighbours second and third.
  const SearchPoint top{best_deg, -best};
  SearchPoint second = top, third = top;
  double step_before_last = 0.0;  // none
  // Both neighbours inside the range: they start the parabola (flown again to the end if they
  // were stopped beyond the limits, where their merit is only a bound).
  if (a < best_deg && best_deg < b) {
    Probe pa = std::move(grid_probes[index_of(a)]), pb = std::move(grid_probes[index_of(b)]);
    if (pa.truncated) pa = Fly(s, PitchOnly(a));
    if (pb.truncated) pb = Fly(s, PitchOnly(b));
    const SearchPoint at_a{a, -Merit(pa)}, at_b{b, -Merit(pb)};
    second = at_a.f <= at_b.f ? at_a : at_b;
    third = at_a.f <= at_b.f ? at_b : at_a;
    step_before_last = b - a;  // lets the first step be the parabola's
  }
  // -merit is smooth among clean insertions (their fuel, >= 0); the classes below are apart by
  // 1e5 and more, where no parabola fits. With the vertex stop off no value counts as smooth,
  // and the search is Brent's.
  BrentSearch(
      a, b, top, second, third, step_before_last,
      [&](double u) { return -rank(u, Fly(s, PitchOnly(u))); },
      [&](double f) { return shortcuts.stop_at_vertex && f <= 0.0; });
  r.kick_pitch_rad = best_deg * kDegToRad;
  DescribeBest(best_probe, r);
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
