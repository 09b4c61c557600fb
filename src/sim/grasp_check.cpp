#include "sim/grasp_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "core/dataset.h"
#include "core/error.h"

namespace grasp::sim {
namespace {

using Eigen::Vector3d;

// An axis-aligned box in the tool frame.
struct Box {
  Vector3d lo, hi;
  const char* name;
};

// The open hand as boxes in the tool frame: the +y and −y finger plates and the palm, each
// reaching `sweep` metres further back along −z (0: the hand itself; approach_distance: the
// hand swept over its approach, as the check tests it against the table).
std::array<Box, 3> hand_boxes(const Hand& hand, double sweep) {
  const double a2 = hand.max_aperture / 2, t = hand.finger_thickness, w2 = hand.finger_width / 2;
  const double L = hand.finger_length;
  return {{{Vector3d(-w2, a2, -sweep), Vector3d(w2, a2 + t, L), "the +y finger"},
           {Vector3d(-w2, -a2 - t, -sweep), Vector3d(w2, -a2, L), "the -y finger"},
           {Vector3d(-hand.palm_width / 2, -a2 - t, -hand.palm_depth - sweep), Vector3d(hand.palm_width / 2, a2 + t, 0),
            "the palm"}}};
}

// A box's corner c (bit 0: x, bit 1: y, bit 2: z at the box's high end).
Vector3d corner(const Box& b, int c) {
  return Vector3d(c & 1 ? b.hi.x() : b.lo.x(), c & 2 ? b.hi.y() : b.lo.y(), c & 4 ? b.hi.z() : b.lo.z());
}

// Akenine-Möller's separating-axis test of a triangle against an axis-aligned box.
bool triangle_overlaps_box(const Vector3d& center, const Vector3d& half, const Vector3d& a, const Vector3d& b,
                           const Vector3d& c) {
  const Vector3d v0 = a - center, v1 = b - center, v2 = c - center;
  const Vector3d e[3] = {v1 - v0, v2 - v1, v0 - v2};
  // Nine edge-cross-axis tests.
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      Vector3d axis = Vector3d::Zero();
      axis[(k + 1) % 3] = -e[i][(k + 2) % 3];
      axis[(k + 2) % 3] = e[i][(k + 1) % 3];
      // axis = unit_k × e_i
      const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
      const double r = half[(k + 1) % 3] * std::abs(axis[(k + 1) % 3]) + half[(k + 2) % 3] * std::abs(axis[(k + 2) % 3]);
      if (std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r) return false;
    }
  }
  // The box's face normals.
  for (int k = 0; k < 3; ++k)
    if (std::min({v0[k], v1[k], v2[k]}) > half[k] || std::max({v0[k], v1[k], v2[k]}) < -half[k]) return false;
  // The triangle's plane.
  const Vector3d n = e[0].cross(e[1]);
  const double r = half.x() * std::abs(n.x()) + half.y() * std::abs(n.y()) + half.z() * std::abs(n.z());
  return std::abs(n.dot(v0)) <= r;
}

struct ToolMesh {
  std::vector<Vector3d> v;  // object vertices in the tool frame
  const TriangleMesh* mesh;
};

ToolMesh to_tool(const Scene& scene, const Eigen::Isometry3d& tool_pose) {
  ToolMesh t;
  t.mesh = &scene.world_mesh();
  const Eigen::Isometry3d inv = tool_pose.inverse();
  t.v.reserve(t.mesh->vertices.size());
  for (const auto& p : t.mesh->vertices) t.v.push_back(inv * p);
  return t;
}

// A line parallel to one tool axis through a point (p, q) of the other two, and the extreme
// object surface points along it.
struct Line {
  double p, q;
  double hi = -std::numeric_limits<double>::infinity(), lo = std::numeric_limits<double>::infinity();
  size_t tri_hi = 0, tri_lo = 0;
  bool hit() const { return hi >= lo; }
};

// Intersects the lines (parallel to tool axis `r`; p, q are the coordinates on axes P, Q) with
// every object triangle, keeping the extreme hits: an orthographic rasterisation.
template <int P, int Q, int R>
void cast_lines(const ToolMesh& tm, std::vector<Line>& lines) {
  double pmin = std::numeric_limits<double>::infinity(), pmax = -pmin, qmin = pmin, qmax = -pmin;
  for (const auto& l : lines) {
    pmin = std::min(pmin, l.p);
    pmax = std::max(pmax, l.p);
    qmin = std::min(qmin, l.q);
    qmax = std::max(qmax, l.q);
  }
  const auto& tris = tm.mesh->triangles;
  for (size_t t = 0; t < tris.size(); ++t) {
    const Vector3d& a = tm.v[tris[t][0]];
    const Vector3d& b = tm.v[tris[t][1]];
    const Vector3d& c = tm.v[tris[t][2]];
    const double tpmin = std::min({a[P], b[P], c[P]}), tpmax = std::max({a[P], b[P], c[P]});
    const double tqmin = std::min({a[Q], b[Q], c[Q]}), tqmax = std::max({a[Q], b[Q], c[Q]});
    if (tpmax < pmin || tpmin > pmax || tqmax < qmin || tqmin > qmax) continue;
    // Barycentric coordinates in the P–Q projection.
    const double d = (b[P] - a[P]) * (c[Q] - a[Q]) - (c[P] - a[P]) * (b[Q] - a[Q]);
    if (std::abs(d) < 1e-14) continue;  // edge-on to the lines
    for (auto& l : lines) {
      if (l.p < tpmin || l.p > tpmax || l.q < tqmin || l.q > tqmax) continue;
      const double l1 = ((l.p - a[P]) * (c[Q] - a[Q]) - (c[P] - a[P]) * (l.q - a[Q])) / d;
      const double l2 = ((b[P] - a[P]) * (l.q - a[Q]) - (l.p - a[P]) * (b[Q] - a[Q])) / d;
      if (l1 < 0 || l2 < 0 || l1 + l2 > 1) continue;
      const double r = a[R] + l1 * (b[R] - a[R]) + l2 * (c[R] - a[R]);
      if (r > l.hi) {
        l.hi = r;
        l.tri_hi = t;
      }
      if (r < l.lo) {
        l.lo = r;
        l.tri_lo = t;
      }
    }
  }
}

// A grid of n_p x n_q lines over [p0, p1] x [q0, q1].
std::vector<Line> grid(double p0, double p1, int n_p, double q0, double q1, int n_q) {
  std::vector<Line> lines;
  lines.reserve(size_t(n_p) * n_q);
  for (int j = 0; j < n_q; ++j)
    for (int i = 0; i < n_p; ++i) {
      Line l;
      l.p = p0 + (p1 - p0) * i / (n_p - 1);
      l.q = q0 + (q1 - q0) * j / (n_q - 1);
      lines.push_back(l);
    }
  return lines;
}

// The closing profile: lines parallel to the closing axis y at (x, z) over the finger plates
// (5 across the finger width, 15 along its length); hi/lo are y_max/y_min.
std::vector<Line> sample_profile(const ToolMesh& tm, const Hand& hand) {
  std::vector<Line> lines = grid(-hand.finger_width / 2, hand.finger_width / 2, 5, 0.001, hand.finger_length, 15);
  cast_lines<0, 2, 1>(tm, lines);
  return lines;
}

// A line counts when its material overlaps the space between the fingers' outer faces:
// material wholly beyond a finger is never touched by it.
bool in_reach(const Line& s, const Hand& hand) {
  const double reach = hand.max_aperture / 2 + hand.finger_thickness;
  return s.hit() && s.hi >= -reach && s.lo <= reach;
}

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

}  // namespace

const char* failure_name(GraspFailure f) {
  switch (f) {
    case GraspFailure::kNone: return "ok";
    case GraspFailure::kTableCollision: return "table_collision";
    case GraspFailure::kObjectCollision: return "object_collision";
    case GraspFailure::kTooWide: return "too_wide";
    case GraspFailure::kNoContact: return "no_contact";
    case GraspFailure::kTooThin: return "too_thin";
    case GraspFailure::kFrictionCone: return "friction_cone";
    case GraspFailure::kTooHeavy: return "too_heavy";
    case GraspFailure::kTurns: return "turns";
  }
  return "unknown";
}

double ray_cast(const TriangleMesh& mesh, const Vector3d& origin, const Vector3d& dir) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.triangles) {
    // Möller–Trumbore.
    const Vector3d& a = mesh.vertices[t[0]];
    const Vector3d e1 = mesh.vertices[t[1]] - a, e2 = mesh.vertices[t[2]] - a;
    const Vector3d p = dir.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-15) continue;
    const double inv = 1.0 / det;
    const Vector3d s = origin - a;
    const double u = s.dot(p) * inv;
    if (u < 0 || u > 1) continue;
    const Vector3d q = s.cross(e1);
    const double v = dir.dot(q) * inv;
    if (v < 0 || u + v > 1) continue;
    const double dist = e2.dot(q) * inv;
    if (dist > 0 && dist < best) best = dist;
  }
  return std::isfinite(best) ? best : -1.0;
}

ClosingProfile closing_profile(const Scene& scene, const Hand& hand, const Eigen::Isometry3d& tool_pose) {
  const ToolMesh tm = to_tool(scene, tool_pose);
  ClosingProfile p;
  p.y_min = std::numeric_limits<double>::infinity();
  p.y_max = -std::numeric_limits<double>::infinity();
  for (const auto& s : sample_profile(tm, hand)) {
    if (!in_reach(s, hand)) continue;
    p.hit = true;
    p.y_min = std::min(p.y_min, s.lo);
    p.y_max = std::max(p.y_max, s.hi);
  }
  if (!p.hit) p.y_min = p.y_max = 0;
  return p;
}

namespace {

// Smallest z of the part of triangle (a, b, c) above the rectangle [x0, x1] × [y0, y1] (tool
// frame), or +inf when the triangle does not cross it: the triangle clipped to the rectangle
// (Sutherland–Hodgman, z interpolated along the clipped edges); z is linear over the triangle,
// so its minimum is at a vertex of the clipped polygon.
double lowest_over_rectangle(const Vector3d& a, const Vector3d& b, const Vector3d& c, double x0, double x1, double y0,
                             double y1) {
  Vector3d poly[8], next[8];
  int n = 3;
  poly[0] = a, poly[1] = b, poly[2] = c;
  // Keep the side where sign * (p[axis] - bound) <= 0.
  auto clip = [&](int axis, double bound, double sign) {
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const Vector3d& p = poly[i];
      const Vector3d& q = poly[(i + 1) % n];
      const double dp = sign * (p[axis] - bound), dq = sign * (q[axis] - bound);
      if (dp <= 0) next[m++] = p;
      if ((dp < 0 && dq > 0) || (dp > 0 && dq < 0)) next[m++] = p + (q - p) * (dp / (dp - dq));
    }
    n = m;
    for (int i = 0; i < n; ++i) poly[i] = next[i];
  };
  clip(0, x1, 1);
  if (n) clip(0, x0, -1);
  if (n) clip(1, y1, 1);
  if (n) clip(1, y0, -1);
  double lowest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) lowest = std::min(lowest, poly[i].z());
  return lowest;
}

// A face of the hand that leads it along +z: its footprint [x0, x1] × [y0, y1] (tool frame)
// and how far ahead of the palm face it is (`lead`, m).
struct Face {
  double x0, x1, y0, y1, lead;
};
Face palm_face(const Hand& hand) {
  const double half_x = hand.palm_width / 2, half_y = hand.max_aperture / 2 + hand.finger_thickness;
  return {-half_x, half_x, -half_y, half_y, 0};
}
// The tip faces of the open finger plates (+y, then −y).
std::array<Face, 2> finger_faces(const Hand& hand) {
  const double half_x = hand.finger_width / 2, a2 = hand.max_aperture / 2, t = hand.finger_thickness;
  return {{{-half_x, half_x, a2, a2 + t, hand.finger_length}, {-half_x, half_x, -a2 - t, -a2, hand.finger_length}}};
}

// How far the faces can move along +z before the first meets the object: the smallest z of the
// object's surface over any face's footprint, less its lead, exact over the mesh's triangles;
// +inf when nothing is ahead of them. One pass over the triangles.
template <size_t N>
double clearance(const ToolMesh& tm, const std::array<Face, N>& faces) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& t : tm.mesh->triangles) {
    const Vector3d& p0 = tm.v[t[0]];
    const Vector3d& p1 = tm.v[t[1]];
    const Vector3d& p2 = tm.v[t[2]];
    // Rejection first: most triangles are beside the faces' paths or behind what is found.
    const Vector3d lo = p0.cwiseMin(p1).cwiseMin(p2), hi = p0.cwiseMax(p1).cwiseMax(p2);
    for (const Face& f : faces) {
      if (hi.x() < f.x0 || lo.x() > f.x1 || hi.y() < f.y0 || lo.y() > f.y1 || lo.z() - f.lead >= nearest) continue;
      nearest = std::min(nearest, lowest_over_rectangle(p0, p1, p2, f.x0, f.x1, f.y0, f.y1) - f.lead);
    }
  }
  return nearest;
}

}  // namespace

double palm_clearance(const Scene& scene, const Hand& hand, const Eigen::Isometry3d& tool_pose) {
  return clearance(to_tool(scene, tool_pose), std::array<Face, 1>{palm_face(hand)});
}

double fingers_clearance(const Scene& scene, const Hand& hand, const Eigen::Isometry3d& tool_pose) {
  return clearance(to_tool(scene, tool_pose), finger_faces(hand));
}

std::optional<Eigen::Isometry3d> approach_until_contact(const Scene& scene, const Hand& hand,
                                                        const Eigen::Isometry3d& pose, double standoff, double back) {
  require(std::isfinite(standoff) && standoff >= 0, "standoff must be >= 0");
  require(std::isfinite(back) && back > 0, "back must be > 0");
  const Vector3d z = pose.linear().col(2);
  Eigen::Isometry3d start = pose;
  start.translation() -= back * z;
  const std::array<Face, 2> fingers = finger_faces(hand);
  double travel = clearance(to_tool(scene, start), std::array<Face, 3>{palm_face(hand), fingers[0], fingers[1]});
  if (!std::isfinite(travel)) return std::nullopt;
  // Coming down, the table stops it too: where the lowest corner of the palm or a finger
  // comes within table_clearance of the table top.
  if (z.z() < 0) {
    const double table_z = scene.table.height + hand.table_clearance;
    for (const Box& b : hand_boxes(hand, 0))
      for (int c = 0; c < 8; ++c) travel = std::min(travel, ((start * corner(b, c)).z() - table_z) / -z.z());
  }
  start.translation() += (travel - standoff) * z;
  return start;
}

namespace {

// Torsional lever of one cell of the closing profile's grid (sample_profile: 5 lines across
// the finger, 15 along it), the least a patch that touches at all has: the mean distance
// from its centre of a uniform rectangle, ≈ 0.383 × its side for a square.
double cell_lever(const Hand& hand) {
  const double across = hand.finger_width / 4, along = (hand.finger_length - 0.001) / 14;
  return 0.3826 * (across + along) / 2;
}

// Mean distance of a patch's points from their centre (uniform pressure over the points).
double patch_lever(const std::vector<Eigen::Vector2d>& points, Eigen::Vector2d* centre) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : points) c += p;
  c /= double(std::max<size_t>(points.size(), 1));
  double sum = 0;
  for (const auto& p : points) sum += (p - c).norm();
  *centre = c;
  return points.empty() ? 0 : sum / double(points.size());
}

// Rule 7 (grasp_check.h): fills r's weight figures and fails it when the grip does not carry
// the object. `patch`: each plate's contact points, tool frame (x, z).
void check_weight(const Scene& scene, const Hand& hand, const Eigen::Isometry3d& tool_pose,
                  const std::vector<Eigen::Vector2d> (&patch)[2], GraspCheckResult& r) {
  Eigen::Vector2d centre[2];
  double lever[2];
  for (int side = 0; side < 2; ++side)
    lever[side] = std::max(patch_lever(patch[side], &centre[side]), cell_lever(hand));
  const Eigen::Vector2d mid = (centre[0] + centre[1]) / 2;
  const Vector3d axis_point = tool_pose * Vector3d(mid.x(), 0, mid.y());
  const Vector3d axis = tool_pose.linear().col(1);
  r.mass = scene.object_mass();
  r.centre_of_mass = scene.centre_of_mass();
  const Vector3d weight = r.mass * (GRASP_SIM_GRAVITY + hand.lift_accel) * Vector3d(0, 0, -1);
  const Vector3d arm = r.centre_of_mass - axis_point;
  r.lever = (arm - arm.dot(axis) * axis).norm();
  r.torque = std::abs(axis.dot(arm.cross(weight)));
  r.weight_across = (weight - weight.dot(axis) * axis).norm();
  const double muF = hand.pad_friction * hand.grip_force;
  r.friction_capacity = 2 * muF;
  r.torque_capacity = muF * (lever[0] + lever[1]);
  const double f = r.weight_across / r.friction_capacity, t = r.torque / r.torque_capacity;
  r.load_share = f * f + t * t;
  if (r.load_share <= 1) return;
  const std::string load = "its " + fmt(r.mass) + " kg lifted at " + fmt(hand.lift_accel) + " m/s² weigh " +
                           fmt(r.weight_across) + " N across the closing axis";
  if (f > 1) {
    r.reason = GraspFailure::kTooHeavy;
    r.message = load + ", more than the pads' friction carries (2 × μ " + fmt(hand.pad_friction) + " × " +
                fmt(hand.grip_force) + " N = " + fmt(r.friction_capacity) + " N): it slips out";
  } else {
    r.reason = GraspFailure::kTurns;
    r.message = "gripped " + fmt(100 * r.lever) + " cm from its centre of mass: gravity's torque about the closing axis, " +
                fmt(r.torque) + " N·m, with " + load + " (of " + fmt(r.friction_capacity) +
                " N), is more than the pads' torsional friction holds (" + fmt(r.torque_capacity) +
                " N·m alone; load " + fmt(r.load_share) + " of 1): it turns out of the grip";
  }
}

}  // namespace

GraspCheckResult check_grasp(const Scene& scene, const Hand& hand, const Eigen::Isometry3d& tool_pose) {
  hand.validate();
  require(scene.has_object(), "the scene has no object to grasp");
  validate_rigid_pose(tool_pose.matrix(), "tool pose");
  GraspCheckResult r;
  auto failed = [&r](GraspFailure f, std::string msg) {
    r.reason = f;
    r.message = std::move(msg);
    return r;
  };
  const double a2 = hand.max_aperture / 2, L = hand.finger_length;
  const std::array<Box, 3> boxes = hand_boxes(hand, hand.approach_distance);

  // 1. The swept hand stays above the table (convex boxes: their corners suffice).
  const double table_z = scene.table.height + hand.table_clearance;
  for (const Box& b : boxes)
    for (int c = 0; c < 8; ++c) {
      const Vector3d p = tool_pose * corner(b, c);
      if (p.z() < table_z)
        return failed(GraspFailure::kTableCollision,
                      std::string(b.name) + " reaches z = " + fmt(p.z()) + " m, below the table top at " +
                          fmt(scene.table.height) + " m (+" + fmt(hand.table_clearance) + " m clearance)");
    }

  // 2. The cross-section between the plates.
  const ToolMesh tm = to_tool(scene, tool_pose);
  const std::vector<Line> samples = sample_profile(tm, hand);
  double y_max = -std::numeric_limits<double>::infinity(), y_min = std::numeric_limits<double>::infinity();
  for (const auto& s : samples)
    if (in_reach(s, hand)) {
      y_max = std::max(y_max, s.hi);
      y_min = std::min(y_min, s.lo);
    }
  const bool any = y_max >= y_min;
  if (any && y_max - y_min > hand.max_aperture)
    return failed(GraspFailure::kTooWide, "the object is " + fmt(y_max - y_min) +
                                              " m wide between the fingers, more than the aperture of " +
                                              fmt(hand.max_aperture) + " m");
  if (any && (y_max > a2 || y_min < -a2))
    return failed(GraspFailure::kObjectCollision,
                  std::string(y_max > a2 ? "the +y" : "the -y") +
                      " finger would land on the object: it spans y = [" + fmt(y_min) + ", " + fmt(y_max) +
                      "] m in the tool frame, the open fingers are at ±" + fmt(a2) + " m (not centred)");

  // 3. The swept palm and fingers against the object.
  const auto& tris = tm.mesh->triangles;
  for (const Box& b : boxes) {
    const Vector3d center = (b.lo + b.hi) / 2, half = (b.hi - b.lo) / 2;
    for (size_t k = 0; k < tris.size(); ++k) {
      const Vector3d& p0 = tm.v[tris[k][0]];
      const Vector3d& p1 = tm.v[tris[k][1]];
      const Vector3d& p2 = tm.v[tris[k][2]];
      // Bounding-box rejection first: most triangles are nowhere near the hand.
      const Vector3d tmax = p0.cwiseMax(p1).cwiseMax(p2), tmin = p0.cwiseMin(p1).cwiseMin(p2);
      if ((tmax.array() < b.lo.array()).any() || (tmin.array() > b.hi.array()).any()) continue;
      if (triangle_overlaps_box(center, half, p0, p1, p2)) {
        const Vector3d hit = tool_pose * ((p0 + p1 + p2) / 3);
        return failed(GraspFailure::kObjectCollision,
                      std::string(b.name) + " hits the object on the approach (near " + fmt(hit.x()) + ", " +
                          fmt(hit.y()) + ", " + fmt(hit.z()) + ")");
      }
    }
  }

  // 4. Closing: both plates touch.
  if (!any)
    return failed(GraspFailure::kNoContact, "nothing of the object lies between the fingers (within " +
                                                fmt(L) + " m of the palm)");
  r.width = y_max - y_min;
  // 5. Wide enough to hold.
  if (r.width < hand.min_width)
    return failed(GraspFailure::kTooThin, "the object is only " + fmt(r.width) + " m thick between the fingers (< " +
                                              fmt(hand.min_width) + " m)");
  // 6. Contact normals within the friction cone.
  const double cone = std::atan(hand.friction);
  const Eigen::Matrix3d R = tool_pose.linear();
  std::vector<Eigen::Vector2d> patch[2];  // each plate's contact points, tool (x, z)
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;
    Vector3d n_sum = Vector3d::Zero(), p_sum = Vector3d::Zero();
    int count = 0;
    for (const auto& s : samples) {
      if (!in_reach(s, hand)) continue;
      const double y = side == 0 ? s.hi : s.lo;
      const double extreme = side == 0 ? y_max : y_min;
      if (std::abs(y - extreme) > hand.contact_tolerance) continue;
      Vector3d n = R.transpose() * tm.mesh->normal(side == 0 ? s.tri_hi : s.tri_lo);
      if (n.y() * sign < 0) n = -n;  // out of the object, towards this plate
      n_sum += n;
      p_sum += Vector3d(s.p, y, s.q);
      patch[side].emplace_back(s.p, s.q);
      ++count;
    }
    const Vector3d n = n_sum.norm() > 0 ? Vector3d(n_sum.normalized()) : Vector3d(0, sign, 0);
    r.angle[side] = std::acos(std::clamp(n.y() * sign, -1.0, 1.0));
    r.normal[side] = R * n;
    r.contact[side] = tool_pose * (p_sum / std::max(count, 1));
  }
  for (int side = 0; side < 2; ++side)
    if (r.angle[side] > cone)
      return failed(GraspFailure::kFrictionCone,
                    std::string(side == 0 ? "the +y" : "the -y") + " contact normal is " +
                        fmt(r.angle[side] * 180 / M_PI) + "° off the closing axis, outside the friction cone of " +
                        fmt(cone * 180 / M_PI) + "° (μ = " + fmt(hand.friction) + ")");
  if (hand.grip_force > 0) check_weight(scene, hand, tool_pose, patch, r);
  return r;
}

}  // namespace grasp::sim
