#include "vehicle/slv.hpp"

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"

namespace rocket6::vehicle {

MassProperties StageMassProperties(const StageParams& s, double fuel_expended_kg) {
  const double burned = std::clamp(fuel_expended_kg, 0.0, s.fuel_mass_kg);
  const double r = s.fuel_mass_kg > 0.0 ? burned / s.fuel_mass_kg : 0.0;
  MassProperties m;
  m.mass_kg = s.gross_mass_kg - burned;
  m.xcg_m = s.xcg_full_m + (s.xcg_empty_m - s.xcg_full_m) * r;
  m.roll_moi_kgm2 = s.roll_moi_full_kgm2 + (s.roll_moi_empty_kgm2 - s.roll_moi_full_kgm2) * r;
  m.trans_moi_kgm2 = s.trans_moi_full_kgm2 + (s.trans_moi_empty_kgm2 - s.trans_moi_full_kgm2) * r;
  return m;
}

double StageThrust(const StageParams& s, double ambient_pressure_pa, double sea_level_pa) {
  return s.isp_s * core::kG0 * s.fuel_flow_kgps +
         (sea_level_pa - ambient_pressure_pa) * s.nozzle_exit_area_m2;
}

void FindSharedAxes(AeroTables& t) {
  const std::vector<double>& mach = t.ca0.x();
  t.shared_axes = t.caa_per_deg.x() == mach && t.ca0b.x() == mach && t.cn0.x1() == mach &&
                  t.clm0.x1() == mach && t.clmq_per_rad.x() == mach && t.clm0.x2() == t.cn0.x2();
}

SlvAeroCoefficients SlvAero(const AeroTables& t, const AirData& air, const Eigen::Vector3d& w_B,
                            double xcg_m, double xcg_ref_m, double ref_length_m, bool burning) {
  SlvAeroCoefficients c;
  const double speed = air.airspeed_mps;
  c.alpha_total_rad = air.alpha_total_rad;
  c.phi_aero_rad = air.phi_aero_rad;
  const double alpha_deg = c.alpha_total_rad * core::kRadToDeg;
  const double mach = air.mach;
  const double sphi = air.sin_phi_aero, cphi = air.cos_phi_aero;

  // The table values at this Mach and alpha: ca0, caa, ca0b, cn0, clm0, clmq.
  double ca0, caa, ca0b, cn0, clm0, clmq;
  if (t.shared_axes) {
    const core::AxisCell m = core::LocateOnAxis(t.ca0.x(), mach);
    const core::AxisCell a = core::LocateOnAxis(t.cn0.x2(), alpha_deg);
    ca0 = t.ca0.EvalAt(m), caa = t.caa_per_deg.EvalAt(m), ca0b = t.ca0b.EvalAt(m);
    cn0 = t.cn0.EvalAt(m, a), clm0 = t.clm0.EvalAt(m, a), clmq = t.clmq_per_rad.EvalAt(m);
  } else {
    ca0 = t.ca0.Eval(mach), caa = t.caa_per_deg.Eval(mach), ca0b = t.ca0b.Eval(mach);
    cn0 = t.cn0.Eval(mach, alpha_deg), clm0 = t.clm0.Eval(mach, alpha_deg);
    clmq = t.clmq_per_rad.Eval(mach);
  }
  c.ca = ca0 + caa * alpha_deg + (burning ? ca0b : 0.0);
  c.cn = cn0;
  // Pitch rate in the load plane, rad/s; damping per rad of q d / (2V) (the original fed deg/s,
  // MODELS.md 12 item 6).
  const double q_load = w_B.y() * cphi - w_B.z() * sphi;
  const double damping = speed > 0.0 ? clmq * q_load * ref_length_m / (2.0 * speed) : 0.0;
  // Transfer the moment from the reference point to the centre of mass (both from the nose).
  c.cm_aeroballistic = clm0 + damping - c.cn * (xcg_ref_m - xcg_m) / ref_length_m;

  c.cx = -c.ca;
  c.cy = -c.cn * sphi;
  c.cz = -c.cn * cphi;
  c.cl = 0.0;
  c.cm = c.cm_aeroballistic * cphi;
  c.cn_yaw = -c.cm_aeroballistic * sphi;
  return c;
}

Loads NozzleLoads(double thrust_n, double eta_rad, double zeta_rad, double nozzle_station_m,
                  double xcg_m) {
  Loads l;
  // The nozzle is on the axis most of the time (stages 2 and 3, stage 1 before the pitch
  // program): sin(+-0) = +-0 and cos(+-0) = 1 exactly, without calling them.
  const double ce = eta_rad == 0.0 ? 1.0 : std::cos(eta_rad);
  const double se = eta_rad == 0.0 ? eta_rad : std::sin(eta_rad);
  const double cz = zeta_rad == 0.0 ? 1.0 : std::cos(zeta_rad);
  const double sz = zeta_rad == 0.0 ? zeta_rad : std::sin(zeta_rad);
  l.f_B_N = thrust_n * Eigen::Vector3d(ce * cz, ce * sz, -se);
  // The nozzle sits arm = (nozzle_station - xcg) behind the centre of mass on the -x axis:
  // M = (-arm, 0, 0) x F.
  const double arm = nozzle_station_m - xcg_m;
  l.m_B_Nm = Eigen::Vector3d(0.0, arm * l.f_B_N.z(), -arm * l.f_B_N.y());
  return l;
}

}  // namespace rocket6::vehicle
