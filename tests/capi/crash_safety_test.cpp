// Nothing lost on a crash: a child process saves model files (or dataset folders) over and over,
// alternating two different contents, and is killed with SIGKILL at a random moment. Whatever
// the moment, the destination must then hold one of the two contents, complete and loadable.
// Kill moments are spread over a few save durations, so kills land before, during (writing the
// temporary file, syncing, renaming, removing the previous generation) and between saves.
#include <grasp/grasp.h>
#include <gtest/gtest.h>
#include <dirent.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <vector>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>
#include <thread>

#include "file_bytes.h"
#include "height_map_scenes.h"

namespace {

using namespace grasp_test;

constexpr int kIterations = 40;

std::string err() { return grasp_error_message(); }

// The names in `folder` (without "." and ".."), sorted.
std::vector<std::string> files_in(const std::string& folder) {
  std::vector<std::string> names;
  if (DIR* dir = ::opendir(folder.c_str())) {
    while (const dirent* e = ::readdir(dir))
      if (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0) names.push_back(e->d_name);
    ::closedir(dir);
  }
  std::sort(names.begin(), names.end());
  return names;
}

// Runs `save(k)` for k = 0, 1, 2, ... in a child process until it is killed after `delay`.
void kill_during(const std::function<void(uint64_t)>& save, std::chrono::microseconds delay) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    for (uint64_t k = 0;; ++k) save(k);
  }
  std::this_thread::sleep_for(delay);
  ::kill(pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  // A child that stopped by itself (a failing save calls _exit(1)) is a failure.
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the saving child exited by itself";
}

// How long one call of `f` takes: kill moments are spread over a few of these.
std::chrono::microseconds duration_of(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0);
}

}  // namespace

TEST(CrashSafety, ModelSaveKilledAnywhereLeavesTheOldOrTheNewFile) {
  // Two models with different contents (grid sizes).
  Ds d;
  ASSERT_EQ(fill(d.ds), GRASP_OK) << err();
  Ctx a, b;
  grasp_train_options o = GRASP_TRAIN_OPTIONS_INIT;
  o.svm_select = 0;
  ASSERT_EQ(grasp_train(a.ctx, d.ds, &o, nullptr, nullptr), GRASP_OK) << err();
  o.grid_size = 20;
  ASSERT_EQ(grasp_train(b.ctx, d.ds, &o, nullptr, nullptr), GRASP_OK) << err();
  const std::string dir = testing::TempDir() + "/crash_safety_model";
  std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str());
  const std::string path = dir + "/model.grasp";
  ASSERT_EQ(grasp_model_save(b.ctx, path.c_str()), GRASP_OK) << err();
  const std::string bytes_b = read_bytes(path);
  ASSERT_EQ(grasp_model_save(a.ctx, path.c_str()), GRASP_OK) << err();
  const std::string bytes_a = read_bytes(path);
  ASSERT_NE(bytes_a, bytes_b);
  const auto one_save = duration_of([&] { grasp_model_save(a.ctx, path.c_str()); });

  std::mt19937 rng(20240609);
  std::uniform_int_distribution<int64_t> pick(0, 3 * one_save.count() + 200);
  Ctx check;
  int saw_a = 0, saw_b = 0;
  for (int i = 0; i < kIterations; ++i) {
    kill_during(
        [&](uint64_t k) {
          if (grasp_model_save(k % 2 ? a.ctx : b.ctx, path.c_str()) != GRASP_OK) _exit(1);
        },
        std::chrono::microseconds(pick(rng)));
    if (HasFatalFailure()) return;
    const std::string now = read_bytes(path);
    ASSERT_TRUE(now == bytes_a || now == bytes_b) << "iteration " << i << ": " << now.size() << " bytes, neither model";
    ASSERT_EQ(grasp_model_load(check.ctx, path.c_str()), GRASP_OK) << "iteration " << i << ": " << err();
    (now == bytes_a ? saw_a : saw_b)++;
  }
  RecordProperty("old_file_after_kill", saw_a);
  RecordProperty("new_file_after_kill", saw_b);
  // The killed saves' temporaries are cleared by the next save: the model alone is left.
  ASSERT_EQ(grasp_model_save(a.ctx, path.c_str()), GRASP_OK) << err();
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"model.grasp"});
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(CrashSafety, DatasetSaveKilledAnywhereLeavesTheOldOrTheNewDataset) {
  // Two datasets that differ in classes and view count.
  Ds one, two;
  for (int i = 0; i < 3; ++i) {
    Scene scene(kShapes[0], i);
    ASSERT_EQ(grasp_dataset_add_view(one.ds, "slab", i, &scene.frame, nullptr), GRASP_OK) << err();
  }
  for (int i = 0; i < 2; ++i) {
    Scene scene(kShapes[2], i);
    ASSERT_EQ(grasp_dataset_add_view(two.ds, "drum", i, &scene.frame, nullptr), GRASP_OK) << err();
    grasp_demonstration demo = GRASP_DEMONSTRATION_INIT;
    demo.class_name = "drum";
    demo.alpha = i;
    ASSERT_EQ(grasp_dataset_add_demonstration(two.ds, &demo, nullptr), GRASP_OK) << err();
  }
  const std::string dir = testing::TempDir() + "/crash_safety_dataset";
  std::system(("rm -rf '" + dir + "'").c_str());
  ASSERT_EQ(grasp_dataset_save(one.ds, dir.c_str()), GRASP_OK) << err();
  const auto one_save = duration_of([&] { grasp_dataset_save(two.ds, dir.c_str()); });

  std::mt19937 rng(20240610);
  std::uniform_int_distribution<int64_t> pick(0, 3 * one_save.count() + 200);
  for (int i = 0; i < kIterations; ++i) {
    kill_during(
        [&](uint64_t k) {
          if (grasp_dataset_save(k % 2 ? one.ds : two.ds, dir.c_str()) != GRASP_OK) _exit(1);
        },
        std::chrono::microseconds(pick(rng)));
    if (HasFatalFailure()) return;
    grasp_dataset* back = nullptr;
    ASSERT_EQ(grasp_dataset_load(dir.c_str(), &back), GRASP_OK) << "iteration " << i << ": " << err();
    uint32_t views = 0, demos = 0;
    const char* name = nullptr;
    EXPECT_EQ(grasp_dataset_view_count(back, &views), GRASP_OK);
    EXPECT_EQ(grasp_dataset_demonstration_count(back, &demos), GRASP_OK);
    EXPECT_EQ(grasp_dataset_class_name(back, 0, &name), GRASP_OK);
    const bool is_one = views == 3 && demos == 0 && std::string(name) == "slab";
    const bool is_two = views == 2 && demos == 2 && std::string(name) == "drum";
    EXPECT_TRUE(is_one || is_two) << "iteration " << i << ": " << views << " views, " << demos << " demonstrations";
    // Every view's pixels are complete: the last pixel of each view is the scene's.
    for (uint32_t v = 0; v < views; ++v) {
      grasp_frame f = GRASP_FRAME_INIT;
      ASSERT_EQ(grasp_dataset_get_view(back, v, nullptr, nullptr, &f), GRASP_OK);
      Scene expected(is_one ? kShapes[0] : kShapes[2], v);
      EXPECT_EQ(0, std::memcmp(f.xyz, expected.xyz.data(), expected.xyz.size() * sizeof(float))) << "view " << v;
    }
    grasp_dataset_destroy(back);
  }
  // The next save clears what the killed ones left: its index and its own views only.
  ASSERT_EQ(grasp_dataset_save(two.ds, dir.c_str()), GRASP_OK) << err();
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"dataset.json", "views"}));
  EXPECT_EQ(files_in(dir + "/views").size(), 2u);
  std::system(("rm -rf '" + dir + "'").c_str());
}

// A save that fails half-way (here each file limited to 8 KB, as a full disk would stop it)
// leaves the previous dataset, without the views it had written.
TEST(CrashSafety, AFailedDatasetSaveLeavesThePreviousDatasetOnly) {
  Ds small, large;
  Scene scene(kShapes[0], 0.0);  // 200 x 150: 360 KB per view
  std::vector<float> corner(4 * 3 * 3, 0.5f);
  grasp_frame tiny = GRASP_FRAME_INIT;
  tiny.width = 4;
  tiny.height = 3;
  tiny.xyz = corner.data();
  ASSERT_EQ(grasp_dataset_add_view(small.ds, "slab", 0, &tiny, nullptr), GRASP_OK);
  ASSERT_EQ(grasp_dataset_add_view(large.ds, "slab", 0, &tiny, nullptr), GRASP_OK);
  ASSERT_EQ(grasp_dataset_add_view(large.ds, "slab", 1, &scene.frame, nullptr), GRASP_OK);
  const std::string dir = testing::TempDir() + "/failed_dataset_save";
  std::system(("rm -rf '" + dir + "'").c_str());
  ASSERT_EQ(grasp_dataset_save(small.ds, dir.c_str()), GRASP_OK) << err();
  const std::vector<std::string> before = files_in(dir + "/views");
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);  // write() then fails with EFBIG instead of killing the process
    const struct rlimit limit = {8192, 8192};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    const int rc = grasp_dataset_save(large.ds, dir.c_str());
    std::fprintf(stderr, "%s\n", grasp_error_message());
    _exit(rc == GRASP_E_IO ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the save should fail with GRASP_E_IO";
  EXPECT_EQ(files_in(dir + "/views"), before);
  grasp_dataset* back = nullptr;
  ASSERT_EQ(grasp_dataset_load(dir.c_str(), &back), GRASP_OK) << err();
  uint32_t views = 0;
  EXPECT_EQ(grasp_dataset_view_count(back, &views), GRASP_OK);
  EXPECT_EQ(views, 1u);
  grasp_dataset_destroy(back);
  std::system(("rm -rf '" + dir + "'").c_str());
}

// Temporaries of writers that died are removed by the next save into their folder; a live
// writer's (this process's parent here) are left. Any name the file system takes can be saved:
// the temporary's name does not grow with the destination's.
TEST(CrashSafety, StaleTemporariesAreRemovedAndLongNamesSave) {
  Ds d;
  ASSERT_EQ(fill(d.ds), GRASP_OK) << err();
  Ctx c;
  grasp_train_options o = GRASP_TRAIN_OPTIONS_INIT;
  o.svm_select = 0;
  ASSERT_EQ(grasp_train(c.ctx, d.ds, &o, nullptr, nullptr), GRASP_OK) << err();
  const std::string dir = testing::TempDir() + "/stale_temporaries";
  std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str());
  const pid_t dead = ::fork();
  if (dead == 0) _exit(0);
  ::waitpid(dead, nullptr, 0);
  const std::string d_pid = std::to_string(dead), live = std::to_string(::getppid());
  for (const std::string& name : {".grasp-tmp." + d_pid + ".0", "model.grasp.tmp." + d_pid + ".3",
                                  ".grasp-tmp." + live + ".0", std::string("notes.tmp.txt")}) {
    FILE* f = std::fopen((dir + "/" + name).c_str(), "wb");
    std::fputs("leftover", f);
    std::fclose(f);
  }
  ASSERT_EQ(grasp_model_save(c.ctx, (dir + "/model.grasp").c_str()), GRASP_OK) << err();
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{".grasp-tmp." + live + ".0", "model.grasp", "notes.tmp.txt"}));
  // 255 bytes, the longest name a Linux file system takes.
  const std::string longest = dir + "/" + std::string(249, 'm') + ".grasp";
  ASSERT_EQ(grasp_model_save(c.ctx, longest.c_str()), GRASP_OK) << err();
  EXPECT_EQ(grasp_model_load(c.ctx, longest.c_str()), GRASP_OK) << err();
  std::system(("rm -rf '" + dir + "'").c_str());
}
