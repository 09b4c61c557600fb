// The paper's classifier judged on real captures (ARCHITECTURE §7, "On real captures"): a
// trained model on the labelled captures of a folder, as `grasp eval --captures` and Python's
// grasp.eval.real_captures run it.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "core/model.h"
#include "eval/results.h"

namespace grasp::eval {

// Judges `model` on the labelled captures of `dir` (core/captures.h): each read by the
// camera_files driver, its object the one nearest the label's grasp point or, without one,
// capture_grasp_point's; oriented with `min_class_probability` (0: off). A capture that cannot
// be read or oriented is that capture's failure (kFailed), one refused as unlike every class
// kUnknown. Where the model knows its training camera, each capture's camera is measured and a
// far one noted (camera_mismatch). `seed`: preprocessing's. `progress(done, total)` (may be
// empty) after each capture. The folder's entries that are not captures are listed in
// `unlabelled` (labelled_captures' lines). Throws as labelled_captures does.
RealCaptures real_captures(const Model& model, const std::string& dir, double min_class_probability, uint64_t seed,
                           const std::function<void(size_t done, size_t total)>& progress = {});

}  // namespace grasp::eval
