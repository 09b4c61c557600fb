/*
 * template_arm.c — a minimal, complete grasp arm driver: start here for your own robot.
 *
 * It drives a simulated planar arm of three revolute joints about the vertical (shoulder,
 * elbow, wrist; links 0.35 m, 0.30 m, 0.10 m) mounted 0.80 m above the base frame, with the
 * tool looking down: tool z (approach) = −base z, so the hand approaches from above. Replace
 * the kinematics and the joint I/O with your robot's.
 *
 * What a driver must do (see grasp/plugin.h for the full contract):
 *   - include only <grasp/plugin.h>, never link libgrasp;
 *   - export grasp_arm_plugin_v1(host_abi_major, host_api_minor) returning a static table,
 *     or NULL when host_abi_major is not GRASP_PLUGIN_ABI_VERSION;
 *   - return GRASP_PLUGIN_OK or a GRASP_PLUGIN_E_* code from every entry, and explain failures
 *     through last_error(handle) (last_error(NULL) for a failed open);
 *   - never let a crash, exit or (in C++) an exception escape.
 * The host serialises calls per handle, so per-handle state needs no lock.
 *
 * This driver leaves `ik` NULL: grasp then solves IK numerically over `fk` (damped least
 * squares with restarts). Provide your own ik when you have an analytic or faster solver.
 *
 * Build: the five-line CMakeLists.txt beside this file. Check: grasp-plugin-check
 * ./libgrasp_template_arm.so. Use: grasp_arm_open("/path/libgrasp_template_arm.so", "{}", &arm).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grasp/plugin.h"

#define DOF 3

static const double kLink[DOF] = {0.35, 0.30, 0.10}; /* metres */
static const double kLower[DOF] = {-2.5, -2.5, -3.0}; /* radians */
static const double kUpper[DOF] = {2.5, 2.5, 3.0};
static const double kHeight = 0.80; /* shoulder above the base frame, metres */

typedef struct {
  double q[DOF]; /* joint state (a real driver reads encoders) */
  int teach;     /* 1 while an operator moves the arm by hand */
  char error[256];
} template_arm;

/* The last failed open's message. A multi-threaded host may open arms on several threads:
 * make this thread-local (C11 _Thread_local) in a real driver. */
static char open_error[256] = "";

static int fail(template_arm *arm, int code, const char *message) {
  snprintf(arm->error, sizeof arm->error, "template_arm: %s", message);
  return code;
}

/* A configuration is a JSON object; this template has no settings, so it only checks that
 * the text looks like one (a real driver parses it). */
static int looks_like_json_object(const char *text) {
  size_t n = strlen(text);
  while (n > 0 && (text[n - 1] == ' ' || text[n - 1] == '\n' || text[n - 1] == '\t')) --n;
  while (*text == ' ' || *text == '\n' || *text == '\t') ++text, --n;
  return n >= 2 && text[0] == '{' && text[n - 1] == '}';
}

static int arm_open(const char *config_json, void **out_handle) {
  template_arm *arm;
  if (!looks_like_json_object(config_json)) {
    snprintf(open_error, sizeof open_error, "template_arm: the configuration must be a JSON object");
    return GRASP_PLUGIN_E_INVALID_ARGUMENT;
  }
  arm = (template_arm *)calloc(1, sizeof *arm);
  if (arm == NULL) {
    snprintf(open_error, sizeof open_error, "template_arm: out of memory");
    return GRASP_PLUGIN_E_FAILED;
  }
  *out_handle = arm; /* joints start at 0, within the limits; teach mode off */
  return GRASP_PLUGIN_OK;
}

static void arm_close(void *handle) { free(handle); }

static const char *arm_last_error(void *handle) {
  return handle ? ((template_arm *)handle)->error : open_error;
}

static void identity(double *m) {
  int i;
  for (i = 0; i < 16; ++i) m[i] = (i % 5 == 0) ? 1.0 : 0.0;
}

static int arm_describe(void *handle, grasp_plugin_arm_info *info) {
  grasp_plugin_arm_info full;
  size_t size = info->struct_size < sizeof full ? info->struct_size : sizeof full;
  int i;
  (void)handle;
  memset(&full, 0, sizeof full);
  full.dof = DOF;
  for (i = 0; i < DOF; ++i) {
    full.lower[i] = kLower[i];
    full.upper[i] = kUpper[i];
  }
  identity(full.base);
  full.base[11] = kHeight;
  identity(full.tool); /* tool = rotation by π about x: z down, y mirrored */
  full.tool[5] = -1.0;
  full.tool[10] = -1.0;
  /* Write only what fits in the host's struct_size, and leave struct_size alone. */
  if (size > sizeof(uint32_t))
    memcpy((char *)info + sizeof(uint32_t), (const char *)&full + sizeof(uint32_t), size - sizeof(uint32_t));
  return GRASP_PLUGIN_OK;
}

/* Tool pose = Tz(height) · Rz(q1) Tx(l1) · Rz(q2) Tx(l2) · Rz(q3) Tx(l3) · Rx(π). */
static int arm_fk(void *handle, const double *q, double *pose) {
  double a = 0.0, x = 0.0, y = 0.0, c, s;
  int i;
  (void)handle;
  for (i = 0; i < DOF; ++i) {
    a += q[i];
    x += kLink[i] * cos(a);
    y += kLink[i] * sin(a);
  }
  c = cos(a);
  s = sin(a);
  /* Rz(a) · Rx(π) = [c, s, 0; s, -c, 0; 0, 0, -1] */
  pose[0] = c;   pose[1] = s;    pose[2] = 0.0;   pose[3] = x;
  pose[4] = s;   pose[5] = -c;   pose[6] = 0.0;   pose[7] = y;
  pose[8] = 0.0; pose[9] = 0.0;  pose[10] = -1.0; pose[11] = kHeight;
  pose[12] = 0.0; pose[13] = 0.0; pose[14] = 0.0; pose[15] = 1.0;
  return GRASP_PLUGIN_OK;
}

static int arm_read_joints(void *handle, double *out_q) {
  memcpy(out_q, ((template_arm *)handle)->q, sizeof(double) * DOF);
  return GRASP_PLUGIN_OK;
}

static int check_limits(template_arm *arm, const double *q) {
  int i;
  char message[128];
  for (i = 0; i < DOF; ++i)
    if (!(q[i] >= kLower[i] && q[i] <= kUpper[i])) {
      snprintf(message, sizeof message, "joint %d = %g is outside [%g, %g]", i, q[i], kLower[i], kUpper[i]);
      return fail(arm, GRASP_PLUGIN_E_INVALID_ARGUMENT, message);
    }
  return GRASP_PLUGIN_OK;
}

static int arm_move_to(void *handle, const double *q) {
  template_arm *arm = (template_arm *)handle;
  int rc;
  if (arm->teach) return fail(arm, GRASP_PLUGIN_E_STATE, "in teach mode: an operator is moving the arm");
  rc = check_limits(arm, q);
  if (rc != GRASP_PLUGIN_OK) return rc;
  /* A real driver commands the motion here and returns when it is finished. */
  memcpy(arm->q, q, sizeof(double) * DOF);
  return GRASP_PLUGIN_OK;
}

static int arm_set_teach(void *handle, int on) {
  ((template_arm *)handle)->teach = on != 0; /* a real driver switches gravity compensation */
  return GRASP_PLUGIN_OK;
}

static int arm_teach_set_joints(void *handle, const double *q) {
  template_arm *arm = (template_arm *)handle;
  int rc;
  if (!arm->teach) return fail(arm, GRASP_PLUGIN_E_STATE, "teach_set_joints needs teach mode");
  rc = check_limits(arm, q);
  if (rc != GRASP_PLUGIN_OK) return rc;
  memcpy(arm->q, q, sizeof(double) * DOF);
  return GRASP_PLUGIN_OK;
}

/* The names your robot's controller and URDF use (sensor_msgs/JointState.name in ROS). */
static const char *arm_joint_name(void *handle, uint32_t index) {
  static const char *const names[DOF] = {"shoulder", "elbow", "wrist"};
  (void)handle;
  return index < DOF ? names[index] : NULL;
}

static const grasp_arm_plugin_api table = {
    {(uint32_t)sizeof(grasp_arm_plugin_api), GRASP_PLUGIN_ABI_VERSION, GRASP_PLUGIN_API_MINOR, 0,
     "template_arm", "1.0.0"},
    arm_open,
    arm_close,
    arm_last_error,
    arm_describe,
    arm_fk,
    arm_read_joints,
    arm_move_to,
    arm_set_teach,
    NULL, /* ik: the host's numeric solver */
    arm_teach_set_joints, /* simulated arms only; a hardware driver leaves it NULL */
    arm_joint_name,       /* API minor 2; NULL: the host names them joint_1 .. joint_3 */
};

GRASP_PLUGIN_EXPORT const grasp_arm_plugin_api *grasp_arm_plugin_v1(uint32_t host_abi_major,
                                                                   uint32_t host_api_minor);
GRASP_PLUGIN_EXPORT const grasp_arm_plugin_api *grasp_arm_plugin_v1(uint32_t host_abi_major,
                                                                   uint32_t host_api_minor) {
  (void)host_api_minor; /* any minor: the host reads only what the table's header announces */
  return host_abi_major == GRASP_PLUGIN_ABI_VERSION ? &table : NULL;
}
