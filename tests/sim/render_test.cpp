// Rendering: exact geometry without noise, noise statistics against the model's parameters,
// determinism, meshes vs procedural shapes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <thread>

#include "core/error.h"
#include "sim/grasp_check.h"
#include "sim/mesh_io.h"
#include "sim/render.h"
#include "sim/teacher.h"
#include "test_scenes.h"

namespace grasp::sim {
namespace {

using testing::box_object;

// A camera 0.1 m above the table at the origin looking horizontally along +x.
Camera horizontal_camera(double height = 0.1) {
  Camera c = camera_preset("bumblebee2_head");
  c.pose = look_at(Eigen::Vector3d(0, 0, height), Eigen::Vector3d(1, 0, height));
  return c;
}

// A box standing with its front face (x = x_face) square to a horizontal camera.
Scene box_scene(double x_face, double size = 0.3) {
  Scene s;
  s.table.size = Eigen::Vector2d(6.0, 4.0);
  s.table.center = Eigen::Vector2d(2.0, 0.0);
  s.camera = horizontal_camera(size / 2);
  s.set_object(box_object(size, 2 * size, size), x_face + size / 2, 0, 0);
  return s;
}

TEST(Render, BoxFaceDepthEqualsGeometryWithoutNoise) {
  const double face = 0.5;
  const Scene s = box_scene(face);
  const RenderedFrame f = render(s, nullptr, 1);
  size_t object_pixels = 0;
  for (size_t i = 0; i < f.label.size(); ++i) {
    if (f.label[i] != kLabelObject) continue;
    ++object_pixels;
    // The camera looks along +x: optical z is the distance to the face, base x its position.
    ASSERT_NEAR(f.depth[i], face, 1e-3) << "pixel " << i;
    ASSERT_NEAR(f.xyz[3 * i], face, 1e-3) << "pixel " << i;
  }
  EXPECT_GT(object_pixels, 50000u);
  // The centre pixel sees the face's centre point.
  const size_t c = size_t(239) * 640 + 319;
  EXPECT_EQ(f.label[c], kLabelObject);
  EXPECT_NEAR(f.xyz[3 * c + 1], 0.0, 1e-3);
  EXPECT_NEAR(f.xyz[3 * c + 2], 0.15, 1e-3);
}

TEST(Render, TablePixelsLieOnTheTablePlane) {
  Scene s;
  s.table.height = 0.72;
  s.camera.pose.translation().z() += 0.72;
  const RenderedFrame f = render(s, nullptr, 1);
  size_t n = 0;
  for (size_t i = 0; i < f.label.size(); ++i) {
    if (f.label[i] != kLabelTable) continue;
    ++n;
    ASSERT_NEAR(f.xyz[3 * i + 2], 0.72, 1e-4);
  }
  EXPECT_GT(n, 100000u);
}

TEST(Render, LabelsSeparateObjectTableAndBackground) {
  Scene s;
  s.set_object(std::make_shared<const ObjectModel>(make_builtin("coffee_can")), 0.6, 0.0, 0.0);
  const RenderedFrame f = render(s, nullptr, 1);
  size_t count[3] = {0, 0, 0};
  for (size_t i = 0; i < f.label.size(); ++i) {
    ASSERT_LT(f.label[i], 3);
    ++count[f.label[i]];
    const bool measured = std::isfinite(f.xyz[3 * i]);
    EXPECT_EQ(measured, f.label[i] != kLabelBackground);
    if (f.label[i] == kLabelObject) {
      // On the can: within its radius of its axis, between the table and its lid.
      const double dx = f.xyz[3 * i] - 0.6, dy = f.xyz[3 * i + 1];
      ASSERT_LT(std::hypot(dx, dy), 0.0525);
      ASSERT_GT(f.xyz[3 * i + 2], -1e-4);
      ASSERT_LT(f.xyz[3 * i + 2], 0.1401);
    }
  }
  EXPECT_GT(count[kLabelObject], 5000u);
  EXPECT_GT(count[kLabelTable], 100000u);
  EXPECT_GT(count[kLabelBackground], 0u);  // beyond the table's far edge
}

TEST(Render, SameSeedSameFrameOtherSeedOtherFrame) {
  Scene s;
  s.set_object(std::make_shared<const ObjectModel>(make_builtin("mug")), 0.6, 0.05, 1.0);
  const NoiseParams noise;
  const RenderedFrame a = render(s, &noise, 42), b = render(s, &noise, 42), c = render(s, &noise, 43);
  ASSERT_EQ(a.xyz.size(), b.xyz.size());
  EXPECT_EQ(std::memcmp(a.xyz.data(), b.xyz.data(), a.xyz.size() * sizeof(float)), 0);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(a.label, b.label);
  EXPECT_NE(std::memcmp(a.xyz.data(), c.xyz.data(), a.xyz.size() * sizeof(float)), 0);
}

// Only disparity noise: the depth error's standard deviation is z² σ_d / (f b).
NoiseParams disparity_only(double sigma) {
  NoiseParams n;
  n.sigma_disparity = sigma;
  n.dropout = 0;
  n.mixed_pixel = 0;
  n.speckle = 0;
  n.grazing_start = 89.0 * M_PI / 180;
  n.grazing_end = 90.0 * M_PI / 180;
  n.max_disparity = 0;
  n.window_border = 0;
  n.occlusion = false;
  return n;
}

struct Stats {
  double mean = 0, sd = 0;
  size_t n = 0, measured = 0;
};

// Depth error statistics over the box face's interior (away from its edges).
Stats face_stats(const Scene& s, const NoiseParams& noise, double face, uint64_t seed) {
  const RenderedFrame ideal = render(s, nullptr, seed);
  const RenderedFrame f = render(s, &noise, seed);
  double sum = 0, sum2 = 0;
  Stats st;
  for (uint32_t v = 20; v + 20 < f.height; ++v)
    for (uint32_t u = 20; u + 20 < f.width; ++u) {
      const size_t i = size_t(v) * f.width + u;
      if (ideal.label[i] != kLabelObject || std::abs(ideal.depth[i] - face) > 1e-4) continue;
      ++st.n;
      if (!std::isfinite(f.depth[i])) continue;
      ++st.measured;
      const double e = double(f.depth[i]) - face;
      sum += e;
      sum2 += e * e;
    }
  st.mean = sum / double(st.measured);
  st.sd = std::sqrt(sum2 / double(st.measured) - st.mean * st.mean);
  return st;
}

TEST(Noise, DepthNoiseGrowsWithZSquaredAsTheModelSays) {
  const NoiseParams noise = disparity_only(0.5);
  for (double z : {1.0, 2.0}) {
    const Scene s = box_scene(z, 0.6 * z);
    const double expected = z * z * noise.sigma_disparity / (s.camera.fx * s.camera.baseline);
    const Stats st = face_stats(s, noise, z, 7);
    ASSERT_GT(st.measured, 50000u);
    EXPECT_EQ(st.measured, st.n);  // nothing dropped
    EXPECT_NEAR(st.sd, expected, 0.03 * expected) << "z = " << z;
    EXPECT_NEAR(st.mean, 0.0, 0.05 * expected) << "z = " << z;
  }
}

TEST(Noise, DropoutAndSpeckleRatesMatchTheirProbabilities) {
  const Scene s = box_scene(1.0, 0.6);
  NoiseParams noise = disparity_only(0.0);
  noise.dropout = 0.2;
  Stats st = face_stats(s, noise, 1.0, 3);
  EXPECT_NEAR(double(st.measured) / double(st.n), 0.8, 0.01);

  noise.dropout = 0;
  noise.speckle = 0.05;
  const RenderedFrame f = render(s, &noise, 5);
  const RenderedFrame ideal = render(s, nullptr, 5);
  size_t n = 0, outliers = 0;
  for (size_t i = 0; i < f.depth.size(); ++i) {
    if (ideal.label[i] != kLabelObject || std::abs(ideal.depth[i] - 1.0) > 1e-4) continue;
    ++n;
    const double e = std::abs(double(f.depth[i]) - 1.0);
    if (e > 1e-6) {
      ++outliers;
      EXPECT_GE(e, noise.speckle_min - 1e-6);
      EXPECT_LE(e, noise.speckle_max + 1e-6);
    }
  }
  EXPECT_NEAR(double(outliers) / double(n), 0.05, 0.005);
}

TEST(Noise, MatcherRangeLeavesTheLeftBandAndTheBorderUnmeasured) {
  Scene s;
  s.set_object(box_object(0.1, 0.1, 0.2), 0.6, 0, 0);
  NoiseParams noise = disparity_only(0.0);
  noise.max_disparity = 160;
  noise.window_border = 4;
  const RenderedFrame ideal = render(s, nullptr, 1), f = render(s, &noise, 1);
  const double fb = s.camera.fx * s.camera.baseline;
  size_t kept = 0;
  for (uint32_t v = 0; v < f.height; ++v)
    for (uint32_t u = 0; u < f.width; ++u) {
      const size_t i = size_t(v) * f.width + u;
      if (!std::isfinite(ideal.depth[i])) continue;
      const bool inside = u >= 160 && v >= 4 && u + 4 < f.width && v + 4 < f.height && fb / ideal.depth[i] <= 160;
      ASSERT_EQ(std::isfinite(f.depth[i]), inside) << u << ", " << v;
      kept += inside;
    }
  EXPECT_GT(kept, 150000u);
}

TEST(Noise, PointsTheRightCameraCannotSeeAreNotMeasured) {
  Scene s;
  s.set_object(box_object(0.1, 0.1, 0.25), 0.6, 0, 0.4);
  NoiseParams noise = disparity_only(0.0);
  noise.occlusion = true;
  const RenderedFrame ideal = render(s, nullptr, 1), f = render(s, &noise, 1);
  const Eigen::Vector3d right_eye = right_camera(s.camera).pose.translation();
  size_t shadow = 0, checked = 0, seen_anyway = 0;
  for (size_t i = 0; i < f.depth.size(); i += 7) {
    if (ideal.label[i] != kLabelTable) continue;
    // Is the table point hidden from the right camera by the box? Cast a ray to find out.
    const Eigen::Vector3d p(ideal.xyz[3 * i], ideal.xyz[3 * i + 1], ideal.xyz[3 * i + 2]);
    const Eigen::Vector3d to_eye = right_eye - p;
    const double hit = ray_cast(s.world_mesh(), p + 1e-4 * to_eye.normalized(), to_eye.normalized());
    const bool hidden = hit > 0 && hit < to_eye.norm();
    const size_t u = i % f.width;
    if (u < 4 || u + 4 >= f.width) continue;  // the right image's edge
    ++checked;
    if (hidden) {
      ++shadow;
      seen_anyway += std::isfinite(f.depth[i]);
    }
  }
  EXPECT_GT(checked, 10000u);
  EXPECT_GT(shadow, 50u);
  // The right image is sampled at whole pixels: only the shadow's one-pixel rim may disagree.
  EXPECT_LT(double(seen_anyway), 0.05 * double(shadow)) << seen_anyway << " of " << shadow;
}

TEST(Noise, GrazingSurfacesDropOut) {
  // A low camera looking far along the table sees it at every angle from ~60° to ~89°.
  Scene s;
  s.table.size = Eigen::Vector2d(20, 20);
  s.table.center = Eigen::Vector2d(5, 0);
  s.camera.pose = look_at(Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(3, 0, 0));
  s.camera.max_depth = 100;
  const NoiseParams base = disparity_only(0.0);
  NoiseParams noise = base;
  noise.grazing_start = 70 * M_PI / 180;
  noise.grazing_end = 80 * M_PI / 180;
  const RenderedFrame ideal = render(s, nullptr, 1), f = render(s, &noise, 1);
  size_t steep = 0, flat = 0;
  for (uint32_t v = 0; v < f.height; ++v)
    for (uint32_t u = 0; u < f.width; ++u) {
      const size_t i = size_t(v) * f.width + u;
      if (ideal.label[i] != kLabelTable) continue;
      const Eigen::Vector3d p(ideal.xyz[3 * i], ideal.xyz[3 * i + 1], ideal.xyz[3 * i + 2]);
      const Eigen::Vector3d ray = p - s.camera.pose.translation();
      const double theta = std::acos(std::abs(ray.z()) / ray.norm());
      if (theta < noise.grazing_start - 1e-3) {
        ++steep;
        ASSERT_TRUE(std::isfinite(f.depth[i])) << "theta " << theta;
      } else if (theta > noise.grazing_end + 1e-3) {
        ++flat;
        ASSERT_FALSE(std::isfinite(f.depth[i])) << "theta " << theta;
      }
    }
  EXPECT_GT(steep, 1000u);
  EXPECT_GT(flat, 1000u);
}

TEST(Noise, MixedPixelsLieBetweenForegroundAndBackground) {
  // A box in front of the table seen from the head camera: its silhouette against the table.
  Scene s;
  s.set_object(box_object(0.1, 0.1, 0.2), 0.6, 0, 0.3);
  NoiseParams noise = disparity_only(0.0);
  noise.mixed_pixel = 1.0;
  const RenderedFrame ideal = render(s, nullptr, 1), f = render(s, &noise, 1);
  size_t mixed = 0;
  for (size_t i = 0; i < f.depth.size(); ++i) {
    if (!std::isfinite(ideal.depth[i]) || !std::isfinite(f.depth[i])) continue;
    if (std::abs(f.depth[i] - ideal.depth[i]) < 1e-6) continue;
    ++mixed;
    // Only at depth edges: some 4-neighbour is more than edge_threshold away.
    const size_t u = i % f.width, v = i / f.width;
    double jump = 0;
    for (auto [du, dv] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
      const size_t j = (v + dv) * f.width + (u + du);
      jump = std::max(jump, std::abs(double(ideal.depth[j]) - ideal.depth[i]));
    }
    ASSERT_GT(jump, noise.edge_threshold);
  }
  EXPECT_GT(mixed, 50u);
}

// The active-stereo model (noise_preset("active_stereo")), each step alone where it can be.
NoiseParams active_only(double sigma) {
  NoiseParams n = disparity_only(sigma);
  n.model = NoiseModel::kActiveStereo;
  return n;
}

TEST(ActiveNoise, DepthComesInWholeUnitsWithTheModelsSpread) {
  // A box face 0.5 m before a RealSense-like camera: σ_z = z² σ_d / (f b), plus the rounding
  // to millimetres (variance unit² / 12).
  Scene s = box_scene(0.5, 0.3);
  s.camera.fx = s.camera.fy = 615;
  s.camera.baseline = 0.05;
  s.camera.min_depth = 0.17;
  NoiseParams noise = active_only(0.5);
  noise.depth_unit = 0.001;
  noise.disparity_step = 1.0 / 32;
  const double sd_disparity = 0.25 * std::hypot(noise.sigma_disparity, noise.disparity_step / std::sqrt(12.0)) /
                              (s.camera.fx * s.camera.baseline);
  const double expected = std::hypot(sd_disparity, noise.depth_unit / std::sqrt(12.0));
  const Stats st = face_stats(s, noise, 0.5, 11);
  ASSERT_GT(st.measured, 50000u);
  EXPECT_NEAR(st.sd, expected, 0.04 * expected);
  const RenderedFrame f = render(s, &noise, 11);
  for (float z : f.depth)
    if (std::isfinite(z)) {
      ASSERT_NEAR(z * 1000.0, std::round(z * 1000.0), 1e-3) << z;
    }
}

TEST(ActiveNoise, OnlyMatchesPastTheRightImagersEdgeAreLost) {
  // No fixed band of max_disparity columns: a left pixel is lost only when u − f b / z < 0.
  Scene s;
  s.set_object(box_object(0.1, 0.1, 0.2), 0.6, 0, 0);
  const NoiseParams noise = active_only(0.0);
  const RenderedFrame ideal = render(s, nullptr, 1), f = render(s, &noise, 1);
  const double fb = s.camera.fx * s.camera.baseline;
  size_t kept_left = 0;
  for (uint32_t v = 0; v < f.height; ++v)
    for (uint32_t u = 0; u < f.width; ++u) {
      const size_t i = size_t(v) * f.width + u;
      if (!std::isfinite(ideal.depth[i])) continue;
      const bool matched = double(u) - fb / ideal.depth[i] >= 0;
      ASSERT_EQ(std::isfinite(f.depth[i]), matched) << u << ", " << v;
      kept_left += matched && u < 160;
    }
  EXPECT_GT(kept_left, 10000u);  // the passive model's band of 160 columns is measured here
}

TEST(ActiveNoise, PixelsAtDepthEdgesAreDroppedNotMixed) {
  Scene s;
  s.set_object(box_object(0.1, 0.1, 0.2), 0.6, 0, 0.3);
  NoiseParams noise = active_only(0.0);
  noise.mixed_pixel = 1.0;
  const RenderedFrame ideal = render(s, nullptr, 1), f = render(s, &noise, 1);
  size_t edge = 0;
  for (uint32_t v = 1; v + 1 < f.height; ++v)
    for (uint32_t u = 1; u + 1 < f.width; ++u) {
      const size_t i = size_t(v) * f.width + u;
      if (!std::isfinite(ideal.depth[i])) continue;
      double jump = 0;
      for (auto [du, dv] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
        const size_t j = (v + dv) * f.width + (u + du);
        if (std::isfinite(ideal.depth[j])) jump = std::max(jump, std::abs(double(ideal.depth[j]) - ideal.depth[i]));
      }
      if (std::isfinite(f.depth[i])) {
        ASSERT_LE(jump, noise.edge_threshold) << u << ", " << v;  // nothing kept at an edge...
        ASSERT_NEAR(f.depth[i], ideal.depth[i], 1e-6);            // ...and nothing mixed
      } else if (jump > noise.edge_threshold) {
        ++edge;
      }
    }
  EXPECT_GT(edge, 100u);
}

TEST(ActiveNoise, DarkSurfacesDropOutByTheirLuminance) {
  Scene s;
  TriangleMesh m;
  m.append(make_box(0.1, 0.1, 0.2, {0, 0, 0}), Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.1)));
  s.set_object(std::make_shared<const ObjectModel>(make_mesh_object("black_box", std::move(m))), 0.6, 0, 0.3);
  NoiseParams noise = active_only(0.0);
  const RenderedFrame ideal = render(s, nullptr, 1);
  // The measured fraction of `label`'s pixels, and the fraction the model expects from each
  // pixel's luminance: kept with probability 1 − dark_dropout · (1 − L / dark_threshold).
  auto measured = [&](const NoiseParams& n, uint8_t label, double* expected = nullptr) {
    const RenderedFrame f = render(s, &n, 1);
    size_t total = 0, kept = 0;
    double keep = 0;
    const double fb = s.camera.fx * s.camera.baseline;
    for (size_t i = 0; i < f.depth.size(); ++i) {
      if (ideal.label[i] != label || !std::isfinite(ideal.depth[i])) continue;
      if (double(i % f.width) - fb / ideal.depth[i] < 0) continue;  // no match in the right imager
      ++total;
      kept += std::isfinite(f.depth[i]);
      const uint8_t* c = &ideal.rgb[3 * i];
      const double lum = (0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2]) / 255.0;
      keep += lum < n.dark_threshold ? 1 - n.dark_dropout * (1 - lum / n.dark_threshold) : 1.0;
    }
    if (expected) *expected = keep / double(total);
    return double(kept) / double(total);
  };
  EXPECT_EQ(measured(noise, kLabelObject), 1.0);  // dark_dropout 0: colour does not matter
  noise.dark_dropout = 1.0;
  EXPECT_EQ(measured(noise, kLabelObject), 0.0);  // black: lost with probability 1 · (1 − 0)
  double expected = 0;
  noise.dark_dropout = 0.5;
  noise.dark_threshold = 0.6;  // the shaded wood's grain straddles it
  const double table = measured(noise, kLabelTable, &expected);
  EXPECT_LT(expected, 0.999);
  EXPECT_GT(expected, 0.5);
  EXPECT_NEAR(table, expected, 0.005);
  noise.dark_dropout = 1.0;
  noise.dark_threshold = 0.15;
  NoiseParams passive = noise;
  passive.model = NoiseModel::kPassiveStereo;     // the passive model has no dark dropout
  passive.max_disparity = 0;
  EXPECT_EQ(measured(passive, kLabelObject), 1.0);
}

TEST(ActiveNoise, PresetsAreNamedAndValid) {
  EXPECT_NO_THROW(noise_preset("active_stereo").validate());
  EXPECT_EQ(noise_preset("passive_stereo").sigma_disparity, NoiseParams().sigma_disparity);
  EXPECT_THROW(noise_preset("kinect"), Error);
  NoiseParams bad = noise_preset("active_stereo");
  bad.depth_unit = -1;
  EXPECT_THROW(bad.validate(), Error);
}

TEST(Render, MeshFileRendersLikeTheProceduralShape) {
  const ObjectModel mug = make_builtin("mug");
  const std::string path = ::testing::TempDir() + "grasp_sim_mug.obj";
  save_obj(mug.mesh, path);
  MeshLoadOptions o;
  o.recenter = false;
  auto loaded = std::make_shared<const ObjectModel>(make_mesh_object("mug_obj", load_mesh(path, o)));
  std::remove(path.c_str());
  EXPECT_EQ(loaded->mesh.triangle_count(), mug.mesh.triangle_count());

  Scene a, b;
  a.set_object(std::make_shared<const ObjectModel>(mug), 0.6, 0.0, 0.7);
  b.set_object(loaded, 0.6, 0.0, 0.7);
  const RenderedFrame fa = render(a, nullptr, 1), fb = render(b, nullptr, 1);
  size_t object = 0, differ = 0;
  for (size_t i = 0; i < fa.label.size(); ++i) {
    object += fa.label[i] == kLabelObject;
    if (fa.label[i] != fb.label[i]) ++differ;
    if (std::isfinite(fa.depth[i])) {
      ASSERT_TRUE(std::isfinite(fb.depth[i]));
      ASSERT_NEAR(fa.depth[i], fb.depth[i], 1e-5);
    }
  }
  EXPECT_GT(object, 3000u);
  EXPECT_EQ(differ, 0u);
}

TEST(MeshIo, MissingFileIsAnIoError) {
  try {
    load_mesh("/nonexistent/grasp/mesh.obj");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kIo);
  }
}

TEST(MeshIo, YcbDrillStandsUpWithAPoseCorrection) {
  const std::string path = testing::real_data("meshes/ycb/035_power_drill/textured.obj");
  ASSERT_TRUE(std::ifstream(path)) << path << " is missing from the repository";
  MeshLoadOptions o;
  o.correction = Eigen::Affine3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  const TriangleMesh m = load_mesh(path, o);
  EXPECT_GT(m.triangle_count(), 10000u);
  const Eigen::AlignedBox3d b = m.bounds();
  EXPECT_NEAR(b.min().z(), 0.0, 1e-9);
  EXPECT_NEAR(b.max().z(), 0.188, 0.005);  // its y extent lying down becomes its height
  EXPECT_NEAR(b.center().x(), 0.0, 1e-9);
  Scene s;
  s.set_object(std::make_shared<const ObjectModel>(make_mesh_object("drill", m)), 0.6, 0, 0);
  const RenderedFrame f = render(s, nullptr, 1);
  size_t object = 0;
  for (uint8_t l : f.label) object += l == kLabelObject;
  EXPECT_GT(object, 2000u);
}

}  // namespace
}  // namespace grasp::sim

namespace grasp::sim {
namespace {

// Const scenes may be rendered, checked and taught from several threads at once (sim.h).
TEST(Threads, ConcurrentRendersAndTeachersOnOneSceneAgreeWithSerialOnes) {
  Scene s;
  s.set_object(std::make_shared<const ObjectModel>(make_builtin("detergent")), 0.6, 0.0, 0.9);
  const NoiseParams noise;
  const RenderedFrame serial = render(s, &noise, 5);
  TeacherOptions t;
  t.count = 40;
  const std::vector<Eigen::Isometry3d> serial_poses = teach(s, t);
  std::vector<RenderedFrame> frames(4);
  std::vector<std::vector<Eigen::Isometry3d>> poses(4);
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      frames[k] = render(s, &noise, 5);
      poses[k] = teach(s, t);
    });
  for (auto& th : threads) th.join();
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(std::memcmp(frames[k].xyz.data(), serial.xyz.data(), serial.xyz.size() * sizeof(float)), 0);
    EXPECT_EQ(frames[k].label, serial.label);
    ASSERT_EQ(poses[k].size(), serial_poses.size());
    for (size_t i = 0; i < poses[k].size(); ++i) EXPECT_EQ(poses[k][i].matrix(), serial_poses[i].matrix());
  }
}

}  // namespace
}  // namespace grasp::sim
