// Linear tangent guidance and its Kepler predictor against independent references: the analytic
// linear-tangent law of the flat-Earth problem, quadrature of the thrust integrals, closed-form
// orbits and a fine numerical integration of the two-body problem.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

#include "gnc/kepler.hpp"
#include "gnc/ltg.hpp"
#include "thrust_moments.hpp"

namespace rocket6::gnc {
namespace {

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// The flat-Earth problem: constant gravity g (down), constant thrust acceleration a, vacuum.
// Reaching altitude h_f and velocity (vx_f, vz_f) in least time with free down range, the
// optimal thrust angle above the horizontal follows tan(beta) = tan(beta0) - c t (Bryson & Ho,
// Applied Optimal Control, sec. 2.7). The reference solves for (beta0, c, t_f) by shooting.
struct FlatProblem {
  double g = 1.62, a = 3.0;
  double vx0 = 300.0, vz0 = 50.0;
  double hf = 15000.0, vxf = 1400.0, vzf = 0.0;
};

struct FlatEnd {
  double h, vx, vz;
};

// Fine RK4 of z' = vz, vx' = a cos(beta), vz' = a sin(beta) - g under the linear-tangent law.
FlatEnd FlyFlat(const FlatProblem& f, double beta0, double c, double tf) {
  const int n = 20000;
  const double dt = tf / n;
  double h = 0.0, vx = f.vx0, vz = f.vz0;
  const auto acc = [&](double t, double& ax, double& az) {
    const double b = std::atan(std::tan(beta0) - c * t);
    ax = f.a * std::cos(b);
    az = f.a * std::sin(b) - f.g;
  };
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    double ax1, az1, ax2, az2, ax3, az3;
    acc(t, ax1, az1);
    acc(t + 0.5 * dt, ax2, az2);
    acc(t + dt, ax3, az3);
    // The acceleration does not depend on the state: Simpson's rule is RK4 here.
    h += dt * vz + dt * dt / 6.0 * (az1 + 2.0 * az2);
    vx += dt / 6.0 * (ax1 + 4.0 * ax2 + ax3);
    vz += dt / 6.0 * (az1 + 4.0 * az2 + az3);
  }
  return {h, vx, vz};
}

// Newton iteration with a finite-difference Jacobian on (beta0, c, t_f).
Eigen::Vector3d ShootFlat(const FlatProblem& f, Eigen::Vector3d x) {
  const auto miss = [&](const Eigen::Vector3d& y) {
    const FlatEnd e = FlyFlat(f, y[0], y[1], y[2]);
    return Eigen::Vector3d((e.h - f.hf) / 1000.0, e.vx - f.vxf, e.vz - f.vzf);
  };
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector3d m = miss(x);
    if (m.norm() < 1e-9) break;
    Eigen::Matrix3d jac;
    const Eigen::Vector3d step(1e-6, 1e-8, 1e-4);
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d y = x;
      y[k] += step[k];
      jac.col(k) = (miss(y) - m) / step[k];
    }
    x -= jac.partialPivLu().solve(m);
  }
  return x;
}

TEST(Ltg, FlatEarthSteeringIsTheAnalyticLinearTangentLaw) {
  const FlatProblem f;
  // Reference: the optimal law by shooting, started from a rough guess.
  const Eigen::Vector3d ref = ShootFlat(f, Eigen::Vector3d(0.6, 0.002, 450.0));
  const FlatEnd check = FlyFlat(f, ref[0], ref[1], ref[2]);
  ASSERT_NEAR(check.h, f.hf, 1e-3);
  ASSERT_NEAR(check.vx, f.vxf, 1e-6);
  ASSERT_NEAR(check.vz, f.vzf, 1e-6);

  // A planet so large that over the flight its gravity is constant in size and direction to
  // 3e-5 and its surface flat to the same order: R = 1e10 m, g = GM / R^2 = 1.62 m/s^2. The
  // motor's thrust acceleration Vex / (tau - t) is constant to 1e-6 with Vex = 3e9 m/s and
  // tau = 1e9 s.
  const double r_planet = 1e10;
  LtgParams p;
  p.gm_m3ps2 = f.g * r_planet * r_planet;
  p.stages = {{3e9, 1e9, 1e5}};
  p.target = {r_planet + f.hf, std::hypot(f.vxf, f.vzf), std::atan2(f.vzf, f.vxf)};
  p.min_accel_mps2 = 1.0;
  p.turn_rate_limit_radps = 1.0;

  // The guided flight, in the plane x (down range), z (up); centre at (0, -R).
  const double dt = 0.01;
  Eigen::Vector3d r(0.0, 0.0, r_planet), v(f.vx0, 0.0, f.vz0);
  const auto thrust_acc = [&](double t) { return 3e9 / (1e9 - t); };
  const auto gravity = [&](const Eigen::Vector3d& rr) {
    return Eigen::Vector3d(-p.gm_m3ps2 / rr.squaredNorm() * rr.normalized());
  };
  LtgState st;
  LtgOutput law;
  Eigen::Vector3d dv_sensed = Eigen::Vector3d::Zero();
  double t = 0.0;
  double max_beta_err_deg = 0.0, rms_sum = 0.0;
  int rms_n = 0;
  std::vector<double> ts, tan_betas;
  for (int i = 0; i < 200000; ++i) {
    law = LtgStep(p, t, r, v, dv_sensed, thrust_acc(t), st);
    if (st.frozen && law.tgo_s < dt) break;
    const double h = dt;
    Eigen::Vector3d u = law.steering ? SteeringLaw(law, t) : v.normalized();
    if (law.steering && t > 1.0 && law.tgo_s > 5.0) {
      // Angle above the local horizontal (flat to 3e-5 rad over the flight).
      const Eigen::Vector3d up = r.normalized();
      const Eigen::Vector3d east = up.cross(Eigen::Vector3d::UnitY()).normalized() * -1.0;
      const double beta = std::atan2(u.dot(up), u.dot(east));
      const double beta_ref = std::atan(std::tan(ref[0]) - ref[1] * t);
      max_beta_err_deg = std::max(max_beta_err_deg, std::abs(beta - beta_ref) * 180.0 / kPi);
      rms_sum += std::pow((beta - beta_ref) * 180.0 / kPi, 2);
      ++rms_n;
      ts.push_back(t);
      tan_betas.push_back(std::tan(beta));
    }
    // RK4 with the thrust direction evaluated from the explicit law at each stage time.
    const auto deriv = [&](double tt, const Eigen::Vector3d& rr, const Eigen::Vector3d& vv,
                           Eigen::Vector3d& dr, Eigen::Vector3d& dvv) {
      const Eigen::Vector3d uu = law.steering ? SteeringLaw(law, tt) : u;
      dr = vv;
      dvv = gravity(rr) + thrust_acc(tt) * uu;
    };
    Eigen::Vector3d k1r, k1v, k2r, k2v, k3r, k3v, k4r, k4v;
    deriv(t, r, v, k1r, k1v);
    deriv(t + 0.5 * h, r + 0.5 * h * k1r, v + 0.5 * h * k1v, k2r, k2v);
    deriv(t + 0.5 * h, r + 0.5 * h * k2r, v + 0.5 * h * k2v, k3r, k3v);
    deriv(t + h, r + h * k3r, v + h * k3v, k4r, k4v);
    const Eigen::Vector3d thrust_dv =
        h / 6.0 *
        (thrust_acc(t) * (law.steering ? SteeringLaw(law, t) : u) +
         4.0 * thrust_acc(t + 0.5 * h) * (law.steering ? SteeringLaw(law, t + 0.5 * h) : u) +
         thrust_acc(t + h) * (law.steering ? SteeringLaw(law, t + h) : u));
    r += h / 6.0 * (k1r + 2 * k2r + 2 * k3r + k4r);
    v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    dv_sensed = thrust_dv;
    t += h;
  }
  // The last partial step to cut-off, of length tgo, with the frozen law.
  {
    const double h = law.tgo_s;
    const Eigen::Vector3d u = SteeringLaw(law, t);
    const Eigen::Vector3d acc = gravity(r) + thrust_acc(t) * u;
    r += v * h + 0.5 * acc * h * h;
    v += acc * h;
    t += h;
  }

  // End conditions met.
  const Eigen::Vector3d up = r.normalized();
  const double radius = r.norm();
  const double fpa = std::asin(v.dot(up) / v.norm());
  EXPECT_NEAR(radius, p.target.radius_m, 1.0);
  EXPECT_NEAR(v.norm(), p.target.speed_mps, 0.01);
  EXPECT_NEAR(fpa * 180.0 / kPi, 0.0, 0.005);
  // Cut-off at the optimal time.
  EXPECT_NEAR(t, ref[2], 0.5);

  // The commanded angle is the analytic law's.
  const double rms_deg = std::sqrt(rms_sum / rms_n);
  EXPECT_LT(max_beta_err_deg, 0.1);
  EXPECT_LT(rms_deg, 0.03);

  // And tan(beta) of the commands is linear in time: least-squares line and its residual.
  Eigen::MatrixXd a(ts.size(), 2);
  Eigen::VectorXd b(ts.size());
  for (size_t k = 0; k < ts.size(); ++k) {
    a(k, 0) = 1.0;
    a(k, 1) = ts[k];
    b[k] = tan_betas[k];
  }
  const Eigen::Vector2d line = a.colPivHouseholderQr().solve(b);
  const double max_resid = (a * line - b).cwiseAbs().maxCoeff();
  EXPECT_NEAR(line[0], std::tan(ref[0]), 0.01);
  EXPECT_NEAR(-line[1], ref[1], 0.02 * ref[1]);
  EXPECT_LT(max_resid, 2e-3);

  std::printf(
      "flat Earth: reference beta0 %.4f deg, c %.6f 1/s, tf %.3f s; LTG cut-off %.3f s, "
      "beta error max %.4f deg rms %.4f deg; tan-line beta0 %.4f deg c %.6f max resid %.2e; "
      "dr %.3f m dv %.5f m/s dgamma %.6f deg\n",
      ref[0] * 180 / kPi, ref[1], ref[2], t, max_beta_err_deg, rms_deg,
      std::atan(line[0]) * 180 / kPi, -line[1], max_resid, radius - p.target.radius_m,
      v.norm() - p.target.speed_mps, fpa * 180 / kPi);
}

// ---------------------------------------------------------------------------------------------
// Thrust integrals against Simpson quadrature of a(s) = vex / (tau - s) stage by stage.
TEST(Ltg, ThrustIntegralsMatchQuadrature) {
  LtgParams p;
  p.stages = {{2800.0, 120.0, 50.0}, {3000.0, 90.0, 120.0}};
  p.ignition_delay_s = 0.1;
  const double t_now = 10.0;
  const double vgo = 5000.0;  // more than stage 1 can give: stage 2 finishes the burn
  const ThrustIntegrals ti = ComputeThrustIntegrals(p, t_now, 0.0, vgo);

  // Stage 1 runs from s = 0 to 40 s with tau = 110 s (10 s burned); stage 2 from s = 40 s.
  const double tb1 = 40.0, tau1 = 110.0;
  const double l1 = -2800.0 * std::log(1.0 - tb1 / tau1);
  ASSERT_LT(l1, vgo);
  const double tb2 = 90.0 * (1.0 - std::exp(-(vgo - l1) / 3000.0));
  EXPECT_NEAR(ti.tgo, tb1 + tb2, 1e-9);
  const double tgo = tb1 + tb2;
  double m[4] = {0, 0, 0, 0};
  testing_support::SimpsonMoments(0.0, tb1, 2800.0, tau1, m);
  testing_support::SimpsonMoments(tb1, tgo, 3000.0, 90.0, m);
  const double rel = 1e-9;
  EXPECT_NEAR(ti.l, m[0], rel * m[0]);
  EXPECT_NEAR(ti.l, vgo, 1e-9 * vgo);
  EXPECT_NEAR(ti.j, m[1], rel * m[1]);
  EXPECT_NEAR(ti.h, m[2], rel * m[2]);
  EXPECT_NEAR(ti.s, tgo * m[0] - m[1], rel * ti.s);
  EXPECT_NEAR(ti.q, tgo * m[1] - m[2], rel * ti.q);
  EXPECT_NEAR(ti.p, tgo * m[2] - m[3], rel * ti.p);
}

// A motor far from burning out (tb / tau = 1e-4): the moments' closed form cancels to nothing
// there, the series must not. Closed forms of constant acceleration a = vex / tau to O(x).
TEST(Ltg, ThrustIntegralsOfALongBurningMotor) {
  LtgParams p;
  p.stages = {{3e9, 1e9, 1e6}};
  const ThrustIntegrals ti = ComputeThrustIntegrals(p, 0.0, 0.0, 300.0);
  const double a = 3.0, t = 100.0 * (1.0 - 0.5e-7);  // tgo from the rocket equation
  EXPECT_NEAR(ti.tgo, t, 1e-6);
  EXPECT_NEAR(ti.l, 300.0, 1e-9);
  EXPECT_NEAR(ti.j, a * t * t / 2, 1e-6 * a * t * t);
  EXPECT_NEAR(ti.h, a * t * t * t / 3, 1e-6 * a * t * t * t);
  EXPECT_NEAR(ti.q, a * t * t * t / 6, 1e-6 * a * t * t * t);
  EXPECT_NEAR(ti.p, a * std::pow(t, 4) / 12, 1e-6 * a * std::pow(t, 4));
}

// The measured acceleration replaces the stored tau once the stage has settled.
TEST(Ltg, ThrustIntegralsUseMeasuredAcceleration) {
  LtgParams p;
  p.stages = {{3000.0, 100.0, 80.0}};
  const ThrustIntegrals a = ComputeThrustIntegrals(p, 5.0, 3000.0 / 60.0, 1000.0);
  // tau = vex / a = 60 s: tgo from the rocket equation with that tau.
  EXPECT_NEAR(a.tgo, 60.0 * (1.0 - std::exp(-1000.0 / 3000.0)), 1e-9);
  // Before the ignition delay has passed the stored tau (less the time burned) is used.
  const ThrustIntegrals b = ComputeThrustIntegrals(p, 0.05, 3000.0 / 60.0, 1000.0);
  EXPECT_NEAR(b.tgo, 99.95 * (1.0 - std::exp(-1000.0 / 3000.0)), 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Kepler propagation.
constexpr double kGm = 3.986004418e14;

TEST(Kepler, CircularOrbitQuarterPeriod) {
  const double r0 = 7.0e6;
  const double vc = std::sqrt(kGm / r0);
  const double period = 2 * kPi * std::sqrt(r0 * r0 * r0 / kGm);
  const OrbitState s{{r0, 0, 0}, {0, vc, 0}};
  const OrbitState q = KeplerPropagate(s, period / 4, kGm);
  EXPECT_NEAR(q.r_m.x(), 0.0, 1e-6 * r0);
  EXPECT_NEAR(q.r_m.y(), r0, 1e-6 * r0);
  EXPECT_NEAR(q.v_mps.x(), -vc, 1e-9 * vc * 1e3);
  const OrbitState full = KeplerPropagate(s, period, kGm);
  EXPECT_NEAR((full.r_m - s.r_m).norm(), 0.0, 1e-3);
}

// Osculating elements against the closed forms (Vallado, 4th ed., sec. 2.5): a state at perigee
// of an ellipse of perigee radius rp and eccentricity e has speed sqrt(gm (1 + e) / rp); its
// apogee radius is rp (1 + e) / (1 - e). The plane through the x axis tilted by i about it has
// inclination i. Relative tolerance 1e-12 (a few ulps through the energy).
TEST(Kepler, OsculatingOrbitOfAPerigeeState) {
  const double rp = 6.6e6, e = 0.3, incl = 0.6;
  const double vp = std::sqrt(kGm * (1 + e) / rp);
  const Eigen::Vector3d r(rp, 0, 0);
  const Eigen::Vector3d v = vp * Eigen::Vector3d(0, std::cos(incl), std::sin(incl));
  const OsculatingElements o = OsculatingOrbit(r, v, kGm);
  EXPECT_NEAR(o.eccentricity, e, 1e-12);
  EXPECT_NEAR(o.semi_major_axis_m, rp / (1 - e), 1e-12 * rp);
  EXPECT_NEAR(o.perigee_radius_m, rp, 1e-12 * rp);
  EXPECT_NEAR(o.apogee_radius_m, rp * (1 + e) / (1 - e), 1e-12 * rp);
  EXPECT_NEAR(o.inclination_rad, incl, 1e-12);
  // A circular equatorial orbit: e = 0 (clamped, never NaN), both apsides at r.
  const OsculatingElements c = OsculatingOrbit(r, {0, std::sqrt(kGm / rp), 0}, kGm);
  EXPECT_NEAR(c.eccentricity, 0.0, 1e-7);
  EXPECT_NEAR(c.perigee_radius_m, rp, 1e-6 * rp);
  EXPECT_NEAR(c.apogee_radius_m, rp, 1e-6 * rp);
  EXPECT_EQ(c.inclination_rad, 0.0);
}

// An ellipse: Kepler's equation solved by hand for the time from perigee to a true anomaly.
TEST(Kepler, EllipseMatchesKeplersEquation) {
  const double rp = 6.6e6, e = 0.3;
  const double a = rp / (1 - e);
  const double vp = std::sqrt(kGm * (1 + e) / rp);
  const double nu = 2.0;  // rad
  const double ecc_anom = 2 * std::atan(std::sqrt((1 - e) / (1 + e)) * std::tan(nu / 2));
  const double mean_anom = ecc_anom - e * std::sin(ecc_anom);
  const double t = mean_anom * std::sqrt(a * a * a / kGm);
  const OrbitState q = KeplerPropagate({{rp, 0, 0}, {0, vp, 0}}, t, kGm);
  const double r = a * (1 - e * e) / (1 + e * std::cos(nu));
  EXPECT_NEAR(q.r_m.norm(), r, 1e-6);
  EXPECT_NEAR(std::atan2(q.r_m.y(), q.r_m.x()), nu, 1e-11);
}

// General orbits (elliptic, hyperbolic, backward in time) against a fine RK4 of the two-body
// problem; energy and angular momentum conserved.
TEST(Kepler, MatchesNumericalTwoBody) {
  const std::vector<OrbitState> starts = {
      {{6.5e6, 1.0e6, -3.0e5}, {-1200.0, 7300.0, 900.0}},  // ellipse
      {{6.6e6, 0.0, 0.0}, {500.0, 11800.0, 1500.0}},       // hyperbola
      {{6.47e6, 2.0e5, 1.0e5}, {300.0, 6600.0, 100.0}},    // sub-orbital (the SLV's case)
  };
  for (const OrbitState& s0 : starts) {
    for (double dt : {150.0, -150.0, 1000.0}) {
      Eigen::Vector3d r = s0.r_m, v = s0.v_mps;
      const int n = 20000;
      const double h = dt / n;
      const auto g = [](const Eigen::Vector3d& x) {
        return Eigen::Vector3d(-kGm / std::pow(x.norm(), 3) * x);
      };
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d k1r = v, k1v = g(r);
        const Eigen::Vector3d k2r = v + 0.5 * h * k1v, k2v = g(r + 0.5 * h * k1r);
        const Eigen::Vector3d k3r = v + 0.5 * h * k2v, k3v = g(r + 0.5 * h * k2r);
        const Eigen::Vector3d k4r = v + h * k3v, k4v = g(r + h * k3r);
        r += h / 6 * (k1r + 2 * k2r + 2 * k3r + k4r);
        v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      }
      const OrbitState q = KeplerPropagate(s0, dt, kGm);
      EXPECT_NEAR((q.r_m - r).norm(), 0.0, 1e-3) << "dt " << dt;
      EXPECT_NEAR((q.v_mps - v).norm(), 0.0, 1e-6) << "dt " << dt;
      const double e0 = 0.5 * s0.v_mps.squaredNorm() - kGm / s0.r_m.norm();
      const double e1 = 0.5 * q.v_mps.squaredNorm() - kGm / q.r_m.norm();
      EXPECT_NEAR(e1, e0, 1e-9 * std::abs(e0));
      EXPECT_NEAR((q.r_m.cross(q.v_mps) - s0.r_m.cross(s0.v_mps)).norm(), 0.0,
                  1e-10 * s0.r_m.cross(s0.v_mps).norm());
      // Back again.
      const OrbitState b = KeplerPropagate(q, -dt, kGm);
      EXPECT_NEAR((b.r_m - s0.r_m).norm(), 0.0, 1e-4);
    }
  }
}

}  // namespace
}  // namespace rocket6::gnc

namespace rocket6::gnc {
namespace {

// Orbit figures over the WGS84 ellipsoid against closed forms. A polar orbit with its perigee
// over the north pole (perigee radius b + 300 km, e = 0.1): the apsides lie over the poles, so
// their geodetic altitudes are the radii minus the polar radius b exactly (not the equatorial
// radius a, 21.4 km more).
TEST(OrbitFigures, ApsisAltitudesAreAboveTheEllipsoidUnderEachApsis) {
  frames::EarthParams earth;
  const double b = earth.semi_major_axis_m * (1.0 - earth.flattening);
  const double mu = earth.gm_m3ps2;
  const double rp = b + 300e3, e = 0.1;
  const double vp = std::sqrt(mu * (1 + e) / rp);
  const OrbitFigures f = OrbitFiguresOf({0, 0, rp}, {vp, 0, 0}, 0.0, earth);
  EXPECT_NEAR(f.elements.perigee_radius_m, rp, 1e-6);
  EXPECT_NEAR(f.perigee_altitude_m, 300e3, 1e-3);
  const double ra = rp * (1 + e) / (1 - e);
  EXPECT_NEAR(f.elements.apogee_radius_m, ra, 1e-5);
  EXPECT_NEAR(f.apogee_altitude_m, ra - b, 1e-3);
  EXPECT_FALSE(f.suborbital);
  EXPECT_FALSE(f.impact.has_value());
}

// A suborbital state at the apogee of an equatorial ellipse, 100 km above the equator at 90 %
// of the circular speed: e = 1 - v^2 r / mu, a = r / (1 + e); the ellipse meets the equatorial
// radius R at true anomaly nu with cos nu = (a (1 - e^2) / R - 1) / e on the way down
// (pi < nu < 2 pi), eccentric anomaly cos E = (1 - R / a) / e, and Kepler's equation gives the
// time from the apogee (M = pi): dt = (E - e sin E - pi) sqrt(a^3 / mu). The impact longitude
// is the angle flown, nu - pi, less the Earth's turn omega (t0 + dt). Tolerances: 10 us of the
// bisection and the propagation, 1e-8 rad (6 cm).
TEST(OrbitFigures, SuborbitalImpactMatchesKeplersEquation) {
  frames::EarthParams earth;
  const double mu = earth.gm_m3ps2, R = earth.semi_major_axis_m;
  const double r0 = R + 100e3, v0 = 0.9 * std::sqrt(mu / r0), t0 = 100.0;
  const OrbitFigures f = OrbitFiguresOf({r0, 0, 0}, {0, v0, 0}, t0, earth);
  const double e = 1 - v0 * v0 * r0 / mu, a = r0 / (1 + e);
  EXPECT_NEAR(f.elements.eccentricity, e, 1e-12);
  EXPECT_NEAR(f.apogee_altitude_m, 100e3, 1e-3);
  EXPECT_NEAR(f.perigee_altitude_m, a * (1 - e) - R, 1e-3);
  EXPECT_TRUE(f.suborbital);
  ASSERT_TRUE(f.impact.has_value());
  const double pi = std::numbers::pi;
  const double nu = 2 * pi - std::acos((a * (1 - e * e) / R - 1) / e);
  const double E = 2 * pi - std::acos((1 - R / a) / e);
  const double dt = (E - e * std::sin(E) - pi) * std::sqrt(a * a * a / mu);
  EXPECT_NEAR(f.impact->time_s, t0 + dt, 1e-5);
  EXPECT_NEAR(f.impact->lat_rad, 0.0, 1e-9);
  const double lon = std::remainder(nu - pi - earth.omega_radps * (t0 + dt), 2 * pi);
  EXPECT_NEAR(std::remainder(f.impact->lon_rad - lon, 2 * pi), 0.0, 1e-8);
}

}  // namespace
}  // namespace rocket6::gnc
