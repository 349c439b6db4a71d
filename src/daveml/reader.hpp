// Reads DAVE-ML (ANSI/AIAA S-119-2011) files into a compiled daveml::Model. The XML is parsed
// by pugixml (Debian's libpugixml-dev); this reader interprets the elements the standard
// defines for functions: variableDef (with initialValue, minValue, maxValue, isInput,
// isOutput and a MathML calculation), breakpointDef, griddedTableDef, function (a gridded
// table by reference or inline, or independentVarPts/dependentVarPts), and checkData's
// staticShots. fileHeader and documentation elements are skipped; any other element is refused.
#pragma once

#include <string>

#include "daveml/model.hpp"

namespace rocket6::daveml {

/// Deepest nesting of MathML elements accepted (the NASA models nest about 12).
inline constexpr int kMaxMathDepth = 64;

/// Compiles the DAVE-ML document `text`; `file` names it in messages. Bad input (XML syntax,
/// an unknown element or variable, a table whose size does not match its breakpoints,
/// breakpoints not strictly increasing, a calculation that depends on itself, a number that is
/// not one, ...) throws core::InputError with the file and the line of the offending element.
Model ParseModel(const std::string& text, const std::string& file);

}  // namespace rocket6::daveml
