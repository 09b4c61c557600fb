// grasp demo: the main job. Builds the paper's training set in the simulator, trains, and runs
// every experiment of ARCHITECTURE §7, printing each result beside the paper's figure and
// writing report.md, results.json and figures into the output folder.
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "cli.h"
#include "core/paper.h"
#include "figures.h"
#include "report.h"
#include "sim_objects.h"

namespace cli {

namespace paper = grasp::paper;

namespace {

// Rotational symmetry about the vertical axis: 0 = a solid of revolution (rotation is
// meaningless), n ≥ 2 = a turn by 360°/n maps the shape onto itself, 1 = none. The built-ins
// report theirs (grasp_sim_builtin_info::symmetry, from their geometry); the YCB scans of
// data/meshes/ycb by inspection of the objects (cans, cups and the bowl are round;
// the boxes, the brick and the wood block map onto themselves by a half turn, the Rubik's cube
// by a quarter turn; the mustard bottle's body does too — only its small spout does not, and
// leave-one-out picks the view half a turn away for 34 of its 36 views).
// Other meshes count as asymmetric.
int symmetry_order(const std::string& name) {
  static const std::map<std::string, int> table = [] {
    std::map<std::string, int> t = {
        {"002_master_chef_can", 0}, {"005_tomato_soup_can", 0}, {"007_tuna_fish_can", 0},
        {"010_potted_meat_can", 2}, {"065-d_cups", 0},          {"024_bowl", 0},
        {"006_mustard_bottle", 2},  {"003_cracker_box", 2},     {"004_sugar_box", 2},
        {"008_pudding_box", 2},     {"009_gelatin_box", 2},     {"036_wood_block", 2},
        {"061_foam_brick", 2},      {"077_rubiks_cube", 4}};
    uint32_t n = 0;
    check(grasp_sim_builtin_count(&n), "built-ins");
    for (uint32_t i = 0; i < n; ++i) {
      grasp_sim_builtin_info bi = GRASP_SIM_BUILTIN_INFO_INIT;
      check(grasp_sim_builtin_info_get(i, &bi), "built-ins");
      t[bi.name] = int(bi.symmetry);
    }
    return t;
  }();
  const auto it = table.find(name);
  return it == table.end() ? 1 : it->second;
}

// The objects of a run: the training objects, and the novel ones with the training class each
// resembles ("" for a completely novel object).
struct ObjectSets {
  std::vector<std::string> train_names, novel_names;
  std::vector<SimObject> train, novel;
  std::map<std::string, std::string> similar_of;
};

ObjectSets builtin_sets() {
  ObjectSets s;
  s.train_names = builtin_names("training");
  for (const auto& n : s.train_names) s.train.push_back(builtin_object(n));
  s.novel_names = builtin_names("novel");
  for (const auto& n : s.novel_names) s.novel.push_back(builtin_object(n));
  uint32_t n = 0;
  check(grasp_sim_builtin_count(&n), "built-ins");
  for (uint32_t i = 0; i < n; ++i) {
    grasp_sim_builtin_info bi = GRASP_SIM_BUILTIN_INFO_INIT;
    check(grasp_sim_builtin_info_get(i, &bi), "built-ins");
    s.similar_of[bi.name] = bi.similar_to ? bi.similar_to : "";
  }
  return s;
}

// The YCB stand-ins for the paper's objects: training objects like its six (a coffee can, a
// drill, a mouthwash-like bottle, a mug, a detergent bottle with a handle, a plastic bottle),
// novel objects like a trained one (a soup can, a pitcher with a handle, a cup), and
// completely novel ones (two boxes).
constexpr const char* kYcbTrain =
    "002_master_chef_can,035_power_drill,006_mustard_bottle,025_mug,021_bleach_cleanser,022_windex_bottle";
constexpr const char* kYcbNovel =
    "005_tomato_soup_can=002_master_chef_can,019_pitcher_base=025_mug,065-d_cups=025_mug,003_cracker_box,004_sugar_box";

// Objects from the meshes of `dir` (sim_objects.h layout): `train` lists training object
// names, `novel` novel ones as NAME or NAME=SIMILAR_TRAINING_NAME.
ObjectSets mesh_sets(const std::string& dir, const std::string& train, const std::string& novel) {
  std::vector<SimObject> all = objects_from_mesh_dir(dir);
  std::map<std::string, size_t> index;
  std::string available;
  for (size_t i = 0; i < all.size(); ++i) {
    const char* n = nullptr;
    check(grasp_sim_object_name(all[i].get(), &n), "mesh name");
    index[n] = i;
    available += (available.empty() ? "" : ", ") + std::string(n);
  }
  auto take = [&](const std::string& name) {
    const auto it = index.find(name);
    if (it == index.end() || !all[it->second]) throw UsageError("no mesh \"" + name + "\" (or named twice) in " + dir + "; there are: " + available);
    return std::move(all[it->second]);
  };
  auto split = [](const std::string& list) {
    std::vector<std::string> out;
    std::stringstream ss(list);
    for (std::string item; std::getline(ss, item, ',');)
      if (!item.empty()) out.push_back(item);
    return out;
  };
  ObjectSets s;
  for (const auto& n : split(train)) {
    s.train.push_back(take(n));
    s.train_names.push_back(n);
  }
  if (s.train.size() < 2) throw UsageError("--train needs at least two objects");
  for (const auto& item : split(novel)) {
    const size_t eq = item.find('=');
    const std::string n = item.substr(0, eq), like = eq == std::string::npos ? "" : item.substr(eq + 1);
    if (!like.empty() && std::find(s.train_names.begin(), s.train_names.end(), like) == s.train_names.end())
      throw UsageError("--novel: " + n + " is said to resemble " + like + ", which is not a training object");
    s.novel.push_back(take(n));
    s.novel_names.push_back(n);
    s.similar_of[n] = like;
  }
  return s;
}

// Rotation error modulo the object's symmetry, degrees; -1 when rotation is meaningless.
double rotation_error_deg(const std::string& name, double estimate, double truth) {
  const double e = grasp_sim_rotation_error(estimate, truth, uint32_t(symmetry_order(name)));
  return e < 0 ? -1 : e * 180 / M_PI;
}

// paper::kTimingMs as results.json keys them ("outlier removal" → "outlier_removal").
nlohmann::json paper_timing_ms() {
  nlohmann::json t;
  for (const paper::StageMs& s : paper::kTimingMs) {
    std::string key = s.stage;
    for (char& c : key) c = c == ' ' ? '_' : char(std::tolower(static_cast<unsigned char>(c)));
    t[key] = s.ms;
  }
  return t;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct SceneDeleter {
  void operator()(grasp_sim_scene* s) const { grasp_sim_scene_destroy(s); }
};
// One simulated scene with its frame buffers.
class World {
 public:
  explicit World(const std::string& arm_preset) {
    grasp_sim_scene_options o = GRASP_SIM_SCENE_OPTIONS_INIT;
    o.arm = arm_preset.c_str();
    grasp_sim_scene* s = nullptr;
    check(grasp_sim_scene_create(&s, &o), "scene");
    scene_.reset(s);
    grasp_sim_camera cam = GRASP_SIM_CAMERA_INIT;
    check(grasp_sim_scene_get_camera(s, &cam), "camera");
    width_ = cam.width;
    height_ = cam.height;
    xyz_.resize(size_t(width_) * height_ * 3);
    rgb_.resize(size_t(width_) * height_ * 3);
    label_.resize(size_t(width_) * height_);
  }
  grasp_sim_scene* scene() const { return scene_.get(); }
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  const std::vector<uint8_t>& rgb() const { return rgb_; }
  const std::vector<uint8_t>& label() const { return label_; }

  // Places `object` and renders a noisy frame.
  grasp_frame render(const grasp_sim_object* object, double x, double y, double theta, uint64_t seed) {
    check(grasp_sim_scene_set_object(scene_.get(), object, x, y, theta), "placing the object");
    grasp_sim_image img = GRASP_SIM_IMAGE_INIT;
    img.width = width_;
    img.height = height_;
    img.xyz = xyz_.data();
    img.xyz_stride = size_t(width_) * 12;
    img.rgb = rgb_.data();
    img.rgb_stride = size_t(width_) * 3;
    img.label = label_.data();
    img.label_stride = width_;
    grasp_sim_noise noise = GRASP_SIM_NOISE_INIT;
    grasp_frame f = GRASP_FRAME_INIT;
    check(grasp_sim_render(scene_.get(), &noise, seed, &img, &f), "rendering");
    return f;
  }

  // Share of the object's pixels with a stereo measurement: low where the object stands
  // outside the part of the table both cameras see (the right camera's view ends ~12 cm
  // before the left one's on the +y side).
  double measured_share(const grasp_frame& f) const {
    size_t object = 0, measured = 0;
    for (uint32_t i = 0; i < width_ * height_; ++i) {
      if (label_[i] != GRASP_SIM_LABEL_OBJECT) continue;
      ++object;
      const float* q = f.xyz + 3 * size_t(i);
      measured += std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]);
    }
    return object ? double(measured) / double(object) : 0.0;
  }

  // p_g as a user would click it: the object pixel nearest the centre of the object's pixels,
  // its point read as a viewer reads the depth under a cursor — the per-axis median of the
  // measured object points in the 5 × 5 pixels around it, so that a click on a stray stereo
  // match (one point thrown far along its ray) still lands on the surface. False when the
  // object is not visible.
  bool grasp_point(const grasp_frame& f, double p[3], uint32_t* pixel) const {
    double su = 0, sv = 0, n = 0;
    for (uint32_t i = 0; i < width_ * height_; ++i)
      if (label_[i] == GRASP_SIM_LABEL_OBJECT) su += i % width_, sv += i / width_, n += 1;
    if (n == 0) return false;
    su /= n;
    sv /= n;
    auto measured = [&](uint32_t i) {
      const float* q = f.xyz + 3 * size_t(i);
      return label_[i] == GRASP_SIM_LABEL_OBJECT && std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]);
    };
    double best = INFINITY;
    for (uint32_t i = 0; i < width_ * height_; ++i) {
      if (!measured(i)) continue;
      const double du = double(i % width_) - su, dv = double(i / width_) - sv, d = du * du + dv * dv;
      if (d < best) best = d, *pixel = i;
    }
    if (!std::isfinite(best)) return false;
    std::vector<float> axis[3];
    const int u0 = int(*pixel % width_), v0 = int(*pixel / width_);
    for (int dv = -2; dv <= 2; ++dv)
      for (int du = -2; du <= 2; ++du) {
        const int u = u0 + du, v = v0 + dv;
        if (u < 0 || v < 0 || u >= int(width_) || v >= int(height_)) continue;
        const uint32_t i = uint32_t(v) * width_ + uint32_t(u);
        if (!measured(i)) continue;
        for (int k = 0; k < 3; ++k) axis[k].push_back(f.xyz[3 * size_t(i) + size_t(k)]);
      }
    for (int k = 0; k < 3; ++k) {
      std::nth_element(axis[k].begin(), axis[k].begin() + long(axis[k].size() / 2), axis[k].end());
      p[k] = axis[k][axis[k].size() / 2];
    }
    return true;
  }

 private:
  std::unique_ptr<grasp_sim_scene, SceneDeleter> scene_;
  uint32_t width_ = 0, height_ = 0;
  std::vector<float> xyz_;
  std::vector<uint8_t> rgb_, label_;
};

struct Timings {
  std::vector<double> pre, cls, rot, app, ik, total;
  void add(const grasp_orient_result& r) {
    pre.push_back(r.ns_preprocess / 1e6);
    cls.push_back(r.ns_classify / 1e6);
    rot.push_back(r.ns_rotation / 1e6);
    app.push_back(r.ns_approach / 1e6);
    if (r.dof > 0) ik.push_back(r.ns_ik / 1e6);
    total.push_back(r.ns_total / 1e6);
  }
};

// Deterministic placements: a tiny generator of our own (the library's is internal).
struct Lcg {
  uint64_t s;
  double next() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return double(s >> 11) * 0x1.0p-53;
  }
};

// A placement counts as seen by the stereo camera when this share of the object's pixels has a
// measurement (inside both cameras' views 0.8–0.95 of them do, with the default noise's
// dropouts; at the +y edge of the table 0.03–0.6).
constexpr double kInView = 0.75;

const char* kReasonNames[] = {"ok", "table_collision", "object_collision", "too_wide", "no_contact",
                              "too_thin", "friction_cone"};

}  // namespace

int cmd_demo(int argc, char** argv) {
  const Args a(argc, argv, 2, {"--json", "--quick", "--no-fit-check"}, {"--grasp-trials", "--out", "--arm", "--seed", "--mesh-dir", "--train", "--novel"});
  const bool quick = a.has("--quick");
  const bool fit_check = !a.has("--no-fit-check");
  const int grasp_trials = int(a.integer("--grasp-trials", quick ? 3 : 10));
  if (grasp_trials < 1 || grasp_trials > 360) throw UsageError("--grasp-trials is 1..360");
  const std::string out = a.get("--out", "grasp-demo");
  const std::string arm_name = a.get("--arm", "wam7");
  const uint64_t seed = uint64_t(a.integer("--seed", 1));
  const std::map<std::string, std::string> sim_arm = {{"wam7", "wam"}, {"panda", "panda"}, {"ur5", "ur5"}};
  if (!sim_arm.count(arm_name)) throw UsageError("--arm is wam7, panda or ur5");
  if (::mkdir(out.c_str(), 0755) != 0 && errno != EEXIST) throw Failure("cannot create " + out);
  const auto t_start = std::chrono::steady_clock::now();
  auto log = [&](const char* what) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    std::fprintf(stderr, "[%6.1f s] %s\n", s, what);
  };
  nlohmann::json results;
  results["quick"] = quick;
  results["arm"] = arm_name;
  results["seed"] = seed;
  results["fit_check"] = fit_check;

  // ---- training set and model -------------------------------------------------------------
  log("simulating the training set");
  ObjectSets sets = a.has("--mesh-dir") ? mesh_sets(a.get("--mesh-dir"), a.get("--train", kYcbTrain), a.get("--novel", kYcbNovel))
                                        : builtin_sets();
  if (!a.has("--mesh-dir") && (a.has("--train") || a.has("--novel"))) throw UsageError("--train and --novel need --mesh-dir");
  results["objects"] = a.has("--mesh-dir") ? a.get("--mesh-dir") : std::string("builtin");
  const std::vector<SimObject>& train_objects = sets.train;
  const std::vector<std::string>& train_names = sets.train_names;
  std::vector<const grasp_sim_object*> ptrs;
  for (const auto& o : train_objects) ptrs.push_back(o.get());
  grasp_sim_scene_options scene_options = GRASP_SIM_SCENE_OPTIONS_INIT;
  scene_options.arm = sim_arm.at(arm_name).c_str();
  grasp_sim_dataset_options so = GRASP_SIM_DATASET_OPTIONS_INIT;
  so.seed = seed;
  so.scene = &scene_options;
  if (quick) {
    so.view_count = 12;
    so.demo_stride = 1;
    so.demo_scale = 0.25;
  }
  grasp_dataset* raw = nullptr;
  check(grasp_dataset_create(&raw), "dataset");
  Dataset ds(raw);
  uint32_t n_views = 0, n_demos = 0;
  check(grasp_sim_generate_dataset(ds.get(), ptrs.data(), nullptr, uint32_t(ptrs.size()), &so, &n_views, &n_demos),
        "simulating the training set");
  results["training_set"] = {{"objects", train_names}, {"views", n_views}, {"demonstrations", n_demos},
                             {"paper", {{"views", paper::kViews}, {"demonstrations", paper::kDemonstrations}}}};

  log("training");
  Ctx ctx = make_context(seed);
  const auto t_train = std::chrono::steady_clock::now();
  check(grasp_train(ctx.get(), ds.get(), nullptr, nullptr, nullptr), "training");
  const double train_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_train).count();
  check(grasp_model_save(ctx.get(), (out + "/model.grasp").c_str()), "saving the model");
  grasp_model_info info = {};
  info.struct_size = sizeof info;
  check(grasp_ctx_model_info(ctx.get(), &info), "model info");
  results["training"] = {{"seconds", train_s}, {"svm_degree", info.svm_degree}, {"svm_c", info.svm_c},
                         {"svm_coef0", info.svm_coef0}, {"cv_accuracy", info.cv_accuracy},
                         {"support_vectors", info.support_vectors}};
  const uint32_t classes = info.classes;
  std::vector<std::string> class_names;
  for (uint32_t c = 0; c < classes; ++c) {
    const char* n = nullptr;
    check(grasp_ctx_class_name(ctx.get(), c, &n), "class");
    class_names.push_back(n);
  }

  // ---- 1 and 4: leave-one-out classification and rotation ---------------------------------
  log("leave-one-out");
  std::vector<uint32_t> predicted(n_views);
  std::vector<double> estimated(n_views);
  grasp_cv_result cv = {};
  cv.struct_size = sizeof cv;
  check(grasp_cross_validate(ctx.get(), ds.get(), nullptr, 0, predicted.data(), nullptr, estimated.data(), &cv,
                             nullptr, nullptr),
        "leave-one-out");
  std::vector<std::vector<uint32_t>> loo_confusion(classes, std::vector<uint32_t>(classes, 0));
  std::vector<double> rot_asym, rot_partial;
  nlohmann::json rot_per_class = nlohmann::json::object();
  {
    std::map<std::string, std::vector<double>> per;
    for (uint32_t i = 0; i < n_views; ++i) {
      uint32_t c = 0;
      double alpha = 0;
      check(grasp_dataset_get_view(ds.get(), i, &c, &alpha, nullptr), "view");
      ++loo_confusion[c][predicted[i]];
      const double e = rotation_error_deg(class_names[c], estimated[i], alpha);
      if (e < 0) continue;
      per[class_names[c]].push_back(e);
      (symmetry_order(class_names[c]) == 1 ? rot_asym : rot_partial).push_back(e);
    }
    for (auto& [name, v] : per) rot_per_class[name] = v;
  }
  const double step_deg = 360.0 / so.view_count;
  // Share of errors within one step; null when no object of the kind was in the run.
  auto within_step = [&](const std::vector<double>& v) {
    if (v.empty()) return nlohmann::json();
    size_t k = 0;
    for (double e : v) k += e < 1.5 * step_deg;  // the true view or a neighbour
    return nlohmann::json(double(k) / double(v.size()));
  };
  results["leave_one_out"] = {{"accuracy", cv.accuracy}, {"confusion", loo_confusion}, {"classes", class_names},
                              {"paper", paper::kLeaveOneOutAccuracy}, {"target", paper::target::kLeaveOneOutAccuracy}};
  results["rotation"] = {{"step_deg", step_deg},
                         {"asymmetric_within_one_step", within_step(rot_asym)},
                         {"partially_symmetric_within_one_step", within_step(rot_partial)},
                         {"errors_deg", rot_per_class},
                         {"paper", {{"asymmetric", paper::kRotationAsymmetric},
                                    {"partially_symmetric", paper::kRotationPartiallySymmetric}}},
                         {"target", {{"asymmetric", paper::target::kRotationAsymmetric},
                                     {"partially_symmetric", paper::target::kRotationPartiallySymmetric}}}};

  // ---- the arm -------------------------------------------------------------------------------
  World world(sim_arm.at(arm_name));
  const char* preset = nullptr;
  double base[16];
  check(grasp_sim_scene_arm(world.scene(), &preset, base), "arm placement");
  nlohmann::json arm_config = {{"preset", arm_name}, {"base", std::vector<double>(base, base + 16)}};
  grasp_arm* arm_raw = nullptr;
  check(grasp_arm_open("arm_dh", arm_config.dump().c_str(), &arm_raw), "cannot open the arm_dh driver");
  Arm arm(arm_raw);

  Timings timings;
  Lcg rng{seed * 7919 + 17};
  std::vector<Snapshot> snapshots;
  grasp_sim_camera camera = GRASP_SIM_CAMERA_INIT;
  check(grasp_sim_scene_get_camera(world.scene(), &camera), "camera");

  // The hand grasps are executed and checked with (NULL in the grasp_sim_* calls below).
  const grasp_sim_hand hand = GRASP_SIM_HAND_INIT;
  // One trial: render, orient (with IK), execute the pose in the simulator, check the grasp.
  struct Trial {
    bool oriented = false;
    std::string cls;
    double alpha_g = 0;
    uint32_t fit_tried = 0, fits = 0;  // layer 3's fit check (0 when off)
    double fit_width = 0, fit_yaw = 0;
    int ik = GRASP_E_INTERNAL;
    int grasp = -1;
    std::string failure;
    bool out_of_view = false;  // fewer than kInView of the object's pixels measured
    double p_g[3] = {0, 0, 0};
    uint32_t pixel = 0;
  };
  auto run_trial = [&](const grasp_sim_object* object, double x, double y, double theta, bool execute,
                       const std::string& snapshot_name = "", bool need_view = false) {
    Trial t;
    grasp_frame f = world.render(object, x, y, theta, rng.s);
    if (need_view && world.measured_share(f) < kInView) {
      t.out_of_view = true;
      t.failure = "outside the stereo view";
      return t;
    }
    double p[3];
    uint32_t pixel = 0;
    if (!world.grasp_point(f, p, &pixel)) {
      t.failure = "object not visible";
      return t;
    }
    std::copy(p, p + 3, t.p_g);
    t.pixel = pixel;
    grasp_orient_options oo = GRASP_ORIENT_OPTIONS_INIT;
    oo.arm = execute ? arm.get() : nullptr;
    if (fit_check) {  // the hand the grasps are checked with (grasp_sim_check_grasp's default)
      oo.hand_aperture = hand.max_aperture;
      oo.hand_finger_length = hand.finger_length;
      oo.hand_finger_width = hand.finger_width;
      oo.hand_palm_width = hand.palm_width;
      oo.hand_friction = hand.friction;
    }
    grasp_orient_result r = {};
    r.struct_size = sizeof r;
    if (grasp_orient(ctx.get(), &f, p, &oo, &r) != GRASP_OK) {
      t.failure = grasp_error_message();
      return t;
    }
    timings.add(r);
    t.oriented = true;
    t.cls = r.class_name;
    t.alpha_g = r.alpha_g;
    t.fit_tried = r.fit_tried;
    t.fits = r.fits;
    t.fit_width = r.fit_width;
    t.fit_yaw = r.fit_yaw;
    if (!execute) return t;
    t.ik = r.ik_status;
    double exec_pose[16];
    grasp_sim_grasp_result g = GRASP_SIM_GRASP_RESULT_INIT;
    if (grasp_sim_approach(world.scene(), nullptr, r.pose, 0.005, exec_pose) != GRASP_OK) {
      t.failure = "approach misses the object";
    } else if (grasp_sim_check_grasp(world.scene(), nullptr, exec_pose, &g) != GRASP_OK) {
      t.failure = grasp_error_message();
    } else {
      t.grasp = g.reason;
      if (g.reason != GRASP_SIM_GRASP_OK) t.failure = g.message;
    }
    if (t.ik != GRASP_OK && t.failure.empty()) t.failure = "unreachable for the arm";
    if (!snapshot_name.empty()) {
      Snapshot snap;
      snap.width = world.width();
      snap.height = world.height();
      snap.rgb = world.rgb();
      snap.fx = camera.fx;
      snap.fy = camera.fy;
      snap.cx = camera.cx;
      snap.cy = camera.cy;
      std::copy(camera.pose, camera.pose + 16, snap.camera_pose);
      std::copy(r.pose, r.pose + 16, snap.tool_pose);
      std::string why = t.failure.empty() ? "grasp holds" : t.failure;
      if (why.size() > 34) why = why.substr(0, 31) + "...";
      snap.caption = snapshot_name + " -> " + t.cls + ": " + why;
      snapshots.push_back(std::move(snap));
    }
    return t;
  };

  // A random placement on the table in front of the robot (x ∈ [0.45, 0.75] m, y ∈ [−0.2, 0.2] m,
  // any θ) that the stereo camera sees: a draw with fewer than kInView of the object's pixels
  // measured is drawn again (counted in `outside_view`), as an operator would put the object
  // where the robot can see it. At most 50 draws.
  size_t outside_view = 0;
  auto placed_trial = [&](const grasp_sim_object* object, double* theta) {
    Trial t;
    for (int draw = 0; draw < 50; ++draw) {
      const double x = 0.45 + 0.3 * rng.next(), y = -0.2 + 0.4 * rng.next();
      *theta = 2 * M_PI * rng.next();
      t = run_trial(object, x, y, *theta, false, "", true);
      if (!t.out_of_view) break;
      ++outside_view;
    }
    return t;
  };

  // ---- 2: random placements of the trained objects ----------------------------------------
  log("random placements");
  const int placements = quick ? 5 : 30;
  std::vector<std::vector<uint32_t>> placement_confusion(classes, std::vector<uint32_t>(classes + 1, 0));
  size_t placed_right = 0, placed_total = 0;
  std::vector<double> placement_rot_asym, placement_rot_partial;
  for (size_t o = 0; o < train_objects.size(); ++o) {
    for (int k = 0; k < placements; ++k) {
      double theta = 0;
      const Trial t = placed_trial(train_objects[o].get(), &theta);
      uint32_t got = classes;  // "none"
      for (uint32_t c = 0; c < classes; ++c)
        if (t.oriented && class_names[c] == t.cls) got = c;
      ++placement_confusion[o][got];
      ++placed_total;
      placed_right += got == o;
      if (got == o) {
        const double e = rotation_error_deg(train_names[o], t.alpha_g, theta);
        if (e >= 0) (symmetry_order(train_names[o]) == 1 ? placement_rot_asym : placement_rot_partial).push_back(e);
      }
    }
  }
  results["random_placements"] = {{"trials", placed_total},
                                  {"redrawn_outside_stereo_view", outside_view},
                                  {"in_view_share", kInView},
                                  {"accuracy", double(placed_right) / double(placed_total)},
                                  {"confusion", placement_confusion},
                                  {"rotation_asymmetric_within_one_step", within_step(placement_rot_asym)},
                                  {"rotation_partially_symmetric_within_one_step", within_step(placement_rot_partial)},
                                  {"paper", paper::kPlacementAccuracy},
                                  {"target", paper::target::kPlacementAccuracy}};

  // ---- 3: novel objects: which class each is taken for -------------------------------------
  log("novel objects");
  const std::vector<std::string>& novel_names = sets.novel_names;
  const std::vector<SimObject>& novel_objects = sets.novel;
  nlohmann::json association = nlohmann::json::object();
  const int novel_trials = quick ? 3 : 30;
  size_t novel_matched = 0, novel_with_similar = 0;
  std::map<std::string, std::string>& similar_of = sets.similar_of;
  for (size_t o = 0; o < novel_objects.size(); ++o) {
    std::map<std::string, int> counts;
    for (int k = 0; k < novel_trials; ++k) {
      double theta = 0;
      const Trial t = placed_trial(novel_objects[o].get(), &theta);
      ++counts[t.oriented ? t.cls : "none"];
      if (!similar_of[novel_names[o]].empty()) {
        ++novel_with_similar;
        novel_matched += t.cls == similar_of[novel_names[o]];
      }
    }
    association[novel_names[o]] = {{"similar_to", similar_of[novel_names[o]]}, {"taken_for", counts}};
  }
  results["novel_objects"] = {{"trials_per_object", novel_trials},
                              {"association", association},
                              {"similar_taken_for_their_class", novel_with_similar ? double(novel_matched) / novel_with_similar : 0.0},
                              {"paper_association_accuracy", paper::kNovelAssociation}};

  // ---- 5: end-to-end grasp success with IK ------------------------------------------------
  log("end-to-end grasps");
  const int rotations = grasp_trials;
  auto grasp_experiment = [&](const std::vector<const grasp_sim_object*>& objs, const std::vector<std::string>& names) {
    size_t ok = 0, total = 0;
    std::map<std::string, int> failures;
    nlohmann::json examples = nlohmann::json::array();  // every failed trial, with its message
    nlohmann::json per = nlohmann::json::object();
    for (size_t o = 0; o < objs.size(); ++o) {
      int obj_ok = 0;
      for (int k = 0; k < rotations; ++k) {
        const double theta = (k + 0.5) * 2 * M_PI / rotations;
        const Trial t = run_trial(objs[o], 0.6, 0.0, theta, true, k == 0 && snapshots.size() < 8 ? names[o] : "");
        const bool success = t.oriented && t.ik == GRASP_OK && t.grasp == GRASP_SIM_GRASP_OK;
        ++total;
        ok += success;
        obj_ok += success;
        if (!success) {
          std::string why = !t.oriented ? "no orientation"
                            : t.grasp > 0 && t.grasp < 7 ? kReasonNames[t.grasp]
                            : t.ik != GRASP_OK ? "unreachable"
                                               : "approach missed";
          ++failures[why];
          // Layer 2's error, where the object was taken for its own class (a trained object).
          const double e = t.oriented && t.cls == names[o] ? rotation_error_deg(names[o], t.alpha_g, theta) : -1;
          const nlohmann::json rot_error = e >= 0 ? nlohmann::json(e) : nlohmann::json(nullptr);
          examples.push_back({{"object", names[o]}, {"theta_deg", theta * 180 / M_PI}, {"class", t.cls},
                              {"alpha_g_deg", t.alpha_g * 180 / M_PI}, {"rotation_error_deg", rot_error},
                              {"reason", why}, {"message", t.failure}, {"grasp_point", t.p_g},
                              {"fit", {{"tried", t.fit_tried}, {"fits", t.fits != 0}, {"width", t.fit_width},
                                      {"yaw_deg", t.fit_yaw * 180 / M_PI}}},
                              {"pixel", {t.pixel % world.width(), t.pixel / world.width()}}});
        }
      }
      per[names[o]] = double(obj_ok) / rotations;
    }
    return nlohmann::json{{"trials", total}, {"success", total ? double(ok) / double(total) : 0.0},
                          {"failures", failures}, {"failed_trials", examples}, {"per_object", per}};
  };
  std::vector<const grasp_sim_object*> similar, completely;
  std::vector<std::string> similar_names, completely_names;
  for (size_t o = 0; o < novel_objects.size(); ++o) {
    if (!similar_of[novel_names[o]].empty()) {
      similar.push_back(novel_objects[o].get());
      similar_names.push_back(novel_names[o]);
    } else {
      completely.push_back(novel_objects[o].get());
      completely_names.push_back(novel_names[o]);
    }
  }
  nlohmann::json e2e;
  e2e["trained"] = grasp_experiment(ptrs, train_names);
  e2e["trained"]["paper"] = paper::kGraspTrained;
  e2e["trained"]["target"] = paper::target::kGraspTrained;
  e2e["similar_novel"] = grasp_experiment(similar, similar_names);
  e2e["similar_novel"]["paper"] = paper::kGraspSimilarNovel;
  e2e["similar_novel"]["target"] = paper::target::kGraspSimilarNovel;
  e2e["completely_novel"] = grasp_experiment(completely, completely_names);
  e2e["completely_novel"]["paper"] = paper::kGraspCompletelyNovel;
  e2e["completely_novel"]["target"] = paper::target::kGraspCompletelyNovel;
  results["grasp_success"] = e2e;

  // ---- 6: timing ------------------------------------------------------------------------------
  results["timing_ms"] = {{"orients", timings.total.size()},
                          {"preprocess", median(timings.pre)},
                          {"classify", median(timings.cls)},
                          {"rotation", median(timings.rot)},
                          {"approach", median(timings.app)},
                          {"ik", median(timings.ik)},
                          {"total", median(timings.total)},
                          {"paper", paper_timing_ms()}};
  results["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  log("writing the report");
  results["figures"] = write_figures(results, snapshots, out);
  write_report(results, out);
  {
    std::ofstream j(out + "/results.json");
    j << results.dump(2) << "\n";
    if (!j) throw Failure("cannot write " + out + "/results.json");
  }
  if (a.has("--json")) print_json(results);
  else print_summary(results, out);
  return kExitOk;
}

}  // namespace cli
