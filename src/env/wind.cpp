#include "env/wind.hpp"

#include <vector>

namespace rocket6::env {

Eigen::Vector3d WindNed(const WindParams& wind, double alt_m) {
  switch (wind.model) {
    case WindModel::kNone:
      return Eigen::Vector3d::Zero();
    case WindModel::kConstant:
      return wind.v_WE_D_mps;
    case WindModel::kTable:
      if (wind.table_axis_shared) {
        // The cell is the axis's and the altitude's alone: each component's Eval finds it.
        const core::AxisCell c = core::LocateOnAxis(wind.north_mps.x(), alt_m);
        return {wind.north_mps.EvalAt(c), wind.east_mps.EvalAt(c), wind.down_mps.EvalAt(c)};
      }
      return {wind.north_mps.Eval(alt_m), wind.east_mps.Eval(alt_m), wind.down_mps.Eval(alt_m)};
    case WindModel::kWeatherDeck:
      return TableWindNed(wind.weather, alt_m);
  }
  return Eigen::Vector3d::Zero();
}

void FindSharedWindAxis(WindParams& wind) {
  const std::vector<double>& alt = wind.north_mps.x();
  wind.table_axis_shared = wind.east_mps.x() == alt && wind.down_mps.x() == alt;
}

}  // namespace rocket6::env
