// Dataset folders: how a training dataset lives on disk, so that recording, simulating and
// training can be separate steps (and other tools can read the data).
//
//   DATASET/dataset.json   the index (format in docs/dataset-format.md):
//     {"format": "grasp-dataset", "version": 1, "generation": "<token>",
//      "frame": "...", "tool_frame": "...",            (conventions, for readers)
//      "classes": ["mug", ...],
//      "views": [{"class": "mug", "alpha": 0.1745, "file": "views/<token>-000000.pcd"}, ...],
//      "demonstrations": [{"class": "mug", "alpha": 0.5236, "reference": "view",
//                          "pose": [16 numbers, row-major 4×4 tool pose, base frame]}, ...,
//                         {..., "reference": "mean", "object_mean": [x, y, z]}]}
//   DATASET/views/*.pcd    one organized point cloud per view, base frame, metres: PCD v0.7,
//                          DATA binary, FIELDS x y z (+ rgb packed as PCL does, when the view
//                          has colour); NaN where nothing was measured. Readable by PCL,
//                          CloudCompare, Open3D.
//
// Writing is crash-safe: every view file is new (named with a fresh generation token) and
// written to a temporary name, synced and renamed; dataset.json is replaced last, and only
// then are the previous generation's files removed. A crash at any point leaves the previous dataset
// or the new one, complete. Reading validates everything: kIo for a missing or unreadable
// file (naming it), kCorrupt for malformed content, kVersion for a newer format.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/dataset.h"
#include "core/frame.h"

namespace grasp {

// save_dataset fails with kIo while a TeachFolder (any process's) holds the folder.
void save_dataset(const Dataset& dataset, const std::string& folder);
// With `files`: each view's file, as the index names it ("views/...pcd"), appended in order.
Dataset load_dataset(const std::string& folder, std::vector<std::string>* files = nullptr);

// A dataset folder being taught (grasp_teach_*, `grasp teach`, grasp_ros_teach): every change
// is on disk when the call returns. A view's PCD is written once, when it is captured, under a
// name of its own; each change then replaces dataset.json atomically (under the save lock), so
// that a session killed at any point leaves the folder with every change made before the last
// call returned. For its life the object holds the folder's teaching lock (folder/teach.lock,
// flock, the holder's pid inside): a second TeachFolder on the folder, from any process, and
// save_dataset into it fail with kIo naming the holder. `dataset` is the session's dataset: read
// from the folder when it has one (so teaching resumes), changed only through this object, and
// outliving it. Not thread-safe.
class TeachFolder {
 public:
  TeachFolder(const std::string& folder, Dataset& dataset);
  ~TeachFolder();
  TeachFolder(const TeachFolder&) = delete;
  TeachFolder& operator=(const TeachFolder&) = delete;

  const std::string& folder() const { return folder_; }
  // The view demonstrations are recorded for: the last one captured or read; -1 when none.
  int current_view() const;
  // Capture a view (Dataset::add_view's checks, base coordinates); its index.
  uint32_t add_view(std::string_view class_name, double alpha, const FrameRef& frame);
  // A demonstration of the current view: `pose` the tool pose, base frame (reference "view").
  // kInvalidArgument without a view, or for a pose Dataset::add_demonstration refuses.
  uint32_t add_demonstration(const Eigen::Matrix4d& pose);
  // Undo the last step of the current view: its last demonstration, or the view itself when it
  // has none (its file removed once the index no longer lists it); kNothing with no view.
  enum class Undone { kNothing, kDemonstration, kView };
  Undone undo();
  // Per view, the demonstrations of its class and α.
  std::vector<uint32_t> demonstrations_per_view() const;

 private:
  void commit();
  bool of_view(const Demonstration& d, size_t view) const;
  std::string folder_;
  Dataset& ds_;
  std::vector<std::string> files_;  // view i's file, as the index names it
  int lock_fd_ = -1;
};

// Organized PCD files (the view format above). read_pcd accepts DATA ascii and binary with
// float x y z and optional rgb/rgba (other fields are skipped); binary_compressed is refused
// with a message saying how to convert it. The frame's coords are `coords`.
void write_pcd(const FrameRef& frame, const std::string& path);
Frame read_pcd(const std::string& path, Coords coords);

}  // namespace grasp
