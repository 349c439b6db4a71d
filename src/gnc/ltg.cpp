#include "gnc/ltg.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "gnc/kepler.hpp"

namespace rocket6::gnc {
namespace {

// Moments of a(u) = vex / (tau - u) over 0 <= u <= tb: m_k = int a u^k du, k = 0..3. With
// x = tb / tau, m_k = vex tau^k T_k(x), T_k(x) = -ln(1 - x) - sum_{j<=k} x^j / j = the tail
// sum_{j>k} x^j / j of the logarithm's series. The closed form cancels badly when x is small
// (a long-burning motor early in its burn: T_3 ~ x^4 / 4 is the difference of numbers ~x), so
// there the tail is summed directly; it converges at least as fast as 2^-j.
void StageMoments(double vex, double tau, double tb, double m[4]) {
  const double x = tb / tau;
  double tail[4];
  if (x < 0.5) {
    // T_3 summed until a term is below 1e-17 of it (its own precision, not x's); the lower
    // tails add their first terms back: T_{k-1} = T_k + x^k / k.
    const double x2 = x * x, x3 = x2 * x;
    double xj = x3 * x;  // x^j
    double t3 = 0.0;
    for (int j = 4; j < 200; ++j, xj *= x) {
      const double term = xj / j;
      t3 += term;
      if (term < 1e-17 * t3) break;
    }
    tail[3] = t3;
    tail[2] = t3 + x3 / 3.0;
    tail[1] = tail[2] + x2 / 2.0;
    tail[0] = tail[1] + x;
  } else {
    tail[0] = -std::log1p(-x);
    double xj = 1.0;
    for (int k = 1; k < 4; ++k) {
      xj *= x;
      tail[k] = tail[k - 1] - xj / k;
    }
  }
  double tau_k = 1.0;
  for (int k = 0; k < 4; ++k, tau_k *= tau) m[k] = vex * tau_k * tail[k];
}

// The original's thrust integrals of one stage segment (guidance_ltg_igrl, after Jaggers): the
// series in x = tb / tau, with its `a1x*(2/3)`, which is integer division and 0, in J
// (docs/deviations.md 20). `acc` holds the sums of the segments before; t1 is the segment's
// start (s from now), tga its end.
struct SeriesSums {
  double l = 0.0, s = 0.0, j = 0.0, q = 0.0, h = 0.0, p = 0.0;
};
void AddSeriesSegment(double vex, double tau, double tb, double l_seg, double t1, double tga,
                      bool first, SeriesSums& acc) {
  const double x = tb / tau;
  const double a1 = x == 2.0 ? 1.0 / (1.0 - 0.5 * x * 1.001) : 1.0 / (1.0 - 0.5 * x);
  const double a2 = 1.0 / (1.0 - x);
  const double aa = vex / tau;
  const double a1x = 4.0 * a1 - a2 - 3.0;
  const double a2xsq = 2.0 * a2 - 4.0 * a1 + 2.0;
  const double tb2 = tb * tb, tb3 = tb2 * tb;
  double sa = aa * tb2 / 2.0 * (1.0 + a1x / 3.0 + a2xsq / 6.0);
  double ja = aa * tb2 / 2.0 * (1.0 + a1x * 0.0 + a2xsq / 2.0);  // a1x*(2/3) == 0
  double qa = aa * tb3 / 6.0 * (1.0 + a1x / 2.0 + a2xsq * 0.3);
  double pa = aa * tb3 * tb / 12.0 * (1.0 + a1x * 0.6 + a2xsq * 0.4);
  if (!first) {
    pa += 2.0 * t1 * qa + t1 * t1 * sa;
    ja += t1 * l_seg;
    qa += t1 * sa;
  }
  const double ha = ja * tga - qa;
  sa += acc.l * tb;
  qa += acc.j * tb;
  pa += acc.h * tb;
  acc.s += sa;
  acc.q += qa;
  acc.p += pa;
  acc.h += ha;
  acc.l += l_seg;
  acc.j += ja;
}

}  // namespace

ThrustIntegrals ComputeThrustIntegrals(const LtgParams& p, double t_s, double accel_mps2,
                                       double vgo_mps) {
  const int n = static_cast<int>(p.stages.size());
  // The burning (or coasting) stage: the first whose burn-out epoch lies ahead.
  int i = 0;
  while (i < n - 1 && t_s >= p.stages[i].burnout_epoch_s) ++i;
  // Where stage k's burn ends on the guidance clock: its epoch, unless it burns less than its
  // interval and is not the last (whose burn is what vgo asks) and coasts are modelled.
  const auto burn_end = [&](int k) {
    const LtgStageParams& st = p.stages[k];
    const double start = k == 0 ? 0.0 : p.stages[k - 1].burnout_epoch_s;
    if (p.ltg_coast_as_burn || k == n - 1 || st.burn_time_s <= 0.0) return st.burnout_epoch_s;
    return std::min(start + st.burn_time_s, st.burnout_epoch_s);
  };

  ThrustIntegrals out;
  // Global moments M_k = int a s^k ds over the burn, s from now.
  double big[4] = {0.0, 0.0, 0.0, 0.0};
  double t0 = 0.0;     // start of the stage segment, s from now
  double l_sum = 0.0;  // velocity capability of the segments so far
  SeriesSums series;   // p.ltg_series_integrals: the original's sums
  for (int k = i; k < n; ++k) {
    const LtgStageParams& st = p.stages[k];
    const double stage_start = k == 0 ? 0.0 : p.stages[k - 1].burnout_epoch_s;
    // The coast after this stage's burn, from its burn's end (or from now, inside it).
    const double coast = st.burnout_epoch_s - std::max(burn_end(k), t_s);
    double tau, tb;
    if (k == i) {
      tb = std::max(burn_end(k) - t_s, 0.0);
      tau = st.characteristic_time_s - (t_s - stage_start);
      if (accel_mps2 >= p.min_accel_mps2 && t_s > stage_start + p.ignition_delay_s) {
        tau = st.exhaust_velocity_mps / accel_mps2;
      }
    } else {
      tb = burn_end(k) - stage_start;
      tau = st.characteristic_time_s;
    }
    tb = std::min(tb, 0.999 * tau);  // the stage cannot burn past its mass
    double l = tb > 0.0 ? -st.exhaust_velocity_mps * std::log1p(-tb / tau) : 0.0;
    const bool last = l_sum + l >= vgo_mps || k == n - 1;
    if (last) {
      // This stage finishes the job: burn just long enough for the rest of vgo. The last
      // stage is asked for all that is left even beyond its fuel, so that the predicted
      // thrust velocity stays consistent with vgo (as Jaggers' and the original's scheme).
      l = std::max(vgo_mps - l_sum, 0.0);
      tb = std::min(-tau * std::expm1(-l / st.exhaust_velocity_mps), 0.999 * tau);
      l = -st.exhaust_velocity_mps * std::log1p(-tb / tau);
    }
    if (p.ltg_series_integrals) {
      AddSeriesSegment(st.exhaust_velocity_mps, tau, tb, l, t0, t0 + tb, k == i, series);
      t0 += tb;
      l_sum += l;
      if (last) break;
      if (coast > 0.0) {
        // No thrust while time passes: the sums of the burns so far lengthen by the coast
        // (S = tgo M0 - M1, Q = tgo M1 - M2, P = tgo M2 - M3 with M0 = L, M1 = J, M2 = H).
        series.s += series.l * coast;
        series.q += series.j * coast;
        series.p += series.h * coast;
        t0 += coast;
      }
      continue;
    }
    if (tb > 0.0) {
      double m[4];
      StageMoments(st.exhaust_velocity_mps, tau, tb, m);
      // Shift the stage's moments to the global time origin: s = t0 + u.
      big[0] += m[0];
      big[1] += m[1] + t0 * m[0];
      big[2] += m[2] + 2 * t0 * m[1] + t0 * t0 * m[0];
      big[3] += m[3] + 3 * t0 * m[2] + 3 * t0 * t0 * m[1] + t0 * t0 * t0 * m[0];
    }
    t0 += tb;
    l_sum += l;
    if (last) break;
    if (coast > 0.0) t0 += coast;  // the next stage's moments start after it
  }
  out.tgo = t0;
  if (p.ltg_series_integrals) {
    out.l = series.l;
    out.j = series.j;
    out.h = series.h;
    out.s = series.s;
    out.q = series.q;
    out.p = series.p;
    return out;
  }
  out.l = big[0];
  out.j = big[1];
  out.h = big[2];
  out.s = out.tgo * big[0] - big[1];
  out.q = out.tgo * big[1] - big[2];
  out.p = out.tgo * big[2] - big[3];
  return out;
}

void TrackConvergence(const LtgParams& p, double t_s, double tgo_prev_s, double tgo_s, bool tracked,
                      LtgConvergence& cv) {
  const double dt_cycle_s = t_s - cv.last_cycle_s;
  cv.last_cycle_s = t_s;
  if (!tracked) return;
  cv.tgo_change_s = std::abs(tgo_s - (tgo_prev_s - dt_cycle_s));
  cv.agreeing_cycles = cv.tgo_change_s <= p.convergence_tgo_tol_s ? cv.agreeing_cycles + 1 : 0;
  cv.converged = cv.agreeing_cycles >= p.convergence_cycles;
  if (cv.converged) {
    if (cv.first_converged_s < 0.0) cv.first_converged_s = t_s;
    cv.last_converged_s = t_s;
  }
}

LtgOutput LtgStep(const LtgParams& p, double t_s, const Eigen::Vector3d& r_I,
                  const Eigen::Vector3d& v_I, const Eigen::Vector3d& dv_sensed_I, double accel_mps2,
                  LtgState& st) {
  // The corrector: the velocity required at the predicted cut-off point r_p, in the
  // flight-plane triad (ud radial, uy along -(r x v) of the plane to be met, uz down range);
  // the velocity to be gained absorbs the predicted miss v_p - v_d. Without a target plane
  // that plane is the current trajectory's. With one, the desired point r_d is r_p brought
  // into it and v_d lies in it: the cross-range parts of the range and velocity to go.
  const auto correct = [&](const Eigen::Vector3d& r_p, const Eigen::Vector3d& v_p) {
    Eigen::Vector3d ud = r_p.normalized();
    if (p.plane) {
      const Eigen::Vector3d n =
          p.plane->normal_I ? *p.plane->normal_I
                            : PlaneNormalThrough(r_I, p.plane->inclination_rad, p.plane->direction);
      ud = (r_p - r_p.dot(n) * n).normalized();
      st.u_y = -n;
    } else {
      st.u_y = v_I.cross(r_I).normalized();
    }
    st.u_z = ud.cross(st.u_y).normalized();
    st.r_d = ud * p.target.radius_m;
    const double gd = p.target.flight_path_angle_rad;
    const Eigen::Vector3d v_d = (ud * std::sin(gd) + st.u_z * std::cos(gd)) * p.target.speed_mps;
    st.v_go += v_d - v_p;
  };

  LtgOutput out;
  if (!st.initialized) {
    // First pass: the predicted state is the current one; gravity's range starts as that of
    // constant gravity, -g/2 (per s^2 of tgo).
    st.v_go.setZero();
    correct(r_I, v_I);
    st.r_grav = -0.5 * p.gm_m3ps2 / r_I.squaredNorm() * r_I.normalized();
    st.tgo = 0.0;
    st.initialized = true;
  } else {
    st.v_go -= dv_sensed_I;
  }
  ++st.cycles;

  // Once the steering is frozen only the velocity to be gained along the (frozen) thrust
  // direction can still be gained: cut-off comes when that is used up. (The magnitude of vgo
  // would never reach zero if the thrust has not pointed exactly along it.)
  double vgo = st.v_go.norm();
  if (st.frozen) {
    const Eigen::Vector3d u = (st.lambda + st.lambda_dot * (t_s - st.t_lambda)).normalized();
    vgo = std::max(st.v_go.dot(u), 0.0);
  }
  const ThrustIntegrals ti = ComputeThrustIntegrals(p, t_s, accel_mps2, vgo);
  const double tgo_prev = st.tgo;
  st.tgo = ti.tgo;
  out.tgo_s = ti.tgo;

  // Convergence, once the solution steers (after the settling cycles) and until it freezes.
  LtgConvergence& cv = st.convergence;
  // The last freeze_tgo_s are left out also where the steering is not frozen there (the
  // original's cut-off): the law is singular as tgo -> 0, and its rate with it.
  const bool tracked = !st.frozen && st.cycles > p.settle_cycles && ti.tgo >= p.freeze_tgo_s;
  const double dt_cycle_s = t_s - cv.last_cycle_s;
  TrackConvergence(p, t_s, tgo_prev, ti.tgo, tracked, cv);

  // The original's cut-off recomputes the steering to the end: it freezes only below tgo 0.
  const double freeze_tgo_s = p.ltg_cutoff_ten_steps ? 0.0 : p.freeze_tgo_s;
  if (!st.frozen && ti.tgo < freeze_tgo_s && st.cycles > p.settle_cycles) {
    st.frozen = true;
    cv.converged_when_frozen = cv.converged;
  }
  if (!st.frozen && ti.tgo > 0.0 && ti.l > 0.0) {
    const double t_lam_rel = ti.j / ti.l;
    const Eigen::Vector3d lambda = st.v_go / vgo;
    // Gravity's share of the range to go scales with tgo^2 between predictions.
    if (tgo_prev > 0.0) {
      st.r_grav *= (ti.tgo / tgo_prev) * (ti.tgo / tgo_prev);
    } else {
      st.r_grav *= ti.tgo * ti.tgo;
    }
    // Range to go: its radial and cross-range parts from the target; its down-range part so
    // that the thrust's range along lambda is S (down range is not a target).
    Eigen::Vector3d r_go = st.r_d - (r_I + v_I * ti.tgo + st.r_grav) - st.r_bias;
    if (p.ltg_oblique_range_to_go) {
      const Eigen::Vector3d ud = st.r_d.normalized();
      r_go = ud * r_go.dot(ud) + st.u_y * r_go.dot(st.u_y);
    } else {
      r_go -= r_go.dot(st.u_z) * st.u_z;
    }
    const double lz = lambda.dot(st.u_z);
    if (std::abs(lz) > 1e-9) r_go += (ti.s - r_go.dot(lambda)) / lz * st.u_z;
    const double q_prime = ti.q - ti.s * t_lam_rel;
    Eigen::Vector3d lambda_dot = Eigen::Vector3d::Zero();
    if (std::abs(q_prime) > 1e-9) lambda_dot = (r_go - lambda * ti.s) / q_prime;
    const double ld = lambda_dot.norm();
    if (tracked) cv.unlimited_turn_rate_radps = ld;
    if (tracked && ld > cv.max_unlimited_turn_rate_radps) {
      cv.max_unlimited_turn_rate_radps = ld;
      cv.max_unlimited_turn_rate_time_s = t_s;
    }
    if (ld > p.turn_rate_limit_radps) {
      lambda_dot *= p.turn_rate_limit_radps / ld;
      if (tracked) {
        ++cv.saturated_cycles;
        cv.saturated_s += dt_cycle_s;
      }
    }
    st.lambda = lambda;
    st.lambda_dot = lambda_dot;
    st.t_lambda = t_s + t_lam_rel;

    // Predictor: the thrust's share of velocity and range (to second order in lambda_dot),
    // gravity's share from a Keplerian coast of an offset state over tgo.
    const double ld2 = lambda_dot.squaredNorm();
    const Eigen::Vector3d v_thrust = lambda * (ti.l - 0.5 * ld2 * (ti.h - ti.j * t_lam_rel));
    const Eigen::Vector3d r_thrust =
        lambda * (ti.s - 0.5 * ld2 * (ti.p - t_lam_rel * (ti.q + q_prime))) + lambda_dot * q_prime;
    st.r_bias = r_go - r_thrust;
    const OrbitState s1{r_I - 0.1 * r_thrust - v_thrust * ti.tgo / 30.0,
                        v_I + r_thrust * 1.2 / ti.tgo - 0.1 * v_thrust};
    const OrbitState s2 = KeplerPropagate(s1, ti.tgo, p.gm_m3ps2);
    const Eigen::Vector3d v_grav = s2.v_mps - s1.v_mps;
    st.r_grav = s2.r_m - s1.r_m - s1.v_mps * ti.tgo;
    const Eigen::Vector3d r_p = r_I + v_I * ti.tgo + st.r_grav + r_thrust;
    const Eigen::Vector3d v_p = v_I + v_grav + v_thrust;
    correct(r_p, v_p);
  }

  if (st.cycles > p.settle_cycles && st.lambda.squaredNorm() > 0.0) {
    out.steering = true;
    out.lambda = st.lambda;
    out.lambda_dot = st.lambda_dot;
    out.t_lambda = st.t_lambda;
  }
  return out;
}

Eigen::Vector3d SteeringLaw(const LtgOutput& law, double t_s) {
  return (law.lambda + law.lambda_dot * (t_s - law.t_lambda)).normalized();
}

}  // namespace rocket6::gnc
