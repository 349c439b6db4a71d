// Dryden atmospheric turbulence as discrete tasks with exact discretisation: the original's
// one-component gust (MODELS.md 10.3) and the three-axis MIL-F-8785C model.
//
// Discretisation (both models). The Dryden forms are linear filters driven by continuous white
// noise. Each task advances its filter over its own period h with the exact discrete-time
// equivalent of the stochastic system (e.g. Van Loan, "Computing integrals involving the matrix
// exponential", IEEE Trans. Automatic Control 23(3), 1978):
//   x_{k+1} = Phi x_k + w_k,   Phi = e^{A h},   w_k ~ N(0, Qd),
//   Qd = integral_0^h e^{A s} B q B^T e^{A^T s} ds,
// with Phi and Qd in closed form (the 2x2 Dryden matrix has a double eigenvalue -V/L) and w_k
// drawn as the Cholesky factor of Qd times two independent N(0, 1) deviates. We chose this over a
// zero-order hold of a sampled noise value (the original's approach, a noise sample of variance
// 1/h held over the step, discretised exactly as a ZOH input): the held noise is not white but
// band-limited at ~1/h, so the output's variance and correlation then depend on h (sigma 2.3 %
// low at h V/L = 0.5, where the variance error grows with (h V/L)^2); the exact form gives the
// continuous process's covariance and autocorrelation at every sample instant for any period,
// at the cost of two deviates per tick instead of one. Phi and Qd are evaluated at the airspeed
// (and altitude) given at the tick and held over the period, so a period small against L/V is
// still needed while V or L changes; the output is held between ticks (zero-order hold).
//
// Intensity convention. The MIL-F-8785C forms integrate to sigma^2 over 0 <= Omega < infinity
// (one-sided spectra). The filters below therefore carry white noise of two-sided intensity pi
// (E[w(t) w(t')] = pi delta(t - t')), so that the output's stationary variance is exactly
// sigma^2. NOTE: the original drives the same filter with unit-intensity noise (N(0, 1)/sqrt(h)
// held over its step), so its gust has standard deviation sigma/sqrt(pi) = 0.564 sigma (a
// simulation of its scheme, sigma 0.5 m/s, V/L = 2/s, h = 1 ms, gave 0.2835 m/s against
// 0.2821); rocket6 gives the stated sigma, a deviation to record in docs/deviations.md.
//
// Airspeed floor. The forms divide by V; below min_airspeed_mps the filter uses that floor (the
// frozen-turbulence hypothesis does not hold there anyway). Only the correlation time depends on
// V; the variance does not.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "core/random.hpp"
#include "core/sim_time.hpp"
#include "core/table1d.hpp"

namespace rocket6::env {

/// State of the Dryden second-order (lateral/vertical) form with vl = V/L [1/s]
/// (the original's taux1, taux2): tau1' = tau2, tau2' = -vl^2 tau1 - 2 vl tau2 + vl^2 w.
struct DrydenFilterState {
  double tau1 = 0.0;
  double tau2 = 0.0;  ///< = d tau1/dt [1/s times the unit of tau1]
};

/// Exact discrete model of the second-order form over one period (see the file comment).
struct DrydenDiscreteModel {
  Eigen::Matrix2d phi;         ///< state transition e^{A h}
  Eigen::Matrix2d noise_chol;  ///< lower Cholesky factor of Qd (noise intensity pi)
};

/// Phi and chol(Qd) of the second-order form for vl = V/L > 0 [1/s] and period h_s > 0 [s]:
///   Phi = e^{-a} [[1 + a, h], [-vl^2 h, 1 - a]],  a = vl h,
///   Qd = pi [[vl I2, vl^2 (I1 - I2)], [., vl^3 (I0 - 2 I1 + I2)]],
///   I_n = integral_0^a x^n e^{-2x} dx (a series for small a, closed form otherwise).
/// Stationary covariance: diag(pi vl/4, pi vl^3/4). Pure; no allocation.
DrydenDiscreteModel DiscretizeDrydenSecondOrder(double vl_per_s, double h_s);

/// Unit-sigma output of the second-order form, sqrt(1/(pi vl)) (tau1 + sqrt(3) tau2/vl): its
/// spectrum is the Dryden lateral/vertical form Phi(Omega) = (L/pi)(1 + 3 (L Omega)^2) /
/// (1 + (L Omega)^2)^2 (MIL-F-8785C sec. 3.7; the original's `tau` divided by sigma), stationary
/// variance 1, autocorrelation (1 - xi/(2L)) e^{-xi/L} at separation xi = V dt.
double DrydenSecondOrderOutput(const DrydenFilterState& s, double vl_per_s);

/// The original's Dryden gust (turb_length, turb_sigma; MODELS.md 10.3).
struct DrydenGustParams {
  double sigma_mps = 0.5;         ///< stationary gust standard deviation [m/s] (deck turb_sigma)
  double length_m = 100.0;        ///< scale length L [m] (deck turb_length)
  double min_airspeed_mps = 1.0;  ///< floor on V in V/L [m/s] (> 0)
  /// true: the first tick draws the filter state from its stationary distribution (a
  /// homogeneous field from the start); false: it starts at rest (the original: zero states).
  bool stationary_start = true;
  /// Task clock; the discretisation uses exactly this period.
  core::Rate rate{core::SimTime::FromMicroseconds(10000), core::SimTime{}};
};

/// The original's one-component Dryden gust as a discrete task with its own stream and clock.
/// Per tick: two N(0, 1) deviates (one more pair at a stationary start).
class DrydenGust {
 public:
  DrydenGust(const DrydenGustParams& params, uint64_t seed);

  /// If the clock is due at `now`: advances the filter by one period at vl = max(V, floor)/L,
  /// V = airspeed_mps (speed wrt the air mass, m/s), and recomputes the gust; returns whether it
  /// did. The first due time only initialises. Must be called at every due time. No allocation.
  bool Update(core::SimTime now, double airspeed_mps);
  /// Gust magnitude [m/s] (the original's `tau`), held between ticks; 0 before the first.
  double gust_mps() const { return gust_mps_; }
  const DrydenFilterState& state() const { return state_; }

 private:
  DrydenGustParams params_;
  core::RandomStream stream_;
  DrydenFilterState state_;
  double gust_mps_ = 0.0;
  bool started_ = false;
  core::SimTime last_{};
};

/// The original's injection of the gust magnitude in the load-factor plane, body axes [m/s]:
/// gust * [-sin(alpha'), sin(phi') cos(alpha'), cos(phi') cos(alpha')], alpha' the total angle
/// of attack and phi' the aerodynamic roll angle [rad] (MODELS.md 10.3, VTAB). This is a
/// velocity of the air mass (add T_DB * it to the wind wrt Earth).
Eigen::Vector3d DrydenGustInLoadFactorPlaneB(double gust_mps, double alpha_prime_rad,
                                             double phi_prime_rad);

/// Parameters of the three-axis MIL-F-8785C Dryden model.
struct MilDrydenParams {
  /// Wind speed at 20 ft above ground, W20 [m/s], sets the low-altitude intensity
  /// sigma_w = 0.1 W20 (MIL-F-8785C sec. 3.7; 15 kt light, 30 kt moderate, 45 kt severe).
  double wind_at_20ft_mps = 15.0 * 1852.0 / 3600.0;
  /// Medium/high-altitude intensity sigma_u = sigma_v = sigma_w [m/s] vs altitude [m] (e.g. a
  /// probability-of-exceedance curve of MIL-F-8785C; one breakpoint = constant).
  /// The constant intensity a scenario's sigma_high_mps defaults to [m/s].
  static constexpr double kDefaultSigmaHighMps = 1.0;
  core::Table1D sigma_high_mps = core::Table1D({0.0}, {kDefaultSigmaHighMps});
  double min_airspeed_mps = 1.0;  ///< floor on V in V/L [m/s] (> 0)
  bool stationary_start = true;   ///< as DrydenGustParams::stationary_start
  core::Rate rate{core::SimTime::FromMicroseconds(10000), core::SimTime{}};
};

/// Scale lengths [m] and intensities [m/s] of the three components at one altitude.
struct MilDrydenScales {
  double length_u_m, length_v_m, length_w_m;
  double sigma_u_mps, sigma_v_mps, sigma_w_mps;
};

/// MIL-F-8785C (sec. 3.7) scale lengths and intensities at height h = alt_m above ground [m]
/// (the formulas take h in ft):
/// * h <= 1000 ft (low altitude; h is floored at 10 ft, the spec's lower limit):
///   L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2,
///   sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4.
/// * h >= 2000 ft (medium/high altitude): L_u = L_v = L_w = 1750 ft = 533.4 m,
///   sigma_u = sigma_v = sigma_w = sigma_high(h).
/// * in between: each length and sigma linear in h between its values at 1000 and 2000 ft (a
///   simplification: the handbook interpolates the two models' outputs; interpolating the
///   parameters keeps one filter state continuous across the layer).
MilDrydenScales MilDrydenScalesAt(const MilDrydenParams& p, double alt_m);

/// Three-axis MIL-F-8785C Dryden turbulence as a discrete task with its own stream and clock.
/// Forms (MIL-F-8785C sec. 3.7, MIL-HDBK-1797; spatial frequency Omega [rad/m]):
///   Phi_u = sigma_u^2 (2 L_u/pi) / (1 + (L_u Omega)^2),
///   Phi_v = sigma_v^2 (L_v/pi) (1 + 3 (L_v Omega)^2) / (1 + (L_v Omega)^2)^2, Phi_w alike.
/// u is a first-order Gauss-Markov process with correlation time L_u/V (exact:
/// n <- e^{-Vh/L_u} n + sqrt(1 - e^{-2Vh/L_u}) g); v and w use the second-order form above.
/// The filters carry unit-sigma processes; the sigmas multiply their outputs, so a change of
/// intensity with altitude acts at once. Per tick: 5 N(0, 1) deviates in the order u, v, v, w, w.
///
/// Output axes: the gust velocity of the air mass [m/s] in wind axes W (x along the velocity wrt
/// the air, u longitudinal; z in the body x-z plane, y completing the triad), the frozen-field
/// convention (assumption: for a slender rocket at small incidence W ~ B; the low-altitude
/// model's mean-wind axes are not modelled). Rotate with T_BW or T_DW before use.
class MilDryden {
 public:
  MilDryden(const MilDrydenParams& params, uint64_t seed);

  /// If the clock is due at `now`: advances the three filters by one period at airspeed
  /// airspeed_mps [m/s] and height alt_m [m above ground]; returns whether it did. The first due
  /// time only initialises. Must be called at every due time. No allocation.
  bool Update(core::SimTime now, double airspeed_mps, double alt_m);
  /// Gust velocity of the air mass, wind axes [m/s], held between ticks; 0 before the first.
  const Eigen::Vector3d& gust_W_mps() const { return gust_W_mps_; }

 private:
  MilDrydenParams params_;
  core::RandomStream stream_;
  double u_ = 0.0;  ///< unit-sigma longitudinal process
  DrydenFilterState v_, w_;
  Eigen::Vector3d gust_W_mps_ = Eigen::Vector3d::Zero();
  bool started_ = false;
  core::SimTime last_{};
};

}  // namespace rocket6::env
