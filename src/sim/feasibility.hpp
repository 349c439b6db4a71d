#pragma once

#include <string>

#include "sim/scenario.hpp"

namespace rocket6::sim {

/// What the stack can give against what the guidance target asks, estimated before flight from
/// the stage data alone (no trajectory is flown). A first-order budget, for telling a target
/// far outside the stack's reach from one it may reach; the flight decides.
struct Feasibility {
  bool applicable = false;         ///< an SLV with a guidance target
  double ideal_delta_v_mps = 0.0;  ///< sum of Isp g0 ln(m_ignition / m_burn-out), payload in
  /// The target's energy as a speed at the launch radius, less the site's inertial speed along
  /// the launch heading: what a lossless impulsive ascent would need.
  double needed_delta_v_mps = 0.0;
  /// Gravity and drag losses: g0 (0.85 t_b of the first stage + 0.3 t_b of the others) +
  /// 95 m/s, with t_b each stage's burn time (fuel / flow). The coefficients are the mean sine
  /// of the climb angle in the steep first-stage boost and the flat upper-stage burns, and a
  /// drag term set so that the estimate's edge is the flown one: the paper's test case reaches
  /// cut-off with up to 243 kg of payload (`vehicle.payload_mass_kg`, 1 ms step), where the
  /// estimate's margin is 0 (965 m/s of losses; the flight without payload loses 984 m/s:
  /// 8414 m/s ideal, 307 m/s left in stage 3 at cut-off, 7123 m/s needed).
  double losses_mps = 0.0;
  /// ideal - needed - losses: negative is the estimated shortfall.
  double margin_mps = 0.0;
};

Feasibility EstimateFeasibility(const Scenario& s);

/// The pre-flight warning for a negative margin, or empty.
std::string FeasibilityWarning(const Feasibility& f);

}  // namespace rocket6::sim
