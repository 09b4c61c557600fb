#include "core/dataset_io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdio>
#include <fstream>

#include "core/error.h"
#include "status_of.h"
#include "training_set.h"

using namespace grasp;
using grasp::test::status_of;

namespace {

std::string scratch(const std::string& name) {
  const std::string dir = testing::TempDir() + "/grasp_dsio_" + name;
  std::system(("rm -rf '" + dir + "'").c_str());
  return dir;
}


Dataset small() {
  Dataset ds;
  std::vector<float> xyz = {0, 0, 0, 1, 2, 3, NAN, NAN, NAN, 0.5f, -0.25f, 1e-3f, 4, 5, 6, 7, 8, 9};
  std::vector<uint8_t> rgb(18);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = uint8_t(i * 13);
  ds.add_view("mug", 0.5, Frame(3, 2, Coords::kBase, xyz, rgb));
  ds.add_view("can, tall", 1.5, Frame(3, 2, Coords::kBase, xyz));
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
  pose.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  pose.topRightCorner<3, 1>() = Eigen::Vector3d(0.1, 0.2, 0.3);
  ds.add_demonstration("mug", 0.5, pose, DemoReference::kView, {});
  ds.add_demonstration("mug", 0.5, pose, DemoReference::kMean, Eigen::Vector3d(0.6, 0.1, 0.05));
  ds.add_demonstration("can, tall", 1.5, pose, DemoReference::kView, {});
  ds.add_demonstration("say \"cheese\"", 0, pose, DemoReference::kView, {});
  return ds;
}

}  // namespace

TEST(DatasetIo, RoundTripsExactly) {
  const std::string dir = scratch("roundtrip");
  Dataset ds = small();
  save_dataset(ds, dir);
  const Dataset back = load_dataset(dir);
  ASSERT_EQ(back.view_count(), 2u);
  ASSERT_EQ(back.demonstration_count(), 4u);
  EXPECT_EQ(back.class_name(1), "can, tall");
  EXPECT_EQ(back.class_name(back.demonstration(3).class_id), "say \"cheese\"");
  EXPECT_EQ(back.class_name(back.demonstration(2).class_id), "can, tall");
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.view(i).alpha, ds.view(i).alpha);
    const auto& a = back.view(i).frame.xyz();
    const auto& b = ds.view(i).frame.xyz();
    ASSERT_EQ(a.size(), b.size());
    for (size_t k = 0; k < a.size(); ++k)
      EXPECT_TRUE((std::isnan(a[k]) && std::isnan(b[k])) || a[k] == b[k]) << k;
    EXPECT_EQ(back.view(i).frame.rgb(), ds.view(i).frame.rgb());
  }
  EXPECT_EQ(back.demonstration(0).pose, ds.demonstration(0).pose);
  EXPECT_EQ(back.demonstration(1).reference, DemoReference::kMean);
  EXPECT_EQ(back.demonstration(1).object_mean, Eigen::Vector3d(0.6, 0.1, 0.05));
}

TEST(DatasetIo, SavingAgainReplacesTheOldGeneration) {
  const std::string dir = scratch("replace");
  save_dataset(small(), dir);
  Dataset bigger = small();
  bigger.add_view("box", 0, Frame(1, 1, Coords::kBase, {1, 2, 3}));
  save_dataset(bigger, dir);
  EXPECT_EQ(load_dataset(dir).view_count(), 3u);
  // Only the new generation's files remain.
  int files = 0;
  FILE* p = popen(("ls '" + dir + "/views' | wc -l").c_str(), "r");
  ASSERT_NE(p, nullptr);
  ASSERT_EQ(std::fscanf(p, "%d", &files), 1);
  pclose(p);
  EXPECT_EQ(files, 3);
}

TEST(DatasetIo, MissingAndCorruptFilesAreNamed) {
  const std::string dir = scratch("broken");
  save_dataset(small(), dir);
  // A view file disappears.
  std::system(("rm '" + dir + "'/views/*-000001.pcd").c_str());
  try {
    load_dataset(dir);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kIo);
    EXPECT_NE(std::string(e.what()).find("000001.pcd"), std::string::npos) << e.what();
  }
  EXPECT_EQ(status_of([&] { load_dataset(dir + "/nowhere"); }), Status::kIo);
  // A malformed index.
  const std::string d2 = scratch("badjson");
  save_dataset(small(), d2);
  std::ofstream(d2 + "/dataset.json") << "{\"format\": \"grasp-dataset\", \"version\": 1, \"views\": [";
  EXPECT_EQ(status_of([&] { load_dataset(d2); }), Status::kCorrupt);
  std::ofstream(d2 + "/dataset.json") << "{\"format\": \"grasp-dataset\", \"version\": 9, \"views\": [], \"demonstrations\": []}";
  EXPECT_EQ(status_of([&] { load_dataset(d2); }), Status::kVersion);
  std::ofstream(d2 + "/dataset.json")
      << "{\"format\": \"grasp-dataset\", \"version\": 1, \"views\": [{\"class\": \"a\", \"alpha\": 0, \"file\": \"../../etc/passwd\"}], \"demonstrations\": []}";
  EXPECT_EQ(status_of([&] { load_dataset(d2); }), Status::kCorrupt);
  // A NaN pose is named with its record.
  std::ofstream(d2 + "/dataset.json")
      << "{\"format\": \"grasp-dataset\", \"version\": 1, \"views\": [], \"demonstrations\": ["
         "{\"class\": \"a\", \"alpha\": 0, \"reference\": \"view\", \"pose\": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]},"
         "{\"class\": \"a\", \"alpha\": 0, \"reference\": \"view\", \"pose\": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,\"x\"]}]}";
  try {
    load_dataset(d2);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kCorrupt);
    EXPECT_NE(std::string(e.what()).find("demonstration 1"), std::string::npos) << e.what();
  }
}

TEST(Pcd, ReadsAsciiWithRgbAndRefusesCompressed) {
  const std::string dir = scratch("pcd");
  std::system(("mkdir -p '" + dir + "'").c_str());
  std::ofstream(dir + "/a.pcd") << "# comment\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\n"
                                   "COUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n"
                                   "DATA ascii\n1 2 3 16711680\nnan nan nan 255\n";
  const Frame f = read_pcd(dir + "/a.pcd", Coords::kSensor);
  EXPECT_EQ(f.width(), 2u);
  EXPECT_EQ(f.xyz()[2], 3.f);
  EXPECT_TRUE(std::isnan(f.xyz()[3]));
  EXPECT_EQ(f.rgb()[0], 255);
  EXPECT_EQ(f.rgb()[5], 255);
  EXPECT_EQ(f.coords(), Coords::kSensor);
  std::ofstream(dir + "/c.pcd") << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA binary_compressed\n";
  try {
    read_pcd(dir + "/c.pcd", Coords::kBase);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pcl_convert_pcd_ascii_binary"), std::string::npos);
  }
  std::ofstream(dir + "/t.pcd") << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4\nHEIGHT 4\nDATA binary\nabc";
  EXPECT_EQ(status_of([&] { read_pcd(dir + "/t.pcd", Coords::kBase); }), Status::kCorrupt);
  std::ofstream(dir + "/u.pcd") << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 100000\nHEIGHT 1\nDATA binary\n";
  EXPECT_EQ(status_of([&] { read_pcd(dir + "/u.pcd", Coords::kBase); }), Status::kCorrupt);
}

TEST(DatasetIo, ATrainingSetSurvivesTheRoundTrip) {
  const std::string dir = scratch("training");
  const Dataset ds = test::training_set(6);
  save_dataset(ds, dir);
  const Dataset back = load_dataset(dir);
  EXPECT_EQ(back.view_count(), ds.view_count());
  EXPECT_EQ(back.demonstration_count(), ds.demonstration_count());
  EXPECT_EQ(back.view(5).frame.xyz(), ds.view(5).frame.xyz());
}
