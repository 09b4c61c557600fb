// The bridge between grasp.sim.PhysicsJudge (bind_physics.cpp) and grasp.sim.TrialRunner
// (bind_eval.cpp).
#pragma once

#include "bindings.h"
#include "eval/trial.h"

namespace grasp::py_bind {

// `judge` (a grasp.sim.PhysicsJudge) as a trial runner's judge: each call one trial of the
// planned pose on the scene's object. The runner must keep `judge` alive (py::keep_alive).
// Without MuJoCo (or for another type) grasp's InvalidArgumentError.
eval::PhysicsJudge physics_judge_of(const py::object& judge);

}  // namespace grasp::py_bind
