// The cost of isolated drivers (grasp.h, "Drivers"): each call in process (Arg 0) and isolated
// in a child process (Arg 1), through the public C ABI.
//   BM_Driver_Capture       camera_files replaying one 640x480 PCD (the file is read and parsed
//                           each capture in both modes; isolated adds the copy into shared
//                           memory and one round trip)
//   BM_Driver_Fk            arm_dh (WAM 7-DOF) forward kinematics: one round trip
//   BM_Driver_Ik            arm_dh's own IK on reachable poses: one round trip plus its FK check
//   BM_Driver_UrdfFk/UrdfIk the same WAM through arm_urdf (data/arms/urdf/wam7.urdf), when built
//   BM_Driver_NumericIk     the library's numeric IK over arm_dh_fk_only's fk: a round trip per
//                           fk, many per solve
#include <benchmark/benchmark.h>
#include <grasp/grasp.h>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "fixture.h"

namespace {

grasp_driver_options mode_options(int64_t isolated) {
  grasp_driver_options o = GRASP_DRIVER_OPTIONS_INIT;
  o.mode = isolated ? GRASP_DRIVER_ISOLATED : GRASP_DRIVER_IN_PROCESS;
  return o;
}

// A 640x480 PCD of a simulated view, written once into the benchmark's build folder.
const std::string& vga_pcd() {
  static const std::string path = [] {
    bench::Query q;
    if (!bench::render_query("mug", 0.3, 640, 480, 7, &q)) {
      std::fprintf(stderr, "cannot render the benchmark's frame\n");
      std::abort();
    }
    const std::string file = std::string(GRASP_BENCH_BUILD_DIR) + "/driver_bench_vga.pcd";
    const grasp_frame f = q.frame();
    bench::check(grasp_frame_write_pcd(&f, nullptr, file.c_str()), "grasp_frame_write_pcd");
    return file;
  }();
  return path;
}

void BM_Driver_Capture(benchmark::State& state) {
  const grasp_driver_options o = mode_options(state.range(0));
  const std::string config = "{\"path\": \"" + vga_pcd() + "\"}";
  grasp_camera* cam = nullptr;
  bench::check(grasp_camera_open_v2("camera_files", config.c_str(), &o, &cam), "grasp_camera_open_v2");
  for (auto _ : state) {
    grasp_frame f = GRASP_FRAME_INIT;
    bench::check(grasp_camera_capture(cam, &f), "grasp_camera_capture");
    benchmark::DoNotOptimize(f.xyz);
  }
  grasp_camera_close(cam);
}
BENCHMARK(BM_Driver_Capture)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The WAM 7-DOF: arm_dh's preset, or (arm_urdf) data/arms/urdf/wam7.urdf, the same arm.
grasp_arm* open_arm(const char* driver, int64_t isolated) {
  const grasp_driver_options o = mode_options(isolated);
  const std::string config = std::string(driver) == "arm_urdf"
                                 ? "{\"urdf\": \"" GRASP_BENCH_SOURCE_DIR "/data/arms/urdf/wam7.urdf\"}"
                                 : "{\"preset\": \"wam7\"}";
  grasp_arm* arm = nullptr;
  bench::check(grasp_arm_open_v2(driver, config.c_str(), &o, &arm), "grasp_arm_open_v2");
  return arm;
}

// Reachable tool poses: FK of random in-limit joints (seeded).
std::vector<std::vector<double>> reachable_poses(grasp_arm* arm, size_t n) {
  grasp_arm_info info = GRASP_ARM_INFO_INIT;
  bench::check(grasp_arm_describe(arm, &info), "grasp_arm_describe");
  std::mt19937 rng(20261218);
  std::vector<std::vector<double>> poses;
  for (size_t k = 0; k < n; ++k) {
    std::vector<double> q(info.dof), pose(16);
    for (uint32_t j = 0; j < info.dof; ++j)
      q[j] = std::uniform_real_distribution<double>(info.lower[j], info.upper[j])(rng);
    bench::check(grasp_arm_fk(arm, q.data(), info.dof, pose.data()), "grasp_arm_fk");
    poses.push_back(pose);
  }
  return poses;
}

void fk_loop(benchmark::State& state, const char* driver) {
  grasp_arm* arm = open_arm(driver, state.range(0));
  const double q[7] = {0.1, -0.4, 0.3, 1.2, -0.5, 0.6, 0.2};
  double pose[16];
  for (auto _ : state) bench::check(grasp_arm_fk(arm, q, 7, pose), "grasp_arm_fk");
  grasp_arm_close(arm);
}

void BM_Driver_Fk(benchmark::State& state) { fk_loop(state, "arm_dh"); }
BENCHMARK(BM_Driver_Fk)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void ik_loop(benchmark::State& state, const char* driver) {
  grasp_arm* arm = open_arm(driver, state.range(0));
  const auto poses = reachable_poses(arm, 32);
  double q[7];
  size_t i = 0, solved = 0;
  for (auto _ : state) solved += grasp_arm_ik(arm, poses[i++ % poses.size()].data(), nullptr, q, 7) == GRASP_OK;
  state.counters["solved"] = double(solved) / double(i);
  grasp_arm_close(arm);
}

void BM_Driver_Ik(benchmark::State& state) { ik_loop(state, "arm_dh"); }
BENCHMARK(BM_Driver_Ik)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

#ifdef GRASP_BENCH_ARM_URDF
void BM_Driver_UrdfFk(benchmark::State& state) { fk_loop(state, "arm_urdf"); }
BENCHMARK(BM_Driver_UrdfFk)->Arg(0)->Unit(benchmark::kMicrosecond);
void BM_Driver_UrdfIk(benchmark::State& state) { ik_loop(state, "arm_urdf"); }
BENCHMARK(BM_Driver_UrdfIk)->Arg(0)->Unit(benchmark::kMicrosecond);
#endif

void BM_Driver_NumericIk(benchmark::State& state) { ik_loop(state, "grasp_arm_dh_fk_only.so"); }
BENCHMARK(BM_Driver_NumericIk)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
