#include "gnc/kepler.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "frames/geodetic.hpp"

namespace rocket6::gnc {
namespace {

// Stumpff functions C(z) = (1 - cos sqrt z)/z and S(z) = (sqrt z - sin sqrt z)/sqrt(z)^3, with
// their hyperbolic forms for z < 0 and series near 0 (where the closed forms lose digits).
void Stumpff(double z, double& c, double& s) {
  if (z > 1e-6) {
    const double q = std::sqrt(z);
    c = (1.0 - std::cos(q)) / z;
    s = (q - std::sin(q)) / (q * q * q);
  } else if (z < -1e-6) {
    const double q = std::sqrt(-z);
    c = (std::cosh(q) - 1.0) / (-z);
    s = (std::sinh(q) - q) / (q * q * q);
  } else {
    c = 0.5 - z / 24.0 + z * z / 720.0;
    s = 1.0 / 6.0 - z / 120.0 + z * z / 5040.0;
  }
}

}  // namespace

OrbitState KeplerPropagate(const OrbitState& s0, double dt_s, double gm) {
  const Eigen::Vector3d& r0 = s0.r_m;
  const Eigen::Vector3d& v0 = s0.v_mps;
  const double r0n = r0.norm();
  const double sqrt_mu = std::sqrt(gm);
  const double vr0 = r0.dot(v0) / r0n;
  const double alpha = 2.0 / r0n - v0.squaredNorm() / gm;  // 1 / semi-major axis

  // Universal anomaly chi from Kepler's equation in universal form, by Newton's method
  // started from the elliptic estimate sqrt(mu) |alpha| dt.
  double chi = sqrt_mu * std::abs(alpha) * dt_s;
  if (std::abs(alpha) < 1e-12) chi = sqrt_mu * dt_s / r0n;
  double c = 0.0, s = 0.0;
  for (int i = 0; i < 50; ++i) {
    const double chi2 = chi * chi;
    const double z = alpha * chi2;
    Stumpff(z, c, s);
    const double f = r0n * vr0 / sqrt_mu * chi2 * c + (1.0 - alpha * r0n) * chi2 * chi * s +
                     r0n * chi - sqrt_mu * dt_s;
    const double df =
        r0n * vr0 / sqrt_mu * chi * (1.0 - z * s) + (1.0 - alpha * r0n) * chi2 * c + r0n;
    const double step = f / df;
    chi -= step;
    if (std::abs(step) < 1e-12 * std::max(1.0, std::abs(chi))) break;
  }
  const double chi2 = chi * chi;
  Stumpff(alpha * chi2, c, s);
  // Lagrange coefficients.
  const double f = 1.0 - chi2 / r0n * c;
  const double g = dt_s - chi2 * chi / sqrt_mu * s;
  OrbitState out;
  out.r_m = f * r0 + g * v0;
  const double rn = out.r_m.norm();
  const double fdot = sqrt_mu / (rn * r0n) * (alpha * chi2 * chi * s - chi);
  const double gdot = 1.0 - chi2 / rn * c;
  out.v_mps = fdot * r0 + gdot * v0;
  return out;
}

OsculatingElements OsculatingOrbit(const Eigen::Vector3d& r_m, const Eigen::Vector3d& v_mps,
                                   double gm) {
  const Eigen::Vector3d& r = r_m;
  const Eigen::Vector3d& v = v_mps;
  const double mu = gm;
  const Eigen::Vector3d h = r.cross(v);
  const double energy = 0.5 * v.squaredNorm() - mu / r.norm();
  OsculatingElements o;
  const double a = -mu / (2.0 * energy);
  const double ecc = std::sqrt(std::max(0.0, 1.0 + 2.0 * energy * h.squaredNorm() / (mu * mu)));
  o.semi_major_axis_m = a;
  o.eccentricity = ecc;
  o.perigee_radius_m = a * (1.0 - ecc);
  o.apogee_radius_m = a * (1.0 + ecc);
  o.inclination_rad = std::acos(h.z() / h.norm());
  return o;
}

namespace {

// The geodetic altitude of an inertial position: the ellipsoid is symmetric about the spin
// axis, so the altitude does not depend on the Earth's rotation angle.
double AltitudeOf(const Eigen::Vector3d& r_I, const frames::EarthParams& earth) {
  return frames::EcefToGeodetic(r_I, earth).alt_m;
}

}  // namespace

OrbitFigures OrbitFiguresOf(const Eigen::Vector3d& r_BI_I, const Eigen::Vector3d& v_BI_I,
                            double t_s, const frames::EarthParams& earth) {
  const double mu = earth.gm_m3ps2;
  OrbitFigures f;
  f.elements = OsculatingOrbit(r_BI_I, v_BI_I, mu);
  // The eccentricity vector points at the perigee (Vallado, algorithm 9).
  const Eigen::Vector3d e_vec =
      ((v_BI_I.squaredNorm() - mu / r_BI_I.norm()) * r_BI_I - r_BI_I.dot(v_BI_I) * v_BI_I) / mu;
  const Eigen::Vector3d u_p = e_vec.norm() > 1e-12 ? e_vec.normalized() : r_BI_I.normalized();
  f.perigee_altitude_m = AltitudeOf(f.elements.perigee_radius_m * u_p, earth);
  // A hyperbola has no apogee: a (1 + e) is negative there and says so.
  f.apogee_altitude_m = f.elements.eccentricity < 1.0
                            ? AltitudeOf(-f.elements.apogee_radius_m * u_p, earth)
                            : f.elements.apogee_radius_m;
  f.suborbital = f.perigee_altitude_m < 0.0 && f.elements.eccentricity < 1.0;
  if (!f.suborbital) return f;
  // March along the two-body trajectory in 10 s steps (at most one period) to the first point
  // below the ellipsoid, then bisect the crossing.
  const OrbitState s0{r_BI_I, v_BI_I};
  const double a = f.elements.semi_major_axis_m;
  const double period_s = 2.0 * core::kPi * std::sqrt(a * a * a / mu);
  constexpr double kMarchS = 10.0;
  double lo = 0.0, hi = -1.0;
  for (double dt = kMarchS; dt <= period_s + kMarchS; dt += kMarchS) {
    if (AltitudeOf(KeplerPropagate(s0, dt, mu).r_m, earth) < 0.0) {
      hi = dt;
      break;
    }
    lo = dt;
  }
  if (hi < 0.0) return f;  // never below it (a perigee that grazes): no impact point
  while (hi - lo > 1e-6) {
    const double mid = 0.5 * (lo + hi);
    (AltitudeOf(KeplerPropagate(s0, mid, mu).r_m, earth) < 0.0 ? hi : lo) = mid;
  }
  const double t_impact = t_s + hi;
  const Eigen::Vector3d r_E = frames::T_EI(t_impact, earth) * KeplerPropagate(s0, hi, mu).r_m;
  const frames::Geodetic g = frames::EcefToGeodetic(r_E, earth);
  f.impact = Impact{t_impact, g.lat_rad, g.lon_rad};
  return f;
}

}  // namespace rocket6::gnc
