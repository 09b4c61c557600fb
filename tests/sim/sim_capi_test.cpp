// The simulator's C ABI (grasp/sim.h) against the public headers and libgrasp.so only:
// *_INIT equals *_init(), argument checks leave outputs untouched, and the whole path
// scene → render → dataset → teacher → grasp check works through it.
#include <grasp/grasp.h>
#include <grasp/sim.h>
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace {

std::string last_error() { return grasp_error_message(); }

struct ObjectDeleter {
  void operator()(grasp_sim_object* o) const { grasp_sim_object_destroy(o); }
};
struct SceneDeleter {
  void operator()(grasp_sim_scene* s) const { grasp_sim_scene_destroy(s); }
};
struct DatasetDeleter {
  void operator()(grasp_dataset* d) const { grasp_dataset_destroy(d); }
};
using ObjectPtr = std::unique_ptr<grasp_sim_object, ObjectDeleter>;
using ScenePtr = std::unique_ptr<grasp_sim_scene, SceneDeleter>;
using DatasetPtr = std::unique_ptr<grasp_dataset, DatasetDeleter>;

ObjectPtr builtin(const char* name) {
  grasp_sim_object* o = nullptr;
  EXPECT_EQ(grasp_sim_object_create_builtin(&o, name), GRASP_OK) << last_error();
  return ObjectPtr(o);
}

ScenePtr scene_with(const grasp_sim_object* object, double theta = 0.0) {
  grasp_sim_scene* s = nullptr;
  EXPECT_EQ(grasp_sim_scene_create(&s, nullptr), GRASP_OK) << last_error();
  if (object) {
    EXPECT_EQ(grasp_sim_scene_set_object(s, object, 0.6, 0.0, theta), GRASP_OK) << last_error();
  }
  return ScenePtr(s);
}

// Packed buffers for a 640x480 render.
struct Buffers {
  std::vector<float> xyz = std::vector<float>(640 * 480 * 3, -7.f);
  std::vector<uint8_t> rgb = std::vector<uint8_t>(640 * 480 * 3, 9);
  std::vector<uint8_t> label = std::vector<uint8_t>(640 * 480, 9);
  grasp_sim_image image = GRASP_SIM_IMAGE_INIT;
  Buffers() {
    image.width = 640;
    image.height = 480;
    image.xyz = xyz.data();
    image.rgb = rgb.data();
    image.label = label.data();
  }
};

template <class T>
void expect_init_matches_macro(int (*init)(T*, uint32_t), const T& macro) {
  T a;
  std::memset(&a, 0xAB, sizeof a);
  ASSERT_EQ(init(&a, sizeof(T)), GRASP_OK) << last_error();
  EXPECT_EQ(std::memcmp(&a, &macro, sizeof(T)), 0);
  T b;
  std::memset(&b, 0, sizeof b);
  EXPECT_EQ(init(&b, sizeof(T) + 8), GRASP_E_VERSION);
  EXPECT_EQ(init(&b, 2), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(init(nullptr, sizeof(T)), GRASP_E_INVALID_ARGUMENT);
}

}  // namespace

TEST(SimCapi, InitFunctionsMatchInitMacros) {
  expect_init_matches_macro<grasp_sim_builtin_info>(grasp_sim_builtin_info_init, GRASP_SIM_BUILTIN_INFO_INIT);
  expect_init_matches_macro<grasp_sim_camera>(grasp_sim_camera_init, GRASP_SIM_CAMERA_INIT);
  expect_init_matches_macro<grasp_sim_scene_options>(grasp_sim_scene_options_init, GRASP_SIM_SCENE_OPTIONS_INIT);
  expect_init_matches_macro<grasp_sim_noise>(grasp_sim_noise_init, GRASP_SIM_NOISE_INIT);
  expect_init_matches_macro<grasp_sim_image>(grasp_sim_image_init, GRASP_SIM_IMAGE_INIT);
  expect_init_matches_macro<grasp_sim_hand>(grasp_sim_hand_init, GRASP_SIM_HAND_INIT);
  expect_init_matches_macro<grasp_sim_grasp_result>(grasp_sim_grasp_result_init, GRASP_SIM_GRASP_RESULT_INIT);
  expect_init_matches_macro<grasp_sim_teacher_options>(grasp_sim_teacher_options_init,
                                                       GRASP_SIM_TEACHER_OPTIONS_INIT);
  expect_init_matches_macro<grasp_sim_dataset_options>(grasp_sim_dataset_options_init,
                                                       GRASP_SIM_DATASET_OPTIONS_INIT);
}

TEST(SimCapi, PresetsEqualTheirDefaults) {
  grasp_sim_camera cam = GRASP_SIM_CAMERA_INIT;
  std::memset(cam.pose, 0, sizeof cam.pose);
  ASSERT_EQ(grasp_sim_camera_preset(&cam, "bumblebee2_head"), GRASP_OK) << last_error();
  const grasp_sim_camera def = GRASP_SIM_CAMERA_INIT;
  EXPECT_EQ(std::memcmp(&cam, &def, sizeof cam), 0);
  ASSERT_EQ(grasp_sim_camera_preset(&cam, "bumblebee2_wide_head"), GRASP_OK);
  EXPECT_EQ(cam.fx, 513.5);
  EXPECT_EQ(grasp_sim_camera_preset(&cam, "kinect"), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(last_error().find("bumblebee2_head"), std::string::npos);

  grasp_sim_hand hand = GRASP_SIM_HAND_INIT;
  hand.friction = 9;
  ASSERT_EQ(grasp_sim_hand_preset(&hand, "barrett"), GRASP_OK);
  const grasp_sim_hand barrett = GRASP_SIM_HAND_INIT;
  EXPECT_EQ(std::memcmp(&hand, &barrett, sizeof hand), 0);
  ASSERT_EQ(grasp_sim_hand_preset(&hand, "panda"), GRASP_OK);
  EXPECT_EQ(hand.max_aperture, 0.08);

  ASSERT_EQ(grasp_sim_camera_preset(&cam, "realsense_d435"), GRASP_OK) << last_error();
  EXPECT_EQ(cam.baseline, 0.05);
  EXPECT_EQ(cam.fx, 615.0);
  EXPECT_NEAR(cam.pose[11], 0.30, 1e-12);  // 0.30 m above the table
}

TEST(SimCapi, NoisePresets) {
  grasp_sim_noise noise;
  ASSERT_EQ(grasp_sim_noise_init(&noise, sizeof noise), GRASP_OK);
  noise.sigma_disparity = 9;
  ASSERT_EQ(grasp_sim_noise_preset(&noise, "passive_stereo"), GRASP_OK) << last_error();
  const grasp_sim_noise passive = GRASP_SIM_NOISE_INIT;
  EXPECT_EQ(std::memcmp(&noise, &passive, sizeof noise), 0);

  ASSERT_EQ(grasp_sim_noise_preset(&noise, "active_stereo"), GRASP_OK) << last_error();
  EXPECT_EQ(noise.model, GRASP_SIM_NOISE_ACTIVE_STEREO);
  EXPECT_EQ(noise.depth_unit, 0.001);
  EXPECT_EQ(noise.max_disparity, 0.0);
  EXPECT_GT(noise.sigma_disparity, 0.0);
  // The preset renders (its values validate) and comes out in whole millimetres.
  grasp_sim_camera cam = GRASP_SIM_CAMERA_INIT;
  ASSERT_EQ(grasp_sim_camera_preset(&cam, "realsense_d435"), GRASP_OK);
  grasp_sim_scene* scene = nullptr;
  ASSERT_EQ(grasp_sim_scene_create(&scene, nullptr), GRASP_OK) << last_error();
  ASSERT_EQ(grasp_sim_scene_set_camera(scene, &cam), GRASP_OK) << last_error();
  Buffers b;
  std::vector<float> depth(640 * 480);
  b.image.depth = depth.data();
  ASSERT_EQ(grasp_sim_render(scene, &noise, 1, &b.image, nullptr), GRASP_OK) << last_error();
  size_t measured = 0;
  for (float z : depth) {
    if (!std::isfinite(z)) continue;
    ++measured;
    ASSERT_NEAR(z * 1000.0, std::round(z * 1000.0), 1e-3) << z;
  }
  EXPECT_GT(measured, 100000u);
  grasp_sim_scene_destroy(scene);

  // A caller without the model fields cannot hold a preset; an unknown name is refused.
  grasp_sim_noise old = GRASP_SIM_NOISE_INIT;
  old.struct_size = offsetof(grasp_sim_noise, occlusion) + sizeof(uint32_t);
  EXPECT_EQ(grasp_sim_noise_preset(&old, "active_stereo"), GRASP_E_VERSION);
  EXPECT_EQ(grasp_sim_noise_preset(&noise, "kinect"), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(last_error().find("active_stereo"), std::string::npos);
  // ...but renders with it: the appended fields take their (passive) defaults.
  ASSERT_EQ(grasp_sim_scene_create(&scene, nullptr), GRASP_OK);
  Buffers d;
  EXPECT_EQ(grasp_sim_render(scene, &old, 1, &d.image, nullptr), GRASP_OK) << last_error();
  noise.reserved = 1;
  EXPECT_EQ(grasp_sim_render(scene, &noise, 1, &d.image, nullptr), GRASP_E_INVALID_ARGUMENT);
  noise.reserved = 0;
  noise.model = 7;
  EXPECT_EQ(grasp_sim_render(scene, &noise, 1, &d.image, nullptr), GRASP_E_INVALID_ARGUMENT);
  grasp_sim_scene_destroy(scene);
}

TEST(SimCapi, CameraLookAt) {
  grasp_sim_camera cam = GRASP_SIM_CAMERA_INIT;
  const double eye[3] = {0, 0, 1}, target[3] = {1, 0, 1};
  ASSERT_EQ(grasp_sim_camera_look_at(&cam, eye, target), GRASP_OK) << last_error();
  EXPECT_NEAR(cam.pose[2], 1.0, 1e-12);   // optical z = base x
  EXPECT_NEAR(cam.pose[3], 0.0, 1e-12);
  EXPECT_NEAR(cam.pose[11], 1.0, 1e-12);  // translation z
  EXPECT_EQ(grasp_sim_camera_look_at(&cam, eye, eye), GRASP_E_INVALID_ARGUMENT);
}

TEST(SimCapi, BuiltinCatalogue) {
  uint32_t n = 0;
  ASSERT_EQ(grasp_sim_builtin_count(&n), GRASP_OK);
  ASSERT_EQ(n, 14u);
  int training = 0;
  // Symmetry from the shapes: round cans and bottles 0, the half-turn bodies 2, the rest 1.
  const std::map<std::string, uint32_t> symmetry = {
      {"coffee_can", 0}, {"plastic_bottle", 0}, {"water_bottle", 0}, {"salt", 0},
      {"mouthwash", 2},  {"detergent", 2},      {"detergent2", 2},   {"shampoo", 2},
      {"dvd_case", 2},   {"box", 2},            {"drill", 1},        {"drill2", 1},
      {"mug", 1},        {"mug2", 1}};
  for (uint32_t i = 0; i < n; ++i) {
    grasp_sim_builtin_info info = GRASP_SIM_BUILTIN_INFO_INIT;
    ASSERT_EQ(grasp_sim_builtin_info_get(i, &info), GRASP_OK) << last_error();
    ASSERT_NE(info.name, nullptr);
    ASSERT_NE(info.similar_to, nullptr);
    ASSERT_EQ(symmetry.count(info.name), 1u) << info.name;
    EXPECT_EQ(info.symmetry, symmetry.at(info.name)) << info.name;
    training += info.set == GRASP_SIM_SET_TRAINING;
    auto o = builtin(info.name);
    const char* name = nullptr;
    ASSERT_EQ(grasp_sim_object_name(o.get(), &name), GRASP_OK);
    EXPECT_STREQ(name, info.name);
  }
  EXPECT_EQ(training, 6);
  grasp_sim_builtin_info info = GRASP_SIM_BUILTIN_INFO_INIT;
  EXPECT_EQ(grasp_sim_builtin_info_get(n, &info), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(info.name, nullptr);
}

TEST(SimCapi, BadObjectArgumentsLeaveOutputsUntouched) {
  grasp_sim_object* sentinel = reinterpret_cast<grasp_sim_object*>(0x1);
  grasp_sim_object* o = sentinel;
  EXPECT_EQ(grasp_sim_object_create_builtin(&o, "teapot"), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(last_error().find("grasp_sim_object_create_builtin"), std::string::npos);
  EXPECT_NE(last_error().find("coffee_can"), std::string::npos);
  EXPECT_EQ(o, sentinel);
  EXPECT_EQ(grasp_sim_object_create_builtin(&o, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_sim_object_create_builtin(nullptr, "mug"), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_sim_object_load(&o, "/nonexistent/mesh.obj", nullptr, nullptr, 0), GRASP_E_IO);
  EXPECT_EQ(o, sentinel);
  const double v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint32_t bad[3] = {0, 1, 3};
  EXPECT_EQ(grasp_sim_object_create_mesh(&o, "tri", v, 3, bad, 1), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(o, sentinel);
  grasp_sim_object_destroy(nullptr);
  grasp_sim_scene_destroy(nullptr);
}

TEST(SimCapi, MeshSavedAndLoadedRendersLikeTheBuiltin) {
  auto mug = builtin("mug");
  const std::string path = ::testing::TempDir() + "grasp_sim_capi_mug.obj";
  ASSERT_EQ(grasp_sim_object_save_obj(mug.get(), path.c_str()), GRASP_OK) << last_error();
  grasp_sim_object* loaded = nullptr;
  ASSERT_EQ(grasp_sim_object_load(&loaded, path.c_str(), nullptr, nullptr, 0), GRASP_OK) << last_error();
  ObjectPtr owner(loaded);
  std::remove(path.c_str());
  const char* name = nullptr;
  ASSERT_EQ(grasp_sim_object_name(loaded, &name), GRASP_OK);
  EXPECT_STREQ(name, "grasp_sim_capi_mug");
  uint32_t ta = 0, tb = 0;
  double lo[3], hi[3];
  ASSERT_EQ(grasp_sim_object_geometry(mug.get(), &ta, lo, hi), GRASP_OK);
  ASSERT_EQ(grasp_sim_object_geometry(loaded, &tb, nullptr, nullptr), GRASP_OK);
  EXPECT_EQ(ta, tb);
  EXPECT_NEAR(lo[2], 0.0, 1e-12);

  auto sa = scene_with(mug.get(), 0.5), sb = scene_with(loaded, 0.5);
  Buffers a, b;
  ASSERT_EQ(grasp_sim_render(sa.get(), nullptr, 1, &a.image, nullptr), GRASP_OK) << last_error();
  ASSERT_EQ(grasp_sim_render(sb.get(), nullptr, 1, &b.image, nullptr), GRASP_OK) << last_error();
  EXPECT_EQ(a.label, b.label);
  for (size_t i = 0; i < a.xyz.size(); ++i) {
    if (std::isnan(a.xyz[i])) {
      ASSERT_TRUE(std::isnan(b.xyz[i]));
    } else {
      ASSERT_NEAR(a.xyz[i], b.xyz[i], 1e-5);
    }
  }
}

TEST(SimCapi, AMeshLoadsItsOwnFileAndNothingElse) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "grasp_sim_capi_mtllib";
  fs::remove_all(dir);
  fs::create_directories(dir / "meshes");
  // The OBJ names a material library outside its folder; the library is a FIFO, so that a
  // reader opening it is seen (a writer's non-blocking open succeeds only while one reads).
  const fs::path outside = dir / "outside.mtl";
  ASSERT_EQ(::mkfifo(outside.c_str(), 0600), 0);
  const fs::path obj = dir / "meshes" / "tetra.obj";
  {
    FILE* f = std::fopen(obj.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("mtllib ../outside.mtl\nusemtl any\nv 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\n"
               "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
               f);
    std::fclose(f);
  }
  std::atomic<bool> done{false}, opened{false};
  std::thread watcher([&] {
    while (!done) {
      const int fd = ::open(outside.c_str(), O_WRONLY | O_NONBLOCK);
      if (fd >= 0) {  // someone reads it: say so, and let them go on (EOF)
        opened = true;
        ::close(fd);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  grasp_sim_object* loaded = nullptr;
  const int rc = grasp_sim_object_load(&loaded, obj.c_str(), nullptr, nullptr, 0);
  done = true;
  watcher.join();
  EXPECT_EQ(rc, GRASP_OK) << last_error();  // the geometry, without the material
  ObjectPtr owner(loaded);
  EXPECT_FALSE(opened) << "the OBJ's mtllib outside its folder was opened";
  // The mesh path itself: a FIFO or a device is refused, not opened.
  grasp_sim_object* none = reinterpret_cast<grasp_sim_object*>(0x1);
  EXPECT_EQ(grasp_sim_object_load(&none, outside.c_str(), "x", nullptr, 0), GRASP_E_IO);
  EXPECT_NE(last_error().find("not a regular file"), std::string::npos) << last_error();
  EXPECT_EQ(grasp_sim_object_load(&none, "/dev/zero", "x", nullptr, 0), GRASP_E_IO);
  EXPECT_EQ(none, reinterpret_cast<grasp_sim_object*>(0x1));
  // A file that is no mesh: the error quotes at most 160 bytes of the importer's words (which
  // quote the offending token whole: here 1,200 bytes of it).
  const auto write_file = [](const fs::path& p, const char* text) {
    FILE* f = std::fopen(p.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(text, f);
    std::fclose(f);
  };
  const fs::path junk = dir / "junk.stl";
  std::string token;
  for (int k = 0; k < 200; ++k) token += "SECRET";
  write_file(junk, ("solid x\nfacet normal " + token + "\n").c_str());
  EXPECT_EQ(grasp_sim_object_load(&none, junk.c_str(), "x", nullptr, 0), GRASP_E_IO);
  EXPECT_NE(last_error().find("SECRET"), std::string::npos) << last_error();
  EXPECT_LT(last_error().size(), 400u) << last_error();
  // PLY headers the importer would loop on forever: refused before it reads them.
  const fs::path bad_count = dir / "count.ply", endless = dir / "endless.ply";
  write_file(bad_count, "ply\nformat ascii 1.0\nelement vertex SECRET\nend_header\n");
  EXPECT_EQ(grasp_sim_object_load(&none, bad_count.c_str(), "x", nullptr, 0), GRASP_E_IO);
  EXPECT_NE(last_error().find("line 3 is not PLY header syntax"), std::string::npos) << last_error();
  write_file(endless, "ply\nformat ascii 1.0\nelement vertex 3\n");
  EXPECT_EQ(grasp_sim_object_load(&none, endless.c_str(), "x", nullptr, 0), GRASP_E_IO);
  EXPECT_NE(last_error().find("no end_header"), std::string::npos) << last_error();
  // A face indexing past the vertices: the importer's later steps asserted and aborted the host
  // (found by fuzz_mesh_folder); the scene is validated first and refused.
  const fs::path past = dir / "past.ply";
  write_file(past, "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                   "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                   "0 0 0\n0.1 0 0\n0 0.1 0\n3 0 1 3\n");
  EXPECT_EQ(grasp_sim_object_load(&none, past.c_str(), "x", nullptr, 0), GRASP_E_IO);
  EXPECT_NE(last_error().find("cannot read mesh"), std::string::npos) << last_error();
  EXPECT_EQ(none, reinterpret_cast<grasp_sim_object*>(0x1));
  fs::remove_all(dir);
}

TEST(SimCapi, ObjectMassIsCopiedOnWriteAndReachesTheScene) {
  auto mug = builtin("mug");
  double kg = -1;
  ASSERT_EQ(grasp_sim_object_mass(mug.get(), &kg), GRASP_OK);
  EXPECT_EQ(kg, 0.0);  // not known for a built-in
  auto before = scene_with(mug.get());
  ASSERT_EQ(grasp_sim_object_set_mass(mug.get(), 0.118), GRASP_OK) << last_error();
  ASSERT_EQ(grasp_sim_object_mass(mug.get(), &kg), GRASP_OK);
  EXPECT_EQ(kg, 0.118);
  auto after = scene_with(mug.get());
  ASSERT_EQ(grasp_sim_scene_object_mass(after.get(), &kg), GRASP_OK) << last_error();
  EXPECT_EQ(kg, 0.118);
  ASSERT_EQ(grasp_sim_scene_object_mass(before.get(), &kg), GRASP_OK);
  EXPECT_EQ(kg, 0.0);  // the scene placed before keeps the object it was given
  for (const double bad : {-0.1, 1001.0, double(NAN), double(INFINITY)}) {
    EXPECT_EQ(grasp_sim_object_set_mass(mug.get(), bad), GRASP_E_INVALID_ARGUMENT);
    EXPECT_NE(last_error().find("mass"), std::string::npos) << last_error();
  }
  ASSERT_EQ(grasp_sim_object_mass(mug.get(), &kg), GRASP_OK);
  EXPECT_EQ(kg, 0.118);  // a refused mass changes nothing
  EXPECT_EQ(grasp_sim_object_set_mass(nullptr, 1), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_sim_object_mass(mug.get(), nullptr), GRASP_E_INVALID_ARGUMENT);
  auto empty = scene_with(nullptr);
  EXPECT_EQ(grasp_sim_scene_object_mass(empty.get(), &kg), GRASP_E_NO_OBJECT);
}

TEST(SimCapi, FreeObjectPoseRendersAsTheTableStanding) {
  auto box = builtin("box");
  auto standing = scene_with(box.get(), 0.5);
  double pose[16];
  ASSERT_EQ(grasp_sim_scene_object_pose(standing.get(), pose), GRASP_OK);
  auto free_pose = scene_with(nullptr);
  ASSERT_EQ(grasp_sim_scene_set_object_pose(free_pose.get(), box.get(), pose), GRASP_OK) << last_error();
  Buffers a, b;
  ASSERT_EQ(grasp_sim_render(standing.get(), nullptr, 1, &a.image, nullptr), GRASP_OK) << last_error();
  ASSERT_EQ(grasp_sim_render(free_pose.get(), nullptr, 1, &b.image, nullptr), GRASP_OK) << last_error();
  EXPECT_EQ(a.label, b.label);
  // Lifted 10 cm and tilted: it is drawn higher (fewer object pixels low in the image).
  double lifted[16];
  std::memcpy(lifted, pose, sizeof lifted);
  lifted[11] += 0.10;
  ASSERT_EQ(grasp_sim_scene_set_object_pose(free_pose.get(), box.get(), lifted), GRASP_OK) << last_error();
  double got[16];
  ASSERT_EQ(grasp_sim_scene_object_pose(free_pose.get(), got), GRASP_OK);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(got[i], lifted[i]);
  ASSERT_EQ(grasp_sim_render(free_pose.get(), nullptr, 1, &b.image, nullptr), GRASP_OK) << last_error();
  EXPECT_NE(a.label, b.label);
  double sheared[16];
  std::memcpy(sheared, pose, sizeof sheared);
  sheared[1] += 0.3;
  EXPECT_EQ(grasp_sim_scene_set_object_pose(free_pose.get(), box.get(), sheared), GRASP_E_INVALID_ARGUMENT);
  ASSERT_EQ(grasp_sim_scene_object_pose(free_pose.get(), got), GRASP_OK);
  EXPECT_EQ(got[11], lifted[11]);  // the refused pose changed nothing
  EXPECT_EQ(grasp_sim_scene_set_object_pose(free_pose.get(), box.get(), nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_sim_scene_set_object_pose(free_pose.get(), nullptr, pose), GRASP_E_INVALID_ARGUMENT);
}

TEST(SimCapi, RenderIntoStridedBuffersAndAddTheFrameToADataset) {
  auto can = builtin("coffee_can");
  auto scene = scene_with(can.get());
  // Rows padded by 16 pixels.
  const size_t xs = (640 + 16) * 12, cs = (640 + 16) * 3, ls = 640 + 16;
  std::vector<float> xyz(xs / 4 * 480, -7.f);
  std::vector<uint8_t> rgb(cs * 480), label(ls * 480, 9);
  std::vector<float> depth(640 * 480);
  grasp_sim_image img = GRASP_SIM_IMAGE_INIT;
  img.width = 640;
  img.height = 480;
  img.xyz = xyz.data();
  img.xyz_stride = xs;
  img.rgb = rgb.data();
  img.rgb_stride = cs;
  img.label = label.data();
  img.label_stride = ls;
  img.depth = depth.data();
  grasp_frame frame = GRASP_FRAME_INIT;
  const grasp_sim_noise noise = GRASP_SIM_NOISE_INIT;
  ASSERT_EQ(grasp_sim_render(scene.get(), &noise, 3, &img, &frame), GRASP_OK) << last_error();
  EXPECT_EQ(frame.width, 640u);
  EXPECT_EQ(frame.height, 480u);
  EXPECT_EQ(frame.coords, static_cast<uint32_t>(GRASP_COORDS_BASE));
  EXPECT_EQ(frame.xyz, xyz.data());
  EXPECT_EQ(frame.xyz_stride, xs);
  EXPECT_EQ(frame.rgb_stride, cs);
  size_t object = 0;
  for (uint32_t v = 0; v < 480; ++v)
    for (uint32_t u = 0; u < 640; ++u) {
      const uint8_t l = label[v * ls + u];
      ASSERT_LE(l, GRASP_SIM_LABEL_OBJECT);
      object += l == GRASP_SIM_LABEL_OBJECT;
    }
  EXPECT_GT(object, 5000u);
  EXPECT_EQ(xyz[640 * 3], -7.f);  // the padding is not written
  EXPECT_EQ(label[640], 9);

  grasp_dataset* ds = nullptr;
  ASSERT_EQ(grasp_dataset_create(&ds), GRASP_OK);
  DatasetPtr owner(ds);
  ASSERT_EQ(grasp_dataset_add_view(ds, "coffee_can", 0.0, &frame, nullptr), GRASP_OK) << last_error();
}

TEST(SimCapi, RenderRefusesBadBuffersWithoutWriting) {
  auto scene = scene_with(nullptr);
  Buffers b;
  b.image.width = 320;
  grasp_frame frame = GRASP_FRAME_INIT;
  EXPECT_EQ(grasp_sim_render(scene.get(), nullptr, 1, &b.image, &frame), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(last_error().find("640x480"), std::string::npos);
  b.image.width = 640;
  b.image.xyz_stride = 100;
  EXPECT_EQ(grasp_sim_render(scene.get(), nullptr, 1, &b.image, &frame), GRASP_E_INVALID_ARGUMENT);
  b.image.xyz_stride = 0;
  grasp_sim_noise noise = GRASP_SIM_NOISE_INIT;
  noise.dropout = 2;
  EXPECT_EQ(grasp_sim_render(scene.get(), &noise, 1, &b.image, &frame), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(last_error().find("dropout"), std::string::npos);
  noise.struct_size = sizeof(noise) + 8;
  EXPECT_EQ(grasp_sim_render(scene.get(), &noise, 1, &b.image, &frame), GRASP_E_VERSION);
  EXPECT_EQ(grasp_sim_render(nullptr, nullptr, 1, &b.image, &frame), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(b.xyz[0], -7.f);
  EXPECT_EQ(b.label[0], 9);
  EXPECT_EQ(frame.xyz, nullptr);
  // The table alone renders.
  ASSERT_EQ(grasp_sim_render(scene.get(), nullptr, 1, &b.image, &frame), GRASP_OK) << last_error();
  EXPECT_EQ(b.label[240 * 640 + 320], GRASP_SIM_LABEL_TABLE);
}

TEST(SimCapi, SameSeedSameFrame) {
  auto mug = builtin("mug");
  auto scene = scene_with(mug.get(), 1.2);
  Buffers a, b;
  const grasp_sim_noise noise = GRASP_SIM_NOISE_INIT;
  ASSERT_EQ(grasp_sim_render(scene.get(), &noise, 11, &a.image, nullptr), GRASP_OK);
  ASSERT_EQ(grasp_sim_render(scene.get(), &noise, 11, &b.image, nullptr), GRASP_OK);
  EXPECT_EQ(std::memcmp(a.xyz.data(), b.xyz.data(), a.xyz.size() * sizeof(float)), 0);
}

TEST(SimCapi, SceneOptionsCameraAndArm) {
  grasp_sim_scene_options o = GRASP_SIM_SCENE_OPTIONS_INIT;
  o.table_height = 0.75;
  o.arm = "ur5";
  grasp_sim_scene* s = nullptr;
  ASSERT_EQ(grasp_sim_scene_create(&s, &o), GRASP_OK) << last_error();
  ScenePtr owner(s);
  const char* preset = nullptr;
  double base[16];
  ASSERT_EQ(grasp_sim_scene_arm(s, &preset, base), GRASP_OK);
  EXPECT_STREQ(preset, "ur5");
  EXPECT_NEAR(base[0], -1.0, 1e-12);  // rotated 180° about z
  auto box = builtin("box");
  ASSERT_EQ(grasp_sim_scene_set_object(s, box.get(), 0.5, 0.1, 0.3), GRASP_OK);
  box.reset();  // the scene keeps its own reference
  double pose[16];
  ASSERT_EQ(grasp_sim_scene_object_pose(s, pose), GRASP_OK);
  EXPECT_NEAR(pose[3], 0.5, 1e-12);
  EXPECT_NEAR(pose[7], 0.1, 1e-12);
  EXPECT_NEAR(pose[11], 0.75, 1e-12);
  EXPECT_NEAR(pose[0], std::cos(0.3), 1e-12);
  auto can = builtin("coffee_can");
  EXPECT_EQ(grasp_sim_scene_set_object(s, can.get(), 5.0, 0.0, 0.0), GRASP_E_INVALID_ARGUMENT);  // off the table
  EXPECT_EQ(grasp_sim_scene_set_object(s, can.get(), 0.5, NAN, 0.0), GRASP_E_INVALID_ARGUMENT);

  grasp_sim_camera cam = GRASP_SIM_CAMERA_INIT;
  cam.width = 320;
  cam.height = 240;
  cam.cx = 159.5;
  cam.cy = 119.5;
  ASSERT_EQ(grasp_sim_scene_set_camera(s, &cam), GRASP_OK) << last_error();
  grasp_sim_camera back = GRASP_SIM_CAMERA_INIT;
  ASSERT_EQ(grasp_sim_scene_get_camera(s, &back), GRASP_OK);
  EXPECT_EQ(std::memcmp(&cam, &back, sizeof cam), 0);
  cam.pose[0] = 3;  // not a rotation
  EXPECT_EQ(grasp_sim_scene_set_camera(s, &cam), GRASP_E_INVALID_ARGUMENT);
  cam = back;
  cam.fx = -1;
  EXPECT_EQ(grasp_sim_scene_set_camera(s, &cam), GRASP_E_INVALID_ARGUMENT);

  o.arm = "robby";
  grasp_sim_scene* s2 = nullptr;
  EXPECT_EQ(grasp_sim_scene_create(&s2, &o), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(s2, nullptr);
}

TEST(SimCapi, GraspCheckOnACylinder) {
  // A 48-sided cylinder, r = 4 cm, 20 cm tall, from caller arrays.
  std::vector<double> v;
  std::vector<uint32_t> t;
  const int n = 48;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    v.insert(v.end(), {0.04 * std::cos(a), 0.04 * std::sin(a), 0.0, 0.04 * std::cos(a), 0.04 * std::sin(a), 0.2});
  }
  v.insert(v.end(), {0, 0, 0, 0, 0, 0.2});
  for (uint32_t i = 0; i < uint32_t(n); ++i) {
    const uint32_t j = (i + 1) % n;
    t.insert(t.end(), {2 * i, 2 * j, 2 * j + 1, 2 * i, 2 * j + 1, 2 * i + 1, 2u * n, 2 * j, 2 * i, 2u * n + 1,
                       2 * i + 1, 2 * j + 1});
  }
  grasp_sim_object* cyl = nullptr;
  ASSERT_EQ(grasp_sim_object_create_mesh(&cyl, "cylinder", v.data(), uint32_t(v.size() / 3), t.data(),
                                         uint32_t(t.size() / 3)),
            GRASP_OK)
      << last_error();
  ObjectPtr owner(cyl);
  auto scene = scene_with(cyl);
  // Approach along +x at 10 cm, closing along y, x = y × z = -z; palm 1 cm from the surface.
  double pose[16] = {0, 0, 1, 0.55, 0, 1, 0, 0, -1, 0, 0, 0.1, 0, 0, 0, 1};
  grasp_sim_grasp_result r = GRASP_SIM_GRASP_RESULT_INIT;
  ASSERT_EQ(grasp_sim_check_grasp(scene.get(), nullptr, pose, &r), GRASP_OK) << last_error();
  EXPECT_EQ(r.reason, GRASP_SIM_GRASP_OK) << r.message;
  EXPECT_NEAR(r.width, 0.08, 1e-3);
  EXPECT_STREQ(r.message, "");
  pose[11] = 0.015;  // the palm hits the table
  ASSERT_EQ(grasp_sim_check_grasp(scene.get(), nullptr, pose, &r), GRASP_OK);
  EXPECT_EQ(r.reason, GRASP_SIM_GRASP_TABLE_COLLISION);
  EXPECT_STREQ(grasp_sim_grasp_reason_name(r.reason), "table_collision");
  EXPECT_NE(std::strstr(r.message, "table"), nullptr);
  EXPECT_STREQ(grasp_sim_grasp_reason_name(99), "unknown");

  // A guarded approach from far back along the same line puts the palm 1 cm off the surface.
  double far[16];
  std::memcpy(far, pose, sizeof far);
  far[3] = 0.2;
  far[11] = 0.1;
  double placed[16];
  ASSERT_EQ(grasp_sim_approach(scene.get(), nullptr, far, 0.01, placed), GRASP_OK) << last_error();
  EXPECT_NEAR(placed[3], 0.55, 1e-3);
  EXPECT_NEAR(placed[7], 0.0, 1e-12);
  ASSERT_EQ(grasp_sim_check_grasp(scene.get(), nullptr, placed, &r), GRASP_OK);
  EXPECT_EQ(r.reason, GRASP_SIM_GRASP_OK) << r.message;
  far[7] = 0.5;  // beside the object: the palm's path misses it
  placed[0] = 42;
  EXPECT_EQ(grasp_sim_approach(scene.get(), nullptr, far, 0.01, placed), GRASP_E_NO_OBJECT);
  EXPECT_EQ(placed[0], 42);
  far[7] = 0;
  EXPECT_EQ(grasp_sim_approach(scene.get(), nullptr, far, -1, placed), GRASP_E_INVALID_ARGUMENT);

  grasp_sim_grasp_result untouched = GRASP_SIM_GRASP_RESULT_INIT;
  untouched.width = 123;
  pose[0] = 2;  // not rigid
  EXPECT_EQ(grasp_sim_check_grasp(scene.get(), nullptr, pose, &untouched), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(untouched.width, 123);
  pose[0] = 0;
  auto empty = scene_with(nullptr);
  EXPECT_EQ(grasp_sim_check_grasp(empty.get(), nullptr, pose, &untouched), GRASP_E_NO_OBJECT);
  grasp_sim_hand hand = GRASP_SIM_HAND_INIT;
  hand.max_aperture = 0;
  EXPECT_EQ(grasp_sim_check_grasp(scene.get(), &hand, pose, &untouched), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(untouched.width, 123);
}

TEST(SimCapi, TeacherPosesPassTheCheck) {
  auto bottle = builtin("plastic_bottle");
  auto scene = scene_with(bottle.get(), 0.8);
  grasp_sim_teacher_options o = GRASP_SIM_TEACHER_OPTIONS_INIT;
  o.count = 40;
  std::vector<double> poses(16 * 40);
  uint32_t n = 0;
  grasp_dataset* ds = nullptr;
  ASSERT_EQ(grasp_dataset_create(&ds), GRASP_OK);
  DatasetPtr owner(ds);
  ASSERT_EQ(grasp_sim_teach(scene.get(), &o, poses.data(), 40, &n), GRASP_OK) << last_error();
  EXPECT_EQ(n, 40u);
  for (uint32_t i = 0; i < n; ++i) {
    grasp_sim_grasp_result r = GRASP_SIM_GRASP_RESULT_INIT;
    ASSERT_EQ(grasp_sim_check_grasp(scene.get(), nullptr, poses.data() + 16 * i, &r), GRASP_OK);
    EXPECT_EQ(r.reason, GRASP_SIM_GRASP_OK) << r.message;
    // Demonstrations are valid dataset records (rigid tool poses).
    grasp_demonstration d = GRASP_DEMONSTRATION_INIT;
    d.class_name = "plastic_bottle";
    d.reference = GRASP_DEMO_REF_MEAN;
    std::memcpy(d.pose, poses.data() + 16 * i, sizeof d.pose);
    ASSERT_EQ(grasp_dataset_add_demonstration(ds, &d, nullptr), GRASP_OK) << last_error();
  }
  // Capacity bounds the count.
  uint32_t m = 0;
  ASSERT_EQ(grasp_sim_teach(scene.get(), &o, poses.data(), 5, &m), GRASP_OK);
  EXPECT_EQ(m, 5u);
  EXPECT_EQ(grasp_sim_teach(scene.get(), &o, poses.data(), 0, &m), GRASP_E_INVALID_ARGUMENT);
  auto empty = scene_with(nullptr);
  EXPECT_EQ(grasp_sim_teach(empty.get(), &o, poses.data(), 5, &m), GRASP_E_NO_OBJECT);
  EXPECT_EQ(m, 5u);
}

namespace {
// A demonstration filter keeping poses whose approach is not from above (tool z not down), counting
// its calls; `fail` makes it report an I/O error instead.
struct NotFromAbove {
  std::atomic<int> calls{0};
  bool fail = false;
};
int keep_not_from_above(void* user, const grasp_sim_scene* scene, const double pose[16]) {
  auto* f = static_cast<NotFromAbove*>(user);
  ++f->calls;
  if (f->fail) return GRASP_E_IO;
  double kg = -1;
  if (grasp_sim_scene_object_mass(scene, &kg) != GRASP_OK) return GRASP_E_INTERNAL;  // the scene is the taught one
  return pose[10] > -0.5 ? 1 : 0;
}
}  // namespace

TEST(SimCapi, TheTeachersDemoFilterIsTheLastJudgeAndIsBounded) {
  auto bottle = builtin("plastic_bottle");
  auto scene = scene_with(bottle.get());
  grasp_sim_teacher_options o = GRASP_SIM_TEACHER_OPTIONS_INIT;
  EXPECT_EQ(o.demo_filter, nullptr);
  o.count = 20;
  std::vector<double> plain(16 * 20), kept(16 * 20);
  uint32_t n_plain = 0, n_kept = 0;
  ASSERT_EQ(grasp_sim_teach(scene.get(), &o, plain.data(), 20, &n_plain), GRASP_OK) << last_error();
  NotFromAbove f;
  o.demo_filter = keep_not_from_above;
  o.demo_filter_user_data = &f;
  EXPECT_DOUBLE_EQ(o.demo_filter_certain_load, GRASP_SIM_DEMO_FILTER_CERTAIN_LOAD);
  o.demo_filter_certain_load = 0;  // every pose to the filter (the rule would decide the bottle's)
  ASSERT_EQ(grasp_sim_teach(scene.get(), &o, kept.data(), 20, &n_kept), GRASP_OK) << last_error();
  EXPECT_GT(n_kept, 0u);
  for (uint32_t i = 0; i < n_kept; ++i) EXPECT_GT(kept[16 * i + 10], -0.5);  // every kept pose passed it
  EXPECT_LE(f.calls.load(), int(GRASP_SIM_DEMO_FILTER_CALLS_PER_DEMO * 20));
  EXPECT_GE(f.calls.load(), int(n_kept));
  // At most demo_filter_calls calls; with the certain load, the bottle's grips gripped across
  // its middle are kept without asking the filter.
  NotFromAbove few;
  o.demo_filter_user_data = &few;
  o.demo_filter_calls = 5;
  ASSERT_EQ(grasp_sim_teach(scene.get(), &o, kept.data(), 20, &n_kept), GRASP_OK) << last_error();
  EXPECT_EQ(few.calls.load(), 5);
  EXPECT_LE(n_kept, 5u);
  NotFromAbove decided;
  o.demo_filter_user_data = &decided;
  o.demo_filter_certain_load = GRASP_SIM_DEMO_FILTER_CERTAIN_LOAD;
  ASSERT_EQ(grasp_sim_teach(scene.get(), &o, kept.data(), 20, &n_kept), GRASP_OK) << last_error();
  EXPECT_EQ(n_kept, 20u);
  EXPECT_LT(decided.calls.load(), 5);
  o.reserved2 = 1;
  EXPECT_EQ(grasp_sim_teach(scene.get(), &o, kept.data(), 20, &n_kept), GRASP_E_INVALID_ARGUMENT);
  o.reserved2 = 0;
  o.demo_filter_certain_load = 1;
  EXPECT_EQ(grasp_sim_teach(scene.get(), &o, kept.data(), 20, &n_kept), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(last_error().find("certain_load"), std::string::npos) << last_error();
  o.demo_filter_certain_load = 0;
  o.demo_filter_calls = 0;
  // A filter that fails ends the call with its status, writing nothing.
  NotFromAbove failing;
  failing.fail = true;
  o.demo_filter_user_data = &failing;
  uint32_t n = 77;
  EXPECT_EQ(grasp_sim_teach(scene.get(), &o, kept.data(), 20, &n), GRASP_E_IO);
  EXPECT_NE(last_error().find("demonstration filter"), std::string::npos) << last_error();
  EXPECT_EQ(n, 77u);
  EXPECT_EQ(failing.calls.load(), 1);
}

TEST(SimCapi, TeacherKeepsFirmGraspsWithinItsShareOfTheFrictionCone) {
  // The mug, whose side grasps aimed beside its axis meet the wall obliquely: every kept pose
  // has both contact normals within cone_share · atan(μ) of the closing axis.
  auto mug = builtin("mug");
  auto scene = scene_with(mug.get(), 0.3);
  const double cone = std::atan(0.5);  // GRASP_SIM_HAND_INIT's μ
  double widest[2] = {0, 0};
  const double shares[2] = {1.0, 0.4};
  for (int k = 0; k < 2; ++k) {
    grasp_sim_teacher_options o = GRASP_SIM_TEACHER_OPTIONS_INIT;
    EXPECT_DOUBLE_EQ(o.cone_share, 0.7);
    o.count = 60;
    o.cone_share = shares[k];
    std::vector<double> poses(16 * 60);
    uint32_t n = 0;
    ASSERT_EQ(grasp_sim_teach(scene.get(), &o, poses.data(), 60, &n), GRASP_OK) << last_error();
    EXPECT_GE(n, 30u);
    for (uint32_t i = 0; i < n; ++i) {
      grasp_sim_grasp_result r = GRASP_SIM_GRASP_RESULT_INIT;
      ASSERT_EQ(grasp_sim_check_grasp(scene.get(), nullptr, poses.data() + 16 * i, &r), GRASP_OK);
      ASSERT_EQ(r.reason, GRASP_SIM_GRASP_OK) << r.message;
      for (double a : r.normal_angle) {
        EXPECT_LE(a, shares[k] * cone + 1e-9);
        widest[k] = std::max(widest[k], a);
      }
    }
  }
  EXPECT_GT(widest[0], 0.4 * cone);  // without the margin some poses are beyond it
  // Out of range: a clear error, nothing written.
  grasp_sim_teacher_options bad = GRASP_SIM_TEACHER_OPTIONS_INIT;
  std::vector<double> poses(16);
  uint32_t n = 7;
  for (double share : {0.0, -0.5, 1.5, double(NAN)}) {
    bad.cone_share = share;
    EXPECT_EQ(grasp_sim_teach(scene.get(), &bad, poses.data(), 1, &n), GRASP_E_INVALID_ARGUMENT);
    EXPECT_NE(std::string(grasp_error_message()).find("cone_share"), std::string::npos) << grasp_error_message();
    EXPECT_EQ(n, 7u);
  }
}

TEST(SimCapi, TeacherKeepsGraspsThatHoldWithTheObjectTurnedByItsYawMargin) {
  // The mug: a plate on its handle holds where shown and slips off the handle's side when the
  // mug is met a few degrees off. Every pose kept with the default margin, executed as an arm
  // would (grasp_sim_approach), holds with the mug turned ±5°; without the margin some do not.
  auto mug = builtin("mug");
  const double theta = 0.3;
  auto scene = scene_with(mug.get(), theta);
  auto turned_minus = scene_with(mug.get(), theta - 5 * M_PI / 180), turned_plus = scene_with(mug.get(), theta + 5 * M_PI / 180);
  size_t failing[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    grasp_sim_teacher_options o = GRASP_SIM_TEACHER_OPTIONS_INIT;
    EXPECT_DOUBLE_EQ(o.yaw_margin, 5 * M_PI / 180);
    o.count = 80;
    if (k == 1) o.yaw_margin = 0;
    std::vector<double> poses(16 * 80);
    uint32_t n = 0;
    ASSERT_EQ(grasp_sim_teach(scene.get(), &o, poses.data(), 80, &n), GRASP_OK) << last_error();
    EXPECT_GE(n, 40u);
    for (uint32_t i = 0; i < n; ++i)
      for (const auto* s : {turned_minus.get(), turned_plus.get()}) {
        double executed[16];
        grasp_sim_grasp_result r = GRASP_SIM_GRASP_RESULT_INIT;
        const bool holds = grasp_sim_approach(s, nullptr, poses.data() + 16 * i, GRASP_SIM_EXECUTE_STANDOFF, executed) == GRASP_OK &&
                           grasp_sim_check_grasp(s, nullptr, executed, &r) == GRASP_OK && r.reason == GRASP_SIM_GRASP_OK;
        failing[k] += !holds;
      }
  }
  EXPECT_EQ(failing[0], 0u);
  EXPECT_GT(failing[1], 0u);  // the margin is what keeps them
  // A caller built before API minor 8 (a struct without yaw_margin) gets the default.
  grasp_sim_teacher_options old_size = GRASP_SIM_TEACHER_OPTIONS_INIT, full = GRASP_SIM_TEACHER_OPTIONS_INIT;
  old_size.struct_size = offsetof(grasp_sim_teacher_options, yaw_margin);
  old_size.count = full.count = 10;
  std::vector<double> a(160), b(160);
  uint32_t na = 0, nb = 0;
  ASSERT_EQ(grasp_sim_teach(scene.get(), &old_size, a.data(), 10, &na), GRASP_OK) << last_error();
  ASSERT_EQ(grasp_sim_teach(scene.get(), &full, b.data(), 10, &nb), GRASP_OK) << last_error();
  EXPECT_EQ(na, nb);
  EXPECT_EQ(a, b);
  // Out of range: a clear error naming the field, nothing written.
  uint32_t untouched = 7;
  for (double margin : {-0.01, M_PI / 4 + 0.01, double(NAN), double(INFINITY)}) {
    grasp_sim_teacher_options bad = GRASP_SIM_TEACHER_OPTIONS_INIT;
    bad.yaw_margin = margin;
    EXPECT_EQ(grasp_sim_teach(scene.get(), &bad, a.data(), 1, &untouched), GRASP_E_INVALID_ARGUMENT);
    EXPECT_NE(std::string(grasp_error_message()).find("yaw_margin"), std::string::npos) << grasp_error_message();
    EXPECT_EQ(untouched, 7u);
  }
}

namespace {
int cancel_after_two(uint32_t done, uint32_t, void* user) {
  ++*static_cast<int*>(user);
  return done >= 2;
}
}  // namespace

TEST(SimCapi, GenerateDatasetFromObjectsAndCancel) {
  auto mug = builtin("mug");
  auto can = builtin("coffee_can");
  const grasp_sim_object* objects[2] = {mug.get(), can.get()};
  const char* names[2] = {"cup", "can"};
  grasp_sim_dataset_options o = GRASP_SIM_DATASET_OPTIONS_INIT;
  o.view_count = 4;
  o.demo_stride = 2;
  o.demo_scale = 0.05;
  grasp_dataset* ds = nullptr;
  ASSERT_EQ(grasp_dataset_create(&ds), GRASP_OK);
  DatasetPtr owner(ds);
  uint32_t views = 0, demos = 0;
  ASSERT_EQ(grasp_sim_generate_dataset(ds, objects, names, 2, &o, &views, &demos), GRASP_OK) << last_error();
  EXPECT_EQ(views, 8u);
  uint32_t count = 0;
  ASSERT_EQ(grasp_dataset_view_count(ds, &count), GRASP_OK);
  EXPECT_EQ(count, 8u);
  ASSERT_EQ(grasp_dataset_demonstration_count(ds, &count), GRASP_OK);
  EXPECT_EQ(count, demos);
  EXPECT_GT(demos, 20u);
  const char* name = nullptr;
  ASSERT_EQ(grasp_dataset_class_name(ds, 1, &name), GRASP_OK);
  EXPECT_STREQ(name, "can");
  grasp_demonstration d = GRASP_DEMONSTRATION_INIT;
  ASSERT_EQ(grasp_dataset_get_demonstration(ds, 0, &d), GRASP_OK);
  EXPECT_EQ(d.reference, static_cast<uint32_t>(GRASP_DEMO_REF_VIEW));

  int calls = 0;
  o.progress = cancel_after_two;
  o.progress_user_data = &calls;
  EXPECT_EQ(grasp_sim_generate_dataset(ds, nullptr, nullptr, 0, &o, &views, &demos), GRASP_E_CANCELLED);
  EXPECT_EQ(calls, 2);
  ASSERT_EQ(grasp_dataset_view_count(ds, &count), GRASP_OK);
  EXPECT_EQ(count, 8u);  // unchanged

  EXPECT_EQ(grasp_sim_generate_dataset(ds, objects, nullptr, 0, &o, nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);
  const grasp_sim_object* with_null[1] = {nullptr};
  EXPECT_EQ(grasp_sim_generate_dataset(ds, with_null, nullptr, 1, nullptr, nullptr, nullptr),
            GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_sim_generate_dataset(nullptr, nullptr, nullptr, 0, nullptr, nullptr, nullptr),
            GRASP_E_INVALID_ARGUMENT);
}

// A folder of meshes: YCB-style NAME/google_16k/textured.obj and NAME.obj entries in name
// order, the drill stood up, masses from masses.csv; every malformed folder refused by name.
TEST(SimCapi, MeshFolderListsStandsUpAndWeighsItsMeshes) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "grasp_sim_mesh_folder";
  fs::remove_all(dir);
  fs::create_directories(dir / "a_power_drill" / "google_16k");
  auto box = builtin("box");  // 0.06 × 0.12 × 0.20 m (x, y, z)
  ASSERT_EQ(grasp_sim_object_save_obj(box.get(), (dir / "a_power_drill/google_16k/textured.obj").c_str()), GRASP_OK);
  ASSERT_EQ(grasp_sim_object_save_obj(box.get(), (dir / "b_box.obj").c_str()), GRASP_OK);
  std::FILE* f = std::fopen((dir / "notes.txt").c_str(), "w");  // not a mesh: skipped
  ASSERT_NE(f, nullptr);
  std::fclose(f);
  const auto write = [](const fs::path& p, const char* text) {
    std::FILE* out = std::fopen(p.c_str(), "w");
    ASSERT_NE(out, nullptr);
    std::fputs(text, out);
    std::fclose(out);
  };
  write(dir / "masses.csv", "name,mass_kg\n# the drill only\na_power_drill,1.5\n");

  grasp_sim_mesh_folder* folder = nullptr;
  ASSERT_EQ(grasp_sim_mesh_folder_open(&folder, dir.c_str()), GRASP_OK) << last_error();
  std::unique_ptr<grasp_sim_mesh_folder, void (*)(grasp_sim_mesh_folder*)> owner(folder, grasp_sim_mesh_folder_close);
  uint32_t n = 0;
  ASSERT_EQ(grasp_sim_mesh_folder_count(folder, &n), GRASP_OK);
  ASSERT_EQ(n, 2u);
  const char* names[2] = {nullptr, nullptr};
  for (uint32_t i = 0; i < 2; ++i) ASSERT_EQ(grasp_sim_mesh_folder_name(folder, i, &names[i]), GRASP_OK);
  EXPECT_STREQ(names[0], "a_power_drill");
  EXPECT_STREQ(names[1], "b_box");
  const char* untouched = "x";
  EXPECT_EQ(grasp_sim_mesh_folder_name(folder, 2, &untouched), GRASP_E_INVALID_ARGUMENT);
  EXPECT_STREQ(untouched, "x");

  double box_lo[3], box_hi[3];
  ASSERT_EQ(grasp_sim_object_geometry(box.get(), nullptr, box_lo, box_hi), GRASP_OK);
  grasp_sim_object* raw = nullptr;
  ASSERT_EQ(grasp_sim_mesh_folder_load(folder, "a_power_drill", &raw), GRASP_OK) << last_error();
  ObjectPtr drill(raw);
  ASSERT_EQ(grasp_sim_mesh_folder_load(folder, "b_box", &raw), GRASP_OK) << last_error();
  ObjectPtr plain(raw);
  double kg = -1, lo[3], hi[3];
  ASSERT_EQ(grasp_sim_object_mass(drill.get(), &kg), GRASP_OK);
  EXPECT_EQ(kg, 1.5);
  ASSERT_EQ(grasp_sim_object_mass(plain.get(), &kg), GRASP_OK);
  EXPECT_EQ(kg, 0.0);
  const char* name = nullptr;
  ASSERT_EQ(grasp_sim_object_name(drill.get(), &name), GRASP_OK);
  EXPECT_STREQ(name, "a_power_drill");
  // Stood up (+90° about x): its height is the box's depth, its depth the box's height.
  ASSERT_EQ(grasp_sim_object_geometry(drill.get(), nullptr, lo, hi), GRASP_OK);
  EXPECT_NEAR(hi[2] - lo[2], box_hi[1] - box_lo[1], 1e-6);
  EXPECT_NEAR(hi[1] - lo[1], box_hi[2] - box_lo[2], 1e-6);
  EXPECT_NEAR(lo[2], 0.0, 1e-9);
  ASSERT_EQ(grasp_sim_object_geometry(plain.get(), nullptr, lo, hi), GRASP_OK);
  EXPECT_NEAR(hi[2] - lo[2], box_hi[2] - box_lo[2], 1e-6);

  grasp_sim_object* sentinel = reinterpret_cast<grasp_sim_object*>(0x1);
  raw = sentinel;
  EXPECT_EQ(grasp_sim_mesh_folder_load(folder, "c_mug", &raw), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(last_error().find("there are: a_power_drill, b_box"), std::string::npos) << last_error();
  EXPECT_EQ(raw, sentinel);
  EXPECT_EQ(grasp_sim_mesh_folder_load(nullptr, "b_box", &raw), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_sim_mesh_folder_load(folder, nullptr, &raw), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_sim_mesh_folder_count(nullptr, &n), GRASP_E_INVALID_ARGUMENT);
  grasp_sim_mesh_folder_close(nullptr);

  // Refused at open, naming what is wrong; *out untouched.
  const auto refused = [&](const fs::path& d, const std::string& reason) {
    grasp_sim_mesh_folder* out = reinterpret_cast<grasp_sim_mesh_folder*>(0x1);
    EXPECT_EQ(grasp_sim_mesh_folder_open(&out, d.c_str()), GRASP_E_IO) << d;
    EXPECT_NE(last_error().find(reason), std::string::npos) << last_error();
    EXPECT_EQ(out, reinterpret_cast<grasp_sim_mesh_folder*>(0x1));
  };
  refused(dir / "missing", "cannot read folder");
  fs::create_directories(dir / "empty");
  refused(dir / "empty", "no meshes");
  write(dir / "masses.csv", "name,mass_kg\na_power_drill,heavy\n");
  refused(dir, "masses.csv:2");
  // Strict masses: hexadecimal, infinity, zero, absurdly small, and a huge line (quoted short).
  for (const auto& [line, reason] : std::vector<std::pair<std::string, std::string>>{
           {"a_power_drill,0x10", "not a decimal number"},
           {"a_power_drill,inf", "not a decimal number"},
           {"a_power_drill,0", "0 kg is no mass"},
           {"a_power_drill,1e-300", "outside [0.0001, 1000] kg"},
           {"a_power_drill,1e30", "outside [0.0001, 1000] kg"},
           {"a_power_drill," + std::string(1 << 20, '9'), "bytes, more than"}}) {
    write(dir / "masses.csv", (line + "\n").c_str());
    refused(dir, reason);
    EXPECT_LT(last_error().size(), 400u) << "the message quotes a long line whole";
  }
  write(dir / "masses.csv", ("a_power_drill," + std::string(5000, '1') + "x\n").c_str());
  refused(dir, "(5015 bytes)");
  // Not a regular file: refused, not ignored (a FIFO would block, /dev/zero never end).
  fs::remove(dir / "masses.csv");
  ASSERT_EQ(::mkfifo((dir / "masses.csv").c_str(), 0600), 0);
  refused(dir, "not a regular file");
  fs::remove(dir / "masses.csv");
  fs::create_symlink("/dev/zero", dir / "masses.csv");
  refused(dir, "not a regular file");
  fs::remove(dir / "masses.csv");
  write(dir / "masses.csv", "a_power_drill,1.5\na_power_dril,1.5\n");  // a typo: no such mesh
  refused(dir, "masses.csv names \"a_power_dril\", which is no mesh");
  write(dir / "masses.csv", "a_power_drill,1.5\n");
  fs::create_directories(dir / "b_box");
  ASSERT_EQ(grasp_sim_object_save_obj(box.get(), (dir / "b_box/textured.obj").c_str()), GRASP_OK);
  refused(dir, "two meshes named \"b_box\"");
  EXPECT_EQ(grasp_sim_mesh_folder_open(nullptr, dir.c_str()), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_sim_mesh_folder_open(&folder, nullptr), GRASP_E_INVALID_ARGUMENT);
  fs::remove_all(dir);
}
