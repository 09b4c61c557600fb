// camera_rosbag through the public C ABI on bags written byte by byte (bag_builder.h): a bag in
// each compression plays its clouds; every length a bag or a message claims beyond the bytes it
// has is refused with the record and the claim named, before anything of that size is allocated
// (the fuzzer's malloc limit makes such an allocation a finding); a bad message fails its own
// capture and the stream goes on.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "bag_builder.h"
#include "grasp/grasp.h"
#include "test_support.h"

using grasp_test::message;

namespace {

const grasp_test::BagConnection kClouds{"/camera/points", "sensor_msgs/PointCloud2", grasp_test::kPointCloud2Md5};

struct Camera {
  grasp_camera* camera = nullptr;
  ~Camera() { grasp_camera_close(camera); }
};

std::string write(const std::string& name, const std::string& bytes) {
  const std::string path = testing::TempDir() + "grasp_rosbag_" + std::to_string(::getpid()) + "_" + name + ".bag";
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

int open(const std::string& bag, Camera& c) {
  const std::string config = nlohmann::json{{"path", bag}, {"base_frame", "none"}}.dump();
  return grasp_camera_open("camera_rosbag", config.c_str(), &c.camera);
}

std::vector<grasp_test::BagMessage> clouds(std::initializer_list<float> depths) {
  std::vector<grasp_test::BagMessage> out;
  uint32_t sec = 1;
  for (float z : depths) out.push_back({0, sec++, grasp_test::cloud_message(3, 2, z)});
  return out;
}

// Expects the open to fail with GRASP_E_IO and a message holding `says`.
void expect_refused(const std::string& name, const std::string& bytes, const std::string& says) {
  const std::string path = write(name, bytes);
  Camera c;
  EXPECT_EQ(open(path, c), GRASP_E_IO) << name;
  EXPECT_EQ(c.camera, nullptr);
  EXPECT_NE(message().find(says), std::string::npos) << name << "\n  said: " << message();
  std::remove(path.c_str());
}

TEST(CameraRosbag, PlaysTheCloudsOfABagInEachCompression) {
  for (const char* compression : {"none", "bz2", "lz4"}) {
    const std::string path = write(compression, grasp_test::build_bag({kClouds}, clouds({1.0f, 2.0f}), compression));
    Camera c;
    ASSERT_EQ(open(path, c), GRASP_OK) << compression << ": " << message();
    for (float z : {1.0f, 2.0f, 1.0f}) {  // loops
      grasp_frame f = GRASP_FRAME_INIT;
      ASSERT_EQ(grasp_camera_capture(c.camera, &f), GRASP_OK) << message();
      ASSERT_EQ(f.width, 3u);
      ASSERT_EQ(f.height, 2u);
      const float* p = f.xyz + (1 * 3 + 2) * 3;  // pixel (2, 1)
      EXPECT_EQ(p[0], 2.0f);
      EXPECT_EQ(p[1], 1.0f);
      EXPECT_EQ(p[2], z) << compression;
    }
    std::remove(path.c_str());
  }
}

// rosbag_storage reallocated ~4 GiB for these and, under a memory limit, aborted the host.
TEST(CameraRosbag, RefusesRecordAndChunkLengthsPastTheFile) {
  grasp_test::BagLayout at;
  const std::string good = grasp_test::build_bag({kClouds}, clouds({1.0f}), "none", &at);
  std::string bag = good;
  grasp_test::set32(bag, 13, 0xfffffff0u);  // the bag header's header length
  expect_refused("header_len", bag, "the bag header at byte 13 claims a header of 4294967280 bytes");
  bag = good;
  grasp_test::set32(bag, at.chunk_data_len, 0xfffffff0u);
  expect_refused("chunk_len", bag, "a chunk at byte " + std::to_string(at.chunk) + " claims 4294967280 bytes of data");
  bag = good;
  grasp_test::set32(bag, at.chunk_size_value, 0x7fffffffu);
  expect_refused("raw_chunk_size", bag, "is uncompressed but claims 2147483647 bytes");
  bag = good;
  grasp_test::set32(bag, at.index_offsets, uint32_t(good.size()));
  expect_refused("index_offset", bag, "lies outside the chunk's");
  expect_refused("truncated", good.substr(0, good.size() - 10), "chunk info 0 at byte");
  expect_refused("version", "#ROSBAG V1.2\n" + good.substr(13), "is not in bag format 2.0");
}

// A compressed chunk's claimed size is what its decompressed buffer may grow to, never what is
// allocated at once: a claim over 128 MiB is refused, one under it that the data does not
// fill fails when the bytes run out.
TEST(CameraRosbag, RefusesCompressedChunksThatClaimMoreThanTheyHold) {
  for (const char* compression : {"bz2", "lz4"}) {
    grasp_test::BagLayout at;
    const std::string good = grasp_test::build_bag({kClouds}, clouds({1.0f}), compression, &at);
    std::string bag = good;
    grasp_test::set32(bag, at.chunk_size_value, 0xfffffff0u);
    expect_refused(std::string(compression) + "_huge", bag, "claims 4294967280 bytes decompressed (at most 128 MiB");
    bag = good;
    grasp_test::set32(bag, at.chunk_size_value, 100000000u);
    expect_refused(std::string(compression) + "_short", bag, "bytes; it claims 100000000");
  }
}

// roscpp's deserializer resizes a vector to the length a message claims before checking the bytes
// are there: a 9.5 KB bag whose cloud claimed 1.5 GB reached 1.55 GB.
TEST(CameraRosbag, RefusesAMessageWhoseLengthsClaimMoreThanItHas) {
  std::vector<grasp_test::BagMessage> m = {{0, 1, grasp_test::cloud_message(3, 2, 1.0f, 1500000000u)}};
  expect_refused("cloud_1_5GB", grasp_test::build_bag({kClouds}, m),
                 "the cloud's data claims 1500000000 bytes; the message has 73 left");
  std::string fields = grasp_test::cloud_message(3, 2, 1.0f);
  grasp_test::set32(fields, 30, 0x40000000u);  // the fields array's count: 2^30 fields of 13+ bytes
  m = {{0, 1, fields}};
  expect_refused("fields_count", grasp_test::build_bag({kClouds}, m), "a sensor_msgs/PointCloud2 on /camera/points is malformed: a field's name claims");
  const grasp_test::BagConnection wrong{"/camera/points", "sensor_msgs/PointCloud2", "0123456789abcdef0123456789abcdef"};
  expect_refused("md5", grasp_test::build_bag({wrong}, clouds({1.0f})), "is not a sensor_msgs/PointCloud2");
}

// One bad message used to end the stream for good (the same message was read again at every
// capture); it fails its capture, and the next capture plays the next message.
TEST(CameraRosbag, ABadMessageFailsItsCaptureAndTheStreamGoesOn) {
  std::vector<grasp_test::BagMessage> m = clouds({1.0f, 2.0f, 3.0f});
  m[1].bytes = grasp_test::cloud_message(3, 2, 2.0f, 1000000u);
  const std::string path = write("bad_middle", grasp_test::build_bag({kClouds}, m));
  Camera c;
  ASSERT_EQ(open(path, c), GRASP_OK) << message();
  for (int round = 0; round < 2; ++round) {
    grasp_frame f = GRASP_FRAME_INIT;
    ASSERT_EQ(grasp_camera_capture(c.camera, &f), GRASP_OK) << message();
    EXPECT_EQ(f.xyz[2], 1.0f);
    EXPECT_EQ(grasp_camera_capture(c.camera, &f), GRASP_E_IO);
    EXPECT_NE(message().find("the cloud's data claims 1000000 bytes"), std::string::npos) << message();
    ASSERT_EQ(grasp_camera_capture(c.camera, &f), GRASP_OK) << message();
    EXPECT_EQ(f.xyz[2], 3.0f);
  }
  std::remove(path.c_str());
}

}  // namespace
