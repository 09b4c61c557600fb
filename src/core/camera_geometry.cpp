#include "core/camera_geometry.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/error.h"

namespace grasp {
namespace {

// At most this many points enter the fit (a regular subsample of the measured pixels): the
// projection has 11 degrees of freedom, and 40,000 points spread over the image fix it to
// well under a hundredth of a pixel.
constexpr size_t kMaxFitPoints = 40000;
constexpr size_t kMinFitPoints = 100;
constexpr double kMaxRmsPixels = 2.0;

struct Correspondence {
  Eigen::Vector3d point;
  double u, v;
};

std::vector<Correspondence> measured_points(const FrameRef& frame) {
  size_t measured = 0;
  for (uint32_t v = 0; v < frame.height(); ++v) {
    const float* row = frame.row(v);
    for (uint32_t u = 0; u < frame.width(); ++u)
      measured += std::isfinite(row[3 * u]) && std::isfinite(row[3 * u + 1]) && std::isfinite(row[3 * u + 2]);
  }
  const size_t stride = std::max<size_t>(1, (measured + kMaxFitPoints - 1) / kMaxFitPoints);
  std::vector<Correspondence> out;
  out.reserve(std::min(measured, kMaxFitPoints) + 1);
  size_t k = 0;
  for (uint32_t v = 0; v < frame.height(); ++v) {
    const float* row = frame.row(v);
    for (uint32_t u = 0; u < frame.width(); ++u) {
      const float* p = row + 3 * u;
      if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) continue;
      if (k++ % stride == 0) out.push_back({Eigen::Vector3d(p[0], p[1], p[2]), double(u), double(v)});
    }
  }
  return out;
}

}  // namespace

CameraGeometry fit_projection(const FrameRef& frame) {
  const std::vector<Correspondence> c = measured_points(frame);
  require(c.size() >= kMinFitPoints, "the frame has " + std::to_string(c.size()) +
                                         " measured points; measuring its camera needs at least " +
                                         std::to_string(kMinFitPoints));
  // Direct linear transform with Hartley's normalisation: pixels and points centred and
  // scaled to a mean distance of √2 and √3 from their centroids.
  Eigen::Vector2d pc = Eigen::Vector2d::Zero();
  Eigen::Vector3d xc = Eigen::Vector3d::Zero();
  for (const auto& k : c) pc += Eigen::Vector2d(k.u, k.v), xc += k.point;
  pc /= double(c.size());
  xc /= double(c.size());
  double pd = 0, xd = 0;
  for (const auto& k : c) pd += (Eigen::Vector2d(k.u, k.v) - pc).norm(), xd += (k.point - xc).norm();
  pd /= double(c.size());
  xd /= double(c.size());
  require(pd > 0 && xd > 0, "the frame's measured points do not span an image area and a volume");
  const double ps = std::sqrt(2.0) / pd, xs = std::sqrt(3.0) / xd;
  Eigen::Matrix<double, 12, 12> ata = Eigen::Matrix<double, 12, 12>::Zero();
  for (const auto& k : c) {
    Eigen::Vector4d X;
    X << xs * (k.point - xc), 1.0;
    const double u = ps * (k.u - pc.x()), v = ps * (k.v - pc.y());
    Eigen::Matrix<double, 2, 12> a = Eigen::Matrix<double, 2, 12>::Zero();
    a.block<1, 4>(0, 0) = X.transpose();
    a.block<1, 4>(0, 8) = -u * X.transpose();
    a.block<1, 4>(1, 4) = X.transpose();
    a.block<1, 4>(1, 8) = -v * X.transpose();
    ata.noalias() += a.transpose() * a;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> eig(ata);
  const Eigen::Matrix<double, 12, 1> h = eig.eigenvectors().col(0);
  Eigen::Matrix<double, 3, 4> pn;
  pn << h.segment<4>(0).transpose(), h.segment<4>(4).transpose(), h.segment<4>(8).transpose();
  // Undo the normalisation: P = T⁻¹ Pn U.
  Eigen::Matrix3d t_inv;
  t_inv << 1 / ps, 0, pc.x(), 0, 1 / ps, pc.y(), 0, 0, 1;
  Eigen::Matrix4d U = Eigen::Matrix4d::Identity();
  U.topLeftCorner<3, 3>() *= xs;
  U.topRightCorner<3, 1>() = -xs * xc;
  Eigen::Matrix<double, 3, 4> P = t_inv * pn * U;
  Eigen::Matrix3d M = P.leftCols<3>();
  if (M.determinant() < 0) P = -P, M = -M;
  require(std::abs(M.determinant()) > 0, "the frame's points do not fit a camera (degenerate projection)");

  // M = K R by an RQ decomposition (QR of the row-reversed transpose).
  Eigen::Matrix3d J;
  J << 0, 0, 1, 0, 1, 0, 1, 0, 0;
  const Eigen::HouseholderQR<Eigen::Matrix3d> qr((J * M).transpose());
  const Eigen::Matrix3d Q = qr.householderQ();
  const Eigen::Matrix3d R = qr.matrixQR().triangularView<Eigen::Upper>();
  Eigen::Matrix3d K = J * R.transpose() * J;
  Eigen::Matrix3d rot = J * Q.transpose();
  const Eigen::Vector3d sign(K(0, 0) < 0 ? -1 : 1, K(1, 1) < 0 ? -1 : 1, K(2, 2) < 0 ? -1 : 1);
  K = K * sign.asDiagonal();
  rot = sign.asDiagonal() * rot;
  if (rot.determinant() < 0) rot = -rot, K = -K;  // det M > 0 and det K > 0 make this rare
  require(K(2, 2) > 0, "the frame's points do not fit a camera that looks at them");
  K /= K(2, 2);
  const Eigen::Vector3d centre = -M.inverse() * P.col(3);

  CameraGeometry g;
  g.source = CameraSource::kMeasured;
  g.width = frame.width();
  g.height = frame.height();
  g.fx = K(0, 0);
  g.fy = K(1, 1);
  g.skew = K(0, 1);
  g.cx = K(0, 2);
  g.cy = K(1, 2);
  g.camera_pose.linear() = rot.transpose();
  g.camera_pose.translation() = centre;
  g.points = uint32_t(c.size());
  double sq = 0;
  size_t behind = 0;
  std::vector<double> depth;
  depth.reserve(c.size());
  for (const auto& k : c) {
    const Eigen::Vector3d q = rot * (k.point - centre);
    if (!(q.z() > 0)) {
      ++behind;
      continue;
    }
    depth.push_back(q.z());
    const double u = g.fx * q.x() / q.z() + g.skew * q.y() / q.z() + g.cx, v = g.fy * q.y() / q.z() + g.cy;
    sq += (u - k.u) * (u - k.u) + (v - k.v) * (v - k.v);
  }
  require(behind * 100 < c.size(), "the frame's points do not fit one camera looking at them (" +
                                       std::to_string(behind) + " of " + std::to_string(c.size()) +
                                       " behind the fitted camera)");
  g.reprojection_rms = std::sqrt(sq / double(depth.size()));
  require(g.reprojection_rms <= kMaxRmsPixels,
          "the frame's points do not fit one pinhole camera (reprojection error " + std::to_string(g.reprojection_rms) +
              " pixels): not a single camera's organized cloud (merged, resampled or undistorted?)");
  std::sort(depth.begin(), depth.end());
  g.min_depth = depth[depth.size() / 100];
  g.max_depth = depth[depth.size() - 1 - depth.size() / 100];
  return g;
}

void place_camera(CameraGeometry& g, const Eigen::Vector4d& table_plane, const Eigen::Vector3d& object_mean) {
  const Eigen::Vector3d n = table_plane.head<3>().normalized();
  const double d = table_plane[3] / table_plane.head<3>().norm();
  const Eigen::Vector3d C = g.camera_pose.translation();
  const Eigen::Matrix3d axes = g.camera_pose.linear();  // columns: optical x, y, z in the frame
  g.table_plane << n, d;
  g.object_mean = object_mean;
  g.height_above_table = n.dot(C) + d;
  require(g.height_above_table > 0, "the fitted camera is not above the table plane");
  g.pitch = std::asin(std::clamp(-n.dot(axes.col(2)), -1.0, 1.0));
  g.roll = std::atan2(n.dot(axes.col(0)), -n.dot(axes.col(1)));
  g.object_distance = (object_mean - C).norm();
  const Eigen::Vector3d foot = object_mean - n * (n.dot(object_mean) + d);
  Eigen::Vector3d ahead = foot - C;
  ahead -= ahead.dot(n) * n;
  if (ahead.norm() < 1e-6) {  // straight above the object: "away" is the image's up
    ahead = -axes.col(1);
    ahead -= ahead.dot(n) * n;
  }
  ahead.normalize();
  Eigen::Isometry3d object_frame = Eigen::Isometry3d::Identity();
  object_frame.linear().col(0) = ahead;
  object_frame.linear().col(1) = n.cross(ahead);
  object_frame.linear().col(2) = n;
  object_frame.translation() = foot;
  g.camera_in_object = object_frame.inverse() * g.camera_pose;
}

void validate_recorded(const CameraGeometry& g) {
  require(g.source == CameraSource::kNone || g.source == CameraSource::kMeasured || g.source == CameraSource::kGiven,
          "camera source must be NONE, MEASURED or GIVEN");
  if (g.source == CameraSource::kNone) return;
  require(g.width >= 1 && g.width <= kMaxFrameSide && g.height >= 1 && g.height <= kMaxFrameSide,
          "camera width and height must be 1.." + std::to_string(kMaxFrameSide));
  auto finite_in = [](double x, double lo, double hi, const char* what) {
    require(std::isfinite(x) && x >= lo && x <= hi,
            std::string("camera ") + what + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  };
  finite_in(g.fx, 1e-3, 1e6, "fx");
  finite_in(g.fy, 1e-3, 1e6, "fy");
  finite_in(g.cx, -1e6, 1e6, "cx");
  finite_in(g.cy, -1e6, 1e6, "cy");
  finite_in(g.skew, -1e6, 1e6, "skew");
  finite_in(g.reprojection_rms, 0, 1e6, "reprojection_rms");
  finite_in(g.height_above_table, 1e-6, 1e3, "height_above_table");
  finite_in(g.pitch, -M_PI / 2, M_PI / 2, "pitch");
  finite_in(g.roll, -M_PI, M_PI, "roll");
  finite_in(g.object_distance, 0, 1e3, "object_distance");
  finite_in(g.min_depth, 0, 1e3, "min_depth");
  finite_in(g.max_depth, g.min_depth, 1e3, "max_depth");
  const Eigen::Matrix4d m = g.camera_in_object.matrix();
  require(m.allFinite() && (m.topLeftCorner<3, 3>().transpose() * m.topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity())
                                   .cwiseAbs()
                                   .maxCoeff() < 1e-6 &&
              m.topLeftCorner<3, 3>().determinant() > 0 && m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)),
          "camera camera_in_object must be a rigid transform");
  finite_in(m(0, 3), -1e3, 1e3, "camera_in_object x");
  finite_in(m(1, 3), -1e3, 1e3, "camera_in_object y");
  finite_in(m(2, 3), -1e3, 1e3, "camera_in_object z");
}

CameraGeometry recorded_part(const CameraGeometry& g) {
  CameraGeometry r = g;
  r.camera_pose = Eigen::Isometry3d::Identity();
  r.table_plane = Eigen::Vector4d(0, 0, 1, 0);
  r.object_mean = Eigen::Vector3d::Zero();
  if (g.source == CameraSource::kNone) r = CameraGeometry();
  return r;
}

CameraGeometry measure_camera(const FrameRef& frame, const Eigen::Vector3d* grasp_point,
                              const PreprocessOptions& options, uint64_t seed) {
  CameraGeometry g = fit_projection(frame);
  PreprocessWorkspace ws;
  PreprocessResult r;
  preprocess(frame, grasp_point, options, seed, ws, r);
  place_camera(g, table_plane_in_input(r), object_mean_in_input(r));
  try {
    validate_recorded(g);
  } catch (const Error& e) {  // e.g. an orthographic height map: a camera "at infinity"
    fail(Status::kInvalidArgument, std::string("the frame's points fit no plausible camera: ") + e.what());
  }
  return g;
}

std::string camera_mismatch(const CameraGeometry& t, const CameraGeometry& c) {
  if (t.source == CameraSource::kNone || c.source == CameraSource::kNone) return "";
  std::string out;
  char buf[160];
  auto add = [&](const char* text) { out += (out.empty() ? "" : ", ") + std::string(text); };
  const double dh = std::abs(c.height_above_table - t.height_above_table);
  if (dh > 0.05 && dh > 0.2 * t.height_above_table) {
    std::snprintf(buf, sizeof buf, "taken from %.2f m above the table (trained at %.2f m)", c.height_above_table,
                  t.height_above_table);
    add(buf);
  }
  if (std::abs(c.pitch - t.pitch) > 10 * M_PI / 180) {
    std::snprintf(buf, sizeof buf, "looking %.0f° down (trained %.0f°)", c.pitch * 180 / M_PI, t.pitch * 180 / M_PI);
    add(buf);
  }
  if (std::abs(std::remainder(c.roll - t.roll, 2 * M_PI)) > 10 * M_PI / 180) {
    std::snprintf(buf, sizeof buf, "rolled %.0f° (trained %.0f°)", c.roll * 180 / M_PI, t.roll * 180 / M_PI);
    add(buf);
  }
  if (t.object_distance > 0 && c.object_distance > 0) {
    const double scale = (0.5 * (c.fx + c.fy) / c.object_distance) / (0.5 * (t.fx + t.fy) / t.object_distance);
    if (std::abs(std::log(scale)) > std::log(1.25)) {
      std::snprintf(buf, sizeof buf,
                    "the object appears %.2fx the size it had in training (f %.0f px at %.2f m; trained f %.0f px at "
                    "%.2f m)",
                    scale, 0.5 * (c.fx + c.fy), c.object_distance, 0.5 * (t.fx + t.fy), t.object_distance);
      add(buf);
    }
  }
  return out;
}

}  // namespace grasp
