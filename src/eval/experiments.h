// The paper's experiments that run trials (ARCHITECTURE §7: 2 random placements, 3 novel
// objects, 5 end-to-end grasp success, 6 timing), over one TrialRunner so that they share its
// generator as `grasp demo` runs them. Each returns its results document — the one writer of
// the keys results.json holds for it, with the paper's figure (core/paper.h) beside the run's.
#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "eval/trial.h"
#include "sim/object.h"

namespace grasp::eval {

// An object of an experiment: its model and name, and for a novel object the training class it
// resembles ("" for a completely novel one, and for training objects).
struct NamedObject {
  std::shared_ptr<const sim::ObjectModel> model;
  std::string name, similar_to;
};

// Experiment 2: each training object `placements` times at a random placement (placed()),
// classified and turned. A trial is right when the class is the object's name; the confusion
// rows are the objects in order, its columns the model's classes and "none". `view_step_deg`:
// the training views' step, the unit of the rotation rule (count_within_step).
nlohmann::json random_placements(TrialRunner& runner, const std::vector<NamedObject>& objects, int placements,
                                 double view_step_deg);

// Experiment 3: which class each novel object is taken for over `trials` random placements;
// the share of similar novel objects taken for the class they resemble.
nlohmann::json novel_objects(TrialRunner& runner, const std::vector<NamedObject>& objects, int trials);

// Called after each end-to-end trial: the object's index in the list, the trial's index k.
using TrialObserver = std::function<void(size_t object, int k, const Trial& trial)>;

// Experiment 5 for one group of objects: each at (kGraspX, kGraspY) turned to `rotations`
// angles (grasp_angle), oriented with IK, executed and checked — and judged in physics when
// the runner has a judge: success rates, failures by reason, every failed trial, per object;
// with a judge both its verdicts (held, and closed: the paper's), and the agreement of the
// check with each.
nlohmann::json grasp_trials(TrialRunner& runner, const std::vector<NamedObject>& objects, int rotations,
                            const TrialObserver& observer = {});

// Experiment 6: the median stage times (ms) of every orient the runner ran, beside the paper's
// (core/paper.h kTimingMs, keyed "outlier_removal", ...).
nlohmann::json timing(const TrialRunner& runner);

}  // namespace grasp::eval
