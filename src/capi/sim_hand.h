// sim::Hand and grasp_sim_hand: the fields they share, copied either way. Used by the C ABI's
// shims (src/capi/sim.cpp) and by the Python module, which hands a grasp.sim.Hand to the
// physics judge's core as the grasp_sim_hand it takes.
#pragma once

#include "grasp/sim.h"
#include "sim/hand.h"

namespace grasp::capi {

// Every dimension of the hand: the same name and type in both structs.
#define GRASP_SIM_HAND_FIELDS(X)                                                                    \
  X(max_aperture) X(min_width) X(finger_length) X(finger_width) X(finger_thickness) X(palm_width) \
  X(palm_depth) X(approach_distance) X(friction) X(table_clearance) X(contact_tolerance) X(grip_force) \
  X(pad_friction) X(lift_accel)

// A grasp_sim_hand (this header's struct_size, reserved 0) with h's dimensions.
inline grasp_sim_hand from_hand(const sim::Hand& h) {
  grasp_sim_hand out = GRASP_SIM_HAND_INIT;
#define GRASP_HAND_FIELD(f) out.f = h.f;
  GRASP_SIM_HAND_FIELDS(GRASP_HAND_FIELD)
#undef GRASP_HAND_FIELD
  return out;
}

// The sim::Hand of a grasp_sim_hand already read at its version (not validated).
inline sim::Hand hand_of(const grasp_sim_hand& h) {
  sim::Hand out;
#define GRASP_HAND_FIELD(f) out.f = h.f;
  GRASP_SIM_HAND_FIELDS(GRASP_HAND_FIELD)
#undef GRASP_HAND_FIELD
  return out;
}

}  // namespace grasp::capi
