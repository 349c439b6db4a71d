// A flight dynamics model in the ANSI/AIAA S-119 standard (DAVE-ML 2.0), compiled for
// evaluation: variables in dependency order, MathML calculations as expression trees in flat
// arrays, gridded tables with the standard's interpolation and extrapolation. The reader
// (daveml/reader.hpp) builds it; it is immutable afterwards and may be shared by threads.
//
// A model computes in the units its file declares (a DAVE-ML file's arithmetic is written for
// them: the F-16 aero model's alpha is in degrees). Conversion to SI happens at the edge, where
// a simulation sets inputs and reads outputs (daveml/units.hpp: SiFactor).
//
// Assumptions and limitations: the MathML subset of Operator below (what the NASA models use,
// and the usual elementary functions); gridded tables only (ungriddedTableDef is refused by the
// reader), up to kMaxTableDims dimensions, interpolation linear, floor or ceiling (splines and
// "discrete" are refused); a piecewise without an otherwise and no true piece yields NaN.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace rocket6::daveml {

/// The MathML operators and tokens a calculation may use.
enum class Operator : uint8_t {
  kConstant,  ///< <cn>, <pi/>, <exponentiale/>, <true/>, <false/>
  kVariable,  ///< <ci>
  kPlus,      ///< n-ary sum (unary plus with one argument)
  kMinus,     ///< binary difference, or unary negation
  kTimes,     ///< n-ary product
  kDivide,
  kPower,
  kRoot,      ///< square root, or <degree> n: the n-th root
  kQuotient,  ///< integer part of a / b (truncated)
  kRem,       ///< remainder of a / b (fmod)
  kAbs,
  kFloor,
  kCeiling,
  kExp,
  kLn,
  kLog,  ///< base 10, or <logbase>
  kSin,
  kCos,
  kTan,
  kArcsin,
  kArccos,
  kArctan,
  kAtan2,  ///< <csymbol>atan2</csymbol> (y, x)
  kMin,    ///< n-ary
  kMax,    ///< n-ary
  kEq,     ///< comparisons yield 1 or 0
  kNeq,
  kLt,
  kLeq,
  kGt,
  kGeq,
  kAnd,  ///< n-ary; non-zero is true
  kOr,
  kXor,
  kNot,
  kPiecewise,  ///< arguments: value, condition pairs, then the otherwise value if has_otherwise
};

/// One node of an expression tree. Arguments are nodes args[first .. first + count) of the
/// model's argument list (indices into its node list).
struct ExprNode {
  Operator op = Operator::kConstant;
  bool has_otherwise = false;  ///< kPiecewise
  int variable = -1;           ///< kVariable: the variable's index
  uint32_t first = 0, count = 0;
  double value = 0.0;  ///< kConstant
};

/// How a table is looked up along one of its dimensions beyond its breakpoints.
struct IndependentVar {
  int variable = -1;
  double min = -1e300, max = 1e300;  ///< the input is limited to [min, max] first (attributes)
  bool extrapolate_low = false;      ///< extrapolate="min" or "both"; else held at the end
  bool extrapolate_high = false;     ///< extrapolate="max" or "both"
  enum class Interpolation : uint8_t {
    kLinear,
    kFloor,
    kCeiling
  } interpolation = Interpolation::kLinear;
};

/// Most dimensions of one table (the NASA models use at most two).
inline constexpr int kMaxTableDims = 8;

/// A function: a gridded table over breakpoint sets, read with its independent variables and
/// written to its dependent variable. data holds the table with the last dimension varying
/// fastest (S-119's order).
struct TableFunction {
  std::string name;
  std::vector<IndependentVar> inputs;            ///< one per dimension, in the table's order
  std::vector<std::vector<double>> breakpoints;  ///< per dimension, strictly increasing
  std::vector<double> data;
  int output = -1;
};

/// A variable (variableDef).
struct Variable {
  std::string name;   ///< name attribute (the S-119 standard name where isStdAIAA)
  std::string id;     ///< varID
  std::string units;  ///< as declared (daveml/units.hpp converts)
  int line = 0;       ///< line of its definition, for messages
  double initial = 0.0;
  bool has_initial = false;
  bool is_input = false;           ///< <isInput/>
  bool is_output = false;          ///< <isOutput/>
  std::optional<double> min, max;  ///< minValue, maxValue: the value is limited to them
  int calculation = -1;            ///< root node of its calculation, or -1
  int function = -1;               ///< the function that writes it, or -1
  /// Set from outside before an evaluation: no calculation and no function writes it.
  bool Settable() const { return calculation < 0 && function < 0; }
};

/// One signal of a check case: a name (the variable's name) with its units and value.
struct CheckSignal {
  std::string name;
  std::string units;
  double value = 0.0;
  std::optional<double> tolerance;  ///< for an output: the allowed absolute difference
  int line = 0;
};

/// A static check case of the file's checkData (staticShot).
struct StaticShot {
  std::string name;
  int line = 0;
  std::vector<CheckSignal> inputs, outputs;
  std::vector<CheckSignal> internal;  ///< internalValues, by varID (name holds the varID)
};

/// A compiled DAVE-ML model.
class Model {
 public:
  const std::string& file() const { return file_; }
  const std::string& title() const { return title_; }
  const std::vector<Variable>& variables() const { return variables_; }
  const std::vector<StaticShot>& check_cases() const { return check_cases_; }
  int VariableCount() const { return static_cast<int>(variables_.size()); }

  /// Index of the variable with this name, or of the one with this varID when no name matches;
  /// nullopt when neither does.
  std::optional<int> Find(const std::string& name_or_id) const;

  /// Every variable at its initial value (NaN where it has none): the values to start from.
  std::vector<double> InitialValues() const;

  /// Whether variable `of`'s value depends, through calculations and functions, on variable
  /// `on` (a variable depends on itself).
  bool DependsOn(int of, int on) const;

  /// Evaluates the model: values has VariableCount() entries, the settable ones (inputs, and
  /// constants, which hold their initial values) already set; every calculated variable and
  /// function output is written, in dependency order, each limited to its minValue and
  /// maxValue. Settable values are limited likewise, in place. Allocates nothing.
  void Evaluate(std::span<double> values) const;

 private:
  friend class ModelBuilder;  // daveml/reader.cpp
  double EvalNode(uint32_t node, const double* values) const;
  double Lookup(const TableFunction& f, const double* values) const;

  std::string file_;
  std::string title_;
  std::vector<Variable> variables_;
  std::vector<ExprNode> nodes_;
  std::vector<uint32_t> args_;
  std::vector<TableFunction> functions_;
  /// Evaluation order: variable indices whose calculation or function is done in turn.
  std::vector<int> order_;
  std::vector<int> limited_settable_;  ///< settable variables with minValue or maxValue
  std::vector<StaticShot> check_cases_;
};

}  // namespace rocket6::daveml
