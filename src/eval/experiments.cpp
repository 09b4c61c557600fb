#include "eval/experiments.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "core/evaluation.h"
#include "core/paper.h"

namespace grasp::eval {

namespace {

Count within_step(const std::vector<double>& errors_deg, double step_deg) {
  return {count_within_step(errors_deg, step_deg), errors_deg.size()};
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

// Counts one trial into `a`: the check's verdict `geometric`, the physics one `physics`.
void tally(Agreement& a, bool geometric, bool physics) {
  ++(geometric ? (physics ? a.both_hold : a.geometric_only) : (physics ? a.physics_only : a.neither));
}

}  // namespace

LeaveOneOut leave_one_out(const Dataset& dataset, const TrainOptions& options, uint64_t seed, double view_step_deg) {
  const CrossValidation cv = cross_validate(dataset, options, seed, 0, {});
  const size_t classes = dataset.class_count();
  LeaveOneOut out;
  Classification& loo = out.leave_one_out;
  for (size_t c = 0; c < classes; ++c) loo.classes.push_back(dataset.class_name(c));
  loo.confusion.assign(classes, std::vector<uint32_t>(classes, 0));
  std::vector<double> rot_asym, rot_partial;
  for (size_t i = 0; i < cv.true_class.size(); ++i) {
    const uint32_t c = cv.true_class[i];
    ++loo.confusion[c][cv.predicted_class[i]];
    const std::string& name = loo.classes[c];
    const double e = rotation_error_deg(name, cv.estimated_alpha[i], cv.true_alpha[i]);
    if (e < 0) continue;
    out.rotation.errors_deg[name].push_back(e);
    (symmetry_order(name) == 1 ? rot_asym : rot_partial).push_back(e);
  }
  loo.accuracy = cv.accuracy();
  out.rotation.step_deg = view_step_deg;
  out.rotation.asymmetric = within_step(rot_asym, view_step_deg);
  out.rotation.partially_symmetric = within_step(rot_partial, view_step_deg);
  return out;
}

Placements random_placements(TrialRunner& runner, const std::vector<NamedObject>& objects, int placements,
                             double view_step_deg) {
  const std::vector<std::string>& classes = runner.model().class_names;
  const size_t n_classes = classes.size();
  Placements out;
  out.confusion.assign(objects.size(), std::vector<uint32_t>(n_classes + 1, 0));
  size_t right = 0;
  std::vector<double> rot_asym, rot_partial;
  for (size_t o = 0; o < objects.size(); ++o) {
    for (int k = 0; k < placements; ++k) {
      const Trial t = runner.placed(objects[o].model);
      size_t got = n_classes;  // "none"
      for (size_t c = 0; c < n_classes; ++c)
        if (t.oriented && classes[c] == t.cls) got = c;
      ++out.confusion[o][got];
      ++out.trials;
      if (got == n_classes || classes[got] != objects[o].name) continue;
      ++right;
      const double e = rotation_error_deg(objects[o].name, t.alpha_g, t.theta);
      if (e >= 0) (symmetry_order(objects[o].name) == 1 ? rot_asym : rot_partial).push_back(e);
    }
  }
  out.redrawn_outside_stereo_view = runner.redrawn();
  out.in_view_share = kInView;
  out.accuracy = out.trials ? double(right) / double(out.trials) : 0.0;
  out.rotation_asymmetric = within_step(rot_asym, view_step_deg).share();
  out.rotation_partially_symmetric = within_step(rot_partial, view_step_deg).share();
  return out;
}

Novel novel_objects(TrialRunner& runner, const std::vector<NamedObject>& objects, int trials) {
  Novel out;
  out.trials_per_object = trials;
  size_t matched = 0, with_similar = 0;
  for (const NamedObject& object : objects) {
    NovelObject& mine = out.association[object.name];
    mine.similar_to = object.similar_to;
    for (int k = 0; k < trials; ++k) {
      const Trial t = runner.placed(object.model);
      ++mine.taken_for[t.oriented ? t.cls : "none"];
      if (!object.similar_to.empty()) {
        ++with_similar;
        matched += t.cls == object.similar_to;
      }
    }
  }
  out.similar_taken_for_their_class = with_similar ? double(matched) / double(with_similar) : 0.0;
  return out;
}

GraspTrials grasp_trials(TrialRunner& runner, Group group, const std::vector<NamedObject>& objects, int rotations,
                         const TrialObserver& observer) {
  GraspTrials out;
  out.for_group(group);
  out.trials_per_object = rotations;
  // The judge's verdicts (when it judges): successes, failures by reason, per object, and the
  // agreement with the geometric check over every trial (a trial not executed fails both).
  const bool physics = runner.judges_physics();
  PhysicsVerdicts phys;
  const uint32_t width = runner.image_width();
  for (size_t o = 0; o < objects.size(); ++o) {
    const std::string& name = objects[o].name;
    int obj_ok = 0, obj_phys = 0, obj_closed = 0, obj_disagree = 0;
    for (int k = 0; k < rotations; ++k) {
      const Trial t = runner.run(objects[o].model, kGraspX, kGraspY, grasp_angle(k, rotations), true);
      if (observer) observer(o, k, t);
      const bool success = t.success();
      ++out.trials;
      out.successes += success;
      obj_ok += success;
      if (physics) {
        const bool held = t.physics.held == 0, closed = t.physics.closed == 0;
        phys.successes += held;
        obj_phys += held;
        phys.closed.successes += closed;
        obj_closed += closed;
        tally(phys.agreement, success, held);
        tally(phys.closed.agreement, success, closed);
        obj_disagree += success != held;
        if (!closed) ++phys.closed.failures[physics_failure(t, true)];
        if (t.physics.held >= 0) phys.mass_kg_per_object[name] = t.physics.mass;
        if (!held) {
          const std::string why = physics_failure(t, false);
          ++phys.failures[why];
          phys.failed_trials.push_back({name, t.cls, t.theta * 180 / M_PI, why, t.physics.message, success});
        }
      }
      if (success) continue;
      FailedTrial f;
      f.object = name;
      f.class_name = t.cls;
      f.theta_deg = t.theta * 180 / M_PI;
      f.alpha_g_deg = t.alpha_g * 180 / M_PI;
      // Layer 2's error, where the object was taken for its own class (a trained object).
      const double e = t.oriented && t.cls == name ? rotation_error_deg(name, t.alpha_g, t.theta) : -1;
      if (e >= 0) f.rotation_error_deg = e;
      f.reason = check_failure(t);
      f.message = t.failure;
      std::copy(t.p_g, t.p_g + 3, f.grasp_point.begin());
      f.fit_tried = t.fit_tried;
      f.fits = t.fits != 0;
      f.fit_width = t.fit_width;
      f.fit_yaw_deg = t.fit_yaw * 180 / M_PI;
      f.pixel = {t.pixel % width, t.pixel / width};
      ++out.failures[f.reason];
      out.failed_trials.push_back(std::move(f));
    }
    out.per_object[name] = double(obj_ok) / rotations;
    out.per_object_successes[name] = obj_ok;
    phys.per_object[name] = double(obj_phys) / rotations;
    phys.per_object_successes[name] = obj_phys;
    phys.closed.per_object_successes[name] = obj_closed;
    phys.disagreements_per_object[name] = obj_disagree;
  }
  const auto share = [&](uint64_t k) { return out.trials ? double(k) / double(out.trials) : 0.0; };
  out.success = share(out.successes);
  if (physics) {
    phys.trials = out.trials;
    phys.success = share(phys.successes);
    phys.closed.success = share(phys.closed.successes);
    out.physics = std::move(phys);
  }
  return out;
}

Timing timing(const TrialRunner& runner) {
  const Timings& t = runner.timings();
  Timing out;
  for (const paper::StageMs& s : paper::kTimingMs) {
    std::string key = s.stage;
    for (char& c : key) c = c == ' ' ? '_' : char(std::tolower(static_cast<unsigned char>(c)));
    out.paper[key] = s.ms;
  }
  out.orients = t.total.size();
  out.preprocess = median(t.pre);
  out.classify = median(t.cls);
  out.rotation = median(t.rot);
  out.approach = median(t.app);
  out.ik = median(t.ik);
  out.total = median(t.total);
  return out;
}

}  // namespace grasp::eval
