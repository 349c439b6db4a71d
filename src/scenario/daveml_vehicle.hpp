// The scenario's reader of vehicle.model: daveml, a staged rocket from three DAVE-ML (AIAA
// S-119) files (dynamics/daveml_model.hpp; docs/scenarios.md).
#pragma once

#include "config/yaml_reader.hpp"
#include "dynamics/daveml_model.hpp"
#include "scenario/data_files.hpp"

namespace rocket6::scenario {

/// Reads the rocket's files and hook-up from the vehicle mapping r: the files are compiled,
/// the signals connected by their S-119 standard names (an input the rocket does not set must
/// have an initial value), and each stage's fuel flow and fuel load found from the files (the
/// load: the fuel burned at which the stage's remaining fraction reaches 0). Refuses with the
/// scenario key and, for a problem in a file, the file and line of the variable.
void ReadDaveMlVehicle(config::MapReader& r, dynamics::DaveMlRocketModel& model, DataFiles& files);

}  // namespace rocket6::scenario
