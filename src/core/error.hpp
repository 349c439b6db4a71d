#pragma once

#include <stdexcept>
#include <string>

namespace rocket6::core {

/// Where in a user's input a problem was found. line/column are 1-based; 0 means unknown.
struct InputLocation {
  std::string file;
  int line = 0;
  int column = 0;
  std::string key;  ///< dotted path of the offending key, e.g. "vehicle.mass_kg"
};

/// Bad user input: carries where it is and what was expected. Caught at the application's
/// edge and printed as one line "file:line:column: key: message" with exit status 2.
class InputError : public std::runtime_error {
 public:
  InputError(InputLocation where, const std::string& message);
  const InputLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  InputLocation where_;
  std::string message_;
};

/// An output could not be written (disk full, an I/O error, a directory that cannot be
/// made): printed as one line naming the file, with exit status 2, like bad input.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An internal invariant was broken: a bug in rocket6, not in the input.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

[[noreturn]] void FailCheck(const char* condition, const char* file, int line);

}  // namespace rocket6::core

/// Internal invariant check, active in every build type.
#define ROCKET6_CHECK(cond) \
  ((cond) ? static_cast<void>(0) : ::rocket6::core::FailCheck(#cond, __FILE__, __LINE__))
