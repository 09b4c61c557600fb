// The simulator's opaque C handles (include/grasp/sim.h) over grasp::sim: shared by the sim.h
// shims and the eval.h shims, which take scenes and objects.
#pragma once

#include <memory>

#include "grasp/sim.h"
#include "sim/hand.h"
#include "sim/object.h"
#include "sim/scene.h"

struct grasp_sim_object {
  std::shared_ptr<const grasp::sim::ObjectModel> model;
};

struct grasp_sim_scene {
  grasp::sim::Scene impl;
};

namespace grasp::capi {
// The hand of a caller's grasp_sim_hand (NULL: GRASP_SIM_HAND_INIT), read at its struct_size
// and validated (src/capi/sim.cpp). Throws kInvalidArgument, kVersion.
sim::Hand read_hand(const grasp_sim_hand* in);
}  // namespace grasp::capi
