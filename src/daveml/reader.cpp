#include "daveml/reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <pugixml.hpp>
#include <string_view>

#include "core/error.hpp"

namespace rocket6::daveml {

// Builds a Model from the parsed XML; a friend of Model. Errors carry the line of the element.
class ModelBuilder {
 public:
  ModelBuilder(const std::string& text, const std::string& file) : text_(text), file_(file) {
    line_starts_.push_back(0);
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') line_starts_.push_back(i + 1);
    }
  }

  Model Build();

 private:
  int LineAt(std::ptrdiff_t offset) const {
    if (offset < 0) return 0;
    const auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(),
                                     static_cast<std::size_t>(offset));
    return static_cast<int>(it - line_starts_.begin());
  }
  int Line(const pugi::xml_node& n) const { return LineAt(n.offset_debug()); }

  [[noreturn]] void Fail(const pugi::xml_node& n, const std::string& message) const {
    throw core::InputError({file_, Line(n), 0, ""}, message);
  }
  [[noreturn]] void FailAt(int line, const std::string& message) const {
    throw core::InputError({file_, line, 0, ""}, message);
  }

  static std::string_view LocalName(const pugi::xml_node& n) {
    std::string_view name = n.name();
    const auto colon = name.find(':');
    return colon == std::string_view::npos ? name : name.substr(colon + 1);
  }
  static bool Is(const pugi::xml_node& n, std::string_view name) { return LocalName(n) == name; }

  /// The concatenated character data of an element (comments are not part of it).
  static std::string Text(const pugi::xml_node& n) {
    std::string s;
    for (const pugi::xml_node c : n.children()) {
      if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) {
        s += c.value();
        s += ' ';
      }
    }
    return s;
  }

  std::string RequiredAttribute(const pugi::xml_node& n, const char* name) const {
    const pugi::xml_attribute a = n.attribute(name);
    if (!a || std::string_view(a.value()).empty()) {
      Fail(n, fmt::format("<{}> needs the attribute {}", LocalName(n), name));
    }
    return a.value();
  }

  double Number(std::string_view text, const pugi::xml_node& n, int line, const char* what) const;
  std::optional<double> NumberAttribute(const pugi::xml_node& n, const char* name) const {
    const pugi::xml_attribute a = n.attribute(name);
    if (!a) return std::nullopt;
    return Number(a.value(), n, Line(n), name);
  }
  /// Numbers separated by commas or white space, as in bpVals and dataTable.
  std::vector<double> NumberList(const pugi::xml_node& n, const char* what) const;

  int VariableById(const std::string& id, const pugi::xml_node& where) const {
    const auto it = var_by_id_.find(id);
    if (it == var_by_id_.end()) Fail(where, fmt::format("unknown variable '{}' (no varID)", id));
    return it->second;
  }

  void ReadVariable(const pugi::xml_node& n);
  void ReadBreakpoints(const pugi::xml_node& n);
  struct Table {
    std::vector<std::string> bp_ids;
    std::vector<double> data;
    int line = 0;
  };
  Table ReadTable(const pugi::xml_node& n) const;
  void ReadFunction(const pugi::xml_node& n);
  void ReadCheckData(const pugi::xml_node& n);
  uint32_t Compile(const pugi::xml_node& n, int depth);
  uint32_t Emit(ExprNode node, const std::vector<uint32_t>& args);
  uint32_t CompileApply(const pugi::xml_node& n, int depth);
  uint32_t CompilePiecewise(const pugi::xml_node& n, int depth);
  void Order();

  const std::string& text_;
  const std::string& file_;
  std::vector<std::size_t> line_starts_;
  Model m_;
  std::map<std::string, int> var_by_id_;
  std::map<std::string, std::vector<double>> breakpoints_;
  std::map<std::string, int> breakpoint_lines_;
  std::map<std::string, Table> tables_;
  std::vector<std::pair<int, pugi::xml_node>> calculations_;  // variable, its <math>
};

double ModelBuilder::Number(std::string_view text, const pugi::xml_node& n, int line,
                            const char* what) const {
  const auto first = text.find_first_not_of(" \t\r\n");
  const auto last = text.find_last_not_of(" \t\r\n");
  const std::string s(first == std::string_view::npos ? std::string_view{}
                                                      : text.substr(first, last - first + 1));
  char* end = nullptr;
  errno = 0;
  const double v = s.empty() ? 0.0 : std::strtod(s.c_str(), &end);
  // strtod also takes "inf", "nan" and hexadecimal: a file's numbers are decimal.
  const bool decimal = !s.empty() && s.find_first_not_of("0123456789+-.eE") == std::string::npos;
  if (s.empty() || !decimal || end != s.c_str() + s.size() || !std::isfinite(v)) {
    (void)n;
    FailAt(line, fmt::format("{}: '{}' is not a finite decimal number", what,
                             s.size() > 40 ? s.substr(0, 40) + "..." : s));
  }
  return v;
}

std::vector<double> ModelBuilder::NumberList(const pugi::xml_node& n, const char* what) const {
  std::vector<double> out;
  for (const pugi::xml_node c : n.children()) {
    if (c.type() != pugi::node_pcdata && c.type() != pugi::node_cdata) continue;
    const std::string_view s = c.value();
    const std::ptrdiff_t base = c.offset_debug();
    std::size_t i = 0;
    while (i < s.size()) {
      while (i < s.size() && std::strchr(" \t\r\n,", s[i]) != nullptr) ++i;
      if (i >= s.size()) break;
      std::size_t j = i;
      while (j < s.size() && std::strchr(" \t\r\n,", s[j]) == nullptr) ++j;
      const int line = base >= 0 ? LineAt(base + static_cast<std::ptrdiff_t>(i)) : Line(n);
      out.push_back(Number(s.substr(i, j - i), n, line, what));
      i = j;
    }
  }
  return out;
}

void ModelBuilder::ReadVariable(const pugi::xml_node& n) {
  Variable v;
  v.name = RequiredAttribute(n, "name");
  v.id = RequiredAttribute(n, "varID");
  v.units = n.attribute("units").value();
  v.line = Line(n);
  if (const auto x = NumberAttribute(n, "initialValue")) {
    v.initial = *x;
    v.has_initial = true;
  }
  v.min = NumberAttribute(n, "minValue");
  v.max = NumberAttribute(n, "maxValue");
  if (v.min && v.max && *v.min > *v.max) {
    Fail(n, fmt::format("variable '{}': minValue {} is above maxValue {}", v.id, *v.min, *v.max));
  }
  if (var_by_id_.count(v.id) != 0) {
    Fail(n, fmt::format("varID '{}' is defined twice (first on line {})", v.id,
                        m_.variables_[var_by_id_[v.id]].line));
  }
  const int index = static_cast<int>(m_.variables_.size());
  for (const pugi::xml_node c : n.children()) {
    if (c.type() != pugi::node_element) continue;
    if (Is(c, "isInput")) {
      v.is_input = true;
    } else if (Is(c, "isOutput")) {
      v.is_output = true;
    } else if (Is(c, "calculation")) {
      pugi::xml_node math;
      for (const pugi::xml_node k : c.children()) {
        if (k.type() != pugi::node_element) continue;
        if (!Is(k, "math") || math) Fail(k, "<calculation> holds one <math> element");
        math = k;
      }
      if (!math) Fail(c, "<calculation> without a <math> element");
      calculations_.emplace_back(index, math);
    } else if (!Is(c, "description") && !Is(c, "isStdAIAA") && !Is(c, "provenance") &&
               !Is(c, "isState") && !Is(c, "isStateDeriv") && !Is(c, "uncertainty")) {
      Fail(c, fmt::format("unknown element <{}> in <variableDef>", LocalName(c)));
    }
  }
  var_by_id_[v.id] = index;
  m_.variables_.push_back(std::move(v));
}

void ModelBuilder::ReadBreakpoints(const pugi::xml_node& n) {
  const std::string id = RequiredAttribute(n, "bpID");
  if (breakpoints_.count(id) != 0) Fail(n, fmt::format("bpID '{}' is defined twice", id));
  const pugi::xml_node vals = n.child("bpVals");
  if (!vals) Fail(n, fmt::format("breakpoint set '{}' has no <bpVals>", id));
  std::vector<double> bp = NumberList(vals, "bpVals");
  if (bp.empty()) Fail(vals, fmt::format("breakpoint set '{}' is empty", id));
  for (std::size_t i = 1; i < bp.size(); ++i) {
    if (!(bp[i] > bp[i - 1])) {
      Fail(vals, fmt::format("breakpoints of '{}' must increase strictly ({} after {})", id, bp[i],
                             bp[i - 1]));
    }
  }
  breakpoints_[id] = std::move(bp);
  breakpoint_lines_[id] = Line(n);
}

ModelBuilder::Table ModelBuilder::ReadTable(const pugi::xml_node& n) const {
  Table t;
  t.line = Line(n);
  const pugi::xml_node refs = n.child("breakpointRefs");
  if (!refs) Fail(n, "<griddedTableDef> without <breakpointRefs>");
  for (const pugi::xml_node r : refs.children()) {
    if (r.type() != pugi::node_element) continue;
    if (!Is(r, "bpRef"))
      Fail(r, fmt::format("unknown element <{}> in <breakpointRefs>", LocalName(r)));
    const std::string id = RequiredAttribute(r, "bpID");
    if (breakpoints_.count(id) == 0) Fail(r, fmt::format("unknown breakpoint set '{}'", id));
    t.bp_ids.push_back(id);
  }
  if (t.bp_ids.empty()) Fail(refs, "a table needs at least one <bpRef>");
  if (t.bp_ids.size() > static_cast<std::size_t>(kMaxTableDims)) {
    Fail(refs,
         fmt::format("{} dimensions; at most {} are supported", t.bp_ids.size(), kMaxTableDims));
  }
  const pugi::xml_node data = n.child("dataTable");
  if (!data) Fail(n, "<griddedTableDef> without <dataTable>");
  t.data = NumberList(data, "dataTable");
  std::size_t expected = 1;
  std::string shape;
  for (const std::string& id : t.bp_ids) {
    // Past the values given the product cannot match them: stop before it could overflow.
    if (expected <= t.data.size()) expected *= breakpoints_.at(id).size();
    shape += fmt::format("{}{}", shape.empty() ? "" : " x ", breakpoints_.at(id).size());
  }
  if (t.data.size() != expected) {
    Fail(data, fmt::format("the table has {} values; its breakpoints ({}) need {}", t.data.size(),
                           shape, expected));
  }
  return t;
}

void ModelBuilder::ReadFunction(const pugi::xml_node& n) {
  TableFunction f;
  f.name = n.attribute("name").value();
  std::vector<pugi::xml_node> independents;
  pugi::xml_node dependent, defn, ipts, dpts;
  for (const pugi::xml_node c : n.children()) {
    if (c.type() != pugi::node_element) continue;
    if (Is(c, "independentVarRef")) {
      independents.push_back(c);
    } else if (Is(c, "dependentVarRef")) {
      dependent = c;
    } else if (Is(c, "functionDefn")) {
      defn = c;
    } else if (Is(c, "independentVarPts")) {
      ipts = c;
    } else if (Is(c, "dependentVarPts")) {
      dpts = c;
    } else if (!Is(c, "description") && !Is(c, "provenance")) {
      Fail(c, fmt::format("unknown element <{}> in <function>", LocalName(c)));
    }
  }
  Table table;
  if (ipts || dpts) {
    // The simple form: one independent variable with its points, one dependent with its values.
    if (!ipts || !dpts || defn || !independents.empty() || dependent) {
      Fail(n, "a <function> with points has one <independentVarPts> and one <dependentVarPts>");
    }
    independents.push_back(ipts);
    dependent = dpts;
    std::vector<double> x = NumberList(ipts, "independentVarPts");
    for (std::size_t i = 1; i < x.size(); ++i) {
      if (!(x[i] > x[i - 1])) {
        Fail(ipts, fmt::format("independent points must increase strictly ({} after {})", x[i],
                               x[i - 1]));
      }
    }
    table.data = NumberList(dpts, "dependentVarPts");
    if (x.empty() || table.data.size() != x.size()) {
      Fail(dpts, fmt::format("{} dependent values for {} independent points", table.data.size(),
                             x.size()));
    }
    f.breakpoints.push_back(std::move(x));
  } else {
    if (!dependent) Fail(n, "<function> without <dependentVarRef>");
    if (!defn) Fail(n, "<function> without <functionDefn>");
    pugi::xml_node body;
    for (const pugi::xml_node c : defn.children()) {
      if (c.type() != pugi::node_element) continue;
      if (body) Fail(c, "<functionDefn> holds one table");
      body = c;
    }
    if (!body) Fail(defn, "<functionDefn> without a table");
    if (Is(body, "griddedTableRef")) {
      const std::string id = RequiredAttribute(body, "gtID");
      const auto it = tables_.find(id);
      if (it == tables_.end()) Fail(body, fmt::format("unknown table '{}'", id));
      table = it->second;
    } else if (Is(body, "griddedTableDef")) {
      table = ReadTable(body);
    } else if (Is(body, "ungriddedTableDef") || Is(body, "ungriddedTableRef")) {
      Fail(body, "ungridded tables are not supported (gridded tables only)");
    } else {
      Fail(body, fmt::format("unknown element <{}> in <functionDefn>", LocalName(body)));
    }
    for (const std::string& id : table.bp_ids) f.breakpoints.push_back(breakpoints_.at(id));
    if (independents.size() != table.bp_ids.size()) {
      Fail(n, fmt::format("{} independent variables for a table of {} dimensions",
                          independents.size(), table.bp_ids.size()));
    }
  }
  f.data = std::move(table.data);
  for (const pugi::xml_node& r : independents) {
    IndependentVar in;
    in.variable = VariableById(RequiredAttribute(r, "varID"), r);
    if (const auto lo = NumberAttribute(r, "min")) in.min = *lo;
    if (const auto hi = NumberAttribute(r, "max")) in.max = *hi;
    if (in.min > in.max) Fail(r, fmt::format("min {} is above max {}", in.min, in.max));
    const std::string_view ex = r.attribute("extrapolate").value();
    if (ex == "min" || ex == "both") in.extrapolate_low = true;
    if (ex == "max" || ex == "both") in.extrapolate_high = true;
    if (!ex.empty() && ex != "neither" && ex != "min" && ex != "max" && ex != "both") {
      Fail(r, fmt::format("extrapolate=\"{}\": expected neither, min, max or both", ex));
    }
    const std::string_view ip = r.attribute("interpolate").value();
    if (ip == "floor") {
      in.interpolation = IndependentVar::Interpolation::kFloor;
    } else if (ip == "ceiling") {
      in.interpolation = IndependentVar::Interpolation::kCeiling;
    } else if (!ip.empty() && ip != "linear") {
      Fail(r, fmt::format("interpolate=\"{}\" is not supported (linear, floor or ceiling)", ip));
    }
    f.inputs.push_back(in);
  }
  f.output = VariableById(RequiredAttribute(dependent, "varID"), dependent);
  Variable& out = m_.variables_[f.output];
  if (out.function >= 0) {
    Fail(dependent, fmt::format("variable '{}' is the output of two functions", out.id));
  }
  out.function = static_cast<int>(m_.functions_.size());
  m_.functions_.push_back(std::move(f));
}

void ModelBuilder::ReadCheckData(const pugi::xml_node& n) {
  for (const pugi::xml_node shot : n.children()) {
    if (shot.type() != pugi::node_element) continue;
    if (!Is(shot, "staticShot")) {
      Fail(shot,
           fmt::format("unknown element <{}> in <checkData> (staticShot only)", LocalName(shot)));
    }
    StaticShot s;
    s.name = shot.attribute("name").value();
    s.line = Line(shot);
    const auto signals = [&](const pugi::xml_node& list, std::vector<CheckSignal>& out,
                             bool by_id) {
      for (const pugi::xml_node sig : list.children()) {
        if (sig.type() != pugi::node_element) continue;
        if (!Is(sig, "signal")) Fail(sig, fmt::format("unknown element <{}>", LocalName(sig)));
        CheckSignal c;
        c.line = Line(sig);
        const pugi::xml_node name = sig.child(by_id ? "varID" : "signalName");
        if (!name) Fail(sig, by_id ? "<signal> without <varID>" : "<signal> without <signalName>");
        c.name = Text(name);
        c.name.erase(0, c.name.find_first_not_of(" \t\r\n"));
        c.name.erase(c.name.find_last_not_of(" \t\r\n") + 1);
        const bool known = by_id ? var_by_id_.count(c.name) != 0 : m_.Find(c.name).has_value();
        if (!known) Fail(sig, fmt::format("check signal '{}' is no variable of the model", c.name));
        c.units = Text(sig.child("signalUnits"));
        c.units.erase(0, c.units.find_first_not_of(" \t\r\n"));
        c.units.erase(c.units.find_last_not_of(" \t\r\n") + 1);
        const pugi::xml_node value = sig.child("signalValue");
        if (!value) Fail(sig, "<signal> without <signalValue>");
        c.value = Number(Text(value), value, Line(value), "signalValue");
        if (const pugi::xml_node tol = sig.child("tol")) {
          c.tolerance = Number(Text(tol), tol, Line(tol), "tol");
        }
        out.push_back(std::move(c));
      }
    };
    for (const pugi::xml_node part : shot.children()) {
      if (part.type() != pugi::node_element) continue;
      if (Is(part, "checkInputs")) {
        signals(part, s.inputs, false);
      } else if (Is(part, "checkOutputs")) {
        signals(part, s.outputs, false);
      } else if (Is(part, "internalValues")) {
        signals(part, s.internal, true);
      } else if (!Is(part, "description") && !Is(part, "provenance")) {
        Fail(part, fmt::format("unknown element <{}> in <staticShot>", LocalName(part)));
      }
    }
    m_.check_cases_.push_back(std::move(s));
  }
}

uint32_t ModelBuilder::Emit(ExprNode node, const std::vector<uint32_t>& args) {
  node.first = static_cast<uint32_t>(m_.args_.size());
  node.count = static_cast<uint32_t>(args.size());
  m_.args_.insert(m_.args_.end(), args.begin(), args.end());
  m_.nodes_.push_back(node);
  return static_cast<uint32_t>(m_.nodes_.size() - 1);
}

uint32_t ModelBuilder::Compile(const pugi::xml_node& n, int depth) {
  if (depth > kMaxMathDepth)
    Fail(n, fmt::format("MathML nested deeper than {} levels", kMaxMathDepth));
  const std::string_view name = LocalName(n);
  ExprNode node;
  if (name == "cn") {
    node.op = Operator::kConstant;
    const std::string_view type = n.attribute("type").value();
    if (type == "e-notation") {
      // <cn type="e-notation">mantissa<sep/>exponent</cn>
      std::string parts[2];
      int k = 0;
      for (const pugi::xml_node c : n.children()) {
        if (c.type() == pugi::node_element && Is(c, "sep")) {
          ++k;
        } else if (c.type() == pugi::node_pcdata && k < 2) {
          parts[k] += c.value();
        }
      }
      if (k != 1) Fail(n, "<cn type=\"e-notation\"> needs one <sep/>");
      node.value = Number(parts[0], n, Line(n), "cn") *
                   std::pow(10.0, Number(parts[1], n, Line(n), "cn exponent"));
      if (!std::isfinite(node.value)) Fail(n, "<cn> overflows");
    } else if (type.empty() || type == "real" || type == "integer") {
      node.value = Number(Text(n), n, Line(n), "cn");
    } else {
      Fail(n, fmt::format("<cn type=\"{}\"> is not supported", type));
    }
    return Emit(node, {});
  }
  if (name == "ci") {
    std::string id = Text(n);
    id.erase(0, id.find_first_not_of(" \t\r\n"));
    id.erase(id.find_last_not_of(" \t\r\n") + 1);
    node.op = Operator::kVariable;
    node.variable = VariableById(id, n);
    return Emit(node, {});
  }
  const std::pair<std::string_view, double> constants[] = {
      {"pi", std::numbers::pi}, {"exponentiale", std::numbers::e}, {"true", 1.0}, {"false", 0.0}};
  for (const auto& [cname, value] : constants) {
    if (name == cname) {
      node.value = value;
      return Emit(node, {});
    }
  }
  if (name == "apply") return CompileApply(n, depth);
  if (name == "piecewise") return CompilePiecewise(n, depth);
  Fail(n, fmt::format("unsupported MathML element <{}>", name));
}

uint32_t ModelBuilder::CompilePiecewise(const pugi::xml_node& n, int depth) {
  std::vector<uint32_t> args;
  ExprNode node;
  node.op = Operator::kPiecewise;
  for (const pugi::xml_node c : n.children()) {
    if (c.type() != pugi::node_element) continue;
    std::vector<pugi::xml_node> parts;
    for (const pugi::xml_node k : c.children()) {
      if (k.type() == pugi::node_element) parts.push_back(k);
    }
    if (Is(c, "piece")) {
      if (node.has_otherwise) Fail(c, "<piece> after <otherwise>");
      if (parts.size() != 2) Fail(c, "<piece> holds a value and a condition");
      args.push_back(Compile(parts[0], depth + 1));
      args.push_back(Compile(parts[1], depth + 1));
    } else if (Is(c, "otherwise")) {
      if (node.has_otherwise) Fail(c, "a second <otherwise>");
      if (parts.size() != 1) Fail(c, "<otherwise> holds one value");
      args.push_back(Compile(parts[0], depth + 1));
      node.has_otherwise = true;
    } else {
      Fail(c, fmt::format("unknown element <{}> in <piecewise>", LocalName(c)));
    }
  }
  if (args.empty()) Fail(n, "empty <piecewise>");
  return Emit(node, args);
}

uint32_t ModelBuilder::CompileApply(const pugi::xml_node& n, int depth) {
  std::vector<pugi::xml_node> children;
  for (const pugi::xml_node c : n.children()) {
    if (c.type() == pugi::node_element) children.push_back(c);
  }
  if (children.empty()) Fail(n, "empty <apply>");
  const pugi::xml_node op = children.front();
  const std::string_view name = LocalName(op);
  // <apply><piecewise>...</piecewise></apply>, as the NASA models write it.
  if (name == "piecewise") {
    if (children.size() != 1) Fail(n, "<apply> of <piecewise> takes no arguments");
    return CompilePiecewise(op, depth + 1);
  }
  struct OpSpec {
    std::string_view name;
    Operator op;
    int min_args, max_args;  // max -1: any number
  };
  static constexpr OpSpec kOps[] = {
      {"plus", Operator::kPlus, 1, -1},
      {"minus", Operator::kMinus, 1, 2},
      {"times", Operator::kTimes, 1, -1},
      {"divide", Operator::kDivide, 2, 2},
      {"power", Operator::kPower, 2, 2},
      {"root", Operator::kRoot, 1, 1},
      {"quotient", Operator::kQuotient, 2, 2},
      {"rem", Operator::kRem, 2, 2},
      {"abs", Operator::kAbs, 1, 1},
      {"floor", Operator::kFloor, 1, 1},
      {"ceiling", Operator::kCeiling, 1, 1},
      {"exp", Operator::kExp, 1, 1},
      {"ln", Operator::kLn, 1, 1},
      {"log", Operator::kLog, 1, 1},
      {"sin", Operator::kSin, 1, 1},
      {"cos", Operator::kCos, 1, 1},
      {"tan", Operator::kTan, 1, 1},
      {"arcsin", Operator::kArcsin, 1, 1},
      {"arccos", Operator::kArccos, 1, 1},
      {"arctan", Operator::kArctan, 1, 1},
      {"min", Operator::kMin, 1, -1},
      {"max", Operator::kMax, 1, -1},
      {"eq", Operator::kEq, 2, 2},
      {"neq", Operator::kNeq, 2, 2},
      {"lt", Operator::kLt, 2, 2},
      {"leq", Operator::kLeq, 2, 2},
      {"gt", Operator::kGt, 2, 2},
      {"geq", Operator::kGeq, 2, 2},
      {"and", Operator::kAnd, 1, -1},
      {"or", Operator::kOr, 1, -1},
      {"xor", Operator::kXor, 1, -1},
      {"not", Operator::kNot, 1, 1},
  };
  const OpSpec* spec = nullptr;
  static constexpr OpSpec kAtan2{"atan2", Operator::kAtan2, 2, 2};
  if (name == "csymbol") {
    std::string symbol = Text(op);
    symbol.erase(0, symbol.find_first_not_of(" \t\r\n"));
    symbol.erase(symbol.find_last_not_of(" \t\r\n") + 1);
    if (symbol != "atan2") Fail(op, fmt::format("unsupported <csymbol> '{}' (atan2 only)", symbol));
    spec = &kAtan2;
  } else {
    for (const OpSpec& s : kOps) {
      if (s.name == name) spec = &s;
    }
  }
  if (spec == nullptr) Fail(op, fmt::format("unsupported MathML operator <{}>", name));
  if (op.first_child() && name != "csymbol") {
    Fail(op, fmt::format("the operator <{}/> is an empty element", name));
  }
  ExprNode node;
  node.op = spec->op;
  std::vector<uint32_t> args;
  // root and log take their degree or base as a qualifier element first.
  std::size_t first_arg = 1;
  if ((node.op == Operator::kRoot || node.op == Operator::kLog) && children.size() > 1 &&
      (Is(children[1], "degree") || Is(children[1], "logbase"))) {
    const bool root = node.op == Operator::kRoot;
    if (!Is(children[1], root ? "degree" : "logbase")) {
      Fail(children[1], fmt::format("<{}> does not take <{}>", name, LocalName(children[1])));
    }
    pugi::xml_node q;
    for (const pugi::xml_node k : children[1].children()) {
      if (k.type() == pugi::node_element) q = k;
    }
    if (!q) Fail(children[1], fmt::format("empty <{}>", LocalName(children[1])));
    args.push_back(Compile(q, depth + 1));
    first_arg = 2;
  }
  const int given = static_cast<int>(children.size() - first_arg);
  if (given < spec->min_args || (spec->max_args >= 0 && given > spec->max_args)) {
    const std::string expected = spec->max_args < 0 ? fmt::format("at least {}", spec->min_args)
                                 : spec->min_args == spec->max_args
                                     ? fmt::format("{}", spec->min_args)
                                     : fmt::format("{} or {}", spec->min_args, spec->max_args);
    Fail(n, fmt::format("<{}> takes {} argument{}, not {}", name, expected,
                        spec->max_args == 1 ? "" : "s", given));
  }
  for (std::size_t i = first_arg; i < children.size(); ++i) {
    args.push_back(Compile(children[i], depth + 1));
  }
  return Emit(node, args);
}

void ModelBuilder::Order() {
  // Dependencies of each variable's definition, then a depth-first topological order that
  // reports the first cycle found.
  const int n = m_.VariableCount();
  std::vector<std::vector<int>> deps(n);
  for (int i = 0; i < n; ++i) {
    const Variable& v = m_.variables_[i];
    if (v.calculation >= 0) {
      std::vector<uint32_t> stack{static_cast<uint32_t>(v.calculation)};
      while (!stack.empty()) {
        const ExprNode& e = m_.nodes_[stack.back()];
        stack.pop_back();
        if (e.op == Operator::kVariable) deps[i].push_back(e.variable);
        for (uint32_t k = 0; k < e.count; ++k) stack.push_back(m_.args_[e.first + k]);
      }
    } else if (v.function >= 0) {
      for (const IndependentVar& in : m_.functions_[v.function].inputs) {
        deps[i].push_back(in.variable);
      }
    }
  }
  enum class Mark : uint8_t { kNone, kActive, kDone };
  std::vector<Mark> mark(n, Mark::kNone);
  std::vector<int> path;
  // Iterative DFS: (variable, next dependency to visit).
  for (int root = 0; root < n; ++root) {
    if (mark[root] != Mark::kNone) continue;
    std::vector<std::pair<int, std::size_t>> stack{{root, 0}};
    mark[root] = Mark::kActive;
    while (!stack.empty()) {
      auto& [v, next] = stack.back();
      if (next < deps[v].size()) {
        const int d = deps[v][next++];
        if (mark[d] == Mark::kActive) {
          std::string cycle = m_.variables_[d].id;
          bool in_cycle = false;
          for (const auto& [w, unused] : stack) {
            if (w == d) in_cycle = true;
            if (in_cycle && w != d) cycle += " -> " + m_.variables_[w].id;
          }
          cycle += " -> " + m_.variables_[d].id;
          FailAt(m_.variables_[d].line,
                 fmt::format("variable '{}' depends on itself: {}", m_.variables_[d].id, cycle));
        }
        if (mark[d] == Mark::kNone) {
          mark[d] = Mark::kActive;
          stack.emplace_back(d, 0);
        }
        continue;
      }
      mark[v] = Mark::kDone;
      if (!m_.variables_[v].Settable()) m_.order_.push_back(v);
      stack.pop_back();
    }
  }
  for (int i = 0; i < n; ++i) {
    const Variable& v = m_.variables_[i];
    if (v.Settable() && (v.min || v.max)) m_.limited_settable_.push_back(i);
  }
}

Model ModelBuilder::Build() {
  m_.file_ = file_;
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed =
      doc.load_buffer(text_.data(), text_.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!parsed) {
    FailAt(LineAt(parsed.offset), fmt::format("not well-formed XML: {}", parsed.description()));
  }
  const pugi::xml_node root = doc.document_element();
  if (!root || !Is(root, "DAVEfunc")) {
    FailAt(root ? Line(root) : 1,
           fmt::format("not a DAVE-ML model: the root element is <{}>, expected <DAVEfunc>",
                       root ? std::string(LocalName(root)) : std::string()));
  }
  std::vector<pugi::xml_node> functions;
  pugi::xml_node check;
  for (const pugi::xml_node c : root.children()) {
    if (c.type() != pugi::node_element) continue;
    if (Is(c, "fileHeader")) {
      m_.title_ = c.attribute("name").value();
    } else if (Is(c, "variableDef")) {
      ReadVariable(c);
    } else if (Is(c, "breakpointDef")) {
      ReadBreakpoints(c);
    } else if (Is(c, "griddedTableDef")) {
      const std::string id = RequiredAttribute(c, "gtID");
      if (tables_.count(id) != 0) Fail(c, fmt::format("gtID '{}' is defined twice", id));
      functions.push_back(c);  // read after all breakpoint sets (they may follow it)
    } else if (Is(c, "ungriddedTableDef")) {
      Fail(c, "ungridded tables are not supported (gridded tables only)");
    } else if (Is(c, "function")) {
      functions.push_back(c);
    } else if (Is(c, "checkData")) {
      if (check) Fail(c, "a second <checkData>");
      check = c;
    } else {
      Fail(c, fmt::format("unknown element <{}> in <DAVEfunc>", LocalName(c)));
    }
  }
  // Tables first (functions may refer to tables defined after them), then the functions.
  for (const pugi::xml_node& c : functions) {
    if (Is(c, "griddedTableDef")) tables_[RequiredAttribute(c, "gtID")] = ReadTable(c);
  }
  for (const pugi::xml_node& c : functions) {
    if (Is(c, "function")) ReadFunction(c);
  }
  for (const auto& [index, math] : calculations_) {
    pugi::xml_node expr;
    for (const pugi::xml_node k : math.children()) {
      if (k.type() != pugi::node_element) continue;
      if (expr) Fail(k, "<math> holds one expression");
      expr = k;
    }
    if (!expr) Fail(math, "empty <math>");
    Variable& v = m_.variables_[index];
    if (v.function >= 0) {
      FailAt(v.line,
             fmt::format("variable '{}' has a calculation and is a function's output", v.id));
    }
    const uint32_t node = Compile(expr, 1);
    m_.variables_[index].calculation = static_cast<int>(node);
  }
  Order();
  if (check) ReadCheckData(check);
  return std::move(m_);
}

Model ParseModel(const std::string& text, const std::string& file) {
  return ModelBuilder(text, file).Build();
}

}  // namespace rocket6::daveml
