// The simulated hand: a parallel-jaw gripper model of the end effector.
//
// Tool frame (ARCHITECTURE §2): origin at the centre of the palm face, z the approach
// direction (palm towards the object), y the finger closing direction, x = y × z.
// Two rigid finger plates, finger_width along x and finger_thickness along y, reach from the
// palm face (z = 0) to z = finger_length; fully open, their inner faces are at y = ±max_aperture/2.
// The palm is a box behind the palm face: z in [−palm_depth, 0], x in ±palm_width/2, spanning
// both fingers in y. Metres.
#pragma once

#include <string>

#include "grasp/sim.h"

namespace grasp::sim {

struct Hand {
  double max_aperture = 0.15;      // widest object the open fingers pass around
  double min_width = 0.003;        // thinner than this is not a grasp (the plates meet)
  double finger_length = 0.07;     // palm face to finger tips
  double finger_width = 0.025;     // along tool x
  double finger_thickness = 0.02;  // along tool y
  double palm_width = 0.06;        // along tool x
  double palm_depth = 0.08;        // behind the palm face (-z)
  double approach_distance = 0.10; // the hand comes in along +z from this far back
  double friction = 0.5;           // Coulomb μ: contact normals within atan(μ) of the closing axis
  double table_clearance = 0.002;  // the hand stays this far above the table top
  double contact_tolerance = 0.002;  // surface within this of a plate's first touch is in contact
  // What the grip carries (the grasp check's weight rule, grasp_check.h; the physics judge's
  // defaults are the same facts, sim.h's GRASP_SIM_*). Off by default (grip_force 0; sim.h
  // GRASP_SIM_HAND_INIT says why); GRASP_SIM_GRIP_FORCE: the physics judge's grip.
  double grip_force = 0;                         // N each finger presses with; 0: weight not checked
  double pad_friction = GRASP_SIM_PAD_FRICTION;  // μ of the pads against the object (the cone's is `friction`)
  double lift_accel = GRASP_SIM_LIFT_ACCEL;      // m/s² of the lift, carried with gravity

  // Throws kInvalidArgument naming the first bad field.
  void validate() const;
};

// "barrett" (default): the Barrett BH8-280 as a parallel jaw — fingers 1+2 against finger 3,
// 15 cm opening, 7 cm reach (the proximal link, data/arms/README.md: 0.05 m + link),
// 2.5 cm wide fingers, a 6 cm palm; μ = 0.5 (rubber pads on plastic).
// "panda": the Franka Hand — 8 cm opening, 4.5 cm fingers, 2 cm wide.
// Throws kInvalidArgument for another name.
Hand hand_preset(const std::string& name);

}  // namespace grasp::sim
