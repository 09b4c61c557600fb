#include "teacher.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>

#include "orienter.h"

namespace grasp_orienter {
namespace {

[[noreturn]] void fail(const std::string& message) { throw OrientError(message); }

Eigen::Matrix4d offset_matrix(const std::vector<double>& o) {
  if (o.size() != 7) fail("the tool offset needs 7 numbers (x y z qx qy qz qw), not " + std::to_string(o.size()));
  for (double v : o)
    if (!std::isfinite(v)) fail("the tool offset has a non-finite number");
  const Eigen::Quaterniond q(o[6], o[3], o[4], o[5]);
  if (std::abs(q.norm() - 1) > 1e-3) fail("the tool offset's quaternion is not a unit quaternion (norm " + std::to_string(q.norm()) + ")");
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = q.normalized().toRotationMatrix();
  m.topRightCorner<3, 1>() = Eigen::Vector3d(o[0], o[1], o[2]);
  return m;
}

}  // namespace

Teacher::Teacher(const TeachOptions& options) : options_(options), offset_(offset_matrix(options.tool_offset)) {
  if (options.dataset.empty()) fail("the dataset folder is required");
  check(grasp_teach_open(options.dataset.c_str(), &teach_), "cannot teach into '" + options.dataset + "'");
  try {
    if (!options.arm.empty()) joint_names_ = open_arm(options.arm, options.arm_config, &arm_);
  } catch (...) {
    grasp_teach_close(teach_);
    throw;
  }
}

Teacher::~Teacher() {
  grasp_arm_close(arm_);
  grasp_teach_close(teach_);
}

const grasp_dataset* Teacher::ds() const {
  const grasp_dataset* d = nullptr;
  check(grasp_teach_dataset(teach_, &d), "the session's dataset");
  return d;
}

uint32_t Teacher::capture(const std::string& class_name, double alpha, const Frame& frame) {
  if (!frame.base_coords) fail("a view must be in the base frame (set ~base_frame): its \"up\" must be known");
  const grasp_frame f = frame.view();
  uint32_t index = 0;
  check(grasp_teach_add_view(teach_, class_name.c_str(), alpha, &f, &index), "capturing the view");
  return index;
}

Eigen::Matrix4d Teacher::record(const Eigen::Matrix4d& read) {
  const Eigen::Matrix4d pose = read * offset_;
  double m[16];
  for (int i = 0; i < 16; ++i) m[i] = pose(i / 4, i % 4);
  check(grasp_teach_add_demonstration(teach_, m, nullptr), "recording the demonstration");
  return pose;
}

Eigen::Matrix4d Teacher::forward_kinematics(const std::vector<std::string>& names, const std::vector<double>& positions) const {
  if (!arm_) fail("no arm driver is configured (~arm): poses come from tf");
  if (names.size() != positions.size())
    fail("the joint state has " + std::to_string(names.size()) + " names and " + std::to_string(positions.size()) + " positions");
  std::vector<double> q;
  for (const std::string& joint : joint_names_) {
    size_t k = 0;
    while (k < names.size() && names[k] != joint) ++k;
    if (k == names.size()) fail("the joint state has no joint '" + joint + "' of the arm");
    if (!std::isfinite(positions[k])) fail("joint '" + joint + "' is not finite");
    q.push_back(positions[k]);
  }
  double m[16];
  check(grasp_arm_fk(arm_, q.data(), uint32_t(q.size()), m), "forward kinematics");
  Eigen::Matrix4d pose;
  for (int i = 0; i < 16; ++i) pose(i / 4, i % 4) = m[i];
  return pose;
}

uint32_t Teacher::undo() {
  uint32_t undid = GRASP_TEACH_UNDID_NOTHING;
  check(grasp_teach_undo(teach_, &undid), "undo");
  return undid;
}

void Teacher::verify_on_disk() const {
  grasp_dataset* read = nullptr;
  check(grasp_dataset_load(options_.dataset.c_str(), &read), "reading '" + options_.dataset + "' back");
  uint32_t views = 0, demos = 0;
  grasp_dataset_view_count(read, &views);
  grasp_dataset_demonstration_count(read, &demos);
  grasp_dataset_destroy(read);
  if (views != this->views().size() || demos != demonstrations())
    fail("the folder holds " + std::to_string(views) + " views and " + std::to_string(demos) +
         " demonstrations; the session " + std::to_string(this->views().size()) + " and " + std::to_string(demonstrations()));
}

std::vector<TaughtView> Teacher::views() const {
  const grasp_dataset* d = ds();
  uint32_t n = 0;
  check(grasp_dataset_view_count(d, &n), "views");
  std::vector<TaughtView> out(n);
  for (uint32_t i = 0; i < n; ++i) {
    uint32_t cls = 0;
    const char* name = nullptr;
    check(grasp_dataset_get_view(d, i, &cls, &out[i].alpha, nullptr), "view");
    check(grasp_dataset_class_name(d, cls, &name), "class name");
    out[i].class_name = name;
    check(grasp_teach_view_demonstrations(teach_, i, &out[i].demonstrations), "view demonstrations");
  }
  return out;
}

uint32_t Teacher::demonstrations() const {
  uint32_t n = 0;
  check(grasp_dataset_demonstration_count(ds(), &n), "demonstrations");
  return n;
}

int Teacher::current_view() const {
  uint32_t n = 0;
  check(grasp_dataset_view_count(ds(), &n), "views");
  return int(n) - 1;
}

std::vector<Eigen::Vector3f> Teacher::current_points(uint32_t stride) const {
  std::vector<Eigen::Vector3f> out;
  const int v = current_view();
  if (v < 0) return out;
  grasp_frame f = GRASP_FRAME_INIT;
  check(grasp_dataset_get_view(ds(), uint32_t(v), nullptr, nullptr, &f), "view");
  const size_t n = size_t(f.width) * f.height;
  for (size_t i = 0; i < n; i += stride > 0 ? stride : 1) {
    const float* p = f.xyz + 3 * i;  // packed (grasp_dataset_get_view)
    if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) out.emplace_back(p[0], p[1], p[2]);
  }
  return out;
}

std::vector<Eigen::Matrix4d> Teacher::current_poses() const {
  std::vector<Eigen::Matrix4d> out;
  const int v = current_view();
  if (v < 0) return out;
  const grasp_dataset* d = ds();
  uint32_t cls = 0, n = 0;
  double alpha = 0;
  const char* name = nullptr;
  check(grasp_dataset_get_view(d, uint32_t(v), &cls, &alpha, nullptr), "view");
  check(grasp_dataset_class_name(d, cls, &name), "class name");
  check(grasp_dataset_demonstration_count(d, &n), "demonstrations");
  for (uint32_t i = 0; i < n; ++i) {
    grasp_demonstration demo = GRASP_DEMONSTRATION_INIT;
    check(grasp_dataset_get_demonstration(d, i, &demo), "demonstration");
    if (demo.alpha != alpha || std::strcmp(demo.class_name, name) != 0) continue;
    Eigen::Matrix4d m;
    for (int k = 0; k < 16; ++k) m(k / 4, k % 4) = demo.pose[k];
    out.push_back(m);
  }
  return out;
}

}  // namespace grasp_orienter
