#include "env/turbulence.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/constants.hpp"
#include "core/error.hpp"

namespace rocket6::env {

namespace {

constexpr double kSqrt3 = std::numbers::sqrt3;

// MIL-F-8785C altitude bands and the medium/high-altitude scale length [ft].
constexpr double kLowTopFt = 1000.0;
constexpr double kHighBottomFt = 2000.0;
constexpr double kHighLengthFt = 1750.0;
constexpr double kMinHeightFt = 10.0;  // lower limit of the low-altitude model

/// I_n(a) = integral_0^a x^n e^{-2x} dx for n = 0, 1, 2.
struct ExpMoments {
  double i0, i1, i2;
};

ExpMoments ExpMomentIntegrals(double a) {
  if (a < 0.5) {
    // Power series of e^{-2x}: I_n = sum_k (-2)^k a^{n+k+1} / (k! (n+k+1)). For 2a < 1 the terms
    // fall monotonically; 25 terms leave a remainder below (2a)^25/25! < 1e-25 relative. The
    // closed forms below cancel catastrophically here (I2 ~ a^3/3).
    // The sum stops where the terms can no longer change it: once each of the three is below a
    // quarter of its sum's unit in the last place (|sum| 2^-54), every later one, smaller still,
    // rounds back to the same sum (even across a power of two, where the spacing below halves),
    // so the sums are those of all 25 terms to the last bit. The shipped gust's a = V h / L of
    // 0.01 to 0.3 stops after 8 to 16 terms: the 75 divisions were 3 % of a campaign's time.
    ExpMoments m{0.0, 0.0, 0.0};
    double c = a;  // (-2)^k a^{k+1} / k!
    for (int k = 0; k < 25; ++k) {
      const double t0 = c / (k + 1);
      const double t1 = c * a / (k + 2);
      const double t2 = c * a * a / (k + 3);
      if (k > 0 && std::abs(t0) <= std::abs(m.i0) * 0x1p-54 &&
          std::abs(t1) <= std::abs(m.i1) * 0x1p-54 && std::abs(t2) <= std::abs(m.i2) * 0x1p-54) {
        break;
      }
      m.i0 += t0;
      m.i1 += t1;
      m.i2 += t2;
      c *= -2.0 * a / (k + 1);
    }
    return m;
  }
  const double e = std::exp(-2.0 * a);
  return {0.5 * (1.0 - e), 0.25 * (1.0 - e * (1.0 + 2.0 * a)),
          0.25 * (1.0 - e * (1.0 + 2.0 * a + 2.0 * a * a))};
}

/// Advances the second-order form by one exact step with the deviates g1, g2 ~ N(0, 1).
void StepSecondOrder(double vl, double h, double g1, double g2, DrydenFilterState& s) {
  const DrydenDiscreteModel m = DiscretizeDrydenSecondOrder(vl, h);
  const double t1 = m.phi(0, 0) * s.tau1 + m.phi(0, 1) * s.tau2 + m.noise_chol(0, 0) * g1;
  const double t2 = m.phi(1, 0) * s.tau1 + m.phi(1, 1) * s.tau2 + m.noise_chol(1, 0) * g1 +
                    m.noise_chol(1, 1) * g2;
  s.tau1 = t1;
  s.tau2 = t2;
}

/// A draw from the stationary distribution diag(pi vl/4, pi vl^3/4) of the second-order form.
DrydenFilterState StationarySecondOrder(double vl, double g1, double g2) {
  return {std::sqrt(core::kPi * vl / 4.0) * g1, std::sqrt(core::kPi * vl * vl * vl / 4.0) * g2};
}

}  // namespace

DrydenDiscreteModel DiscretizeDrydenSecondOrder(double vl_per_s, double h_s) {
  ROCKET6_CHECK(vl_per_s > 0.0 && h_s > 0.0);
  const double vl = vl_per_s;
  const double a = vl * h_s;
  const double e = std::exp(-a);
  DrydenDiscreteModel m;
  m.phi << e * (1.0 + a), e * h_s, -e * vl * vl * h_s, e * (1.0 - a);

  // Qd = pi vl^4 integral_0^h e^{-2 vl s} [s, 1 - vl s]^T [s, 1 - vl s] ds, since
  // e^{A s} B = vl^2 e^{-vl s} [s, 1 - vl s]^T; substituting x = vl s gives the I_n.
  const ExpMoments im = ExpMomentIntegrals(a);
  const double q11 = core::kPi * vl * im.i2;
  const double q12 = core::kPi * vl * vl * (im.i1 - im.i2);
  const double q22 = core::kPi * vl * vl * vl * (im.i0 - 2.0 * im.i1 + im.i2);
  // 2x2 Cholesky. Qd is positive definite for h > 0; the max() only guards rounding (the
  // Schur complement is about a quarter of q22 for small a, so no cancellation).
  const double l11 = std::sqrt(q11);
  const double l21 = q12 / l11;
  const double l22 = std::sqrt(std::max(0.0, q22 - l21 * l21));
  m.noise_chol << l11, 0.0, l21, l22;
  return m;
}

double DrydenSecondOrderOutput(const DrydenFilterState& s, double vl_per_s) {
  return std::sqrt(1.0 / (core::kPi * vl_per_s)) * (s.tau1 + kSqrt3 * s.tau2 / vl_per_s);
}

DrydenGust::DrydenGust(const DrydenGustParams& params, uint64_t seed)
    : params_(params), stream_(seed) {
  ROCKET6_CHECK(params_.sigma_mps >= 0.0 && params_.length_m > 0.0 &&
                params_.min_airspeed_mps > 0.0 && params_.rate.period.us > 0);
}

bool DrydenGust::Update(core::SimTime now, double airspeed_mps) {
  if (!params_.rate.Due(now)) return false;
  const double vl = std::max(airspeed_mps, params_.min_airspeed_mps) / params_.length_m;
  if (!started_) {
    if (params_.stationary_start) {
      const double g1 = stream_.Gaussian();
      const double g2 = stream_.Gaussian();
      state_ = StationarySecondOrder(vl, g1, g2);
    }
    started_ = true;
  } else {
    ROCKET6_CHECK(now - last_ == params_.rate.period);
    const double g1 = stream_.Gaussian();
    const double g2 = stream_.Gaussian();
    StepSecondOrder(vl, params_.rate.period.Seconds(), g1, g2, state_);
  }
  last_ = now;
  gust_mps_ = params_.sigma_mps * DrydenSecondOrderOutput(state_, vl);
  return true;
}

Eigen::Vector3d DrydenGustInLoadFactorPlaneB(double gust_mps, double alpha_prime_rad,
                                             double phi_prime_rad) {
  const double ca = std::cos(alpha_prime_rad);
  return gust_mps * Eigen::Vector3d(-std::sin(alpha_prime_rad), std::sin(phi_prime_rad) * ca,
                                    std::cos(phi_prime_rad) * ca);
}

MilDrydenScales MilDrydenScalesAt(const MilDrydenParams& p, double alt_m) {
  // Low-altitude model at height h_ft [ft]; lengths returned in ft, sigmas in m/s.
  const auto low = [&p](double h_ft) {
    const double h = std::max(h_ft, kMinHeightFt);
    const double d = 0.177 + 0.000823 * h;
    const double sigma_w = 0.1 * p.wind_at_20ft_mps;
    const double sigma_uv = sigma_w / std::pow(d, 0.4);
    const double l_uv = h / std::pow(d, 1.2);
    return MilDrydenScales{l_uv, l_uv, h, sigma_uv, sigma_uv, sigma_w};
  };
  const auto high = [&p](double h_m) {
    const double s = p.sigma_high_mps.Eval(h_m);
    return MilDrydenScales{kHighLengthFt, kHighLengthFt, kHighLengthFt, s, s, s};
  };

  const double h_ft = alt_m / core::kFtToM;
  MilDrydenScales r;
  if (h_ft <= kLowTopFt) {
    r = low(h_ft);
  } else if (h_ft >= kHighBottomFt) {
    r = high(alt_m);
  } else {
    const MilDrydenScales lo = low(kLowTopFt);
    const MilDrydenScales hi = high(kHighBottomFt * core::kFtToM);
    const double w = (h_ft - kLowTopFt) / (kHighBottomFt - kLowTopFt);
    const auto mix = [w](double x0, double x1) { return x0 + w * (x1 - x0); };
    r = {mix(lo.length_u_m, hi.length_u_m),   mix(lo.length_v_m, hi.length_v_m),
         mix(lo.length_w_m, hi.length_w_m),   mix(lo.sigma_u_mps, hi.sigma_u_mps),
         mix(lo.sigma_v_mps, hi.sigma_v_mps), mix(lo.sigma_w_mps, hi.sigma_w_mps)};
  }
  r.length_u_m *= core::kFtToM;
  r.length_v_m *= core::kFtToM;
  r.length_w_m *= core::kFtToM;
  return r;
}

MilDryden::MilDryden(const MilDrydenParams& params, uint64_t seed)
    : params_(params), stream_(seed) {
  ROCKET6_CHECK(params_.wind_at_20ft_mps >= 0.0 && !params_.sigma_high_mps.empty() &&
                params_.min_airspeed_mps > 0.0 && params_.rate.period.us > 0);
}

bool MilDryden::Update(core::SimTime now, double airspeed_mps, double alt_m) {
  if (!params_.rate.Due(now)) return false;
  const MilDrydenScales sc = MilDrydenScalesAt(params_, alt_m);
  const double v = std::max(airspeed_mps, params_.min_airspeed_mps);
  const double vl_v = v / sc.length_v_m;
  const double vl_w = v / sc.length_w_m;
  // Fixed draw order u, v, v, w, w at every tick, so the stream position never depends on the
  // branch taken.
  const double gu = stream_.Gaussian();
  const double gv1 = stream_.Gaussian();
  const double gv2 = stream_.Gaussian();
  const double gw1 = stream_.Gaussian();
  const double gw2 = stream_.Gaussian();
  if (!started_) {
    if (params_.stationary_start) {
      u_ = gu;
      v_ = StationarySecondOrder(vl_v, gv1, gv2);
      w_ = StationarySecondOrder(vl_w, gw1, gw2);
    }
    started_ = true;
  } else {
    ROCKET6_CHECK(now - last_ == params_.rate.period);
    const double h = params_.rate.period.Seconds();
    const double x = v * h / sc.length_u_m;
    u_ = std::exp(-x) * u_ + std::sqrt(-std::expm1(-2.0 * x)) * gu;
    StepSecondOrder(vl_v, h, gv1, gv2, v_);
    StepSecondOrder(vl_w, h, gw1, gw2, w_);
  }
  last_ = now;
  gust_W_mps_ = {sc.sigma_u_mps * u_, sc.sigma_v_mps * DrydenSecondOrderOutput(v_, vl_v),
                 sc.sigma_w_mps * DrydenSecondOrderOutput(w_, vl_w)};
  return true;
}

}  // namespace rocket6::env
