#pragma once

#include <Eigen/Core>

#include "core/table1d.hpp"
#include "env/weather_atmosphere.hpp"

namespace rocket6::env {

enum class WindModel {
  kNone,
  kConstant,     ///< one NED vector
  kTable,        ///< NED components vs altitude (CSV file)
  kWeatherDeck,  ///< speed and direction-from vs altitude (the original's weather deck)
};

/// Steady wind wrt Earth, in local-level NED axes. Tables: linear in geodetic altitude between
/// breakpoints, held at the end values outside them. With smoothing_time_s > 0 the vehicle
/// sees the wind through a first-order lag of that time constant (the original's twind), which
/// the plant carries as continuous state.
struct WindParams {
  WindModel model = WindModel::kNone;
  Eigen::Vector3d v_WE_D_mps = Eigen::Vector3d::Zero();  ///< constant wind (kConstant)
  core::Table1D north_mps, east_mps, down_mps;           ///< vs alt_m (kTable)
  /// The three kTable components have one altitude axis (equal breakpoints), as the scenario
  /// builds them: WindNed locates the altitude on it once, not three times. Set by
  /// FindSharedWindAxis; false where not looked for, e.g. tables set by hand.
  bool table_axis_shared = false;
  TableWindParams weather;  ///< kWeatherDeck
  double smoothing_time_s = 0.0;
};

/// Raw wind velocity wrt Earth in NED at altitude alt_m.
Eigen::Vector3d WindNed(const WindParams& wind, double alt_m);

/// Sets wind.table_axis_shared: whether the three kTable components' breakpoints are equal
/// (as vehicle::FindSharedAxes does for the aero tables). Call after setting the tables.
void FindSharedWindAxis(WindParams& wind);

}  // namespace rocket6::env
