// The experiments' C ABI (grasp/eval.h) against the public headers and libgrasp.so only: the
// options' _INIT equals _init(), bad arguments are refused with outputs untouched, a run is a
// function of its seed, the judge callback's verdicts and failures reach the document, the
// observer sees every trial and can stop the run. And every document reads back into its typed
// record (src/eval/results.h, the header-only types `grasp demo` reads the documents into) and
// that record writes the same document.
#include <grasp/eval.h>
#include <grasp/grasp.h>
#include <grasp/sim.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/results.h"

namespace {

std::string last_error() { return grasp_error_message(); }

struct Deleters {
  void operator()(grasp_sim_object* o) const { grasp_sim_object_destroy(o); }
  void operator()(grasp_sim_scene* s) const { grasp_sim_scene_destroy(s); }
  void operator()(grasp_dataset* d) const { grasp_dataset_destroy(d); }
  void operator()(grasp_ctx* c) const { grasp_ctx_destroy(c); }
  void operator()(grasp_eval_runner* r) const { grasp_eval_runner_destroy(r); }
  void operator()(grasp_eval_document* d) const { grasp_eval_document_destroy(d); }
};
template <class T>
using Ptr = std::unique_ptr<T, Deleters>;

// Two built-ins, 12 views each, trained once for every test.
struct World {
  Ptr<grasp_sim_object> mug, can;
  Ptr<grasp_sim_scene> scene;
  Ptr<grasp_ctx> ctx, untrained;
  Ptr<grasp_dataset> dataset;
  World() {
    grasp_sim_object* o = nullptr;
    EXPECT_EQ(grasp_sim_object_create_builtin(&o, "mug"), GRASP_OK) << last_error();
    mug.reset(o);
    EXPECT_EQ(grasp_sim_object_create_builtin(&o, "coffee_can"), GRASP_OK) << last_error();
    can.reset(o);
    grasp_sim_scene* s = nullptr;
    EXPECT_EQ(grasp_sim_scene_create(&s, nullptr), GRASP_OK) << last_error();
    scene.reset(s);
    grasp_dataset* d = nullptr;
    EXPECT_EQ(grasp_dataset_create(&d), GRASP_OK);
    dataset.reset(d);
    const grasp_sim_object* objects[] = {mug.get(), can.get()};
    grasp_sim_dataset_options so = GRASP_SIM_DATASET_OPTIONS_INIT;
    so.view_count = 12;
    so.demo_stride = 1;
    so.demo_scale = 0.05;
    EXPECT_EQ(grasp_sim_generate_dataset(d, objects, nullptr, 2, &so, nullptr, nullptr), GRASP_OK) << last_error();
    grasp_ctx* c = nullptr;
    EXPECT_EQ(grasp_ctx_create(&c, GRASP_API_VERSION, nullptr), GRASP_OK) << last_error();
    ctx.reset(c);
    EXPECT_EQ(grasp_train(c, d, nullptr, nullptr, nullptr), GRASP_OK) << last_error();
    EXPECT_EQ(grasp_ctx_create(&c, GRASP_API_VERSION, nullptr), GRASP_OK) << last_error();
    untrained.reset(c);
  }
  std::vector<grasp_eval_object> objects() const {
    return {{mug.get(), "mug", nullptr}, {can.get(), "coffee_can", ""}};
  }
};

const World& world() {
  static const World w;
  return w;
}

Ptr<grasp_eval_runner> runner(const grasp_eval_runner_options* o = nullptr) {
  grasp_eval_runner* r = nullptr;
  EXPECT_EQ(grasp_eval_runner_create(&r, world().ctx.get(), world().scene.get(), o), GRASP_OK) << last_error();
  return Ptr<grasp_eval_runner>(r);
}

// The document an experiment returned (call the experiment first: `doc` is its output).
nlohmann::json parsed(int status, grasp_eval_document* doc) {
  EXPECT_EQ(status, GRASP_OK) << last_error();
  Ptr<grasp_eval_document> owned(doc);
  return doc ? nlohmann::json::parse(grasp_eval_document_json(doc)) : nlohmann::json();
}

// `doc` read into its record and written again is `doc`: the reader and the writer of
// eval/results.h agree with each other and with the library's documents.
template <class Record>
void expect_round_trip(const nlohmann::json& doc) {
  Record record;
  ASSERT_NO_THROW(record = doc.get<Record>()) << doc.dump();
  EXPECT_EQ(nlohmann::json(record), doc);
}

nlohmann::json placements(grasp_eval_runner* r, uint32_t n) {
  const auto objects = world().objects();
  grasp_eval_document* doc = nullptr;
  const int rc = grasp_eval_random_placements(r, objects.data(), uint32_t(objects.size()), n, 30.0, &doc);
  return parsed(rc, doc);
}

TEST(EvalCapi, RunnerOptionsInitEqualsTheMacro) {
  const grasp_eval_runner_options macro = GRASP_EVAL_RUNNER_OPTIONS_INIT;
  grasp_eval_runner_options o;
  std::memset(&o, 0x5a, sizeof o);
  ASSERT_EQ(grasp_eval_runner_options_init(&o, sizeof o), GRASP_OK);
  EXPECT_EQ(std::memcmp(&o, &macro, sizeof o), 0);
  EXPECT_EQ(o.fit_check, 1u);
  EXPECT_EQ(o.seed, 1u);
  EXPECT_EQ(grasp_eval_runner_options_init(&o, sizeof o + 8), GRASP_E_VERSION);
}

TEST(EvalCapi, BadArgumentsAreRefusedAndLeaveTheOutputAlone) {
  grasp_eval_runner* r = reinterpret_cast<grasp_eval_runner*>(0x1);
  EXPECT_EQ(grasp_eval_runner_create(&r, nullptr, world().scene.get(), nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_eval_runner_create(&r, world().ctx.get(), nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_eval_runner_create(&r, world().untrained.get(), world().scene.get(), nullptr), GRASP_E_NOT_TRAINED);
  EXPECT_NE(last_error().find("grasp_eval_runner_create"), std::string::npos) << last_error();
  grasp_eval_runner_options o = GRASP_EVAL_RUNNER_OPTIONS_INIT;
  o.fit_check = 2;
  EXPECT_EQ(grasp_eval_runner_create(&r, world().ctx.get(), world().scene.get(), &o), GRASP_E_INVALID_ARGUMENT);
  o = GRASP_EVAL_RUNNER_OPTIONS_INIT;
  o.prefer_centred = 33;  // more than the fit check's 32 candidates
  EXPECT_EQ(grasp_eval_runner_create(&r, world().ctx.get(), world().scene.get(), &o), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(last_error().find("prefer_centred"), std::string::npos) << last_error();
  o = GRASP_EVAL_RUNNER_OPTIONS_INIT;
  o.reserved = 1;
  EXPECT_EQ(grasp_eval_runner_create(&r, world().ctx.get(), world().scene.get(), &o), GRASP_E_INVALID_ARGUMENT);
  o = GRASP_EVAL_RUNNER_OPTIONS_INIT;
  grasp_sim_hand bad_hand = GRASP_SIM_HAND_INIT;
  bad_hand.grip_force = -1;
  o.hand = &bad_hand;
  EXPECT_EQ(grasp_eval_runner_create(&r, world().ctx.get(), world().scene.get(), &o), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(r, reinterpret_cast<grasp_eval_runner*>(0x1));
  // A struct of API minor 12 (no hand, no prefer_centred) is read with their defaults.
  o = GRASP_EVAL_RUNNER_OPTIONS_INIT;
  o.struct_size = uint32_t(offsetof(grasp_eval_runner_options, hand));
  EXPECT_EQ(grasp_eval_runner_create(&r, world().ctx.get(), world().scene.get(), &o), GRASP_OK) << last_error();
  grasp_eval_runner_destroy(r);
  r = reinterpret_cast<grasp_eval_runner*>(0x1);

  auto run = runner();
  const auto objects = world().objects();
  grasp_eval_document* doc = reinterpret_cast<grasp_eval_document*>(0x2);
  EXPECT_EQ(grasp_eval_random_placements(run.get(), nullptr, 2, 1, 30, &doc), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_eval_random_placements(run.get(), objects.data(), 2, 0, 30, &doc), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_eval_random_placements(run.get(), objects.data(), 2, 1, 0, &doc), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_eval_novel_objects(nullptr, objects.data(), 2, 1, &doc), GRASP_E_INVALID_ARGUMENT);
  const grasp_eval_object unnamed[] = {{world().mug.get(), "", nullptr}};
  EXPECT_EQ(grasp_eval_grasp_trials(run.get(), GRASP_EVAL_TRAINED, unnamed, 1, 1, nullptr, nullptr, &doc), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(last_error().find("objects[0].name"), std::string::npos) << last_error();
  EXPECT_EQ(grasp_eval_grasp_trials(run.get(), GRASP_EVAL_TRAINED, objects.data(), 2, 0, nullptr, nullptr, &doc),
            GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_eval_grasp_trials(run.get(), 3, objects.data(), 2, 1, nullptr, nullptr, &doc), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_eval_timing(nullptr, &doc), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(doc, reinterpret_cast<grasp_eval_document*>(0x2));
  EXPECT_EQ(grasp_eval_document_json(nullptr), nullptr);
  grasp_eval_document_destroy(nullptr);
  grasp_eval_runner_destroy(nullptr);
}

TEST(EvalCapi, ARunIsAFunctionOfItsSeed) {
  auto a = runner(), b = runner();
  const nlohmann::json pa = placements(a.get(), 4), pb = placements(b.get(), 4);
  EXPECT_EQ(pa, pb);
  EXPECT_EQ(pa["trials"], 8);
  EXPECT_EQ(pa["confusion"].size(), 2u);
  EXPECT_EQ(pa["paper"], 0.90);
  grasp_eval_document* doc = nullptr;
  ASSERT_EQ(grasp_eval_timing(a.get(), &doc), GRASP_OK);
  const nlohmann::json ta = parsed(GRASP_OK, doc);
  EXPECT_EQ(ta["orients"], 8);
  EXPECT_EQ(ta["paper"]["outlier_removal"], 361.3);
  expect_round_trip<grasp::eval::Placements>(pa);
  expect_round_trip<grasp::eval::Timing>(ta);
  // A document of another shape is refused by the reader, not half read.
  nlohmann::json short_of_one = pa;
  short_of_one.erase("confusion");
  EXPECT_THROW(short_of_one.get<grasp::eval::Placements>(), nlohmann::json::exception);
  EXPECT_THROW(ta.get<grasp::eval::Placements>(), nlohmann::json::exception);
}

struct Judged {
  int calls = 0;
  int status = GRASP_OK;
};

int judge(void* user, const grasp_sim_scene* scene, const double pose[16], grasp_eval_verdict* out) {
  auto* j = static_cast<Judged*>(user);
  ++j->calls;
  EXPECT_NE(scene, nullptr);
  EXPECT_TRUE(pose[15] == 1.0);
  if (j->status != GRASP_OK) return j->status;
  out->held = j->calls % 2 ? 0 : 3;  // every other trial held
  out->closed = 0;
  out->mass = 0.25;
  std::strcpy(out->held_name, out->held == 0 ? "ok" : "slipped");
  std::strcpy(out->closed_name, "closed");
  return GRASP_OK;
}

struct Seen {
  std::vector<grasp_eval_trial> trials;
  size_t stop_after = 1000;
};

int observe(void* user, const grasp_eval_trial* t) {
  auto* s = static_cast<Seen*>(user);
  s->trials.push_back(*t);
  return s->trials.size() >= s->stop_after ? 1 : 0;
}

TEST(EvalCapi, TheJudgeAndTheObserverSeeEveryTrial) {
  Judged j;
  grasp_eval_runner_options o = GRASP_EVAL_RUNNER_OPTIONS_INIT;
  o.judge = judge;
  o.judge_user_data = &j;
  auto r = runner(&o);
  const auto objects = world().objects();
  Seen seen;
  grasp_eval_document* doc = nullptr;
  const int rc = grasp_eval_grasp_trials(r.get(), GRASP_EVAL_TRAINED, objects.data(), 2, 3, observe, &seen, &doc);
  const nlohmann::json g = parsed(rc, doc);
  ASSERT_EQ(seen.trials.size(), 6u);
  EXPECT_EQ(g["trials"], 6);
  EXPECT_EQ(g["paper"], 0.8166);
  int executed = 0;
  for (size_t k = 0; k < seen.trials.size(); ++k) {
    const grasp_eval_trial& t = seen.trials[k];
    EXPECT_EQ(t.object, k / 3);
    EXPECT_EQ(t.index, k % 3);
    EXPECT_NEAR(t.theta, (double(k % 3) + 0.5) * 2 * M_PI / 3, 1e-12);
    EXPECT_DOUBLE_EQ(t.x, 0.6);
    executed += t.held >= 0;
  }
  // Without an arm every oriented trial is executed and judged.
  EXPECT_EQ(executed, j.calls);
  ASSERT_TRUE(g.contains("physics"));
  EXPECT_EQ(g["physics"]["successes"], (j.calls + 1) / 2);
  EXPECT_EQ(g["physics"]["closed"]["successes"], j.calls);
  ASSERT_GE(j.calls, 2);
  EXPECT_EQ(g["physics"]["failures"]["slipped"], j.calls / 2);
  size_t successes = 0;
  for (const auto& t : seen.trials) successes += t.success;
  EXPECT_EQ(g["successes"], successes);
  expect_round_trip<grasp::eval::GraspTrials>(g);
  EXPECT_EQ(g["physics"]["failed_trials"].size(), size_t(j.calls / 2) + (6 - size_t(executed)));

  // A judge that fails fails the experiment with its status; an observer can stop it.
  j.status = GRASP_E_INTERNAL;
  doc = reinterpret_cast<grasp_eval_document*>(0x3);
  EXPECT_EQ(grasp_eval_grasp_trials(r.get(), GRASP_EVAL_TRAINED, objects.data(), 2, 1, nullptr, nullptr, &doc), GRASP_E_INTERNAL);
  EXPECT_NE(last_error().find("physics judge"), std::string::npos) << last_error();
  EXPECT_EQ(doc, reinterpret_cast<grasp_eval_document*>(0x3));
  j.status = GRASP_OK;
  Seen stopper;
  stopper.stop_after = 2;
  EXPECT_EQ(grasp_eval_grasp_trials(r.get(), GRASP_EVAL_TRAINED, objects.data(), 2, 3, observe, &stopper, &doc), GRASP_E_CANCELLED);
  EXPECT_EQ(stopper.trials.size(), 2u);
}

struct Planned {
  std::vector<grasp_eval_plan> plans;
};

int plan_judge(void* user, const grasp_sim_scene* scene, const grasp_eval_plan* plan, grasp_eval_verdict* out) {
  EXPECT_NE(scene, nullptr);
  static_cast<Planned*>(user)->plans.push_back(*plan);
  out->held = 0;
  out->closed = 0;
  std::strcpy(out->held_name, "ok");
  std::strcpy(out->closed_name, "closed");
  return GRASP_OK;
}

TEST(EvalCapi, APlanJudgeIsGivenThePlanOfEachExecutedTrial) {
  const auto objects = world().objects();
  for (const uint32_t fit_check : {1u, 0u}) {
    Planned planned;
    grasp_eval_runner_options o = GRASP_EVAL_RUNNER_OPTIONS_INIT;
    o.fit_check = fit_check;
    o.plan_judge = plan_judge;
    o.judge_user_data = &planned;
    auto r = runner(&o);
    Seen seen;
    grasp_eval_document* doc = nullptr;
    const int rc = grasp_eval_grasp_trials(r.get(), GRASP_EVAL_TRAINED, objects.data(), 2, 3, observe, &seen, &doc);
    const nlohmann::json g = parsed(rc, doc);
    ASSERT_FALSE(planned.plans.empty());
    EXPECT_EQ(g["physics"]["trials"], planned.plans.size());
    // The plans in the trials' order: each the pose the observer saw of a judged trial.
    size_t k = 0;
    for (const grasp_eval_trial& t : seen.trials) {
      if (t.held < 0) continue;
      ASSERT_LT(k, planned.plans.size());
      const grasp_eval_plan& p = planned.plans[k++];
      EXPECT_EQ(p.struct_size, sizeof(grasp_eval_plan));
      for (int i = 0; i < 16; ++i) EXPECT_EQ(p.pose[i], t.pose[i]);
      EXPECT_LE(p.fits, 1u);
      EXPECT_GE(p.width, 0.0);
      EXPECT_GE(p.depth, 0.0);
      // The fit check measures the object in the hand; without it nothing is known.
      if (fit_check == 0) {
        EXPECT_EQ(p.fits, 0u);
        EXPECT_EQ(p.width, 0.0);
        EXPECT_EQ(p.depth, 0.0);
      }
      if (p.fits) {
        EXPECT_GT(p.width, 0.0);
        EXPECT_GT(p.depth, 0.0);
      }
    }
    EXPECT_EQ(k, planned.plans.size());
    if (fit_check == 1) {
      size_t fitted = 0;
      for (const auto& p : planned.plans) fitted += p.fits;
      EXPECT_GT(fitted, 0u);  // the mug and the can fit the default hand
    }
  }
  // One judge or the other, not both.
  Judged j;
  grasp_eval_runner_options both = GRASP_EVAL_RUNNER_OPTIONS_INIT;
  both.judge = judge;
  both.plan_judge = plan_judge;
  both.judge_user_data = &j;
  grasp_eval_runner* raw = reinterpret_cast<grasp_eval_runner*>(0x5);
  EXPECT_EQ(grasp_eval_runner_create(&raw, world().ctx.get(), world().scene.get(), &both), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(last_error().find("plan_judge"), std::string::npos) << last_error();
  EXPECT_EQ(raw, reinterpret_cast<grasp_eval_runner*>(0x5));
  // A struct of API minor 17 ends before plan_judge: what lies beyond it is not read.
  both.struct_size = uint32_t(offsetof(grasp_eval_runner_options, plan_judge));
  ASSERT_EQ(grasp_eval_runner_create(&raw, world().ctx.get(), world().scene.get(), &both), GRASP_OK) << last_error();
  grasp_eval_runner_destroy(raw);
}

TEST(EvalCapi, LeaveOneOutScoresEveryViewAndTheRotationsModuloSymmetry) {
  grasp_eval_document* doc = nullptr;
  const int rc = grasp_eval_leave_one_out(world().ctx.get(), world().dataset.get(), 30.0, &doc);
  const nlohmann::json d = parsed(rc, doc);
  const nlohmann::json& loo = d["leave_one_out"];
  EXPECT_EQ(loo["classes"], nlohmann::json({"mug", "coffee_can"}));
  uint32_t views = 0;
  for (const auto& row : loo["confusion"])
    for (const auto& n : row) views += n.get<uint32_t>();
  EXPECT_EQ(views, 24u);
  EXPECT_GE(loo["accuracy"].get<double>(), 0.0);
  EXPECT_EQ(loo["paper"], 0.9769);
  // The can is round: its rotation is not scored; the mug's 12 views are, as asymmetric.
  const nlohmann::json& rot = d["rotation"];
  EXPECT_FALSE(rot["errors_deg"].contains("coffee_can"));
  EXPECT_EQ(rot["errors_deg"]["mug"].size(), 12u);
  EXPECT_EQ(rot["counts"]["asymmetric"][1], 12);
  EXPECT_TRUE(rot["partially_symmetric_within_one_step"].is_null());
  expect_round_trip<grasp::eval::LeaveOneOut>(d);
  doc = reinterpret_cast<grasp_eval_document*>(0x4);
  EXPECT_EQ(grasp_eval_leave_one_out(world().ctx.get(), nullptr, 30.0, &doc), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_eval_leave_one_out(world().ctx.get(), world().dataset.get(), 0.0, &doc), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(doc, reinterpret_cast<grasp_eval_document*>(0x4));
}

TEST(EvalCapi, NoObjectsGiveTheDocumentOfNoTrials) {
  auto r = runner();
  grasp_eval_document* doc = nullptr;
  int rc = grasp_eval_grasp_trials(r.get(), GRASP_EVAL_TRAINED, nullptr, 0, 2, nullptr, nullptr, &doc);
  const nlohmann::json g = parsed(rc, doc);
  EXPECT_EQ(g["trials"], 0);
  EXPECT_EQ(g["success"], 0.0);
  EXPECT_FALSE(g.contains("physics"));
  expect_round_trip<grasp::eval::GraspTrials>(g);
  rc = grasp_eval_novel_objects(r.get(), nullptr, 0, 3, &doc);
  const nlohmann::json n = parsed(rc, doc);
  EXPECT_TRUE(n["association"].empty());
  expect_round_trip<grasp::eval::Novel>(n);
  const auto objects = world().objects();
  rc = grasp_eval_novel_objects(r.get(), objects.data(), uint32_t(objects.size()), 2, &doc);
  const nlohmann::json taken = parsed(rc, doc);
  EXPECT_EQ(taken["association"].size(), 2u);
  expect_round_trip<grasp::eval::Novel>(taken);
}

// A frame of `scene` (noiseless), its buffers owned by the caller.
struct Rendered {
  std::vector<float> xyz = std::vector<float>(640 * 480 * 3);
  grasp_frame frame = GRASP_FRAME_INIT;
  explicit Rendered(const grasp_sim_scene* scene) {
    grasp_sim_image image = GRASP_SIM_IMAGE_INIT;
    image.width = 640;
    image.height = 480;
    image.xyz = xyz.data();
    EXPECT_EQ(grasp_sim_render(scene, nullptr, 0, &image, &frame), GRASP_OK) << last_error();
  }
};

TEST(EvalCapi, ACapturesGraspPointIsTheObjectNearestTheImageCentre) {
  Ptr<grasp_sim_scene> scene;
  grasp_sim_scene* s = nullptr;
  ASSERT_EQ(grasp_sim_scene_create(&s, nullptr), GRASP_OK);
  scene.reset(s);
  double p[3] = {7, 7, 7};
  {
    const Rendered empty(s);  // the table alone
    EXPECT_EQ(grasp_eval_capture_point(world().ctx.get(), &empty.frame, p), GRASP_E_NO_OBJECT);
    EXPECT_EQ(p[0], 7.0);
  }
  ASSERT_EQ(grasp_sim_scene_set_object(s, world().can.get(), 0.6, 0.0, 0.0), GRASP_OK);
  const Rendered can(s);
  ASSERT_EQ(grasp_eval_capture_point(world().ctx.get(), &can.frame, p), GRASP_OK) << last_error();
  // The mean of the can's visible points: near its axis, below its top.
  EXPECT_NEAR(p[0], 0.6, 0.06);
  EXPECT_NEAR(p[1], 0.0, 0.03);
  EXPECT_GT(p[2], 0.01);
  EXPECT_EQ(grasp_eval_capture_point(nullptr, &can.frame, p), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_eval_capture_point(world().ctx.get(), &can.frame, nullptr), GRASP_E_INVALID_ARGUMENT);
}

TEST(EvalCapi, LabelledCapturesAreReadStrictly) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("grasp_eval_captures_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "folder");
  auto write = [](const fs::path& p, const std::string& text) { std::ofstream(p) << text; };
  write(dir / "a.pcd", "");  // listed, not read
  write(dir / "a.label.json", R"({"class": "mug", "grasp_point": [0.5, 0, 0.1], "note": "x"})");
  write(dir / "b.pcd", "");
  write(dir / "folder" / "label.json", R"({"class": "coffee_can"})");
  grasp_eval_document* doc = nullptr;
  const int rc = grasp_eval_labelled_captures(dir.c_str(), &doc);
  const nlohmann::json d = parsed(rc, doc);
  ASSERT_EQ(d["captures"].size(), 2u);
  EXPECT_EQ(d["captures"][0]["name"], "a.pcd");
  EXPECT_EQ(d["captures"][0]["grasp_point"], nlohmann::json({0.5, 0.0, 0.1}));
  EXPECT_EQ(d["captures"][1]["label"], "coffee_can");
  EXPECT_TRUE(d["captures"][1]["grasp_point"].is_null());
  EXPECT_EQ(d["unlabelled"], nlohmann::json({"b.pcd has no b.label.json"}));
  const std::pair<const char*, const char*> bad[] = {
      {R"({"class": "mug", "class": "drill"})", "appears twice"},
      {R"({"class": "mug", "colour": "red"})", "unknown key"},
      {R"({"grasp_point": [0, 0, 1]})", "needs \"class\""},
      {R"({"class": "mug", "grasp_point": [0, 1]})", "3 finite numbers"},
      {"[1, 2]", "JSON object"}};
  for (const auto& [text, why] : bad) {
    write(dir / "a.label.json", text);
    doc = reinterpret_cast<grasp_eval_document*>(0x5);
    EXPECT_EQ(grasp_eval_labelled_captures(dir.c_str(), &doc), GRASP_E_INVALID_ARGUMENT) << text;
    EXPECT_NE(last_error().find(why), std::string::npos) << last_error();
    EXPECT_NE(last_error().find("a.label.json"), std::string::npos) << last_error();
    EXPECT_EQ(doc, reinterpret_cast<grasp_eval_document*>(0x5));
  }
  fs::remove_all(dir);
  EXPECT_EQ(grasp_eval_labelled_captures(dir.c_str(), &doc), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(last_error().find("not a folder"), std::string::npos) << last_error();
  EXPECT_EQ(grasp_eval_labelled_captures(nullptr, &doc), GRASP_E_INVALID_ARGUMENT);
}

TEST(EvalCapi, AModelIsJudgedOnTheRepositorysRealCaptures) {
  // The built-in mug and can model on the ten RealSense captures: none is of its classes (their
  // labels are YCB names), so none is judged; every capture is read, oriented and counted once.
  const std::string dir = std::string(GRASP_TEST_DATA) + "/captures/realsense_tabletop";
  grasp_eval_document* doc = nullptr;
  const int rc = grasp_eval_real_captures(world().ctx.get(), dir.c_str(), 0.0, &doc);
  const nlohmann::json d = parsed(rc, doc);
  ASSERT_EQ(d["captures"].size(), 10u);
  EXPECT_EQ(d["judged"], 0);
  EXPECT_TRUE(d["accuracy"].is_null());
  EXPECT_EQ(d["rows"][0], "mug");
  uint32_t counted = 0;
  for (const auto& row : d["confusion"])
    for (const auto& n : row) counted += n.get<uint32_t>();
  EXPECT_EQ(counted, 10u);
  for (const auto& c : d["captures"]) EXPECT_TRUE(c.contains("predicted") || c.contains("error")) << c.dump();
  expect_round_trip<grasp::eval::RealCaptures>(d);
  doc = reinterpret_cast<grasp_eval_document*>(0x6);
  EXPECT_EQ(grasp_eval_real_captures(world().untrained.get(), dir.c_str(), 0.0, &doc), GRASP_E_NOT_TRAINED);
  EXPECT_EQ(grasp_eval_real_captures(world().ctx.get(), dir.c_str(), 1.0, &doc), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_eval_real_captures(world().ctx.get(), "/nonexistent", 0.0, &doc), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(doc, reinterpret_cast<grasp_eval_document*>(0x6));
}

TEST(EvalCapi, ACameraFarFromTheTrainingCameraIsNamed) {
  grasp_camera_geometry trained, capture;
  ASSERT_EQ(grasp_camera_geometry_init(&trained, sizeof trained), GRASP_OK);
  char note[256] = "x";
  // Unknown cameras are not compared.
  ASSERT_EQ(grasp_camera_mismatch(&trained, &trained, note, sizeof note), GRASP_OK) << last_error();
  EXPECT_STREQ(note, "");
  trained.source = GRASP_CAMERA_SOURCE_GIVEN;
  trained.width = 640, trained.height = 480;
  trained.fx = trained.fy = 600, trained.cx = 320, trained.cy = 240;
  trained.height_above_table = 0.7, trained.pitch = 45 * M_PI / 180, trained.object_distance = 0.9;
  for (int i = 0; i < 16; ++i) trained.camera_in_object[i] = i % 5 == 0 ? 1.0 : 0.0;
  capture = trained;
  capture.source = GRASP_CAMERA_SOURCE_MEASURED;
  ASSERT_EQ(grasp_camera_mismatch(&trained, &capture, note, sizeof note), GRASP_OK) << last_error();
  EXPECT_STREQ(note, "");
  capture.height_above_table = 0.3;
  ASSERT_EQ(grasp_camera_mismatch(&trained, &capture, note, sizeof note), GRASP_OK) << last_error();
  EXPECT_STREQ(note, "taken from 0.30 m above the table (trained at 0.70 m)");
  char small[8];
  ASSERT_EQ(grasp_camera_mismatch(&trained, &capture, small, sizeof small), GRASP_OK);
  EXPECT_STREQ(small, "taken f");
  EXPECT_EQ(grasp_camera_mismatch(&trained, &capture, small, 0), GRASP_E_INVALID_ARGUMENT);
  capture.source = 7;
  EXPECT_EQ(grasp_camera_mismatch(&trained, &capture, note, sizeof note), GRASP_E_INVALID_ARGUMENT);
}

TEST(EvalCapi, TheProtocolsSmallRules) {
  uint32_t n = 0;
  ASSERT_EQ(grasp_sim_builtin_count(&n), GRASP_OK);
  for (uint32_t i = 0; i < n; ++i) {
    grasp_sim_builtin_info bi = GRASP_SIM_BUILTIN_INFO_INIT;
    ASSERT_EQ(grasp_sim_builtin_info_get(i, &bi), GRASP_OK);
    EXPECT_EQ(grasp_eval_symmetry_order(bi.name), bi.symmetry) << bi.name;
  }
  EXPECT_EQ(grasp_eval_symmetry_order("002_master_chef_can"), 0u);
  EXPECT_EQ(grasp_eval_symmetry_order("077_rubiks_cube"), 4u);
  EXPECT_EQ(grasp_eval_symmetry_order("no such object"), 1u);
  EXPECT_EQ(grasp_eval_symmetry_order(nullptr), 1u);
  EXPECT_DOUBLE_EQ(grasp_eval_rotation_error_deg("077_rubiks_cube", 0.0, M_PI / 2), 0.0);
  EXPECT_DOUBLE_EQ(grasp_eval_rotation_error_deg("002_master_chef_can", 0.0, 1.0), -1.0);
  EXPECT_NEAR(grasp_eval_rotation_error_deg("no such object", 0.0, M_PI / 2), 90.0, 1e-9);
  EXPECT_EQ(grasp_eval_within_step(14.9, 10.0), 1);
  EXPECT_EQ(grasp_eval_within_step(15.0, 10.0), 0);
}

}  // namespace
