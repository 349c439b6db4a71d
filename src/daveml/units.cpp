#include "daveml/units.hpp"

#include <numbers>

namespace rocket6::daveml {
namespace {

constexpr double kFt = 0.3048;
constexpr double kLbf = 4.4482216152605;  // N (exact, from the pound and g0)
constexpr double kSlug = kLbf / kFt;      // kg
constexpr double kDeg = std::numbers::pi / 180.0;

struct Unit {
  std::string_view name;
  double factor;
};

// The units the NASA models use, and their obvious relatives. Products are written without a
// separator ("kgm2", "ftlbf"), quotients with "_" ("ft_s", "_rad": per radian).
constexpr Unit kUnits[] = {
    {"", 1.0},
    {"nd", 1.0},
    {"frac", 1.0},
    {"pct", 0.01},
    {"m", 1.0},
    {"ft", kFt},
    {"in", kFt / 12.0},
    {"km", 1000.0},
    {"nmi", 1852.0},
    {"m2", 1.0},
    {"ft2", kFt* kFt},
    {"s", 1.0},
    {"sec", 1.0},
    {"kg", 1.0},
    {"slug", kSlug},
    {"lbm", 0.45359237},
    {"N", 1.0},
    {"lbf", kLbf},
    {"lb", kLbf},
    {"Nm", 1.0},
    {"mN", 1.0},
    {"ftlbf", kFt* kLbf},
    {"lbfft", kFt* kLbf},
    {"kgm2", 1.0},
    {"slugft2", kSlug* kFt* kFt},
    {"m_s", 1.0},
    {"ft_s", kFt},
    {"kt", 1852.0 / 3600.0},
    {"m_s2", 1.0},
    {"ft_s2", kFt},
    {"kg_s", 1.0},
    {"slug_s", kSlug},
    {"Pa", 1.0},
    {"lbf_ft2", kLbf / (kFt * kFt)},
    {"kg_m3", 1.0},
    {"slug_ft3", kSlug / (kFt * kFt * kFt)},
    {"rad", 1.0},
    {"deg", kDeg},
    {"rad_s", 1.0},
    {"deg_s", kDeg},
    {"_rad", 1.0},
    {"_deg", 1.0 / kDeg},
    {"s_rad", 1.0},
    {"s_deg", 1.0 / kDeg},
    {"deg_rad", kDeg},
    {"rad_deg", 1.0 / kDeg},
    {"K", 1.0},
    {"dgR", 1.0 / 1.8},
};

}  // namespace

std::optional<double> SiFactor(std::string_view units) {
  for (const Unit& u : kUnits) {
    if (u.name == units) return u.factor;
  }
  return std::nullopt;
}

}  // namespace rocket6::daveml
