// grasp record: the paper's teaching workflow on a robot. For each view the camera captures the
// object, the arm goes into teach (gravity-compensation) mode, and every pose the operator
// shows is recorded as a demonstration of that view. Interactive on a terminal, or scripted.
// The dataset is a teaching session (grasp_teach_*): every view and pose is on disk as soon as
// it is recorded, an existing dataset in the folder is continued, and the folder is locked
// while the command runs.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "cli.h"

namespace cli {

int cmd_record(int argc, char** argv) {
  const Args a(argc, argv, 2, {"--isolate"},
               {"--camera", "--camera-config", "--arm", "--arm-config", "--out", "--script"});
  const grasp_driver_options drivers = driver_options(a);
  const std::string out = a.require("--out");
  grasp_camera* cam_raw = nullptr;
  check(grasp_camera_open_v2(a.require("--camera").c_str(), config_argument(a, "--camera-config").c_str(), &drivers,
                             &cam_raw),
        "cannot open camera " + a.get("--camera"));
  Camera cam(cam_raw);
  grasp_arm* arm_raw = nullptr;
  check(grasp_arm_open_v2(a.require("--arm").c_str(), config_argument(a, "--arm-config").c_str(), &drivers, &arm_raw),
        "cannot open arm " + a.get("--arm"));
  Arm arm(arm_raw);
  grasp_arm_info info = GRASP_ARM_INFO_INIT;
  check(grasp_arm_describe(arm.get(), &info), "arm describe");

  const Teach session = open_teaching(out);
  std::ifstream script;
  if (a.has("--script")) {
    script.open(a.get("--script"));
    if (!script) throw Failure("cannot read " + a.get("--script"));
  }
  std::istream& in = a.has("--script") ? static_cast<std::istream&>(script) : std::cin;
  const bool interactive = !a.has("--script") && ::isatty(0);
  std::string cls;
  double alpha = NAN;
  uint32_t views = 0, poses = 0, line_no = 0;
  // Everything is on disk already: read the folder back and say what it holds.
  auto save = [&] {
    const auto [on_disk_views, on_disk_poses] = dataset_counts(out);
    std::fprintf(stderr, "%s holds %u views and %u demonstrations (%u and %u of them recorded now)\n", out.c_str(),
                 on_disk_views, on_disk_poses, views, poses);
  };
  for (std::string line;;) {
    if (interactive) std::fprintf(stderr, "record> ");
    if (!std::getline(in, line)) break;
    ++line_no;
    std::istringstream words(line);
    std::string cmd;
    words >> cmd;
    const std::string where = a.has("--script") ? a.get("--script") + ":" + std::to_string(line_no) + ": " : "";
    try {
      if (cmd.empty() && !interactive) continue;
      if (cmd == "#" || (!cmd.empty() && cmd[0] == '#')) continue;
      if (cmd == "class") {
        words >> cls;
        if (cls.empty()) throw UsageError("class needs a name");
        alpha = NAN;
      } else if (cmd == "view") {
        double deg;
        if (cls.empty()) throw UsageError("say which object first: class NAME");
        if (!(words >> deg)) throw UsageError("view needs the rotation in degrees");
        grasp_frame f = GRASP_FRAME_INIT;
        check(grasp_camera_capture(cam.get(), &f), "capture");
        if (f.coords != GRASP_COORDS_BASE)
          throw Failure("the capture is in camera coordinates: give the camera its extrinsics (camera to base)");
        alpha = deg * M_PI / 180;
        check(grasp_teach_add_view(session.get(), cls.c_str(), alpha, &f, nullptr), "adding the view");
        check(grasp_arm_teach(arm.get(), 1), "teach mode");
        ++views;
        std::fprintf(stderr, "view %u: %s at %.1f°; move the arm to each grasp and record it\n", views, cls.c_str(), deg);
      } else if (cmd == "pose" || cmd.empty()) {
        if (std::isnan(alpha)) throw UsageError("capture a view first: view ALPHA");
        double q[GRASP_MAX_DOF], pose[16];
        check(grasp_arm_read_joints(arm.get(), q, info.dof), "reading the joints");
        check(grasp_arm_fk(arm.get(), q, info.dof, pose), "forward kinematics");
        check(grasp_teach_add_demonstration(session.get(), pose, nullptr), "adding the demonstration");
        ++poses;
        std::fprintf(stderr, "demonstration %u: tool at (%.3f, %.3f, %.3f) m\n", poses, pose[3], pose[7], pose[11]);
      } else if (cmd == "joints") {
        std::vector<double> q;
        for (double x; words >> x;) q.push_back(x);
        if (q.size() != info.dof) throw UsageError("joints needs " + std::to_string(info.dof) + " values (radians)");
        check(grasp_arm_teach_set_joints(arm.get(), q.data(), info.dof), "moving the joints");
      } else if (cmd == "save") {
        save();
      } else if (cmd == "quit") {
        break;
      } else {
        throw UsageError("unknown command \"" + cmd + "\" (class, view, pose, joints, save, quit)");
      }
    } catch (const UsageError& e) {
      if (!interactive) throw UsageError(where + e.what());
      std::fprintf(stderr, "%s\n", e.what());
    } catch (const Failure& e) {
      if (!interactive) throw Failure(where + e.what(), e.status);
      std::fprintf(stderr, "%s\n", e.what());
    }
  }
  grasp_arm_teach(arm.get(), 0);
  save();
  return kExitOk;
}

}  // namespace cli
