#include "core/evaluation.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/random.h"

namespace grasp {

double rotation_error(double estimate, double truth, uint32_t symmetry) {
  if (symmetry == 0) return -1;
  const double period = 2 * M_PI / symmetry;
  double e = std::abs(wrap_angle_pi(estimate - truth));
  e = std::fmod(e, period);
  return std::min(e, period - e);
}

double CrossValidation::accuracy() const {
  if (true_class.empty()) return 0;
  size_t ok = 0;
  for (size_t i = 0; i < true_class.size(); ++i) ok += true_class[i] == predicted_class[i];
  return double(ok) / double(true_class.size());
}

CrossValidation cross_validate(const Dataset& ds, const TrainOptions& options, uint64_t seed,
                               uint32_t folds, const std::function<bool(double)>& progress) {
  options.validate();
  require(!options.skip_unusable_views,
          "skip_unusable_views is for training: cross-validation judges every view (the one whose object "
          "is not found is named)");
  const size_t n = ds.view_count();
  require(n >= 2, "cross-validation needs at least two views");
  const uint32_t classes = uint32_t(ds.class_count());
  auto step = [&](double f) {
    if (progress && !progress(f)) fail(Status::kCancelled, "evaluation was cancelled by the progress callback");
  };
  const TrainingViews vd = process_views(ds, options, seed, [&](double f) { step(0.3 * f); });
  const FeatureRows rotation_rows = rotation_features(vd.features, options.grid_size);  // layer 2's input

  // Kernel parameters: chosen once on the whole set, then fixed.
  // The folds report classes and vote shares, not probabilities: no sigmoids to fit.
  SvmOptions fixed = options.svm;
  fixed.probability = false;
  if (options.svm.select && classes > 1) {
    SvmReport rep;
    SvmClassifier::train(vd.features, vd.labels, classes, fixed, seed,
                         [&](double f) { return !progress || progress(0.3 + 0.3 * f); }, &rep);
    fixed.params = rep.chosen;
  }
  fixed.select = false;

  // Fold of each view.
  std::vector<uint32_t> fold(n);
  if (folds == 0 || folds >= n) {
    folds = uint32_t(n);
    for (uint32_t i = 0; i < n; ++i) fold[i] = i;
  } else {
    require(folds >= 2, "cross-validation needs at least 2 folds");
    Rng rng(seed);
    for (uint32_t k = 0; k < classes; ++k) {
      std::vector<uint32_t> members;
      for (uint32_t s = 0; s < n; ++s)
        if (vd.labels[s] == k) members.push_back(s);
      for (size_t i = members.size(); i > 1; --i) std::swap(members[i - 1], members[rng.below(uint32_t(i))]);
      for (size_t i = 0; i < members.size(); ++i) fold[members[i]] = uint32_t(i % folds);
    }
  }

  CrossValidation cv;
  cv.folds = folds;
  cv.params = fixed.params;
  cv.true_class = vd.labels;
  cv.predicted_class.assign(n, 0);
  cv.confidence.assign(n, 0);
  cv.true_alpha.resize(n);
  cv.estimated_alpha.assign(n, 0);
  for (size_t i = 0; i < n; ++i) cv.true_alpha[i] = ds.view(i).alpha;

  std::vector<double> kernel;
  std::vector<uint32_t> votes;
  for (uint32_t f = 0; f < folds; ++f) {
    std::vector<uint32_t> train_rows, test_rows;
    for (uint32_t i = 0; i < n; ++i) (fold[i] == f ? test_rows : train_rows).push_back(i);
    if (test_rows.empty()) continue;
    // Classes absent from the training part cannot be predicted; relabel the present ones.
    std::vector<int32_t> to_local(classes, -1);
    std::vector<uint32_t> to_global;
    for (uint32_t r : train_rows)
      if (to_local[vd.labels[r]] < 0) {
        to_local[vd.labels[r]] = int32_t(to_global.size());
        to_global.push_back(vd.labels[r]);
      }
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> x(Eigen::Index(train_rows.size()), vd.features.cols());
    std::vector<uint32_t> y(train_rows.size());
    for (size_t k = 0; k < train_rows.size(); ++k) {
      x.row(Eigen::Index(k)) = vd.features.row(Eigen::Index(train_rows[k]));
      y[k] = uint32_t(to_local[vd.labels[train_rows[k]]]);
    }
    const SvmClassifier svm = SvmClassifier::train(x, y, uint32_t(to_global.size()), fixed, seed, nullptr, nullptr);
    for (uint32_t t : test_rows) {
      const SvmPrediction p = svm.predict(vd.features.row(Eigen::Index(t)).data(), kernel, votes);
      cv.predicted_class[t] = to_global[p.label];
      cv.confidence[t] = p.confidence;
      // Layer 2 among the other views of the true class that are not in this fold.
      std::vector<ShapeSignature> shapes;
      std::vector<double> alphas;
      std::vector<const float*> rows;
      for (uint32_t r : train_rows)
        if (vd.labels[r] == vd.labels[t]) {
          shapes.push_back(vd.shapes[r]);
          alphas.push_back(wrap_angle_2pi(ds.view(r).alpha - vd.bearings[r]));  // apparent rotation
          rows.push_back(rotation_rows.row(Eigen::Index(r)).data());
        }
      ClassRotationViews views;
      views.shapes = shapes.data();
      views.alphas = alphas.data();
      views.features = rows.data();
      views.count = uint32_t(shapes.size());
      views.dim = size_t(rotation_rows.cols());
      cv.estimated_alpha[t] =
          shapes.empty() ? 0.0
                         : wrap_angle_2pi(estimate_rotation(vd.shapes[t], rotation_rows.row(Eigen::Index(t)).data(), views,
                                                            options.rotation).alpha +
                                          vd.bearings[t]);
    }
    step(0.6 + 0.4 * double(f + 1) / double(folds));
  }
  return cv;
}

std::optional<Eigen::Vector3d> point_nearest_centre(const FrameRef& frame, const Eigen::Vector4d& n) {
  const double cu = 0.5 * (frame.width() - 1), cv = 0.5 * (frame.height() - 1);
  double best = -1;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (uint32_t v = 0; v < frame.height(); ++v)
    for (uint32_t u = 0; u < frame.width(); ++u) {
      const float* q = frame.point(u, v);
      if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2])) continue;
      const double h = n[0] * q[0] + n[1] * q[1] + n[2] * q[2] + n[3];
      if (h < 0.02 || h > 0.5) continue;
      const double d = (u - cu) * (u - cu) + (v - cv) * (v - cv);
      if (best >= 0 && d >= best) continue;
      best = d;
      p = Eigen::Vector3d(q[0], q[1], q[2]);
    }
  if (best < 0) return std::nullopt;
  return p;
}

Eigen::Vector3d capture_grasp_point(const FrameRef& frame, const PreprocessOptions& options, uint64_t seed) {
  thread_local PreprocessWorkspace ws;
  thread_local PreprocessResult r;
  preprocess(frame, nullptr, options, seed, ws, r);
  const std::optional<Eigen::Vector3d> centre = point_nearest_centre(frame, table_plane_in_input(r));
  if (!centre) fail(Status::kNoObject, "no object stands on the table");
  preprocess(frame, &*centre, options, seed, ws, r);
  return object_mean_in_input(r);
}

}  // namespace grasp
