// The paper's experiments that run trials (ARCHITECTURE §7: 2 random placements, 3 novel
// objects, 5 end-to-end grasp success, 6 timing), over one TrialRunner so that they share its
// generator as `grasp demo` runs them. Each returns its typed result (eval/results.h: its JSON
// form is results.json's), with the paper's figure (core/paper.h) beside the run's.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "eval/results.h"
#include "eval/trial.h"
#include "sim/object.h"

namespace grasp::eval {

// An object of an experiment: its model and name, and for a novel object the training class it
// resembles ("" for a completely novel one, and for training objects).
struct NamedObject {
  std::shared_ptr<const sim::ObjectModel> model;
  std::string name, similar_to;
};

// Experiments 1 and 4 (Table 2, Fig. 9): leave-one-out over `dataset`'s views, trained with
// `options` and `seed` (core/evaluation.h's cross_validate): each held-out view's class, and the
// rotation the others give it, scored modulo its class's symmetry (symmetry_order by class
// name) within one `view_step_deg` step.
LeaveOneOut leave_one_out(const Dataset& dataset, const TrainOptions& options, uint64_t seed,
                             double view_step_deg);

// Experiment 2: each training object `placements` times at a random placement (placed()),
// classified and turned. A trial is right when the class is the object's name; the confusion
// rows are the objects in order, its columns the model's classes and "none". `view_step_deg`:
// the training views' step, the unit of the rotation rule (count_within_step).
Placements random_placements(TrialRunner& runner, const std::vector<NamedObject>& objects, int placements,
                             double view_step_deg);

// Experiment 3: which class each novel object is taken for over `trials` random placements;
// the share of similar novel objects taken for the class they resemble.
Novel novel_objects(TrialRunner& runner, const std::vector<NamedObject>& objects, int trials);

// Called after each end-to-end trial: the object's index in the list, the trial's index k.
using TrialObserver = std::function<void(size_t object, int k, const Trial& trial)>;

// Experiment 5 for one group of objects: each at (kGraspX, kGraspY) turned to `rotations`
// angles (grasp_angle), oriented with IK, executed and checked — and judged in physics when
// the runner has a judge: success rates, failures by reason, every failed trial, per object;
// with a judge both its verdicts (held, and closed: the paper's), and the agreement of the
// check with each; the paper's figure and the target for `group`.
GraspTrials grasp_trials(TrialRunner& runner, Group group, const std::vector<NamedObject>& objects, int rotations,
                         const TrialObserver& observer = {});

// Experiment 6: the median stage times (ms) of every orient the runner ran, beside the paper's
// (core/paper.h kTimingMs, keyed "outlier_removal", ...).
Timing timing(const TrialRunner& runner);

}  // namespace grasp::eval
