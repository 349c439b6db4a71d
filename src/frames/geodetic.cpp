#include "frames/geodetic.hpp"

#include <cmath>
#include <limits>

namespace rocket6::frames {

Eigen::Vector3d GeodeticToEcef(const Geodetic& g, const EarthParams& earth) {
  const double e2 = earth.EccentricitySquared();
  const double a = earth.semi_major_axis_m;
  const double sin_lat = std::sin(g.lat_rad);
  const double cos_lat = std::cos(g.lat_rad);
  // Radius of curvature in the prime vertical.
  const double n = a / std::sqrt(1.0 - e2 * sin_lat * sin_lat);
  return {(n + g.alt_m) * cos_lat * std::cos(g.lon_rad),
          (n + g.alt_m) * cos_lat * std::sin(g.lon_rad), (n * (1.0 - e2) + g.alt_m) * sin_lat};
}

namespace {

// Fixed-point iteration on latitude: the fallback deep inside the Earth, where the closed
// form below does not apply.
Geodetic EcefToGeodeticIterative(const Eigen::Vector3d& r_E, const EarthParams& earth) {
  const double e2 = earth.EccentricitySquared();
  const double a = earth.semi_major_axis_m;
  const double p = std::hypot(r_E.x(), r_E.y());
  const double z = r_E.z();
  Geodetic g;
  g.lon_rad = std::atan2(r_E.y(), r_E.x());
  // Start from the geodetic latitude of a point on the surface (h = 0).
  double lat = std::atan2(z, p * (1.0 - e2));
  for (int i = 0; i < 30; ++i) {
    const double s = std::sin(lat);
    const double n = a / std::sqrt(1.0 - e2 * s * s);
    const double next = std::atan2(z + e2 * n * s, p);
    const bool converged = std::abs(next - lat) < 1e-14;
    lat = next;
    if (converged) break;
  }
  const double s = std::sin(lat);
  const double c = std::cos(lat);
  g.lat_rad = lat;
  // Height along the normal; well-conditioned at every latitude (no division by cos(lat)).
  g.alt_m = p * c + z * s - a * std::sqrt(1.0 - e2 * s * s);
  return g;
}

}  // namespace

namespace {

// T_DE from the sines and cosines of latitude and longitude.
Eigen::Matrix3d LocalLevelDcm(double sl, double cl, double so, double co) {
  Eigen::Matrix3d t;
  t << -sl * co, -sl * so, cl,  //
      -so, co, 0.0,             //
      -cl * co, -cl * so, -sl;
  return t;
}

}  // namespace

LocalLevel EcefToLocalLevel(const Eigen::Vector3d& r_E, const EarthParams& earth,
                            GeodeticAngles angles) {
  const bool with_angles = angles != GeodeticAngles::kNone;
  const double a = earth.semi_major_axis_m;
  const double e2 = earth.EccentricitySquared();
  const double x = r_E.x(), y = r_E.y(), z = r_E.z();
  const double xy = std::sqrt(x * x + y * y);  // hypot's overflow care is not needed here
  LocalLevel out;
  Geodetic& g = out.geodetic;
  g.lon_rad = angles == GeodeticAngles::kLatitudeAndLongitude
                  ? std::atan2(y, x)
                  : std::numeric_limits<double>::quiet_NaN();
  const double co = xy > 0.0 ? x / xy : 1.0, so = xy > 0.0 ? y / xy : 0.0;
  double sl, cl;
  if (e2 == 0.0) {  // a sphere
    const double rn = r_E.norm();
    g.lat_rad = std::atan2(z, xy);
    g.alt_m = rn - a;
    sl = rn > 0.0 ? z / rn : 0.0;
    cl = rn > 0.0 ? xy / rn : 1.0;
  } else if (x * x + y * y + z * z >= 0.25 * a * a) {
    // Bowring's iteration (Survey Review 23, 323-327, 1976) on the reduced latitude beta,
    // tan(beta) = (b/a) tan(lat), with beta and lat carried as unnormalised directions (no
    // trigonometric function, no division but the normalisations), two passes from
    // tan(beta) = a z / (b p): from half the Earth's radius outward it agrees with Vermeille's
    // closed form to 4.4e-16 in sin(lat) and cos(lat) and 5 nm in height (rounding; measured
    // on 10^5 random points at each of |r| / a = 0.5 ... 5), at half its cost.
    const double f = earth.flattening;
    const double b = a * (1.0 - f);  // the polar radius, sqrt(1 - e^2) = 1 - f
    const double e2_a = e2 * a, ep2_b = e2 * a / (1.0 - f);  // e'^2 b = e^2 a / (1 - f)
    double cb = b * xy, sb = a * z, n = 0.0, d = 0.0;
    for (int pass = 0; pass < 2; ++pass) {
      const double inv = 1.0 / std::sqrt(cb * cb + sb * sb);
      const double c = cb * inv, s = sb * inv;
      n = z + ep2_b * s * s * s;  // tan(lat) = n / d
      d = xy - e2_a * c * c * c;
      cb = a * d;
      sb = b * n;
    }
    const double inv = 1.0 / std::sqrt(n * n + d * d);
    sl = n * inv;
    cl = d * inv;
    g.lat_rad = with_angles ? std::atan2(n, d) : std::numeric_limits<double>::quiet_NaN();
    g.alt_m = xy * cl + z * sl - a * std::sqrt(1.0 - e2 * sl * sl);
  } else {
    // Deeper: Vermeille's closed form (J. Geodesy 76, 451-454, 2002; 85, 105-117, 2011): exact,
    // one cube root and no iteration; valid outside a small region about the centre (r > 0).
    const double e4 = e2 * e2;
    const double p = (xy * xy) / (a * a);
    const double q = (1.0 - e2) * z * z / (a * a);
    const double r = (p + q - e4) / 6.0;
    if (r <= 0.0) {
      g = EcefToGeodeticIterative(r_E, earth);
      sl = std::sin(g.lat_rad);
      cl = std::cos(g.lat_rad);
    } else {
      const double s = e4 * p * q / (4.0 * r * r * r);
      const double t = std::cbrt(1.0 + s + std::sqrt(s * (2.0 + s)));
      const double u = r * (1.0 + t + 1.0 / t);
      const double v = std::sqrt(u * u + e4 * q);
      const double w = e2 * (u + v - q) / (2.0 * v);
      const double k = std::sqrt(u + v + w * w) - w;
      const double d = k * xy / (k + e2);
      const double dz = std::sqrt(d * d + z * z);
      // lat = 2 atan2(z, d + dz) = atan2(z, d): its sine and cosine are z/dz and d/dz.
      g.lat_rad =
          with_angles ? 2.0 * std::atan2(z, d + dz) : std::numeric_limits<double>::quiet_NaN();
      g.alt_m = (k + e2 - 1.0) / k * dz;
      sl = z / dz;
      cl = d / dz;
    }
  }
  out.T_DE = LocalLevelDcm(sl, cl, so, co);
  return out;
}

Geodetic EcefToGeodetic(const Eigen::Vector3d& r_E, const EarthParams& earth) {
  return EcefToLocalLevel(r_E, earth).geodetic;
}

Eigen::Matrix3d T_DE(double lat_rad, double lon_rad) {
  return LocalLevelDcm(std::sin(lat_rad), std::cos(lat_rad), std::sin(lon_rad), std::cos(lon_rad));
}

Eigen::Matrix3d T_EI(double t_s, const EarthParams& earth) {
  const double angle = earth.omega_radps * t_s;
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d t;
  t << c, s, 0.0,  //
      -s, c, 0.0,  //
      0.0, 0.0, 1.0;
  return t;
}

}  // namespace rocket6::frames
