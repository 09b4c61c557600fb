// Test helper: the status a call fails with (kOk when it does not throw grasp::Error).
#pragma once

#include <functional>

#include "core/error.h"

namespace grasp::test {

inline Status status_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.status();
  }
  return Status::kOk;
}

}  // namespace grasp::test
