// Teaching sessions through the C ABI (grasp_teach_*): what a person records is on disk when the
// call returns, survives the process being killed, resumes, trains, and one session holds a
// folder at a time.
#include <grasp/grasp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <thread>

#include "file_bytes.h"
#include "height_map_scenes.h"

namespace {

using namespace grasp_test;

std::string err() { return grasp_error_message(); }

struct Teach {
  grasp_teach* t = nullptr;
  int rc = GRASP_OK;
  explicit Teach(const std::string& folder) { rc = grasp_teach_open(folder.c_str(), &t); }
  ~Teach() { grasp_teach_close(t); }
};

std::string fresh_folder(const std::string& name) {
  const std::string dir = testing::TempDir() + "/teach_" + name;
  std::system(("rm -rf '" + dir + "'").c_str());
  return dir;
}

// A top grasp of the footprint, closing along `yaw` (as height_map_scenes.h's fill()).
void top_grasp(double yaw, double height, double pose[16]) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double p[16] = {-s, c, 0, 0.6 + 0.02 * c, c, s, 0, 0.02 * s, 0, 0, -1, height, 0, 0, 0, 1};
  std::memcpy(pose, p, sizeof p);
}

uint32_t count(const grasp_teach* t, int (*f)(const grasp_dataset*, uint32_t*)) {
  const grasp_dataset* ds = nullptr;
  EXPECT_EQ(grasp_teach_dataset(t, &ds), GRASP_OK);
  uint32_t n = 0;
  EXPECT_EQ(f(ds, &n), GRASP_OK);
  return n;
}

// The views and demonstrations of the folder as grasp_dataset_load reads it.
std::pair<uint32_t, uint32_t> on_disk(const std::string& folder) {
  Ds ds;
  grasp_dataset_destroy(ds.ds);
  ds.ds = nullptr;
  if (grasp_dataset_load(folder.c_str(), &ds.ds) != GRASP_OK) return {~0u, ~0u};
  uint32_t views = 0, demos = 0;
  grasp_dataset_view_count(ds.ds, &views);
  grasp_dataset_demonstration_count(ds.ds, &demos);
  return {views, demos};
}

}  // namespace

TEST(Teach, EveryStepIsOnDiskResumesAndTrains) {
  const std::string dir = fresh_folder("resume");
  {
    Teach t(dir);
    ASSERT_EQ(t.rc, GRASP_OK) << err();
    for (int s = 0; s < 2; ++s) {
      const Shape& shape = kShapes[s];
      for (int i = 0; i < 4; ++i) {
        const double alpha = i * M_PI / 6;
        Scene scene(shape, alpha);
        uint32_t view = 99;
        ASSERT_EQ(grasp_teach_add_view(t.t, shape.name, alpha, &scene.frame, &view), GRASP_OK) << err();
        EXPECT_EQ(view, uint32_t(4 * s + i));
        for (int k = 0; k < 3; ++k) {
          double pose[16];
          top_grasp(alpha + k * M_PI / 2, shape.height, pose);
          ASSERT_EQ(grasp_teach_add_demonstration(t.t, pose, nullptr), GRASP_OK) << err();
          // On disk as soon as the call returns.
          ASSERT_EQ(on_disk(dir), std::make_pair(uint32_t(4 * s + i + 1), uint32_t(12 * s + 3 * i + k + 1)));
        }
      }
    }
    uint32_t n = 0;
    ASSERT_EQ(grasp_teach_view_demonstrations(t.t, 7, &n), GRASP_OK) << err();
    EXPECT_EQ(n, 3u);
    EXPECT_EQ(grasp_teach_view_demonstrations(t.t, 8, &n), GRASP_E_INVALID_ARGUMENT);
  }
  // Reopened, the session continues where it was: undo walks back the last view's three
  // demonstrations, then the view, then the view before's last demonstration.
  {
    Teach t(dir);
    ASSERT_EQ(t.rc, GRASP_OK) << err();
    EXPECT_EQ(count(t.t, grasp_dataset_view_count), 8u);
    EXPECT_EQ(count(t.t, grasp_dataset_demonstration_count), 24u);
    uint32_t undid = 99;
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(grasp_teach_undo(t.t, &undid), GRASP_OK) << err();
      EXPECT_EQ(undid, GRASP_TEACH_UNDID_DEMONSTRATION);
    }
    ASSERT_EQ(grasp_teach_undo(t.t, &undid), GRASP_OK) << err();
    EXPECT_EQ(undid, GRASP_TEACH_UNDID_VIEW);
    EXPECT_EQ(on_disk(dir), std::make_pair(7u, 21u));
    ASSERT_EQ(grasp_teach_undo(t.t, &undid), GRASP_OK) << err();
    EXPECT_EQ(undid, GRASP_TEACH_UNDID_DEMONSTRATION);
    EXPECT_EQ(on_disk(dir), std::make_pair(7u, 20u));
  }
  // The undone view's file is gone: the folder holds the index, the lock and 7 views.
  EXPECT_EQ(std::system(("test $(ls '" + dir + "/views' | wc -l) -eq 7").c_str()), 0);
  // It trains as any dataset folder.
  Ds loaded;
  grasp_dataset_destroy(loaded.ds);
  ASSERT_EQ(grasp_dataset_load(dir.c_str(), &loaded.ds), GRASP_OK) << err();
  Ctx ctx;
  grasp_train_options o = GRASP_TRAIN_OPTIONS_INIT;
  o.svm_select = 0;
  ASSERT_EQ(grasp_train(ctx.ctx, loaded.ds, &o, nullptr, nullptr), GRASP_OK) << err();
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(Teach, UndoingAClassesOnlyViewRemovesTheClass) {
  const std::string dir = fresh_folder("class");
  Teach t(dir);
  ASSERT_EQ(t.rc, GRASP_OK) << err();
  Scene a(kShapes[0], 0), b(kShapes[1], 0);
  ASSERT_EQ(grasp_teach_add_view(t.t, "slab", 0, &a.frame, nullptr), GRASP_OK) << err();
  ASSERT_EQ(grasp_teach_add_view(t.t, "tower", 0, &b.frame, nullptr), GRASP_OK) << err();
  EXPECT_EQ(count(t.t, grasp_dataset_class_count), 2u);
  uint32_t undid = 99;
  ASSERT_EQ(grasp_teach_undo(t.t, &undid), GRASP_OK) << err();
  EXPECT_EQ(undid, GRASP_TEACH_UNDID_VIEW);
  EXPECT_EQ(count(t.t, grasp_dataset_class_count), 1u);
  EXPECT_EQ(on_disk(dir), std::make_pair(1u, 0u));  // loadable: every listed class has a record
  ASSERT_EQ(grasp_teach_undo(t.t, &undid), GRASP_OK) << err();
  ASSERT_EQ(grasp_teach_undo(t.t, &undid), GRASP_OK) << err();
  EXPECT_EQ(undid, GRASP_TEACH_UNDID_NOTHING);
  EXPECT_EQ(on_disk(dir), std::make_pair(0u, 0u));
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(Teach, BadInputIsRefusedAndChangesNothing) {
  const std::string dir = fresh_folder("bad");
  grasp_teach* none = nullptr;
  EXPECT_EQ(grasp_teach_open(nullptr, &none), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_teach_open(dir.c_str(), nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_teach_open("", &none), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_teach_open("/proc/no/such/folder", &none), GRASP_E_IO);
  EXPECT_EQ(none, nullptr);
  grasp_teach_close(nullptr);
  Teach t(dir);
  ASSERT_EQ(t.rc, GRASP_OK) << err();
  double pose[16];
  top_grasp(0, 0.05, pose);
  EXPECT_EQ(grasp_teach_add_demonstration(t.t, pose, nullptr), GRASP_E_INVALID_ARGUMENT);  // no view yet
  EXPECT_NE(err().find("capture a view"), std::string::npos) << err();
  Scene scene(kShapes[0], 0);
  EXPECT_EQ(grasp_teach_add_view(t.t, "", 0, &scene.frame, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_teach_add_view(t.t, "slab", NAN, &scene.frame, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_teach_add_view(t.t, "slab", 0, nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);
  grasp_frame camera = scene.frame;
  camera.coords = GRASP_COORDS_SENSOR;
  EXPECT_EQ(grasp_teach_add_view(t.t, "slab", 0, &camera, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(count(t.t, grasp_dataset_class_count), 0u);
  ASSERT_EQ(grasp_teach_add_view(t.t, "slab", 0, &scene.frame, nullptr), GRASP_OK) << err();
  double skew[16];
  std::memcpy(skew, pose, sizeof skew);
  skew[0] = 2;  // not a rotation
  EXPECT_EQ(grasp_teach_add_demonstration(t.t, skew, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_teach_add_demonstration(t.t, nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_teach_add_demonstration(nullptr, pose, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_teach_undo(nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_teach_dataset(t.t, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(count(t.t, grasp_dataset_demonstration_count), 0u);
  EXPECT_EQ(on_disk(dir), std::make_pair(1u, 0u));
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(Teach, OneSessionHoldsAFolderAndDyingReleasesIt) {
  const std::string dir = fresh_folder("lock");
  {
    Teach first(dir);
    ASSERT_EQ(first.rc, GRASP_OK) << err();
    // This process again, a save into the folder, and another process: refused, naming us.
    Teach second(dir);
    EXPECT_EQ(second.rc, GRASP_E_IO);
    EXPECT_NE(err().find("pid " + std::to_string(::getpid())), std::string::npos) << err();
    Ds ds;
    Scene scene(kShapes[0], 0);
    ASSERT_EQ(grasp_dataset_add_view(ds.ds, "slab", 0, &scene.frame, nullptr), GRASP_OK) << err();
    EXPECT_EQ(grasp_dataset_save(ds.ds, dir.c_str()), GRASP_E_IO);
    EXPECT_NE(err().find("being taught"), std::string::npos) << err();
    std::fflush(nullptr);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      grasp_teach* t = nullptr;
      _exit(grasp_teach_open(dir.c_str(), &t) == GRASP_E_IO ? 0 : 1);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "another process opened a folder being taught";
  }
  // A session whose process is killed holds the folder no longer.
  std::fflush(nullptr);
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    grasp_teach* t = nullptr;
    if (grasp_teach_open(dir.c_str(), &t) != GRASP_OK) _exit(1);
    (void)!::write(ready[1], "k", 1);
    for (;;) ::pause();
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  {
    Teach busy(dir);
    EXPECT_EQ(busy.rc, GRASP_E_IO);
  }
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  ::close(ready[0]);
  ::close(ready[1]);
  Teach after(dir);
  EXPECT_EQ(after.rc, GRASP_OK) << err();
  std::system(("rm -rf '" + dir + "'").c_str());
}

// A child records demonstrations as fast as it can, telling the parent after each call returned,
// and is killed at a random moment: the folder then loads and holds every acknowledged
// demonstration (and at most the one in flight).
TEST(Teach, KilledAnywhereKeepsEveryRecordedDemonstration) {
  const std::string dir = fresh_folder("kill");
  std::mt19937 rng(20261225);
  std::uniform_int_distribution<int> delay_us(0, 30000);
  uint32_t most = 0;  // the most demonstrations acknowledged before a kill
  for (int iteration = 0; iteration < 12; ++iteration) {
    std::system(("rm -rf '" + dir + "'").c_str());
    int acks[2];
    ASSERT_EQ(::pipe(acks), 0);
    std::fflush(nullptr);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::close(acks[0]);
      grasp_teach* t = nullptr;
      if (grasp_teach_open(dir.c_str(), &t) != GRASP_OK) _exit(1);
      Scene scene(kShapes[2], 0);
      if (grasp_teach_add_view(t, "drum", 0, &scene.frame, nullptr) != GRASP_OK) _exit(1);
      (void)!::write(acks[1], "v", 1);
      for (int k = 0;; ++k) {
        double pose[16];
        top_grasp(k * 0.1, 0.08, pose);
        if (grasp_teach_add_demonstration(t, pose, nullptr) != GRASP_OK) _exit(1);
        (void)!::write(acks[1], "d", 1);
      }
    }
    ::close(acks[1]);
    char c = 0;
    ASSERT_EQ(::read(acks[0], &c, 1), 1);  // the view is captured
    // Some kills after a few demonstrations whatever the disk's speed, then at a random moment.
    uint32_t early = 0;
    for (int k = 0; k < iteration % 4; ++k) early += ::read(acks[0], &c, 1) == 1 ? 1 : 0;
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    ::kill(child, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the teaching child exited by itself";
    uint32_t acknowledged = early;
    while (::read(acks[0], &c, 1) == 1) ++acknowledged;
    ::close(acks[0]);
    most = std::max(most, acknowledged);
    const auto [views, demos] = on_disk(dir);
    ASSERT_EQ(views, 1u) << "iteration " << iteration << ": the folder does not load: " << err();
    EXPECT_GE(demos, acknowledged) << "iteration " << iteration;
    EXPECT_LE(demos, acknowledged + 1) << "iteration " << iteration;
    // And the next session resumes it.
    Teach t(dir);
    ASSERT_EQ(t.rc, GRASP_OK) << err();
    EXPECT_EQ(count(t.t, grasp_dataset_demonstration_count), demos);
  }
  EXPECT_GT(most, 2u);
  RecordProperty("most_demonstrations_before_a_kill", int(most));
  std::system(("rm -rf '" + dir + "'").c_str());
}

// grasp_fit_check: the fit check at a pose a person placed, on the 6 × 6 × 12 cm tower.
TEST(FitCheck, JudgesTheHandWhereItIsPlaced) {
  Ctx ctx;
  ASSERT_NE(ctx.ctx, nullptr);
  Scene scene(kShapes[1], 0);
  // Straight down over the tower, closing along base x, 8 cm above its top.
  const double above[16] = {-0.0, 1, 0, 0.6, 1, 0, 0, 0, 0, 0, -1, 0.20, 0, 0, 0, 1};
  grasp_orient_options hand = GRASP_ORIENT_OPTIONS_INIT;
  hand.hand_aperture = 0.08;
  grasp_fit_result r{};
  r.struct_size = sizeof r;
  ASSERT_EQ(grasp_fit_check(ctx.ctx, &scene.frame, above, &hand, &r), GRASP_OK) << err();
  EXPECT_EQ(r.fits, 1u);
  EXPECT_EQ(r.touches, 1u);
  EXPECT_NEAR(r.advance, 0.08, 0.005);         // down to the top face
  EXPECT_NEAR(r.width, 0.06, 0.01);            // the tower's width between the plates
  EXPECT_NEAR(r.object_mean[0], 0.6, 0.01);
  EXPECT_GT(r.points_between, 10u);
  EXPECT_GT(r.object_points, r.points_between);
  // A hand opening 5 cm does not pass around it.
  hand.hand_aperture = 0.05;
  ASSERT_EQ(grasp_fit_check(ctx.ctx, &scene.frame, above, &hand, &r), GRASP_OK) << err();
  EXPECT_EQ(r.fits, 0u);
  EXPECT_EQ(r.touches, 1u);
  EXPECT_NEAR(r.width, 0.06, 0.01);
  // Moved 1 cm along its closing axis, 5 cm over the top: the tower is off centre between the
  // plates, and fits; moved 6 cm, the −y plate would come down on the tower's top.
  hand.hand_aperture = 0.08;
  double off[16];
  std::memcpy(off, above, sizeof off);
  off[3] = 0.61;
  off[11] = 0.17;
  ASSERT_EQ(grasp_fit_check(ctx.ctx, &scene.frame, off, &hand, &r), GRASP_OK) << err();
  EXPECT_EQ(r.fits, 1u);
  EXPECT_NEAR(r.advance, 0.05, 0.005);
  EXPECT_NEAR(r.y_min, -0.04, 0.006);
  EXPECT_NEAR(r.y_max, 0.02, 0.006);
  off[3] = 0.66;
  ASSERT_EQ(grasp_fit_check(ctx.ctx, &scene.frame, off, &hand, &r), GRASP_OK) << err();
  EXPECT_EQ(r.touches, 1u);
  EXPECT_EQ(r.fits, 0u);
  EXPECT_LT(r.y_min, -0.08);
  // 15 cm off, no object is near the hand.
  grasp_fit_result kept = r;
  off[3] = 0.75;
  EXPECT_EQ(grasp_fit_check(ctx.ctx, &scene.frame, off, &hand, &r), GRASP_E_NO_OBJECT);
  EXPECT_EQ(std::memcmp(&r, &kept, sizeof r), 0);
  // Bad input: refused, *out untouched.
  grasp_fit_result untouched = r;
  hand.hand_aperture = 0;
  EXPECT_EQ(grasp_fit_check(ctx.ctx, &scene.frame, above, &hand, &r), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(err().find("hand_aperture"), std::string::npos) << err();
  hand.hand_aperture = 0.08;
  double skew[16];
  std::memcpy(skew, above, sizeof skew);
  skew[0] = 1;  // not a rotation
  EXPECT_EQ(grasp_fit_check(ctx.ctx, &scene.frame, skew, &hand, &r), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_fit_check(nullptr, &scene.frame, above, &hand, &r), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_fit_check(ctx.ctx, nullptr, above, &hand, &r), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_fit_check(ctx.ctx, &scene.frame, nullptr, &hand, &r), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_fit_check(ctx.ctx, &scene.frame, above, nullptr, &r), GRASP_E_INVALID_ARGUMENT);
  r.struct_size = sizeof r + 8;
  EXPECT_EQ(grasp_fit_check(ctx.ctx, &scene.frame, above, &hand, &r), GRASP_E_VERSION);
  r.struct_size = sizeof r;
  EXPECT_EQ(std::memcmp(&r, &untouched, sizeof r), 0);
}
