#include "sim/training_set.h"

#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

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
  require_certain_load(options.certain_load);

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
  // One unit per (object, view), in order: its view and, on a demonstrated view, its
  // demonstrations. Every unit's noise and teacher seeds derive from (seed, object, view)
  // alone, so the result is the same on any number of threads.
  struct Unit {
    PendingView view;
    std::vector<PendingDemo> demos;
  };
  const uint32_t total = uint32_t(objects.size()) * options.views;
  const size_t pixels = size_t(options.camera.width) * options.camera.height;
  std::vector<Unit> units(total);
  auto run_unit = [&](uint32_t u) {
    const size_t oi = u / options.views;
    const uint32_t k = u % options.views;
    const TrainingObject& obj = objects[oi];
    const std::string& name = class_of(obj);
    Scene scene;
    scene.table = options.table;
    scene.camera = options.camera;
    scene.arm = options.arm;
    const double alpha = 2 * M_PI * k / options.views;
    scene.set_object(obj.model, options.position.x(), options.position.y(), alpha);
    const uint64_t stream = uint64_t(oi) * 100000 + k;
    // Only what a dataset view keeps: xyz and colour.
    Unit& unit = units[u];
    unit.view = PendingView{name, alpha, std::vector<float>(pixels * 3), std::vector<uint8_t>(pixels * 3)};
    RenderTargets targets;
    targets.xyz = unit.view.xyz.data();
    targets.rgb = unit.view.rgb.data();
    render_into(scene, options.noisy ? &options.noise : nullptr, derive_seed(options.seed, 2 * stream), targets);
    if (k % options.demo_stride == 0 && options.demo_scale > 0) {
      Rng rng(derive_seed(options.seed, 2 * stream + 1));
      TeacherOptions t;
      t.hand = options.hand;
      t.keep = options.keep;
      t.certain_load = options.certain_load;
      t.keep_calls = options.keep_calls;
      t.seed = rng.next();
      t.count = uint32_t(std::max(1.0, std::round(obj.model->demos_per_view * options.demo_scale *
                                                  (0.75 + 0.5 * rng.uniform()))));
      for (const auto& pose : teach(scene, t)) unit.demos.push_back({name, alpha, pose.matrix()});
    }
  };
  const uint32_t threads =
      std::min(total, options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency()));
  auto cancelled = [&](uint32_t done) {
    fail(Status::kCancelled, "training-set generation cancelled by the progress callback after " +
                                 std::to_string(done) + " of " + std::to_string(total) + " views");
  };
  if (threads <= 1) {
    for (uint32_t u = 0; u < total; ++u) {
      run_unit(u);
      if (options.progress && !options.progress(u + 1, total)) cancelled(u + 1);
    }
  } else {
    // Workers take units in order; the calling thread reports each finished view to
    // `progress` (never called from a worker) and stops the workers on a cancel or an error.
    std::mutex mutex;
    std::condition_variable changed;
    uint32_t next = 0, done = 0;
    bool stop = false;
    std::exception_ptr error;
    auto work = [&] {
      for (;;) {
        uint32_t u;
        {
          std::lock_guard<std::mutex> lock(mutex);
          if (stop || next == total) return;
          u = next++;
        }
        try {
          run_unit(u);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!error) error = std::current_exception();
          stop = true;
          changed.notify_all();
          return;
        }
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
        changed.notify_all();
      }
    };
    std::vector<std::thread> pool;
    pool.reserve(threads);
    uint32_t reported = 0;
    bool cancel = false;
    try {
      for (uint32_t i = 0; i < threads; ++i) pool.emplace_back(work);
      std::unique_lock<std::mutex> lock(mutex);
      while (reported < total && !stop) {
        changed.wait(lock, [&] { return done > reported || stop; });
        while (reported < done && !cancel) {
          ++reported;
          lock.unlock();
          cancel = options.progress && !options.progress(reported, total);
          lock.lock();
        }
        if (cancel) stop = true;
      }
    } catch (...) {  // a throwing progress callback or a thread that could not start
      {
        std::lock_guard<std::mutex> lock(mutex);
        stop = true;
        if (!error) error = std::current_exception();
      }
      for (auto& t : pool) t.join();
      std::rethrow_exception(error);
    }
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
    if (cancel) cancelled(reported);
  }
  std::vector<PendingView> views;
  std::vector<PendingDemo> demos;
  views.reserve(total);
  for (auto& unit : units) {
    views.push_back(std::move(unit.view));
    for (auto& d : unit.demos) demos.push_back(std::move(d));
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
