// The grasp trial in MuJoCo (physics.h): the model built from its MJCF, the trial stepped.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>

#include "physics/physics.h"

namespace grasp::physics {
namespace {

// MuJoCo's fatal errors (mju_error) end the process by default; ours become an exception that
// the C ABI turns into GRASP_E_INTERNAL. Only when the host has not set a handler of its own.
// MuJoCo's warnings (printed, and appended to MUJOCO_LOG.TXT in the working directory, by
// default) are read from mjData's counters instead; silenced likewise only when the host has
// no handler.
[[noreturn]] void throw_mujoco_error(const char* msg) { throw Failure{GRASP_E_INTERNAL, std::string("MuJoCo: ") + msg}; }
void ignore_mujoco_warning(const char*) {}
void install_error_handler() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!mju_user_error) mju_user_error = throw_mujoco_error;
    if (!mju_user_warning) mju_user_warning = ignore_mujoco_warning;
  });
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
struct VfsDeleter {
  void operator()(mjVFS* v) const {
    mj_deleteVFS(v);
    delete v;
  }
};

}  // namespace

struct Judge::Model {
  explicit Model(const Options& o) : options(o) {}
  const Options& options;  // the Judge's
  SceneGeometry geometry;
  double mass = 0;
  SolidProperties solid;  // of `geometry`
  std::unique_ptr<mjModel, ModelDeleter> model;
  std::unique_ptr<mjData, DataDeleter> data;
  int object_body = -1, hand_body = -1, target_body = -1, object_qpos = -1, hand_qpos = -1;
  int table_geom = -1;
  std::vector<ConvexPart> parts;  // the decomposition the model collides with (empty: the hull)
  // Per finger: its closing joint's qpos and qvel, its motor, its sites base/knuckle/tip.
  struct Finger {
    int joint = -1, qpos = -1, qvel = -1, motor = -1, site[3] = {-1, -1, -1}, distal_qpos = -1;
  };
  std::vector<Finger> fingers;
  std::vector<int> body_finger;  // by body id: the finger (0-based) whose link it is, or -1
  std::vector<int> hand_geoms;   // the palm's and the fingers' geoms
  int spread_actuator = -1, spread_qpos[2] = {-1, -1};  // the Barrett's spread (fingers 1, 2)
  bool built = false;

  // Builds the model for `g` (unless it is the one built).
  void build(const SceneGeometry& g) {
    if (built && geometry.same_as(g)) return;
    if (g.triangles.size() < 4 || g.vertices.size() < 4)
      fail(GRASP_E_INVALID_ARGUMENT, "the object's mesh has fewer than 4 triangles: no volume to simulate");
    for (const auto& t : g.triangles)
      if (t[0] >= g.vertices.size() || t[1] >= g.vertices.size() || t[2] >= g.vertices.size())
        fail(GRASP_E_INVALID_ARGUMENT, "the object's mesh has a triangle with a vertex index out of range");
    const SolidProperties solid_props = sim::solid_properties(g.vertices, g.triangles);
    const double volume = solid_props.volume;
    if (!(volume > 0)) {
      char m[200];
      std::snprintf(m, sizeof m,
                    "the object's mesh encloses a volume of %.3g m^3: its triangles are wound clockwise seen from "
                    "outside (inverted normals) or it is flat; fix its orientation",
                    volume);
      fail(GRASP_E_INVALID_ARGUMENT, m);
    }
    const double m = g.mass > 0 ? g.mass : options.o.density * volume;
    std::vector<ConvexPart> pieces;
    if (options.o.collision == GRASP_PHYSICS_COLLISION_DECOMPOSED) {
      pieces = decompose(g, options.o.collision_parts ? options.o.collision_parts : 24);
      if (pieces.empty()) fail(GRASP_E_INVALID_ARGUMENT, "the object's mesh encloses no voxel: it cannot be decomposed");
    }
    const std::string xml = trial_mjcf(g, options, m, solid_props, pieces);
    std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
    mj_defaultVFS(vfs.get());
    const char* kFile = "grasp_trial.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), kFile, int(xml.size())) != 0) fail(GRASP_E_NO_MEMORY, "MuJoCo's VFS is full");
    const int slot = mj_findFileVFS(vfs.get(), kFile);
    std::memcpy(vfs->filedata[slot], xml.data(), xml.size());
    char err[1000] = "";
    std::unique_ptr<mjModel, ModelDeleter> mm(mj_loadXML(kFile, vfs.get(), err, sizeof err));
    if (!mm) fail(GRASP_E_INTERNAL, std::string("MuJoCo refused the trial model: ") + err);
    std::unique_ptr<mjData, DataDeleter> dd(mj_makeData(mm.get()));
    if (!dd) fail(GRASP_E_NO_MEMORY, "MuJoCo could not allocate the trial's data");
    model = std::move(mm);
    data = std::move(dd);
    const mjModel* M = model.get();
    object_body = mj_name2id(M, mjOBJ_BODY, "object");
    hand_body = mj_name2id(M, mjOBJ_BODY, "hand");
    target_body = mj_name2id(M, mjOBJ_BODY, "target");
    object_qpos = M->jnt_qposadr[mj_name2id(M, mjOBJ_JOINT, "object")];
    hand_qpos = M->jnt_qposadr[mj_name2id(M, mjOBJ_JOINT, "hand")];
    fingers.clear();
    for (int k = 1;; ++k) {
      const std::string f = "f" + std::to_string(k);
      const int j = mj_name2id(M, mjOBJ_JOINT, (f + "_close").c_str());
      if (j < 0) break;
      Finger fi;
      fi.joint = j;
      fi.qpos = M->jnt_qposadr[j];
      const int dj = mj_name2id(M, mjOBJ_JOINT, (f + "_dist").c_str());
      fi.distal_qpos = dj >= 0 ? M->jnt_qposadr[dj] : -1;
      fi.qvel = M->jnt_dofadr[j];
      fi.motor = mj_name2id(M, mjOBJ_ACTUATOR, f.c_str());
      const char* suffix[3] = {"_base", "_knuckle", "_tip"};
      for (int p = 0; p < 3; ++p) fi.site[p] = mj_name2id(M, mjOBJ_SITE, (f + suffix[p]).c_str());
      fingers.push_back(fi);
    }
    // A finger's bodies: the hand's descendants named "fK..." (K = 1, 2, 3), finger K − 1.
    body_finger.assign(M->nbody, -1);
    for (int b = 0; b < M->nbody; ++b) {
      const char* n = mj_id2name(M, mjOBJ_BODY, b);
      if (n && n[0] == 'f' && n[1] >= '1' && n[1] <= '9' && M->body_rootid[b] == M->body_rootid[hand_body])
        body_finger[b] = n[1] - '1';
    }
    hand_geoms.clear();
    for (int gi = 0; gi < M->ngeom; ++gi)
      if (is_hand(gi)) hand_geoms.push_back(gi);
    spread_actuator = mj_name2id(M, mjOBJ_ACTUATOR, "spread");
    const char* spread_joints[2] = {"f1_spread", "f2_spread"};
    for (int k = 0; k < 2; ++k) {
      const int j = mj_name2id(M, mjOBJ_JOINT, spread_joints[k]);
      spread_qpos[k] = j >= 0 ? M->jnt_qposadr[j] : -1;
    }
    table_geom = mj_name2id(M, mjOBJ_GEOM, "table");
    geometry = g;
    mass = m;
    solid = solid_props;
    parts = std::move(pieces);
    built = true;
  }

  // Geoms by the body they belong to: the palm's, or a finger's (its plate and pad).
  int finger_of(int geom) const { return body_finger[model->geom_bodyid[geom]]; }
  bool is_finger(int geom) const { return finger_of(geom) >= 0; }
  bool is_hand(int geom) const { return model->geom_bodyid[geom] == hand_body || is_finger(geom); }
  bool is_object(int geom) const { return model->geom_bodyid[geom] == object_body; }
  bool is_table(int geom) const { return geom == table_geom; }
  // Whether a geom for which `mine` holds touches one for which `theirs` does (a contact at
  // distance <= 0).
  bool touching(bool (Model::*mine)(int) const, bool (Model::*theirs)(int) const) const {
    const mjData* d = data.get();
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if (c.dist <= 0 && (((this->*mine)(c.geom1) && (this->*theirs)(c.geom2)) ||
                          ((this->*mine)(c.geom2) && (this->*theirs)(c.geom1))))
        return true;
    }
    return false;
  }
  // Contact i's normal force, N (0 for one the solver does not hold).
  double normal_force(int i) const {
    if (data->contact[i].efc_address < 0) return 0;
    mjtNum f[6];
    mj_contactForce(model.get(), data.get(), i, f);
    return f[0];
  }
  // The other geom of contact i when one of its geoms is the hand's, else -1.
  int other_than_hand(int i) const {
    const mjContact& c = data->contact[i];
    return is_hand(c.geom1) && !is_hand(c.geom2) ? c.geom2 : is_hand(c.geom2) && !is_hand(c.geom1) ? c.geom1 : -1;
  }
  // The normal forces of the hand's contacts with the object and with the table, summed, N.
  void hand_forces(double* from_object, double* from_table) const {
    *from_object = *from_table = 0;
    for (int i = 0; i < data->ncon; ++i) {
      const int o = other_than_hand(i);
      if (o >= 0 && is_object(o)) *from_object += normal_force(i);
      else if (o >= 0 && is_table(o)) *from_table += normal_force(i);
    }
  }
  // The sum of the normal forces of the hand's contacts with the object and the table, N.
  double hand_load() const {
    double from_object = 0, from_table = 0;
    hand_forces(&from_object, &from_table);
    return from_object + from_table;
  }
  // Each finger's contact force with the object, N, and the force-weighted centre of those
  // contacts (base frame; false when no finger presses on it).
  bool finger_forces(std::vector<double>* force, Eigen::Vector3d* centre) const {
    force->assign(fingers.size(), 0.0);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double total = 0;
    for (int i = 0; i < data->ncon; ++i) {
      const mjContact& c = data->contact[i];
      const int finger = is_object(c.geom2) ? finger_of(c.geom1) : is_object(c.geom1) ? finger_of(c.geom2) : -1;
      if (finger < 0 || size_t(finger) >= force->size()) continue;
      const double f = normal_force(i);
      (*force)[size_t(finger)] += f;
      sum += f * Eigen::Vector3d(c.pos[0], c.pos[1], c.pos[2]);
      total += f;
    }
    if (total > 0) *centre = sum / total;
    return total > 0;
  }
  // A body's pose in the base frame, as simulated.
  Eigen::Isometry3d body_pose(int body) const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(data->xmat + 9 * body);
    T.translation() = Eigen::Map<const Eigen::Vector3d>(data->xpos + 3 * body);
    return T;
  }
  Eigen::Vector3d object_com() const { return Eigen::Map<const Eigen::Vector3d>(data->xipos + 3 * object_body); }

  // The state now, in phase `phase`, at `t` s since the trial began.
  grasp_physics_state state(uint32_t phase, double t) const {
    const mjData* d = data.get();
    grasp_physics_state st{};
    st.time = t;
    st.phase = phase;
    auto pose = [&](int body, double out[16]) {
      const mjtNum* R = d->xmat + 9 * body;
      const mjtNum* p = d->xpos + 3 * body;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) out[4 * r + c] = R[3 * r + c];
        out[4 * r + 3] = p[r];
      }
      out[12] = out[13] = out[14] = 0;
      out[15] = 1;
    };
    pose(object_body, st.object_pose);
    pose(hand_body, st.hand_pose);
    st.finger_count = uint32_t(std::min<size_t>(fingers.size(), 3));
    for (uint32_t k = 0; k < st.finger_count; ++k) {
      st.joints[k] = d->qpos[fingers[k].qpos];
      for (int p = 0; p < 3; ++p)
        for (int c = 0; c < 3; ++c) st.finger_points[k][p][c] = d->site_xpos[3 * fingers[k].site[p] + c];
    }
    if (spread_qpos[0] >= 0) st.joints[3] = d->qpos[spread_qpos[0]];
    return st;
  }

  // How far apart the closed fingers are: the plates' inner faces (the jaw); finger 3's tip
  // and the middle of fingers 1 and 2's (the Barrett).
  double opening() const {
    const mjData* d = data.get();
    if (fingers.size() == 2)
      return std::max(0.0, options.hand.max_aperture - d->qpos[fingers[0].qpos] - d->qpos[fingers[1].qpos]);
    auto tip = [&](int k) { return Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * fingers[k].site[2])); };
    return (tip(2) - (tip(0) + tip(1)) / 2).norm();
  }

  // The hand (its free joint and the arm's target) at `position` and orientation `q`, at rest.
  void place_hand(const Eigen::Vector3d& position, const Eigen::Quaterniond& q) {
    const int mocap = model->body_mocapid[target_body];
    mjtNum* hp = data->mocap_pos + 3 * mocap;
    mjtNum* hq = data->mocap_quat + 4 * mocap;
    hp[0] = position.x(), hp[1] = position.y(), hp[2] = position.z();
    hq[0] = q.w(), hq[1] = q.x(), hq[2] = q.y(), hq[3] = q.z();
    mjtNum* hand = data->qpos + hand_qpos;
    hand[0] = position.x(), hand[1] = position.y(), hand[2] = position.z();
    std::copy(hq, hq + 4, hand + 3);
    std::fill_n(data->qvel + model->jnt_dofadr[model->body_jntadr[hand_body]], 6, 0.0);
  }

  // Whether the hand, posed at `start` + s `z` (orientation `q`, the fingers as they are and the
  // object as it rests now), would touch the object or the table: collision detection alone.
  bool touches_at(const Eigen::Vector3d& start, const Eigen::Vector3d& z, const Eigen::Quaterniond& q, double s) {
    mjModel* M = model.get();
    mjData* d = data.get();
    place_hand(start + s * z, q);
    mj_kinematics(M, d);
    mj_collision(M, d);
    for (int i = 0; i < d->ncon; ++i)
      if (other_than_hand(i) >= 0 && d->contact[i].dist < 0) return true;
    return false;
  }

  // The free-space part of the approach: how far (m, at most travel_max) the hand moves from
  // `start` along `z` before it is kGuardDistance from its first touch on its way in — found
  // at kSweepStep, then refined to kSweepFine — or travel_max when it touches nothing. Only the
  // hand's pose is changed (and the contact list, recomputed by the next step); a sweep that
  // fills MuJoCo's contact slots leaves no warning behind (the trial's own steps are what
  // count).
  double free_travel(const Eigen::Vector3d& start, const Eigen::Vector3d& z, const Eigen::Quaterniond& q,
                     double travel_max) {
    mjData* d = data.get();
    const mjWarningStat full = d->warning[mjWARN_CONTACTFULL];
    double free = 0, hit = 0;
    bool touched = false;
    for (;; hit = std::min(travel_max, hit + kSweepStep)) {
      if ((touched = touches_at(start, z, q, hit)) || hit >= travel_max) break;
      free = hit;
    }
    if (touched && hit > 0) {  // refine between the last free sample and the first touching one
      while (free + kSweepFine < hit && !touches_at(start, z, q, free + kSweepFine)) free += kSweepFine;
      hit = std::min(hit, free + kSweepFine);
    }
    d->warning[mjWARN_CONTACTFULL] = full;
    return touched ? std::max(0.0, hit - kGuardDistance) : travel_max;
  }

  grasp_physics_result trial(const Eigen::Isometry3d& object_pose, const Eigen::Isometry3d& tool, const TrialPlan& plan,
                             std::vector<grasp_physics_state>* record, double interval) {
    const grasp_physics_options& o = options.o;
    mjModel* M = model.get();
    mjData* d = data.get();
    mj_resetData(M, d);
    // The object at its pose, resting on the table.
    const Eigen::Quaterniond qo(object_pose.linear());
    const Eigen::Vector3d po = object_pose.translation();
    mjtNum* q = d->qpos + object_qpos;
    q[0] = po.x(), q[1] = po.y(), q[2] = po.z(), q[3] = qo.w(), q[4] = qo.x(), q[5] = qo.y(), q[6] = qo.z();
    // The open hand at the stand-off pose.
    const Eigen::Quaterniond qh(tool.linear());
    const Eigen::Vector3d z = tool.linear().col(2);
    const Eigen::Vector3d start = tool.translation() - o.approach_back * z;
    place_hand(start, qh);
    const int mocap = M->body_mocapid[target_body];
    mjtNum* hp = d->mocap_pos + 3 * mocap;
    mjtNum* hq = d->mocap_quat + 4 * mocap;
    auto target = [&](const Eigen::Vector3d& p) { hp[0] = p.x(), hp[1] = p.y(), hp[2] = p.z(); };
    auto drive = [&](double u) {
      for (const Finger& f : fingers) d->ctrl[f.motor] = u;
    };
    drive(-0.1);  // held open (a tenth of the force, against the open limit)
    if (spread_actuator >= 0) {
      // The Barrett pre-shaped (its proximal joints at their lower limit, the distal coupled;
      // the spread for the object the plan describes).
      for (const Finger& f : fingers) {
        d->qpos[f.qpos] = M->jnt_range[2 * f.joint];
        d->qpos[f.distal_qpos] = M->jnt_range[2 * f.joint] / 3;
      }
      const double spread = barrett_spread(options, plan);
      d->ctrl[spread_actuator] = spread;
      d->qpos[spread_qpos[0]] = d->qpos[spread_qpos[1]] = spread;
    }
    // The arm carries the hand's weight (a robot's controller compensates its payload): each
    // hand body pushed up by its own weight, at its centre of mass.
    for (int b = 0; b < M->nbody; ++b)
      if (M->body_rootid[b] == M->body_rootid[hand_body])
        for (int k = 0; k < 3; ++k) d->xfrc_applied[6 * b + k] = -M->body_mass[b] * M->opt.gravity[k];
    grasp_physics_result r = GRASP_PHYSICS_RESULT_INIT;
    r.mass = mass;
    uint32_t steps = 0;
    bool finite = true;
    uint32_t phase = GRASP_PHYSICS_PHASE_APPROACH;
    const double dt = M->opt.timestep;
    const uint32_t every = record ? std::max<uint32_t>(1, uint32_t(std::lround(interval / dt))) : 0;
    auto step = [&] {
      mj_step(M, d);
      ++steps;
      if (!std::isfinite(d->qpos[object_qpos + 2]) || !std::isfinite(d->qpos[fingers[0].qpos]) ||
          !std::isfinite(d->qpos[hand_qpos + 2]))
        finite = false;
      if (record && finite && steps % every == 0) record->push_back(state(phase, steps * dt));
      return finite;
    };
    // The phase's last state (unless the interval just recorded it), then the next phase.
    auto end_phase = [&](uint32_t next) {
      if (record && finite && (record->empty() || record->back().time != steps * dt)) record->push_back(state(phase, steps * dt));
      phase = next;
    };
    auto run_for = [&](double seconds) {
      for (double t = 0; t < seconds - dt / 2 && finite; t += dt) step();
    };
    mj_forward(M, d);
    if (record) record->push_back(state(phase, 0));
    // 0. The object settles on the table.
    run_for(kSettleTime);
    const Eigen::Vector3d rest = object_com();
    // The object's vertical as it rests, in its own frame: its tilt is measured from there; and
    // what it stands up to, resting so, from its centre of mass as simulated (its solid's, or
    // its hull's when the solid's are not to be trusted: solid_trusted).
    const Eigen::Isometry3d resting = body_pose(object_body);
    const Eigen::Vector3d up_in_object = resting.linear().transpose() * Eigen::Vector3d::UnitZ();
    {
      std::vector<Eigen::Vector3d> placed(geometry.vertices.size());
      for (size_t i = 0; i < placed.size(); ++i) placed[i] = resting * geometry.vertices[i];
      r.tipping_angle = tipping_angle(placed, object_com());
    }
    const double tipping = r.tipping_angle;
    auto tilt_now = [&] {
      return std::acos(std::clamp((body_pose(object_body).linear() * up_in_object).z(), -1.0, 1.0));
    };
    const double z0 = rest.z();
    // 1. Free space to the guard distance, then the guarded move until the hand presses on
    // something; there the arm holds it.
    const double travel_max = o.approach_back + o.approach_overshoot;
    double travel = finite ? free_travel(start, z, qh, travel_max) : 0;
    place_hand(start + travel * z, qh);
    mj_forward(M, d);
    while (finite && travel < travel_max) {
      travel = std::min(travel_max, travel + o.approach_speed * dt);
      target(start + travel * z);
      if (!step()) break;
      double from_object = 0, from_table = 0;
      hand_forces(&from_object, &from_table);
      r.approach_peak = std::max(r.approach_peak, from_object + from_table);
      if (from_object + from_table > o.contact_force) {  // touched: the object's, when both press
        r.touched = from_object > 0 ? GRASP_PHYSICS_TOUCHED_OBJECT : GRASP_PHYSICS_TOUCHED_TABLE;
        break;
      }
    }
    // The stop: the arm backs off along the approach until the hand rests on what it touched
    // with less than contact_force (at most kGuardDistance), and holds it there.
    if (r.touched != GRASP_PHYSICS_TOUCHED_NOTHING) {
      const double stop = travel;
      while (finite && travel > stop - kGuardDistance && hand_load() > o.contact_force) {
        travel -= o.approach_speed * dt;
        target(start + travel * z);
        step();
      }
    }
    {
      const Eigen::Isometry3d at = body_pose(hand_body);
      const Eigen::Quaterniond qa(at.linear());
      target(at.translation());
      hq[0] = qa.w(), hq[1] = qa.x(), hq[2] = qa.y(), hq[3] = qa.z();
      r.approach_travel = (at.translation() - start).dot(z);
    }
    r.approach_push = (object_com() - rest).norm();
    r.approach_load = hand_load();
    const double approach_tilt = tilt_now();
    end_phase(GRASP_PHYSICS_PHASE_CLOSE);
    // 2. Close until the fingers stop.
    drive(1);
    auto still = [&] {
      for (const Finger& f : fingers)
        if (std::abs(d->qvel[f.qvel]) >= 1e-3) return false;
      return true;
    };
    for (double t = 0; t < o.close_time && finite; t += dt) {
      if (!step()) break;
      if (t > 0.05 && still()) break;
    }
    r.opening = opening();
    end_phase(GRASP_PHYSICS_PHASE_LIFT);
    // The paper's verdict, now: pressed from both sides, and standing.
    std::vector<double> pressing;
    Eigen::Vector3d grip = Eigen::Vector3d::Zero();
    const bool gripping = finger_forces(&pressing, &grip);
    auto presses = [&](size_t k) { return k < pressing.size() && pressing[k] >= kPressingShare * o.grip_force; };
    bool any = false;
    for (size_t k = 0; k < fingers.size(); ++k) any = any || presses(k);
    const bool both = fingers.size() == 2 ? presses(0) && presses(1) : presses(2) && (presses(0) || presses(1));
    const Eigen::Isometry3d hand_closed = body_pose(hand_body), object_closed = body_pose(object_body);
    // Pushed over: the approach left it past its tipping angle, or the closing tipped it over
    // without taking it from both sides (tilted in a grip from both sides, it is held there).
    // An object with no base to stand on (tipping angle 0: a ball) cannot be pushed over.
    r.tilt = tilt_now();
    const bool stands = tipping > 0;
    const bool full_at_close = d->warning[mjWARN_CONTACTFULL].number + d->warning[mjWARN_CNSTRFULL].number > 0;
    r.closed_reason = !finite || full_at_close                ? GRASP_PHYSICS_CLOSED_UNSTABLE
                      : stands && approach_tilt > tipping      ? GRASP_PHYSICS_CLOSED_PUSHED_OVER
                      : both                                   ? GRASP_PHYSICS_CLOSED
                      : stands && r.tilt > tipping             ? GRASP_PHYSICS_CLOSED_PUSHED_OVER
                      : any                                    ? GRASP_PHYSICS_CLOSED_ONE_SIDE
                                                               : GRASP_PHYSICS_CLOSED_NO_CONTACT;
    // The point gripped (the fingers' contacts' centre; between the fingertips when none), in
    // the object's frame and the hand's.
    if (!gripping) {
      grip = Eigen::Vector3d::Zero();
      for (const Finger& f : fingers) grip += Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * f.site[1]);
      grip /= double(fingers.size());
    }
    const Eigen::Vector3d grip_in_object = object_closed.inverse() * grip, grip_in_hand = hand_closed.inverse() * grip;
    const Eigen::Matrix3d held_rotation = hand_closed.linear().transpose() * object_closed.linear();
    // 3. Lift on a trapezoidal profile, then hold still.
    const Eigen::Vector3d lift_from(hp[0], hp[1], hp[2]);
    const double v = std::min(o.lift_speed, std::sqrt(o.lift_accel * o.lift)), t_ramp = v / o.lift_accel;
    const double t_lift = o.lift / v + t_ramp;  // ramp up, cruise, ramp down
    auto lifted = [&](double t) {
      if (t >= t_lift) return o.lift;
      if (t < t_ramp) return 0.5 * o.lift_accel * t * t;
      if (t > t_lift - t_ramp) return o.lift - 0.5 * o.lift_accel * (t_lift - t) * (t_lift - t);
      return 0.5 * o.lift_accel * t_ramp * t_ramp + v * (t - t_ramp);
    };
    for (double t = dt; t < t_lift + dt / 2 && finite; t += dt) {
      target(lift_from + Eigen::Vector3d(0, 0, lifted(t)));
      if (!step()) break;
    }
    end_phase(GRASP_PHYSICS_PHASE_HOLD);
    target(lift_from + Eigen::Vector3d(0, 0, o.lift));
    run_for(o.hold);
    end_phase(GRASP_PHYSICS_PHASE_HOLD);
    r.steps = steps;
    // Each message's format takes exactly the arguments given (no format-argument mismatch).
    const int full = d->warning[mjWARN_CONTACTFULL].number + d->warning[mjWARN_CNSTRFULL].number;
    if (full > 0 || !finite) {  // the closed verdict stands as it was when the fingers stopped
      r.reason = GRASP_PHYSICS_UNSTABLE;
      if (full > 0)
        std::snprintf(r.message, sizeof r.message,
                      "MuJoCo ran out of contact or constraint slots (%d, %d): not simulated faithfully", kMaxContacts,
                      kMaxConstraintRows);
      else
        std::snprintf(r.message, sizeof r.message, "the simulation diverged after %u steps", steps);
      return r;
    }
    // The practical verdict, after the hold: off the table, the gripped point still in the hand.
    const Eigen::Isometry3d hand_end = body_pose(hand_body), object_end = body_pose(object_body);
    r.rise = object_com().z() - z0;
    r.slip = (hand_end.inverse() * (object_end * grip_in_object) - grip_in_hand).norm();
    r.turn = Eigen::AngleAxisd(held_rotation.transpose() * hand_end.linear().transpose() * object_end.linear()).angle();
    const bool on_table = touching(&Model::is_object, &Model::is_table);
    if (!gripping && on_table) {
      r.reason = GRASP_PHYSICS_NO_CONTACT;
      std::snprintf(r.message, sizeof r.message,
                    r.touched == GRASP_PHYSICS_TOUCHED_OBJECT
                        ? "the approach touched the object, and the fingers closed without touching it (%.3f m apart)"
                    : r.touched == GRASP_PHYSICS_TOUCHED_TABLE
                        ? "the approach stopped at the table; the fingers closed without touching the object (%.3f m apart)"
                        : "the approach met nothing; the fingers closed on air (%.3f m apart)",
                    r.opening);
    } else if (on_table) {
      r.reason = GRASP_PHYSICS_DROPPED;
      std::snprintf(r.message, sizeof r.message,
                    "the object is on the table after the hand rose %.3f m (its centre rose %.3f m): it was not held", o.lift,
                    r.rise);
    } else if (r.slip >= o.max_slip) {
      r.reason = GRASP_PHYSICS_SLIPPED;
      std::snprintf(r.message, sizeof r.message, "the gripped point moved %.3f m in the hand (limit %.3f m)", r.slip,
                    o.max_slip);
    }
    return r;
  }
};

Judge::Judge(const Options& options) : options_(options), model_(std::make_unique<Model>(options_)) {
  install_error_handler();
}

Judge::~Judge() = default;

void Judge::build(const SceneGeometry& g) { model_->build(g); }

grasp_physics_result Judge::trial(const SceneGeometry& g, const Eigen::Isometry3d& object_pose,
                                  const Eigen::Isometry3d& tool, const TrialPlan& plan,
                                  std::vector<grasp_physics_state>* record, double interval) {
  if (record && !(std::isfinite(interval) && interval > 0 && interval <= 10))
    fail(GRASP_E_INVALID_ARGUMENT, "interval must be in (0, 10] s");
  checked_plan(plan.width, plan.depth);
  build(g);
  return model_->trial(object_pose, tool, plan, record, interval);
}

std::string Judge::mjcf(const SceneGeometry& g) {
  build(g);
  return trial_mjcf(g, options_, model_->mass, model_->solid, model_->parts);
}

grasp_physics_result JudgePool::trial(const SceneGeometry& g, const Eigen::Isometry3d& object_pose,
                                      const Eigen::Isometry3d& tool) {
  std::unique_ptr<Judge> judge;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!idle_.empty()) {
      judge = std::move(idle_.back());
      idle_.pop_back();
    }
  }
  if (!judge) judge = std::make_unique<Judge>(options_);
  struct GiveBack {
    JudgePool& pool;
    std::unique_ptr<Judge>& judge;
    ~GiveBack() {
      std::lock_guard<std::mutex> lock(pool.mutex_);
      pool.idle_.push_back(std::move(judge));
    }
  } give_back{*this, judge};
  const grasp_physics_result r = judge->trial(g, object_pose, tool);
  ++trials_;
  held_ += r.reason == GRASP_PHYSICS_OK;
  return r;
}

}  // namespace grasp::physics
