// Versions, status names and the thread-local error message.
#include <grasp/grasp.h>
#include <gtest/gtest.h>

#include <string>
#include <thread>

TEST(Version, RuntimeMatchesHeader) {
  const std::string expected = std::to_string(GRASP_VERSION_MAJOR) + "." +
                               std::to_string(GRASP_VERSION_MINOR) + "." +
                               std::to_string(GRASP_VERSION_PATCH);
  EXPECT_EQ(std::string(grasp_version()), expected);
  EXPECT_EQ(grasp_abi_version(), static_cast<uint32_t>(GRASP_ABI_VERSION));
  EXPECT_EQ(grasp_api_version(), static_cast<uint32_t>(GRASP_API_VERSION));
}

TEST(Status, EveryCodeHasAName) {
  EXPECT_STREQ(grasp_status_name(GRASP_OK), "GRASP_OK");
  EXPECT_STREQ(grasp_status_name(GRASP_E_INVALID_ARGUMENT), "GRASP_E_INVALID_ARGUMENT");
  EXPECT_STREQ(grasp_status_name(GRASP_E_INTERNAL), "GRASP_E_INTERNAL");
  EXPECT_STREQ(grasp_status_name(GRASP_E_UNKNOWN_OBJECT), "GRASP_E_UNKNOWN_OBJECT");
  for (int code = GRASP_E_UNKNOWN_OBJECT; code <= GRASP_OK; ++code)
    EXPECT_STRNE(grasp_status_name(code), "GRASP_E_UNKNOWN") << code;
  EXPECT_STREQ(grasp_status_name(42), "GRASP_E_UNKNOWN");
  EXPECT_STREQ(grasp_status_name(-13), "GRASP_E_UNKNOWN");
}

TEST(ErrorMessage, IsThreadLocalAndNamesTheFunction) {
  ASSERT_EQ(grasp_ctx_create(nullptr, GRASP_API_VERSION, nullptr), GRASP_E_INVALID_ARGUMENT);
  const std::string here = grasp_error_message();
  EXPECT_NE(here.find("grasp_ctx_create"), std::string::npos) << here;
  EXPECT_NE(here.find("out is NULL"), std::string::npos) << here;
  std::string there = "unset";
  std::thread([&] { there = grasp_error_message(); }).join();
  EXPECT_EQ(there, "");  // nothing failed on the other thread
  // A success does not clear it.
  grasp_ctx* ctx = nullptr;
  ASSERT_EQ(grasp_ctx_create(&ctx, GRASP_API_VERSION, nullptr), GRASP_OK);
  grasp_ctx_destroy(ctx);
  EXPECT_EQ(std::string(grasp_error_message()), here);
}
