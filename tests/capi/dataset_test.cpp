// Building datasets through the C ABI: copies, read-back, and every bad argument.
#include <grasp/grasp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace {

struct DatasetDeleter {
  void operator()(grasp_dataset* d) const { grasp_dataset_destroy(d); }
};
using DatasetPtr = std::unique_ptr<grasp_dataset, DatasetDeleter>;

DatasetPtr make_dataset() {
  grasp_dataset* d = nullptr;
  EXPECT_EQ(grasp_dataset_create(&d), GRASP_OK);
  return DatasetPtr(d);
}

// A 4x3 frame whose pixel (u, v) holds (u, v, 1).
struct TestFrame {
  std::vector<float> xyz;
  std::vector<uint8_t> rgb;
  grasp_frame frame = GRASP_FRAME_INIT;
  TestFrame(uint32_t w = 4, uint32_t h = 3, bool color = true) {
    for (uint32_t v = 0; v < h; ++v)
      for (uint32_t u = 0; u < w; ++u) {
        xyz.insert(xyz.end(), {float(u), float(v), 1.f});
        rgb.insert(rgb.end(), {uint8_t(u), uint8_t(v), 7});
      }
    frame.width = w;
    frame.height = h;
    frame.xyz = xyz.data();
    frame.rgb = color ? rgb.data() : nullptr;
  }
};

std::string last_error() { return grasp_error_message(); }

}  // namespace

TEST(Dataset, CreateRefusesNull) { EXPECT_EQ(grasp_dataset_create(nullptr), GRASP_E_INVALID_ARGUMENT); }

TEST(Dataset, ViewsAreCopiedAndReadBack) {
  auto ds = make_dataset();
  TestFrame f;
  uint32_t index = 99;
  ASSERT_EQ(grasp_dataset_add_view(ds.get(), "mug", -M_PI / 2, &f.frame, &index), GRASP_OK)
      << last_error();
  EXPECT_EQ(index, 0u);
  // Overwrite the caller's buffers: the dataset holds its own copy.
  std::fill(f.xyz.begin(), f.xyz.end(), -5.f);
  std::fill(f.rgb.begin(), f.rgb.end(), 0);

  uint32_t cls = 9;
  double alpha = 0;
  grasp_frame out = GRASP_FRAME_INIT;
  ASSERT_EQ(grasp_dataset_get_view(ds.get(), 0, &cls, &alpha, &out), GRASP_OK);
  EXPECT_EQ(cls, 0u);
  EXPECT_NEAR(alpha, 1.5 * M_PI, 1e-12);
  ASSERT_EQ(out.width, 4u);
  ASSERT_EQ(out.height, 3u);
  EXPECT_EQ(out.xyz_stride, 4u * 12u);
  const float* p = reinterpret_cast<const float*>(reinterpret_cast<const char*>(out.xyz) + 2 * out.xyz_stride) + 3 * 3;
  EXPECT_EQ(p[0], 3.f);
  EXPECT_EQ(p[1], 2.f);
  ASSERT_NE(out.rgb, nullptr);
  EXPECT_EQ(out.rgb[2 * out.rgb_stride + 3 * 3 + 2], 7);

  const char* name = nullptr;
  ASSERT_EQ(grasp_dataset_class_name(ds.get(), 0, &name), GRASP_OK);
  EXPECT_STREQ(name, "mug");
}

TEST(Dataset, StridedFramesAreRepacked) {
  auto ds = make_dataset();
  // 2x2 with 5 floats of padding per row.
  std::vector<float> buf(2 * 11, 99.f);
  for (int v = 0; v < 2; ++v)
    for (int u = 0; u < 2; ++u)
      for (int c = 0; c < 3; ++c) buf[v * 11 + u * 3 + c] = float(v * 10 + u + c * 0.5);
  grasp_frame f = GRASP_FRAME_INIT;
  f.width = 2;
  f.height = 2;
  f.xyz = buf.data();
  f.xyz_stride = 11 * sizeof(float);
  ASSERT_EQ(grasp_dataset_add_view(ds.get(), "box", 0, &f, nullptr), GRASP_OK) << last_error();
  grasp_frame out = GRASP_FRAME_INIT;
  ASSERT_EQ(grasp_dataset_get_view(ds.get(), 0, nullptr, nullptr, &out), GRASP_OK);
  EXPECT_EQ(out.xyz_stride, 24u);
  EXPECT_EQ(out.xyz[6], 10.f);  // (0,1).x
  EXPECT_EQ(out.rgb, nullptr);
}

TEST(Dataset, AddViewRejectsBadArgumentsAndStaysUnchanged) {
  auto ds = make_dataset();
  TestFrame good;
  EXPECT_EQ(grasp_dataset_add_view(nullptr, "a", 0, &good.frame, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(last_error().find("grasp_dataset_add_view: dataset is NULL"), std::string::npos) << last_error();
  EXPECT_EQ(grasp_dataset_add_view(ds.get(), nullptr, 0, &good.frame, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_dataset_add_view(ds.get(), "a", 0, nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_dataset_add_view(ds.get(), "", 0, &good.frame, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_dataset_add_view(ds.get(), std::string(256, 'x').c_str(), 0, &good.frame, nullptr),
            GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_dataset_add_view(ds.get(), "a", std::numeric_limits<double>::infinity(), &good.frame,
                                   nullptr),
            GRASP_E_INVALID_ARGUMENT);

  auto bad = [&](auto mutate, int expected, const char* needle) {
    TestFrame f;
    mutate(f.frame);
    uint32_t index = 1234;
    EXPECT_EQ(grasp_dataset_add_view(ds.get(), "a", 0, &f.frame, &index), expected) << needle;
    EXPECT_NE(last_error().find(needle), std::string::npos) << last_error();
    EXPECT_EQ(index, 1234u);
  };
  bad([](grasp_frame& f) { f.xyz = nullptr; }, GRASP_E_INVALID_ARGUMENT, "xyz is NULL");
  bad([](grasp_frame& f) { f.width = 0; }, GRASP_E_INVALID_ARGUMENT, "frame size");
  bad([](grasp_frame& f) { f.height = GRASP_MAX_FRAME_SIDE + 1; }, GRASP_E_INVALID_ARGUMENT, "frame size");
  bad([](grasp_frame& f) { f.xyz_stride = 4; }, GRASP_E_INVALID_ARGUMENT, "xyz_stride");
  bad([](grasp_frame& f) { f.rgb_stride = 3; }, GRASP_E_INVALID_ARGUMENT, "rgb_stride");
  bad([](grasp_frame& f) { f.coords = GRASP_COORDS_SENSOR; }, GRASP_E_INVALID_ARGUMENT, "base coordinates");
  bad([](grasp_frame& f) { f.coords = 17; }, GRASP_E_INVALID_ARGUMENT, "coords");
  bad([](grasp_frame& f) { f.struct_size = sizeof(grasp_frame) + 8; }, GRASP_E_VERSION, "newer");
  bad([](grasp_frame& f) { f.struct_size = 0; }, GRASP_E_INVALID_ARGUMENT, "struct_size");

  uint32_t n = 5;
  ASSERT_EQ(grasp_dataset_view_count(ds.get(), &n), GRASP_OK);
  EXPECT_EQ(n, 0u);
  ASSERT_EQ(grasp_dataset_class_count(ds.get(), &n), GRASP_OK);
  EXPECT_EQ(n, 0u);
}

TEST(Dataset, DemonstrationsRoundTrip) {
  auto ds = make_dataset();
  grasp_demonstration d;
  ASSERT_EQ(grasp_demonstration_init(&d, sizeof d), GRASP_OK);
  const double c = std::cos(0.4), s = std::sin(0.4);
  const double pose[16] = {c, -s, 0, 0.6, s, c, 0, -0.1, 0, 0, 1, 0.9, 0, 0, 0, 1};
  std::memcpy(d.pose, pose, sizeof pose);
  d.class_name = "drill";
  d.alpha = M_PI / 6;
  d.reference = GRASP_DEMO_REF_MEAN;
  d.object_mean[0] = 0.6;
  uint32_t index = 7;
  ASSERT_EQ(grasp_dataset_add_demonstration(ds.get(), &d, &index), GRASP_OK) << last_error();
  EXPECT_EQ(index, 0u);

  grasp_demonstration out = GRASP_DEMONSTRATION_INIT;
  ASSERT_EQ(grasp_dataset_get_demonstration(ds.get(), 0, &out), GRASP_OK);
  EXPECT_STREQ(out.class_name, "drill");
  EXPECT_NE(out.class_name, d.class_name);  // the dataset's own copy
  EXPECT_NEAR(out.alpha, M_PI / 6, 1e-12);
  EXPECT_EQ(out.reference, static_cast<uint32_t>(GRASP_DEMO_REF_MEAN));
  for (int i = 0; i < 16; ++i) EXPECT_DOUBLE_EQ(out.pose[i], pose[i]) << i;
  EXPECT_DOUBLE_EQ(out.object_mean[0], 0.6);
  uint32_t n = 0;
  ASSERT_EQ(grasp_dataset_demonstration_count(ds.get(), &n), GRASP_OK);
  EXPECT_EQ(n, 1u);
}

TEST(Dataset, DemonstrationInitMatchesMacro) {
  const grasp_demonstration macro = GRASP_DEMONSTRATION_INIT;
  grasp_demonstration d;
  std::memset(&d, 0x5A, sizeof d);
  ASSERT_EQ(grasp_demonstration_init(&d, sizeof d), GRASP_OK);
  EXPECT_EQ(std::memcmp(&d, &macro, sizeof d), 0);
}

TEST(Dataset, AddDemonstrationRejectsBadArguments) {
  auto ds = make_dataset();
  grasp_demonstration d = GRASP_DEMONSTRATION_INIT;
  d.class_name = "mug";
  EXPECT_EQ(grasp_dataset_add_demonstration(nullptr, &d, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_dataset_add_demonstration(ds.get(), nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);
  auto bad = [&](auto mutate, int expected, const char* needle) {
    grasp_demonstration x = d;
    mutate(x);
    EXPECT_EQ(grasp_dataset_add_demonstration(ds.get(), &x, nullptr), expected) << needle;
    EXPECT_NE(last_error().find(needle), std::string::npos) << last_error();
  };
  bad([](grasp_demonstration& x) { x.class_name = nullptr; }, GRASP_E_INVALID_ARGUMENT, "class_name is NULL");
  bad([](grasp_demonstration& x) { x.alpha = NAN; }, GRASP_E_INVALID_ARGUMENT, "alpha");
  bad([](grasp_demonstration& x) { x.pose[0] = 2; }, GRASP_E_INVALID_ARGUMENT, "orthonormal");
  bad([](grasp_demonstration& x) { x.pose[0] = -1; }, GRASP_E_INVALID_ARGUMENT, "reflection");
  bad([](grasp_demonstration& x) { x.pose[15] = 0; }, GRASP_E_INVALID_ARGUMENT, "0 0 0 1");
  bad([](grasp_demonstration& x) { x.pose[3] = INFINITY; }, GRASP_E_INVALID_ARGUMENT, "non-finite");
  bad([](grasp_demonstration& x) { x.reference = 5; }, GRASP_E_INVALID_ARGUMENT, "reference");
  bad([](grasp_demonstration& x) { x.reference = GRASP_DEMO_REF_MEAN; x.object_mean[1] = NAN; },
      GRASP_E_INVALID_ARGUMENT, "object_mean");
  bad([](grasp_demonstration& x) { x.struct_size = sizeof x * 2; }, GRASP_E_VERSION, "struct_size");
  uint32_t n = 1;
  ASSERT_EQ(grasp_dataset_demonstration_count(ds.get(), &n), GRASP_OK);
  EXPECT_EQ(n, 0u);
  ASSERT_EQ(grasp_dataset_class_count(ds.get(), &n), GRASP_OK);
  EXPECT_EQ(n, 0u);
}

TEST(Dataset, AccessorsRejectNullAndOutOfRange) {
  auto ds = make_dataset();
  uint32_t n;
  const char* name = nullptr;
  EXPECT_EQ(grasp_dataset_class_count(nullptr, &n), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_dataset_class_count(ds.get(), nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_dataset_view_count(nullptr, &n), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_dataset_demonstration_count(ds.get(), nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_dataset_class_name(ds.get(), 0, &name), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(last_error().find("out of range"), std::string::npos);
  EXPECT_EQ(name, nullptr);
  EXPECT_EQ(grasp_dataset_class_name(ds.get(), 0, nullptr), GRASP_E_INVALID_ARGUMENT);
  grasp_frame f = GRASP_FRAME_INIT;
  EXPECT_EQ(grasp_dataset_get_view(ds.get(), 0, nullptr, nullptr, &f), GRASP_E_INVALID_ARGUMENT);
  grasp_demonstration d = GRASP_DEMONSTRATION_INIT;
  EXPECT_EQ(grasp_dataset_get_demonstration(ds.get(), 0, &d), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_dataset_get_demonstration(ds.get(), 0, nullptr), GRASP_E_INVALID_ARGUMENT);

  TestFrame tf;
  ASSERT_EQ(grasp_dataset_add_view(ds.get(), "a", 0, &tf.frame, nullptr), GRASP_OK);
  f.struct_size = sizeof f + 4;
  EXPECT_EQ(grasp_dataset_get_view(ds.get(), 0, nullptr, nullptr, &f), GRASP_E_VERSION);
  // An older, shorter out struct gets only its own bytes.
  struct {
    grasp_frame f;
    char canary[8];
  } older;
  std::memset(&older, 0x11, sizeof older);
  older.f.struct_size = offsetof(grasp_frame, rgb_stride) + sizeof(size_t);
  ASSERT_EQ(grasp_dataset_get_view(ds.get(), 0, nullptr, nullptr, &older.f), GRASP_OK);
  EXPECT_EQ(older.canary[0], 0x11);
}

TEST(Dataset, DestroyAcceptsNull) { grasp_dataset_destroy(nullptr); }

TEST(Dataset, SavesAndLoadsFolders) {
  auto ds = make_dataset();
  TestFrame f;
  ASSERT_EQ(grasp_dataset_add_view(ds.get(), "mug", 0.25, &f.frame, nullptr), GRASP_OK);
  grasp_demonstration d = GRASP_DEMONSTRATION_INIT;
  d.class_name = "mug";
  d.alpha = 0.25;
  ASSERT_EQ(grasp_dataset_add_demonstration(ds.get(), &d, nullptr), GRASP_OK);
  const std::string dir = testing::TempDir() + "/capi_dataset_folder";
  std::system(("rm -rf '" + dir + "'").c_str());
  ASSERT_EQ(grasp_dataset_save(ds.get(), dir.c_str()), GRASP_OK) << last_error();
  grasp_dataset* back = nullptr;
  ASSERT_EQ(grasp_dataset_load(dir.c_str(), &back), GRASP_OK) << last_error();
  DatasetPtr owned(back);
  uint32_t n = 0;
  ASSERT_EQ(grasp_dataset_view_count(back, &n), GRASP_OK);
  EXPECT_EQ(n, 1u);
  grasp_frame out = GRASP_FRAME_INIT;
  double alpha = 0;
  ASSERT_EQ(grasp_dataset_get_view(back, 0, nullptr, &alpha, &out), GRASP_OK);
  EXPECT_DOUBLE_EQ(alpha, 0.25);
  EXPECT_EQ(out.xyz[3 * 5 + 1], 1.f);  // pixel (1, 1).y
  ASSERT_NE(out.rgb, nullptr);

  grasp_dataset* none = reinterpret_cast<grasp_dataset*>(0x1);
  EXPECT_EQ(grasp_dataset_load((dir + "/missing").c_str(), &none), GRASP_E_IO);
  EXPECT_NE(last_error().find("dataset.json"), std::string::npos) << last_error();
  EXPECT_EQ(none, reinterpret_cast<grasp_dataset*>(0x1));
  EXPECT_EQ(grasp_dataset_load(nullptr, &none), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_dataset_save(ds.get(), nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_dataset_save(ds.get(), "/proc/no/such/place"), GRASP_E_IO);
}

// dataset.json is read as docs/dataset-format.md says: a repeated key, or a "classes" list that
// does not name exactly the records' classes, is a corrupt index naming what is wrong.
TEST(Dataset, AnIndexWithRepeatedKeysOrWrongClassesIsCorrupt) {
  auto ds = make_dataset();
  TestFrame f;
  ASSERT_EQ(grasp_dataset_add_view(ds.get(), "mug", 0.25, &f.frame, nullptr), GRASP_OK);
  ASSERT_EQ(grasp_dataset_add_view(ds.get(), "can", 0.5, &f.frame, nullptr), GRASP_OK);
  const std::string dir = testing::TempDir() + "/capi_dataset_index";
  std::system(("rm -rf '" + dir + "'").c_str());
  ASSERT_EQ(grasp_dataset_save(ds.get(), dir.c_str()), GRASP_OK) << last_error();
  const std::string index = dir + "/dataset.json";
  std::string original;
  {
    FILE* in = std::fopen(index.c_str(), "rb");
    ASSERT_NE(in, nullptr);
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, in)) > 0) original.append(buf, n);
    std::fclose(in);
  }
  const auto load_with = [&](const std::string& text) {
    FILE* out = std::fopen(index.c_str(), "wb");
    std::fwrite(text.data(), 1, text.size(), out);
    std::fclose(out);
    grasp_dataset* back = nullptr;
    const int rc = grasp_dataset_load(dir.c_str(), &back);
    grasp_dataset_destroy(back);
    return rc;
  };
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = original;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? t : t.replace(at, from.size(), to);
  };
  ASSERT_EQ(load_with(original), GRASP_OK) << last_error();
  const size_t classes_at = original.find("\"classes\"");
  ASSERT_NE(classes_at, std::string::npos);
  const size_t classes_end = original.find(']', classes_at) + 1;
  const std::string classes = original.substr(classes_at, classes_end - classes_at);
  // A second "views" (which made eval report 0 views) and a second "version".
  EXPECT_EQ(load_with(replaced(classes, classes + ", \"views\": []")), GRASP_E_CORRUPT);
  EXPECT_NE(last_error().find("the key 'views' appears twice"), std::string::npos) << last_error();
  EXPECT_EQ(load_with(replaced("\"version\"", "\"version\": 1, \"version\"")), GRASP_E_CORRUPT);
  EXPECT_NE(last_error().find("'version' appears twice"), std::string::npos) << last_error();
  // A view of a class the list does not have (it became class 0).
  EXPECT_EQ(load_with(replaced("\"class\": \"can\"", "\"class\": \"zzz\"")), GRASP_E_CORRUPT);
  EXPECT_NE(last_error().find("class 'zzz' is not in \"classes\""), std::string::npos) << last_error();
  // Empty names, a newline in a name, a repeated name, a class without records, too many.
  EXPECT_EQ(load_with(replaced(classes, "\"classes\": [\"mug\", \"can\", \"\"]")), GRASP_E_CORRUPT);
  EXPECT_NE(last_error().find("classes[2]: class name is empty"), std::string::npos) << last_error();
  EXPECT_EQ(load_with(replaced(classes, "\"classes\": [\"mug\", \"can\", \"a\\nb\"]")), GRASP_E_CORRUPT);
  EXPECT_NE(last_error().find("control character"), std::string::npos) << last_error();
  EXPECT_EQ(load_with(replaced(classes, "\"classes\": [\"mug\", \"can\", \"mug\"]")), GRASP_E_CORRUPT);
  EXPECT_NE(last_error().find("lists 'mug' twice"), std::string::npos) << last_error();
  EXPECT_EQ(load_with(replaced(classes, "\"classes\": [\"mug\", \"can\", \"bowl\"]")), GRASP_E_CORRUPT);
  EXPECT_NE(last_error().find("class 'bowl' of \"classes\" has no view or demonstration"), std::string::npos)
      << last_error();
  std::string many = "\"classes\": [\"mug\", \"can\"";
  for (int c = 0; c < 2000; ++c) many += ", \"c" + std::to_string(c) + "\"";
  EXPECT_EQ(load_with(replaced(classes, many + "]")), GRASP_E_CORRUPT);
  EXPECT_NE(last_error().find("lists 2002 classes, more than the 1024"), std::string::npos) << last_error();
  // The classes' order is the list's.
  ASSERT_EQ(load_with(replaced(classes, "\"classes\": [\"can\", \"mug\"]")), GRASP_OK) << last_error();
  grasp_dataset* back = nullptr;
  ASSERT_EQ(grasp_dataset_load(dir.c_str(), &back), GRASP_OK);
  DatasetPtr owned(back);
  const char* first = nullptr;
  ASSERT_EQ(grasp_dataset_class_name(back, 0, &first), GRASP_OK);
  EXPECT_STREQ(first, "can");
}
