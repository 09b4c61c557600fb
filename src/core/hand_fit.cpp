#include "core/hand_fit.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/centre_of_mass.h"
#include "core/error.h"

namespace grasp {

void HandFit::validate() const {
  // Runs on every orient call: the messages are built only on failure (allocation-free).
  const auto check = [](double v, const char* name) {
    if (!(std::isfinite(v) && v >= 0)) fail(Status::kInvalidArgument, std::string("hand ") + name + " must be finite and not negative");
  };
  check(max_aperture, "max_aperture (grasp_orient_options.hand_aperture)");
  check(finger_length, "finger_length");
  check(finger_width, "finger_width");
  check(palm_width, "palm_width");
  check(friction, "friction");
  if (!enabled()) return;
  if (!(finger_length > 0 && finger_width > 0 && palm_width > 0))
    fail(Status::kInvalidArgument, "a hand with max_aperture > 0 needs finger_length, finger_width and palm_width > 0");
  if (candidates < 1 || candidates > kMaxFitCandidates)
    fail(Status::kInvalidArgument, "hand fit candidates must be 1.." + std::to_string(kMaxFitCandidates));
  if (prefer_centred > candidates) fail(Status::kInvalidArgument, "hand fit prefer_centred must be 0..candidates");
}

namespace {

// Every stride-th of n points reads at most `most` of them.
size_t fit_stride(size_t n, size_t most) { return n > most ? (n + most - 1) / most : 1; }

// |cos| of the angle beyond which a normal is edge-on to the closing axis (80°).
constexpr float kEdgeOn = 0.17364818f;

struct FitMeasure {
  bool touches = false;  // the palm path meets a point
  float y_min = INFINITY, y_max = -INFINITY;  // of the points between the plates
  bool facing = true;    // each contact patch with normals faces its plate within the cone
  float z0 = 0;          // where the palm meets the points, along z from the position
  uint32_t between = 0;  // points between the plates (of the last extent read)
  float depth = 0;       // how far beyond z0 the points over the palm face reach along z
  bool fits(const HandFit& h) const {
    const float half = float(h.max_aperture / 2);
    return touches && y_min <= y_max && y_max <= half && y_min >= -half && facing;
  }
};

// The hand at (rotation, position), moved along its z until the palm face meets the points.
// Every point is read, but a hand the object is too wide for is found from every stride-th
// point between the plates first (a subset spans no more than the whole), and then reported
// with that width, a lower bound.
FitMeasure measure_fit(const HandFit& h, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position,
                       const Eigen::Vector3f* points, size_t count, const FitNormals* normals) {
  const size_t stride = fit_stride(count, kFitShapePoints);
  const Eigen::Matrix3f rt = rotation.transpose().cast<float>();
  const Eigen::Vector3f c = position.cast<float>();
  const float palm_x = float(h.palm_width / 2), palm_y = float(h.max_aperture / 2);
  const float finger_x = float(h.finger_width / 2), reach = float(h.finger_length);
  const float aperture = float(h.max_aperture);
  float z0 = INFINITY;
  for (size_t i = 0; i < count; ++i) {
    const Eigen::Vector3f q = rt * (points[i] - c);
    if (std::abs(q.x()) <= palm_x && std::abs(q.y()) <= palm_y) z0 = std::min(z0, q.z());
  }
  FitMeasure m;
  if (!(z0 < INFINITY)) return m;
  m.touches = true;
  m.z0 = z0;
  const auto extent = [&](size_t step) {
    m.y_min = INFINITY;
    m.y_max = -INFINITY;
    m.between = 0;
    m.depth = 0;
    for (size_t i = 0; i < count; i += step) {
      const Eigen::Vector3f q = rt * (points[i] - c);
      const float z = q.z() - z0;
      if (std::abs(q.x()) <= palm_x && std::abs(q.y()) <= palm_y) m.depth = std::max(m.depth, z);
      if (z < 0 || z > reach || std::abs(q.x()) > finger_x) continue;
      m.y_min = std::min(m.y_min, q.y());
      m.y_max = std::max(m.y_max, q.y());
      ++m.between;
    }
  };
  if (stride > 1) {
    extent(stride);
    if (m.y_min <= m.y_max && m.y_max - m.y_min > aperture) return m;  // too wide: it cannot fit
  }
  extent(1);
  // Too wide, the normals cannot make it fit (lookup does not shift it either).
  if (!(h.friction > 0) || !normals || !(m.y_min <= m.y_max) || m.y_max - m.y_min > aperture) return m;
  // The contact patches: the points within kContactDepth of each extreme with a normal not
  // edge-on; at least half of them (the median angle) must face the plate within the cone.
  // (A mean would pass a box's edge met across: its two faces, 45° either side, average to
  // the closing axis.)
  const float cos_cone = float(std::cos(std::atan(h.friction)));
  int seen[2] = {0, 0}, within[2] = {0, 0};
  for (size_t i = 0; i < count; ++i) {
    const Eigen::Vector3f q = rt * (points[i] - c);
    const float z = q.z() - z0;
    if (z < 0 || z > reach || std::abs(q.x()) > finger_x) continue;
    if (q.y() < m.y_max - kContactDepth && q.y() > m.y_min + kContactDepth) continue;  // in no patch
    const Eigen::Vector3f normal = normals->at(i);  // read only here: a patch holds a few points
    if (normal.isZero()) continue;
    const Eigen::Vector3f n = rt * normal;
    // A surface seen edge-on to the closing axis (a top face beside a side contact, a
    // silhouette) says nothing about the face the plate meets, which is then not seen.
    if (std::abs(n.y()) < kEdgeOn * n.norm()) continue;
    for (int side = 0; side < 2; ++side) {
      if (side == 0 ? q.y() < m.y_max - kContactDepth : q.y() > m.y_min + kContactDepth) continue;
      const float toward = side == 0 ? n.y() : -n.y();  // +y plate, −y plate
      // A surface facing away from this plate is the other side's (a face seen along the
      // closing axis is in both patches): this plate meets the object where it is not seen.
      if (toward <= 0) continue;
      ++seen[side];
      within[side] += toward >= cos_cone * n.norm();
    }
  }
  for (int side = 0; side < 2; ++side)
    if (seen[side] >= 3 && 2 * within[side] < seen[side]) m.facing = false;  // else not seen
  return m;
}

}  // namespace

FitCloud fit_samples(const PreprocessResult& object, std::vector<Eigen::Vector3f>& points,
                     std::vector<uint32_t>& pixels) {
  const size_t n = object.points.size();
  const size_t stride = fit_stride(n, kFitPoints);
  if (stride == 1) return {object.points.data(), object.pixels.data(), n};
  points.clear();
  pixels.clear();
  for (size_t i = 0; i < n; i += stride) {
    points.push_back(object.points[i]);
    pixels.push_back(object.pixels[i]);
  }
  return {points.data(), pixels.data(), points.size()};
}

FrameNormals::FrameNormals(const FrameRef& frame, const PreprocessResult& object, const Eigen::Vector3d* viewpoint,
                           const Eigen::Vector3f* points, const uint32_t* pixels)
    : frame_(frame),
      points_(points),
      pixels_(pixels),
      rotate_(object.working_from_input.linear().cast<float>()),
      mean_(object.mean.cast<float>()),
      viewpoint_(viewpoint ? Eigen::Vector3f(viewpoint->cast<float>()) : Eigen::Vector3f::Zero()),
      has_viewpoint_(viewpoint != nullptr) {}

Eigen::Vector3f FrameNormals::at(size_t i) const {
  constexpr uint32_t kStep = 2;
  constexpr float kNear2 = 0.02f * 0.02f;
  const uint32_t w = frame_.width(), h = frame_.height();
  const uint32_t u = pixels_[i] % w, v = pixels_[i] / w;
  if (!(u >= kStep && v >= kStep && u + kStep < w && v + kStep < h)) return Eigen::Vector3f::Zero();
  const Eigen::Map<const Eigen::Vector3f> centre(frame_.point(u, v)), left(frame_.point(u - kStep, v)),
      right(frame_.point(u + kStep, v)), up(frame_.point(u, v - kStep)), down(frame_.point(u, v + kStep));
  const auto near = [&](const Eigen::Map<const Eigen::Vector3f>& q) {
    return q.allFinite() && (q - centre).squaredNorm() <= kNear2;
  };
  if (!(near(left) && near(right) && near(up) && near(down))) return Eigen::Vector3f::Zero();
  const Eigen::Vector3f cross = rotate_ * (right - left).cross(down - up);
  const float len = cross.norm();
  if (!(len > 0)) return Eigen::Vector3f::Zero();
  Eigen::Vector3f normal = cross / len;
  const Eigen::Vector3f& p = points_[i];
  const Eigen::Vector3f out = has_viewpoint_ ? Eigen::Vector3f(viewpoint_ - p) : Eigen::Vector3f(p - mean_);
  if (normal.dot(out) < 0) normal = -normal;
  return normal;
}

ApproachResult choose_fitting(const HandFit& hand, const NearestDemonstrations& nearest,
                              const Eigen::Vector3d& object_mean, const ObservedSurface& surface) {
  ApproachResult out = approach_result(nearest, 0);
  if (!hand.enabled() || !surface.points || surface.count == 0) return out;
  const Eigen::Vector3f* const points = surface.points;
  const size_t count = surface.count;
  const FitNormals* const normals = surface.normals;
  Eigen::Vector3d sight = Eigen::Vector3d::Zero();
  if (surface.viewpoint && (object_mean - *surface.viewpoint).norm() > 1e-9)
    sight = (object_mean - *surface.viewpoint).normalized();
  const Eigen::Vector3d* line_of_sight = sight.isZero() ? nullptr : &sight;
  const auto take = [&](size_t i) {  // the i-th nearest as demonstrated, the count kept
    const uint32_t tried = out.fit_tried;
    out = approach_result(nearest, i);
    out.fit_tried = tried;
  };
  const size_t n = nearest.count;
  double nearest_width = 0, nearest_depth = 0;  // reported when none fits
  // The hand at out's pose: true, with out's fit fields set, when it fits there or shifted.
  const auto fit_here = [&]() {
    const FitMeasure m = measure_fit(hand, out.rotation, out.demonstrated_position, points, count, normals);
    if (out.fit_tried == 1 && m.y_min <= m.y_max) {
      nearest_width = double(m.y_max - m.y_min);
      nearest_depth = double(m.depth);
    }
    if (m.touches && m.y_min <= m.y_max && m.y_max - m.y_min <= float(hand.max_aperture) && m.facing) {
      // Along the closing axis: centred on what is seen between the plates, or, as far as the
      // line of sight runs along that axis, with the camera-side plate kNearClearance from the
      // near extreme and the rest of the aperture left to the far side, which is not seen.
      const double centre = 0.5 * (double(m.y_min) + double(m.y_max));
      double shift = centre;
      if (line_of_sight) {
        const double along = (out.rotation.transpose() * *line_of_sight).y();  // camera → object
        const double half = hand.max_aperture / 2;
        const double near_plate = along > 0 ? double(m.y_min) - kNearClearance + half
                                            : double(m.y_max) + kNearClearance - half;
        shift = (1 - std::abs(along)) * centre + std::abs(along) * near_plate;
      }
      const Eigen::Vector3d moved = out.demonstrated_position + out.rotation.col(1) * shift;
      const FitMeasure at = measure_fit(hand, out.rotation, moved, points, count, normals);
      if (at.fits(hand)) {
        out.fits = true;
        out.fit_width = double(at.y_max - at.y_min);
        out.fit_depth = double(at.depth);
        out.fit_shift = shift;
        out.hand_position = moved;
        return true;
      }
    }
    if (m.fits(hand)) {
      out.fits = true;
      out.fit_width = double(m.y_max - m.y_min);
      out.fit_depth = double(m.depth);
      return true;
    }
    return false;
  };
  // With prefer_centred, of the first that many fitting, the least lever about the estimate.
  const bool prefer = hand.prefer_centred > 0;
  const Eigen::Vector3d centre = prefer ? estimate_centre_of_mass(points, count, surface.viewpoint) : object_mean;
  const auto lever = [&](const ApproachResult& a) {
    const Eigen::Vector3d grip = a.hand_position + a.rotation.col(2) * (hand.finger_length / 2);
    return std::abs(a.rotation.col(1).dot((centre - grip).cross(Eigen::Vector3d::UnitZ())));
  };
  ApproachResult best;
  double best_lever = INFINITY;
  uint32_t fitting = 0;
  for (size_t i = 0; i < n; ++i) {
    take(i);
    out.fit_tried = uint32_t(i + 1);
    if (!fit_here()) continue;
    if (!prefer) return out;
    const double l = lever(out);
    if (l < best_lever) {
      best = out;
      best_lever = l;
    }
    if (++fitting >= hand.prefer_centred) break;
  }
  if (fitting > 0) {
    best.fit_tried = out.fit_tried;
    return best;
  }
  // None fits as demonstrated: the kYawCandidates nearest turned about the vertical through
  // the object's mean, kYawStep at a time (+ before −) up to kMaxYaw, where the camera sees
  // across the closing axis (its width is then measured, not left to the unseen side).
  const size_t turned = std::min(n, kYawCandidates);
  for (int step = 1; step * kYawStep <= kMaxYaw + 1e-9; ++step)
    for (const double sign : {1.0, -1.0}) {
      const double yaw = sign * step * kYawStep;
      const Eigen::Matrix3d turn = rotation_z(yaw);
      for (size_t i = 0; i < turned; ++i) {
        take(i);
        out.rotation = turn * out.rotation;
        out.demonstrated_position = object_mean + turn * (out.demonstrated_position - object_mean);
        out.hand_position = out.demonstrated_position;
        out.fit_yaw = yaw;
        if (line_of_sight && std::abs((out.rotation.transpose() * *line_of_sight).y()) > kYawSightLimit) continue;
        ++out.fit_tried;
        if (fit_here()) return out;
      }
    }
  take(0);  // none fits: the nearest, as without the check
  out.fit_width = nearest_width;
  out.fit_depth = nearest_depth;
  return out;
}

PoseFit fit_at_pose(const HandFit& hand, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position,
                    const ObservedSurface& surface) {
  PoseFit out;
  if (!hand.enabled() || !surface.points || surface.count == 0) return out;
  const FitMeasure m = measure_fit(hand, rotation, position, surface.points, surface.count, surface.normals);
  out.touches = m.touches;
  out.fits = m.fits(hand);
  out.facing = m.facing;
  out.advance = m.z0;
  out.between = m.between;
  if (m.y_min <= m.y_max) {
    out.y_min = m.y_min;
    out.y_max = m.y_max;
  }
  return out;
}

ApproachResult approach(const ApproachTable& table, const ApproachQuery& query, const HandFit& hand,
                        const ObservedSurface& surface) {
  if (!hand.enabled() || !surface.points || surface.count == 0) return table.lookup(query);
  NearestDemonstrations nearest;
  table.nearest(query, std::clamp<size_t>(hand.candidates, 1, HandFit::kMaxFitCandidates), nearest);
  return choose_fitting(hand, nearest, query.object_mean, surface);
}

}  // namespace grasp
