#include "core/angles.h"

#include <cmath>

namespace grasp {

double wrap_angle_2pi(double a) {
  constexpr double kTwoPi = 2.0 * M_PI;
  double w = std::fmod(a, kTwoPi);
  if (w < 0) w += kTwoPi;
  if (w >= kTwoPi) w = 0.0;  // fmod of a value just below a multiple can round up
  return w;
}

double wrap_angle_pi(double a) {
  double w = std::remainder(a, 2.0 * M_PI);  // [−π, π]
  if (w <= -M_PI) w += 2.0 * M_PI;
  return w;
}

Eigen::Matrix3d rotation_z(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

}  // namespace grasp
