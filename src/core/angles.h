// Angles about the vertical, shared by the layers: wrapping and the rotation R_z.
#pragma once

#include <Eigen/Core>

namespace grasp {

// An angle wrapped into [0, 2π). Requires a finite angle.
double wrap_angle_2pi(double a);

// A signed angle wrapped into (−π, π].
double wrap_angle_pi(double a);

// R_z(θ): the rotation by θ radians about z.
Eigen::Matrix3d rotation_z(double theta);

}  // namespace grasp
