// The built-in object library: sizes like the real objects, watertight enough to render.
#include <gtest/gtest.h>

#include "core/error.h"
#include "sim/object.h"

namespace grasp::sim {
namespace {

TEST(Objects, SixTrainingAndEightNovelObjects) {
  const auto& names = builtin_names();
  ASSERT_EQ(names.size(), 14u);
  int training = 0, novel = 0;
  for (const auto& n : names) {
    const ObjectModel m = make_builtin(n);
    EXPECT_EQ(m.name, n);
    EXPECT_FALSE(m.mesh.empty());
    EXPECT_EQ(m.mesh.colors.size(), m.mesh.triangle_count());
    EXPECT_FALSE(m.hints.empty());
    EXPECT_GE(m.demos_per_view, 126u);
    EXPECT_LE(m.demos_per_view, 525u);
    const Eigen::AlignedBox3d b = m.mesh.bounds();
    EXPECT_NEAR(b.min().z(), 0.0, 1e-9) << n << " rests on z = 0";
    EXPECT_GT(b.max().z(), 0.08) << n;
    EXPECT_LT(b.max().z(), 0.3) << n;
    EXPECT_LT(b.sizes().head<2>().maxCoeff(), 0.3) << n;
    if (m.set == ObjectSet::kTraining) {
      ++training;
      EXPECT_TRUE(m.similar_to.empty());
    } else {
      ++novel;
      if (!m.similar_to.empty()) {
        EXPECT_EQ(make_builtin(m.similar_to).set, ObjectSet::kTraining);
      }
    }
  }
  EXPECT_EQ(training, 6);
  EXPECT_EQ(novel, 8);
}

TEST(Objects, SizedLikeTheRealOnes) {
  const Eigen::Vector3d can = make_builtin("coffee_can").mesh.bounds().sizes();
  EXPECT_NEAR(can.x(), 0.104, 0.002);
  EXPECT_NEAR(can.z(), 0.14, 0.002);
  const Eigen::Vector3d mug = make_builtin("mug").mesh.bounds().sizes();
  EXPECT_NEAR(mug.z(), 0.096, 0.002);
  EXPECT_GT(mug.x(), mug.y() + 0.02);  // the handle sticks out along +x
  const Eigen::Vector3d drill = make_builtin("drill").mesh.bounds().sizes();
  EXPECT_GT(drill.z(), 0.2);  // standing on its battery
}

TEST(Objects, UnknownNameListsTheValidOnes) {
  try {
    make_builtin("teapot");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("coffee_can"), std::string::npos);
  }
}

TEST(Objects, MeshObjectsAreValidated) {
  TriangleMesh m;
  EXPECT_THROW(make_mesh_object("empty", m), Error);
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 5}};
  EXPECT_THROW(make_mesh_object("bad", m), Error);
  m.triangles = {{0, 1, 2}};
  const ObjectModel o = make_mesh_object("ok", m);
  EXPECT_EQ(o.set, ObjectSet::kMesh);
  EXPECT_EQ(o.mesh.colors.size(), 1u);
  EXPECT_FALSE(o.hints.empty());
}

}  // namespace
}  // namespace grasp::sim
