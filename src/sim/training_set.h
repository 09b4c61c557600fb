// The paper's training set in one call: for every object, views at `views` rotations
// (36 at 10°) rendered by the simulated stereo camera, and teacher demonstrations at every
// `demo_stride`-th view (12 at 30°), appended to a Dataset (views first, then demonstrations,
// object by object; demonstrations reference their view, DemoReference::kView).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "sim/noise.h"
#include "sim/teacher.h"

namespace grasp::sim {

struct TrainingObject {
  std::shared_ptr<const ObjectModel> model;
  std::string class_name;  // "" → model->name
};

struct TrainingSetOptions {
  uint32_t views = 36;
  uint32_t demo_stride = 3;
  Eigen::Vector2d position = Eigen::Vector2d(0.6, 0.0);  // where each object stands (base frame)
  uint64_t seed = 1;
  // Demonstrations per demonstrated view: the object's demos_per_view × demo_scale, varied
  // per view by ±25% (the paper's counts vary from 126 to 525 per view).
  double demo_scale = 1.0;
  bool noisy = true;
  NoiseParams noise;
  Camera camera = camera_preset("bumblebee2_head");
  Table table;
  ArmPlacement arm = arm_preset("wam");  // the teacher approaches from the arm's side
  Hand hand;
  // Called on the calling thread after each finished view (rendered and, where demonstrated,
  // taught) with (done, total); returning false cancels (kCancelled), leaving the dataset
  // unchanged.
  std::function<bool(uint32_t, uint32_t)> progress;
  // Threads rendering and teaching the views: 0, one per core (hardware_concurrency); 1, all
  // on the calling thread. The result does not depend on it (each view's seeds derive from
  // the seed, the object and the view alone). The teacher is most of the time: the YCB scans'
  // training set, 7 objects, takes 96 s on one thread here.
  uint32_t threads = 0;
  // The teacher's last judge of each demonstration (TeacherOptions::keep); called from the
  // generating threads at once, so it must be thread-safe.
  std::function<bool(const Scene&, const Eigen::Isometry3d&)> keep;
  // TeacherOptions::certain_load and keep_calls for each demonstrated view.
  double certain_load = kCertainLoad;
  uint32_t keep_calls = 0;
};

struct TrainingSetSummary {
  uint32_t views = 0, demonstrations = 0;
};

// The six built-in training objects.
std::vector<TrainingObject> builtin_training_objects();

// Appends the training set to `out`; on error (bad options, too many records, cancelled)
// `out` is unchanged.
TrainingSetSummary generate_training_set(Dataset& out, const std::vector<TrainingObject>& objects,
                                         const TrainingSetOptions& options);

}  // namespace grasp::sim
