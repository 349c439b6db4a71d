// The ascent designed before flight: stage 1's gravity turn (control: gravity_turn) has one free
// parameter, the pitch its kick turns to, and it is found here for the vehicle, site, heading,
// payload, thrust scales, target and air at hand. The merit is the payload the ascent could
// carry: the fuel the nominal flight leaves at an insertion inside the default guidance.tolerance
// and the design's structural, rate and incidence limits (the steering bound holds the structural
// limits, so a flatter ascent trades gravity loss against drag and against the turn the bound holds
// back). Pre-flight flights of the nominal scenario (ideal navigation, no turbulence, the fast
// setting) on a coarse grid of kick pitches, then Brent's search about the best.
// Deterministic: the same scenario gives the same design, bit for bit.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace rocket6::sim {

/// The kick pitches searched (deg; docs/ascent.md): from a kick of 45 deg, below which the SLV's
/// ascent stays in the dense air (q-bar x alpha grows again), to 85 deg, above which its ascent
/// is so lofted that no insertion is near.
inline constexpr double kDesignKickPitchMinDeg = 45.0;
inline constexpr double kDesignKickPitchMaxDeg = 85.0;
/// The coarse grid's spacing (deg) and the bracket at which Brent's search about its best
/// stops (deg): near the best the fuel left falls by about 1 kg 0.7 deg either side
/// (measured, docs/ascent.md), so 0.25 deg costs under 0.1 kg. The search also stops once the
/// parabola through its three best points (clean insertions, two of them its own) puts the
/// vertex within a quarter of that of the best: 9 + 3 to 6 pre-flight flights.
inline constexpr double kDesignGridStepDeg = 5.0;
inline constexpr double kDesignKickPitchToleranceDeg = 0.25;
/// At most this many flights of the search about the grid's best (Brent's golden steps alone
/// reach the tolerance from the grid's 10 deg in 9).
inline constexpr int kDesignSearchMaxFlights = 30;

/// The design's limits (docs/ascent.md), its own and not the envelope's (a user tightens the
/// envelope to be told, not to fly another ascent): what a trajectory review asks of a
/// launcher's structure and attitude control, q-bar x total alpha (launchers hold 150-250 kPa
/// deg), the body rate and the total alpha while q-bar >= 1 kPa, over the whole design flight;
/// and no incidence beyond the aero tables while q-bar >= 100 Pa.
inline constexpr double kDesignQbarAlphaMaxKpaDeg = 200.0;
inline constexpr double kDesignBodyRateMaxDegps = 10.0;
inline constexpr double kDesignAlphaMaxDeg = 20.0;

/// A point of the design space: the kick pitch and, when the optimiser chose them, the kick's
/// start and rate and the staging coasts (each with the delays of its sequence entries).
struct DesignPoint {
  double kick_pitch_rad = 0.0;
  std::optional<double> kick_start_s;
  std::optional<double> kick_rate_radps;
  std::vector<AscentDesignReport::Coast> coasts;  ///< empty: as the scenario wrote them
};

/// The design a report describes.
DesignPoint DesignPointOf(const AscentDesignReport& r);
/// Flies `x` in `s`: its kick into control.gravity_turn, each coast's delays into its sequence
/// entries.
void ApplyDesignPoint(const DesignPoint& x, Scenario& s);

/// The coasts an optimiser may lengthen: each run of sequence entries from a burn-out
/// (condition burnout, or after_burnout_s, which starts the coast itself) through
/// after_previous_s entries to one that ignites the next stage, with a positive written total;
/// only between guided stages (not the coast before the ignition that starts guidance, in the
/// air) and with guidance.epochs_from_ignitions (guidance's stage model restarts at each
/// ignition; its burn-out epochs assume the written coast otherwise).
std::vector<AscentDesignReport::Coast> FindCoasts(const Scenario& s);

/// The bounds of the optimised ascent (docs/ascent.md): the kick pitch between the design's
/// bounds; the kick from its written start to 10 s later (the SLV's ascent is then lofted
/// beyond the aero tables); its rate from 1 deg/s to the design's body-rate limit; each coast
/// from as written (the separation's minimum: the scenario's) to 30 s longer.
inline constexpr double kOptimiseKickStartSpanS = 10.0;
inline constexpr double kOptimiseKickRateMinDegps = 1.0;
inline constexpr double kOptimiseCoastSpanS = 30.0;

/// The optimised ascent (control.gravity_turn.optimise): NLopt's Subplex (LN_SBPLX, a
/// derivative-free local method that tolerates the merit's steps at the limits) maximises the
/// design's merit over the kick's start, rate and pitch and the coasts of FindCoasts, from the
/// default design `start` (DesignGravityTurn's), within the bounds above and at most
/// control.gravity_turn.optimise_max_flights flights. Deterministic. The report carries the
/// default design for comparison; it is never worse than the default (its best flight is kept).
AscentDesignReport OptimiseAscent(const Scenario& s, const AscentDesignReport& start);

/// Designs the kick pitch of a scenario whose stage 1 flies control: gravity_turn without
/// control.gravity_turn.kick_pitch_deg (s: resolved but for it). Returns the report, with
/// converged false and a note when no pitch inside the bounds inserts the nominal vehicle (the
/// one that misses least is then flown, and the run says so before flight).
/// The design's two shortcuts, both on by default (tests turn them off to compare).
struct DesignShortcuts {
  /// A flight that can only rank below a clean insertion it is compared with stops once it is
  /// beyond the design's limits (the grid's ends, in the dense air or lofted beyond the
  /// tables); off, every flight flies to its end, which gives the same report to the last bit
  /// (test AscentDesign.StoppingFlightsBeyondTheLimitsChangesNoDesign).
  bool stop_beyond_limits = true;
  /// Brent's search stops at its parabola's vertex (kDesignKickPitchToleranceDeg's comment);
  /// off, it flies on until its bracket is within the tolerance (test
  /// AscentDesign.StoppingAtTheParabolasVertexSavesFlights).
  bool stop_at_vertex = true;
};
AscentDesignReport DesignGravityTurn(const Scenario& s, DesignShortcuts shortcuts = {});

/// Whether a scenario flies a gravity turn (its initial mode or an event) that needs a design.
bool NeedsGravityTurnDesign(const Scenario& s);

}  // namespace rocket6::sim
