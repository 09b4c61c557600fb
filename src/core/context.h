// A context: the options a user created it with (logging, seed) and, once trained or loaded,
// the immutable model that grasp_orient reads. The C ABI's grasp_ctx wraps exactly one.
//
// Threading: the model is replaced only by training or loading, which need exclusive access;
// every const member may be called from many threads at once.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace grasp {

enum class LogLevel : int { kError = 0, kWarning = 1, kInfo = 2, kDebug = 3 };

// Receives one log line (no trailing newline).
using LogSink = std::function<void(LogLevel, const std::string&)>;

struct ContextOptions {
  LogLevel log_level = LogLevel::kWarning;
  uint64_t seed = 1;  // seeds every randomised step (RANSAC, cross-validation folds)
  LogSink log_sink;   // empty: lines are dropped
};

class Context {
 public:
  explicit Context(ContextOptions options = {});

  const ContextOptions& options() const { return options_; }
  bool logs(LogLevel level) const {
    return options_.log_sink && static_cast<int>(level) <= static_cast<int>(options_.log_level);
  }
  // Sends `message` to the sink when `level` passes the threshold. Never throws: a sink that
  // throws is ignored (a log line must not change the outcome of a call).
  void log(LogLevel level, const std::string& message) const noexcept;

 private:
  ContextOptions options_;
};

}  // namespace grasp
