// camera_files through the public C ABI: a hand-written PCD (always), a real stereo PCD and
// real RGB-D captures from the repository's data/. OpenCV is used only to read
// the reference depth and colour images.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "grasp/grasp.h"
#include "test_support.h"

using grasp_test::message;

namespace {

struct Camera {
  grasp_camera* camera = nullptr;
  ~Camera() { grasp_camera_close(camera); }
};

std::string config_for(const std::string& path, const std::string& extra = "") {
  return "{\"path\": \"" + path + "\"" + extra + "}";
}

const float* point(const grasp_frame& f, uint32_t u, uint32_t v) {
  return reinterpret_cast<const float*>(reinterpret_cast<const char*>(f.xyz) + v * f.xyz_stride) + 3 * u;
}

TEST(CameraFiles, ReplaysAHandWrittenOrganizedPcd) {
  Camera c;
  const std::string file = std::string(GRASP_TEST_DATA_DIR) + "/tiny_organized.pcd";
  ASSERT_EQ(grasp_camera_open("camera_files", config_for(file).c_str(), &c.camera), GRASP_OK) << message();
  grasp_camera_info info = GRASP_CAMERA_INFO_INIT;
  ASSERT_EQ(grasp_camera_describe(c.camera, &info), GRASP_OK);
  EXPECT_EQ(info.width, 4u);
  EXPECT_EQ(info.height, 3u);
  EXPECT_EQ(info.coords, uint32_t(GRASP_COORDS_SENSOR));  // no extrinsics: says so
  EXPECT_EQ(info.has_extrinsics, 0u);
  EXPECT_STREQ(info.driver_name, "camera_files");
  grasp_frame f = GRASP_FRAME_INIT;
  ASSERT_EQ(grasp_camera_capture(c.camera, &f), GRASP_OK) << message();
  ASSERT_EQ(f.width, 4u);
  ASSERT_EQ(f.height, 3u);
  ASSERT_NE(f.rgb, nullptr);
  for (uint32_t v = 0; v < 3; ++v)
    for (uint32_t u = 0; u < 4; ++u) {
      const float* p = point(f, u, v);
      const uint8_t* rgb = f.rgb + v * f.rgb_stride + 3 * u;
      if ((u == 1 && v == 1) || (u == 3 && v == 2)) {
        EXPECT_TRUE(std::isnan(p[0]) && std::isnan(p[1]) && std::isnan(p[2]));
      } else {
        EXPECT_NEAR(p[0], 0.1 * u, 1e-6);
        EXPECT_NEAR(p[1], 0.1 * v, 1e-6);
        EXPECT_NEAR(p[2], 1 + 0.01 * (u + 4 * v), 1e-6);
      }
      EXPECT_EQ(rgb[0], 10 * u);
      EXPECT_EQ(rgb[1], 20 * v);
      EXPECT_EQ(rgb[2], 100);
    }
}

TEST(CameraFiles, ReplaysABinaryPcdWithoutColour) {
  Camera c;
  const std::string file = std::string(GRASP_TEST_DATA_DIR) + "/tiny_organized_binary.pcd";
  ASSERT_EQ(grasp_camera_open("camera_files", config_for(file).c_str(), &c.camera), GRASP_OK) << message();
  grasp_frame f = GRASP_FRAME_INIT;
  ASSERT_EQ(grasp_camera_capture(c.camera, &f), GRASP_OK) << message();
  ASSERT_EQ(f.width, 4u);
  ASSERT_EQ(f.height, 3u);
  EXPECT_EQ(f.rgb, nullptr);
  EXPECT_TRUE(std::isnan(point(f, 1, 1)[2]));
  EXPECT_TRUE(std::isnan(point(f, 3, 2)[0]));
  EXPECT_NEAR(point(f, 2, 2)[2], 1.10, 1e-6);
  EXPECT_NEAR(point(f, 3, 0)[0], 0.3, 1e-6);
}

TEST(CameraFiles, ExtrinsicsPutPointsInTheBaseFrame) {
  Camera c;
  const std::string file = std::string(GRASP_TEST_DATA_DIR) + "/tiny_organized.pcd";
  // Camera looking forward along base x from 1 m height: camera z → base x, camera x → -base y,
  // camera y → -base z.
  const std::string extr = ", \"extrinsics\": [0,0,1,0.2, -1,0,0,0, 0,-1,0,1.0, 0,0,0,1]";
  ASSERT_EQ(grasp_camera_open("camera_files", config_for(file, extr).c_str(), &c.camera), GRASP_OK) << message();
  grasp_camera_info info = GRASP_CAMERA_INFO_INIT;
  ASSERT_EQ(grasp_camera_describe(c.camera, &info), GRASP_OK);
  EXPECT_EQ(info.coords, uint32_t(GRASP_COORDS_BASE));
  EXPECT_EQ(info.has_extrinsics, 1u);
  EXPECT_EQ(info.extrinsics[3], 0.2);
  grasp_frame f = GRASP_FRAME_INIT;
  ASSERT_EQ(grasp_camera_capture(c.camera, &f), GRASP_OK) << message();
  EXPECT_EQ(f.coords, uint32_t(GRASP_COORDS_BASE));
  const float* p = point(f, 2, 1);  // camera (0.2, 0.1, 1.06)
  EXPECT_NEAR(p[0], 0.2 + 1.06, 1e-6);
  EXPECT_NEAR(p[1], -0.2, 1e-6);
  EXPECT_NEAR(p[2], 1.0 - 0.1, 1e-6);
  EXPECT_TRUE(std::isnan(point(f, 1, 1)[0]));
}

// Headers PCL 1.13's reader would misread are refused before it parses them. It matches
// keywords by prefix and reads on past DATA while lines start with one: a FIELDS line after
// DATA redefined the fields against the SIZE, TYPE and COUNT before it, and its ASCII reader
// wrote past its buffer (fuzz_camera_pcd; corpus/camera_pcd/regression-fields-after-data).
TEST(CameraFiles, RefusesPcdHeadersPclWouldMisread) {
  const std::string head =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 2\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\n";
  const std::string body = "0 0 1\n0.1 0 1\n0 0.1 1\n0.1 0.1 1\n";
  const auto open = [&](const std::string& text, const char* name) {
    const std::string file = testing::TempDir() + "/" + name + ".pcd";
    FILE* f = std::fopen(file.c_str(), "wb");
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
    grasp_camera* camera = nullptr;
    const int rc = grasp_camera_open("camera_files", config_for(file).c_str(), &camera);
    grasp_camera_close(camera);
    return rc;
  };
  ASSERT_EQ(open(head + "DATA ascii\n" + body, "good"), GRASP_OK) << message();
  EXPECT_NE(open(head + "DATA ascii\nFIELDS x y z a b c\n" + body, "fields_after_data"), GRASP_OK);
  EXPECT_NE(message().find("a header line ('FIELDS') after DATA"), std::string::npos) << message();
  // "COUNTS" is COUNT to PCL: its 0 is checked like COUNT's.
  std::string counts = head;
  counts.replace(counts.find("COUNT 1 1 1"), 11, "COUNTS 1 1 0");
  EXPECT_NE(open(counts + "DATA ascii\n" + body, "prefixed_count"), GRASP_OK);
  EXPECT_NE(message().find("COUNT value '0' is not valid"), std::string::npos) << message();
  // Lines of a lone carriage return between SIZE and TYPE: PCL reads a cloud of no points (0x1)
  // where the header says 2x2, and converting it read through a null pointer (fuzz_camera_pcd;
  // corpus/camera_pcd/regression-cr-lines-pcl-reads-as-no-points).
  std::string cr = head;
  cr.insert(cr.find("TYPE"), "\n\r\n\r\n\n");
  EXPECT_NE(open(cr + "DATA ascii\n" + body, "lone_carriage_returns"), GRASP_OK);
  EXPECT_NE(message().find("its header reads as 2x2 points but PCL's reader made it"), std::string::npos) << message();
  // A keyword given twice: PCL acts on the first as well (an earlier POINTS 10000000 was
  // allocated before the last POINTS replaced it; corpus/camera_pcd/regression-repeated-points-allocates).
  EXPECT_NE(open("VERSION 0.7\nPOINTS 10000000\n" + head.substr(12) + "DATA ascii\n" + body, "repeated_points"), GRASP_OK);
  EXPECT_NE(message().find("the header repeats POINTS"), std::string::npos) << message();
  // "COLUMNS>" is FIELDS to PCL too: after DATA it began a second header
  // (corpus/camera_pcd/regression-prefixed-columns-after-data).
  EXPECT_NE(open(head + "DATA ascii\nCOLUMNS> x y z\n" + body, "prefixed_columns"), GRASP_OK);
  EXPECT_NE(message().find("a header line ('COLUMNS>') after DATA"), std::string::npos) << message();
  EXPECT_NE(open("WIDE 4\n" + head + "DATA ascii\n" + body, "unknown_line"), GRASP_OK);
  EXPECT_NE(message().find("line 1 ('WIDE') is not a PCD header line"), std::string::npos) << message();
}

// Writes `bytes` to a fresh file under the test's temporary folder and returns its path.
std::string write_temp(const std::string& name, const std::string& bytes) {
  const std::string file = testing::TempDir() + "/" + name;
  FILE* f = std::fopen(file.c_str(), "wb");
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
  return file;
}

// Peak resident memory of this process so far, bytes (ctest runs each test in its own process).
size_t peak_rss() {
  struct rusage usage;
  ::getrusage(RUSAGE_SELF, &usage);
  return size_t(usage.ru_maxrss) * 1024;
}

std::string le32(uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }

std::string read_text(const std::string& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Files of a few hundred bytes whose headers claim what their bodies cannot hold: each is
// refused at open, naming the claim, without allocating for it (a compressed body unpacking
// to 0 bytes crashed PCL's reader; POINTS 999999999 took 11.8 GB before failing).
TEST(CameraFiles, RefusesHeaderClaimsTheFileCannotHoldBeforeAllocating) {
  const std::string head =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nVIEWPOINT 0 0 0 1 0 0 0\n";
  struct Case {
    const char* name;
    std::string bytes;
    const char* message;
  };
  const Case cases[] = {
      {"compressed_size_zero", head + "WIDTH 640\nHEIGHT 480\nPOINTS 307200\nDATA binary_compressed\n" +
                                   std::string(8, '\0'),
       "compressed body unpacks to 0 bytes, not 3686400"},
      {"points_not_width_height", head + "WIDTH 2\nHEIGHT 2\nPOINTS 999999999\nDATA ascii\n1 2 3\n",
       "POINTS is not WIDTH x HEIGHT = 4"},
      {"negative_points", head + "WIDTH 2\nHEIGHT 2\nPOINTS -5\nDATA ascii\n1 2 3\n", "POINTS is not WIDTH x HEIGHT"},
      {"short_ascii", head + "WIDTH 2\nHEIGHT 2\nPOINTS 4\nDATA ascii\n1 2 3\n", "cannot hold 12 values"},
      {"short_binary", head + "WIDTH 4000\nHEIGHT 4000\nPOINTS 16000000\nDATA binary\n" + std::string(64, '\0'),
       "holds 64 bytes of points, not 192000000"},
      {"compressed_8000_squared", head + "WIDTH 8000\nHEIGHT 8000\nPOINTS 64000000\nDATA binary_compressed\n" +
                                      le32(16) + le32(768000000) + "0123456789abcdef",
       "16 compressed bytes cannot unpack to 768000000"},
      {"compressed_past_the_file", head + "WIDTH 2\nHEIGHT 2\nPOINTS 4\nDATA binary_compressed\n" + le32(4000) +
                                       le32(48) + "0123",
       "claims 4000 bytes of 4 in the file"},
      {"points_over_limit", head + "WIDTH 10000\nHEIGHT 10000\nPOINTS 100000000\nDATA binary\n" + std::string(64, '\0'),
       "WIDTH x HEIGHT is 100000000 points, more than 67108864"},
      {"image_side_over_limit", head + "WIDTH 10000\nHEIGHT 2\nPOINTS 20000\nDATA binary\n" + std::string(64, '\0'),
       "an organized cloud's WIDTH and HEIGHT are an image's sides, at most 8192"},
      {"unorganized_short_binary", head + "WIDTH 60000000\nHEIGHT 1\nPOINTS 60000000\nDATA binary\n" +
                                       std::string(64, '\0'),
       "holds 64 bytes of points, not 720000000"},
  };
  const size_t before = peak_rss();
  for (const Case& c : cases) {
    const std::string file = write_temp(std::string(c.name) + ".pcd", c.bytes);
    grasp_camera* camera = nullptr;
    EXPECT_EQ(grasp_camera_open("camera_files", config_for(file).c_str(), &camera), GRASP_E_INVALID_ARGUMENT)
        << c.name;
    EXPECT_EQ(camera, nullptr);
    EXPECT_NE(message().find(c.message), std::string::npos) << c.name << ": " << message();
  }
  EXPECT_LT(peak_rss() - before, size_t(64) << 20) << "peak RSS grew by " << ((peak_rss() - before) >> 20) << " MB";
}

// A binary_compressed cloud (LZF literal runs over the fields stored one after the other, as
// PCL writes them) is read; corpus/camera_pcd/binary_compressed_xyz.pcd is the same file.
TEST(CameraFiles, ReadsABinaryCompressedPcd) {
  std::string raw;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 6; ++i) {
      const float v[3] = {0.1f * i, 0.05f * i, 0.5f + 0.01f * i};
      raw.append(reinterpret_cast<const char*>(&v[k]), 4);
    }
  std::string lzf;
  for (size_t i = 0; i < raw.size(); i += 32) {
    const std::string chunk = raw.substr(i, 32);
    lzf += char(chunk.size() - 1) + chunk;
  }
  const std::string file = write_temp(
      "compressed.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 2\n"
                        "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 6\nDATA binary_compressed\n" +
                            le32(uint32_t(lzf.size())) + le32(uint32_t(raw.size())) + lzf);
  Camera c;
  ASSERT_EQ(grasp_camera_open("camera_files", config_for(file).c_str(), &c.camera), GRASP_OK) << message();
  grasp_frame f = GRASP_FRAME_INIT;
  ASSERT_EQ(grasp_camera_capture(c.camera, &f), GRASP_OK) << message();
  ASSERT_EQ(f.width, 3u);
  ASSERT_EQ(f.height, 2u);
  EXPECT_NEAR(point(f, 2, 1)[0], 0.5, 1e-6);
  EXPECT_NEAR(point(f, 2, 1)[1], 0.25, 1e-6);
  EXPECT_NEAR(point(f, 2, 1)[2], 0.55, 1e-6);
}

// A PNG whose header claims another size than intrinsics.json is refused before decoding.
TEST(CameraFiles, RefusesAPngLargerThanItsIntrinsicsBeforeDecoding) {
  const std::string folder = testing::TempDir() + "/huge_png";
  ::mkdir(folder.c_str(), 0755);
  write_temp("huge_png/intrinsics.json", R"({"width": 4, "height": 3, "fx": 500, "fy": 500, "cx": 2, "cy": 1.5})");
  auto be32 = [](uint32_t v) {
    const char b[4] = {char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
    return std::string(b, 4);
  };
  write_temp("huge_png/depth.png", std::string("\x89PNG\r\n\x1a\n", 8) + be32(13) + "IHDR" + be32(60000) +
                                       be32(60000) + std::string("\x10\x00\x00\x00\x00", 5) + std::string(64, '\0'));
  Camera c;
  ASSERT_EQ(grasp_camera_open("camera_files", config_for(folder).c_str(), &c.camera), GRASP_OK) << message();
  grasp_frame f = GRASP_FRAME_INIT;
  const size_t before = peak_rss();
  EXPECT_EQ(grasp_camera_capture(c.camera, &f), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("is 60000x60000 but intrinsics.json says 4x3"), std::string::npos) << message();
  EXPECT_LT(peak_rss() - before, size_t(64) << 20);
  write_temp("huge_png/depth.png", "GIF89a not a png at all, but long enough to be read");
  EXPECT_EQ(grasp_camera_capture(c.camera, &f), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("is not a PNG file"), std::string::npos) << message();
  // intrinsics.json with a repeated key.
  write_temp("huge_png/intrinsics.json", R"({"width": 4, "height": 3, "fx": 500, "fx": 600, "fy": 500, "cx": 2, "cy": 1.5})");
  grasp_camera* other = nullptr;
  EXPECT_EQ(grasp_camera_open("camera_files", config_for(folder).c_str(), &other), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("the key 'fx' appears twice"), std::string::npos) << message();
  // intrinsics.json that is /dev/zero, or far too long: refused at once, not read.
  const std::string intrinsics = folder + "/intrinsics.json";
  ::unlink(intrinsics.c_str());
  ASSERT_EQ(::symlink("/dev/zero", intrinsics.c_str()), 0);
  const size_t before_zero = peak_rss();
  EXPECT_EQ(grasp_camera_open("camera_files", config_for(folder).c_str(), &other), GRASP_E_IO);
  EXPECT_NE(message().find("not a file"), std::string::npos) << message();
  EXPECT_LT(peak_rss() - before_zero, size_t(16) << 20);
  ::unlink(intrinsics.c_str());
  write_temp("huge_png/intrinsics.json", std::string(100 * 1024, ' ') + "{}");
  EXPECT_EQ(grasp_camera_open("camera_files", config_for(folder).c_str(), &other), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("an intrinsics.json may hold"), std::string::npos) << message();
  EXPECT_EQ(other, nullptr);
}

// A damaged file is reported in the driver's message (libpng's and PCL's own complaints among
// it), and nothing is printed on the host's stderr around it.
TEST(CameraFiles, DamagedFilesAreExplainedInTheMessageNotOnStderr) {
  const std::string folder = testing::TempDir() + "/damaged_png";
  ::mkdir(folder.c_str(), 0755);
  write_temp("damaged_png/intrinsics.json", R"({"width": 64, "height": 48, "fx": 50, "fy": 50, "cx": 32, "cy": 24})");
  cv::Mat depth(48, 64, CV_16UC1);
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u) depth.at<uint16_t>(v, u) = uint16_t(500 + 7 * u + 13 * v);
  std::vector<uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", depth, png));
  Camera c;
  write_temp("damaged_png/depth.png", std::string(png.begin(), png.end()));
  ASSERT_EQ(grasp_camera_open("camera_files", config_for(folder).c_str(), &c.camera), GRASP_OK) << message();
  grasp_frame f = GRASP_FRAME_INIT;
  ASSERT_EQ(grasp_camera_capture(c.camera, &f), GRASP_OK) << message();
  EXPECT_NEAR(point(f, 10, 20)[2], (500 + 70 + 260) * 0.001, 1e-6);
  std::string damaged(png.begin(), png.end());
  damaged.resize(damaged.size() / 2);  // the image data ends early
  write_temp("damaged_png/depth.png", damaged);
  testing::internal::CaptureStderr();
  EXPECT_EQ(grasp_camera_capture(c.camera, &f), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_NE(message().find("cannot read '" + folder + "/depth.png': libpng: "), std::string::npos) << message();
  // An 8-bit depth image is not a depth image.
  cv::Mat eight(48, 64, CV_8UC1, cv::Scalar(9));
  ASSERT_TRUE(cv::imencode(".png", eight, png));
  write_temp("damaged_png/depth.png", std::string(png.begin(), png.end()));
  EXPECT_EQ(grasp_camera_capture(c.camera, &f), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("not a 16-bit single-channel"), std::string::npos) << message();
  // An ascii PCD whose lines hold other numbers of values than its fields.
  const std::string pcd = write_temp(
      "ragged.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 2\n"
                    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ascii\n1 2 3 4 5 6 7 8 9 10 11 12\n");
  Camera r;
  ASSERT_EQ(grasp_camera_open("camera_files", config_for(pcd).c_str(), &r.camera), GRASP_OK) << message();
  testing::internal::CaptureStderr();
  EXPECT_EQ(grasp_camera_capture(r.camera, &f), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_NE(message().find("PCL could not decode its body"), std::string::npos) << message();
}

// Paths say what is wrong with them, and a long message keeps its cause (it was cut at 1 KB)
// on one line.
TEST(CameraFiles, MessagesNameWhatIsWrongWithAPathInFull) {
  grasp_camera* camera = nullptr;
  EXPECT_EQ(grasp_camera_open("camera_files", config_for("/dev/null").c_str(), &camera), GRASP_E_IO);
  EXPECT_NE(message().find("'/dev/null' is a device, FIFO or socket"), std::string::npos) << message();
  std::string deep = testing::TempDir() + "/no";
  while (deep.size() < 3000) deep += "/such_folder";
  EXPECT_EQ(grasp_camera_open("camera_files", config_for(deep).c_str(), &camera), GRASP_E_IO);
  EXPECT_NE(message().find(deep + "' does not exist"), std::string::npos) << message().size();
  const std::string with_newline = testing::TempDir() + "/two\\nlines";
  EXPECT_EQ(grasp_camera_open("camera_files", config_for(with_newline).c_str(), &camera), GRASP_E_IO);
  EXPECT_EQ(message().find('\n'), std::string::npos) << message();
  EXPECT_NE(message().find("two lines' does not exist"), std::string::npos) << message();
  EXPECT_EQ(camera, nullptr);
}

TEST(CameraFiles, RefusesBadConfigurations) {
  grasp_camera* camera = nullptr;
  EXPECT_EQ(grasp_camera_open("camera_files", "{}", &camera), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("needs \"path\""), std::string::npos) << message();
  EXPECT_EQ(grasp_camera_open("camera_files", config_for("/nonexistent/capture").c_str(), &camera), GRASP_E_IO);
  EXPECT_NE(message().find("does not exist"), std::string::npos) << message();
  const std::string file = std::string(GRASP_TEST_DATA_DIR) + "/tiny_organized.pcd";
  EXPECT_EQ(grasp_camera_open("camera_files", config_for(file, ", \"extrinsics\": [1,2,3]").c_str(), &camera),
            GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("16 numbers"), std::string::npos) << message();
  EXPECT_EQ(grasp_camera_open("camera_files", config_for(file, ", \"extrinsics\": [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]").c_str(), &camera),
            GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("not a rigid transform"), std::string::npos) << message();
  EXPECT_EQ(grasp_camera_open("camera_files", config_for(file, ", \"lopo\": true").c_str(), &camera),
            GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("unknown key 'lopo'"), std::string::npos) << message();
  EXPECT_EQ(camera, nullptr);
}

TEST(CameraFiles, RealStereoPcd) {
  const std::string data = grasp_test::real_data();
  Camera c;
  const std::string file = data + "/clouds/pcl/table_scene_mug_stereo_textured.pcd";
  ASSERT_EQ(grasp_camera_open("camera_files", config_for(file).c_str(), &c.camera), GRASP_OK) << message();
  grasp_frame f = GRASP_FRAME_INIT;
  ASSERT_EQ(grasp_camera_capture(c.camera, &f), GRASP_OK) << message();
  EXPECT_EQ(f.width, 640u);
  EXPECT_EQ(f.height, 480u);
  EXPECT_NE(f.rgb, nullptr);
  size_t valid = 0;
  double max_z = 0;
  for (uint32_t v = 0; v < f.height; ++v)
    for (uint32_t u = 0; u < f.width; ++u) {
      const float* p = point(f, u, v);
      const bool finite = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
      // A pixel is either fully measured or fully NaN.
      EXPECT_TRUE(finite || (std::isnan(p[0]) && std::isnan(p[1]) && std::isnan(p[2])));
      if (finite) {
        ++valid;
        max_z = std::max(max_z, double(p[2]));
      }
    }
  const double fraction = double(valid) / (640.0 * 480.0);
  EXPECT_GT(fraction, 0.6);  // the data's README: about 68% valid
  EXPECT_LT(fraction, 0.75);
  EXPECT_GT(max_z, 1.5);  // structure up to 2.6 m
  EXPECT_LT(max_z, 3.0);
}

void check_rgbd_frame(const grasp_frame& f, const grasp_camera_info& info, const std::string& folder) {
  const cv::Mat depth = cv::imread(folder + "/depth.png", cv::IMREAD_ANYDEPTH);
  const cv::Mat bgr = cv::imread(folder + "/color.png", cv::IMREAD_COLOR);
  ASSERT_EQ(depth.type(), CV_16UC1);
  ASSERT_EQ(uint32_t(depth.cols), f.width);
  ASSERT_EQ(uint32_t(depth.rows), f.height);
  ASSERT_NE(f.rgb, nullptr);
  size_t zeros = 0, nans = 0, mismatched = 0;
  double worst_pixel = 0, worst_z = 0;
  for (uint32_t v = 0; v < f.height; ++v)
    for (uint32_t u = 0; u < f.width; ++u) {
      const uint16_t d = depth.at<uint16_t>(int(v), int(u));
      const float* p = point(f, u, v);
      const cv::Vec3b c = bgr.at<cv::Vec3b>(int(v), int(u));
      const uint8_t* rgb = f.rgb + v * f.rgb_stride + 3 * u;
      if (rgb[0] != c[2] || rgb[1] != c[1] || rgb[2] != c[0]) ++mismatched;
      if (d == 0) ++zeros;
      if (std::isnan(p[2])) ++nans;
      if (d == 0) {
        EXPECT_TRUE(std::isnan(p[0]) && std::isnan(p[1]) && std::isnan(p[2])) << u << "," << v;
        continue;
      }
      worst_z = std::max(worst_z, std::abs(p[2] - d * 0.001));
      // Back-project: the point lands on its own pixel.
      const double pu = info.fx * p[0] / p[2] + info.cx, pv = info.fy * p[1] / p[2] + info.cy;
      worst_pixel = std::max({worst_pixel, std::abs(pu - u), std::abs(pv - v)});
    }
  EXPECT_EQ(nans, zeros);
  EXPECT_GT(zeros, 0u);
  EXPECT_LT(zeros, size_t(f.width) * f.height);
  EXPECT_EQ(mismatched, 0u);
  EXPECT_LT(worst_pixel, 1e-3);
  EXPECT_LT(worst_z, 1e-6);
}

TEST(CameraFiles, RealRgbdCaptureBackProjectsToItsPixels) {
  const std::string data = grasp_test::real_data();
  const std::string folder = data + "/captures/realsense_tabletop/blue_mug";
  Camera c;
  ASSERT_EQ(grasp_camera_open("camera_files", config_for(folder).c_str(), &c.camera), GRASP_OK) << message();
  grasp_camera_info info = GRASP_CAMERA_INFO_INIT;
  ASSERT_EQ(grasp_camera_describe(c.camera, &info), GRASP_OK);
  EXPECT_EQ(info.width, 640u);
  EXPECT_EQ(info.height, 480u);
  EXPECT_EQ(info.has_intrinsics, 1u);
  EXPECT_NEAR(info.fx, 616.3652954101562, 1e-9);
  EXPECT_EQ(info.coords, uint32_t(GRASP_COORDS_SENSOR));
  grasp_frame f = GRASP_FRAME_INIT;
  ASSERT_EQ(grasp_camera_capture(c.camera, &f), GRASP_OK) << message();
  check_rgbd_frame(f, info, folder);
}

// An unorganized cloud (HEIGHT 1) is projected through the camera's intrinsics: the real
// RGB-D capture's measured points, written in another order as a list with extra fields (a
// label and an intensity before and after x y z), come back at the pixels they were measured
// at, to the bit; without intrinsics, or with intrinsics that are not the camera's, it is
// refused, saying what is needed.
TEST(CameraFiles, AnUnorganizedCloudIsProjectedThroughTheIntrinsics) {
  const std::string folder = grasp_test::real_data() + "/captures/realsense_tabletop/blue_mug";
  Camera organized;
  ASSERT_EQ(grasp_camera_open("camera_files", config_for(folder).c_str(), &organized.camera), GRASP_OK) << message();
  grasp_frame f = GRASP_FRAME_INIT;
  ASSERT_EQ(grasp_camera_capture(organized.camera, &f), GRASP_OK) << message();
  std::vector<uint32_t> order;
  for (uint32_t i = 0; i < f.width * f.height; ++i)
    if (!std::isnan(point(f, i % f.width, i / f.width)[0])) order.push_back(i);
  ASSERT_GT(order.size(), 100000u);
  // Reversed: the list's order is not the image's.
  std::reverse(order.begin(), order.end());
  std::string body;
  for (uint32_t i : order) {
    const float* p = point(f, i % f.width, i / f.width);
    const uint8_t* c = f.rgb + (i / f.width) * f.rgb_stride + 3 * (i % f.width);
    const uint32_t label = i % 7, rgb = uint32_t(c[0]) << 16 | uint32_t(c[1]) << 8 | c[2];
    const float intensity = 0.5f;
    body.append(reinterpret_cast<const char*>(&label), 4);
    body.append(reinterpret_cast<const char*>(p), 12);
    body.append(reinterpret_cast<const char*>(&rgb), 4);
    body.append(reinterpret_cast<const char*>(&intensity), 4);
  }
  const std::string n = std::to_string(order.size());
  const std::string file = write_temp(
      "unorganized.pcd", "VERSION 0.7\nFIELDS label x y z rgb intensity\nSIZE 4 4 4 4 4 4\nTYPE U F F F U F\n"
                         "COUNT 1 1 1 1 1 1\nWIDTH " + n + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n +
                             "\nDATA binary\n" + body);
  const std::string intrinsics = ", \"intrinsics\": " + read_text(folder + "/intrinsics.json");

  grasp_camera* refused = nullptr;
  EXPECT_EQ(grasp_camera_open("camera_files", config_for(file).c_str(), &refused), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("is an unorganized cloud (" + n + "x1 points)"), std::string::npos) << message();
  EXPECT_NE(message().find("intrinsics are needed to project it"), std::string::npos) << message();

  Camera c;
  ASSERT_EQ(grasp_camera_open("camera_files", config_for(file, intrinsics).c_str(), &c.camera), GRASP_OK) << message();
  grasp_camera_info info = GRASP_CAMERA_INFO_INIT;
  ASSERT_EQ(grasp_camera_describe(c.camera, &info), GRASP_OK);
  EXPECT_EQ(info.width, f.width);
  EXPECT_EQ(info.height, f.height);
  EXPECT_EQ(info.has_intrinsics, 1u);
  EXPECT_NEAR(info.fx, 616.3652954101562, 1e-9);
  grasp_frame g = GRASP_FRAME_INIT;
  ASSERT_EQ(grasp_camera_capture(c.camera, &g), GRASP_OK) << message();
  ASSERT_EQ(g.width, f.width);
  ASSERT_EQ(g.height, f.height);
  ASSERT_NE(g.rgb, nullptr);
  size_t same = 0, differ = 0;
  for (uint32_t v = 0; v < f.height; ++v)
    for (uint32_t u = 0; u < f.width; ++u) {
      const float *a = point(f, u, v), *b = point(g, u, v);
      const bool both_nan = std::isnan(a[0]) && std::isnan(b[0]);
      const bool equal = both_nan || std::memcmp(a, b, 12) == 0;
      const bool rgb_equal = both_nan || std::memcmp(f.rgb + v * f.rgb_stride + 3 * u, g.rgb + v * g.rgb_stride + 3 * u, 3) == 0;
      (equal && rgb_equal ? same : differ) += 1;
    }
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(same, size_t(f.width) * f.height);

  // Intrinsics of another camera: most points fall outside their image.
  std::string wrong = read_text(folder + "/intrinsics.json");
  wrong.replace(wrong.find("\"fx\""), 4, "\"fx_was\"");
  wrong.insert(wrong.find('{') + 1, "\"fx\": 6000, ");
  EXPECT_EQ(grasp_camera_open("camera_files", config_for(file, ", \"intrinsics\": " + wrong).c_str(), &refused), GRASP_OK)
      << message();
  grasp_frame h = GRASP_FRAME_INIT;
  EXPECT_EQ(grasp_camera_capture(refused, &h), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("project into the intrinsics' 640x480 image"), std::string::npos) << message();
  grasp_camera_close(refused);
  refused = nullptr;

  // An organized cloud must have the intrinsics' size; an RGB-D folder keeps its own.
  const std::string tiny = std::string(GRASP_TEST_DATA_DIR) + "/tiny_organized.pcd";
  EXPECT_EQ(grasp_camera_open("camera_files", config_for(tiny, intrinsics).c_str(), &refused), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("is an organized 4x3 cloud but the intrinsics are for a 640x480 image"), std::string::npos)
      << message();
  EXPECT_EQ(grasp_camera_open("camera_files", config_for(folder, intrinsics).c_str(), &refused), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("'intrinsics' is for .pcd files"), std::string::npos) << message();
  EXPECT_EQ(grasp_camera_open("camera_files", config_for(tiny, ", \"intrinsics\": {\"width\": 4}").c_str(), &refused),
            GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("'intrinsics' has no 'height'"), std::string::npos) << message();
  EXPECT_EQ(refused, nullptr);
}

TEST(CameraFiles, FolderOfCapturesIsPlayedInOrderAndLoops) {
  const std::string data = grasp_test::real_data();
  const std::string root = data + "/captures/realsense_tabletop";
  const char* names[] = {"blue_mug", "cheezit", "cylinder", "green_bowl", "mustard",
                         "pepper", "red_mug", "sugar", "white_bowl", "white_mug"};
  for (bool loop : {true, false}) {
    Camera c;
    ASSERT_EQ(grasp_camera_open("camera_files", config_for(root, loop ? "" : ", \"loop\": false").c_str(), &c.camera),
              GRASP_OK)
        << message();
    grasp_camera_info info = GRASP_CAMERA_INFO_INIT;
    ASSERT_EQ(grasp_camera_describe(c.camera, &info), GRASP_OK);
    for (int i = 0; i < 10; ++i) {
      grasp_frame f = GRASP_FRAME_INIT;
      ASSERT_EQ(grasp_camera_capture(c.camera, &f), GRASP_OK) << message();
      if (!loop && (i == 0 || i == 9)) check_rgbd_frame(f, info, root + "/" + names[i]);
    }
    grasp_frame f = GRASP_FRAME_INIT;
    if (loop) {
      ASSERT_EQ(grasp_camera_capture(c.camera, &f), GRASP_OK) << message();
      check_rgbd_frame(f, info, root + "/" + names[0]);
    } else {
      EXPECT_EQ(grasp_camera_capture(c.camera, &f), GRASP_E_PLUGIN);
      EXPECT_NE(message().find("all 10 captures were played"), std::string::npos) << message();
    }
  }
}

}  // namespace
