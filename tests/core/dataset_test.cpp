#include "core/dataset.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/error.h"

using namespace grasp;

namespace {
Frame small_frame(Coords coords = Coords::kBase) {
  return Frame(2, 1, coords, std::vector<float>{0, 0, 0, 1, 1, 1});
}
}  // namespace

TEST(Dataset, InternsClassesInOrderOfFirstAppearance) {
  Dataset ds;
  EXPECT_EQ(ds.add_view("mug", 0.0, small_frame()), 0u);
  EXPECT_EQ(ds.add_view("can", 1.0, small_frame()), 1u);
  EXPECT_EQ(ds.add_view("mug", 2.0, small_frame()), 2u);
  ASSERT_EQ(ds.class_count(), 2u);
  EXPECT_EQ(ds.class_name(0), "mug");
  EXPECT_EQ(ds.view(2).class_id, 0u);
  EXPECT_EQ(ds.find_class("can"), 1);
  EXPECT_EQ(ds.find_class("box"), -1);
}

TEST(Dataset, WrapsAlphaIntoZeroTwoPi) {
  Dataset ds;
  ds.add_view("mug", -M_PI / 2, small_frame());
  ds.add_view("mug", 5 * M_PI, small_frame());
  EXPECT_NEAR(ds.view(0).alpha, 1.5 * M_PI, 1e-12);
  EXPECT_NEAR(ds.view(1).alpha, M_PI, 1e-12);
  EXPECT_EQ(wrap_angle_2pi(2 * M_PI), 0.0);
}

TEST(Dataset, FailedAddLeavesTheDatasetUnchanged) {
  Dataset ds;
  EXPECT_THROW(ds.add_view("", 0.0, small_frame()), Error);
  EXPECT_THROW(ds.add_view(std::string(256, 'a'), 0.0, small_frame()), Error);
  EXPECT_THROW(ds.add_view("two\nlines", 0.0, small_frame()), Error);
  EXPECT_THROW(ds.add_view("mug", NAN, small_frame()), Error);
  EXPECT_THROW(ds.add_view("mug", 0.0, small_frame(Coords::kSensor)), Error);
  Eigen::Matrix4d bad = Eigen::Matrix4d::Identity();
  bad(0, 0) = -1;  // a reflection
  EXPECT_THROW(ds.add_demonstration("new", 0.0, bad, DemoReference::kView, {}), Error);
  EXPECT_EQ(ds.class_count(), 0u);
  EXPECT_EQ(ds.view_count(), 0u);
  EXPECT_EQ(ds.demonstration_count(), 0u);
}

TEST(Dataset, StoresDemonstrations) {
  Dataset ds;
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
  pose.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose(0, 3) = 0.5;
  ds.add_demonstration("can", 0.5, pose, DemoReference::kMean, Eigen::Vector3d(1, 2, 3));
  ASSERT_EQ(ds.demonstration_count(), 1u);
  EXPECT_TRUE(ds.demonstration(0).pose.isApprox(pose));
  EXPECT_EQ(ds.demonstration(0).object_mean, Eigen::Vector3d(1, 2, 3));
  Eigen::Matrix4d not_rigid = pose;
  not_rigid(3, 3) = 2;
  EXPECT_THROW(validate_rigid_pose(not_rigid, "p"), Error);
}

TEST(Dataset, ReferencesStayValidWhileGrowing) {
  Dataset ds;
  ds.add_view("a", 0, small_frame());
  const std::string* name = &ds.class_name(0);
  const float* pixels = ds.view(0).frame.xyz().data();
  for (int i = 0; i < 1000; ++i) ds.add_view("c" + std::to_string(i % 300), 0, small_frame());
  EXPECT_EQ(name, &ds.class_name(0));
  EXPECT_EQ(pixels, ds.view(0).frame.xyz().data());
}
