// The paper's classifier judged on real captures (ARCHITECTURE §7, "On real captures"): a
// trained model on the labelled captures of a folder, as `grasp eval --captures` and Python's
// grasp.eval.real_captures run it.
#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <string>

#include "core/model.h"

namespace grasp::eval {

// Judges `model` on the labelled captures of `dir` (core/captures.h): each read by the
// camera_files driver, its object the one nearest the label's grasp point or, without one,
// capture_grasp_point's; oriented with `min_class_probability` (0: off). A capture that cannot
// be read or oriented is that capture's failure ("error"), one refused as unlike every class
// "unknown". Where the model knows its training camera, each capture's camera is measured and
// a far one noted (camera_mismatch). `seed`: preprocessing's. `progress(done, total)` (may be
// empty) after each capture. The document: protocol "captures", captures_folder, classes,
// rows (the classes, then labels of no trained class), confusion (rows × classes + unknown +
// failed), judged, correct, failed, min_class_probability, accuracy (null when none judged),
// captures [{capture, label, trained, and predicted, confidence, class_probability, time_ms,
// truncated, camera_mismatch — or unknown, or error}], unlabelled (labelled_captures' lines).
// Throws as labelled_captures does.
nlohmann::json real_captures(const Model& model, const std::string& dir, double min_class_probability, uint64_t seed,
                             const std::function<void(size_t done, size_t total)>& progress = {});

}  // namespace grasp::eval
