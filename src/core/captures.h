// Folders of labelled real captures (docs/captures-format.md), as `grasp eval --captures` and
// Python's grasp.eval.real_captures read them: sub-folders holding label.json (an RGB-D capture
// folder) and FILE.pcd files beside FILE.label.json. The one reader of that format.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace grasp {

// One labelled capture.
struct LabelledCapture {
  std::string name;   // the folder's or the file's name
  std::string path;   // what the camera_files driver opens
  std::string label;  // the object's class name
  bool has_point = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // "grasp_point": the capture's coordinates, metres
};

// The labelled captures of `dir`, in name order. `unlabelled` (may be null) gets one line per
// capture without a label ("NAME has no label.json"; a folder counts as a capture when it holds
// depth.png). A label file is a JSON object with "class" (a non-empty string), optional
// "grasp_point" (3 finite numbers) and "note", read strictly (a repeated key is refused),
// regular files of at most 1 MiB only. Throws Error(kInvalidArgument) naming the label file and
// the cause, or the folder when it is not one or holds no labelled capture; kIo when it
// cannot be listed or a label cannot be read.
std::vector<LabelledCapture> labelled_captures(const std::string& dir, std::vector<std::string>* unlabelled);

}  // namespace grasp
