// grasp demo: the main job. Builds the paper's training set in the simulator, trains, and runs
// every experiment of ARCHITECTURE §7, printing each result beside the paper's figure and
// writing report.md, results.json and figures into the output folder.
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <vector>

#include "cli.h"
#include "core/paper.h"
#ifdef GRASP_TOOL_HAVE_PHYSICS
#include "grasp/physics.h"
#endif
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
  ObjectSets s;
  s.train = objects_from_mesh_dir(dir, train);
  s.train_names = object_names(s.train);
  if (s.train.size() < 2) throw UsageError("--train needs at least two objects");
  std::string novel_names;
  for (const auto& item : split_list(novel)) {
    const size_t eq = item.find('=');
    const std::string n = item.substr(0, eq), like = eq == std::string::npos ? "" : item.substr(eq + 1);
    if (!like.empty() && std::find(s.train_names.begin(), s.train_names.end(), like) == s.train_names.end())
      throw UsageError("--novel: " + n + " is said to resemble " + like + ", which is not a training object");
    if (std::find(s.train_names.begin(), s.train_names.end(), n) != s.train_names.end())
      throw UsageError("--novel: " + n + " is a training object");
    s.novel_names.push_back(n);
    s.similar_of[n] = like;
    novel_names += n + ",";
  }
  if (!s.novel_names.empty()) s.novel = objects_from_mesh_dir(dir, novel_names);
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

// What `grasp demo` was asked to do.
// The judges of end-to-end grasps: the geometric grasp check always; MuJoCo beside it with
// --judge physics (the default when the tool is built with libgrasp_physics).
#ifdef GRASP_TOOL_HAVE_PHYSICS
constexpr bool kHavePhysics = true;
// The physics judge's options: its defaults, recorded in results.json (physics_trial).
constexpr grasp_physics_options kPhysicsOptions = GRASP_PHYSICS_OPTIONS_INIT;
#else
constexpr bool kHavePhysics = false;
#endif

struct DemoOptions {
  bool quick = false, fit_check = true, json = false;
  bool physics = kHavePhysics;  // --judge physics: every executed grasp also tried in MuJoCo
  bool teacher_physics = false;  // --teacher-judge physics: demonstrations kept only when they hold in MuJoCo
  bool physics_barrett = false;  // --physics-hand barrett: MuJoCo's hand the BH8-280 (else the parallel jaw)
  bool physics_decomposed = false;  // --physics-collision decomposed: objects collide as convex pieces
  int grasp_trials = 10;
  std::string out, arm_name, sim_arm;
  std::string mesh_dir, train, novel;  // mesh_dir "": the built-in objects
  uint64_t seed = 1;
  // --seeds: every seed the demo runs (one: seed alone, the single-seed report).
  std::vector<uint64_t> seeds = {1};
  bool save_model = true;  // OUT/model.grasp (the first seed's)
  uint32_t threads = 0;    // --threads: the training set's (0: one per core)
};

#ifdef GRASP_TOOL_HAVE_PHYSICS
// The physics judge's options for `opt`: the defaults with its hand.
grasp_physics_options physics_options(const DemoOptions& opt) {
  grasp_physics_options o = kPhysicsOptions;
  o.hand_model = opt.physics_barrett ? GRASP_PHYSICS_HAND_BARRETT : GRASP_PHYSICS_HAND_PARALLEL_JAW;
  o.collision = opt.physics_decomposed ? GRASP_PHYSICS_COLLISION_DECOMPOSED : GRASP_PHYSICS_COLLISION_HULL;
  return o;
}
#endif

// The objects `opt` names.
ObjectSets object_sets(const DemoOptions& opt) {
  return opt.mesh_dir.empty() ? builtin_sets() : mesh_sets(opt.mesh_dir, opt.train, opt.novel);
}

// The training set (one dataset of simulated views and demonstrations) and the model trained on
// it, with what the experiments need to know of both.
struct Trained {
  Dataset ds;
  Ctx ctx;
  uint32_t views = 0;          // in the dataset
  uint32_t view_count = 0;     // views per object (one every 360°/view_count)
  std::vector<std::string> class_names;
};

// Seconds since `start`.
double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Share of rotation errors within one view step (the true view or a neighbour); null when no
// object of the kind was in the run.
size_t count_within_step(const std::vector<double>& errors_deg, double step_deg) {
  size_t k = 0;
  for (double e : errors_deg) k += e < 1.5 * step_deg;
  return k;
}
nlohmann::json within_step(const std::vector<double>& errors_deg, double step_deg) {
  if (errors_deg.empty()) return nlohmann::json();
  return nlohmann::json(double(count_within_step(errors_deg, step_deg)) / double(errors_deg.size()));
}

// Simulates the training set of `sets.train`. Writes results["training_set"].
Trained simulate_training_set(const DemoOptions& opt, const ObjectSets& sets, nlohmann::json& results) {
  std::vector<const grasp_sim_object*> ptrs;
  for (const auto& o : sets.train) ptrs.push_back(o.get());
  grasp_sim_scene_options scene_options = GRASP_SIM_SCENE_OPTIONS_INIT;
  scene_options.arm = opt.sim_arm.c_str();
  grasp_sim_dataset_options so = GRASP_SIM_DATASET_OPTIONS_INIT;
  so.seed = opt.seed;
  so.scene = &scene_options;
  so.threads = opt.threads;
  if (opt.quick) {
    so.view_count = 12;
    so.demo_stride = 1;
    so.demo_scale = 0.25;
  }
#ifdef GRASP_TOOL_HAVE_PHYSICS
  // --teacher-judge physics: the teacher's last judge is a MuJoCo trial of each demonstration.
  std::unique_ptr<grasp_physics_filter, void (*)(grasp_physics_filter*)> filter(nullptr, grasp_physics_filter_destroy);
  if (opt.teacher_physics) {
    grasp_physics_filter* f = nullptr;
    const grasp_physics_options po = physics_options(opt);
    if (grasp_physics_filter_create(&f, &po) != GRASP_OK)
      throw Failure(std::string("cannot create the teacher's physics filter: ") + grasp_physics_error_message());
    filter.reset(f);
    so.demo_filter = grasp_physics_filter_keep;
    so.demo_filter_user_data = f;
  }
#endif
  grasp_dataset* raw = nullptr;
  check(grasp_dataset_create(&raw), "dataset");
  Trained t{Dataset(raw), Ctx(), 0, so.view_count, {}};
  uint32_t n_demos = 0;
  check(grasp_sim_generate_dataset(t.ds.get(), ptrs.data(), nullptr, uint32_t(ptrs.size()), &so, &t.views, &n_demos),
        "simulating the training set");
  results["training_set"] = {{"objects", sets.train_names}, {"views", t.views}, {"demonstrations", n_demos},
                             {"paper", {{"views", paper::kViews}, {"demonstrations", paper::kDemonstrations}}},
                             {"teacher_judge", opt.teacher_physics ? "physics" : "geometric"}};
#ifdef GRASP_TOOL_HAVE_PHYSICS
  if (filter) {
    uint64_t trials = 0, held = 0;
    check(grasp_physics_filter_counts(filter.get(), &trials, &held), "the physics filter's counts");
    results["training_set"]["physics_filter"] = {{"trials", trials}, {"held", held}};
    // A class none of whose demonstrations held cannot be taught under this judge: say so
    // before training refuses it.
    std::map<std::string, uint32_t> per_class;
    for (uint32_t i = 0; i < n_demos; ++i) {
      grasp_demonstration d = GRASP_DEMONSTRATION_INIT;
      check(grasp_dataset_get_demonstration(t.ds.get(), i, &d), "demonstration");
      ++per_class[d.class_name];
    }
    std::string none;
    for (const auto& n : sets.train_names)
      if (!per_class.count(n)) none += (none.empty() ? "" : ", ") + n;
    if (!none.empty())
      throw Failure("--teacher-judge physics: no demonstration of " + none + " held in MuJoCo (" + std::to_string(held) +
                    " of " + std::to_string(trials) +
                    " trials held in all): those objects cannot be taught under this judge; leave them out (--mesh-dir "
                    "with --train) or teach them with --teacher-judge geometric");
  }
#endif
  return t;
}

// Trains t.ctx on t.ds and saves the model as OUT/model.grasp. Writes results["training"].
void train(const DemoOptions& opt, Trained& t, nlohmann::json& results) {
  t.ctx = make_context(opt.seed);
  const auto t_train = std::chrono::steady_clock::now();
  check(grasp_train(t.ctx.get(), t.ds.get(), nullptr, nullptr, nullptr), "training");
  const double train_s = seconds_since(t_train);
  if (opt.save_model) check(grasp_model_save(t.ctx.get(), (opt.out + "/model.grasp").c_str()), "saving the model");
  grasp_model_info info = {};
  info.struct_size = sizeof info;
  check(grasp_ctx_model_info(t.ctx.get(), &info), "model info");
  results["training"] = {{"seconds", train_s}, {"svm_degree", info.svm_degree}, {"svm_c", info.svm_c},
                         {"svm_coef0", info.svm_coef0}, {"cv_accuracy", info.cv_accuracy},
                         {"support_vectors", info.support_vectors}};
  t.class_names = class_names(t.ctx.get());
}

// Experiments 1 and 4: leave-one-out classification of the training views, and the rotation
// each view is given by the others. Writes results["leave_one_out"] and results["rotation"].
void leave_one_out(const Trained& t, nlohmann::json& results) {
  const uint32_t classes = uint32_t(t.class_names.size());
  std::vector<uint32_t> predicted(t.views);
  std::vector<double> estimated(t.views);
  grasp_cv_result cv = {};
  cv.struct_size = sizeof cv;
  check(grasp_cross_validate(t.ctx.get(), t.ds.get(), nullptr, 0, predicted.data(), nullptr, estimated.data(), &cv,
                             nullptr, nullptr),
        "leave-one-out");
  std::vector<std::vector<uint32_t>> confusion(classes, std::vector<uint32_t>(classes, 0));
  std::vector<double> rot_asym, rot_partial;
  std::map<std::string, std::vector<double>> per_class;
  for (uint32_t i = 0; i < t.views; ++i) {
    uint32_t c = 0;
    double alpha = 0;
    check(grasp_dataset_get_view(t.ds.get(), i, &c, &alpha, nullptr), "view");
    ++confusion[c][predicted[i]];
    const double e = rotation_error_deg(t.class_names[c], estimated[i], alpha);
    if (e < 0) continue;
    per_class[t.class_names[c]].push_back(e);
    (symmetry_order(t.class_names[c]) == 1 ? rot_asym : rot_partial).push_back(e);
  }
  nlohmann::json rot_per_class = nlohmann::json::object();
  for (auto& [name, v] : per_class) rot_per_class[name] = v;
  const double step_deg = 360.0 / t.view_count;
  results["leave_one_out"] = {{"accuracy", cv.accuracy}, {"confusion", confusion}, {"classes", t.class_names},
                              {"paper", paper::kLeaveOneOutAccuracy}, {"target", paper::target::kLeaveOneOutAccuracy}};
  results["rotation"] = {{"step_deg", step_deg},
                         {"asymmetric_within_one_step", within_step(rot_asym, step_deg)},
                         {"partially_symmetric_within_one_step", within_step(rot_partial, step_deg)},
                         {"counts", {{"asymmetric", {count_within_step(rot_asym, step_deg), rot_asym.size()}},
                                     {"partially_symmetric",
                                      {count_within_step(rot_partial, step_deg), rot_partial.size()}}}},
                         {"errors_deg", rot_per_class},
                         {"paper", {{"asymmetric", paper::kRotationAsymmetric},
                                    {"partially_symmetric", paper::kRotationPartiallySymmetric}}},
                         {"target", {{"asymmetric", paper::target::kRotationAsymmetric},
                                     {"partially_symmetric", paper::target::kRotationPartiallySymmetric}}}};
}

// What one trial came to.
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
  int physics = -1;  // GRASP_PHYSICS_* of the MuJoCo trial; -1: not tried (no physics, not oriented, unreachable)
  int physics_closed = -1;  // its GRASP_PHYSICS_CLOSED* (0: closed); -1: not tried
  std::string physics_message;
  double physics_mass = 0;  // kg the object had in MuJoCo (its own, or density × volume)
  double pose[16] = {0};    // the planned tool pose (when oriented)
};

// Runs trials in one simulated scene with the trained model and the simulated arm: render,
// orient (with IK), and where asked execute the pose in the simulator and check the grasp. One
// generator draws every placement and noise seed, so a run is a function of --seed.
class TrialRunner {
 public:
  TrialRunner(const DemoOptions& opt, grasp_ctx* ctx) : ctx_(ctx), fit_check_(opt.fit_check), world_(opt.sim_arm), rng_{opt.seed * 7919 + 17} {
    const char* preset = nullptr;
    double base[16];
    check(grasp_sim_scene_arm(world_.scene(), &preset, base), "arm placement");
    const nlohmann::json arm_config = {{"preset", opt.arm_name}, {"base", std::vector<double>(base, base + 16)}};
    grasp_arm* arm_raw = nullptr;
    check(grasp_arm_open("arm_dh", arm_config.dump().c_str(), &arm_raw), "cannot open the arm_dh driver");
    arm_.reset(arm_raw);
    check(grasp_sim_scene_get_camera(world_.scene(), &camera_), "camera");
#ifdef GRASP_TOOL_HAVE_PHYSICS
    if (opt.physics) {
      grasp_physics* p = nullptr;
      const grasp_physics_options po = physics_options(opt);
      if (grasp_physics_create(&p, &po) != GRASP_OK)
        throw Failure(std::string("cannot create the physics judge: ") + grasp_physics_error_message());
      physics_.reset(p);
    }
#endif
  }

  // The object at (x, y) m turned by theta rad. `execute`: with IK, executed and checked.
  // `snapshot_name`: keep a picture of the executed trial under that caption. `need_view`: give
  // up (out_of_view) when fewer than kInView of the object's pixels are measured.
  Trial run(const grasp_sim_object* object, double x, double y, double theta, bool execute,
            const std::string& snapshot_name = "", bool need_view = false) {
    Trial t;
    grasp_frame f = world_.render(object, x, y, theta, rng_.s);
    if (need_view && world_.measured_share(f) < kInView) {
      t.out_of_view = true;
      t.failure = "outside the stereo view";
      return t;
    }
    double p[3];
    uint32_t pixel = 0;
    if (!world_.grasp_point(f, p, &pixel)) {
      t.failure = "object not visible";
      return t;
    }
    std::copy(p, p + 3, t.p_g);
    t.pixel = pixel;
    grasp_orient_options oo = GRASP_ORIENT_OPTIONS_INIT;
    oo.arm = execute ? arm_.get() : nullptr;
    if (fit_check_) {  // the hand the grasps are checked with (grasp_sim_check_grasp's default)
      oo.hand_aperture = hand_.max_aperture;
      oo.hand_finger_length = hand_.finger_length;
      oo.hand_finger_width = hand_.finger_width;
      oo.hand_palm_width = hand_.palm_width;
      oo.hand_friction = hand_.friction;
    }
    grasp_orient_result r = {};
    r.struct_size = sizeof r;
    if (grasp_orient(ctx_, &f, p, &oo, &r) != GRASP_OK) {
      t.failure = grasp_error_message();
      return t;
    }
    timings_.add(r);
    t.oriented = true;
    std::copy(r.pose, r.pose + 16, t.pose);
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
    if (grasp_sim_approach(world_.scene(), nullptr, r.pose, GRASP_SIM_EXECUTE_STANDOFF, exec_pose) != GRASP_OK) {
      t.failure = "approach misses the object";
    } else if (grasp_sim_check_grasp(world_.scene(), nullptr, exec_pose, &g) != GRASP_OK) {
      t.failure = grasp_error_message();
    } else {
      t.grasp = g.reason;
      if (g.reason != GRASP_SIM_GRASP_OK) t.failure = g.message;
    }
    if (t.ik != GRASP_OK && t.failure.empty()) t.failure = "unreachable for the arm";
#ifdef GRASP_TOOL_HAVE_PHYSICS
    // The same planned pose in MuJoCo, executed as the trial does (its own guarded approach).
    if (physics_ && t.ik == GRASP_OK) {
      grasp_physics_result pr = GRASP_PHYSICS_RESULT_INIT;
      if (grasp_physics_trial(physics_.get(), world_.scene(), r.pose, &pr) != GRASP_OK)
        throw Failure(std::string("physics trial: ") + grasp_physics_error_message());
      t.physics = pr.reason;
      t.physics_closed = pr.closed_reason;
      t.physics_message = pr.message;
      t.physics_mass = pr.mass;
    }
#endif
    if (!snapshot_name.empty()) keep_snapshot(snapshot_name, t, r.pose);
    return t;
  }

  // A random placement on the table in front of the robot (x ∈ [0.45, 0.75] m, y ∈ [−0.2, 0.2] m,
  // any θ, returned in *theta) that the stereo camera sees: a draw with fewer than kInView of the
  // object's pixels measured is drawn again (counted in redrawn()), as an operator would put the
  // object where the robot can see it. At most 50 draws.
  Trial placed(const grasp_sim_object* object, double* theta) {
    Trial t;
    for (int draw = 0; draw < 50; ++draw) {
      const double x = 0.45 + 0.3 * rng_.next(), y = -0.2 + 0.4 * rng_.next();
      *theta = 2 * M_PI * rng_.next();
      t = run(object, x, y, *theta, false, "", true);
      if (!t.out_of_view) break;
      ++redrawn_;
    }
    return t;
  }

  size_t redrawn() const { return redrawn_; }
#ifdef GRASP_TOOL_HAVE_PHYSICS
  // Tries trial `t` (just run on `object` at (0.6, 0) turned by theta) in MuJoCo again,
  // recording it, and writes DIR/STEM.json (the planned pose, the result and every state at
  // 20 ms) and DIR/STEM.png (the project's renderer at the physics state: the end of the
  // approach, closed, lifted, the hand drawn over it). Returns the files' names and the result.
  nlohmann::json record(const grasp_sim_object* object, double theta, const Trial& t, const std::string& dir,
                        const std::string& stem) {
    check(grasp_sim_scene_set_object(world_.scene(), object, 0.6, 0.0, theta), "placing the object");
    const double interval = 0.02;
    // Room for a default trial's states (about 125 at 20 ms); a longer one is run again.
    std::vector<grasp_physics_state> states(256);
    uint32_t count = 0;
    grasp_physics_result pr = GRASP_PHYSICS_RESULT_INIT;
    for (;;) {
      if (grasp_physics_trial_recorded(physics_.get(), world_.scene(), t.pose, interval, states.data(),
                                       uint32_t(states.size()), &count, &pr) != GRASP_OK)
        throw Failure(std::string("physics trial: ") + grasp_physics_error_message());
      if (count <= states.size()) break;
      states.resize(count);
    }
    states.resize(count);
    static const char* kPhases[] = {"approach", "close", "lift", "hold"};
    nlohmann::json js = nlohmann::json::array();
    auto fingers_of = [](const grasp_physics_state& st) {
      std::vector<std::array<std::array<double, 3>, 3>> f(st.finger_count);
      for (uint32_t k = 0; k < st.finger_count; ++k)
        for (int p = 0; p < 3; ++p)
          for (int c = 0; c < 3; ++c) f[k][p][c] = st.finger_points[k][p][c];
      return f;
    };
    for (const auto& st : states)
      js.push_back({{"t", st.time},
                    {"phase", kPhases[st.phase & 3]},
                    {"object_pose", std::vector<double>(st.object_pose, st.object_pose + 16)},
                    {"hand_pose", std::vector<double>(st.hand_pose, st.hand_pose + 16)},
                    {"joints", std::vector<double>(st.joints, st.joints + 4)},
                    {"fingers", fingers_of(st)}});
    const nlohmann::json doc = {{"format", "grasp physics trial 1"}, {"frame", "base: z up, metres, 4x4 row-major poses"},
                                {"tool_pose", std::vector<double>(t.pose, t.pose + 16)}, {"theta_deg", theta * 180 / M_PI},
                                {"closed", pr.closed_reason == GRASP_PHYSICS_CLOSED},
                                {"closed_reason", grasp_physics_closed_reason_name(pr.closed_reason)},
                                {"held", pr.reason == GRASP_PHYSICS_OK}, {"reason", grasp_physics_reason_name(pr.reason)},
                                {"message", pr.message}, {"mass_kg", pr.mass}, {"rise_m", pr.rise}, {"slip_m", pr.slip},
                                {"turn_deg", pr.turn * 180 / M_PI}, {"tilt_deg", pr.tilt * 180 / M_PI},
                                {"approach_push_m", pr.approach_push}, {"approach_load_n", pr.approach_load},
                                {"interval_s", interval}, {"states", js}};
    {
      std::ofstream f(dir + "/" + stem + ".json");
      f << doc.dump() << "\n";
      if (!f) throw Failure("cannot write " + dir + "/" + stem + ".json");
    }
    // The last state of the approach, of the closing, and the end.
    std::vector<Snapshot> panels;
    std::vector<float> xyz;
    const char* captions[] = {"approach", "closed", "lifted"};
    for (int k = 0; k < 3; ++k) {
      const uint32_t phase = k == 0 ? GRASP_PHYSICS_PHASE_APPROACH : k == 1 ? GRASP_PHYSICS_PHASE_CLOSE : GRASP_PHYSICS_PHASE_HOLD;
      size_t i = states.size() - 1;
      for (size_t j = 0; j < states.size(); ++j)
        if (states[j].phase == phase) i = j;
      const grasp_physics_state& st = states[i];
      check(grasp_sim_scene_set_object_pose(world_.scene(), object, st.object_pose), "posing the object");
      grasp_sim_image img = GRASP_SIM_IMAGE_INIT;
      Snapshot snap;
      snap.width = world_.width();
      snap.height = world_.height();
      snap.rgb.resize(size_t(snap.width) * snap.height * 3);
      xyz.resize(size_t(snap.width) * snap.height * 3);  // the renderer's, not drawn
      img.xyz = xyz.data();
      img.xyz_stride = size_t(snap.width) * 3 * sizeof(float);
      img.width = snap.width;
      img.height = snap.height;
      img.rgb = snap.rgb.data();
      img.rgb_stride = size_t(snap.width) * 3;
      check(grasp_sim_render(world_.scene(), nullptr, 0, &img, nullptr), "rendering the physics state");
      snap.fx = camera_.fx, snap.fy = camera_.fy, snap.cx = camera_.cx, snap.cy = camera_.cy;
      std::copy(camera_.pose, camera_.pose + 16, snap.camera_pose);
      std::copy(st.hand_pose, st.hand_pose + 16, snap.tool_pose);
      snap.aperture = hand_.max_aperture;
      snap.finger_length = hand_.finger_length;
      snap.fingers = fingers_of(st);
      char cap[96];
      std::snprintf(cap, sizeof cap, "%s t=%.2f s%s%s", captions[k], st.time, k == 2 ? ": " : "",
                    k == 2 ? grasp_physics_reason_name(pr.reason) : "");
      snap.caption = cap;
      panels.push_back(std::move(snap));
    }
    // Centred between the planned grasp and where it was lifted to.
    const double centre[3] = {t.pose[3], t.pose[7], t.pose[11] + 0.05};
    write_strip(panels, centre, dir + "/" + stem + ".png");
    check(grasp_sim_scene_set_object(world_.scene(), object, 0.6, 0.0, theta), "placing the object");
    return {{"png", stem + ".png"}, {"json", stem + ".json"}, {"held", pr.reason == GRASP_PHYSICS_OK},
            {"reason", grasp_physics_reason_name(pr.reason)}, {"theta_deg", theta * 180 / M_PI}};
  }

  bool judges_physics() const { return physics_ != nullptr; }
#else
  bool judges_physics() const { return false; }
#endif
  const Timings& timings() const { return timings_; }
  const std::vector<Snapshot>& snapshots() const { return snapshots_; }
  uint32_t image_width() const { return world_.width(); }

 private:
  void keep_snapshot(const std::string& name, const Trial& t, const double tool_pose[16]) {
    Snapshot snap;
    snap.width = world_.width();
    snap.height = world_.height();
    snap.rgb = world_.rgb();
    snap.fx = camera_.fx;
    snap.fy = camera_.fy;
    snap.cx = camera_.cx;
    snap.cy = camera_.cy;
    std::copy(camera_.pose, camera_.pose + 16, snap.camera_pose);
    std::copy(tool_pose, tool_pose + 16, snap.tool_pose);
    std::string why = t.failure.empty() ? "grasp holds" : t.failure;
    if (why.size() > 34) why = why.substr(0, 31) + "...";
    snap.caption = name + " -> " + t.cls + ": " + why;
    snapshots_.push_back(std::move(snap));
  }

  grasp_ctx* ctx_;
  bool fit_check_;
  World world_;
  Arm arm_;
  Lcg rng_;
  grasp_sim_camera camera_ = GRASP_SIM_CAMERA_INIT;
#ifdef GRASP_TOOL_HAVE_PHYSICS
  struct PhysicsDeleter {
    void operator()(grasp_physics* p) const { grasp_physics_destroy(p); }
  };
  std::unique_ptr<grasp_physics, PhysicsDeleter> physics_;
#endif
  // The hand the grasps are executed and checked with (NULL in the grasp_sim_* calls).
  const grasp_sim_hand hand_ = GRASP_SIM_HAND_INIT;
  Timings timings_;
  std::vector<Snapshot> snapshots_;
  size_t redrawn_ = 0;
};

// Experiment 2: random placements of the trained objects, classified and turned. Writes
// results["random_placements"].
void random_placements(const DemoOptions& opt, const ObjectSets& sets, const Trained& trained, TrialRunner& runner,
                       nlohmann::json& results) {
  const int placements = opt.quick ? 5 : 30;
  const uint32_t classes = uint32_t(trained.class_names.size());
  std::vector<std::vector<uint32_t>> confusion(classes, std::vector<uint32_t>(classes + 1, 0));
  size_t right = 0, total = 0;
  std::vector<double> rot_asym, rot_partial;
  for (size_t o = 0; o < sets.train.size(); ++o) {
    for (int k = 0; k < placements; ++k) {
      double theta = 0;
      const Trial t = runner.placed(sets.train[o].get(), &theta);
      uint32_t got = classes;  // "none"
      for (uint32_t c = 0; c < classes; ++c)
        if (t.oriented && trained.class_names[c] == t.cls) got = c;
      ++confusion[o][got];
      ++total;
      right += got == o;
      if (got == o) {
        const double e = rotation_error_deg(sets.train_names[o], t.alpha_g, theta);
        if (e >= 0) (symmetry_order(sets.train_names[o]) == 1 ? rot_asym : rot_partial).push_back(e);
      }
    }
  }
  const double step_deg = 360.0 / trained.view_count;
  results["random_placements"] = {{"trials", total},
                                  {"redrawn_outside_stereo_view", runner.redrawn()},
                                  {"in_view_share", kInView},
                                  {"accuracy", double(right) / double(total)},
                                  {"confusion", confusion},
                                  {"rotation_asymmetric_within_one_step", within_step(rot_asym, step_deg)},
                                  {"rotation_partially_symmetric_within_one_step", within_step(rot_partial, step_deg)},
                                  {"paper", paper::kPlacementAccuracy},
                                  {"target", paper::target::kPlacementAccuracy}};
}

// Experiment 3: which class each novel object is taken for. Writes results["novel_objects"].
void novel_objects(const DemoOptions& opt, const ObjectSets& sets, TrialRunner& runner, nlohmann::json& results) {
  const int trials = opt.quick ? 3 : 30;
  nlohmann::json association = nlohmann::json::object();
  size_t matched = 0, with_similar = 0;
  for (size_t o = 0; o < sets.novel.size(); ++o) {
    const std::string& similar = sets.similar_of.at(sets.novel_names[o]);
    std::map<std::string, int> counts;
    for (int k = 0; k < trials; ++k) {
      double theta = 0;
      const Trial t = runner.placed(sets.novel[o].get(), &theta);
      ++counts[t.oriented ? t.cls : "none"];
      if (!similar.empty()) {
        ++with_similar;
        matched += t.cls == similar;
      }
    }
    association[sets.novel_names[o]] = {{"similar_to", similar}, {"taken_for", counts}};
  }
  results["novel_objects"] = {{"trials_per_object", trials},
                              {"association", association},
                              {"similar_taken_for_their_class", with_similar ? double(matched) / with_similar : 0.0},
                              {"paper_association_accuracy", paper::kNovelAssociation}};
}

// Why trial `t` was not held (closed: not closed) in MuJoCo: the trial's reason
// (GRASP_PHYSICS_*, or its closed_reason), or why it was not tried.
std::string physics_failure(const Trial& t, bool closed) {
  const int reason = closed ? t.physics_closed : t.physics;
  if (reason <= 0) return !t.oriented ? "no orientation" : "unreachable";
#ifdef GRASP_TOOL_HAVE_PHYSICS
  return closed ? grasp_physics_closed_reason_name(reason) : grasp_physics_reason_name(reason);
#else
  return "reason " + std::to_string(reason);
#endif
}

// End-to-end grasps of `objects` (named `names`), each turned to `rotations` evenly spaced
// angles at (0.6, 0) m: success rate, failures by reason and every failed trial.
// `record_dir` (not ""): the first held and the first failed physics trial of each object
// recorded there (TrialRunner::record) and listed in physics.recorded.
nlohmann::json grasp_trials(TrialRunner& runner, const std::vector<const grasp_sim_object*>& objects,
                            const std::vector<std::string>& names, int rotations, const std::string& record_dir) {
  size_t ok = 0, total = 0;
  std::map<std::string, int> failures;
  nlohmann::json examples = nlohmann::json::array();  // every failed trial, with its message
  nlohmann::json per = nlohmann::json::object(), per_held = nlohmann::json::object();
  // MuJoCo's verdicts (when it judges): successes, failures by reason, per object, and the
  // agreement with the geometric check over every trial (a trial not executed fails both).
  const bool physics = runner.judges_physics();
  size_t phys_ok = 0, phys_closed = 0;
  std::map<std::string, int> phys_failures, closed_failures;
  nlohmann::json phys_per = nlohmann::json::object(), phys_held = nlohmann::json::object(),
                 closed_per = nlohmann::json::object(), disagree = nlohmann::json::object(),
                 phys_examples = nlohmann::json::array(), phys_mass = nlohmann::json::object(),
                 recorded = nlohmann::json::object();
  uint64_t agree[2][2] = {{0, 0}, {0, 0}};         // [geometric holds][physics held]
  uint64_t agree_closed[2][2] = {{0, 0}, {0, 0}};  // [geometric holds][physics closed]
  auto agreement = [](const uint64_t a[2][2]) {
    return nlohmann::json{{"both_hold", a[1][1]}, {"geometric_only", a[1][0]}, {"physics_only", a[0][1]}, {"neither", a[0][0]}};
  };
  for (size_t o = 0; o < objects.size(); ++o) {
    int obj_ok = 0, obj_phys = 0, obj_closed = 0, obj_disagree = 0;
    for (int k = 0; k < rotations; ++k) {
      const double theta = (k + 0.5) * 2 * M_PI / rotations;
      const Trial t = runner.run(objects[o], 0.6, 0.0, theta, true, k == 0 && runner.snapshots().size() < 8 ? names[o] : "");
      const bool success = t.oriented && t.ik == GRASP_OK && t.grasp == GRASP_SIM_GRASP_OK;
      ++total;
      ok += success;
      obj_ok += success;
      if (physics) {
        const bool held = t.physics == 0, closed = t.physics_closed == 0;
        phys_ok += held;
        obj_phys += held;
        phys_closed += closed;
        obj_closed += closed;
        ++agree[success][held];
        ++agree_closed[success][closed];
        obj_disagree += success != held;
        if (!closed) ++closed_failures[physics_failure(t, true)];
        if (t.physics >= 0) phys_mass[names[o]] = t.physics_mass;
#ifdef GRASP_TOOL_HAVE_PHYSICS
        auto& mine = recorded[names[o]];
        bool have = false;
        for (const auto& e : mine) have = have || e["held"].get<bool>() == held;
        if (!record_dir.empty() && t.physics >= 0 && !have)
          mine.push_back(runner.record(objects[o], theta, t, record_dir, names[o] + (held ? "_held" : "_failed")));
#endif
        if (!held) {
          const std::string why = physics_failure(t, false);
          ++phys_failures[why];
          phys_examples.push_back({{"object", names[o]}, {"theta_deg", theta * 180 / M_PI}, {"class", t.cls},
                                   {"reason", why}, {"message", t.physics_message}, {"geometric_holds", success}});
        }
      }
      if (success) continue;
      const std::string why = !t.oriented                  ? "no orientation"
                              : t.grasp > 0 && t.grasp < 7 ? kReasonNames[t.grasp]
                              : t.ik != GRASP_OK           ? "unreachable"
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
                          {"pixel", {t.pixel % runner.image_width(), t.pixel / runner.image_width()}}});
    }
    per[names[o]] = double(obj_ok) / rotations;
    per_held[names[o]] = obj_ok;
    phys_per[names[o]] = double(obj_phys) / rotations;
    phys_held[names[o]] = obj_phys;
    closed_per[names[o]] = obj_closed;
    disagree[names[o]] = obj_disagree;
  }
  nlohmann::json out{{"trials", total},           {"successes", ok},           {"success", total ? double(ok) / double(total) : 0.0},
                     {"failures", failures},      {"failed_trials", examples}, {"per_object", per},
                     {"trials_per_object", rotations}, {"per_object_successes", per_held}};
  if (physics)
    out["physics"] = {{"trials", total},
                      {"successes", phys_ok},
                      {"success", total ? double(phys_ok) / double(total) : 0.0},
                      {"failures", phys_failures},
                      {"failed_trials", phys_examples},
                      {"per_object", phys_per},
                      {"per_object_successes", phys_held},
                      {"agreement", agreement(agree)},
                      // The paper's verdict: the fingers closed on the object from both sides,
                      // the object standing (grasp_physics_result.closed_reason).
                      {"closed", {{"successes", phys_closed},
                                  {"success", total ? double(phys_closed) / double(total) : 0.0},
                                  {"failures", closed_failures},
                                  {"per_object_successes", closed_per},
                                  {"agreement", agreement(agree_closed)}}},
                      {"disagreements_per_object", disagree},
                      {"mass_kg_per_object", phys_mass}};
  if (physics && !record_dir.empty()) out["physics"]["recorded"] = recorded;
  return out;
}

// Experiment 5: end-to-end grasp success with IK, for the trained objects, the novel ones like
// a trained one and the completely novel ones. Writes results["grasp_success"].
void grasp_success(const DemoOptions& opt, const ObjectSets& sets, TrialRunner& runner, bool record,
                   nlohmann::json& results) {
  std::vector<const grasp_sim_object*> trained, similar, completely;
  std::vector<std::string> similar_names, completely_names;
  for (const auto& o : sets.train) trained.push_back(o.get());
  for (size_t o = 0; o < sets.novel.size(); ++o) {
    const bool like = !sets.similar_of.at(sets.novel_names[o]).empty();
    (like ? similar : completely).push_back(sets.novel[o].get());
    (like ? similar_names : completely_names).push_back(sets.novel_names[o]);
  }
  nlohmann::json e2e;
  // The first seed's run (the one with figures) records trials for the report to show.
  std::string rec;
  if (record && runner.judges_physics()) {
    rec = opt.out + "/trials";
    if (::mkdir(rec.c_str(), 0755) != 0 && errno != EEXIST) throw Failure("cannot create " + rec);
  }
  e2e["trained"] = grasp_trials(runner, trained, sets.train_names, opt.grasp_trials, rec);
  e2e["trained"]["paper"] = paper::kGraspTrained;
  e2e["trained"]["target"] = paper::target::kGraspTrained;
  e2e["similar_novel"] = grasp_trials(runner, similar, similar_names, opt.grasp_trials, rec);
  e2e["similar_novel"]["paper"] = paper::kGraspSimilarNovel;
  e2e["similar_novel"]["target"] = paper::target::kGraspSimilarNovel;
  e2e["completely_novel"] = grasp_trials(runner, completely, completely_names, opt.grasp_trials, rec);
  e2e["completely_novel"]["paper"] = paper::kGraspCompletelyNovel;
  e2e["completely_novel"]["target"] = paper::target::kGraspCompletelyNovel;
  results["grasp_success"] = e2e;
}

// Experiment 6: median stage times of every orient of the run, beside the paper's.
nlohmann::json timing_ms(const Timings& t) {
  return {{"orients", t.total.size()},  {"preprocess", median(t.pre)}, {"classify", median(t.cls)},
          {"rotation", median(t.rot)},  {"approach", median(t.app)},   {"ik", median(t.ik)},
          {"total", median(t.total)},   {"paper", paper_timing_ms()}};
}

// --seeds: "N" the N seeds 2..N+1 (seed 1, the one the demo's constants were chosen on, held
// out), "A..B" a range, "A,B,C" a list; at most 100 seeds, none twice.
std::vector<uint64_t> parse_seeds(const std::string& text) {
  auto number = [&](const std::string& t) {
    if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos || t.size() > 12)
      throw UsageError("--seeds: \"" + text + "\" is not N, A..B or A,B,... (whole numbers)");
    return uint64_t(std::stoull(t));
  };
  std::vector<uint64_t> seeds;
  const size_t dots = text.find("..");
  if (dots != std::string::npos) {
    const uint64_t a = number(text.substr(0, dots)), b = number(text.substr(dots + 2));
    if (b < a || b - a >= 100) throw UsageError("--seeds A..B needs A <= B and at most 100 seeds");
    for (uint64_t k = a; k <= b; ++k) seeds.push_back(k);
  } else if (text.find(',') != std::string::npos) {
    size_t start = 0;
    while (start <= text.size()) {
      const size_t end = std::min(text.find(',', start), text.size());
      seeds.push_back(number(text.substr(start, end - start)));
      start = end + 1;
    }
  } else {
    const uint64_t n = number(text);
    if (n < 1 || n > 100) throw UsageError("--seeds N is 1..100");
    for (uint64_t k = 0; k < n; ++k) seeds.push_back(2 + k);
  }
  std::vector<uint64_t> sorted = seeds;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) throw UsageError("--seeds names a seed twice");
  if (seeds.size() > 100) throw UsageError("--seeds: at most 100 seeds");
  return seeds;
}

DemoOptions demo_options(int argc, char** argv) {
  const Args a(argc, argv, 2, {"--json", "--quick", "--no-fit-check"},
               {"--grasp-trials", "--out", "--arm", "--seed", "--seeds", "--mesh-dir", "--train", "--novel", "--judge",
                "--teacher-judge", "--physics-hand", "--physics-collision", "--threads"});
  DemoOptions o;
  o.quick = a.has("--quick");
  o.fit_check = !a.has("--no-fit-check");
  // physics and both are one mode: the check always runs, MuJoCo's verdicts go beside it.
  const std::string judge = a.get("--judge", kHavePhysics ? "physics" : "geometric");
  if (judge != "physics" && judge != "both" && judge != "geometric") throw UsageError("--judge is physics, both or geometric");
  if (judge != "geometric" && !kHavePhysics)
    throw UsageError("--judge " + judge + ": this grasp was built without the physics judge (MuJoCo, libmujoco-dev, not found)");
  o.physics = judge != "geometric";
  const std::string teacher = a.get("--teacher-judge", "geometric");
  if (teacher != "physics" && teacher != "geometric") throw UsageError("--teacher-judge is physics or geometric");
  if (teacher == "physics" && !kHavePhysics)
    throw UsageError("--teacher-judge physics: this grasp was built without the physics judge (MuJoCo, libmujoco-dev, not found)");
  o.teacher_physics = teacher == "physics";
  const std::string hand = a.get("--physics-hand", "jaw");
  if (hand != "jaw" && hand != "barrett") throw UsageError("--physics-hand is jaw or barrett");
  o.physics_barrett = hand == "barrett";
  const std::string collision = a.get("--physics-collision", "hull");
  if (collision != "hull" && collision != "decomposed") throw UsageError("--physics-collision is hull or decomposed");
  o.physics_decomposed = collision == "decomposed";
  o.json = a.has("--json");
  o.threads = threads_option(a);
  o.grasp_trials = int(a.integer("--grasp-trials", o.quick ? 3 : 10));
  if (o.grasp_trials < 1 || o.grasp_trials > 360) throw UsageError("--grasp-trials is 1..360");
  o.out = a.get("--out", "grasp-demo");
  o.arm_name = a.get("--arm", "wam7");
  o.seed = uint64_t(a.integer("--seed", 1));
  if (a.has("--seed") && a.has("--seeds")) throw UsageError("give --seed N or --seeds N|A..B|A,B,..., not both");
  o.seeds = a.has("--seeds") ? parse_seeds(a.get("--seeds")) : std::vector<uint64_t>{o.seed};
  o.seed = o.seeds.front();
  const std::map<std::string, std::string> sim_arm = {{"wam7", "wam"}, {"panda", "panda"}, {"ur5", "ur5"}};
  if (!sim_arm.count(o.arm_name)) throw UsageError("--arm is wam7, panda or ur5");
  o.sim_arm = sim_arm.at(o.arm_name);
  if (!a.has("--mesh-dir") && (a.has("--train") || a.has("--novel"))) throw UsageError("--train and --novel need --mesh-dir");
  o.mesh_dir = a.get("--mesh-dir", "");
  if (a.has("--mesh-dir") && o.mesh_dir.empty()) throw UsageError("--mesh-dir needs a folder");
  o.train = a.get("--train", kYcbTrain);
  o.novel = a.get("--novel", kYcbNovel);
  return o;
}

}  // namespace

// Every experiment with opt.seed: the results document of one seed. With `figures`, the
// figures of the run are drawn into opt.out and listed in results["figures"].
nlohmann::json run_seed(const DemoOptions& opt, const ObjectSets& sets, bool figures,
                        const std::function<void(const std::string&)>& log) {
  const auto t_start = std::chrono::steady_clock::now();
  nlohmann::json results;
  results["quick"] = opt.quick;
  results["arm"] = opt.arm_name;
  results["seed"] = opt.seed;
  results["fit_check"] = opt.fit_check;
  results["judge"] = opt.physics ? "physics" : kHavePhysics ? "geometric" : "geometric (built without MuJoCo)";
#ifdef GRASP_TOOL_HAVE_PHYSICS
  if (opt.physics) {
    const grasp_physics_options p = physics_options(opt);
    results["physics_trial"] = {{"approach_back_m", p.approach_back}, {"approach_speed_m_s", p.approach_speed},
                                {"contact_force_n", p.contact_force}, {"grip_force_n", p.grip_force},
                                {"pad_friction", p.pad_friction},     {"lift_m", p.lift},
                                {"lift_accel_m_s2", p.lift_accel},    {"hold_s", p.hold},
                                {"max_slip_m", p.max_slip},           {"density_kg_m3", p.density},
                                {"hand", opt.physics_barrett ? "barrett" : "parallel_jaw"},
                                {"collision", opt.physics_decomposed ? "decomposed" : "hull"}};
  }
#endif
  log("simulating the training set");
  results["objects"] = opt.mesh_dir.empty() ? std::string("builtin") : opt.mesh_dir;
  Trained trained = simulate_training_set(opt, sets, results);
  log("training");
  train(opt, trained, results);
  log("leave-one-out");
  leave_one_out(trained, results);
  TrialRunner runner(opt, trained.ctx.get());
  log("random placements");
  random_placements(opt, sets, trained, runner, results);
  log("novel objects");
  novel_objects(opt, sets, runner, results);
  log("end-to-end grasps");
  grasp_success(opt, sets, runner, figures, results);
  results["timing_ms"] = timing_ms(runner.timings());
  results["seconds"] = seconds_since(t_start);
  if (figures) results["figures"] = write_figures(results, runner.snapshots(), opt.out);
  return results;
}

int cmd_demo(int argc, char** argv) {
  const DemoOptions opt = demo_options(argc, argv);
  if (::mkdir(opt.out.c_str(), 0755) != 0 && errno != EEXIST) throw Failure("cannot create " + opt.out);
  const auto t_start = std::chrono::steady_clock::now();
  const ObjectSets sets = object_sets(opt);
  // The first seed's run is the report's detailed one (its figures, its model file); with
  // more seeds, every seed's figures are kept and the table gives them over all seeds.
  std::vector<nlohmann::json> runs;
  for (size_t k = 0; k < opt.seeds.size(); ++k) {
    DemoOptions o = opt;
    o.seed = opt.seeds[k];
    o.save_model = k == 0;
    const std::string prefix = opt.seeds.size() > 1 ? "seed " + std::to_string(o.seed) + ": " : "";
    auto log = [&](const std::string& what) {
      std::fprintf(stderr, "[%6.1f s] %s%s\n", seconds_since(t_start), prefix.c_str(), what.c_str());
    };
    runs.push_back(run_seed(o, sets, k == 0, log));
  }
  nlohmann::json results = runs.front();
  if (runs.size() > 1) {
    results["seeds"] = opt.seeds;
    results["over_seeds"] = over_seeds(runs);
    results["per_seed"] = runs;
    results["seconds"] = seconds_since(t_start);
  }
  std::fprintf(stderr, "[%6.1f s] writing the report\n", seconds_since(t_start));
  write_report(results, opt.out);
  {
    std::ofstream j(opt.out + "/results.json");
    j << results.dump(2) << "\n";
    if (!j) throw Failure("cannot write " + opt.out + "/results.json");
  }
  if (opt.json) print_json(results);
  else print_summary(results, opt.out);
  return kExitOk;
}

}  // namespace cli
