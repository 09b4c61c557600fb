// The paper's leave-one-out protocol on a labelled dataset (§IV: Table 2 for classification,
// Fig. 9 for rotation), computed without retraining from scratch for every fold: views are
// preprocessed once, SVM parameters are chosen once on the whole set (as the paper tuned its
// kernel once), then each fold trains the SVM on the other views and estimates the held-out
// view's rotation among the other views of its true class.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "core/frame.h"
#include "core/model.h"
#include "core/preprocess.h"

namespace grasp {

struct CrossValidation {
  uint32_t folds = 0;                    // folds used (views, for leave-one-out)
  std::vector<uint32_t> true_class;      // per view
  std::vector<uint32_t> predicted_class; // per view, by the SVM trained without its fold
  std::vector<double> confidence;        // per view
  std::vector<double> true_alpha;        // per view, radians
  std::vector<double> estimated_alpha;   // per view: layer 2 among the other views of its class
  SvmParams params;                      // the kernel parameters every fold used
  double accuracy() const;
};

// The error of a rotation estimate about the vertical, radians in [0, π/symmetry]: turns by
// 2π/symmetry map an object of that symmetry onto itself and count as no error (symmetry 1:
// asymmetric). −1 for symmetry 0, a solid of revolution, whose rotation is not observable.
double rotation_error(double estimate, double truth, uint32_t symmetry);

// The object nearest the image centre of a frame: of the measured pixels standing 2 cm to
// 0.5 m above `table_plane` (the frame's coordinates, n·x + d with n up, as preprocessing finds
// it), the point of the one nearest the image centre (the first in row-major order of equally
// near ones). nullopt when there is none.
std::optional<Eigen::Vector3d> point_nearest_centre(const FrameRef& frame, const Eigen::Vector4d& table_plane);

// The grasp point of a real capture that names none (grasp eval --captures, Python's
// grasp.eval.real_captures): the mean of the object nearest the image centre — preprocessing
// (`options`, `seed`) finds the table, point_nearest_centre picks the object, preprocessing at
// that point isolates it. Frame coordinates. Throws Error(kNoObject) "no object stands on the
// table" when nothing does, and preprocessing's errors.
Eigen::Vector3d capture_grasp_point(const FrameRef& frame, const PreprocessOptions& options, uint64_t seed);

// folds = 0: leave-one-out; otherwise stratified k-fold (seeded). Throws as train() does;
// kCancelled when progress(fraction) returns false.
CrossValidation cross_validate(const Dataset& dataset, const TrainOptions& options, uint64_t seed,
                               uint32_t folds, const std::function<bool(double)>& progress);

}  // namespace grasp
