// The trial model as MJCF text (table, object, parallel-jaw hand), the options and the poses
// checked (physics.h, include/grasp/physics.h).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>

#include "physics/physics.h"

namespace grasp::physics {

void fail(int status, const std::string& message) { throw Failure{status, message}; }

namespace {

void require_range(double v, double lo, double hi, const char* name, bool open_low = true) {
  const bool ok = std::isfinite(v) && (open_low ? v > lo : v >= lo) && v <= hi;
  if (!ok) {
    std::ostringstream m;
    m << "options->" << name << " must be in " << (open_low ? "(" : "[") << lo << ", " << hi << "] (got " << v << ")";
    fail(GRASP_E_INVALID_ARGUMENT, m.str());
  }
}

}  // namespace

const char* closed_reason_name(int closed_reason) {
  switch (closed_reason) {
    case GRASP_PHYSICS_CLOSED: return "closed";
    case GRASP_PHYSICS_CLOSED_NO_CONTACT: return "no_contact";
    case GRASP_PHYSICS_CLOSED_ONE_SIDE: return "one_side";
    case GRASP_PHYSICS_CLOSED_PUSHED_OVER: return "pushed_over";
    case GRASP_PHYSICS_CLOSED_UNSTABLE: return "unstable";
    default: return "unknown";
  }
}

std::vector<Eigen::Vector2d> pad_cells(PadGrid grid, double width, double length) {
  std::vector<Eigen::Vector2d> c;
  for (int j = 0; j < grid.along; ++j)
    for (int i = 0; i < grid.across; ++i)
      c.emplace_back(((i + 0.5) / grid.across - 0.5) * width, ((j + 0.5) / grid.along - 0.5) * length);
  return c;
}

double pad_radius(PadGrid grid, double width) { return std::min(0.004, 0.3 * width / grid.across); }

double pad_lever(PadGrid grid, double width, double length) {
  const std::vector<Eigen::Vector2d> c = pad_cells(grid, width, length);
  double sum = 0;
  for (const auto& p : c) sum += p.norm();
  return sum / double(c.size());
}

double pad_capacity(const Options& o) {
  return 2 * o.o.pad_friction * o.o.grip_force * pad_lever(kJawPad, o.hand.finger_width, o.hand.finger_length);
}

double barrett_meeting_gap() {
  // One finger in its closing plane at spread 0 (y from the palm's centre line outward, z the
  // palm normal): the proximal link at kBarrettOpenTilt + q from the palm plane, the distal a
  // further kBarrettDistalOffset + q / 3; the inner faces (pads included) offset toward the
  // object. The proximal angle q at which the tip's inner face reaches the centre line, where
  // the opposing finger's does too, found by bisection; there the gap is twice the nearest the
  // proximal link's inner face (base or knuckle) comes to the centre line.
  const double inner = kBarrettLinkThickness / 2 + kPadProud;
  struct Inner {
    double base, knuckle, tip;  // y of the inner face's points
  };
  const auto at = [&](double q) {
    const double p1 = kBarrettOpenTilt + q, p2 = p1 + kBarrettDistalOffset + q / 3;
    const double knuckle = kBarrettBase + kBarrettProximal * std::cos(p1);
    return Inner{kBarrettBase - inner * std::sin(p1), knuckle - inner * std::sin(p1),
                 knuckle + kBarrettDistal * std::cos(p2) - inner * std::sin(p2)};
  };
  double lo = kBarrettPreshape, hi = kBarrettProximalRange;
  for (int i = 0; i < 60; ++i) {
    const double mid = (lo + hi) / 2;
    (at(mid).tip > 0 ? lo : hi) = mid;
  }
  const Inner meet = at(lo);
  return 2 * std::min(meet.base, meet.knuckle);
}

TrialPlan checked_plan(double width, double depth) {
  for (const auto& [value, name] : {std::pair{width, "width"}, std::pair{depth, "depth"}})
    if (!(std::isfinite(value) && value >= 0 && value <= 10))
      fail(GRASP_E_INVALID_ARGUMENT, std::string("the plan's ") + name + " must be in [0, 10] m");
  return {width, depth};
}

double barrett_spread(const Options& o, const TrialPlan& plan) {
  static const double gap = barrett_meeting_gap();
  const bool thin = plan.width > 0 && plan.width < gap && plan.depth > 0 && plan.depth < kBarrettShallowSeen;
  return thin ? kBarrettThinSpread : o.o.spread;
}

double tipping_angle(const std::vector<Eigen::Vector3d>& vertices, const Eigen::Vector3d& com) {
  double low = INFINITY;
  for (const auto& v : vertices) low = std::min(low, v.z());
  // The points it stands on, and their convex hull (Andrew's monotone chain, counter-clockwise).
  std::vector<Eigen::Vector2d> p;
  for (const auto& v : vertices)
    if (v.z() <= low + 0.002) p.emplace_back(v.x(), v.y());
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return 0;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  if (h.size() < 3) return 0;
  // The nearest edge to the centre's foot; the foot outside an edge: it stands on nothing.
  const Eigen::Vector2d c(com.x(), com.y());
  double nearest = INFINITY;
  for (size_t i = 0; i < h.size(); ++i) {
    const Eigen::Vector2d a = h[i], b = h[(i + 1) % h.size()];
    const double len = (b - a).norm();
    if (len <= 0) continue;
    const double inside = cross(a, b, c) / len;  // > 0: left of a→b, inside a counter-clockwise hull
    if (inside <= 0) return 0;
    nearest = std::min(nearest, inside);
  }
  const double height = com.z() - low;
  return height > 0 ? std::atan2(nearest, height) : M_PI / 2;
}

const char* reason_name(int reason) {
  switch (reason) {
    case GRASP_PHYSICS_OK: return "ok";
    case GRASP_PHYSICS_NO_CONTACT: return "no_contact";
    case GRASP_PHYSICS_DROPPED: return "dropped";
    case GRASP_PHYSICS_SLIPPED: return "slipped";
    case GRASP_PHYSICS_UNSTABLE: return "unstable";
    default: return "unknown";
  }
}

Options checked_options(const grasp_physics_options* options) {
  static const grasp_physics_options kDefaults = GRASP_PHYSICS_OPTIONS_INIT;
  Options out{kDefaults, {}};
  if (options) {
    // The sizes of API minors 1 (ending at max_slip), 4 (spread), 5 (collision_parts) and 6:
    // the fields an older caller's struct lacks keep their defaults.
    const size_t known[] = {offsetof(grasp_physics_options, spread), offsetof(grasp_physics_options, collision),
                            offsetof(grasp_physics_options, contact_force), sizeof(grasp_physics_options)};
    if (std::find(std::begin(known), std::end(known), size_t(options->struct_size)) == std::end(known))
      fail(GRASP_E_VERSION, "options->struct_size " + std::to_string(options->struct_size) + " is not one this library knows (" +
                                std::to_string(sizeof(grasp_physics_options)) + ", or an older minor's)");
    std::memcpy(&out.o, options, options->struct_size);
    out.o.struct_size = sizeof(grasp_physics_options);
  }
  const grasp_physics_options& o = out.o;
  if (o.hand_model != GRASP_PHYSICS_HAND_PARALLEL_JAW && o.hand_model != GRASP_PHYSICS_HAND_BARRETT)
    fail(GRASP_E_INVALID_ARGUMENT, "options->hand_model " + std::to_string(o.hand_model) + " is not a known hand model");
  require_range(o.grip_force, 0, 1000, "grip_force");
  require_range(o.density, 1, 25000, "density");
  require_range(o.timestep, 0, 0.01, "timestep");
  require_range(o.approach_back, 0, 1, "approach_back", false);
  require_range(o.approach_overshoot, 0, 1, "approach_overshoot", false);
  require_range(o.approach_speed, 0, 5, "approach_speed");
  require_range(o.close_time, 0, 10, "close_time");
  require_range(o.lift, 0, 1, "lift");
  require_range(o.lift_speed, 0, 5, "lift_speed");
  require_range(o.hold, 0, 60, "hold", false);
  require_range(o.max_slip, 0, 1, "max_slip");
  require_range(o.spread, 0, M_PI, "spread", false);
  require_range(o.contact_force, 0, 100, "contact_force");
  require_range(o.lift_accel, 0, 50, "lift_accel");
  require_range(o.pad_friction, 0, 5, "pad_friction");
  if (o.collision != GRASP_PHYSICS_COLLISION_HULL && o.collision != GRASP_PHYSICS_COLLISION_DECOMPOSED)
    fail(GRASP_E_INVALID_ARGUMENT, "options->collision " + std::to_string(o.collision) + " is not a known collision model");
  if (o.collision_parts > 64)
    fail(GRASP_E_INVALID_ARGUMENT, "options->collision_parts must be in [1, 64], or 0 for 24 (got " +
                                       std::to_string(o.collision_parts) + ")");
  out.hand = grasp_sim_hand GRASP_SIM_HAND_INIT;
  if (o.hand) {
    const uint32_t size = o.hand->struct_size;
    if (size < 8 || size > sizeof(grasp_sim_hand)) fail(GRASP_E_VERSION, "options->hand->struct_size is not one this library knows");
    std::memcpy(&out.hand, o.hand, size);
    out.hand.struct_size = sizeof(grasp_sim_hand);
  }
  const grasp_sim_hand& h = out.hand;
  for (const double v : {h.max_aperture, h.finger_length, h.finger_width, h.finger_thickness, h.palm_width, h.palm_depth})
    if (!(std::isfinite(v) && v > 0 && v < 1)) fail(GRASP_E_INVALID_ARGUMENT, "options->hand: a dimension is not in (0, 1) m");
  if (!(std::isfinite(h.friction) && h.friction > 0 && h.friction <= 5))
    fail(GRASP_E_INVALID_ARGUMENT, "options->hand->friction must be in (0, 5]");
  out.o.hand = nullptr;  // copied into out.hand
  return out;
}

Eigen::Isometry3d rigid_pose(const double m[16], const char* what) {
  if (!m) fail(GRASP_E_INVALID_ARGUMENT, std::string(what) + " is NULL");
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = m[4 * r + c];
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if (!T.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0 ||
      T.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
    fail(GRASP_E_INVALID_ARGUMENT, std::string(what) + " is not a rigid transform (orthonormal rotation, det +1, last row 0 0 0 1)");
  Eigen::Isometry3d out;
  out.matrix() = T;
  return out;
}

namespace {

// The pad on a finger face: spheres (class "pad") at the centres of `grid`'s cells, standing
// kPadProud in front of the face. `at(across, along)` gives a sphere centre's position in the
// finger body's frame from its offset on the face (pad_cells).
template <class At>
void pad(std::ostringstream& x, const char* indent, PadGrid grid, double width, double length, At at) {
  const double r = pad_radius(grid, width);
  for (const Eigen::Vector2d& c : pad_cells(grid, width, length)) {
    const Eigen::Vector3d p = at(c.x(), c.y(), r);
    x << indent << "<geom class=\"pad\" type=\"sphere\" mass=\"0.001\" size=\"" << r << "\" pos=\"" << p.x() << ' '
      << p.y() << ' ' << p.z() << "\"/>\n";
  }
}

// The parallel jaw (grasp_sim_hand): palm box, two plates on slide joints, each with its pad
// (kJawPad over the plate's inner face); sites fK_base/fK_knuckle/fK_tip on each plate's inner
// face (K = 1 the +y plate, 2 the −y plate).
void parallel_jaw(std::ostringstream& x, const grasp_sim_hand& h, const grasp_physics_options& o) {
  const double a2 = h.max_aperture / 2, t2 = h.finger_thickness / 2, L2 = h.finger_length / 2;
  // A free finger closes at 0.15 m/s under grip_force (taken as the BH8-280 closing its range in about
  // a second): joint damping grip_force / 0.15.
  const double damping = o.grip_force / 0.15;
  x << "      <geom name=\"palm\" type=\"box\" mass=\"1\" pos=\"0 0 " << -h.palm_depth / 2 << "\" size=\"" << h.palm_width / 2
    << ' ' << a2 + 2 * t2 << ' ' << h.palm_depth / 2 << "\"/>\n";
  for (const int side : {+1, -1}) {
    const char* name = side > 0 ? "f1" : "f2";
    x << "      <body name=\"" << name << "\">\n"
      << "        <joint name=\"" << name << "_close\" type=\"slide\" axis=\"0 " << -side << " 0\" limited=\"true\" range=\"0 " << a2
      << "\" damping=\"" << damping << "\" armature=\"" << kJawArmature << "\"/>\n"
      << "        <geom class=\"finger\" type=\"box\" mass=\"0.05\" pos=\"0 " << side * (a2 + t2) << ' ' << L2
      << "\" size=\"" << h.finger_width / 2 << ' ' << t2 << ' ' << L2 << "\"/>\n";
    pad(x, "        ", kJawPad, h.finger_width, h.finger_length, [&](double across, double along, double r) {
      return Eigen::Vector3d(across, side * (a2 + r - kPadProud), L2 + along);
    });
    x << "        <site name=\"" << name << "_base\" pos=\"0 " << side * a2 << " 0\"/>\n"
      << "        <site name=\"" << name << "_knuckle\" pos=\"0 " << side * a2 << ' ' << L2 << "\"/>\n"
      << "        <site name=\"" << name << "_tip\" pos=\"0 " << side * a2 << ' ' << h.finger_length << "\"/>\n"
      << "      </body>\n";
  }
}

// One Barrett finger, in its base frame (local +y outward from the palm centre, z the palm
// normal): the proximal joint 50 mm out along +y; the proximal link (70 mm) 5° above the palm
// plane at angle 0 (the flat, fully open hand), turning up and over toward −y as it closes;
// the distal link (55 mm) 40° further closed and turning a third of the proximal angle
// (GraspIt's Barrett.xml, data/arms/README.md). Pads face the object (local −y).
void barrett_finger(std::ostringstream& x, const std::string& k, double damping) {
  const double w2 = kBarrettFingerWidth / 2, t = kBarrettLinkThickness / 2, L1 = kBarrettProximal, L2 = kBarrettDistal;
  auto quat_x = [&](double angle) {
    std::ostringstream q;
    q.precision(17);
    q << std::cos(angle / 2) << ' ' << std::sin(angle / 2) << " 0 0";
    return q.str();
  };
  auto pads = [&](double len) {
    pad(x, "            ", kBarrettPad, 2 * w2, len, [&](double across, double along, double r) {
      return Eigen::Vector3d(across, -(t - r + kPadProud), len / 2 + along);
    });
  };
  x << "          <body name=\"" << k << "_prox\" pos=\"0 " << kBarrettBase << " 0\" quat=\"" << quat_x(kBarrettOpenTilt - M_PI / 2) << "\">\n"
    << "            <joint name=\"" << k << "_close\" type=\"hinge\" axis=\"1 0 0\" limited=\"true\" range=\"" << kBarrettPreshape
    << ' ' << kBarrettProximalRange << "\" damping=\"" << damping << "\" armature=\"0.001\"/>\n"
    << "            <geom class=\"finger\" type=\"box\" mass=\"0.06\" pos=\"0 0 " << L1 / 2 << "\" size=\"" << w2 << ' ' << t << ' ' << L1 / 2
    << "\"/>\n";
  pads(L1);
  x << "            <site name=\"" << k << "_base\" pos=\"0 " << -t << " 0\"/>\n"
    << "            <site name=\"" << k << "_knuckle\" pos=\"0 " << -t << ' ' << L1 << "\"/>\n"
    << "            <body name=\"" << k << "_dist\" pos=\"0 0 " << L1 << "\" quat=\"" << quat_x(kBarrettDistalOffset) << "\">\n"
    << "              <joint name=\"" << k << "_dist\" type=\"hinge\" axis=\"1 0 0\" limited=\"true\" range=\"0 "
    << kBarrettProximalRange / 3 << "\" armature=\"0.001\"/>\n"
    << "              <geom class=\"finger\" type=\"box\" mass=\"0.04\" pos=\"0 0 " << L2 / 2 << "\" size=\"" << w2 << ' ' << t * 0.9 << ' '
    << L2 / 2 << "\"/>\n";
  pads(L2);
  x << "              <site name=\"" << k << "_tip\" pos=\"0 " << -t << ' ' << L2 << "\"/>\n"
    << "            </body>\n"
    << "          </body>\n";
}

// The Barrett BH8-280: a palm disc, fingers 1 and 2 on spread joints at x = ±25 mm (coupled,
// opposite axes; 0: side by side, opposing finger 3), finger 3 fixed opposite at −y.
void barrett(std::ostringstream& x, const grasp_physics_options& o) {
  const double torque = o.grip_force * kBarrettLever;
  // A free finger closes its 144° in about a second (2.5 rad/s) under the full torque.
  const double damping = torque / 2.5;
  x << "      <geom name=\"palm\" type=\"cylinder\" mass=\"1.2\" pos=\"0 0 -0.04\" size=\"0.045 0.04\"/>\n";
  const struct {
    const char* name;
    double x;
    const char* spread_axis;
  } spread_fingers[] = {{"f1", 0.025, "0 0 -1"}, {"f2", -0.025, "0 0 1"}};
  for (const auto& f : spread_fingers) {
    x << "      <body name=\"" << f.name << "\" pos=\"" << f.x << " 0 0\">\n"
      << "        <joint name=\"" << f.name << "_spread\" type=\"hinge\" axis=\"" << f.spread_axis
      << "\" limited=\"true\" range=\"0 3.14159265\" armature=\"0.01\" damping=\"1\"/>\n"
      << "        <geom type=\"cylinder\" mass=\"0.05\" pos=\"0 0.025 -0.01\" size=\"0.012 0.01\"/>\n";
    barrett_finger(x, f.name, damping);
    x << "      </body>\n";
  }
  // Finger 3: the same finger turned half a turn about z, its proximal joint at (0, −50 mm).
  x << "      <body name=\"f3\" quat=\"0 0 0 1\">\n";
  barrett_finger(x, "f3", damping);
  x << "      </body>\n";
}

}  // namespace

std::string trial_mjcf(const SceneGeometry& g, const Options& opt, double mass, const SolidProperties& solid,
                       const std::vector<ConvexPart>& parts) {
  const grasp_sim_hand& h = opt.hand;
  const grasp_physics_options& o = opt.o;
  const bool barrett_hand = o.hand_model == GRASP_PHYSICS_HAND_BARRETT;
  std::ostringstream x;
  x.precision(17);
  x << "<mujoco model=\"grasp_trial\">\n"
    << "  <compiler angle=\"radian\"/>\n"
    << "  <option timestep=\"" << o.timestep << "\" gravity=\"0 0 -9.81\" cone=\"elliptic\" impratio=\"" << kImpratio
    << "\" noslip_iterations=\"0\" iterations=\"30\" tolerance=\"1e-6\"/>\n"
    << "  <size njmax=\"" << kMaxConstraintRows << "\" nconmax=\"" << kMaxContacts << "\"/>\n"
    // A pair's μ is the larger of its two geoms' (MuJoCo's rule), and the object's is 0: so the
    // pads' μ, the hand's and the table's are each what that surface has against the object.
    // condim 3 (no torsional friction at a point): a pad resists torsion by its spread of
    // spheres, a resting object by its several table contacts.
    << "  <default>\n"
    << "    <geom condim=\"3\" friction=\"" << h.friction << " 0 0\" solref=\"0.004 1\" solimp=\"0.95 0.99 0.001\"/>\n"
    << "    <default class=\"pad\"><geom friction=\"" << o.pad_friction << " 0 0\"/></default>\n"
    // The finger itself is rubber-faced too: what touches it between the pad's spheres (a
    // cylinder's line of contact) meets pad_friction, and the line's torsional friction, that
    // of a line across the finger (mean lever width / 4), at its one contact point.
    << "    <default class=\"finger\"><geom condim=\"4\" friction=\"" << o.pad_friction << ' '
    << o.pad_friction * (barrett_hand ? kBarrettFingerWidth : h.finger_width) / 4 << " 0\"/></default>\n"
    << "    <default class=\"object\"><geom friction=\"0 0 0\"/></default>\n"
    // Joint limits as stiff as the contacts: at MuJoCo's default (0.02 s) a 70 N grip held
    // open pushed the Franka Hand's plates 1.2 cm past their open limit, around a box wider
    // than the opening.
    << "    <joint solreflimit=\"0.004 1\" solimplimit=\"0.95 0.99 0.001\"/>\n"
    << "  </default>\n"
    << "  <asset>\n";
  // Vertices only: MuJoCo collides a mesh as its convex hull anyway, and builds the hull (and
  // the inertia, for the mass given) from them; scans' faces are not consistently oriented
  // (MuJoCo refuses the YCB mug's with faces).
  auto mesh = [&](const std::string& name, const std::vector<Eigen::Vector3d>& v) {
    x << "    <mesh name=\"" << name << "\" vertex=\"";
    for (size_t i = 0; i < v.size(); ++i) x << (i ? " " : "") << v[i].x() << ' ' << v[i].y() << ' ' << v[i].z();
    x << "\"/>\n";
  };
  if (parts.empty()) mesh("object", g.vertices);
  for (size_t k = 0; k < parts.size(); ++k) mesh("object_part" + std::to_string(k), parts[k].vertices);
  x << "  </asset>\n"
    << "  <worldbody>\n"
    << "    <geom name=\"table\" type=\"plane\" friction=\"" << kTableFriction << " 0 0\" pos=\"" << g.table_center.x() << ' '
    << g.table_center.y() << ' ' << g.table_height << "\" size=\"" << g.table_size.x() / 2 << ' ' << g.table_size.y() / 2
    << " 0.05\"/>\n"
    << "    <body name=\"object\">\n"
    << "      <freejoint name=\"object\"/>\n";
  // The solid's mass properties (solid_properties), not those of the shape it collides as;
  // the hull's (MuJoCo's from the geoms, the mass shared by volume) when the solid's are not to
  // be trusted.
  const bool own = sim::solid_trusted(g.vertices, solid);
  if (own) {
    const Eigen::Matrix3d I = mass * solid.inertia_per_kg;
    x << "      <inertial pos=\"" << solid.centroid.x() << ' ' << solid.centroid.y() << ' ' << solid.centroid.z()
      << "\" mass=\"" << mass << "\" fullinertia=\"" << I(0, 0) << ' ' << I(1, 1) << ' ' << I(2, 2) << ' ' << I(0, 1) << ' '
      << I(0, 2) << ' ' << I(1, 2) << "\"/>\n";
  }
  const std::string geom_mass = own || !parts.empty() ? "" : " mass=\"" + std::to_string(mass) + "\"";
  if (parts.empty()) x << "      <geom name=\"object\" class=\"object\" type=\"mesh\" mesh=\"object\"" << geom_mass << "/>\n";
  for (size_t k = 0; k < parts.size(); ++k)
    x << "      <geom name=\"object_part" << k << "\" class=\"object\" type=\"mesh\" mesh=\"object_part" << k << "\""
      << (own ? "" : " mass=\"" + std::to_string(mass / double(parts.size())) + "\"") << "/>\n";
  x << "    </body>\n"
    << "    <body name=\"target\" mocap=\"true\"/>\n"
    << "    <body name=\"hand\">\n"
    << "      <freejoint name=\"hand\"/>\n";
  if (barrett_hand) barrett(x, o);
  else parallel_jaw(x, h, o);
  x << "    </body>\n  </worldbody>\n"
    << "  <actuator>\n";
  // The closing motors (ctrl −1 open, +1 closed), then the Barrett's spread, held in position.
  const int fingers = barrett_hand ? 3 : 2;
  const double gear = barrett_hand ? o.grip_force * kBarrettLever : o.grip_force;
  for (int k = 1; k <= fingers; ++k)
    x << "    <motor name=\"f" << k << "\" joint=\"f" << k << "_close\" ctrllimited=\"true\" ctrlrange=\"-1 1\" gear=\"" << gear
      << "\"/>\n";
  if (barrett_hand) x << "    <position name=\"spread\" joint=\"f1_spread\" kp=\"20\" ctrllimited=\"true\" ctrlrange=\"0 3.14159265\"/>\n";
  x << "  </actuator>\n"
    // The arm: the hand held at the target's pose by a stiff weld (a position-controlled arm
    // far stronger than the object), so that it moves with a velocity friction acts on.
    << "  <equality>\n    <weld body1=\"target\" body2=\"hand\" relpose=\"0 0 0 1 0 0 0\" solref=\"0.004 1\"/>\n";
  if (barrett_hand) {
    // Fingers 1 and 2 spread together; each distal joint turns a third of its proximal one.
    x << "    <joint joint1=\"f2_spread\" joint2=\"f1_spread\" polycoef=\"0 1 0 0 0\"/>\n";
    for (int k = 1; k <= 3; ++k)
      x << "    <joint joint1=\"f" << k << "_dist\" joint2=\"f" << k << "_close\" polycoef=\"0 0.3333333333333333 0 0 0\"/>\n";
  }
  x << "  </equality>\n  <contact>\n";
  for (int k = 1; k <= fingers; ++k) x << "    <exclude body1=\"hand\" body2=\"f" << k << "\"/>\n";
  if (barrett_hand)
    for (int k = 1; k <= 3; ++k) x << "    <exclude body1=\"hand\" body2=\"f" << k << "_prox\"/>\n";
  x << "  </contact>\n</mujoco>\n";
  return x.str();
}

}  // namespace grasp::physics
