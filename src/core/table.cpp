#include "core/table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace rocket6::core {
namespace {

bool AllFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); });
}

bool ValidAxis(const std::vector<double>& x) { return !FindBreakpointProblem(x).has_value(); }

}  // namespace

std::optional<BreakpointProblem> FindBreakpointProblem(std::span<const double> x) {
  if (x.empty()) return BreakpointProblem{0, "no breakpoints"};
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      return BreakpointProblem{i, fmt::format("breakpoint {} is not a finite number", x[i])};
    }
    if (i == 0) continue;
    if (x[i] < x[i - 1]) {
      return BreakpointProblem{
          i, fmt::format("breakpoints must be ascending, but {} follows {}", x[i], x[i - 1])};
    }
    if (i >= 2 && x[i] == x[i - 1] && x[i] == x[i - 2]) {
      return BreakpointProblem{
          i, fmt::format("breakpoint {} appears three times; a breakpoint may repeat only once "
                         "(a step)",
                         x[i])};
    }
  }
  return std::nullopt;
}

AxisCell LocateOnAxis(std::span<const double> x, double v) {
  const std::size_t n = x.size();
  if (std::isnan(v)) return AxisCell{0, 0, v};
  if (v < x.front()) return AxisCell{0, 0, 0.0};
  if (v >= x.back()) return AxisCell{n - 1, n - 1, 0.0};
  // First breakpoint greater than v: x[k - 1] <= v < x[k], so x[k] > x[k - 1] even where a
  // breakpoint repeats, and at a repeated breakpoint k - 1 is its second copy (value from the
  // right).
  const std::size_t k =
      static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), v) - x.begin());
  const std::size_t i = k - 1;
  return AxisCell{i, k, (v - x[i]) / (x[k] - x[i])};
}

Table1D::Table1D(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)) {
  ROCKET6_CHECK(!x_.empty() && x_.size() == y_.size());
  ROCKET6_CHECK(ValidAxis(x_) && AllFinite(y_));
}

double Table1D::Eval(double x) const { return EvalAt(LocateOnAxis(x_, x)); }

Table2D::Table2D(std::vector<double> x1, std::vector<double> x2, std::vector<double> values)
    : x1_(std::move(x1)), x2_(std::move(x2)), v_(std::move(values)) {
  ROCKET6_CHECK(ValidAxis(x1_) && ValidAxis(x2_));
  ROCKET6_CHECK(v_.size() == x1_.size() * x2_.size() && AllFinite(v_));
}

double Table2D::Eval(double x1, double x2) const {
  return EvalAt(LocateOnAxis(x1_, x1), LocateOnAxis(x2_, x2));
}

Table3D::Table3D(std::vector<double> x1, std::vector<double> x2, std::vector<double> x3,
                 std::vector<double> values)
    : x1_(std::move(x1)), x2_(std::move(x2)), x3_(std::move(x3)), v_(std::move(values)) {
  ROCKET6_CHECK(ValidAxis(x1_) && ValidAxis(x2_) && ValidAxis(x3_));
  ROCKET6_CHECK(v_.size() == x1_.size() * x2_.size() * x3_.size() && AllFinite(v_));
}

double Table3D::Eval(double x1, double x2, double x3) const {
  const AxisCell a = LocateOnAxis(x1_, x1);
  const AxisCell b = LocateOnAxis(x2_, x2);
  const AxisCell c = LocateOnAxis(x3_, x3);
  // Along x1 on the four x2-x3 edges of the cell, then along x2, then along x3.
  const double v00 = Lerp(At(a.lo, b.lo, c.lo), At(a.hi, b.lo, c.lo), a.frac);
  const double v10 = Lerp(At(a.lo, b.hi, c.lo), At(a.hi, b.hi, c.lo), a.frac);
  const double v01 = Lerp(At(a.lo, b.lo, c.hi), At(a.hi, b.lo, c.hi), a.frac);
  const double v11 = Lerp(At(a.lo, b.hi, c.hi), At(a.hi, b.hi, c.hi), a.frac);
  return Lerp(Lerp(v00, v10, b.frac), Lerp(v01, v11, b.frac), c.frac);
}

}  // namespace rocket6::core
