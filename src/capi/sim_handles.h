// The simulator's opaque C handles (include/grasp/sim.h) over grasp::sim: shared by the sim.h
// shims and the eval.h shims, which take scenes and objects.
#pragma once

#include <memory>

#include "grasp/sim.h"
#include "sim/object.h"
#include "sim/scene.h"

struct grasp_sim_object {
  std::shared_ptr<const grasp::sim::ObjectModel> model;
};

struct grasp_sim_scene {
  grasp::sim::Scene impl;
};
