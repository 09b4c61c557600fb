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
#include "grasp/eval.h"
#include "figures.h"
#include "report.h"
#include "sim_objects.h"

namespace cli {

namespace paper = grasp::paper;

namespace {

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

struct SceneDeleter {
  void operator()(grasp_sim_scene* s) const { grasp_sim_scene_destroy(s); }
};
// The demo's own simulated scene, beside the trial runner's: the figures' frames and the
// recorded physics trials are rendered here.
class World {
 public:
  explicit World(const std::string& arm_preset) {
    grasp_sim_scene_options o = GRASP_SIM_SCENE_OPTIONS_INIT;
    o.arm = arm_preset.c_str();
    grasp_sim_scene* s = nullptr;
    check(grasp_sim_scene_create(&s, &o), "scene");
    scene_.reset(s);
    check(grasp_sim_scene_get_camera(s, &camera_), "camera");
    xyz_.resize(size_t(camera_.width) * camera_.height * 3);
  }
  grasp_sim_scene* scene() const { return scene_.get(); }
  const grasp_sim_camera& camera() const { return camera_; }

  // The colour image at the scene's current state (noise with `seed`, or none).
  Snapshot render(bool noisy, uint64_t seed) {
    Snapshot snap;
    snap.width = camera_.width;
    snap.height = camera_.height;
    snap.rgb.resize(size_t(snap.width) * snap.height * 3);
    grasp_sim_image img = GRASP_SIM_IMAGE_INIT;
    img.width = snap.width;
    img.height = snap.height;
    img.xyz = xyz_.data();  // the renderer's, not drawn
    img.xyz_stride = size_t(snap.width) * 12;
    img.rgb = snap.rgb.data();
    img.rgb_stride = size_t(snap.width) * 3;
    const grasp_sim_noise noise = GRASP_SIM_NOISE_INIT;
    check(grasp_sim_render(scene_.get(), noisy ? &noise : nullptr, seed, &img, nullptr), "rendering");
    snap.fx = camera_.fx, snap.fy = camera_.fy, snap.cx = camera_.cx, snap.cy = camera_.cy;
    std::copy(camera_.pose, camera_.pose + 16, snap.camera_pose);
    return snap;
  }

 private:
  std::unique_ptr<grasp_sim_scene, SceneDeleter> scene_;
  grasp_sim_camera camera_ = GRASP_SIM_CAMERA_INIT;
  std::vector<float> xyz_;
};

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

// The hand the teacher demonstrates with and the trials are checked with.
grasp_sim_hand checked_hand(bool check_weight) {
  grasp_sim_hand h = GRASP_SIM_HAND_INIT;
  if (check_weight) h.grip_force = GRASP_SIM_GRIP_FORCE;
  return h;
}

// MuJoCo trials the teacher's physics filter may run per demonstrated view
// (grasp_sim_dataset_options.demo_filter_calls): chosen for the cost, the training set with the
// filter within twice its time without. Seed 1, built-in: 3.9 s alone, 8.2 s with 8 trials,
// 10.0 s with 12 (Python's generate_training_set); in this demo (two runs at a time) 7.9 s
// alone and 14.4 s with 8 trials built-in, 76.9 s and 61.1 s with the YCB scans (objects the
// weight rule cannot decide stop early).
constexpr uint32_t kTeacherTrials = 8;

struct DemoOptions {
  bool quick = false, fit_check = true, json = false;
  bool physics = kHavePhysics;  // --judge physics: every executed grasp also tried in MuJoCo
  // --teacher-judge physics (the default when built with MuJoCo): demonstrations kept only
  // when they hold in MuJoCo, cheap checks first (grasp_sim_dataset_options)
  bool teacher_physics = kHavePhysics;
  uint32_t teacher_trials = kTeacherTrials;  // --teacher-trials: MuJoCo trials per demonstrated view
  bool physics_barrett = false;  // --physics-hand barrett: MuJoCo's hand the BH8-280 (else the parallel jaw)
  bool physics_decomposed = false;  // --physics-collision decomposed: objects collide as convex pieces
  // --check-weight: the grasp check (the teacher's and the trials') also weighs the object
  // (grasp_sim_hand.grip_force = GRASP_SIM_GRIP_FORCE: rule 7, its torque about the closing axis)
  bool check_weight = false;
  // --prefer-centred N: layer 3 takes, of the first N demonstrations that fit, the one whose
  // closing axis passes nearest the estimated centre of mass (grasp_eval_runner_options)
  uint32_t prefer_centred = 0;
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
};

// Seconds since `start`.
double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Simulates the training set of `sets.train`. Writes results.training_set.
Trained simulate_training_set(const DemoOptions& opt, const ObjectSets& sets, DemoResults& results) {
  std::vector<const grasp_sim_object*> ptrs;
  for (const auto& o : sets.train) ptrs.push_back(o.get());
  grasp_sim_scene_options scene_options = GRASP_SIM_SCENE_OPTIONS_INIT;
  scene_options.arm = opt.sim_arm.c_str();
  grasp_sim_dataset_options so = GRASP_SIM_DATASET_OPTIONS_INIT;
  so.seed = opt.seed;
  so.scene = &scene_options;
  so.threads = opt.threads;
  const grasp_sim_hand hand = checked_hand(opt.check_weight);
  so.hand = &hand;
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
    so.demo_filter_calls = opt.teacher_trials;
  }
#endif
  grasp_dataset* raw = nullptr;
  check(grasp_dataset_create(&raw), "dataset");
  Trained t{Dataset(raw), Ctx(), 0, so.view_count};
  uint32_t n_demos = 0;
  check(grasp_sim_generate_dataset(t.ds.get(), ptrs.data(), nullptr, uint32_t(ptrs.size()), &so, &t.views, &n_demos),
        "simulating the training set");
  TrainingSet& ts = results.training_set;
  ts.objects = sets.train_names;
  ts.views = t.views;
  ts.demonstrations = n_demos;
  ts.teacher_judge = opt.teacher_physics ? "physics" : "geometric";
  std::map<std::string, uint32_t>& per_class = ts.demonstrations_per_class;
  for (uint32_t i = 0; i < n_demos; ++i) {
    grasp_demonstration d = GRASP_DEMONSTRATION_INIT;
    check(grasp_dataset_get_demonstration(t.ds.get(), i, &d), "demonstration");
    ++per_class[d.class_name];
  }
#ifdef GRASP_TOOL_HAVE_PHYSICS
  if (filter) {
    uint64_t trials = 0, held = 0;
    check(grasp_physics_filter_counts(filter.get(), &trials, &held), "the physics filter's counts");
    ts.physics_filter = std::array<uint64_t, 2>{trials, held};
    // A class none of whose demonstrations held cannot be taught under this judge: say so
    // before training refuses it.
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

// Trains t.ctx on t.ds and saves the model as OUT/model.grasp. Writes results.training.
void train(const DemoOptions& opt, Trained& t, DemoResults& results) {
  t.ctx = make_context(opt.seed);
  const auto t_train = std::chrono::steady_clock::now();
  check(grasp_train(t.ctx.get(), t.ds.get(), nullptr, nullptr, nullptr), "training");
  const double train_s = seconds_since(t_train);
  if (opt.save_model) check(grasp_model_save(t.ctx.get(), (opt.out + "/model.grasp").c_str()), "saving the model");
  grasp_model_info info = {};
  info.struct_size = sizeof info;
  check(grasp_ctx_model_info(t.ctx.get(), &info), "model info");
  Training& tr = results.training;
  tr.seconds = train_s;
  tr.svm_degree = info.svm_degree;
  tr.support_vectors = info.support_vectors;
  tr.svm_c = info.svm_c;
  tr.svm_coef0 = info.svm_coef0;
  tr.cv_accuracy = info.cv_accuracy;
}

// The experiments that run trials, through the library's trial runner (grasp/eval.h): one
// runner per seed, so that its generator draws every placement and noise seed of the run as
// the protocol says. The demo adds what only a report needs: the figures' frames and the
// recorded physics trials.
class Trials {
 public:
  Trials(const DemoOptions& opt, grasp_ctx* ctx) : world_(opt.sim_arm), hand_checked_(checked_hand(opt.check_weight)) {
    const char* preset = nullptr;
    double base[16];
    check(grasp_sim_scene_arm(world_.scene(), &preset, base), "arm placement");
    const nlohmann::json arm_config = {{"preset", opt.arm_name}, {"base", std::vector<double>(base, base + 16)}};
    grasp_arm* arm_raw = nullptr;
    check(grasp_arm_open("arm_dh", arm_config.dump().c_str(), &arm_raw), "cannot open the arm_dh driver");
    arm_.reset(arm_raw);
    grasp_eval_runner_options ro = GRASP_EVAL_RUNNER_OPTIONS_INIT;
    ro.seed = opt.seed;
    ro.fit_check = opt.fit_check ? 1 : 0;
    ro.arm = arm_.get();
    ro.hand = &hand_checked_;
    ro.prefer_centred = opt.prefer_centred;
#ifdef GRASP_TOOL_HAVE_PHYSICS
    if (opt.physics) {
      grasp_physics* p = nullptr;
      const grasp_physics_options po = physics_options(opt);
      if (grasp_physics_create(&p, &po) != GRASP_OK)
        throw Failure(std::string("cannot create the physics judge: ") + grasp_physics_error_message());
      physics_.reset(p);
      ro.plan_judge = grasp_physics_eval_plan_judge;  // the plan: the Barrett is pre-shaped for it
      ro.judge_user_data = p;
    }
#endif
    grasp_eval_runner* r = nullptr;
    check(grasp_eval_runner_create(&r, ctx, world_.scene(), &ro), "the trial runner");
    runner_.reset(r);
  }

  grasp_eval_runner* runner() const { return runner_.get(); }
  const std::vector<Snapshot>& snapshots() const { return snapshots_; }
#ifdef GRASP_TOOL_HAVE_PHYSICS
  bool judges_physics() const { return physics_ != nullptr; }
#else
  bool judges_physics() const { return false; }
#endif

  // Keeps the frame of trial `t` of `object` (named `name`) with its planned hand, for the
  // report's figures: the same frame the trial saw, rendered again from its seed.
  void keep_snapshot(const grasp_sim_object* object, const std::string& name, const grasp_eval_trial& t) {
    check(grasp_sim_scene_set_object(world_.scene(), object, t.x, t.y, t.theta), "placing the object");
    Snapshot snap = world_.render(true, t.render_seed);
    std::copy(t.pose, t.pose + 16, snap.tool_pose);
    std::string why = t.success ? "grasp holds" : t.failure;
    if (why.size() > 34) why = why.substr(0, 31) + "...";
    snap.caption = name + " -> " + t.class_name + ": " + why;
    snapshots_.push_back(std::move(snap));
  }

#ifdef GRASP_TOOL_HAVE_PHYSICS
  // Tries trial `t` (of `object` at (t.x, t.y) turned by t.theta) in MuJoCo again, recording
  // it, and writes DIR/STEM.json (the planned pose, the result and every state at 20 ms) and
  // DIR/STEM.png (the project's renderer at the physics state: the end of the approach,
  // closed, lifted, the hand drawn over it). Returns the files' names and the result.
  ev::RecordedTrial record(const grasp_sim_object* object, const grasp_eval_trial& t, const std::string& dir,
                        const std::string& stem) {
    check(grasp_sim_scene_set_object(world_.scene(), object, t.x, t.y, t.theta), "placing the object");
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
    const double theta_deg = t.theta * 180 / M_PI;
    const nlohmann::json doc = {{"format", "grasp physics trial 1"}, {"frame", "base: z up, metres, 4x4 row-major poses"},
                                {"tool_pose", std::vector<double>(t.pose, t.pose + 16)}, {"theta_deg", theta_deg},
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
    const char* captions[] = {"approach", "closed", "lifted"};
    for (int k = 0; k < 3; ++k) {
      const uint32_t phase = k == 0 ? GRASP_PHYSICS_PHASE_APPROACH : k == 1 ? GRASP_PHYSICS_PHASE_CLOSE : GRASP_PHYSICS_PHASE_HOLD;
      size_t i = states.size() - 1;
      for (size_t j = 0; j < states.size(); ++j)
        if (states[j].phase == phase) i = j;
      const grasp_physics_state& st = states[i];
      check(grasp_sim_scene_set_object_pose(world_.scene(), object, st.object_pose), "posing the object");
      Snapshot snap = world_.render(false, 0);
      std::copy(st.hand_pose, st.hand_pose + 16, snap.tool_pose);
      snap.aperture = hand_checked_.max_aperture;
      snap.finger_length = hand_checked_.finger_length;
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
    return {stem + ".png", stem + ".json", pr.reason == GRASP_PHYSICS_OK, grasp_physics_reason_name(pr.reason), theta_deg};
  }
#endif

 private:
  struct RunnerDeleter {
    void operator()(grasp_eval_runner* r) const { grasp_eval_runner_destroy(r); }
  };
  World world_;
  const grasp_sim_hand hand_checked_;  // the runner's (checked_hand), drawn in the recorded trials
  Arm arm_;
#ifdef GRASP_TOOL_HAVE_PHYSICS
  struct PhysicsDeleter {
    void operator()(grasp_physics* p) const { grasp_physics_destroy(p); }
  };
  std::unique_ptr<grasp_physics, PhysicsDeleter> physics_;
#endif
  std::unique_ptr<grasp_eval_runner, RunnerDeleter> runner_;  // after physics_: destroyed before it
  std::vector<Snapshot> snapshots_;
};

// The library's objects of a list, named.
std::vector<grasp_eval_object> eval_objects(const std::vector<const grasp_sim_object*>& objects,
                                            const std::vector<std::string>& names,
                                            const std::map<std::string, std::string>* similar_of = nullptr) {
  std::vector<grasp_eval_object> out;
  for (size_t i = 0; i < objects.size(); ++i)
    out.push_back({objects[i], names[i].c_str(), similar_of ? similar_of->at(names[i]).c_str() : ""});
  return out;
}

// A results document of the library as its record (eval/results.h); its failure message when
// there is none.
template <class Record>
Record document(int status, grasp_eval_document* doc, const std::string& what) {
  std::unique_ptr<grasp_eval_document, void (*)(grasp_eval_document*)> owned(doc, grasp_eval_document_destroy);
  if (status != GRASP_OK) {
    std::string message = grasp_error_message();
#ifdef GRASP_TOOL_HAVE_PHYSICS
    const char* physics = grasp_physics_error_message();
    if (physics && *physics) message += std::string(" (") + physics + ")";
#endif
    throw Failure(what + ": " + message);
  }
  try {
    return nlohmann::json::parse(grasp_eval_document_json(doc)).get<Record>();
  } catch (const nlohmann::json::exception& e) {
    throw Failure(what + ": the library's document is not of this grasp's version (" + e.what() + ")");
  }
}

// Experiments 1 and 4: leave-one-out classification of the training views, and the rotation
// each view is given by the others (the library's grasp_eval_leave_one_out). Writes
// results.leave_one_out and results.rotation.
void leave_one_out(const Trained& t, DemoResults& results) {
  grasp_eval_document* doc = nullptr;
  const int rc = grasp_eval_leave_one_out(t.ctx.get(), t.ds.get(), 360.0 / t.view_count, &doc);
  ev::LeaveOneOut d = document<ev::LeaveOneOut>(rc, doc, "leave-one-out");
  results.leave_one_out = std::move(d.leave_one_out);
  results.rotation = std::move(d.rotation);
}

std::vector<const grasp_sim_object*> pointers(const std::vector<SimObject>& objects) {
  std::vector<const grasp_sim_object*> out;
  for (const auto& o : objects) out.push_back(o.get());
  return out;
}

// Experiment 2: random placements of the trained objects, classified and turned. Writes
// results.random_placements.
void random_placements(const DemoOptions& opt, const ObjectSets& sets, const Trained& trained, Trials& trials,
                       DemoResults& results) {
  const auto objects = eval_objects(pointers(sets.train), sets.train_names);
  grasp_eval_document* doc = nullptr;
  const int rc = grasp_eval_random_placements(trials.runner(), objects.data(), uint32_t(objects.size()),
                                              opt.quick ? 5 : 30, 360.0 / trained.view_count, &doc);
  results.random_placements = document<ev::Placements>(rc, doc, "random placements");
}

// Experiment 3: which class each novel object is taken for. Writes results.novel_objects.
void novel_objects(const DemoOptions& opt, const ObjectSets& sets, Trials& trials, DemoResults& results) {
  const auto objects = eval_objects(pointers(sets.novel), sets.novel_names, &sets.similar_of);
  grasp_eval_document* doc = nullptr;
  const int rc = grasp_eval_novel_objects(trials.runner(), objects.data(), uint32_t(objects.size()),
                                          opt.quick ? 3 : 30, &doc);
  results.novel_objects = document<ev::Novel>(rc, doc, "novel objects");
}

// What the demo keeps of a group's end-to-end trials: the figures' frames (the first angle of
// each object, up to 8 frames in all) and, when `record_dir` is set, the first held and the
// first failed physics trial of each object recorded there (Trials::record).
struct TrialKeeper {
  Trials* trials = nullptr;
  const std::vector<const grasp_sim_object*>* objects = nullptr;
  const std::vector<std::string>* names = nullptr;
  std::string record_dir;
  std::map<std::string, std::vector<ev::RecordedTrial>> recorded;
  std::string error;  // what went wrong inside the callback

  static int observe(void* user, const grasp_eval_trial* t) {
    auto* self = static_cast<TrialKeeper*>(user);
    try {
      self->keep(*t);
      return 0;
    } catch (const std::exception& e) {
      self->error = e.what();
      return 1;
    }
  }
  void keep(const grasp_eval_trial& t) {
    const std::string& name = (*names)[t.object];
    if (t.index == 0 && t.oriented && trials->snapshots().size() < 8)
      trials->keep_snapshot((*objects)[t.object], name, t);
#ifdef GRASP_TOOL_HAVE_PHYSICS
    if (record_dir.empty()) return;
    auto& mine = recorded[name];  // every object judged is listed, even with no trial tried
    if (t.held < 0) return;
    const bool held = t.held == 0;
    for (const auto& e : mine)
      if (e.held == held) return;
    mine.push_back(trials->record((*objects)[t.object], t, record_dir, name + (held ? "_held" : "_failed")));
#endif
  }
};

// End-to-end grasps of `objects` (named `names`), each turned to `rotations` evenly spaced
// angles (the library's grasp_eval_grasp_trials), with the demo's frames and, when
// `record_dir` is set (only where physics judges), its recordings.
ev::GraspTrials grasp_trials(Trials& trials, uint32_t group, const std::vector<const grasp_sim_object*>& objects,
                            const std::vector<std::string>& names, int rotations, const std::string& record_dir) {
  const auto eval = eval_objects(objects, names);
  TrialKeeper keeper;
  keeper.trials = &trials;
  keeper.objects = &objects;
  keeper.names = &names;
  keeper.record_dir = record_dir;
  grasp_eval_document* doc = nullptr;
  const int rc = grasp_eval_grasp_trials(trials.runner(), group, eval.data(), uint32_t(eval.size()), uint32_t(rotations),
                                         &TrialKeeper::observe, &keeper, &doc);
  if (!keeper.error.empty()) {
    grasp_eval_document_destroy(doc);
    throw Failure(keeper.error);
  }
  ev::GraspTrials out = document<ev::GraspTrials>(rc, doc, "end-to-end grasps");
  if (!record_dir.empty() && out.physics) out.physics->recorded = std::move(keeper.recorded);
  return out;
}

// Experiment 5: end-to-end grasp success with IK, for the trained objects, the novel ones like
// a trained one and the completely novel ones. Writes results.grasp_success.
void grasp_success(const DemoOptions& opt, const ObjectSets& sets, Trials& trials, bool record, DemoResults& results) {
  std::vector<const grasp_sim_object*> similar, completely;
  std::vector<std::string> similar_names, completely_names;
  for (size_t o = 0; o < sets.novel.size(); ++o) {
    const bool like = !sets.similar_of.at(sets.novel_names[o]).empty();
    (like ? similar : completely).push_back(sets.novel[o].get());
    (like ? similar_names : completely_names).push_back(sets.novel_names[o]);
  }
  GraspSuccess& e2e = results.grasp_success;
  // The first seed's run (the one with figures) records trials for the report to show.
  std::string rec;
  if (record && trials.judges_physics()) {
    rec = opt.out + "/trials";
    if (::mkdir(rec.c_str(), 0755) != 0 && errno != EEXIST) throw Failure("cannot create " + rec);
  }
  e2e.trained = grasp_trials(trials, GRASP_EVAL_TRAINED, pointers(sets.train), sets.train_names, opt.grasp_trials, rec);
  e2e.similar_novel = grasp_trials(trials, GRASP_EVAL_SIMILAR_NOVEL, similar, similar_names, opt.grasp_trials, rec);
  e2e.completely_novel =
      grasp_trials(trials, GRASP_EVAL_COMPLETELY_NOVEL, completely, completely_names, opt.grasp_trials, rec);
}

// Experiment 6: the median stage times of every orient of the run (the library's document).
ev::Timing timing_ms(const Trials& trials) {
  grasp_eval_document* doc = nullptr;
  const int rc = grasp_eval_timing(trials.runner(), &doc);
  return document<ev::Timing>(rc, doc, "timing");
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
  const Args a(argc, argv, 2, {"--json", "--quick", "--no-fit-check", "--check-weight"},
               {"--grasp-trials", "--out", "--arm", "--seed", "--seeds", "--mesh-dir", "--train", "--novel", "--judge",
                "--prefer-centred",
                "--teacher-judge", "--teacher-trials", "--physics-hand", "--physics-collision", "--threads"});
  DemoOptions o;
  o.quick = a.has("--quick");
  o.fit_check = !a.has("--no-fit-check");
  o.check_weight = a.has("--check-weight");
  o.prefer_centred = uint32_t(a.integer("--prefer-centred", 0));
  if (o.prefer_centred > 32) throw UsageError("--prefer-centred is 0..32");
  if (o.prefer_centred && !o.fit_check) throw UsageError("--prefer-centred chooses among what the fit check passes: not with --no-fit-check");
  // physics and both are one mode: the check always runs, MuJoCo's verdicts go beside it.
  const std::string judge = a.get("--judge", kHavePhysics ? "physics" : "geometric");
  if (judge != "physics" && judge != "both" && judge != "geometric") throw UsageError("--judge is physics, both or geometric");
  if (judge != "geometric" && !kHavePhysics)
    throw UsageError("--judge " + judge + ": this grasp was built without the physics judge (MuJoCo, libmujoco-dev, not found)");
  o.physics = judge != "geometric";
  const std::string teacher = a.get("--teacher-judge", kHavePhysics ? "physics" : "geometric");
  if (teacher != "physics" && teacher != "geometric") throw UsageError("--teacher-judge is physics or geometric");
  if (teacher == "physics" && !kHavePhysics)
    throw UsageError("--teacher-judge physics: this grasp was built without the physics judge (MuJoCo, libmujoco-dev, not found)");
  o.teacher_physics = teacher == "physics";
  o.teacher_trials = uint32_t(a.integer("--teacher-trials", kTeacherTrials));
  if (o.teacher_trials < 1 || o.teacher_trials > 100000) throw UsageError("--teacher-trials is 1..100000");
  if (a.has("--teacher-trials") && !o.teacher_physics) throw UsageError("--teacher-trials: with --teacher-judge physics only");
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

// Every experiment with opt.seed: the results of one seed. With `figures`, the figures of the
// run are drawn into opt.out and listed in results.figures.
DemoResults run_seed(const DemoOptions& opt, const ObjectSets& sets, bool figures,
                     const std::function<void(const std::string&)>& log) {
  const auto t_start = std::chrono::steady_clock::now();
  DemoResults results;
  results.quick = opt.quick;
  results.arm = opt.arm_name;
  results.seed = opt.seed;
  results.fit_check = opt.fit_check;
  results.check_weight = opt.check_weight;
  results.prefer_centred = opt.prefer_centred;
  results.judge = opt.physics ? "physics" : kHavePhysics ? "geometric" : "geometric (built without MuJoCo)";
#ifdef GRASP_TOOL_HAVE_PHYSICS
  if (opt.physics) {
    const grasp_physics_options p = physics_options(opt);
    PhysicsTrial pt;
    pt.approach_back_m = p.approach_back;
    pt.approach_speed_m_s = p.approach_speed;
    pt.contact_force_n = p.contact_force;
    pt.grip_force_n = p.grip_force;
    pt.pad_friction = p.pad_friction;
    pt.lift_m = p.lift;
    pt.lift_accel_m_s2 = p.lift_accel;
    pt.hold_s = p.hold;
    pt.max_slip_m = p.max_slip;
    pt.density_kg_m3 = p.density;
    pt.hand = opt.physics_barrett ? "barrett" : "parallel_jaw";
    pt.collision = opt.physics_decomposed ? "decomposed" : "hull";
    results.physics_trial = pt;
  }
#endif
  log("simulating the training set");
  results.objects = opt.mesh_dir.empty() ? std::string("builtin") : opt.mesh_dir;
  Trained trained = simulate_training_set(opt, sets, results);
  log("training");
  train(opt, trained, results);
  log("leave-one-out");
  leave_one_out(trained, results);
  Trials trials(opt, trained.ctx.get());
  log("random placements");
  random_placements(opt, sets, trained, trials, results);
  log("novel objects");
  novel_objects(opt, sets, trials, results);
  log("end-to-end grasps");
  grasp_success(opt, sets, trials, figures, results);
  results.timing_ms = timing_ms(trials);
  results.seconds = seconds_since(t_start);
  if (figures) results.figures = write_figures(results, trials.snapshots(), opt.out);
  return results;
}

int cmd_demo(int argc, char** argv) {
  const DemoOptions opt = demo_options(argc, argv);
  if (::mkdir(opt.out.c_str(), 0755) != 0 && errno != EEXIST) throw Failure("cannot create " + opt.out);
  const auto t_start = std::chrono::steady_clock::now();
  const ObjectSets sets = object_sets(opt);
  // The first seed's run is the report's detailed one (its figures, its model file); with
  // more seeds, every seed's figures are kept and the table gives them over all seeds.
  std::vector<DemoResults> runs;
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
  DemoResults results = runs.front();
  if (runs.size() > 1) {
    results.over_seeds = over_seeds(runs);
    results.per_seed = runs;
    results.seconds = seconds_since(t_start);
  }
  std::fprintf(stderr, "[%6.1f s] writing the report\n", seconds_since(t_start));
  write_report(results, opt.out);
  const nlohmann::json results_json = results;
  {
    std::ofstream j(opt.out + "/results.json");
    j << results_json.dump(2) << "\n";
    if (!j) throw Failure("cannot write " + opt.out + "/results.json");
  }
  if (opt.json) print_json(results_json);
  else print_summary(results, opt.out);
  return kExitOk;
}

}  // namespace cli
