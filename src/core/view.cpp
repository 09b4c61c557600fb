#include "core/view.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace grasp {

namespace {

// Rows or columns sampled for the viewpoint estimate, per direction.
constexpr uint32_t kLinesPerDirection = 24;
// A line's points must spread at least this much off their principal line (metres, standard
// deviation) to define a plane: a line that only crosses the table is a straight line in space.
constexpr double kMinSpread = 1e-3;
// ... and lie this close to a plane, relative to that spread (variance ratio).
constexpr double kMaxFlatness = 0.05;
// Largest RMS distance of the planes from the estimated centre (metres).
constexpr double kMaxResidual = 0.005;

struct LinePlane {
  Eigen::Vector3d normal;
  double offset;  // normal · p + offset = 0
};

// Plane through the finite points of a line of pixels; false when they do not define one.
bool line_plane(const FrameRef& f, bool row, uint32_t index, uint32_t from, uint32_t to, LinePlane* out) {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(), sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  double n = 0;
  for (uint32_t k = from; k <= to; ++k) {
    const float* p = row ? f.point(k, index) : f.point(index, k);
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) continue;
    const Eigen::Vector3d q(p[0], p[1], p[2]);
    if (n == 0) origin = q;  // accumulate about a point of the line: no cancellation
    const Eigen::Vector3d d = q - origin;
    sum += d;
    outer.noalias() += d * d.transpose();
    n += 1;
  }
  if (n < 10) return false;
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d cov = outer / n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);
  const Eigen::Vector3d ev = es.eigenvalues();  // ascending
  if (!(ev(1) >= kMinSpread * kMinSpread) || !(ev(0) <= kMaxFlatness * ev(1))) return false;
  out->normal = es.eigenvectors().col(0).normalized();
  out->offset = -out->normal.dot(origin + mean);
  return std::isfinite(out->offset) && out->normal.allFinite();
}

}  // namespace

bool estimate_viewpoint(const FrameRef& f, const uint32_t bbox[4], Eigen::Vector3d* centre,
                        uint32_t* row_planes, uint32_t* column_planes) {
  const uint32_t u0 = bbox[0], v0 = bbox[1], u1 = bbox[2], v1 = bbox[3];
  if (!(u0 <= u1 && v0 <= v1 && u1 < f.width() && v1 < f.height())) return false;
  // Each line is read over the object's extent and as much again on either side: enough of the
  // surface around the object for its points to leave the object's own curve.
  const uint32_t bw = u1 - u0 + 1, bh = v1 - v0 + 1;
  const uint32_t row_from = u0 >= bw ? u0 - bw : 0, row_to = std::min(f.width() - 1, u1 + bw);
  const uint32_t col_from = v0 >= bh ? v0 - bh : 0, col_to = std::min(f.height() - 1, v1 + bh);
  LinePlane planes[2 * kLinesPerDirection];
  uint32_t count = 0, rows = 0, cols = 0;
  for (int dir = 0; dir < 2; ++dir) {
    const bool row = dir == 0;
    const uint32_t first = row ? v0 : u0, extent = row ? bh : bw;
    const uint32_t lines = std::min(kLinesPerDirection, extent);
    for (uint32_t k = 0; k < lines; ++k) {
      const uint32_t index = first + uint32_t((uint64_t(2 * k + 1) * extent) / (2 * lines));
      if (line_plane(f, row, index, row ? row_from : col_from, row ? row_to : col_to, &planes[count])) {
        ++count;
        ++(row ? rows : cols);
      }
    }
  }
  if (row_planes) *row_planes = rows;
  if (column_planes) *column_planes = cols;
  if (rows < 3 || cols < 3) return false;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (uint32_t i = 0; i < count; ++i) {
    a.noalias() += planes[i].normal * planes[i].normal.transpose();
    b -= planes[i].offset * planes[i].normal;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(a);
  if (!(es.eigenvalues()(0) > 1e-6 * es.eigenvalues()(2))) return false;
  const Eigen::Vector3d c = es.eigenvectors() *
                            ((es.eigenvectors().transpose() * b).array() / es.eigenvalues().array()).matrix();
  if (!c.allFinite()) return false;
  double ss = 0;
  for (uint32_t i = 0; i < count; ++i) {
    const double r = planes[i].normal.dot(c) + planes[i].offset;
    ss += r * r;
  }
  if (!(std::sqrt(ss / count) <= kMaxResidual)) return false;
  *centre = c;
  return true;
}

void object_view(const FrameRef& frame, const PreprocessResult& object, CanonicalView& out) {
  const size_t n = object.points.size();
  out.image.resize(n);
  out.offsets.resize(n);
  out.from_viewpoint = false;
  out.bearing = 0;
  out.row_planes = out.column_planes = 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  bool have = false;
  if (frame.coords() == Coords::kSensor) {
    c = object.working_from_input.translation();  // the sensor's origin, in the working frame
    have = true;
  } else {
    have = estimate_viewpoint(frame, object.bbox, &c, &out.row_planes, &out.column_planes);
  }
  // The virtual camera needs a horizontal component of the view (a camera looking straight
  // down has no bearing and no image "up") and every point in front of it.
  const Eigen::Vector3d view = object.mean - c;
  const double horizontal = std::hypot(view.x(), view.y());
  have = have && n > 0 && horizontal > 1e-3 * view.norm();
  if (have) {
    const Eigen::Vector3d zc = view.normalized();
    const Eigen::Vector3d xc = zc.cross(Eigen::Vector3d::UnitZ()).normalized();  // image right
    const Eigen::Vector3d yc = zc.cross(xc);                                     // image down
    const Eigen::Vector3f cf = c.cast<float>(), xf = xc.cast<float>(), yf = yc.cast<float>(),
                          zf = zc.cast<float>();
    float lo_x = INFINITY, lo_y = INFINITY, hi_x = -INFINITY, hi_y = -INFINITY;
    for (size_t i = 0; i < n && have; ++i) {
      const Eigen::Vector3f d = object.points[i] - cf;
      const float depth = d.dot(zf);
      if (!(depth > 1e-4f)) have = false;
      const Eigen::Vector2f q(d.dot(xf) / depth, d.dot(yf) / depth);
      out.image[i] = q;
      lo_x = std::min(lo_x, q.x()), hi_x = std::max(hi_x, q.x());
      lo_y = std::min(lo_y, q.y()), hi_y = std::max(hi_y, q.y());
    }
    if (have) {
      out.from_viewpoint = true;
      out.viewpoint = c;
      out.bearing = std::atan2(view.y(), view.x());
      out.box_min = Eigen::Vector2d(lo_x, lo_y);
      // A degenerate (one-point-wide) box still maps every point into cell 0.
      out.box_size = Eigen::Vector2d(std::max(double(hi_x) - lo_x, 1e-9), std::max(double(hi_y) - lo_y, 1e-9));
      const float cb = float(std::cos(out.bearing)), sb = float(std::sin(out.bearing));
      const Eigen::Vector3f mean = object.mean.cast<float>();
      for (size_t i = 0; i < n; ++i) {
        const Eigen::Vector3f d = object.points[i] - mean;
        out.offsets[i] = Eigen::Vector3f(cb * d.x() + sb * d.y(), -sb * d.x() + cb * d.y(), d.z());
      }
      return;
    }
  }
  // The paper's pixel grid: pixel coordinates, base-frame offsets, the inclusive pixel box.
  const uint32_t w = frame.width();
  uint32_t v = n ? object.pixels.front() / w : 0, row_start = v * w;
  const Eigen::Vector3f mean = object.mean.cast<float>();
  for (size_t i = 0; i < n; ++i) {
    const uint32_t px = object.pixels[i];
    while (px - row_start >= w) ++v, row_start += w;  // ascending pixels: follow the rows
    out.image[i] = Eigen::Vector2f(float(px - row_start), float(v));
    out.offsets[i] = object.points[i] - mean;
  }
  out.box_min = Eigen::Vector2d(object.bbox[0], object.bbox[1]);
  out.box_size = Eigen::Vector2d(double(object.bbox[2]) - object.bbox[0] + 1, double(object.bbox[3]) - object.bbox[1] + 1);
}

}  // namespace grasp
