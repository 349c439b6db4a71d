// Units of measure as DAVE-ML files write them (S-119's encoding: "m", "ft2", "ft_s", "kgm2",
// "slugft2", "deg", "_rad" for per radian, "nd" for none) and their factors to SI.
#pragma once

#include <optional>
#include <string_view>

namespace rocket6::daveml {

/// The factor that turns a value in these units into SI (value_SI = factor * value); radians
/// for angles, 1 for dimensionless ("nd", "frac", and the empty string), 0.01 for "pct".
/// nullopt for units this table does not know.
std::optional<double> SiFactor(std::string_view units);

}  // namespace rocket6::daveml
