#include "eval/experiments.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "core/evaluation.h"
#include "core/paper.h"

namespace grasp::eval {

namespace {

using nlohmann::json;

// Share of errors within one view step; null when no object of the kind was in the run.
json within_step(const std::vector<double>& errors_deg, double step_deg) {
  if (errors_deg.empty()) return json();
  return json(double(count_within_step(errors_deg, step_deg)) / double(errors_deg.size()));
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Why trial `t` was not held (closed: not closed) in physics: the judge's reason, or why it was
// not tried.
std::string physics_failure(const Trial& t, bool closed) {
  const int reason = closed ? t.physics.closed : t.physics.held;
  if (reason <= 0) return !t.oriented ? "no orientation" : "unreachable";
  return closed ? t.physics.closed_name : t.physics.held_name;
}

// Why trial `t` failed the geometric check.
std::string check_failure(const Trial& t) {
  if (!t.oriented) return "no orientation";
  if (t.grasp > 0) return sim::failure_name(sim::GraspFailure(t.grasp));
  return t.ik != Status::kOk ? "unreachable" : "approach missed";
}

json agreement(const uint64_t a[2][2]) {
  return {{"both_hold", a[1][1]}, {"geometric_only", a[1][0]}, {"physics_only", a[0][1]}, {"neither", a[0][0]}};
}

}  // namespace

json leave_one_out(const Dataset& dataset, const TrainOptions& options, uint64_t seed, double view_step_deg) {
  const CrossValidation cv = cross_validate(dataset, options, seed, 0, {});
  const size_t classes = dataset.class_count();
  std::vector<std::string> names;
  for (size_t c = 0; c < classes; ++c) names.push_back(dataset.class_name(c));
  std::vector<std::vector<uint32_t>> confusion(classes, std::vector<uint32_t>(classes, 0));
  std::vector<double> rot_asym, rot_partial;
  std::map<std::string, std::vector<double>> per_class;
  for (size_t i = 0; i < cv.true_class.size(); ++i) {
    const uint32_t c = cv.true_class[i];
    ++confusion[c][cv.predicted_class[i]];
    const double e = rotation_error_deg(names[c], cv.estimated_alpha[i], cv.true_alpha[i]);
    if (e < 0) continue;
    per_class[names[c]].push_back(e);
    (symmetry_order(names[c]) == 1 ? rot_asym : rot_partial).push_back(e);
  }
  json rot_per_class = json::object();
  for (auto& [name, v] : per_class) rot_per_class[name] = v;
  const double step = view_step_deg;
  json loo = {{"accuracy", cv.accuracy()}, {"confusion", confusion}, {"classes", names},
              {"paper", paper::kLeaveOneOutAccuracy}, {"target", paper::target::kLeaveOneOutAccuracy}};
  json rotation = {{"step_deg", step},
                   {"asymmetric_within_one_step", within_step(rot_asym, step)},
                   {"partially_symmetric_within_one_step", within_step(rot_partial, step)},
                   {"counts", {{"asymmetric", {count_within_step(rot_asym, step), rot_asym.size()}},
                               {"partially_symmetric", {count_within_step(rot_partial, step), rot_partial.size()}}}},
                   {"errors_deg", rot_per_class},
                   {"paper", {{"asymmetric", paper::kRotationAsymmetric},
                              {"partially_symmetric", paper::kRotationPartiallySymmetric}}},
                   {"target", {{"asymmetric", paper::target::kRotationAsymmetric},
                               {"partially_symmetric", paper::target::kRotationPartiallySymmetric}}}};
  return {{"leave_one_out", loo}, {"rotation", rotation}};
}

json random_placements(TrialRunner& runner, const std::vector<NamedObject>& objects, int placements,
                       double view_step_deg) {
  const std::vector<std::string>& classes = runner.model().class_names;
  const size_t n_classes = classes.size();
  std::vector<std::vector<uint32_t>> confusion(objects.size(), std::vector<uint32_t>(n_classes + 1, 0));
  size_t right = 0, total = 0;
  std::vector<double> rot_asym, rot_partial;
  for (size_t o = 0; o < objects.size(); ++o) {
    for (int k = 0; k < placements; ++k) {
      const Trial t = runner.placed(objects[o].model);
      size_t got = n_classes;  // "none"
      for (size_t c = 0; c < n_classes; ++c)
        if (t.oriented && classes[c] == t.cls) got = c;
      ++confusion[o][got];
      ++total;
      if (got == n_classes || classes[got] != objects[o].name) continue;
      ++right;
      const double e = rotation_error_deg(objects[o].name, t.alpha_g, t.theta);
      if (e >= 0) (symmetry_order(objects[o].name) == 1 ? rot_asym : rot_partial).push_back(e);
    }
  }
  return {{"trials", total},
          {"redrawn_outside_stereo_view", runner.redrawn()},
          {"in_view_share", kInView},
          {"accuracy", total ? double(right) / double(total) : 0.0},
          {"confusion", confusion},
          {"rotation_asymmetric_within_one_step", within_step(rot_asym, view_step_deg)},
          {"rotation_partially_symmetric_within_one_step", within_step(rot_partial, view_step_deg)},
          {"paper", paper::kPlacementAccuracy},
          {"target", paper::target::kPlacementAccuracy}};
}

json novel_objects(TrialRunner& runner, const std::vector<NamedObject>& objects, int trials) {
  json association = json::object();
  size_t matched = 0, with_similar = 0;
  for (const NamedObject& object : objects) {
    std::map<std::string, int> counts;
    for (int k = 0; k < trials; ++k) {
      const Trial t = runner.placed(object.model);
      ++counts[t.oriented ? t.cls : "none"];
      if (!object.similar_to.empty()) {
        ++with_similar;
        matched += t.cls == object.similar_to;
      }
    }
    association[object.name] = {{"similar_to", object.similar_to}, {"taken_for", counts}};
  }
  return {{"trials_per_object", trials},
          {"association", association},
          {"similar_taken_for_their_class", with_similar ? double(matched) / double(with_similar) : 0.0},
          {"paper_association_accuracy", paper::kNovelAssociation}};
}

json grasp_trials(TrialRunner& runner, Group group, const std::vector<NamedObject>& objects, int rotations,
                  const TrialObserver& observer) {
  size_t ok = 0, total = 0;
  std::map<std::string, int> failures;
  json examples = json::array();  // every failed trial, with its message
  json per = json::object(), per_held = json::object();
  // The judge's verdicts (when it judges): successes, failures by reason, per object, and the
  // agreement with the geometric check over every trial (a trial not executed fails both).
  const bool physics = runner.judges_physics();
  size_t phys_ok = 0, phys_closed = 0;
  std::map<std::string, int> phys_failures, closed_failures;
  json phys_per = json::object(), phys_held = json::object(), closed_per = json::object(),
       disagree = json::object(), phys_examples = json::array(), phys_mass = json::object();
  uint64_t agree[2][2] = {{0, 0}, {0, 0}};         // [geometric holds][physics held]
  uint64_t agree_closed[2][2] = {{0, 0}, {0, 0}};  // [geometric holds][physics closed]
  for (size_t o = 0; o < objects.size(); ++o) {
    const std::string& name = objects[o].name;
    int obj_ok = 0, obj_phys = 0, obj_closed = 0, obj_disagree = 0;
    for (int k = 0; k < rotations; ++k) {
      const Trial t = runner.run(objects[o].model, kGraspX, kGraspY, grasp_angle(k, rotations), true);
      if (observer) observer(o, k, t);
      const bool success = t.success();
      ++total;
      ok += success;
      obj_ok += success;
      if (physics) {
        const bool held = t.physics.held == 0, closed = t.physics.closed == 0;
        phys_ok += held;
        obj_phys += held;
        phys_closed += closed;
        obj_closed += closed;
        ++agree[success][held];
        ++agree_closed[success][closed];
        obj_disagree += success != held;
        if (!closed) ++closed_failures[physics_failure(t, true)];
        if (t.physics.held >= 0) phys_mass[name] = t.physics.mass;
        if (!held) {
          const std::string why = physics_failure(t, false);
          ++phys_failures[why];
          phys_examples.push_back({{"object", name}, {"theta_deg", t.theta * 180 / M_PI}, {"class", t.cls},
                                   {"reason", why}, {"message", t.physics.message}, {"geometric_holds", success}});
        }
      }
      if (success) continue;
      const std::string why = check_failure(t);
      ++failures[why];
      // Layer 2's error, where the object was taken for its own class (a trained object).
      const double e = t.oriented && t.cls == name ? rotation_error_deg(name, t.alpha_g, t.theta) : -1;
      const json rot_error = e >= 0 ? json(e) : json(nullptr);
      const uint32_t width = runner.image_width();
      examples.push_back({{"object", name}, {"theta_deg", t.theta * 180 / M_PI}, {"class", t.cls},
                          {"alpha_g_deg", t.alpha_g * 180 / M_PI}, {"rotation_error_deg", rot_error},
                          {"reason", why}, {"message", t.failure}, {"grasp_point", t.p_g},
                          {"fit", {{"tried", t.fit_tried}, {"fits", t.fits != 0}, {"width", t.fit_width},
                                   {"yaw_deg", t.fit_yaw * 180 / M_PI}}},
                          {"pixel", {t.pixel % width, t.pixel / width}}});
    }
    per[name] = double(obj_ok) / rotations;
    per_held[name] = obj_ok;
    phys_per[name] = double(obj_phys) / rotations;
    phys_held[name] = obj_phys;
    closed_per[name] = obj_closed;
    disagree[name] = obj_disagree;
  }
  const auto share = [&](size_t k) { return total ? double(k) / double(total) : 0.0; };
  json out{{"trials", total},           {"successes", ok},           {"success", share(ok)},
           {"failures", failures},      {"failed_trials", examples}, {"per_object", per},
           {"trials_per_object", rotations}, {"per_object_successes", per_held}};
  if (physics)
    out["physics"] = {{"trials", total},
                      {"successes", phys_ok},
                      {"success", share(phys_ok)},
                      {"failures", phys_failures},
                      {"failed_trials", phys_examples},
                      {"per_object", phys_per},
                      {"per_object_successes", phys_held},
                      {"agreement", agreement(agree)},
                      // The paper's verdict: the fingers closed on the object from both sides,
                      // the object standing.
                      {"closed", {{"successes", phys_closed},
                                  {"success", share(phys_closed)},
                                  {"failures", closed_failures},
                                  {"per_object_successes", closed_per},
                                  {"agreement", agreement(agree_closed)}}},
                      {"disagreements_per_object", disagree},
                      {"mass_kg_per_object", phys_mass}};
  const double paper[] = {paper::kGraspTrained, paper::kGraspSimilarNovel, paper::kGraspCompletelyNovel};
  const double target[] = {paper::target::kGraspTrained, paper::target::kGraspSimilarNovel,
                           paper::target::kGraspCompletelyNovel};
  out["paper"] = paper[int(group)];
  out["target"] = target[int(group)];
  return out;
}

json timing(const TrialRunner& runner) {
  const Timings& t = runner.timings();
  json paper_ms;
  for (const paper::StageMs& s : paper::kTimingMs) {
    std::string key = s.stage;
    for (char& c : key) c = c == ' ' ? '_' : char(std::tolower(static_cast<unsigned char>(c)));
    paper_ms[key] = s.ms;
  }
  return {{"orients", t.total.size()},  {"preprocess", median(t.pre)}, {"classify", median(t.cls)},
          {"rotation", median(t.rot)},  {"approach", median(t.app)},   {"ik", median(t.ik)},
          {"total", median(t.total)},   {"paper", paper_ms}};
}

}  // namespace grasp::eval
