// The message of the core::InputError a call throws, for tests of refusals.
#pragma once

#include <functional>
#include <string>

#include "core/error.hpp"

namespace rocket6::testing_support {

/// The message of the InputError that fn throws ("" when it throws none; any other exception
/// passes through and fails the test).
inline std::string InputErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace rocket6::testing_support
