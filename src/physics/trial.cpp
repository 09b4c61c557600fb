// The grasp trial in MuJoCo and the C ABI of libgrasp_physics (grasp/physics.h).
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>

#include "physics/physics.h"

namespace grasp::physics {
namespace {

thread_local std::string t_error;

// MuJoCo's fatal errors (mju_error) end the process by default; ours become an exception that
// the C ABI turns into GRASP_E_INTERNAL. Only when the host has not set a handler of its own.
[[noreturn]] void throw_mujoco_error(const char* msg) { throw Failure{GRASP_E_INTERNAL, std::string("MuJoCo: ") + msg}; }
void install_error_handler() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!mju_user_error) mju_user_error = throw_mujoco_error;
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

Eigen::Isometry3d read_pose(const double m[16], const char* what) {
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

}  // namespace
}  // namespace grasp::physics

using namespace grasp::physics;

struct grasp_physics {
  Options options;
  SceneGeometry geometry;
  double mass = 0;
  std::unique_ptr<mjModel, ModelDeleter> model;
  std::unique_ptr<mjData, DataDeleter> data;
  int object_body = -1, hand_body = -1, target_body = -1, object_qpos = -1, hand_qpos = -1, finger_qpos[2] = {-1, -1}, finger_qvel[2] = {-1, -1};
  int object_geom = -1, table_geom = -1, finger_body[2] = {-1, -1};
  bool built = false;

  // Builds the model for `g` (unless it is the one built).
  void build(const SceneGeometry& g) {
    if (built && geometry.same_as(g)) return;
    const double volume = enclosed_volume(g);
    if (!(volume > 0)) {
      char m[200];
      std::snprintf(m, sizeof m,
                    "the object's mesh encloses a volume of %.3g m^3: its triangles are wound clockwise seen from "
                    "outside (inverted normals) or it is flat; fix its orientation",
                    volume);
      fail(GRASP_E_INVALID_ARGUMENT, m);
    }
    const double m = options.o.density * volume;
    const std::string xml = trial_mjcf(g, options, m);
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
    const char* fingers[2] = {"finger_pos", "finger_neg"};
    for (int i = 0; i < 2; ++i) {
      const int j = mj_name2id(M, mjOBJ_JOINT, fingers[i]);
      finger_qpos[i] = M->jnt_qposadr[j];
      finger_qvel[i] = M->jnt_dofadr[j];
      finger_body[i] = mj_name2id(M, mjOBJ_BODY, fingers[i]);
    }
    object_geom = mj_name2id(M, mjOBJ_GEOM, "object");
    table_geom = mj_name2id(M, mjOBJ_GEOM, "table");
    geometry = g;
    mass = m;
    built = true;
  }

  // Geoms by the body they belong to: the palm's, or a finger's (its plate and pad).
  bool is_finger(int geom) const {
    const int b = model->geom_bodyid[geom];
    return b == finger_body[0] || b == finger_body[1];
  }
  bool is_hand(int geom) const { return model->geom_bodyid[geom] == hand_body || is_finger(geom); }
  // Whether a hand geom touches the object (or, with `table`, the table).
  bool hand_contact(bool table) const {
    const mjData* d = data.get();
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if (c.dist > 0) continue;
      const int other = is_hand(c.geom1) ? c.geom2 : is_hand(c.geom2) ? c.geom1 : -1;
      if (other == object_geom || (table && other == table_geom)) return true;
    }
    return false;
  }
  bool finger_touches_object() const {
    const mjData* d = data.get();
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      const bool f1 = is_finger(c.geom1), f2 = is_finger(c.geom2);
      if (c.dist <= 0 && ((f1 && c.geom2 == object_geom) || (f2 && c.geom1 == object_geom))) return true;
    }
    return false;
  }

  grasp_physics_result trial(const Eigen::Isometry3d& object_pose, const Eigen::Isometry3d& tool) {
    const grasp_physics_options& o = options.o;
    mjModel* M = model.get();
    mjData* d = data.get();
    mj_resetData(M, d);
    // The object at its pose, 0.5 mm above where it rests (no initial penetration).
    const Eigen::Quaterniond qo(object_pose.linear());
    const Eigen::Vector3d po = object_pose.translation() + Eigen::Vector3d(0, 0, 0.0005);
    mjtNum* q = d->qpos + object_qpos;
    q[0] = po.x(), q[1] = po.y(), q[2] = po.z(), q[3] = qo.w(), q[4] = qo.x(), q[5] = qo.y(), q[6] = qo.z();
    const Eigen::Quaterniond qh(tool.linear());
    const int mocap = M->body_mocapid[target_body];
    mjtNum* hp = d->mocap_pos + 3 * mocap;
    mjtNum* hq = d->mocap_quat + 4 * mocap;
    hq[0] = qh.w(), hq[1] = qh.x(), hq[2] = qh.y(), hq[3] = qh.z();
    const Eigen::Vector3d z = tool.linear().col(2);
    auto place = [&](const Eigen::Vector3d& p) { hp[0] = p.x(), hp[1] = p.y(), hp[2] = p.z(); };
    const Eigen::Vector3d start = tool.translation() - o.approach_back * z;
    place(start);
    mjtNum* hand = d->qpos + hand_qpos;  // the hand starts where the arm holds it
    hand[0] = start.x(), hand[1] = start.y(), hand[2] = start.z();
    std::copy(hq, hq + 4, hand + 3);
    d->ctrl[0] = d->ctrl[1] = -1;  // held open
    grasp_physics_result r = GRASP_PHYSICS_RESULT_INIT;
    r.mass = mass;
    uint32_t steps = 0;
    bool finite = true;
    auto step = [&] {
      mj_step(M, d);
      ++steps;
      if (!std::isfinite(d->qpos[object_qpos + 2]) || !std::isfinite(d->qpos[finger_qpos[0]])) finite = false;
      return finite;
    };
    mj_forward(M, d);
    const double z0 = d->xipos[3 * object_body + 2];
    // 1. In along the approach until the hand touches the object or the table.
    const double dt = M->opt.timestep, travel_max = o.approach_back + o.approach_overshoot;
    double travel = 0;
    while (travel < travel_max && finite) {
      travel = std::min(travel_max, travel + o.approach_speed * dt);
      place(start + travel * z);
      if (!step()) break;
      if (hand_contact(true)) {
        r.touched = 1;
        break;
      }
    }
    r.approach_travel = travel;
    // 2. Close until the fingers stop.
    d->ctrl[0] = d->ctrl[1] = 1;
    for (double t = 0; t < o.close_time && finite; t += dt) {
      if (!step()) break;
      if (t > 0.05 && std::abs(d->qvel[finger_qvel[0]]) < 1e-3 && std::abs(d->qvel[finger_qvel[1]]) < 1e-3) break;
    }
    r.opening = std::max(0.0, options.hand.max_aperture - d->qpos[finger_qpos[0]] - d->qpos[finger_qpos[1]]);
    const bool gripping = finger_touches_object();
    const Eigen::Vector3d hand_at_grip(hp[0], hp[1], hp[2]);
    // The object's centre of mass in the hand's frame (the hand body as simulated).
    auto object_in_hand = [&] {
      const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(d->xmat + 9 * hand_body);
      const Eigen::Vector3d c(d->xipos[3 * object_body], d->xipos[3 * object_body + 1], d->xipos[3 * object_body + 2]);
      const Eigen::Vector3d h(d->xpos[3 * hand_body], d->xpos[3 * hand_body + 1], d->xpos[3 * hand_body + 2]);
      return Eigen::Vector3d(R.transpose() * (c - h));
    };
    const Eigen::Vector3d held = object_in_hand();
    // 3. Lift and hold.
    double lifted = 0;
    while (lifted < o.lift && finite) {
      lifted = std::min(o.lift, lifted + o.lift_speed * dt);
      place(hand_at_grip + Eigen::Vector3d(0, 0, lifted));
      if (!step()) break;
    }
    for (double t = 0; t < o.hold && finite; t += dt)
      if (!step()) break;
    r.steps = steps;
    auto say = [&r](int reason, const char* fmt, double a, double b) {
      r.reason = reason;
      std::snprintf(r.message, sizeof r.message, fmt, a, b);
    };
    if (!finite) {
      say(GRASP_PHYSICS_UNSTABLE, "the simulation diverged after %.0f steps%.0s", double(steps), 0.0);
      return r;
    }
    r.rise = d->xipos[3 * object_body + 2] - z0;
    r.slip = (object_in_hand() - held).norm();
    if (!gripping && r.rise < o.lift - o.max_slip)
      say(GRASP_PHYSICS_NO_CONTACT, r.touched ? "the fingers closed without touching the object (%.3f m apart)%.0s"
                                              : "the approach met nothing; the fingers closed on air (%.3f m apart)%.0s",
          r.opening, 0.0);
    else if (r.rise < o.lift - o.max_slip)
      say(GRASP_PHYSICS_DROPPED, "the object rose %.3f m of the hand's %.3f m: it was not held", r.rise, o.lift);
    else if (r.slip >= o.max_slip)
      say(GRASP_PHYSICS_SLIPPED, "the object moved %.3f m in the hand (limit %.3f m)", r.slip, o.max_slip);
    return r;
  }
};

namespace {

template <typename F>
int guarded(F&& f) {
  t_error.clear();
  try {
    f();
    return GRASP_OK;
  } catch (const Failure& e) {
    t_error = e.message;
    return e.status;
  } catch (const std::bad_alloc&) {
    t_error = "out of memory";
    return GRASP_E_NO_MEMORY;
  } catch (const std::exception& e) {
    t_error = e.what();
    return GRASP_E_INTERNAL;
  } catch (...) {
    t_error = "unknown error";
    return GRASP_E_INTERNAL;
  }
}

Eigen::Isometry3d object_pose_of(const grasp_sim_scene* scene) {
  double m[16];
  const int rc = grasp_sim_scene_object_pose(scene, m);
  if (rc != GRASP_OK) fail(rc, std::string("the scene's object: ") + grasp_error_message());
  return read_pose(m, "the object's pose");
}

}  // namespace

extern "C" {

GRASP_API const char* grasp_physics_reason_name(int reason) {
  switch (reason) {
    case GRASP_PHYSICS_OK: return "ok";
    case GRASP_PHYSICS_NO_CONTACT: return "no_contact";
    case GRASP_PHYSICS_DROPPED: return "dropped";
    case GRASP_PHYSICS_SLIPPED: return "slipped";
    case GRASP_PHYSICS_UNSTABLE: return "unstable";
    default: return "unknown";
  }
}

GRASP_API const char* grasp_physics_error_message(void) { return t_error.c_str(); }

GRASP_API int grasp_physics_create(grasp_physics** out, const grasp_physics_options* options) {
  return guarded([&] {
    if (!out) fail(GRASP_E_INVALID_ARGUMENT, "out is NULL");
    install_error_handler();
    auto p = std::make_unique<grasp_physics>();
    p->options = checked_options(options);
    *out = p.release();
  });
}

GRASP_API void grasp_physics_destroy(grasp_physics* physics) { delete physics; }

GRASP_API int grasp_physics_trial(grasp_physics* physics, const grasp_sim_scene* scene, const double tool_pose[16],
                                  grasp_physics_result* out) {
  return guarded([&] {
    if (!physics) fail(GRASP_E_INVALID_ARGUMENT, "physics is NULL");
    if (!out) fail(GRASP_E_INVALID_ARGUMENT, "out is NULL");
    if (out->struct_size != sizeof(grasp_physics_result))
      fail(GRASP_E_VERSION, "out->struct_size " + std::to_string(out->struct_size) + " is not " +
                                std::to_string(sizeof(grasp_physics_result)));
    const Eigen::Isometry3d tool = read_pose(tool_pose, "tool_pose");
    const SceneGeometry g = read_scene(scene);
    const Eigen::Isometry3d object = object_pose_of(scene);
    physics->build(g);
    *out = physics->trial(object, tool);
  });
}

GRASP_API int grasp_physics_save_mjcf(grasp_physics* physics, const grasp_sim_scene* scene, const char* path) {
  return guarded([&] {
    if (!physics) fail(GRASP_E_INVALID_ARGUMENT, "physics is NULL");
    if (!path || !*path) fail(GRASP_E_INVALID_ARGUMENT, "path is NULL or empty");
    const SceneGeometry g = read_scene(scene);
    physics->build(g);
    const std::string tmp = std::string(path) + ".tmp";
    {
      std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
      f << trial_mjcf(g, physics->options, physics->mass);
      if (!f.flush()) {
        std::remove(tmp.c_str());
        fail(GRASP_E_IO, std::string("cannot write ") + tmp);
      }
    }
    if (std::rename(tmp.c_str(), path) != 0) {
      std::remove(tmp.c_str());
      fail(GRASP_E_IO, std::string("cannot rename ") + tmp + " to " + path);
    }
  });
}

}  // extern "C"
