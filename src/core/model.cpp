#include "core/model.h"

#include <cstdio>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "core/error.h"

namespace grasp {

namespace {

uint64_t now_ns() {
  return uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::steady_clock::now().time_since_epoch())
                      .count());
}

std::string describe_view(const Dataset& ds, size_t i) {
  const ViewRecord& v = ds.view(i);
  return "view " + std::to_string(i) + " (class \"" + ds.class_name(v.class_id) + "\", α " +
         std::to_string(v.alpha * 180 / M_PI) + "°)";
}

}  // namespace

TrainingViews process_views(const Dataset& ds, const TrainOptions& options, uint64_t seed,
                       const std::function<void(double)>& progress) {
  const size_t n = ds.view_count(), dim = options.feature_length();
  TrainingViews vd;
  vd.features.resize(Eigen::Index(n), Eigen::Index(dim));
  vd.shapes.resize(n);
  vd.bearings.resize(n);
  vd.means.resize(n);
  vd.labels.resize(n);
  PreprocessWorkspace pws;
  PreprocessResult obj;
  CanonicalView view;
  std::vector<uint32_t> counts;
  size_t kept = 0;
  for (size_t i = 0; i < n; ++i) {
    const ViewRecord& v = ds.view(i);
    const FrameRef fv = v.frame.view();
    try {
      preprocess(fv, nullptr, options.preprocess, seed + i, pws, obj);
    } catch (const Error& e) {
      if (!(options.skip_unusable_views && e.status() == Status::kNoObject))
        fail(e.status(), describe_view(ds, i) + ": " + e.what());
      vd.skipped.push_back({uint32_t(i), describe_view(ds, i) + ": " + e.what()});
      if (progress) progress(double(i + 1) / double(n));
      continue;
    }
    object_view(fv, obj, view);
    object_feature(view, obj.height, options.grid_size, options.size_weight,
                   vd.features.row(Eigen::Index(kept)).data(), counts);
    vd.shapes[kept] = shape_signature(view, options.rotation.normalize_moments);
    vd.bearings[kept] = view.bearing;
    vd.means[kept] = obj.mean;
    vd.labels[kept] = v.class_id;
    vd.dataset_index.push_back(uint32_t(i));
    ++kept;
    if (progress) progress(double(i + 1) / double(n));
  }
  if (kept < n) {
    vd.features.conservativeResize(Eigen::Index(kept), Eigen::NoChange);
    vd.shapes.resize(kept);
    vd.bearings.resize(kept);
    vd.means.resize(kept);
    vd.labels.resize(kept);
  }
  return vd;
}

ClassRotationViews Model::rotation_views(uint32_t c) const {
  ClassRotationViews v;
  const uint32_t begin = class_view_begin[c];
  v.shapes = view_shapes.data() + begin;
  v.alphas = view_apparent.data() + begin;
  v.features = view_feature_rows.data() + begin;
  v.count = class_view_begin[c + 1] - begin;
  v.dim = size_t(view_rotation_features.cols());
  return v;
}

void Model::index_views() {
  view_rotation_features = rotation_features(view_features, options.grid_size);
  view_feature_rows.resize(size_t(view_rotation_features.rows()));
  for (Eigen::Index i = 0; i < view_rotation_features.rows(); ++i)
    view_feature_rows[size_t(i)] = view_rotation_features.row(i).data();
  view_apparent.resize(view_alphas.size());
  for (size_t i = 0; i < view_alphas.size(); ++i) view_apparent[i] = wrap_angle_2pi(view_alphas[i] - view_bearings[i]);
}

void TrainOptions::validate() const {
  preprocess.validate();
  require(grid_size >= 2 && grid_size <= kMaxGridSize,
          "grid_size must be in 2.." + std::to_string(kMaxGridSize));
  svm.validate();
  rotation.validate();
  require(std::isfinite(view_match_tolerance) && view_match_tolerance > 0 && view_match_tolerance < M_PI,
          "view_match_tolerance must be in (0, π) radians");
  require(std::isfinite(size_weight) && size_weight >= 0 && size_weight <= 1e6,
          "size_weight must be in [0, 1e6] (0: the paper's feature)");
}

CameraGeometry training_camera(const Dataset& ds, const PreprocessOptions& options, uint64_t seed) {
  if (ds.camera().source != CameraSource::kNone) return ds.camera();
  constexpr size_t kMaxMeasured = 8;
  std::vector<bool> seen(ds.class_count(), false);
  std::vector<CameraGeometry> measured;
  for (size_t i = 0; i < ds.view_count() && measured.size() < kMaxMeasured; ++i) {
    const ViewRecord& v = ds.view(i);
    if (seen[v.class_id]) continue;
    seen[v.class_id] = true;
    try {
      measured.push_back(recorded_part(measure_camera(v.frame.view(), nullptr, options, seed)));
    } catch (const Error&) {
      // A view whose camera cannot be measured (e.g. one assembled from several cameras)
      // says nothing about the camera; the others decide.
    }
  }
  if (measured.empty()) return CameraGeometry();
  std::sort(measured.begin(), measured.end(), [](const CameraGeometry& a, const CameraGeometry& b) {
    return a.height_above_table < b.height_above_table;
  });
  return measured[measured.size() / 2];
}

std::shared_ptr<const Model> train(const Dataset& ds, const TrainOptions& options, uint64_t seed,
                                   const TrainProgress& progress, TrainReport* report_out) {
  options.validate();
  require(ds.view_count() > 0, "the dataset has no views");
  const uint32_t classes = uint32_t(ds.class_count());
  const uint64_t bound = model_bytes_bound(classes, ds.view_count(), ds.demonstration_count(), options.grid_size);
  if (bound > kMaxModelBytes)
    fail(Status::kInvalidArgument,
         "a model of " + std::to_string(classes) + " classes, " + std::to_string(ds.view_count()) + " views and " +
             std::to_string(ds.demonstration_count()) + " demonstrations at grid_size " +
             std::to_string(options.grid_size) + " could reach " + std::to_string(bound >> 20) +
             " MiB, more than GRASP_MAX_MODEL_BYTES (" + std::to_string(kMaxModelBytes >> 20) +
             " MiB): use fewer views or a smaller grid_size");
  {
    std::vector<uint32_t> views_per_class(classes, 0), demos_per_class(classes, 0);
    for (const ViewRecord& v : ds.views()) ++views_per_class[v.class_id];
    for (const Demonstration& d : ds.demonstrations()) ++demos_per_class[d.class_id];
    for (uint32_t c = 0; c < classes; ++c) {
      require(views_per_class[c] > 0, "class \"" + ds.class_name(c) + "\" has demonstrations but no views");
      require(demos_per_class[c] > 0, "class \"" + ds.class_name(c) + "\" has views but no demonstrations");
    }
  }
  auto report = [&](TrainStage stage, double fraction) {
    if (progress && !progress(stage, fraction))
      fail(Status::kCancelled, "training was cancelled by the progress callback");
  };

  auto model = std::make_shared<Model>();
  model->options = options;
  model->seed = seed;
  for (uint32_t c = 0; c < classes; ++c) model->class_names.push_back(ds.class_name(c));
  model->training_camera = training_camera(ds, options.preprocess, seed);
  TrainReport rep;
  rep.classes = classes;

  // Views: preprocess, feature, shape signature, cloud mean (the usable ones, with
  // skip_unusable_views).
  uint64_t t0 = now_ns();
  TrainingViews vd = process_views(ds, options, seed, [&](double f) { report(TrainStage::kViews, 0.3 * f); });
  const size_t n = vd.dataset_index.size();
  const auto& features = vd.features;
  const auto& shapes = vd.shapes;
  const auto& means = vd.means;
  const auto& labels = vd.labels;
  rep.ns_views = now_ns() - t0;
  rep.views = uint32_t(n);
  rep.skipped_views = vd.skipped;
  std::vector<uint32_t> views_per_class(classes, 0);
  for (uint32_t label : labels) ++views_per_class[label];
  for (uint32_t c = 0; c < classes; ++c)
    if (views_per_class[c] == 0) {
      std::string first;
      for (const SkippedView& s : vd.skipped)
        if (ds.view(s.view).class_id == c && first.empty()) first = s.reason;
      fail(Status::kNoObject, "class \"" + ds.class_name(c) + "\" has no usable view: every one was left out (" + first + ")");
    }

  // Layer 1.
  t0 = now_ns();
  model->classifier = SvmClassifier::train(
      features, labels, classes, options.svm, seed,
      [&](double f) { return !progress || progress(TrainStage::kClassifier, 0.3 + 0.65 * f); },
      &rep.svm);
  rep.ns_classifier = now_ns() - t0;

  // Layer 2: signatures grouped by class, in dataset order within a class.
  model->class_view_begin.assign(classes + 1, 0);
  for (uint32_t c = 0; c < classes; ++c)
    model->class_view_begin[c + 1] = model->class_view_begin[c] + views_per_class[c];
  model->view_shapes.resize(n);
  model->view_alphas.resize(n);
  model->view_bearings.resize(n);
  model->view_dataset_index.resize(n);
  model->view_features.resize(features.rows(), features.cols());
  std::vector<uint32_t> fill(model->class_view_begin.begin(), model->class_view_begin.end() - 1);
  for (size_t i = 0; i < n; ++i) {
    const uint32_t slot = fill[labels[i]]++;
    model->view_shapes[slot] = shapes[i];
    model->view_alphas[slot] = ds.view(vd.dataset_index[i]).alpha;
    model->view_bearings[slot] = vd.bearings[i];
    model->view_dataset_index[slot] = vd.dataset_index[i];
    model->view_features.row(slot) = features.row(Eigen::Index(i));
  }
  model->index_views();

  // Layer 3: demonstrations relative to their object's cloud mean.
  t0 = now_ns();
  std::vector<ApproachRecord> records;
  records.reserve(ds.demonstration_count());
  auto at_alpha = [&](uint32_t view, const Demonstration& d) {
    return ds.view(view).class_id == d.class_id &&
           std::abs(wrap_angle_pi(ds.view(view).alpha - d.alpha)) <= options.view_match_tolerance;
  };
  std::vector<uint32_t> demos_per_class(classes, 0);
  for (size_t k = 0; k < ds.demonstration_count(); ++k) {
    const Demonstration& d = ds.demonstration(k);
    Eigen::Vector3d mean = d.object_mean;
    if (d.reference == DemoReference::kView) {
      long match = -1;
      for (size_t i = 0; i < n && match < 0; ++i)
        if (at_alpha(vd.dataset_index[i], d)) match = long(i);
      if (match < 0 && std::any_of(vd.skipped.begin(), vd.skipped.end(),
                                   [&](const SkippedView& s) { return at_alpha(s.view, d); })) {
        ++rep.skipped_demonstrations;  // its view was left out
        continue;
      }
      require(match >= 0, "demonstration " + std::to_string(k) + " (class \"" +
                              ds.class_name(d.class_id) + "\", α " +
                              std::to_string(d.alpha * 180 / M_PI) +
                              "°) refers to its view, but the class has no view at that α");
      mean = means[size_t(match)];
    }
    ApproachRecord r;
    r.class_id = d.class_id;
    r.alpha = d.alpha;
    r.relative_position = d.pose.topRightCorner<3, 1>() - mean;
    r.rotation = d.pose.topLeftCorner<3, 3>();
    r.demonstration = uint32_t(k);
    records.push_back(r);
    ++demos_per_class[d.class_id];
  }
  for (uint32_t c = 0; c < classes; ++c)
    if (demos_per_class[c] == 0)
      fail(Status::kNoObject, "class \"" + ds.class_name(c) + "\" has no demonstration left: each referred to a view "
                              "that was left out");
  rep.demonstrations = uint32_t(records.size());
  model->approach = ApproachTable(std::move(records), classes);
  rep.ns_demonstrations = now_ns() - t0;
  report(TrainStage::kDemonstrations, 1.0);
  model->report = rep;
  if (report_out) *report_out = rep;
  return model;
}

OrientOptions orient_options(const Arm* arm, const double* ik_seed, size_t ik_seed_count, bool paper_position,
                             const HandFit& hand, double min_class_probability) {
  hand.validate();  // names a bad hand before the arm and seed checks
  require(std::isfinite(min_class_probability) && min_class_probability >= 0 && min_class_probability < 1,
          "min_class_probability must be in [0, 1) (0: off)");
  OrientOptions o;
  o.min_class_probability = min_class_probability;
  o.arm = arm;
  o.demonstrated_position = !paper_position;
  o.hand = hand;
  if (ik_seed) {
    // Named as the C ABI (ik_seed, ik_seed_count) and Python (ik_seed) name it.
    require(arm != nullptr, "an IK seed (ik_seed) needs an arm");
    require(ik_seed_count == arm->dof(), "the IK seed (ik_seed, ik_seed_count) has " + std::to_string(ik_seed_count) +
                                             " values; the arm has " + std::to_string(arm->dof()) + " joints");
    o.ik_seed = ik_seed;
  }
  return o;
}

RotationEstimate Model::estimate_rotation(uint32_t c, const CanonicalView& view, const float* feature,
                                          std::vector<float>& rotation_scratch) const {
  const ShapeSignature shape = shape_signature(view, options.rotation.normalize_moments);
  const float* rotation_input = nullptr;  // read by RotationMethod::kFeature only
  if (options.rotation.method == RotationMethod::kFeature) {
    rotation_scratch.resize(rotation_feature_length(options.grid_size));
    rotation_feature(feature, options.grid_size, rotation_scratch.data());
    rotation_input = rotation_scratch.data();
  }
  RotationEstimate r = grasp::estimate_rotation(shape, rotation_input, rotation_views(c), options.rotation);
  // Class-local view indices to the dataset's.
  const uint32_t begin = class_view_begin[c];
  for (uint32_t k = 0; k < r.candidate_count; ++k) r.candidates[k].view = view_dataset_index[begin + r.candidates[k].view];
  r.view = view_dataset_index[begin + r.view];
  // The matched view's apparent rotation, seen from this camera's bearing.
  r.alpha = wrap_angle_2pi(r.alpha + view.bearing);
  return r;
}

void orient(const Model& m, const FrameRef& frame, const Eigen::Vector3d& grasp_point,
            const OrientOptions& options, OrientWorkspace& ws, OrientResult& out) {
  require(grasp_point.allFinite(), "the grasp point is not finite");
  options.hand.validate();
  // The fit check's scratch, on the first call on this thread whatever the options: a later
  // call that turns the check on allocates nothing either.
  if (ws.fit_points.capacity() < kFitPoints) {
    ws.fit_points.reserve(kFitPoints);
    ws.fit_pixels.reserve(kFitPoints);
  }
  require(!options.arm || frame.coords() == Coords::kBase,
          "joint angles need a base-frame capture (GRASP_COORDS_BASE): the arm's base is "
          "unknown in a sensor-frame capture");
  const uint64_t t_start = now_ns();

  // Step 1: the object, in the working frame (the base frame, or the one a sensor-frame
  // capture's table implies), and the grasp point there.
  preprocess(frame, &grasp_point, m.options.preprocess, m.seed, ws.pre, ws.object);
  const Eigen::Isometry3d& working_from_input = ws.object.working_from_input;
  const Eigen::Vector3d p_g = working_from_input * grasp_point;
  const uint64_t t_pre = now_ns();

  // Layer 1: the class, from the grid feature of the object as the virtual camera sees it.
  ws.feature.resize(m.options.feature_length());
  object_view(frame, ws.object, ws.view);
  object_feature(ws.view, ws.object.height, m.options.grid_size, m.options.size_weight, ws.feature.data(),
                 ws.counts);
  const SvmPrediction pred = m.classifier.predict(ws.feature.data(), ws.kernel, ws.votes);
  const uint64_t t_cls = now_ns();
  if (options.min_class_probability > 0) {
    require(m.classifier.has_probability(),
            "min_class_probability: this model has no class probabilities (a model file of format 4 or "
            "older); retrain it");
    if (pred.probability < options.min_class_probability) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.3f < min_class_probability %.3f", pred.probability,
                    options.min_class_probability);
      fail(Status::kUnknownObject, "the object is unlike every trained class: its class, \"" +
                                       m.class_names[pred.label] + "\", has probability " + buf);
    }
  }

  // Layer 2: the rotation α_g, among the class's training views.
  const RotationEstimate rotation = m.estimate_rotation(pred.label, ws.view, ws.feature.data(), ws.rotation_feature);
  const uint64_t t_rot = now_ns();

  // Layer 3: the nearest demonstrations of the nearest view, and with a hand the first it fits.
  const Eigen::Vector3d* viewpoint = ws.view.from_viewpoint ? &ws.view.viewpoint : nullptr;
  const FitCloud cloud = options.hand.enabled() ? fit_samples(ws.object, ws.fit_points, ws.fit_pixels)
                                                 : FitCloud{nullptr, nullptr, 0};
  const FrameNormals normals(frame, ws.object, viewpoint, cloud.points, cloud.pixels);
  const ApproachQuery query{pred.label, rotation.alpha, p_g, ws.object.mean};
  ApproachResult approach =
      grasp::approach(m.approach, query, options.hand, ObservedSurface{cloud.points, cloud.count, &normals, viewpoint});
  if (!options.demonstrated_position) {  // the paper's T = [R_g | p_g]: no shift applies
    approach.fit_shift = 0;
    approach.hand_position = approach.demonstrated_position;
  }

  // The answer, in the caller's frame.
  const Eigen::Isometry3d input_from_working = working_from_input.inverse();
  Eigen::Matrix4d pose_working = Eigen::Matrix4d::Identity();
  pose_working.topLeftCorner<3, 3>() = approach.rotation;
  pose_working.topRightCorner<3, 1>() = options.demonstrated_position ? approach.hand_position : p_g;
  out.class_id = pred.label;
  out.votes = pred.votes;
  out.confidence = pred.confidence;
  out.class_probability = pred.probability;
  out.most_probable_class = pred.most_probable;
  out.rotation = rotation;
  out.alpha_g = rotation.alpha;
  out.demonstration = approach.demonstration;
  out.view_alpha = approach.view_alpha;
  out.alpha_t = approach.alpha_t;
  out.demonstration_distance = approach.distance;
  out.fit_tried = approach.fit_tried;
  out.fits = approach.fits;
  out.fit_width = approach.fit_width;
  out.fit_depth = approach.fit_depth;
  out.fit_shift = approach.fit_shift;
  out.fit_yaw = approach.fit_yaw;
  out.pose = input_from_working.matrix() * pose_working;
  out.grasp_point = grasp_point;
  out.object_mean = input_from_working * ws.object.mean;
  out.projected_point = input_from_working * approach.projected_point;
  out.demonstrated_position = input_from_working * approach.demonstrated_position;
  out.kept_points = uint32_t(ws.object.points.size());
  out.truncated = ws.object.truncated;
  out.border_fraction = ws.object.border_fraction;
  const uint64_t t_app = now_ns();

  // Joint angles.
  out.ik_status = Status::kOk;
  out.dof = 0;
  for (double& q : out.q) q = 0;
  if (options.arm) {
    out.dof = options.arm->dof();
    try {
      options.arm->inverse_kinematics(out.pose, options.ik_seed, out.q);
    } catch (const Error& e) {
      if (e.status() != Status::kUnreachable) throw;
      out.ik_status = Status::kUnreachable;
      for (double& q : out.q) q = 0;
    }
  }
  const uint64_t t_ik = now_ns();
  out.ns_preprocess = t_pre - t_start;
  out.ns_classify = t_cls - t_pre;
  out.ns_rotation = t_rot - t_cls;
  out.ns_approach = t_app - t_rot;
  out.ns_ik = t_ik - t_app;
  out.ns_total = t_ik - t_start;
}

PoseFit fit_check(const FrameRef& frame, const Eigen::Matrix4d& pose, const HandFit& hand,
                  const PreprocessOptions& options, uint64_t seed, OrientWorkspace& ws) {
  hand.validate();
  require(hand.enabled(), "the fit check needs a hand: hand_aperture must be > 0");
  validate_rigid_pose(pose, "the hand's pose");
  const Eigen::Vector3d grip = pose.topRightCorner<3, 1>() + pose.block<3, 1>(0, 2) * (hand.finger_length / 2);
  preprocess(frame, &grip, options, seed, ws.pre, ws.object);
  object_view(frame, ws.object, ws.view);
  const Eigen::Vector3d* viewpoint = ws.view.from_viewpoint ? &ws.view.viewpoint : nullptr;
  const FitCloud cloud = fit_samples(ws.object, ws.fit_points, ws.fit_pixels);
  const FrameNormals normals(frame, ws.object, viewpoint, cloud.points, cloud.pixels);
  const Eigen::Isometry3d& working_from_input = ws.object.working_from_input;
  const Eigen::Matrix3d rotation = working_from_input.linear() * pose.topLeftCorner<3, 3>();
  const Eigen::Vector3d position = working_from_input * Eigen::Vector3d(pose.topRightCorner<3, 1>());
  return fit_at_pose(hand, rotation, position, ObservedSurface{cloud.points, cloud.count, &normals, viewpoint});
}

}  // namespace grasp
