// What `grasp demo` found, as types: the experiments' records (eval/results.h, read from the
// library's documents) with what only the demo knows — its options, the training set, the
// training, the physics trial's settings, the figures and, over several seeds, the pooled
// figures. to_json below is results.json's one writer; report.cpp and figures.cpp read these
// records, never the JSON.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/paper.h"
#include "eval/results.h"

namespace cli {

namespace ev = grasp::eval;

// The simulated training set.
struct TrainingSet {
  std::vector<std::string> objects;
  uint32_t views = 0, demonstrations = 0;
  int paper_views = grasp::paper::kViews, paper_demonstrations = grasp::paper::kDemonstrations;
  std::string teacher_judge;  // "physics" or "geometric"
  // --teacher-judge physics: the demonstrations tried in MuJoCo, and those that held.
  std::optional<std::array<uint64_t, 2>> physics_filter;
  std::map<std::string, uint32_t> demonstrations_per_class;
};

// The model trained on it (grasp_model_info).
struct Training {
  double seconds = 0;
  uint32_t svm_degree = 0, support_vectors = 0;
  double svm_c = 0, svm_coef0 = 0, cv_accuracy = 0;
};

// How each executed grasp is tried in MuJoCo (grasp_physics_options).
struct PhysicsTrial {
  double approach_back_m = 0, approach_speed_m_s = 0, contact_force_n = 0, grip_force_n = 0, pad_friction = 0,
         lift_m = 0, lift_accel_m_s2 = 0, hold_s = 0, max_slip_m = 0, density_kg_m3 = 0;
  std::string hand;       // "parallel_jaw" or "barrett"
  std::string collision;  // "hull" or "decomposed"
};

// Experiment 5's three groups.
struct GraspSuccess {
  ev::GraspTrials trained, similar_novel, completely_novel;
};

// k of n pooled over seeds, with Wilson's 95 % interval.
struct PooledRate {
  uint64_t successes = 0, trials = 0;
  std::array<double, 2> interval{};
  std::optional<double> rate() const {
    return trials ? std::optional<double>(double(successes) / double(trials)) : std::nullopt;
  }
};

// One row of the table over seeds.
struct SeedRow {
  std::string experiment;
  PooledRate pooled;
  std::optional<double> paper, target;
  bool met = false;  // no target, or the interval's lower bound reaches it
  std::vector<std::optional<double>> per_seed;
};

// One object over seeds: its end-to-end grasps (with the layer that lost each failure) or its
// random placements.
struct ObjectOverSeeds {
  PooledRate pooled;
  std::optional<std::map<std::string, uint64_t>> failures_by_layer;  // grasps only
};

struct OverSeeds {
  std::vector<uint64_t> seeds;
  std::vector<SeedRow> rows;
  std::map<std::string, ObjectOverSeeds> grasps, placements;  // per object
  std::vector<double> time_ms_per_seed;
  double time_ms_mean = 0;
  std::array<double, 2> time_ms_interval{};  // percentile bootstrap over the seeds
  bool time_met = false;
};

struct DemoResults {
  bool quick = false, fit_check = true;
  bool check_weight = false;  // --check-weight: the grasp check weighs the object (rule 7)
  uint32_t prefer_centred = 0;  // --prefer-centred N (0: off)
  std::string arm, judge, objects;  // objects: "builtin" or the mesh folder
  uint64_t seed = 0;
  std::optional<PhysicsTrial> physics_trial;  // with a physics judge
  TrainingSet training_set;
  Training training;
  ev::Classification leave_one_out;
  ev::Rotation rotation;
  ev::Placements random_placements;
  ev::Novel novel_objects;
  GraspSuccess grasp_success;
  ev::Timing timing_ms;
  double seconds = 0;
  std::optional<std::vector<std::string>> figures;  // the run that drew them
  // Several seeds (this is then the first seed's run, with the pooled figures and every run).
  std::optional<OverSeeds> over_seeds;
  std::vector<DemoResults> per_seed;
};

// ---- results.json ---------------------------------------------------------------------------

inline void to_json(nlohmann::json& j, const TrainingSet& r) {
  j = {{"objects", r.objects},
       {"views", r.views},
       {"demonstrations", r.demonstrations},
       {"paper", {{"views", r.paper_views}, {"demonstrations", r.paper_demonstrations}}},
       {"teacher_judge", r.teacher_judge},
       {"demonstrations_per_class", r.demonstrations_per_class}};
  if (r.physics_filter) j["physics_filter"] = {{"trials", (*r.physics_filter)[0]}, {"held", (*r.physics_filter)[1]}};
}

inline void to_json(nlohmann::json& j, const Training& r) {
  j = {{"seconds", r.seconds},     {"svm_degree", r.svm_degree},   {"svm_c", r.svm_c},
       {"svm_coef0", r.svm_coef0}, {"cv_accuracy", r.cv_accuracy}, {"support_vectors", r.support_vectors}};
}

inline void to_json(nlohmann::json& j, const PhysicsTrial& p) {
  j = {{"approach_back_m", p.approach_back_m}, {"approach_speed_m_s", p.approach_speed_m_s},
       {"contact_force_n", p.contact_force_n}, {"grip_force_n", p.grip_force_n},
       {"pad_friction", p.pad_friction},       {"lift_m", p.lift_m},
       {"lift_accel_m_s2", p.lift_accel_m_s2}, {"hold_s", p.hold_s},
       {"max_slip_m", p.max_slip_m},           {"density_kg_m3", p.density_kg_m3},
       {"hand", p.hand},                       {"collision", p.collision}};
}

inline void to_json(nlohmann::json& j, const GraspSuccess& r) {
  j = {{"trained", r.trained}, {"similar_novel", r.similar_novel}, {"completely_novel", r.completely_novel}};
}

inline void to_json(nlohmann::json& j, const PooledRate& r) {
  const std::optional<double> rate = r.rate();
  j = {{"successes", r.successes},
       {"trials", r.trials},
       {"rate", rate ? nlohmann::json(*rate) : nlohmann::json()},
       {"interval", r.interval}};
}

inline void to_json(nlohmann::json& j, const SeedRow& r) {
  j = r.pooled;
  j["experiment"] = r.experiment;
  j["paper"] = r.paper ? nlohmann::json(*r.paper) : nlohmann::json();
  j["target"] = r.target ? nlohmann::json(*r.target) : nlohmann::json();
  j["met"] = r.met;
  nlohmann::json per_seed = nlohmann::json::array();
  for (const auto& x : r.per_seed) per_seed.push_back(x ? nlohmann::json(*x) : nlohmann::json());
  j["per_seed"] = per_seed;
}

inline void to_json(nlohmann::json& j, const ObjectOverSeeds& r) {
  j = r.pooled;
  if (r.failures_by_layer) j["failures_by_layer"] = *r.failures_by_layer;
}

inline void to_json(nlohmann::json& j, const OverSeeds& r) {
  j = {{"seeds", r.seeds},
       {"interval", "95 %: Wilson score over the trials pooled across seeds (rates); percentile bootstrap over "
                    "the seeds (time)"},
       {"rows", r.rows},
       {"per_object", {{"grasp_success", r.grasps}, {"random_placements", r.placements}}},
       {"time_ms", {{"per_seed", r.time_ms_per_seed},
                    {"mean", r.time_ms_mean},
                    {"interval", r.time_ms_interval},
                    {"target", grasp::paper::target::kTotalMs},
                    {"met", r.time_met}}}};
}

inline void to_json(nlohmann::json& j, const DemoResults& r) {
  j = {{"quick", r.quick},
       {"arm", r.arm},
       {"seed", r.seed},
       {"fit_check", r.fit_check},
       {"check_weight", r.check_weight},
       {"prefer_centred", r.prefer_centred},
       {"judge", r.judge},
       {"objects", r.objects},
       {"training_set", r.training_set},
       {"training", r.training},
       {"leave_one_out", r.leave_one_out},
       {"rotation", r.rotation},
       {"random_placements", r.random_placements},
       {"novel_objects", r.novel_objects},
       {"grasp_success", r.grasp_success},
       {"timing_ms", r.timing_ms},
       {"seconds", r.seconds}};
  if (r.physics_trial) j["physics_trial"] = *r.physics_trial;
  if (r.figures) j["figures"] = *r.figures;
  if (r.over_seeds) {
    j["seeds"] = r.over_seeds->seeds;
    j["over_seeds"] = *r.over_seeds;
    j["per_seed"] = r.per_seed;
  }
}

}  // namespace cli
