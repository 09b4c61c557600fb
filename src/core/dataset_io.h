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

#include "core/dataset.h"
#include "core/frame.h"

namespace grasp {

void save_dataset(const Dataset& dataset, const std::string& folder);
Dataset load_dataset(const std::string& folder);

// Organized PCD files (the view format above). read_pcd accepts DATA ascii and binary with
// float x y z and optional rgb/rgba (other fields are skipped); binary_compressed is refused
// with a message saying how to convert it. The frame's coords are `coords`.
void write_pcd(const FrameRef& frame, const std::string& path);
Frame read_pcd(const std::string& path, Coords coords);

}  // namespace grasp
