#include "eval/trial.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
#include "core/evaluation.h"
#include "core/hand_fit.h"
#include "sim/object.h"
#include "sim/rasterizer.h"
#include "sim/render.h"

namespace grasp::eval {

// The built-ins report their symmetry (sim::ObjectModel::symmetry, from their geometry); the
// YCB scans of data/meshes/ycb by inspection of the objects: cans, cups and the bowl are round;
// the boxes, the brick and the wood block map onto themselves by a half turn, the Rubik's cube
// by a quarter turn; the mustard bottle's body does too — only its small spout does not, and
// leave-one-out picks the view half a turn away for 34 of its 36 views.
int symmetry_order(const std::string& name) {
  static const std::map<std::string, int> table = [] {
    std::map<std::string, int> t = {
        {"002_master_chef_can", 0}, {"005_tomato_soup_can", 0}, {"007_tuna_fish_can", 0},
        {"010_potted_meat_can", 2}, {"065-d_cups", 0},          {"024_bowl", 0},
        {"006_mustard_bottle", 2},  {"003_cracker_box", 2},     {"004_sugar_box", 2},
        {"008_pudding_box", 2},     {"009_gelatin_box", 2},     {"036_wood_block", 2},
        {"061_foam_brick", 2},      {"077_rubiks_cube", 4}};
    for (const auto& n : sim::builtin_names()) t[n] = int(sim::make_builtin(n).symmetry);
    return t;
  }();
  const auto it = table.find(name);
  return it == table.end() ? 1 : it->second;
}

double rotation_error_deg(const std::string& name, double estimate, double truth) {
  const double e = rotation_error(estimate, truth, uint32_t(symmetry_order(name)));
  return e < 0 ? -1 : e * 180 / M_PI;
}

size_t count_within_step(const std::vector<double>& errors_deg, double step_deg) {
  size_t k = 0;
  for (double e : errors_deg) k += within_one_step(e, step_deg);
  return k;
}

double grasp_angle(int k, int rotations) { return (k + 0.5) * 2 * M_PI / rotations; }

TrialRunner::TrialRunner(std::shared_ptr<const Model> model, sim::Scene& scene, RunnerOptions options)
    : model_(std::move(model)), scene_(scene), options_(std::move(options)), state_(options_.seed * 7919 + 17) {
  require(model_ != nullptr, "the trial runner needs a trained model");
  options_.hand.validate();
  const size_t n = size_t(scene_.camera.width) * scene_.camera.height;
  xyz_.resize(3 * n);
  rgb_.resize(3 * n);
  label_.resize(n);
}

// A tiny LCG of the runner's own: placements and noise seeds stay what they are whatever else
// in the library draws random numbers.
double TrialRunner::next() {
  state_ = state_ * 6364136223846793005ull + 1442695040888963407ull;
  return double(state_ >> 11) * 0x1.0p-53;
}

// Share of the object's pixels with a stereo measurement: low where the object stands outside
// the part of the table both cameras see (the right camera's view ends ~12 cm before the left
// one's on the +y side).
double TrialRunner::measured_share() const {
  size_t object = 0, measured = 0;
  for (size_t i = 0; i < label_.size(); ++i) {
    if (label_[i] != sim::kLabelObject) continue;
    ++object;
    const float* q = xyz_.data() + 3 * i;
    measured += std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]);
  }
  return object ? double(measured) / double(object) : 0.0;
}

bool grasp_point(const float* xyz, const uint8_t* label, uint32_t width, uint32_t height, double p[3],
                 uint32_t* pixel) {
  const uint8_t object = sim::kLabelObject;
  double su = 0, sv = 0, n = 0;
  for (uint32_t i = 0; i < width * height; ++i)
    if (label[i] == object) su += i % width, sv += i / width, n += 1;
  if (n == 0) return false;
  su /= n;
  sv /= n;
  auto measured = [&](uint32_t i) {
    const float* q = xyz + 3 * size_t(i);
    return label[i] == object && std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]);
  };
  double best = INFINITY;
  for (uint32_t i = 0; i < width * height; ++i) {
    if (!measured(i)) continue;
    const double du = double(i % width) - su, dv = double(i / width) - sv, d = du * du + dv * dv;
    if (d < best) best = d, *pixel = i;
  }
  if (!std::isfinite(best)) return false;
  std::vector<float> axis[3];
  const int u0 = int(*pixel % width), v0 = int(*pixel / width);
  for (int dv = -2; dv <= 2; ++dv)
    for (int du = -2; du <= 2; ++du) {
      const int u = u0 + du, v = v0 + dv;
      if (u < 0 || v < 0 || u >= int(width) || v >= int(height)) continue;
      const uint32_t i = uint32_t(v) * width + uint32_t(u);
      if (!measured(i)) continue;
      for (int k = 0; k < 3; ++k) axis[k].push_back(xyz[3 * size_t(i) + size_t(k)]);
    }
  for (int k = 0; k < 3; ++k) {
    std::nth_element(axis[k].begin(), axis[k].begin() + long(axis[k].size() / 2), axis[k].end());
    p[k] = axis[k][axis[k].size() / 2];
  }
  return true;
}

Trial TrialRunner::run(std::shared_ptr<const sim::ObjectModel> object, double x, double y, double theta, bool execute,
                       bool need_view) {
  Trial t;
  t.x = x, t.y = y, t.theta = theta;
  t.render_seed = state_;
  scene_.set_object(std::move(object), x, y, theta);
  const uint32_t width = scene_.camera.width, height = scene_.camera.height;
  sim::RenderTargets targets;
  targets.xyz = xyz_.data();
  targets.xyz_stride = size_t(width) * 12;
  targets.rgb = rgb_.data();
  targets.rgb_stride = size_t(width) * 3;
  targets.label = label_.data();
  targets.label_stride = width;
  sim::render_into(scene_, &options_.noise, t.render_seed, targets);
  if (need_view && measured_share() < kInView) {
    t.out_of_view = true;
    t.failure = "outside the stereo view";
    return t;
  }
  double p[3];
  uint32_t pixel = 0;
  if (!grasp_point(xyz_.data(), label_.data(), width, height, p, &pixel)) {
    t.failure = "object not visible";
    return t;
  }
  std::copy(p, p + 3, t.p_g);
  t.pixel = pixel;
  HandFit hand;  // off (max_aperture 0) unless the fit check is on: the hand the grasps are checked with
  if (options_.fit_check) {
    hand.max_aperture = options_.hand.max_aperture;
    hand.finger_length = options_.hand.finger_length;
    hand.finger_width = options_.hand.finger_width;
    hand.palm_width = options_.hand.palm_width;
    hand.friction = options_.hand.friction;
    hand.prefer_centred = options_.prefer_centred;
  }
  const Arm* arm = execute ? options_.arm : nullptr;
  const OrientOptions oo = orient_options(arm, nullptr, 0, false, hand);
  const FrameRef frame(width, height, Coords::kBase, xyz_.data(), size_t(width) * 12, rgb_.data(), size_t(width) * 3);
  try {
    orient(*model_, frame, Eigen::Vector3d(p[0], p[1], p[2]), oo, ws_, r_);
  } catch (const Error& e) {
    // The words grasp_orient gives a caller for the same failure.
    t.failure = std::string("grasp_orient: ") + e.what();
    return t;
  }
  timings_.pre.push_back(double(r_.ns_preprocess) / 1e6);
  timings_.cls.push_back(double(r_.ns_classify) / 1e6);
  timings_.rot.push_back(double(r_.ns_rotation) / 1e6);
  timings_.app.push_back(double(r_.ns_approach) / 1e6);
  if (r_.dof > 0) timings_.ik.push_back(double(r_.ns_ik) / 1e6);
  timings_.total.push_back(double(r_.ns_total) / 1e6);
  t.oriented = true;
  for (int i = 0; i < 16; ++i) t.pose[i] = r_.pose(i / 4, i % 4);
  t.cls = model_->class_names[r_.class_id];
  t.confidence = r_.confidence;
  t.class_probability = r_.class_probability;
  t.alpha_g = r_.alpha_g;
  t.ms_total = double(r_.ns_total) / 1e6;
  t.fit_tried = r_.fit_tried;
  t.fits = r_.fits ? 1 : 0;
  t.fit_width = r_.fit_width;
  t.fit_depth = r_.fit_depth;
  t.fit_yaw = r_.fit_yaw;
  if (!execute) return t;
  t.ik = r_.ik_status;
  const Eigen::Isometry3d planned(r_.pose);
  const std::optional<Eigen::Isometry3d> executed =
      sim::approach_until_contact(scene_, options_.hand, planned, options_.standoff);
  if (!executed) {
    t.failure = "approach misses the object";
  } else {
    const sim::GraspCheckResult g = sim::check_grasp(scene_, options_.hand, *executed);
    t.grasp = int(g.reason);
    if (g.reason != sim::GraspFailure::kNone) t.failure = g.message;
  }
  if (t.ik != Status::kOk && t.failure.empty()) t.failure = "unreachable for the arm";
  // The same planned pose in physics, executed as its trial does (its own guarded approach).
  if (options_.physics && t.ik == Status::kOk) {
    Plan plan;
    plan.pose = r_.pose;
    plan.fits = r_.fits;
    plan.width = r_.fit_width;
    plan.depth = r_.fit_depth;
    t.physics = options_.physics(scene_, plan);
  }
  return t;
}

Trial TrialRunner::placed(std::shared_ptr<const sim::ObjectModel> object) {
  Trial t;
  for (int draw = 0; draw < kMaxDraws; ++draw) {
    const double x = kPlaceX0 + kPlaceXSpan * next(), y = kPlaceY0 + kPlaceYSpan * next();
    const double theta = 2 * M_PI * next();
    t = run(object, x, y, theta, false, true);
    if (!t.out_of_view) break;
    ++redrawn_;
  }
  return t;
}

}  // namespace grasp::eval
