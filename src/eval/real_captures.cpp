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

using nlohmann::json;

json real_captures(const Model& model, const std::string& dir, double min_class_probability, uint64_t seed,
                   const std::function<void(size_t, size_t)>& progress) {
  std::vector<std::string> unlabelled;
  const std::vector<LabelledCapture> captures = labelled_captures(dir, &unlabelled);
  const std::vector<std::string>& classes = model.class_names;
  // Rows of the confusion matrix: the model's classes, then the labels it was not trained on.
  std::vector<std::string> rows = classes;
  for (const auto& c : captures)
    if (std::find(rows.begin(), rows.end(), c.label) == rows.end()) rows.push_back(c.label);
  // Columns: the model's classes, "unknown" (below min_class_probability), "failed".
  std::vector<std::vector<uint32_t>> confusion(rows.size(), std::vector<uint32_t>(classes.size() + 2, 0));
  const PreprocessOptions& po = model.options.preprocess;
  const OrientOptions oo = orient_options(nullptr, nullptr, 0, false, HandFit{}, min_class_probability);
  std::shared_ptr<plugins::Library> driver;
  OrientWorkspace ws;
  OrientResult r;
  json list = json::array();
  size_t judged = 0, right = 0, failed = 0;
  for (size_t k = 0; k < captures.size(); ++k) {
    const LabelledCapture& c = captures[k];
    const bool trained = std::find(classes.begin(), classes.end(), c.label) != classes.end();
    json e = {{"capture", c.name}, {"label", c.label}, {"trained", trained}};
    const size_t row = size_t(std::find(rows.begin(), rows.end(), c.label) - rows.begin());
    try {
      if (!driver) driver = plugins::Library::load("camera_files", plugins::Kind::kCamera);
      // A capture that cannot be read is that capture's failure, not the evaluation's.
      plugins::PluginCamera camera(driver, json{{"path", c.path}}.dump());
      const grasp_frame f = camera.capture();
      const FrameRef view(f.width, f.height, static_cast<Coords>(f.coords), f.xyz, f.xyz_stride, f.rgb, f.rgb_stride);
      const Eigen::Vector3d p = c.has_point ? c.point : capture_grasp_point(view, po, seed);
      orient(model, view, p, oo, ws, r);
      e["predicted"] = classes[r.class_id];
      e["confidence"] = r.confidence;
      e["class_probability"] = r.class_probability;
      e["time_ms"] = double(r.ns_total) * 1e-6;
      e["truncated"] = r.truncated;
      ++confusion[row][r.class_id];
      if (model.training_camera.source != CameraSource::kNone) {
        try {
          const std::string note = camera_mismatch(model.training_camera, measure_camera(view, &p, po, seed));
          if (!note.empty()) e["camera_mismatch"] = note;
        } catch (const Error&) {
          // A camera that cannot be measured is not compared.
        }
      }
    } catch (const Error& x) {
      if (x.status() == Status::kUnknownObject) {
        e["predicted"] = nullptr;
        e["unknown"] = x.what();
        ++confusion[row][classes.size()];
      } else {
        e["error"] = x.what();
        ++confusion[row][classes.size() + 1];
        ++failed;
      }
    }
    if (trained) {
      ++judged;
      right += e.contains("predicted") && e["predicted"].is_string() && e["predicted"] == c.label;
    }
    list.push_back(e);
    if (progress) progress(k + 1, captures.size());
  }
  return {{"protocol", "captures"},
          {"captures_folder", dir},
          {"classes", classes},
          {"rows", rows},
          {"confusion", confusion},
          {"judged", judged},
          {"correct", right},
          {"failed", failed},
          {"min_class_probability", min_class_probability},
          {"accuracy", judged ? json(double(right) / double(judged)) : json(nullptr)},
          {"captures", list},
          {"unlabelled", unlabelled}};
}

}  // namespace grasp::eval
