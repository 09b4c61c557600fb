// The demo's figures (PNG, drawn with OpenCV): confusion matrices, the rotation-error
// histogram split by symmetry, per-stage timing against the paper's Table 5, and rendered
// frames with the chosen approach drawn as a gripper.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "demo_results.h"

namespace cli {

// A rendered frame and the approach to draw on it: the tool pose (base frame) projected with
// the camera (intrinsics, and optical frame in the base frame, 4x4 row-major).
struct Snapshot {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgb;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double camera_pose[16];
  double tool_pose[16];
  double aperture = 0.15, finger_length = 0.07;
  // When not empty: the fingers as simulated, each three base-frame points of its inner face
  // (base, knuckle, tip), drawn instead of the open jaw at tool_pose.
  std::vector<std::array<std::array<double, 3>, 3>> fingers;
  std::string caption;
};

// Writes `panels` side by side as one PNG (a trial strip: approach, closed, lifted), each cut
// to the same 360 × 300 pixel window around the projection of base-frame point `centre`
// (kept inside the image), the hand drawn as in the frame figures. Throws Failure when the
// file cannot be written.
void write_strip(const std::vector<Snapshot>& panels, const double centre[3], const std::string& path);

// Writes confusion_loo.png, confusion_placements.png, rotation_errors.png, timing.png and
// frame_<k>.png into `folder`; returns the file names written.
std::vector<std::string> write_figures(const DemoResults& results, const std::vector<Snapshot>& snapshots,
                                       const std::string& folder);

}  // namespace cli
