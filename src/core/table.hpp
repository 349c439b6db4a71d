#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace rocket6::core {

// Look-up tables: piecewise-linear (1-D), bilinear (2-D) and trilinear (3-D) interpolation on
// breakpoint vectors, as the original CADAC++ data decks (MODELS.md 9.2).
//
// Breakpoints. Each axis is non-decreasing, and a breakpoint may appear at most twice in a row:
// a repeated breakpoint is a step (a discontinuity) of the table along that axis. At the
// repeated breakpoint itself the table takes the value from the right (the second occurrence);
// approaching it from below, the table tends to the value of the first occurrence. The shipped
// Wallops weather deck has such a pair (temperature at 30000 m, with equal values). The original
// finds the interval by a binary search that may land on either copy of a repeated breakpoint,
// so its value exactly at the step is not defined; away from the step both agree.
//
// Edges. Outside the breakpoints each axis is held at its end value (clamped) on BOTH ends.
// The original extrapolates linearly (along the first segment's slope) below the first
// breakpoint and holds the last value above the last one (MODELS.md 9.2). We clamp below too,
// because extrapolating a DATCOM table outside the range it was computed for is not
// trustworthy (e.g. the SLV's Mach 0 on the pad gives ca0 0.2295, the value at Mach 0.05,
// where the original gives 0.2338).
//
// A NaN argument gives NaN. Evaluation does no allocation: a binary search per axis.

/// What is wrong with a breakpoint vector: the index of the offending breakpoint and a
/// description, e.g. "breakpoint 3 (5) is less than the one before it (7)".
struct BreakpointProblem {
  std::size_t index = 0;
  std::string message;
};

/// Checks an axis against the rules above: at least one breakpoint, all finite,
/// non-decreasing, no value more than twice. Empty when the axis is valid.
std::optional<BreakpointProblem> FindBreakpointProblem(std::span<const double> x);

/// Where an argument falls on one axis: the table value is v[lo] + frac (v[hi] - v[lo]).
/// frac is in [0, 1), and 0 at a breakpoint and beyond the ends (then lo == hi).
struct AxisCell {
  std::size_t lo = 0;
  std::size_t hi = 0;
  double frac = 0.0;
};

/// Locates v on the breakpoints x (valid, non-empty) by binary search; no allocation.
AxisCell LocateOnAxis(std::span<const double> x, double v);

/// a + frac (b - a): the interpolation between two table values; exactly a at a breakpoint
/// (frac == 0).
inline double Lerp(double a, double b, double frac) { return a + frac * (b - a); }

/// Piecewise-linear function y(x), clamped at both ends (see above).
/// Built once from validated input; Eval does no allocation.
class Table1D {
 public:
  Table1D() = default;
  /// Preconditions (checked by the loaders, asserted here): x.size() == y.size() >= 1,
  /// x valid breakpoints (FindBreakpointProblem), all y finite.
  Table1D(std::vector<double> x, std::vector<double> y);

  /// y at x, in the units of y; x in the units of the breakpoints.
  double Eval(double x) const;
  /// y at a cell already located on these breakpoints (or on an equal axis): what Eval
  /// gives, without the search, for tables that share an axis.
  double EvalAt(const AxisCell& c) const { return Lerp(y_[c.lo], y_[c.hi], c.frac); }
  bool empty() const { return x_.empty(); }
  std::size_t size() const { return x_.size(); }
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }

 private:
  std::vector<double> x_;
  std::vector<double> y_;
};

/// Bilinear function v(x1, x2) on a grid, clamped at both ends of each axis (see above).
/// Values are row-major: v(i1, i2) = values[i1 * n2 + i2], one row per x1 breakpoint.
class Table2D {
 public:
  Table2D() = default;
  /// Preconditions (checked by the loaders, asserted here): x1, x2 valid breakpoints,
  /// values.size() == x1.size() * x2.size(), all values finite.
  Table2D(std::vector<double> x1, std::vector<double> x2, std::vector<double> values);

  /// v at (x1, x2), in the units of the values.
  double Eval(double x1, double x2) const;
  /// v at cells already located on these axes (or on equal ones): what Eval gives, without
  /// the searches.
  double EvalAt(const AxisCell& a, const AxisCell& b) const {
    // Along x1 on the two x2 lines of the cell, then along x2 (MODELS.md 9.2).
    const double lo = Lerp(At(a.lo, b.lo), At(a.hi, b.lo), a.frac);
    const double hi = Lerp(At(a.lo, b.hi), At(a.hi, b.hi), a.frac);
    return Lerp(lo, hi, b.frac);
  }
  /// The grid value at breakpoint indices (i1, i2).
  double At(std::size_t i1, std::size_t i2) const { return v_[i1 * x2_.size() + i2]; }
  bool empty() const { return v_.empty(); }
  const std::vector<double>& x1() const { return x1_; }
  const std::vector<double>& x2() const { return x2_; }
  const std::vector<double>& values() const { return v_; }

 private:
  std::vector<double> x1_;
  std::vector<double> x2_;
  std::vector<double> v_;
};

/// Trilinear function v(x1, x2, x3) on a grid, clamped at both ends of each axis (see above).
/// Values are row-major: v(i1, i2, i3) = values[(i1 * n2 + i2) * n3 + i3] (the CADAC layout).
class Table3D {
 public:
  Table3D() = default;
  /// Preconditions (checked by the loaders, asserted here): x1, x2, x3 valid breakpoints,
  /// values.size() == n1 * n2 * n3, all values finite.
  Table3D(std::vector<double> x1, std::vector<double> x2, std::vector<double> x3,
          std::vector<double> values);

  /// v at (x1, x2, x3), in the units of the values.
  double Eval(double x1, double x2, double x3) const;
  /// The grid value at breakpoint indices (i1, i2, i3).
  double At(std::size_t i1, std::size_t i2, std::size_t i3) const {
    return v_[(i1 * x2_.size() + i2) * x3_.size() + i3];
  }
  bool empty() const { return v_.empty(); }
  const std::vector<double>& x1() const { return x1_; }
  const std::vector<double>& x2() const { return x2_; }
  const std::vector<double>& x3() const { return x3_; }
  const std::vector<double>& values() const { return v_; }

 private:
  std::vector<double> x1_;
  std::vector<double> x2_;
  std::vector<double> x3_;
  std::vector<double> v_;
};

}  // namespace rocket6::core
