#include "core/context.h"

#include <utility>

namespace grasp {

Context::Context(ContextOptions options) : options_(std::move(options)) {}

void Context::log(LogLevel level, const std::string& message) const noexcept {
  if (!logs(level)) return;
  try {
    options_.log_sink(level, message);
  } catch (...) {
  }
}

}  // namespace grasp
