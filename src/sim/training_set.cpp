#include "sim/training_set.h"

#include <cmath>

#include "core/error.h"
#include "sim/render.h"
#include "sim/rng.h"

namespace grasp::sim {

std::vector<TrainingObject> builtin_training_objects() {
  std::vector<TrainingObject> list;
  for (const auto& name : builtin_names()) {
    ObjectModel m = make_builtin(name);
    if (m.set != ObjectSet::kTraining) continue;
    list.push_back({std::make_shared<const ObjectModel>(std::move(m)), name});
  }
  return list;
}

namespace {
const std::string& class_of(const TrainingObject& o) { return o.class_name.empty() ? o.model->name : o.class_name; }
}  // namespace

TrainingSetSummary generate_training_set(Dataset& out, const std::vector<TrainingObject>& objects,
                                         const TrainingSetOptions& options) {
  require(!objects.empty(), "no objects to generate a training set from");
  require(options.views >= 1 && options.views <= 3600, "views must be in 1..3600");
  require(options.demo_stride >= 1, "demo_stride must be >= 1");
  require(std::isfinite(options.demo_scale) && options.demo_scale >= 0, "demo_scale must be >= 0");
  require(options.position.allFinite(), "position is not finite");
  options.camera.validate();
  options.table.validate();
  options.hand.validate();
  if (options.noisy) options.noise.validate();
  for (const auto& o : objects) require(o.model != nullptr, "an object is NULL");

  struct PendingView {
    std::string name;
    double alpha;
    std::vector<float> xyz;
    std::vector<uint8_t> rgb;
  };
  struct PendingDemo {
    std::string name;
    double alpha;
    Eigen::Matrix4d pose;
  };
  std::vector<PendingView> views;
  std::vector<PendingDemo> demos;
  const uint32_t total = uint32_t(objects.size()) * options.views;
  const size_t pixels = size_t(options.camera.width) * options.camera.height;
  uint32_t done = 0;
  for (size_t oi = 0; oi < objects.size(); ++oi) {
    const TrainingObject& obj = objects[oi];
    const std::string& name = class_of(obj);
    Scene scene;
    scene.table = options.table;
    scene.camera = options.camera;
    scene.arm = options.arm;
    for (uint32_t k = 0; k < options.views; ++k) {
      const double alpha = 2 * M_PI * k / options.views;
      scene.set_object(obj.model, options.position.x(), options.position.y(), alpha);
      const uint64_t stream = uint64_t(oi) * 100000 + k;
      // Only what a dataset view keeps: xyz and colour.
      PendingView pv{name, alpha, std::vector<float>(pixels * 3), std::vector<uint8_t>(pixels * 3)};
      RenderTargets targets;
      targets.xyz = pv.xyz.data();
      targets.rgb = pv.rgb.data();
      render_into(scene, options.noisy ? &options.noise : nullptr, derive_seed(options.seed, 2 * stream), targets);
      views.push_back(std::move(pv));
      if (k % options.demo_stride == 0 && options.demo_scale > 0) {
        Rng rng(derive_seed(options.seed, 2 * stream + 1));
        TeacherOptions t;
        t.hand = options.hand;
        t.seed = rng.next();
        t.count = uint32_t(std::max(1.0, std::round(obj.model->demos_per_view * options.demo_scale *
                                                    (0.75 + 0.5 * rng.uniform()))));
        for (const auto& pose : teach(scene, t)) demos.push_back({name, alpha, pose.matrix()});
      }
      ++done;
      if (options.progress && !options.progress(done, total))
        fail(Status::kCancelled, "training-set generation cancelled by the progress callback after " +
                                     std::to_string(done) + " of " + std::to_string(total) + " views");
    }
  }
  // Check the limits before anything is appended, so that a failure leaves `out` unchanged.
  require(out.view_count() + views.size() <= kMaxViews, "the training set would exceed the dataset's view limit");
  require(out.demonstration_count() + demos.size() <= kMaxDemonstrations,
          "the training set would exceed the dataset's demonstration limit");
  size_t new_classes = 0;
  for (size_t i = 0; i < objects.size(); ++i) {
    bool seen = out.find_class(class_of(objects[i])) >= 0;
    for (size_t j = 0; j < i && !seen; ++j) seen = class_of(objects[j]) == class_of(objects[i]);
    new_classes += !seen;
  }
  require(out.class_count() + new_classes <= kMaxClasses, "the training set would exceed the dataset's class limit");
  // The camera the views were taken with, seen from the objects' mean half height (what a
  // measurement of a view would report, to the objects' spread).
  double half_height = 0;
  for (const auto& o : objects) {
    const Eigen::AlignedBox3d b = o.model->mesh.bounds();
    half_height += 0.5 * (b.max().z() - b.min().z()) / double(objects.size());
  }
  const CameraGeometry camera = geometry_of(
      options.camera, Eigen::Vector3d(options.position.x(), options.position.y(), options.table.height + half_height),
      options.table.height);
  TrainingSetSummary s;
  if (out.camera().source == CameraSource::kNone) out.set_camera(camera);
  for (auto& v : views) {
    out.add_view(v.name, v.alpha, Frame(options.camera.width, options.camera.height, Coords::kBase, std::move(v.xyz),
                                        std::move(v.rgb)));
    ++s.views;
  }
  for (const auto& d : demos) {
    out.add_demonstration(d.name, d.alpha, d.pose, DemoReference::kView, Eigen::Vector3d::Zero());
    ++s.demonstrations;
  }
  return s;
}

}  // namespace grasp::sim
