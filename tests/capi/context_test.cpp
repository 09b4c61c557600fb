// Context creation, API version negotiation and versioned options.
#include <grasp/grasp.h>
#include <gtest/gtest.h>

#include <cstddef>
#include <cstring>
#include <string>

TEST(Context, CreateDestroyCycles) {
  for (int i = 0; i < 1000; ++i) {
    grasp_ctx* ctx = nullptr;
    ASSERT_EQ(grasp_ctx_create(&ctx, GRASP_API_VERSION, nullptr), GRASP_OK);
    ASSERT_NE(ctx, nullptr);
    grasp_ctx_destroy(ctx);
  }
  grasp_ctx_destroy(nullptr);  // a no-op
}

TEST(Context, RefusesOtherAbiMajorsAndNewerMinors) {
  grasp_ctx* ctx = reinterpret_cast<grasp_ctx*>(0x1);  // must stay untouched on error
  EXPECT_EQ(grasp_ctx_create(&ctx, (GRASP_ABI_VERSION + 1) * 1000, nullptr), GRASP_E_VERSION);
  EXPECT_NE(std::string(grasp_error_message()).find("this library provides"), std::string::npos);
  EXPECT_EQ(grasp_ctx_create(&ctx, GRASP_API_VERSION + 1, nullptr), GRASP_E_VERSION);
  EXPECT_EQ(grasp_ctx_create(&ctx, 0, nullptr), GRASP_E_VERSION);
  EXPECT_EQ(ctx, reinterpret_cast<grasp_ctx*>(0x1));
  // An older minor of the same major is accepted.
  grasp_ctx* ok = nullptr;
  ASSERT_EQ(grasp_ctx_create(&ok, GRASP_ABI_VERSION * 1000, nullptr), GRASP_OK);
  grasp_ctx_destroy(ok);
}

TEST(ContextOptions, InitMatchesTheMacroByteForByte) {
  const grasp_ctx_options macro = GRASP_CTX_OPTIONS_INIT;
  grasp_ctx_options fn;
  std::memset(&fn, 0xAB, sizeof fn);
  ASSERT_EQ(grasp_ctx_options_init(&fn, sizeof fn), GRASP_OK);
  EXPECT_EQ(fn.struct_size, sizeof fn);
  EXPECT_EQ(fn.log_level, macro.log_level);
  EXPECT_EQ(fn.seed, macro.seed);
  EXPECT_EQ(fn.log_fn, macro.log_fn);
  EXPECT_EQ(fn.log_user_data, macro.log_user_data);
}

TEST(ContextOptions, InitRefusesBadSizes) {
  grasp_ctx_options o;
  EXPECT_EQ(grasp_ctx_options_init(nullptr, sizeof o), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_ctx_options_init(&o, 0), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_ctx_options_init(&o, 4), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_ctx_options_init(&o, sizeof o + 8), GRASP_E_VERSION);
}

TEST(ContextOptions, CreateValidatesOptions) {
  grasp_ctx* ctx = nullptr;
  grasp_ctx_options o = GRASP_CTX_OPTIONS_INIT;
  o.log_level = 9;
  EXPECT_EQ(grasp_ctx_create(&ctx, GRASP_API_VERSION, &o), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(std::string(grasp_error_message()).find("log_level"), std::string::npos);
  o = GRASP_CTX_OPTIONS_INIT;
  o.struct_size = sizeof o + 16;  // a caller built against a newer header
  EXPECT_EQ(grasp_ctx_create(&ctx, GRASP_API_VERSION, &o), GRASP_E_VERSION);
  o.struct_size = 2;
  EXPECT_EQ(grasp_ctx_create(&ctx, GRASP_API_VERSION, &o), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(ctx, nullptr);
  o = GRASP_CTX_OPTIONS_INIT;
  o.seed = 77;
  o.log_level = GRASP_LOG_DEBUG;
  ASSERT_EQ(grasp_ctx_create(&ctx, GRASP_API_VERSION, &o), GRASP_OK);
  grasp_ctx_destroy(ctx);
}

TEST(FrameInit, InitMatchesTheMacro) {
  const grasp_frame macro = GRASP_FRAME_INIT;
  grasp_frame f;
  std::memset(&f, 0xCD, sizeof f);
  ASSERT_EQ(grasp_frame_init(&f, sizeof f), GRASP_OK);
  EXPECT_EQ(f.struct_size, macro.struct_size);
  EXPECT_EQ(f.width, 0u);
  EXPECT_EQ(f.coords, static_cast<uint32_t>(GRASP_COORDS_BASE));
  EXPECT_EQ(f.xyz, nullptr);
  EXPECT_EQ(f.rgb, nullptr);
  EXPECT_EQ(f.xyz_stride, 0u);
  EXPECT_EQ(grasp_frame_init(&f, sizeof f + 1), GRASP_E_VERSION);
  EXPECT_EQ(grasp_frame_init(nullptr, sizeof f), GRASP_E_INVALID_ARGUMENT);
}
