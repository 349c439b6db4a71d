#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "core/random.hpp"
#include "env/turbulence.hpp"

namespace rocket6::env {
namespace {

constexpr double kPi = std::numbers::pi;
using core::SimTime;

// ---- statistics helpers -------------------------------------------------------------------

double Mean(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

// Biased sample autocovariance at lag m (the usual estimator).
double AutoCov(const std::vector<double>& x, double mean, int m) {
  double s = 0.0;
  for (std::size_t i = 0; i + m < x.size(); ++i) s += (x[i] - mean) * (x[i + m] - mean);
  return s / static_cast<double>(x.size());
}

// Large-sample variances of the sample statistics of a stationary Gaussian sequence with
// autocorrelation rho(k) (Bartlett 1946, as given in Box, Jenkins & Reinsel, Time Series
// Analysis, ch. 2), summed over |k| <= k_max where rho has decayed:
//   var(sample variance) / sigma^4 = (2/n) sum_k rho_k^2,
//   var(r_m) = (1/n) sum_k [rho_k^2 + rho_{k+m} rho_{k-m} - 4 rho_m rho_k rho_{k-m}
//                           + 2 rho_m^2 rho_k^2],
//   var(sample mean) / sigma^2 = (1/n) sum_k rho_k.
struct StatTolerances {
  double rel_var_of_variance;
  double var_of_mean_over_sigma2;
};
StatTolerances Bartlett(const std::function<double(int)>& rho, int k_max, int n) {
  double s2 = 0.0, s1 = 0.0;
  for (int k = -k_max; k <= k_max; ++k) {
    s2 += rho(k) * rho(k);
    s1 += rho(k);
  }
  return {2.0 * s2 / n, s1 / n};
}
double BartlettVarR(const std::function<double(int)>& rho, int m, int k_max, int n) {
  double s = 0.0;
  for (int k = -k_max; k <= k_max; ++k) {
    s += rho(k) * rho(k) + rho(k + m) * rho(k - m) - 4 * rho(m) * rho(k) * rho(k - m) +
         2 * rho(m) * rho(m) * rho(k) * rho(k);
  }
  return s / n;
}

// Checks sample sd and autocorrelation of x against the analytic rho (per sample lag) within
// 5 standard errors (a false failure has probability < 1e-6 per check; the seeds are fixed, so
// the result is reproducible anyway).
void ExpectStatistics(const std::vector<double>& x, double sigma,
                      const std::function<double(int)>& rho, int k_max,
                      const std::vector<int>& lags, const char* what) {
  const int n = static_cast<int>(x.size());
  const double m = Mean(x);
  const double c0 = AutoCov(x, m, 0);
  const StatTolerances tol = Bartlett(rho, k_max, n);
  // sd = sqrt(variance): relative SE of sd is half the relative SE of the variance.
  const double se_sd = 0.5 * sigma * std::sqrt(tol.rel_var_of_variance);
  EXPECT_NEAR(std::sqrt(c0), sigma, 5 * se_sd) << what;
  EXPECT_LT(5 * se_sd / sigma, 0.05) << what << ": test too short to resolve a few percent";
  EXPECT_NEAR(m, 0.0, 5 * sigma * std::sqrt(tol.var_of_mean_over_sigma2)) << what;
  for (int lag : lags) {
    const double r = AutoCov(x, m, lag) / c0;
    EXPECT_NEAR(r, rho(lag), 5 * std::sqrt(BartlettVarR(rho, lag, k_max, n)))
        << what << " lag " << lag;
  }
}

// ---- the exact discretisation -------------------------------------------------------------

// Reference: Van Loan's method (IEEE TAC 23(3), 1978): with C = [[-A, B q B^T], [0, A^T]] h,
// e^C = [[., F12], [0, F22]], Phi = F22^T and Qd = F22^T F12; the matrix exponential by Eigen's
// Pade scaling-and-squaring (unsupported/MatrixFunctions), independent of our closed forms.
// Tolerance: Phi 1e-12 relative to its largest element, Qd 1e-10 relative to
// sqrt(Q_ii Q_jj) per element (the two methods agree to 1e-12 or better on these cases).
TEST(DrydenDiscretisation, MatchesVanLoanMatrixExponential) {
  struct Case {
    double vl, h;
  };
  for (const Case c : {Case{2.0, 0.01}, Case{2.0, 0.25}, Case{2.0, 0.2499}, Case{0.01, 0.01},
                       Case{10.0, 0.3}, Case{1.0, 1e-3}, Case{50.0, 0.001}}) {
    Eigen::Matrix2d A;
    A << 0.0, 1.0, -c.vl * c.vl, -2.0 * c.vl;
    const Eigen::Vector2d B(0.0, c.vl * c.vl);
    Eigen::Matrix4d C = Eigen::Matrix4d::Zero();
    C.topLeftCorner<2, 2>() = -A * c.h;
    C.topRightCorner<2, 2>() = B * kPi * B.transpose() * c.h;
    C.bottomRightCorner<2, 2>() = A.transpose() * c.h;
    const Eigen::Matrix4d F = C.exp();
    const Eigen::Matrix2d phi_ref = F.bottomRightCorner<2, 2>().transpose();
    const Eigen::Matrix2d q_ref = phi_ref * F.topRightCorner<2, 2>();

    const DrydenDiscreteModel m = DiscretizeDrydenSecondOrder(c.vl, c.h);
    const Eigen::Matrix2d q = m.noise_chol * m.noise_chol.transpose();
    EXPECT_LT((m.phi - phi_ref).cwiseAbs().maxCoeff(), 1e-12 * phi_ref.cwiseAbs().maxCoeff())
        << "vl " << c.vl << " h " << c.h;
    // Each element against its own scale (Q11 ~ a^3 is tiny against Q22 ~ a for small a).
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        const double scale = std::sqrt(q_ref(i, i) * q_ref(j, j));
        EXPECT_NEAR(q(i, j), q_ref(i, j), 1e-10 * scale) << "vl " << c.vl << " h " << c.h;
      }
    }
  }
}

// Reference: the stationary covariance of the continuous filter, diag(pi vl/4, pi vl^3/4)
// (Lyapunov equation A P + P A^T + pi B B^T = 0, solved by hand), must be a fixed point of
// P = Phi P Phi^T + Qd for any period. Tolerance 1e-12 relative.
TEST(DrydenDiscretisation, StationaryCovarianceIsAFixedPoint) {
  for (const double vl : {0.05, 2.0, 30.0}) {
    for (const double h : {0.001, 0.01, 0.1, 1.0}) {
      const Eigen::Matrix2d p_inf =
          Eigen::Vector2d(kPi * vl / 4, kPi * vl * vl * vl / 4).asDiagonal();
      const DrydenDiscreteModel m = DiscretizeDrydenSecondOrder(vl, h);
      const Eigen::Matrix2d p_next =
          m.phi * p_inf * m.phi.transpose() + m.noise_chol * m.noise_chol.transpose();
      EXPECT_NEAR(p_next(0, 0), p_inf(0, 0), 1e-12 * p_inf(0, 0)) << vl << " " << h;
      EXPECT_NEAR(p_next(1, 1), p_inf(1, 1), 1e-12 * p_inf(1, 1)) << vl << " " << h;
      EXPECT_NEAR(p_next(0, 1), 0.0, 1e-12 * std::sqrt(p_inf(0, 0) * p_inf(1, 1)));
    }
  }
}

// The power series of the noise integrals stops where its terms can no longer change its sums:
// the same model, bit for bit, as one that sums all 25 terms (this test's long way round, the
// formulas of env/turbulence.cpp written out), for a = vl h across the series' range (a < 0.5),
// the gust task's a of about 0.02 most densely.
TEST(DrydenDiscretisation, TheSeriesStoppedEarlyIsTheSeriesOfAllItsTerms) {
  const auto long_way = [](double vl, double h) {
    const double a = vl * h;
    double i0 = 0.0, i1 = 0.0, i2 = 0.0, c = a;
    for (int k = 0; k < 25; ++k) {
      i0 += c / (k + 1);
      i1 += c * a / (k + 2);
      i2 += c * a * a / (k + 3);
      c *= -2.0 * a / (k + 1);
    }
    const double e = std::exp(-a);
    DrydenDiscreteModel m;
    m.phi << e * (1.0 + a), e * h, -e * vl * vl * h, e * (1.0 - a);
    const double q11 = kPi * vl * i2;
    const double q12 = kPi * vl * vl * (i1 - i2);
    const double q22 = kPi * vl * vl * vl * (i0 - 2.0 * i1 + i2);
    const double l11 = std::sqrt(q11);
    const double l21 = q12 / l11;
    m.noise_chol << l11, 0.0, l21, std::sqrt(std::max(0.0, q22 - l21 * l21));
    return m;
  };
  std::mt19937_64 rng(1225);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    // a from 1e-9 to 0.49, log-uniform (from 0.5 the closed forms serve), and half of them
    // between 0.005 and 0.05.
    const double a =
        i % 2 == 0 ? std::pow(10.0, -9.0 + u(rng) * 8.69) : 0.005 * std::pow(10.0, u(rng));
    const double h = i % 3 == 0 ? 0.01 : 0.001 + 0.1 * u(rng);
    const double vl = a / h;
    const DrydenDiscreteModel m = DiscretizeDrydenSecondOrder(vl, h);
    const DrydenDiscreteModel r = long_way(vl, h);
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(m.phi(k), r.phi(k)) << "vl " << vl << " h " << h;
      EXPECT_EQ(m.noise_chol(k), r.noise_chol(k)) << "vl " << vl << " h " << h;
    }
  }
}

// ---- the original's Dryden gust -----------------------------------------------------------

std::vector<double> RunGust(const DrydenGustParams& p, uint64_t seed, double airspeed, int n) {
  DrydenGust g(p, seed);
  std::vector<double> x;
  x.reserve(n);
  for (int64_t k = 0; static_cast<int>(x.size()) < n; ++k) {
    if (g.Update(SimTime{k * p.rate.period.us}, airspeed)) x.push_back(g.gust_mps());
  }
  return x;
}

// Reference: the Dryden transverse form's autocorrelation R(xi) = sigma^2 (1 - xi/(2L))
// e^{-xi/L}, xi = V dt (MIL-F-8785C; Hoblit, Gust Loads on Aircraft, 1988), and its variance
// sigma^2, for two task periods (vl h = 0.02 and 0.5: the exact discretisation does not degrade
// with a coarse period). Tolerances: 5 standard errors by Bartlett's formulas (~2 % on sigma for
// the fine period).
TEST(DrydenGust, StationarySigmaAndAutocorrelationForTwoPeriods) {
  const double V = 200.0, L = 100.0, sigma = 0.5;
  struct Case {
    int64_t period_us;
    int n;
  };
  for (const Case c : {Case{10000, 1000000}, Case{250000, 200000}}) {
    DrydenGustParams p;
    p.sigma_mps = sigma;
    p.length_m = L;
    p.rate = {SimTime{c.period_us}, SimTime{}};
    const std::vector<double> x =
        RunGust(p, core::StreamSeed(core::MixSeed(1234, 0), "turbulence"), V, c.n);
    const double h = c.period_us * 1e-6;
    const auto rho = [&](int k) {
      const double xi = V * std::abs(k) * h;
      return (1.0 - xi / (2 * L)) * std::exp(-xi / L);
    };
    const int k_max = static_cast<int>(40.0 * L / (V * h));  // rho < 1e-16 beyond
    // Lags xi = L/2, L, 2L (where R = 0), 3L.
    const int m1 = static_cast<int>(std::lround(0.5 * L / V / h));
    std::vector<int> lags{2 * m1, 4 * m1, 6 * m1};
    if (m1 > 0) lags.push_back(m1);
    ExpectStatistics(x, sigma, rho, k_max, lags, c.period_us == 10000 ? "h 10 ms" : "h 250 ms");
  }
}

// The noise realisation depends only on the seed and the task period: calling Update at every
// 1 ms or every 2 ms step gives bit-identical gusts at the 10 ms ticks, also while V changes.
TEST(DrydenGust, IndependentOfTheIntegrationStep) {
  DrydenGustParams p;
  p.rate = {SimTime{10000}, SimTime{}};
  DrydenGust fine(p, 11), coarse(p, 11);
  for (int64_t us = 0; us <= 2000000; us += 1000) {
    const double V = 50.0 + 1e-4 * us;
    fine.Update(SimTime{us}, V);
    if (us % 2000 == 0) {
      coarse.Update(SimTime{us}, V);
      ASSERT_EQ(fine.gust_mps(), coarse.gust_mps()) << us;
    }
  }
}

TEST(DrydenGust, StartAtRestAndAirspeedFloor) {
  DrydenGustParams p;
  p.stationary_start = false;
  DrydenGust g(p, 3);
  EXPECT_TRUE(g.Update(SimTime{0}, 0.0));
  EXPECT_EQ(g.gust_mps(), 0.0);  // the original's start: filter at rest
  for (int64_t k = 1; k <= 1000; ++k) {
    g.Update(SimTime{k * p.rate.period.us}, 0.0);  // V = 0: the floor keeps V/L > 0
    ASSERT_TRUE(std::isfinite(g.gust_mps()));
  }
  EXPECT_NE(g.gust_mps(), 0.0);
}

// Reference: MODELS.md 10.3, VTAB = tau [-sin a', sin phi' cos a', cos phi' cos a'], by hand.
TEST(DrydenGust, LoadFactorPlaneInjection) {
  const double d = kPi / 180;
  const Eigen::Vector3d v = DrydenGustInLoadFactorPlaneB(2.0, 30 * d, 90 * d);
  EXPECT_NEAR(v.x(), -1.0, 1e-15);
  EXPECT_NEAR(v.y(), std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(v.z(), 0.0, 1e-15);
  EXPECT_NEAR(DrydenGustInLoadFactorPlaneB(2.0, 0.3, -1.1).norm(), 2.0, 1e-15);
}

// ---- three-axis MIL-F-8785C ---------------------------------------------------------------

// Reference: MIL-F-8785C low-altitude formulas evaluated by hand (h in ft):
// h = 500 ft: L_u = L_v = 500/(0.177 + 0.4115)^1.2 ft = 287.9315 m, L_w = 152.4 m,
// sigma_u/sigma_w = 1/(0.5885)^0.4 = 1.236236; h = 1000 ft: every L = 304.8 m, sigma = 0.1 W20;
// h >= 2000 ft: L = 1750 ft = 533.4 m, sigma from the table; 1500 ft: midpoints; below 10 ft
// the 10 ft values (L_u = 23.0548 m). Tolerance 1e-6 relative (hand values to 7 digits).
TEST(MilDryden, ScaleLengthsAndIntensitiesVsAltitude) {
  MilDrydenParams p;
  p.wind_at_20ft_mps = 15.0;
  p.sigma_high_mps = core::Table1D({600.0, 10000.0}, {2.0, 4.0});
  const double ft = 0.3048;

  const MilDrydenScales s500 = MilDrydenScalesAt(p, 500 * ft);
  EXPECT_NEAR(s500.length_u_m, 287.931518, 1e-6 * 288);
  EXPECT_NEAR(s500.length_v_m, 287.931518, 1e-6 * 288);
  EXPECT_NEAR(s500.length_w_m, 152.4, 1e-9);
  EXPECT_NEAR(s500.sigma_w_mps, 1.5, 1e-12);
  EXPECT_NEAR(s500.sigma_u_mps, 1.5 * 1.236236076, 1e-6);
  EXPECT_NEAR(s500.sigma_v_mps, 1.5 * 1.236236076, 1e-6);

  const MilDrydenScales s1000 = MilDrydenScalesAt(p, 1000 * ft);
  EXPECT_NEAR(s1000.length_u_m, 304.8, 1e-9);
  EXPECT_NEAR(s1000.length_w_m, 304.8, 1e-9);
  EXPECT_NEAR(s1000.sigma_u_mps, 1.5, 1e-12);

  // 2000 ft = 609.6 m: sigma table at 609.6 m = 2 + 2 (9.6/9400).
  const double sig2000 = 2.0 + 2.0 * (609.6 - 600.0) / 9400.0;
  const MilDrydenScales s2000 = MilDrydenScalesAt(p, 2000 * ft);
  EXPECT_NEAR(s2000.length_u_m, 533.4, 1e-9);
  EXPECT_NEAR(s2000.length_v_m, 533.4, 1e-9);
  EXPECT_NEAR(s2000.length_w_m, 533.4, 1e-9);
  EXPECT_NEAR(s2000.sigma_v_mps, sig2000, 1e-12);

  const MilDrydenScales s1500 = MilDrydenScalesAt(p, 1500 * ft);
  EXPECT_NEAR(s1500.length_w_m, 0.5 * (304.8 + 533.4), 1e-9);
  EXPECT_NEAR(s1500.sigma_w_mps, 0.5 * (1.5 + sig2000), 1e-12);

  const MilDrydenScales s10k = MilDrydenScalesAt(p, 10000.0);
  EXPECT_NEAR(s10k.length_u_m, 533.4, 1e-9);
  EXPECT_NEAR(s10k.sigma_u_mps, 4.0, 1e-12);

  const MilDrydenScales s0 = MilDrydenScalesAt(p, 0.0);
  EXPECT_NEAR(s0.length_u_m, 23.0548006, 1e-6 * 23);
  EXPECT_NEAR(s0.length_w_m, 3.048, 1e-12);
  EXPECT_NEAR(s0.sigma_u_mps, 1.5 * 1.96297817, 1e-6);
}

// Reference: per axis the stationary sigma of the MIL-F-8785C forms at the scales of
// MilDrydenScalesAt (sigma_u = sigma_v = 1.236 sigma_w at 500 ft), the longitudinal
// autocorrelation exp(-V dt/L_u) and the transverse one (1 - xi/(2L)) e^{-xi/L}. Tolerance:
// 5 standard errors by Bartlett's formulas (about 3 % on sigma).
TEST(MilDryden, StationarySigmasPerAxisAndLongitudinalAutocorrelation) {
  MilDrydenParams p;
  p.wind_at_20ft_mps = 15.0;
  p.rate = {SimTime{50000}, SimTime{}};
  const double alt = 500 * 0.3048, V = 100.0, h = 0.05;
  const MilDrydenScales sc = MilDrydenScalesAt(p, alt);
  MilDryden turb(p, core::StreamSeed(core::MixSeed(7, 3), "turbulence.mil"));
  constexpr int kN = 1000000;
  std::vector<double> u, v, w;
  u.reserve(kN);
  v.reserve(kN);
  w.reserve(kN);
  for (int64_t k = 0; k < kN; ++k) {
    ASSERT_TRUE(turb.Update(SimTime{k * p.rate.period.us}, V, alt));
    u.push_back(turb.gust_W_mps().x());
    v.push_back(turb.gust_W_mps().y());
    w.push_back(turb.gust_W_mps().z());
  }
  const auto rho_u = [&](int k) { return std::exp(-V * std::abs(k) * h / sc.length_u_m); };
  const auto transverse = [&](double L) {
    return [=](int k) {
      const double xi = V * std::abs(k) * h;
      return (1.0 - xi / (2 * L)) * std::exp(-xi / L);
    };
  };
  const int k_max = static_cast<int>(40.0 * sc.length_u_m / (V * h));
  // u lags: dt = 0.5 L_u/V, L_u/V and 2 L_u/V rounded to samples.
  const int mu = static_cast<int>(std::lround(sc.length_u_m / V / h));
  ExpectStatistics(u, sc.sigma_u_mps, rho_u, k_max, {mu / 2, mu, 2 * mu}, "u");
  ExpectStatistics(v, sc.sigma_v_mps, transverse(sc.length_v_m), k_max, {mu}, "v");
  ExpectStatistics(w, sc.sigma_w_mps, transverse(sc.length_w_m), k_max, {mu}, "w");
}

}  // namespace
}  // namespace rocket6::env
