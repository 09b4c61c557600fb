// Layer 3, the paper's (core/approach.h): Eq. 8–9 and the kd-tree under it.
#include "core/approach.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"

using namespace grasp;

TEST(Approach, BackProjectsTheDemonstratedRotationExactly) {
  // One class, demonstrations at 0° and 90°; the query object is at α_g = 80°.
  std::vector<ApproachRecord> recs;
  const Eigen::Matrix3d r0 = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d r90 = Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitX()).toRotationMatrix();
  recs.push_back({0, 0.0, Eigen::Vector3d(0.05, 0, 0), r0, 10});
  recs.push_back({0, 0.0, Eigen::Vector3d(-0.05, 0, 0), r0.transpose(), 11});
  recs.push_back({0, M_PI / 2, Eigen::Vector3d(0, 0.05, 0.02), r90, 20});
  recs.push_back({0, M_PI / 2, Eigen::Vector3d(0, -0.05, 0.02), r90.transpose(), 21});
  const ApproachTable table(recs, 1);
  const Eigen::Vector3d mean(0.6, 0.1, 0.05);
  const double alpha_g = 80 * M_PI / 180;
  // p_g chosen so that, rotated by α_t = +10° about the mean, it lands on demonstration 20.
  const double alpha_t = 10 * M_PI / 180;
  const Eigen::Vector3d p_g = mean + rotation_z(-alpha_t) * Eigen::Vector3d(0, 0.05, 0.02);
  const ApproachResult r = table.lookup({0, alpha_g, p_g, mean});
  EXPECT_NEAR(r.alpha_t, alpha_t, 1e-12);
  EXPECT_NEAR(r.view_alpha, M_PI / 2, 1e-12);
  EXPECT_EQ(r.demonstration, 20u);
  EXPECT_NEAR(r.distance, 0.0, 1e-6);
  EXPECT_TRUE(r.projected_point.isApprox(mean + Eigen::Vector3d(0, 0.05, 0.02), 1e-9));
  EXPECT_TRUE(r.rotation.isApprox(rotation_z(-alpha_t) * r90, 1e-12));
  // The smallest rotation wraps around: α_g = 350° goes to the 0° view by +10°.
  const ApproachResult w = table.lookup({0, 350 * M_PI / 180, mean + Eigen::Vector3d(0.05, 0, 0), mean});
  EXPECT_NEAR(w.alpha_t, alpha_t, 1e-12);
  EXPECT_EQ(w.demonstration, 10u);
  EXPECT_THROW(table.lookup({1, 0, p_g, mean}), Error);
}
