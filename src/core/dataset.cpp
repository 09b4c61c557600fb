#include "core/dataset.h"

#include <Eigen/LU>
#include <cmath>

#include "core/error.h"

namespace grasp {

void validate_rigid_pose(const Eigen::Matrix4d& pose, const std::string& what) {
  require(pose.allFinite(), what + " has a non-finite entry");
  require(pose(3, 0) == 0 && pose(3, 1) == 0 && pose(3, 2) == 0 && pose(3, 3) == 1,
          what + " does not end with the row 0 0 0 1");
  const Eigen::Matrix3d r = pose.topLeftCorner<3, 3>();
  const double ortho = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  require(ortho < 1e-6, what + " rotation is not orthonormal (|RᵀR − I| = " + std::to_string(ortho) + ")");
  require(r.determinant() > 0, what + " rotation is a reflection (det < 0)");
}

int Dataset::find_class(std::string_view name) const {
  for (size_t i = 0; i < classes_.size(); ++i)
    if (classes_[i] == name) return static_cast<int>(i);
  return -1;
}

void validate_class_name(std::string_view name) {
  require(!name.empty(), "class name is empty");
  require(name.size() <= kMaxNameLength, "class name is longer than " +
                                             std::to_string(kMaxNameLength) + " bytes");
  for (char c : name)
    require(static_cast<unsigned char>(c) >= 0x20 && c != 0x7f,
            "class name contains a control character (NUL, newline, tab, ...)");
  // UTF-8: a lead byte, then as many continuation bytes as it says; no overlong forms,
  // surrogates or code points beyond U+10FFFF.
  for (size_t i = 0; i < name.size();) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    const size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    bool ok = n > 0 && i + n <= name.size();
    uint32_t cp = n == 1 ? c : n == 2 ? (c & 0x1fu) : n == 3 ? (c & 0x0fu) : (c & 0x07u);
    for (size_t k = 1; ok && k < n; ++k) {
      const unsigned char d = static_cast<unsigned char>(name[i + k]);
      ok = (d >> 6) == 0x2;
      cp = (cp << 6) | (d & 0x3fu);
    }
    const uint32_t least[] = {0, 0, 0x80, 0x800, 0x10000};
    ok = ok && cp >= least[n] && cp <= 0x10ffff && !(cp >= 0xd800 && cp <= 0xdfff);
    require(ok, "class name is not valid UTF-8 (at byte " + std::to_string(i) + ")");
    i += n;
  }
}

uint32_t Dataset::intern(std::string_view name, bool* created) {
  validate_class_name(name);
  const int id = find_class(name);
  *created = id < 0;
  if (id >= 0) return static_cast<uint32_t>(id);
  require(classes_.size() < kMaxClasses,
          "dataset already has the maximum of " + std::to_string(kMaxClasses) + " classes");
  classes_.emplace_back(name);
  return static_cast<uint32_t>(classes_.size() - 1);
}

void Dataset::set_camera(const CameraGeometry& camera) {
  validate_recorded(camera);
  camera_ = recorded_part(camera);
}

uint32_t Dataset::add_class(std::string_view class_name) {
  bool created = false;
  return intern(class_name, &created);
}

void Dataset::rollback_class(bool created) {
  if (created) classes_.pop_back();
}

void Dataset::drop_class_if_unused(uint32_t id) {
  if (id + 1 != classes_.size()) return;
  for (const ViewRecord& v : views_)
    if (v.class_id == id) return;
  for (const Demonstration& d : demos_)
    if (d.class_id == id) return;
  classes_.pop_back();
}

void Dataset::remove_last_view() {
  require(!views_.empty(), "the dataset has no view to remove");
  const uint32_t id = views_.back().class_id;
  views_.pop_back();
  drop_class_if_unused(id);
}

void Dataset::remove_last_demonstration() {
  require(!demos_.empty(), "the dataset has no demonstration to remove");
  const uint32_t id = demos_.back().class_id;
  demos_.pop_back();
  drop_class_if_unused(id);
}

uint32_t Dataset::add_view(std::string_view class_name, double alpha, const FrameRef& frame) {
  // Validate everything before copying the pixels.
  require(std::isfinite(alpha), "view alpha is not finite");
  require(frame.coords() == Coords::kBase,
          "a training view must be in base coordinates (GRASP_COORDS_BASE): its \"up\" must be known");
  return add_view(class_name, alpha, Frame(frame));
}

uint32_t Dataset::add_view(std::string_view class_name, double alpha, Frame frame) {
  require(std::isfinite(alpha), "view alpha is not finite");
  require(frame.width() > 0 && frame.height() > 0, "view frame is empty");
  require(frame.coords() == Coords::kBase,
          "a training view must be in base coordinates (GRASP_COORDS_BASE): its \"up\" must be known");
  require(views_.size() < kMaxViews,
          "dataset already has the maximum of " + std::to_string(kMaxViews) + " views");
  bool created = false;
  const uint32_t id = intern(class_name, &created);
  try {
    views_.push_back(ViewRecord{id, wrap_angle_2pi(alpha), std::move(frame)});
  } catch (...) {
    rollback_class(created);
    throw;
  }
  return static_cast<uint32_t>(views_.size() - 1);
}

uint32_t Dataset::add_demonstration(std::string_view class_name, double alpha,
                                    const Eigen::Matrix4d& pose, DemoReference reference,
                                    const Eigen::Vector3d& object_mean) {
  require(std::isfinite(alpha), "demonstration alpha is not finite");
  validate_rigid_pose(pose, "demonstration pose");
  require(reference == DemoReference::kView || reference == DemoReference::kMean,
          "demonstration reference " + std::to_string(static_cast<uint32_t>(reference)) +
              " is neither GRASP_DEMO_REF_VIEW nor GRASP_DEMO_REF_MEAN");
  require(reference != DemoReference::kMean || object_mean.allFinite(),
          "demonstration object_mean is not finite");
  require(pose.topRightCorner<3, 1>().norm() <= kMaxDemoDistance,
          "demonstration pose lies " + std::to_string(pose.topRightCorner<3, 1>().norm()) +
              " m from the base frame's origin, farther than GRASP_MAX_DEMO_DISTANCE (1000 m)");
  require(reference != DemoReference::kMean || object_mean.norm() <= kMaxDemoDistance,
          "demonstration object_mean lies farther than GRASP_MAX_DEMO_DISTANCE (1000 m) from the base frame's origin");
  require(demos_.size() < kMaxDemonstrations, "dataset already has the maximum of " +
                                                  std::to_string(kMaxDemonstrations) +
                                                  " demonstrations");
  bool created = false;
  const uint32_t id = intern(class_name, &created);
  try {
    Demonstration d;
    d.class_id = id;
    d.alpha = wrap_angle_2pi(alpha);
    d.pose = pose;
    d.reference = reference;
    d.object_mean = reference == DemoReference::kMean ? object_mean : Eigen::Vector3d::Zero();
    demos_.push_back(d);
  } catch (...) {
    rollback_class(created);
    throw;
  }
  return static_cast<uint32_t>(demos_.size() - 1);
}

}  // namespace grasp
