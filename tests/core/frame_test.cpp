#include "core/frame.h"

#include <gtest/gtest.h>

#include <limits>

#include "core/error.h"
#include "status_of.h"

using namespace grasp;
using grasp::test::status_of;

TEST(FrameRef, ValidatesSizesStridesAndPointers) {
  std::vector<float> xyz(4 * 3 * 3, 0.f);
  EXPECT_EQ(status_of([&] { FrameRef(4, 3, Coords::kBase, xyz.data(), 0); }), Status::kOk);
  EXPECT_EQ(status_of([&] { FrameRef(0, 3, Coords::kBase, xyz.data(), 0); }), Status::kInvalidArgument);
  EXPECT_EQ(status_of([&] { FrameRef(4, kMaxFrameSide + 1, Coords::kBase, xyz.data(), 0); }),
            Status::kInvalidArgument);
  EXPECT_EQ(status_of([&] { FrameRef(4, 3, Coords::kBase, nullptr, 0); }), Status::kInvalidArgument);
  EXPECT_EQ(status_of([&] { FrameRef(4, 3, Coords::kBase, xyz.data(), 47); }), Status::kInvalidArgument);
  EXPECT_EQ(status_of([&] { FrameRef(4, 3, static_cast<Coords>(7), xyz.data(), 0); }),
            Status::kInvalidArgument);
}

TEST(FrameRef, AddressesPixelsThroughStrides) {
  // 2x2 frame with a padded stride of 8 floats per row.
  std::vector<float> buf(16, -1.f);
  for (int v = 0; v < 2; ++v)
    for (int u = 0; u < 2; ++u)
      for (int c = 0; c < 3; ++c) buf[v * 8 + u * 3 + c] = float(100 * v + 10 * u + c);
  FrameRef view(2, 2, Coords::kBase, buf.data(), 8 * sizeof(float));
  EXPECT_EQ(view.point(1, 1)[2], 112.f);
  Frame copy(view);
  ASSERT_EQ(copy.xyz().size(), 12u);
  EXPECT_EQ(copy.xyz()[3 * 3 + 1], 111.f);  // packed (1,1).y
  EXPECT_EQ(copy.view().point(1, 0)[0], 10.f);
}

TEST(Frame, RejectsBuffersOfTheWrongSize) {
  EXPECT_EQ(status_of([] { Frame(2, 2, Coords::kBase, std::vector<float>(11)); }), Status::kInvalidArgument);
  EXPECT_EQ(status_of([] { Frame(2, 2, Coords::kBase, std::vector<float>(12), std::vector<uint8_t>(5)); }),
            Status::kInvalidArgument);
  EXPECT_EQ(status_of([] { Frame(2, 2, Coords::kBase, std::vector<float>(12), std::vector<uint8_t>(12)); }),
            Status::kOk);
}

TEST(Frame, MeasuredMeansAllFinite) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float a[3] = {0, 1, 2}, b[3] = {0, nan, 2}, c[3] = {inf, 0, 0};
  EXPECT_TRUE(is_measured(a));
  EXPECT_FALSE(is_measured(b));
  EXPECT_FALSE(is_measured(c));
}
