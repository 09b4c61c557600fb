// The results of the paper's experiments as types, and their one JSON form.
//
// Each experiment of eval/experiments.h and eval/real_captures.h returns one of these records;
// the C ABI (include/grasp/eval.h) hands it out as its JSON document, Python receives that
// document as a dict, and `grasp demo` reads the documents back into these records to build
// its report. The keys of results.json are written and read here and nowhere else: to_json and
// from_json below are the contract, in one place. Header-only (nlohmann's ADL hooks), so that
// the tool, written against the C ABI, shares the types without linking the library's
// internals.
//
// Shares are fractions in [0, 1]; a share that has no trials (no object of that kind was in
// the run) is std::nullopt and null in JSON. Angles are degrees, times milliseconds, masses
// kilograms. Each record carries the paper's figure and the project's target from
// core/paper.h, so that a document read alone says what it is compared with.
//
// from_json throws nlohmann::json::exception (out_of_range, type_error) on a document of
// another shape; the readers of documents turn that into their own error.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/paper.h"

namespace grasp::eval {

using Confusion = std::vector<std::vector<uint32_t>>;
using Counts = std::map<std::string, int>;  // by name: an object's, a class's or a reason's

// k of n trials.
struct Count {
  uint64_t k = 0, n = 0;
  std::optional<double> share() const { return n ? std::optional<double>(double(k) / double(n)) : std::nullopt; }
};

// ---- experiments 1 and 4: leave-one-out over the training views -----------------------------

// Each held-out view classified by a model trained on the others (paper Table 2).
struct Classification {
  double accuracy = 0;
  Confusion confusion;               // rows: true class, columns: predicted, both in `classes`' order
  std::vector<std::string> classes;  // the dataset's
  double paper = paper::kLeaveOneOutAccuracy, target = paper::target::kLeaveOneOutAccuracy;
};

// The rotation the other views give each held-out view (paper Fig. 9), its error modulo the
// class's symmetry; solids of revolution are left out.
struct Rotation {
  double step_deg = 0;                // one view step: the unit of "within one step" (1.5 steps)
  Count asymmetric, partially_symmetric;  // errors within one step, of all errors of the kind
  std::map<std::string, std::vector<double>> errors_deg;  // per class
  double paper_asymmetric = paper::kRotationAsymmetric;
  double paper_partially_symmetric = paper::kRotationPartiallySymmetric;
  double target_asymmetric = paper::target::kRotationAsymmetric;
  double target_partially_symmetric = paper::target::kRotationPartiallySymmetric;
};

struct LeaveOneOut {
  Classification leave_one_out;
  Rotation rotation;
};

// ---- experiment 2: random placements of the trained objects (paper Table 3) ----------------

struct Placements {
  uint64_t trials = 0;
  uint64_t redrawn_outside_stereo_view = 0;  // draws with fewer than in_view_share measured
  double in_view_share = 0;
  double accuracy = 0;
  Confusion confusion;  // rows: the objects in order; columns: the model's classes, then "none"
  // Correctly classified placements whose rotation is within one step.
  std::optional<double> rotation_asymmetric, rotation_partially_symmetric;
  double paper = paper::kPlacementAccuracy, target = paper::target::kPlacementAccuracy;
};

// ---- experiment 3: novel objects (paper Table 4) -------------------------------------------

struct NovelObject {
  std::string similar_to;  // the training class it resembles; "" for a completely novel object
  Counts taken_for;        // class (or "none") -> trials
};

struct Novel {
  int trials_per_object = 0;
  std::map<std::string, NovelObject> association;
  double similar_taken_for_their_class = 0;  // of the trials of objects with a similar class
  double paper = paper::kNovelAssociation;
};

// ---- experiment 5: end-to-end grasps (paper §5.4) ------------------------------------------

// A trial the geometric check failed.
struct FailedTrial {
  std::string object, class_name;  // the object, the class orient took it for
  double theta_deg = 0, alpha_g_deg = 0;
  std::optional<double> rotation_error_deg;  // layer 2's, when taken for its own class
  std::string reason, message;               // the check's reason name, and its words
  std::array<double, 3> grasp_point{};       // p_g, base frame (m)
  uint32_t fit_tried = 0;                    // layer 3's fit check: demonstrations tried,
  bool fits = false;                         // whether one fitted, its width (m) and yaw
  double fit_width = 0, fit_yaw_deg = 0;
  std::array<uint32_t, 2> pixel{};           // p_g's pixel (u, v)
};

// A trial MuJoCo did not hold.
struct PhysicsFailedTrial {
  std::string object, class_name;
  double theta_deg = 0;
  std::string reason, message;
  bool geometric_holds = false;  // what the check said of the same trial
};

// How often the check and a physics verdict say the same, over every trial.
struct Agreement {
  uint64_t both_hold = 0, geometric_only = 0, physics_only = 0, neither = 0;
  uint64_t agree() const { return both_hold + neither; }
  uint64_t trials() const { return both_hold + geometric_only + physics_only + neither; }
};

// A trial run again in MuJoCo and recorded by `grasp demo` (its files in the report's trials/).
struct RecordedTrial {
  std::string png, json;
  bool held = false;
  std::string reason;
  double theta_deg = 0;
};

// The paper's verdict in physics: the fingers closed on the object from both sides, the object
// standing.
struct ClosedVerdict {
  uint64_t successes = 0;
  double success = 0;
  Counts failures, per_object_successes;
  Agreement agreement;
};

// MuJoCo's verdicts (include/grasp/physics.h): held (lifted and held) and closed.
struct PhysicsVerdicts {
  uint64_t trials = 0, successes = 0;  // held
  double success = 0;
  Counts failures;
  std::vector<PhysicsFailedTrial> failed_trials;
  std::map<std::string, double> per_object;  // share held
  Counts per_object_successes;
  Agreement agreement;  // with held
  ClosedVerdict closed;
  Counts disagreements_per_object;  // trials where the check and held differ
  std::map<std::string, double> mass_kg_per_object;
  // Filled by the caller that records trials (grasp demo), by object; absent otherwise.
  std::optional<std::map<std::string, std::vector<RecordedTrial>>> recorded;
};

// The paper's three groups of objects in experiment 5.
enum class Group { kTrained = 0, kSimilarNovel = 1, kCompletelyNovel = 2 };

struct GraspTrials {
  uint64_t trials = 0, successes = 0;  // by the geometric check
  double success = 0;
  Counts failures;  // by reason
  std::vector<FailedTrial> failed_trials;
  std::map<std::string, double> per_object;  // share
  int trials_per_object = 0;
  Counts per_object_successes;
  std::optional<PhysicsVerdicts> physics;  // when the runner had a physics judge
  double paper = 0, target = 0;            // the group's (for_group)

  // The paper's figure and the target of `group`.
  void for_group(Group group) {
    const double p[] = {paper::kGraspTrained, paper::kGraspSimilarNovel, paper::kGraspCompletelyNovel};
    const double t[] = {paper::target::kGraspTrained, paper::target::kGraspSimilarNovel,
                        paper::target::kGraspCompletelyNovel};
    paper = p[int(group)];
    target = t[int(group)];
  }
};

// ---- experiment 6: time per grasp (paper Table 5) ------------------------------------------

// Median stage times (ms) of every orient of a run.
struct Timing {
  uint64_t orients = 0;
  double preprocess = 0, classify = 0, rotation = 0, approach = 0, ik = 0, total = 0;
  std::map<std::string, double> paper;  // paper::kTimingMs keyed "outlier_removal", ...
};

// ---- real captures: a model judged on labelled captures ------------------------------------

struct CaptureResult {
  enum class Outcome { kOriented, kUnknown, kFailed };
  std::string capture, label;
  bool trained = false;  // the label is one of the model's classes
  Outcome outcome = Outcome::kOriented;
  std::string predicted;                  // kOriented: the class
  double confidence = 0, class_probability = 0, time_ms = 0;
  bool truncated = false;
  std::optional<std::string> camera_mismatch;  // kOriented: the capture's camera is far from training's
  std::string why;                             // kUnknown / kFailed: the library's message
};

struct RealCaptures {
  std::string captures_folder;
  std::vector<std::string> classes, rows;  // rows: the classes, then untrained labels
  Confusion confusion;                     // rows × (classes, unknown, failed)
  uint64_t judged = 0, correct = 0, failed = 0;
  double min_class_probability = 0;
  std::optional<double> accuracy;  // correct / judged
  std::vector<CaptureResult> captures;
  std::vector<std::string> unlabelled;
};

// ---- JSON -----------------------------------------------------------------------------------
// A record whose keys are its members' names is converted by nlohmann's macro (from_json reads
// each key with at(): a missing one throws); the others, whose keys differ or that hold
// optional parts, by hand.

namespace json_detail {
using nlohmann::json;
template <class T>
json optional(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}
template <class T>
std::optional<T> optional_at(const json& j, const char* key) {
  const json& v = j.at(key);
  return v.is_null() ? std::nullopt : std::optional<T>(v.get<T>());
}
inline json count_pair(const Count& c) { return json::array({c.k, c.n}); }
inline Count count_pair(const json& j) { return {j.at(0).get<uint64_t>(), j.at(1).get<uint64_t>()}; }
}  // namespace json_detail

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Classification, accuracy, confusion, classes, paper, target)

inline void to_json(nlohmann::json& j, const Rotation& r) {
  using namespace json_detail;
  j = {{"step_deg", r.step_deg},
       {"asymmetric_within_one_step", optional(r.asymmetric.share())},
       {"partially_symmetric_within_one_step", optional(r.partially_symmetric.share())},
       {"counts", {{"asymmetric", count_pair(r.asymmetric)}, {"partially_symmetric", count_pair(r.partially_symmetric)}}},
       {"errors_deg", r.errors_deg},
       {"paper", {{"asymmetric", r.paper_asymmetric}, {"partially_symmetric", r.paper_partially_symmetric}}},
       {"target", {{"asymmetric", r.target_asymmetric}, {"partially_symmetric", r.target_partially_symmetric}}}};
}
inline void from_json(const nlohmann::json& j, Rotation& r) {
  using namespace json_detail;
  j.at("step_deg").get_to(r.step_deg);
  r.asymmetric = count_pair(j.at("counts").at("asymmetric"));
  r.partially_symmetric = count_pair(j.at("counts").at("partially_symmetric"));
  j.at("errors_deg").get_to(r.errors_deg);
  j.at("paper").at("asymmetric").get_to(r.paper_asymmetric);
  j.at("paper").at("partially_symmetric").get_to(r.paper_partially_symmetric);
  j.at("target").at("asymmetric").get_to(r.target_asymmetric);
  j.at("target").at("partially_symmetric").get_to(r.target_partially_symmetric);
}

inline void to_json(nlohmann::json& j, const LeaveOneOut& r) { j = {{"leave_one_out", r.leave_one_out}, {"rotation", r.rotation}}; }
inline void from_json(const nlohmann::json& j, LeaveOneOut& r) {
  j.at("leave_one_out").get_to(r.leave_one_out);
  j.at("rotation").get_to(r.rotation);
}

inline void to_json(nlohmann::json& j, const Placements& r) {
  using namespace json_detail;
  j = {{"trials", r.trials},
       {"redrawn_outside_stereo_view", r.redrawn_outside_stereo_view},
       {"in_view_share", r.in_view_share},
       {"accuracy", r.accuracy},
       {"confusion", r.confusion},
       {"rotation_asymmetric_within_one_step", optional(r.rotation_asymmetric)},
       {"rotation_partially_symmetric_within_one_step", optional(r.rotation_partially_symmetric)},
       {"paper", r.paper},
       {"target", r.target}};
}
inline void from_json(const nlohmann::json& j, Placements& r) {
  using namespace json_detail;
  j.at("trials").get_to(r.trials);
  j.at("redrawn_outside_stereo_view").get_to(r.redrawn_outside_stereo_view);
  j.at("in_view_share").get_to(r.in_view_share);
  j.at("accuracy").get_to(r.accuracy);
  j.at("confusion").get_to(r.confusion);
  r.rotation_asymmetric = optional_at<double>(j, "rotation_asymmetric_within_one_step");
  r.rotation_partially_symmetric = optional_at<double>(j, "rotation_partially_symmetric_within_one_step");
  j.at("paper").get_to(r.paper);
  j.at("target").get_to(r.target);
}

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(NovelObject, similar_to, taken_for)

inline void to_json(nlohmann::json& j, const Novel& r) {
  j = {{"trials_per_object", r.trials_per_object},
       {"association", r.association},
       {"similar_taken_for_their_class", r.similar_taken_for_their_class},
       {"paper_association_accuracy", r.paper}};
}
inline void from_json(const nlohmann::json& j, Novel& r) {
  j.at("trials_per_object").get_to(r.trials_per_object);
  j.at("association").get_to(r.association);
  j.at("similar_taken_for_their_class").get_to(r.similar_taken_for_their_class);
  j.at("paper_association_accuracy").get_to(r.paper);
}

inline void to_json(nlohmann::json& j, const FailedTrial& r) {
  using namespace json_detail;
  j = {{"object", r.object},
       {"theta_deg", r.theta_deg},
       {"class", r.class_name},
       {"alpha_g_deg", r.alpha_g_deg},
       {"rotation_error_deg", optional(r.rotation_error_deg)},
       {"reason", r.reason},
       {"message", r.message},
       {"grasp_point", r.grasp_point},
       {"fit", {{"tried", r.fit_tried}, {"fits", r.fits}, {"width", r.fit_width}, {"yaw_deg", r.fit_yaw_deg}}},
       {"pixel", r.pixel}};
}
inline void from_json(const nlohmann::json& j, FailedTrial& r) {
  using namespace json_detail;
  j.at("object").get_to(r.object);
  j.at("theta_deg").get_to(r.theta_deg);
  j.at("class").get_to(r.class_name);
  j.at("alpha_g_deg").get_to(r.alpha_g_deg);
  r.rotation_error_deg = optional_at<double>(j, "rotation_error_deg");
  j.at("reason").get_to(r.reason);
  j.at("message").get_to(r.message);
  j.at("grasp_point").get_to(r.grasp_point);
  const nlohmann::json& fit = j.at("fit");
  fit.at("tried").get_to(r.fit_tried);
  fit.at("fits").get_to(r.fits);
  fit.at("width").get_to(r.fit_width);
  fit.at("yaw_deg").get_to(r.fit_yaw_deg);
  j.at("pixel").get_to(r.pixel);
}

inline void to_json(nlohmann::json& j, const PhysicsFailedTrial& r) {
  j = {{"object", r.object}, {"theta_deg", r.theta_deg}, {"class", r.class_name},
       {"reason", r.reason}, {"message", r.message},     {"geometric_holds", r.geometric_holds}};
}
inline void from_json(const nlohmann::json& j, PhysicsFailedTrial& r) {
  j.at("object").get_to(r.object);
  j.at("theta_deg").get_to(r.theta_deg);
  j.at("class").get_to(r.class_name);
  j.at("reason").get_to(r.reason);
  j.at("message").get_to(r.message);
  j.at("geometric_holds").get_to(r.geometric_holds);
}

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Agreement, both_hold, geometric_only, physics_only, neither)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RecordedTrial, png, json, held, reason, theta_deg)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ClosedVerdict, successes, success, failures, per_object_successes, agreement)

inline void to_json(nlohmann::json& j, const PhysicsVerdicts& r) {
  j = {{"trials", r.trials},
       {"successes", r.successes},
       {"success", r.success},
       {"failures", r.failures},
       {"failed_trials", r.failed_trials},
       {"per_object", r.per_object},
       {"per_object_successes", r.per_object_successes},
       {"agreement", r.agreement},
       {"closed", r.closed},
       {"disagreements_per_object", r.disagreements_per_object},
       {"mass_kg_per_object", r.mass_kg_per_object}};
  if (r.recorded) j["recorded"] = *r.recorded;
}
inline void from_json(const nlohmann::json& j, PhysicsVerdicts& r) {
  j.at("trials").get_to(r.trials);
  j.at("successes").get_to(r.successes);
  j.at("success").get_to(r.success);
  j.at("failures").get_to(r.failures);
  j.at("failed_trials").get_to(r.failed_trials);
  j.at("per_object").get_to(r.per_object);
  j.at("per_object_successes").get_to(r.per_object_successes);
  j.at("agreement").get_to(r.agreement);
  j.at("closed").get_to(r.closed);
  j.at("disagreements_per_object").get_to(r.disagreements_per_object);
  j.at("mass_kg_per_object").get_to(r.mass_kg_per_object);
  r.recorded.reset();
  if (j.contains("recorded")) r.recorded = j.at("recorded").get<std::map<std::string, std::vector<RecordedTrial>>>();
}

inline void to_json(nlohmann::json& j, const GraspTrials& r) {
  j = {{"trials", r.trials},
       {"successes", r.successes},
       {"success", r.success},
       {"failures", r.failures},
       {"failed_trials", r.failed_trials},
       {"per_object", r.per_object},
       {"trials_per_object", r.trials_per_object},
       {"per_object_successes", r.per_object_successes},
       {"paper", r.paper},
       {"target", r.target}};
  if (r.physics) j["physics"] = *r.physics;
}
inline void from_json(const nlohmann::json& j, GraspTrials& r) {
  j.at("trials").get_to(r.trials);
  j.at("successes").get_to(r.successes);
  j.at("success").get_to(r.success);
  j.at("failures").get_to(r.failures);
  j.at("failed_trials").get_to(r.failed_trials);
  j.at("per_object").get_to(r.per_object);
  j.at("trials_per_object").get_to(r.trials_per_object);
  j.at("per_object_successes").get_to(r.per_object_successes);
  j.at("paper").get_to(r.paper);
  j.at("target").get_to(r.target);
  r.physics.reset();
  if (j.contains("physics")) r.physics = j.at("physics").get<PhysicsVerdicts>();
}

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Timing, orients, preprocess, classify, rotation, approach, ik, total, paper)

inline void to_json(nlohmann::json& j, const CaptureResult& r) {
  j = {{"capture", r.capture}, {"label", r.label}, {"trained", r.trained}};
  switch (r.outcome) {
    case CaptureResult::Outcome::kOriented:
      j["predicted"] = r.predicted;
      j["confidence"] = r.confidence;
      j["class_probability"] = r.class_probability;
      j["time_ms"] = r.time_ms;
      j["truncated"] = r.truncated;
      if (r.camera_mismatch) j["camera_mismatch"] = *r.camera_mismatch;
      break;
    case CaptureResult::Outcome::kUnknown:
      j["predicted"] = nullptr;
      j["unknown"] = r.why;
      break;
    case CaptureResult::Outcome::kFailed:
      j["error"] = r.why;
      break;
  }
}
inline void from_json(const nlohmann::json& j, CaptureResult& r) {
  using Outcome = CaptureResult::Outcome;
  r = CaptureResult{};
  j.at("capture").get_to(r.capture);
  j.at("label").get_to(r.label);
  j.at("trained").get_to(r.trained);
  if (j.contains("error")) {
    r.outcome = Outcome::kFailed;
    j.at("error").get_to(r.why);
  } else if (j.contains("unknown")) {
    r.outcome = Outcome::kUnknown;
    j.at("unknown").get_to(r.why);
  } else {
    r.outcome = Outcome::kOriented;
    j.at("predicted").get_to(r.predicted);
    j.at("confidence").get_to(r.confidence);
    j.at("class_probability").get_to(r.class_probability);
    j.at("time_ms").get_to(r.time_ms);
    j.at("truncated").get_to(r.truncated);
    if (j.contains("camera_mismatch")) r.camera_mismatch = j.at("camera_mismatch").get<std::string>();
  }
}

inline void to_json(nlohmann::json& j, const RealCaptures& r) {
  using namespace json_detail;
  j = {{"protocol", "captures"},
       {"captures_folder", r.captures_folder},
       {"classes", r.classes},
       {"rows", r.rows},
       {"confusion", r.confusion},
       {"judged", r.judged},
       {"correct", r.correct},
       {"failed", r.failed},
       {"min_class_probability", r.min_class_probability},
       {"accuracy", optional(r.accuracy)},
       {"captures", r.captures},
       {"unlabelled", r.unlabelled}};
}
inline void from_json(const nlohmann::json& j, RealCaptures& r) {
  using namespace json_detail;
  if (j.at("protocol") != "captures") throw nlohmann::json::other_error::create(501, "not a captures document", &j);
  j.at("captures_folder").get_to(r.captures_folder);
  j.at("classes").get_to(r.classes);
  j.at("rows").get_to(r.rows);
  j.at("confusion").get_to(r.confusion);
  j.at("judged").get_to(r.judged);
  j.at("correct").get_to(r.correct);
  j.at("failed").get_to(r.failed);
  j.at("min_class_probability").get_to(r.min_class_probability);
  r.accuracy = optional_at<double>(j, "accuracy");
  j.at("captures").get_to(r.captures);
  j.at("unlabelled").get_to(r.unlabelled);
}

}  // namespace grasp::eval
