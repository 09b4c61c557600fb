#include "cli.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <iostream>

namespace cli {

void check(int rc, const std::string& what) {
  if (rc != GRASP_OK)
    throw Failure(what + ": " + grasp_error_message() + " (" + grasp_status_name(rc) + ")", rc);
}

Args::Args(int argc, char** argv, int first, const std::vector<std::string>& switches,
           const std::vector<std::string>& values, size_t max_positional) {
  auto listed = [](const std::vector<std::string>& list, const std::string& flag) {
    for (const auto& f : list)
      if (f == flag) return true;
    return false;
  };
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) != 0 || a.size() <= 2) {
      if (positional_.size() == max_positional)
        throw UsageError("unexpected argument \"" + a + "\"" +
                         (max_positional ? " (it takes " + std::to_string(max_positional) + ")" : "") + " (see --help)");
      positional_.push_back(a);
      continue;
    }
    const size_t eq = a.find('=');
    const std::string flag = a.substr(0, eq);
    const bool is_switch = listed(switches, flag);
    if (!is_switch && !listed(values, flag)) throw UsageError("unknown option " + flag + " (see --help)");
    if (values_.count(flag)) throw UsageError(flag + " is given twice");
    if (is_switch) {
      if (eq != std::string::npos) throw UsageError(flag + " takes no value");
      values_[flag] = "1";
    } else if (eq != std::string::npos) {
      values_[flag] = a.substr(eq + 1);
    } else {
      if (i + 1 >= argc) throw UsageError(flag + " needs a value");
      values_[flag] = argv[++i];
    }
  }
}

std::string Args::get(const std::string& flag, const std::string& fallback) const {
  const auto it = values_.find(flag);
  return it == values_.end() ? fallback : it->second;
}

std::string Args::require(const std::string& flag) const {
  if (!has(flag)) throw UsageError("missing " + flag);
  return get(flag);
}

double Args::number(const std::string& flag, double fallback) const {
  if (!has(flag)) return fallback;
  char* end = nullptr;
  const std::string v = get(flag);
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(x)) throw UsageError(flag + " needs a number, not \"" + v + "\"");
  return x;
}

long Args::integer(const std::string& flag, long fallback) const {
  if (!has(flag)) return fallback;
  char* end = nullptr;
  const std::string v = get(flag);
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0') throw UsageError(flag + " needs an integer, not \"" + v + "\"");
  return x;
}

uint32_t threads_option(const Args& a) {
  const long n = a.integer("--threads", 0);
  if (n < 0 || n > 256) throw UsageError("--threads is 0 (one per core) or 1..256, not " + std::to_string(n));
  return uint32_t(n);
}

void parse_point(const std::string& text, double out[3]) {
  double v[3];
  char tail;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &tail) != 3 || !std::isfinite(v[0]) ||
      !std::isfinite(v[1]) || !std::isfinite(v[2]))
    throw UsageError("a point is written x,y,z in metres, not \"" + text + "\"");
  for (int i = 0; i < 3; ++i) out[i] = v[i];
}

Progress::Progress(std::string label) : label_(std::move(label)), tty_(::isatty(2) != 0) {}

Progress::~Progress() {
  if (tty_ && last_ >= 0) std::fprintf(stderr, "\n");
}

void Progress::update(double fraction) {
  if (!tty_) return;
  const int pct = int(std::lround(std::min(1.0, std::max(0.0, fraction)) * 100));
  if (pct == last_) return;
  last_ = pct;
  const int width = 30, filled = pct * width / 100;
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%", label_.c_str(), filled, "##############################",
               width - filled, "", pct);
  std::fflush(stderr);
}

int Progress::callback(int, double fraction, void* user_data) {
  static_cast<Progress*>(user_data)->update(fraction);
  return 0;
}

Ctx make_context(uint64_t seed) {
  grasp_ctx_options o = GRASP_CTX_OPTIONS_INIT;
  o.seed = seed;
  grasp_ctx* c = nullptr;
  check(grasp_ctx_create(&c, GRASP_API_VERSION, &o), "cannot create a context");
  return Ctx(c);
}

std::vector<std::string> class_names(const grasp_ctx* ctx) {
  grasp_model_info info = {};
  info.struct_size = sizeof info;
  check(grasp_ctx_model_info(ctx, &info), "model info");
  std::vector<std::string> out;
  for (uint32_t c = 0; c < info.classes; ++c) {
    const char* name = nullptr;
    check(grasp_ctx_class_name(ctx, c, &name), "model class");
    out.push_back(name);
  }
  return out;
}

grasp_preprocess_options preprocess_options(const Args& a) {
  grasp_preprocess_options o = GRASP_PREPROCESS_OPTIONS_INIT;
  const double deg = a.number("--concavity-angle", 0.0);
  if (!(deg >= 0 && deg < 180))
    throw UsageError("--concavity-angle is the fold angle in degrees, [0, 180) (0: no cut; 40 for clutter)");
  o.concavity_angle = deg * M_PI / 180;
  return o;
}

double min_probability_option(const Args& a) {
  const double p = a.number("--min-probability", 0.0);
  if (!(p >= 0 && p < 1)) throw UsageError("--min-probability is a class probability in [0, 1)");
  return p;
}

Dataset load_dataset(const std::string& folder) {
  grasp_dataset* d = nullptr;
  check(grasp_dataset_load(folder.c_str(), &d), "cannot read dataset " + folder);
  return Dataset(d);
}

Teach open_teaching(const std::string& folder) {
  grasp_teach* t = nullptr;
  check(grasp_teach_open(folder.c_str(), &t), "cannot teach into " + folder);
  return Teach(t);
}

std::pair<uint32_t, uint32_t> dataset_counts(const std::string& folder) {
  const Dataset ds = load_dataset(folder);
  uint32_t views = 0, demos = 0;
  check(grasp_dataset_view_count(ds.get(), &views), "views");
  check(grasp_dataset_demonstration_count(ds.get(), &demos), "demonstrations");
  return {views, demos};
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Failure("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string config_argument(const Args& a, const std::string& flag) {
  const std::string value = a.get(flag, "{}");
  return !value.empty() && value[0] == '{' ? value : read_text(value);
}

grasp_driver_options driver_options(const Args& a) {
  grasp_driver_options o = GRASP_DRIVER_OPTIONS_INIT;
  if (a.has("--isolate")) o.mode = GRASP_DRIVER_ISOLATED;
  return o;
}

double wrap_pi(double a) {
  double w = std::remainder(a, 2 * M_PI);
  if (w <= -M_PI) w += 2 * M_PI;
  return w;
}

void print_json(const nlohmann::json& doc) { std::cout << doc.dump(2) << std::endl; }

}  // namespace cli
