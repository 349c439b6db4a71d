#include "dynamics/rigid_body_model.hpp"

#include "dynamics/plant.hpp"

namespace rocket6::dynamics {

void RigidBodyModel::Loads(const ContinuousState& s, const PlantInputs&, PlantEval& e) const {
  e.mass.mass_kg = mass.mass_kg;
  e.aero_loads = vehicle::ConstantAeroLoads(aero, e.air_data, e.air.density_kgpm3, s.w_BI_B());
  e.loads.f_B_N = e.aero_loads.f_B_N;
  e.m_without_rcs_B_Nm = e.aero_loads.m_B_Nm;
}

void RigidBodyModel::Derivatives(const PlantEval& e, const ContinuousState& s, const PlantInputs&,
                                 StateVector& dx) const {
  const Eigen::Vector3d w = s.w_BI_B();
  const Eigen::Vector3d h_B = mass.J_B_kgm2 * w;
  dx.segment<3>(ContinuousState::kW) = mass.J_B_inv * (e.loads.m_B_Nm - w.cross(h_B));
}

}  // namespace rocket6::dynamics
