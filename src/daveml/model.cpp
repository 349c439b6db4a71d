#include "daveml/model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rocket6::daveml {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Limited(const Variable& v, double x) {
  if (v.min && x < *v.min) x = *v.min;
  if (v.max && x > *v.max) x = *v.max;
  return x;
}

double Truth(bool b) { return b ? 1.0 : 0.0; }

// Position of x along one breakpoint set: the lower index and the fraction towards the next
// breakpoint. Beyond the ends the fraction leaves [0, 1] only where extrapolation is allowed
// (S-119 extrapolate attribute); otherwise the table's end value is held.
struct Position {
  int index = 0;
  double fraction = 0.0;
};

Position Locate(const std::vector<double>& bp, const IndependentVar& in, double x) {
  const int n = static_cast<int>(bp.size());
  if (n == 1) return {0, 0.0};
  x = std::clamp(x, in.min, in.max);
  if (std::isnan(x)) return {0, kNaN};
  if (x <= bp.front()) {
    if (!in.extrapolate_low || x == bp.front()) return {0, 0.0};
    return {0, (x - bp[0]) / (bp[1] - bp[0])};
  }
  if (x >= bp.back()) {
    if (!in.extrapolate_high || x == bp.back()) return {n - 2, 1.0};
    return {n - 2, (x - bp[n - 2]) / (bp[n - 1] - bp[n - 2])};
  }
  // The interval [bp[i], bp[i + 1]) that holds x.
  const int i = static_cast<int>(std::upper_bound(bp.begin(), bp.end(), x) - bp.begin()) - 1;
  const double f = (x - bp[i]) / (bp[i + 1] - bp[i]);
  switch (in.interpolation) {
    case IndependentVar::Interpolation::kFloor:
      return {i, 0.0};
    case IndependentVar::Interpolation::kCeiling:
      return {i, f > 0.0 ? 1.0 : 0.0};
    case IndependentVar::Interpolation::kLinear:
      break;
  }
  return {i, f};
}

}  // namespace

std::optional<int> Model::Find(const std::string& name_or_id) const {
  for (std::size_t i = 0; i < variables_.size(); ++i) {
    if (variables_[i].name == name_or_id) return static_cast<int>(i);
  }
  for (std::size_t i = 0; i < variables_.size(); ++i) {
    if (variables_[i].id == name_or_id) return static_cast<int>(i);
  }
  return std::nullopt;
}

std::vector<double> Model::InitialValues() const {
  std::vector<double> v(variables_.size(), kNaN);
  for (std::size_t i = 0; i < variables_.size(); ++i) {
    if (variables_[i].has_initial) v[i] = variables_[i].initial;
  }
  return v;
}

bool Model::DependsOn(int of, int on) const {
  std::vector<bool> seen(variables_.size(), false);
  std::vector<int> pending{of};
  while (!pending.empty()) {
    const int v = pending.back();
    pending.pop_back();
    if (v == on) return true;
    if (seen[v]) continue;
    seen[v] = true;
    const Variable& var = variables_[v];
    if (var.function >= 0) {
      for (const IndependentVar& in : functions_[var.function].inputs)
        pending.push_back(in.variable);
    }
    if (var.calculation >= 0) {
      std::vector<uint32_t> nodes{static_cast<uint32_t>(var.calculation)};
      while (!nodes.empty()) {
        const ExprNode& e = nodes_[nodes.back()];
        nodes.pop_back();
        if (e.op == Operator::kVariable) pending.push_back(e.variable);
        for (uint32_t k = 0; k < e.count; ++k) nodes.push_back(args_[e.first + k]);
      }
    }
  }
  return false;
}

void Model::Evaluate(std::span<double> values) const {
  double* x = values.data();
  for (const int i : limited_settable_) x[i] = Limited(variables_[i], x[i]);
  for (const int i : order_) {
    const Variable& v = variables_[i];
    const double y = v.calculation >= 0 ? EvalNode(static_cast<uint32_t>(v.calculation), x)
                                        : Lookup(functions_[v.function], x);
    x[i] = Limited(v, y);
  }
}

double Model::Lookup(const TableFunction& f, const double* values) const {
  const int dims = static_cast<int>(f.inputs.size());
  Position pos[kMaxTableDims];
  std::size_t stride[kMaxTableDims];
  std::size_t s = 1;
  for (int d = dims - 1; d >= 0; --d) {
    stride[d] = s;
    s *= f.breakpoints[d].size();
    pos[d] = Locate(f.breakpoints[d], f.inputs[d], values[f.inputs[d].variable]);
  }
  // Multilinear: the weighted sum over the 2^dims corners of the cell (a dimension with one
  // breakpoint, or a fraction of exactly 0, contributes its lower corner only).
  double sum = 0.0;
  for (unsigned corner = 0; corner < (1u << dims); ++corner) {
    double w = 1.0;
    std::size_t offset = 0;
    bool skip = false;
    for (int d = 0; d < dims; ++d) {
      const bool upper = (corner >> d) & 1u;
      const double fr = pos[d].fraction;
      if (upper && (f.breakpoints[d].size() == 1 || fr == 0.0)) {
        skip = true;
        break;
      }
      w *= upper ? fr : 1.0 - fr;
      offset += (pos[d].index + (upper ? 1 : 0)) * stride[d];
    }
    if (!skip) sum += w * f.data[offset];
  }
  return sum;
}

double Model::EvalNode(uint32_t node, const double* values) const {
  const ExprNode& n = nodes_[node];
  const uint32_t* a = args_.data() + n.first;
  const auto arg = [&](uint32_t k) { return EvalNode(a[k], values); };
  switch (n.op) {
    case Operator::kConstant:
      return n.value;
    case Operator::kVariable:
      return values[n.variable];
    case Operator::kPlus: {
      double s = 0.0;
      for (uint32_t k = 0; k < n.count; ++k) s += arg(k);
      return s;
    }
    case Operator::kMinus:
      return n.count == 1 ? -arg(0) : arg(0) - arg(1);
    case Operator::kTimes: {
      double p = 1.0;
      for (uint32_t k = 0; k < n.count; ++k) p *= arg(k);
      return p;
    }
    case Operator::kDivide:
      return arg(0) / arg(1);
    case Operator::kPower:
      return std::pow(arg(0), arg(1));
    case Operator::kRoot:
      return n.count == 1 ? std::sqrt(arg(0)) : std::pow(arg(1), 1.0 / arg(0));
    case Operator::kQuotient:
      return std::trunc(arg(0) / arg(1));
    case Operator::kRem:
      return std::fmod(arg(0), arg(1));
    case Operator::kAbs:
      return std::abs(arg(0));
    case Operator::kFloor:
      return std::floor(arg(0));
    case Operator::kCeiling:
      return std::ceil(arg(0));
    case Operator::kExp:
      return std::exp(arg(0));
    case Operator::kLn:
      return std::log(arg(0));
    case Operator::kLog:
      return n.count == 1 ? std::log10(arg(0)) : std::log(arg(1)) / std::log(arg(0));
    case Operator::kSin:
      return std::sin(arg(0));
    case Operator::kCos:
      return std::cos(arg(0));
    case Operator::kTan:
      return std::tan(arg(0));
    case Operator::kArcsin:
      return std::asin(arg(0));
    case Operator::kArccos:
      return std::acos(arg(0));
    case Operator::kArctan:
      return std::atan(arg(0));
    case Operator::kAtan2:
      return std::atan2(arg(0), arg(1));
    case Operator::kMin: {
      double m = arg(0);
      for (uint32_t k = 1; k < n.count; ++k) m = std::min(m, arg(k));
      return m;
    }
    case Operator::kMax: {
      double m = arg(0);
      for (uint32_t k = 1; k < n.count; ++k) m = std::max(m, arg(k));
      return m;
    }
    case Operator::kEq:
      return Truth(arg(0) == arg(1));
    case Operator::kNeq:
      return Truth(arg(0) != arg(1));
    case Operator::kLt:
      return Truth(arg(0) < arg(1));
    case Operator::kLeq:
      return Truth(arg(0) <= arg(1));
    case Operator::kGt:
      return Truth(arg(0) > arg(1));
    case Operator::kGeq:
      return Truth(arg(0) >= arg(1));
    case Operator::kAnd: {
      bool r = true;
      for (uint32_t k = 0; k < n.count; ++k) r = r && arg(k) != 0.0;
      return Truth(r);
    }
    case Operator::kOr: {
      bool r = false;
      for (uint32_t k = 0; k < n.count; ++k) r = r || arg(k) != 0.0;
      return Truth(r);
    }
    case Operator::kXor: {
      bool r = false;
      for (uint32_t k = 0; k < n.count; ++k) r = r != (arg(k) != 0.0);
      return Truth(r);
    }
    case Operator::kNot:
      return Truth(arg(0) == 0.0);
    case Operator::kPiecewise: {
      const uint32_t pieces = n.has_otherwise ? n.count - 1 : n.count;
      for (uint32_t k = 0; k + 1 < pieces; k += 2) {
        if (arg(k + 1) != 0.0) return arg(k);
      }
      return n.has_otherwise ? arg(n.count - 1) : kNaN;
    }
  }
  return kNaN;
}

}  // namespace rocket6::daveml
