// Shared pieces of the `grasp` command: argument parsing, output (human text or one JSON
// document on stdout), progress bars on stderr, and C ABI error handling. The tool uses the
// public C ABI only (include/grasp/*.h), as any other robot stack would.
#pragma once

#include <grasp/grasp.h>

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cli {

// Exit codes of every subcommand.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;  // the library or the environment failed (message says why)
constexpr int kExitUsage = 2;    // bad command line

// Thrown for a bad command line (exit 2) or a failed call (exit 1).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct Failure : std::runtime_error {
  Failure(const std::string& what, int code = GRASP_E_INTERNAL) : std::runtime_error(what), status(code) {}
  int status;
};

// Throws Failure("<what>: <grasp_error_message()>") unless rc is GRASP_OK.
void check(int rc, const std::string& what);

// A parsed command line: --flag value (or --flag=value), --switch, and positional arguments.
// Everything is checked here, so a command refuses a bad line before any work (UsageError):
// an option not in `switches` or `values` ("unknown option --bogus"), a value flag without its
// value, a switch given a value, an option given twice, more than `max_positional`
// positional arguments.
class Args {
 public:
  Args(int argc, char** argv, int first, const std::vector<std::string>& switches,
       const std::vector<std::string>& values, size_t max_positional = 0);
  bool has(const std::string& flag) const { return values_.count(flag) > 0; }
  std::string get(const std::string& flag, const std::string& fallback = "") const;
  std::string require(const std::string& flag) const;  // UsageError when missing
  double number(const std::string& flag, double fallback) const;
  long integer(const std::string& flag, long fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

// --threads N of a command that simulates training sets: 0 (the default) one per core, else
// 1..256 (UsageError otherwise). The results do not depend on it.
uint32_t threads_option(const Args& a);

// Parses "x,y,z" into three doubles (UsageError otherwise).
void parse_point(const std::string& text, double out[3]);

// Progress bar on stderr when it is a terminal (silent otherwise).
class Progress {
 public:
  explicit Progress(std::string label);
  ~Progress();
  void update(double fraction);
  // grasp_progress_fn adapter: user_data is a Progress*.
  static int callback(int stage, double fraction, void* user_data);

 private:
  std::string label_;
  bool tty_;
  int last_ = -1;
};

// RAII owners of C handles.
struct CtxDeleter {
  void operator()(grasp_ctx* c) const { grasp_ctx_destroy(c); }
};
struct DatasetDeleter {
  void operator()(grasp_dataset* d) const { grasp_dataset_destroy(d); }
};
struct CameraDeleter {
  void operator()(grasp_camera* c) const { grasp_camera_close(c); }
};
struct ArmDeleter {
  void operator()(grasp_arm* a) const { grasp_arm_close(a); }
};
struct TeachDeleter {
  void operator()(grasp_teach* t) const { grasp_teach_close(t); }
};
using Ctx = std::unique_ptr<grasp_ctx, CtxDeleter>;
using Dataset = std::unique_ptr<grasp_dataset, DatasetDeleter>;
using Camera = std::unique_ptr<grasp_camera, CameraDeleter>;
using Arm = std::unique_ptr<grasp_arm, ArmDeleter>;
using Teach = std::unique_ptr<grasp_teach, TeachDeleter>;

// The contents of a text file (Failure naming it when unreadable).
std::string read_text(const std::string& path);

// A driver configuration flag (--camera-config, --arm-config): inline JSON (it starts with
// '{'), or the name of a file holding it; "{}" when the flag is absent.
std::string config_argument(const Args& a, const std::string& flag);

// The driver mode a command line asks for: --isolate runs drivers in child processes
// (grasp.h, "Drivers"), so one that crashes or hangs fails the command with a message.
grasp_driver_options driver_options(const Args& a);

// An angle wrapped into (−π, π].
double wrap_pi(double a);

Ctx make_context(uint64_t seed);
Dataset load_dataset(const std::string& folder);
// A teaching session on `folder` (grasp_teach_open; Failure naming the folder, e.g. when another
// session holds it).
Teach open_teaching(const std::string& folder);
// The folder read back (load_dataset): its views and demonstrations.
std::pair<uint32_t, uint32_t> dataset_counts(const std::string& folder);

// The class names of the context's trained model, by class id.
std::vector<std::string> class_names(const grasp_ctx* ctx);

// --min-probability P (grasp_orient_options.min_class_probability), 0 when absent; a value
// outside [0, 1) is a UsageError.
double min_probability_option(const Args& a);

// Writes `doc` to stdout when --json was given (one document, then a newline).
void print_json(const nlohmann::json& doc);

// Preprocessing options: the defaults, and --concavity-angle DEG (isolation in clutter,
// grasp_preprocess_options.concavity_angle; a value outside [0, 180) is a UsageError).
grasp_preprocess_options preprocess_options(const Args& a);

// Training options from --grid, --degree, --c, --coef0, --folds (any SVM value fixes the SVM),
// --size-weight W (layer 1's metric-size extension) and the preprocessing options above, written to *preprocess (which the result points to:
// it must outlive the result's use).
grasp_train_options train_options(const Args& a, grasp_preprocess_options* preprocess);

// Subcommands: argc/argv are the whole command line; argv[1] is the subcommand.
int cmd_version(int argc, char** argv);
int cmd_info(int argc, char** argv);
int cmd_train(int argc, char** argv);
int cmd_eval(int argc, char** argv);
int cmd_orient(int argc, char** argv);
int cmd_segment(int argc, char** argv);
int cmd_plugin(int argc, char** argv);
int cmd_simulate(int argc, char** argv);
int cmd_demo(int argc, char** argv);
int cmd_record(int argc, char** argv);
int cmd_teach(int argc, char** argv);
int cmd_bench(int argc, char** argv);

}  // namespace cli
