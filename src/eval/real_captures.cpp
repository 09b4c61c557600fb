#include "eval/real_captures.h"

#include <algorithm>
#include <vector>

#include "core/camera_geometry.h"
#include "core/captures.h"
#include "core/error.h"
#include "core/evaluation.h"
#include "plugins/camera.h"
#include "plugins/library.h"

namespace grasp::eval {

RealCaptures real_captures(const Model& model, const std::string& dir, double min_class_probability, uint64_t seed,
                           const std::function<void(size_t, size_t)>& progress) {
  RealCaptures out;
  out.captures_folder = dir;
  out.min_class_probability = min_class_probability;
  const std::vector<LabelledCapture> captures = labelled_captures(dir, &out.unlabelled);
  const std::vector<std::string>& classes = model.class_names;
  out.classes = classes;
  // Rows of the confusion matrix: the model's classes, then the labels it was not trained on.
  out.rows = classes;
  for (const auto& c : captures)
    if (std::find(out.rows.begin(), out.rows.end(), c.label) == out.rows.end()) out.rows.push_back(c.label);
  // Columns: the model's classes, "unknown" (below min_class_probability), "failed".
  out.confusion.assign(out.rows.size(), std::vector<uint32_t>(classes.size() + 2, 0));
  const PreprocessOptions& po = model.options.preprocess;
  const OrientOptions oo = orient_options(nullptr, nullptr, 0, false, HandFit{}, min_class_probability);
  std::shared_ptr<plugins::Library> driver;
  OrientWorkspace ws;
  OrientResult r;
  for (size_t k = 0; k < captures.size(); ++k) {
    const LabelledCapture& c = captures[k];
    CaptureResult e;
    e.capture = c.name;
    e.label = c.label;
    e.trained = std::find(classes.begin(), classes.end(), c.label) != classes.end();
    const size_t row = size_t(std::find(out.rows.begin(), out.rows.end(), c.label) - out.rows.begin());
    try {
      if (!driver) driver = plugins::Library::load("camera_files", plugins::Kind::kCamera);
      // A capture that cannot be read is that capture's failure, not the evaluation's.
      plugins::PluginCamera camera(driver, nlohmann::json{{"path", c.path}}.dump());
      const grasp_frame f = camera.capture();
      const FrameRef view(f.width, f.height, static_cast<Coords>(f.coords), f.xyz, f.xyz_stride, f.rgb, f.rgb_stride);
      const Eigen::Vector3d p = c.has_point ? c.point : capture_grasp_point(view, po, seed);
      orient(model, view, p, oo, ws, r);
      e.outcome = CaptureResult::Outcome::kOriented;
      e.predicted = classes[r.class_id];
      e.confidence = r.confidence;
      e.class_probability = r.class_probability;
      e.time_ms = double(r.ns_total) * 1e-6;
      e.truncated = r.truncated;
      ++out.confusion[row][r.class_id];
      if (model.training_camera.source != CameraSource::kNone) {
        try {
          const std::string note = camera_mismatch(model.training_camera, measure_camera(view, &p, po, seed));
          if (!note.empty()) e.camera_mismatch = note;
        } catch (const Error&) {
          // A camera that cannot be measured is not compared.
        }
      }
    } catch (const Error& x) {
      e.why = x.what();
      if (x.status() == Status::kUnknownObject) {
        e.outcome = CaptureResult::Outcome::kUnknown;
        ++out.confusion[row][classes.size()];
      } else {
        e.outcome = CaptureResult::Outcome::kFailed;
        ++out.confusion[row][classes.size() + 1];
        ++out.failed;
      }
    }
    if (e.trained) {
      ++out.judged;
      out.correct += e.outcome == CaptureResult::Outcome::kOriented && e.predicted == c.label;
    }
    out.captures.push_back(std::move(e));
    if (progress) progress(k + 1, captures.size());
  }
  if (out.judged) out.accuracy = double(out.correct) / double(out.judged);
  return out;
}

}  // namespace grasp::eval
