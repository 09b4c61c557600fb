#include "sim/hand.h"

#include <cmath>

#include "core/error.h"

namespace grasp::sim {

void Hand::validate() const {
  auto pos = [](double v) { return std::isfinite(v) && v > 0; };
  require(pos(max_aperture), "hand max_aperture must be > 0");
  require(std::isfinite(min_width) && min_width >= 0 && min_width < max_aperture,
          "hand min_width must be in [0, max_aperture)");
  require(pos(finger_length) && pos(finger_width) && pos(finger_thickness),
          "hand finger_length, finger_width and finger_thickness must be > 0");
  require(pos(palm_width) && pos(palm_depth), "hand palm_width and palm_depth must be > 0");
  require(std::isfinite(approach_distance) && approach_distance >= 0, "hand approach_distance must be >= 0");
  require(std::isfinite(friction) && friction >= 0, "hand friction must be >= 0");
  require(std::isfinite(table_clearance) && table_clearance >= 0, "hand table_clearance must be >= 0");
  require(pos(contact_tolerance), "hand contact_tolerance must be > 0");
  require(std::isfinite(grip_force) && grip_force >= 0, "hand grip_force must be >= 0 (0: the weight is not checked)");
  require(pos(pad_friction), "hand pad_friction must be > 0");
  require(std::isfinite(lift_accel) && lift_accel >= 0, "hand lift_accel must be >= 0");
}

Hand hand_preset(const std::string& name) {
  Hand h;
  if (name == "barrett") return h;
  if (name == "panda") {
    h.max_aperture = 0.08;
    h.finger_length = 0.045;
    h.finger_width = 0.02;
    h.finger_thickness = 0.012;
    h.palm_width = 0.06;
    h.palm_depth = 0.06;
    return h;
  }
  fail(Status::kInvalidArgument, "no hand preset named \"" + name + "\" (there are: barrett, panda)");
}

}  // namespace grasp::sim
