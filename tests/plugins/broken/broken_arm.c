/* An arm driver with one deliberate defect, chosen by a -DDEFECT_* definition (none: a correct
 * planar 3R arm, rotating about the base z axis, links 0.3 m). The host must refuse each defect
 * with the right status and a message that says why, and never crash. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "grasp/plugin.h"
#include "misbehave.h"

typedef struct {
  double q[3];
  char error[128];
} arm;

static char open_error[128] = "";

static arm the_arm;

static int arm_open(const char *config, void **out) {
  (void)config;
#if defined(DEFECT_OPEN_FAILS)
  (void)out;
  strcpy(open_error, "broken_arm: bad config: no such robot");
  return GRASP_PLUGIN_E_INVALID_ARGUMENT;
#elif defined(DEFECT_NULL_HANDLE)
  *out = NULL;
  return GRASP_PLUGIN_OK;
#else
  memset(&the_arm, 0, sizeof the_arm);
  *out = &the_arm;
  return GRASP_PLUGIN_OK;
#endif
}

static void arm_close(void *h) { (void)h; }

static const char *arm_last_error(void *h) {
#if defined(DEFECT_NULL_ERROR)
  (void)h;
  return NULL;
#else
  return h ? ((arm *)h)->error : open_error;
#endif
}

static int arm_describe(void *h, grasp_plugin_arm_info *info) {
  int i;
  (void)h;
#if defined(DEFECT_BAD_DOF)
  info->dof = 0;
#else
  info->dof = 3;
#endif
  for (i = 0; i < 3; ++i) {
    info->lower[i] = -2.0;
    info->upper[i] = 2.0;
  }
#if defined(DEFECT_NAN_LIMITS)
  info->upper[1] = NAN;
#endif
  for (i = 0; i < 16; ++i) info->base[i] = info->tool[i] = (i % 5 == 0) ? 1.0 : 0.0;
  return GRASP_PLUGIN_OK;
}



static int arm_fk(void *h, const double *q, double *pose) {
  double a = q[0] + q[1] + q[2];
  int i;
  MISBEHAVE();
#if defined(DEFECT_FLAKY_FK)
  /* Every third call fails, as a driver losing its connection now and then would. */
  static int calls;
  if (++calls % 3 == 0) {
    strcpy(((arm *)h)->error, "broken_arm: encoder read timed out");
    return GRASP_PLUGIN_E_FAILED;
  }
#endif
#if defined(DEFECT_NULL_ERROR)
  (void)h;
  (void)pose;
  (void)a;
  (void)i;
  return GRASP_PLUGIN_E_FAILED;
#else
  (void)h;
  for (i = 0; i < 16; ++i) pose[i] = 0.0;
  pose[0] = cos(a);
  pose[1] = -sin(a);
  pose[4] = sin(a);
  pose[5] = cos(a);
  pose[10] = 1.0;
  pose[15] = 1.0;
  pose[3] = 0.3 * (cos(q[0]) + cos(q[0] + q[1]) + cos(a));
  pose[7] = 0.3 * (sin(q[0]) + sin(q[0] + q[1]) + sin(a));
#if defined(DEFECT_NAN_FK)
  pose[3] = NAN;
#endif
  return GRASP_PLUGIN_OK;
#endif
}

static int arm_read(void *h, double *q) {
  memcpy(q, ((arm *)h)->q, sizeof ((arm *)h)->q);
#if defined(DEFECT_NAN_JOINTS)
  q[1] = NAN;
#endif
  return GRASP_PLUGIN_OK;
}

static int arm_move(void *h, const double *q) {
  memcpy(((arm *)h)->q, q, sizeof ((arm *)h)->q);
  return GRASP_PLUGIN_OK;
}

static int arm_teach(void *h, int on) {
  (void)h;
  (void)on;
  return GRASP_PLUGIN_OK;
}

#if defined(DEFECT_BAD_IK_LIMITS) || defined(DEFECT_WRONG_IK)
static int arm_ik(void *h, const double *pose, const double *seed, double *q) {
  (void)h;
  (void)pose;
  (void)seed;
#if defined(DEFECT_BAD_IK_LIMITS)
  q[0] = 5.0; /* outside [-2, 2] */
#else
  q[0] = 0.5; /* in the limits, but not a solution */
#endif
  q[1] = 0.0;
  q[2] = 0.0;
  return GRASP_PLUGIN_OK;
}
#define IK_ENTRY arm_ik
#else
#define IK_ENTRY NULL
#endif

/* Joint names (API minor 2): "shoulder", "elbow", "wrist", or the defect's. */
static const char *arm_joint_name(void *h, uint32_t index) {
  static const char *const names[3] = {"shoulder",
#if defined(DEFECT_DUPLICATE_JOINT_NAMES)
                                       "shoulder",
#elif defined(DEFECT_SPACE_IN_JOINT_NAME)
                                       "left elbow",
#elif defined(DEFECT_NULL_JOINT_NAME)
                                       NULL,
#else
                                       "elbow",
#endif
                                       "wrist"};
  (void)h;
  return index < 3 ? names[index] : NULL;
}

#if defined(DEFECT_NULL_FK)
#define FK_ENTRY NULL
#else
#define FK_ENTRY arm_fk
#endif

#if defined(DEFECT_SMALL_TABLE)
#define TABLE_SIZE 40u
#elif defined(DEFECT_API_MINOR_1)
/* Not a defect: a driver built before API minor 2 (its table ends after teach_set_joints). */
#define TABLE_SIZE ((uint32_t)offsetof(grasp_arm_plugin_api, joint_name))
#else
#define TABLE_SIZE ((uint32_t)sizeof(grasp_arm_plugin_api))
#endif
#if defined(DEFECT_API_MINOR_1)
#define TABLE_MINOR 1u
#else
#define TABLE_MINOR GRASP_PLUGIN_API_MINOR
#endif

#if defined(DEFECT_ABI_MAJOR)
#define TABLE_ABI 2u
#else
#define TABLE_ABI GRASP_PLUGIN_ABI_VERSION
#endif

#if defined(DEFECT_NO_NAME)
#define TABLE_NAME ""
#else
#define TABLE_NAME "broken_arm"
#endif

static const grasp_arm_plugin_api table = {
    {TABLE_SIZE, TABLE_ABI, TABLE_MINOR, 0, TABLE_NAME, "0.0.1"},
    arm_open, arm_close, arm_last_error, arm_describe, FK_ENTRY, arm_read, arm_move, arm_teach,
    IK_ENTRY, NULL, arm_joint_name};

#if defined(DEFECT_NO_SYMBOL)
GRASP_PLUGIN_EXPORT const grasp_arm_plugin_api *grasp_arm_plugin_v2(uint32_t abi, uint32_t minor);
GRASP_PLUGIN_EXPORT const grasp_arm_plugin_api *grasp_arm_plugin_v2(uint32_t abi, uint32_t minor) {
#else
GRASP_PLUGIN_EXPORT const grasp_arm_plugin_api *grasp_arm_plugin_v1(uint32_t abi, uint32_t minor);
GRASP_PLUGIN_EXPORT const grasp_arm_plugin_api *grasp_arm_plugin_v1(uint32_t abi, uint32_t minor) {
#endif
  (void)abi;
  (void)minor;
#if defined(DEFECT_NULL_TABLE)
  return abi == 0xffffffffu ? &table : NULL; /* never for a real host */
#else
  return &table;
#endif
}
