#include "orienter.h"

#include <chrono>
#include <cmath>
#include <cstring>

namespace grasp_orienter {
namespace {

[[noreturn]] void fail(const std::string& message) { throw OrientError(message); }

}  // namespace

void check(int status, const std::string& what) {
  if (status != GRASP_OK) fail(what + ": " + grasp_status_name(status) + ": " + grasp_error_message());
}

std::vector<std::string> open_arm(const std::string& name, const std::string& config, grasp_arm** arm) {
  *arm = nullptr;
  check(grasp_arm_open(name.c_str(), config.c_str(), arm), "cannot open the arm '" + name + "'");
  try {
    grasp_arm_info info = GRASP_ARM_INFO_INIT;
    check(grasp_arm_describe(*arm, &info), "arm describe");
    std::vector<std::string> names;
    for (uint32_t i = 0; i < info.dof; ++i) {
      const char* joint = nullptr;
      check(grasp_arm_joint_name(*arm, i, &joint), "arm joint name");
      names.push_back(joint);
    }
    return names;
  } catch (...) {
    grasp_arm_close(*arm);
    *arm = nullptr;
    throw;
  }
}

Orienter::Orienter(const Options& options) : options_(options) {
  grasp_ctx_options o = GRASP_CTX_OPTIONS_INIT;
  o.seed = options.seed;
  check(grasp_ctx_create(&ctx_, GRASP_API_VERSION, &o), "cannot create a grasp context");
  try {
    check(grasp_model_load(ctx_, options.model.c_str()), "cannot load the model '" + options.model + "'");
    if (!options.arm.empty()) {
      joint_names_ = open_arm(options.arm, options.arm_config, &arm_);
      dof_ = uint32_t(joint_names_.size());
    }
  } catch (...) {
    grasp_arm_close(arm_);
    grasp_ctx_destroy(ctx_);
    throw;
  }
}

Orienter::~Orienter() {
  grasp_arm_close(arm_);
  grasp_ctx_destroy(ctx_);
}

Result Orienter::orient(const Frame& frame, const Eigen::Vector3d& point, bool want_points) const {
  const auto start = std::chrono::steady_clock::now();
  if (!point.allFinite()) fail("the grasp point is not finite");
  const grasp_frame f = frame.view();
  grasp_orient_options o = GRASP_ORIENT_OPTIONS_INIT;
  o.min_class_probability = options_.min_class_probability;
  o.hand_aperture = options_.hand_aperture;
  o.hand_friction = options_.hand_friction;
  o.arm = arm_;
  Result out;
  std::memset(&out.r, 0, sizeof out.r);
  out.r.struct_size = sizeof out.r;
  const double p[3] = {point.x(), point.y(), point.z()};
  check(grasp_orient(ctx_, &f, p, &o, &out.r), "grasp_orient");
  out.class_name = out.r.class_name ? out.r.class_name : "";
  if (want_points) {
    std::vector<uint8_t> mask(size_t(frame.width) * frame.height);
    grasp_preprocess_result pre = {};
    pre.struct_size = sizeof pre;
    check(grasp_preprocess(ctx_, &f, p, nullptr, &pre, mask.data()), "grasp_preprocess");
    for (size_t i = 0; i < mask.size(); ++i)
      if (mask[i]) out.object_points.emplace_back(frame.xyz[3 * i], frame.xyz[3 * i + 1], frame.xyz[3 * i + 2]);
  }
  out.node_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace grasp_orienter
