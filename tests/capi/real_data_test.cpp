// Preprocessing on real captures (the repository's data/), through the public C
// ABI and the camera_files driver: the real stereo cloud of a mug on a table (camera frame, no
// "up" given) and RealSense RGB-D captures with their authors' reference segmentation.
#include <grasp/grasp.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <fstream>
#include <unordered_map>
#include <vector>

#include "../plugins/test_support.h"

namespace {

struct Capture {
  grasp_ctx* ctx = nullptr;
  grasp_camera* camera = nullptr;
  grasp_frame frame = GRASP_FRAME_INIT;
  std::vector<uint8_t> mask;
  grasp_preprocess_result result{};
  int status = GRASP_OK;

  explicit Capture(const std::string& path, const double* grasp_point = nullptr) {
    EXPECT_EQ(grasp_ctx_create(&ctx, GRASP_API_VERSION, nullptr), GRASP_OK);
    const std::string config = "{\"path\": \"" + path + "\"}";
    EXPECT_EQ(grasp_camera_open("camera_files", config.c_str(), &camera), GRASP_OK) << grasp_error_message();
    EXPECT_EQ(grasp_camera_capture(camera, &frame), GRASP_OK) << grasp_error_message();
    mask.assign(size_t(frame.width) * frame.height, 0);
    result.struct_size = sizeof result;
    status = grasp_preprocess(ctx, &frame, grasp_point, nullptr, &result, mask.data());
  }
  ~Capture() {
    grasp_camera_close(camera);
    grasp_ctx_destroy(ctx);
  }
  const float* point(size_t i) const {
    return reinterpret_cast<const float*>(reinterpret_cast<const char*>(frame.xyz) + (i / frame.width) * frame.xyz_stride) +
           3 * (i % frame.width);
  }
  std::vector<Eigen::Vector3d> object_points() const {
    std::vector<Eigen::Vector3d> out;
    for (size_t i = 0; i < mask.size(); ++i)
      if (mask[i]) out.emplace_back(point(i)[0], point(i)[1], point(i)[2]);
    return out;
  }
};

// Object points in the frame implied by the table (z up): their extent.
Eigen::Vector3d extent_up(const Capture& c) {
  Eigen::Matrix4d w;
  for (int i = 0; i < 16; ++i) w(i / 4, i % 4) = c.result.working_from_frame[i];
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& p : c.object_points()) {
    const Eigen::Vector3d q = (w * p.homogeneous()).head<3>();
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return hi - lo;
}

// Share of the points of `a` within `radius` of some point of `b` (brute force on a grid hash).
double covered(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b, double radius) {
  std::unordered_multimap<long long, size_t> grid;
  auto key = [&](const Eigen::Vector3d& p, int dx, int dy, int dz) {
    const long long x = (long long)std::floor(p.x() / radius) + dx, y = (long long)std::floor(p.y() / radius) + dy,
                    z = (long long)std::floor(p.z() / radius) + dz;
    return (x * 73856093LL) ^ (y * 19349663LL) ^ (z * 83492791LL);
  };
  for (size_t i = 0; i < b.size(); ++i) grid.emplace(key(b[i], 0, 0, 0), i);
  size_t hit = 0;
  for (const auto& p : a) {
    bool found = false;
    for (int dx = -1; dx <= 1 && !found; ++dx)
      for (int dy = -1; dy <= 1 && !found; ++dy)
        for (int dz = -1; dz <= 1 && !found; ++dz) {
          auto range = grid.equal_range(key(p, dx, dy, dz));
          for (auto it = range.first; it != range.second && !found; ++it) found = (b[it->second] - p).norm() <= radius;
        }
    hit += found;
  }
  return a.empty() ? 0 : double(hit) / double(a.size());
}

}  // namespace

TEST(RealData, StereoMugOnATable) {
  const std::string data = grasp_test::real_data();
  const std::string pcd = data + "/clouds/pcl/table_scene_mug_stereo_textured.pcd";
  Capture c(pcd);
  ASSERT_EQ(c.status, GRASP_OK) << grasp_error_message();
  ASSERT_EQ(c.frame.coords, uint32_t(GRASP_COORDS_SENSOR));
  // The plane against an independent least-squares fit of the points it calls table, near the
  // object (within 0.4 m of it) so far-away structure cannot tilt the comparison.
  const Eigen::Vector3d n(c.result.table_plane[0], c.result.table_plane[1], c.result.table_plane[2]);
  const Eigen::Vector3d mean(c.result.object_mean[0], c.result.object_mean[1], c.result.object_mean[2]);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  double count = 0;
  for (size_t i = 0; i < c.mask.size(); ++i) {
    const Eigen::Vector3d p(c.point(i)[0], c.point(i)[1], c.point(i)[2]);
    if (!p.allFinite() || std::abs(n.dot(p) + c.result.table_plane[3]) > 0.01 || (p - mean).norm() > 0.4) continue;
    sum += p;
    outer += p * p.transpose();
    count += 1;
  }
  ASSERT_GT(count, 10000);
  const Eigen::Vector3d m = sum / count;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(outer / count - m * m.transpose());
  const Eigen::Vector3d lsq = es.eigenvectors().col(0);
  EXPECT_LT(std::acos(std::min(1.0, std::abs(lsq.dot(n)))) * 180 / M_PI, 1.0);
  // "Up" points towards the camera (the origin of the camera frame).
  EXPECT_GT(c.result.table_plane[3], 0);
  // A mug: 8–15 cm tall, 8–20 cm across with its handle, a few thousand points or more.
  const Eigen::Vector3d e = extent_up(c);
  EXPECT_GT(e.z(), 0.07);
  EXPECT_LT(e.z(), 0.15);
  EXPECT_GT(std::max(e.x(), e.y()), 0.08);
  EXPECT_LT(std::max(e.x(), e.y()), 0.20);
  EXPECT_GT(c.result.kept, 3000u);
  EXPECT_GT(c.result.removed_table, 100000u);

  // A grasp point on the mug finds the same object.
  Capture near(pcd, c.result.object_mean);
  ASSERT_EQ(near.status, GRASP_OK) << grasp_error_message();
  EXPECT_NEAR(double(near.result.kept), double(c.result.kept), 0.02 * c.result.kept);
}

TEST(RealData, RealSenseCapturesMatchTheReferenceSegmentation) {
  const std::string data = grasp_test::real_data();
  for (const char* name : {"blue_mug", "mustard", "cheezit", "sugar", "red_mug"}) {
    const std::string dir = data + "/captures/realsense_tabletop/" + name;
    std::ifstream ref_in(dir + "/object_points.xyz");
    ASSERT_TRUE(ref_in) << dir;
    std::vector<Eigen::Vector3d> reference;
    for (double x, y, z; ref_in >> x >> y >> z;) reference.emplace_back(x, y, z);
    Capture c(dir);
    ASSERT_EQ(c.status, GRASP_OK) << name << ": " << grasp_error_message();
    const std::vector<Eigen::Vector3d> ours = c.object_points();
    // Precision: what we keep is the object. Recall: most of the object is kept (the bottom
    // ε_T = 1 cm touching the table goes with the table).
    const double precision = covered(ours, reference, 0.004), recall = covered(reference, ours, 0.004);
    EXPECT_GT(precision, 0.97) << name;
    EXPECT_GT(recall, 0.70) << name;
    std::printf("%-9s kept %6zu reference %6zu precision %.3f recall %.3f\n", name, ours.size(), reference.size(),
                precision, recall);
  }
}

// A grasp point on the bare carpet of PCL's Kinect cloud: isolation finds a sliver of the
// floor's noise (35 points in an 18 x 3 pixel box, 1.3 cm above the floor plane), which was
// classified and given a hand pose. It is no object.
TEST(RealData, AGraspPointOnBareCarpetFindsNoObject) {
  const std::string pcd = grasp_test::real_data() + "/clouds/pcl/milk_cartoon_all_small_clorox.pcd";
  const double on_carpet[3] = {0.3447923958301544, -0.7799314856529236, 1.9359999895095825};  // pixel (413, 28)
  Capture c(pcd, on_carpet);
  EXPECT_EQ(c.status, GRASP_E_NO_OBJECT);
  EXPECT_NE(std::string(grasp_error_message()).find("too small to be one: 35 points in a 18x3 pixel box"),
            std::string::npos)
      << grasp_error_message();
  // Without the smallest object's limits the sliver is taken for one.
  grasp_preprocess_options o;
  ASSERT_EQ(grasp_preprocess_options_init(&o, sizeof o), GRASP_OK);
  o.min_object_height = 0;
  o.min_object_pixels = 1;
  grasp_preprocess_result r{};
  r.struct_size = sizeof r;
  ASSERT_EQ(grasp_preprocess(c.ctx, &c.frame, on_carpet, &o, &r, nullptr), GRASP_OK) << grasp_error_message();
  EXPECT_EQ(r.kept, 35u);
  // The objects standing on that floor are still objects.
  Capture largest(pcd);
  ASSERT_EQ(largest.status, GRASP_OK) << grasp_error_message();
  EXPECT_GT(largest.result.kept, 10000u);
}

// The PCL stereo mug with the image cut at column 450 (its box spans columns 315..496): the
// object is reported truncated, with the share of its box's outline on the cut.
TEST(RealData, AMugCutByTheImageBorderIsTruncated) {
  const std::string pcd = grasp_test::real_data() + "/clouds/pcl/table_scene_mug_stereo_textured.pcd";
  Capture whole(pcd);
  ASSERT_EQ(whole.status, GRASP_OK) << grasp_error_message();
  EXPECT_EQ(whole.result.truncated, 0u);
  EXPECT_EQ(whole.result.border_fraction, 0.0);
  ASSERT_LT(whole.result.bbox[0], 450u);
  ASSERT_GT(whole.result.bbox[2], 450u);
  grasp_frame cut = whole.frame;
  cut.width = 450;
  cut.xyz_stride = whole.frame.xyz_stride;
  if (cut.rgb) cut.rgb_stride = whole.frame.rgb_stride ? whole.frame.rgb_stride : size_t(whole.frame.width) * 3;
  grasp_preprocess_result r{};
  r.struct_size = sizeof r;
  ASSERT_EQ(grasp_preprocess(whole.ctx, &cut, whole.result.object_mean, nullptr, &r, nullptr), GRASP_OK)
      << grasp_error_message();
  EXPECT_EQ(r.truncated, 1u);
  EXPECT_EQ(r.bbox[2], 449u);
  EXPECT_GT(r.border_fraction, 0.15);
  EXPECT_LT(r.border_fraction, 0.5);
}

// The camera of each RealSense capture, measured from its organized points alone, is the one
// its intrinsics.json records (the points were deprojected with it), and stands where the
// captures' authors put it: ~0.3 m over the table, pitched ~30-50° down.
TEST(RealData, MeasuredCameraOfRealSenseCapturesIsTheirIntrinsics) {
  const std::string data = grasp_test::real_data();
  for (const char* name : {"blue_mug", "cheezit", "cylinder", "green_bowl", "mustard", "pepper", "red_mug", "sugar",
                           "white_bowl", "white_mug"}) {
    const std::string dir = data + "/captures/realsense_tabletop/" + name;
    std::ifstream in(dir + "/intrinsics.json");
    ASSERT_TRUE(in) << dir;
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto number = [&](const char* key) {
      const size_t at = text.find(std::string("\"") + key + "\"");
      EXPECT_NE(at, std::string::npos) << key;
      return std::stod(text.substr(text.find(':', at) + 1));
    };
    Capture c(dir);
    ASSERT_EQ(c.status, GRASP_OK) << name << ": " << grasp_error_message();
    grasp_camera_geometry g;
    ASSERT_EQ(grasp_camera_geometry_init(&g, sizeof g), GRASP_OK);
    ASSERT_EQ(grasp_measure_camera(c.ctx, &c.frame, nullptr, &g), GRASP_OK) << name << ": " << grasp_error_message();
    EXPECT_EQ(g.source, uint32_t(GRASP_CAMERA_SOURCE_MEASURED));
    EXPECT_EQ(g.width, 640u);
    EXPECT_EQ(g.height, 480u);
    EXPECT_NEAR(g.fx, number("fx"), 0.001 * number("fx")) << name;
    EXPECT_NEAR(g.fy, number("fy"), 0.001 * number("fy")) << name;
    EXPECT_NEAR(g.cx, number("cx"), 0.5) << name;
    EXPECT_NEAR(g.cy, number("cy"), 0.5) << name;
    EXPECT_LT(g.reprojection_rms, 0.05) << name;
    // The optical frame is the frame's own (a sensor-frame capture).
    EXPECT_NEAR(g.camera_pose[3], 0, 1e-3);
    EXPECT_NEAR(g.camera_pose[7], 0, 1e-3);
    EXPECT_NEAR(g.camera_pose[11], 0, 1e-3);
    EXPECT_NEAR(g.camera_pose[0] + g.camera_pose[5] + g.camera_pose[10], 3, 1e-4);
    EXPECT_GT(g.height_above_table, 0.15) << name;
    EXPECT_LT(g.height_above_table, 0.6) << name;
    EXPECT_GT(g.pitch, 15 * M_PI / 180) << name;
    EXPECT_LT(g.pitch, 70 * M_PI / 180) << name;
    std::printf("%-10s fx %.2f (file %.2f) cx %.2f cy %.2f rms %.4f px  height %.3f m pitch %.1f deg roll %.1f deg "
                "object %.3f m depth %.2f-%.2f m\n",
                name, g.fx, number("fx"), g.cx, g.cy, g.reprojection_rms, g.height_above_table, g.pitch * 180 / M_PI,
                g.roll * 180 / M_PI, g.object_distance, g.min_depth, g.max_depth);
  }
}
