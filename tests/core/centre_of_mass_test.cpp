// The run-time estimate of an observed object's centre of mass (core/centre_of_mass.h): the
// visible half of a cylinder seen from the side gives its axis; a box seen face-on its middle
// when it is as deep as it is wide; without a viewpoint, or from straight above, the points'
// mean.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/centre_of_mass.h"

namespace grasp {
namespace {

// The half of a vertical cylinder (radius r, axis through (cx, cy), z in [0, h]) that faces
// the direction `facing` (unit, horizontal).
std::vector<Eigen::Vector3f> visible_half_cylinder(double cx, double cy, double r, double h, double facing) {
  std::vector<Eigen::Vector3f> p;
  for (int k = 0; k <= 40; ++k) {
    const double a = facing - M_PI / 2 + M_PI * k / 40;
    for (int j = 0; j <= 20; ++j)
      p.emplace_back(float(cx + r * std::cos(a)), float(cy + r * std::sin(a)), float(h * j / 20));
  }
  return p;
}

TEST(CentreOfMass, TheVisibleHalfOfACylinderGivesItsAxis) {
  // The camera at the origin, 1 m up; the can (r 5 cm, 12 cm tall) at (0.6, 0.2).
  const Eigen::Vector3d camera(0, 0, 1);
  const double facing = std::atan2(-0.2, -0.6);  // towards the camera
  const auto pts = visible_half_cylinder(0.6, 0.2, 0.05, 0.12, facing);
  const Eigen::Vector3d c = estimate_centre_of_mass(pts.data(), pts.size(), &camera);
  EXPECT_NEAR(c.x(), 0.6, 0.003);
  EXPECT_NEAR(c.y(), 0.2, 0.003);
  EXPECT_NEAR(c.z(), 0.06, 1e-6);  // halfway up
  // The mean of the visible half lies 2r/π towards the camera: 3.2 cm off the axis.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p.cast<double>();
  mean /= double(pts.size());
  EXPECT_GT(std::hypot(mean.x() - 0.6, mean.y() - 0.2), 0.025);
  const Eigen::Vector3d without = estimate_centre_of_mass(pts.data(), pts.size(), nullptr);
  EXPECT_LT((without - mean).norm(), 1e-9);
  // depth_share scales the hidden depth: 0 puts the centre on the nearest point.
  const Eigen::Vector3d near = estimate_centre_of_mass(pts.data(), pts.size(), &camera, 0.0);
  EXPECT_NEAR(std::hypot(near.x() - 0.6, near.y() - 0.2), 0.05, 0.003);
}

TEST(CentreOfMass, ABoxFaceOnIsTakenAsDeepAsItIsWide) {
  // The front face (x = 0.55, y in ±4 cm, z 0..10 cm) of a box seen along +x: the centre 4 cm
  // behind it.
  std::vector<Eigen::Vector3f> face;
  for (int i = 0; i <= 16; ++i)
    for (int j = 0; j <= 10; ++j) face.emplace_back(0.55f, float(-0.04 + 0.005 * i), float(0.01 * j));
  const Eigen::Vector3d camera(0, 0, 0.05);
  const Eigen::Vector3d c = estimate_centre_of_mass(face.data(), face.size(), &camera);
  EXPECT_NEAR(c.x(), 0.59, 1e-6);
  EXPECT_NEAR(c.y(), 0.0, 1e-6);
  EXPECT_NEAR(c.z(), 0.05, 1e-6);
}

TEST(CentreOfMass, FromStraightAboveOrWithNoPointsItIsTheMean) {
  const auto pts = visible_half_cylinder(0.6, 0.0, 0.05, 0.1, 0.0);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p.cast<double>();
  mean /= double(pts.size());
  const Eigen::Vector3d above(mean.x(), mean.y(), 1.0);
  EXPECT_LT((estimate_centre_of_mass(pts.data(), pts.size(), &above) - mean).norm(), 1e-9);
  EXPECT_EQ(estimate_centre_of_mass(nullptr, 0, &above), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace grasp
