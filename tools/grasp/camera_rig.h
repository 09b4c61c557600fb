// The camera a capture, a dataset or a model was made with, on the command line: opening a
// capture file, describing a measured or recorded camera, telling when two are far apart,
// and reading a simulated camera from --camera-like or --camera FILE.json. Shared by
// simulate, info, orient and eval.
#pragma once

#include <grasp/grasp.h>
#include <grasp/sim.h>

#include <string>
#include <vector>

#include "cli.h"

namespace cli {

// The camera_files driver on a capture: an organized PCD file or an RGB-D capture folder
// (color.png, depth.png, intrinsics.json).
Camera open_file_camera(const std::string& path, const grasp_driver_options* drivers = nullptr);

// The camera a command line names (orient, segment, plugin check, teach): --cloud FILE.pcd,
// --capture DIR, or --camera PLUGIN with --camera-config FILE (JSON). --extrinsics FILE (JSON
// 4x4, camera-to-base) and --intrinsics FILE apply to the file camera only: with --camera they
// are refused (UsageError), not ignored.
Camera open_camera(const Args& a);
// Those flags, for a command's Args.
extern const std::vector<std::string> kCameraFlags;

// The camera of a capture file or folder, measured (grasp_measure_camera) on its largest
// object.
grasp_camera_geometry measure_capture_camera(const std::string& path);

// One line: "640x480, f 616.4 px, 0.30 m above the table, 28.0° down, roll 1.4°, object at
// 0.47 m" ("unknown" for source NONE).
std::string camera_line(const grasp_camera_geometry& g);
// The recorded fields as JSON (null for source NONE).
nlohmann::json camera_json(const grasp_camera_geometry& g);

// "" when a capture's camera is like the training camera; else what differs
// (grasp_camera_mismatch, which says what "far" means).
std::string camera_mismatch(const grasp_camera_geometry& trained, const grasp_camera_geometry& capture);

// A simulated camera from a JSON file: {"width", "height", "fx", "fy", "cx", "cy"} and a pose,
// either "eye" and "target" (base frame, metres; image up towards +z) or "camera_to_base" (16
// numbers, row-major 4x4, the optical frame in the base frame); optional "baseline",
// "min_depth", "max_depth" (GRASP_SIM_CAMERA_INIT's otherwise). Throws UsageError naming
// what is wrong.
grasp_sim_camera sim_camera_from_file(const std::string& path);

}  // namespace cli
