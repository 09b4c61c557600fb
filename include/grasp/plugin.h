/*
 * grasp driver plugins — the ABI a camera or arm driver implements.
 *
 * A driver is a shared object that grasp loads with dlopen(RTLD_LOCAL). It includes only this
 * header (C99, no other grasp header), never links libgrasp, and exports one entry symbol per
 * kind of device it drives:
 *
 *   const grasp_camera_plugin_api *grasp_camera_plugin_v1(uint32_t host_abi_major,
 *                                                         uint32_t host_api_minor);
 *   const grasp_arm_plugin_api *grasp_arm_plugin_v1(uint32_t host_abi_major,
 *                                                   uint32_t host_api_minor);
 *
 * Version negotiation (after OpenCV's videoio plugins): the host passes the plugin ABI major and
 * API minor it was compiled with (GRASP_PLUGIN_ABI_VERSION, GRASP_PLUGIN_API_MINOR). The driver
 * returns NULL when it cannot serve that ABI major, otherwise a pointer to a static, immutable
 * table whose header states the table's struct_size, the ABI major and the API minor the driver
 * implements. The host refuses a NULL table, a different ABI major, a struct_size smaller than
 * the first version's, or a NULL mandatory entry, and calls an entry appended in a later API
 * minor only when both the table's api_minor and its struct_size say it is there.
 *
 * Conventions (every entry of both tables)
 * -----------------------------------------
 * Units     metres, radians, seconds. Poses are 4x4 row-major double[16], last row 0 0 0 1.
 * Frames    base frame z up (ROS REP 103). An arm's tool frame: z = approach direction (palm
 *           towards the object), y = finger closing direction, x = y × z. Each arm driver maps
 *           its flange to this tool frame.
 * Status    every fallible entry returns GRASP_PLUGIN_OK (0) or a negative GRASP_PLUGIN_E_*
 *           code, and then last_error(handle) explains the failure in one line. The host turns
 *           the code into its own status (GRASP_PLUGIN_E_FAILED → GRASP_E_PLUGIN, ...).
 * Handles   open() creates a driver-owned handle; close() releases it (NULL is a no-op). The
 *           host never calls two entries on the same handle at once (it serialises them), so a
 *           driver needs no locking of its own for per-handle state; different handles may be
 *           used from different threads at the same time.
 * Memory    pointers a driver hands out (names, frames, error strings) are owned by the driver
 *           and stay valid until the call each entry names. The host copies what it keeps.
 * Structs   structs the host passes in for filling start with uint32_t struct_size (set by the
 *           host). A driver writes only the fields that lie entirely within struct_size and
 *           never changes struct_size; fields are only ever appended.
 * Threads   the entry symbol may be called from any thread, more than once; it must return the
 *           same table each time. No C++ exception, abort or exit may leave a driver.
 */
#ifndef GRASP_PLUGIN_H
#define GRASP_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Marks the entry symbols a driver exports (build drivers with hidden visibility). */
#if defined(_WIN32)
#define GRASP_PLUGIN_EXPORT __declspec(dllexport)
#elif defined(__GNUC__) || defined(__clang__)
#define GRASP_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define GRASP_PLUGIN_EXPORT
#endif

/* The plugin ABI this header describes. The ABI major changes only when an existing driver
 * would break; the API minor grows each time entries or struct fields are appended. */
#define GRASP_PLUGIN_ABI_VERSION 1
#define GRASP_PLUGIN_API_MINOR 2

/* Names of the entry symbols, for dlsym(). */
#define GRASP_CAMERA_PLUGIN_ENTRY "grasp_camera_plugin_v1"
#define GRASP_ARM_PLUGIN_ENTRY "grasp_arm_plugin_v1"

/* Status codes a driver returns. */
#define GRASP_PLUGIN_OK 0
/* The device or driver failed (host: GRASP_E_PLUGIN). */
#define GRASP_PLUGIN_E_FAILED (-1)
/* A bad configuration or argument, e.g. joints outside the limits (GRASP_E_INVALID_ARGUMENT). */
#define GRASP_PLUGIN_E_INVALID_ARGUMENT (-2)
/* ik: no solution within the joint limits reaches the pose (GRASP_E_UNREACHABLE). */
#define GRASP_PLUGIN_E_UNREACHABLE (-3)
/* A file could not be read or the device could not be reached (GRASP_E_IO). */
#define GRASP_PLUGIN_E_IO (-4)
/* The request is valid but not possible in the current state, e.g. move_to while in teach
 * mode, or capture after the last recorded frame (GRASP_E_PLUGIN). */
#define GRASP_PLUGIN_E_STATE (-5)

/* Largest number of joints an arm driver may have. */
#define GRASP_PLUGIN_MAX_DOF 16

/* Longest joint name an arm driver may give (joint_name), in bytes, terminating NUL included. */
#define GRASP_PLUGIN_MAX_JOINT_NAME 256

/* Largest width or height of a frame the host accepts (GRASP_MAX_FRAME_SIDE of grasp.h). A
 * driver reading recorded files should refuse a larger claim before allocating for it. */
#define GRASP_PLUGIN_MAX_FRAME_SIDE 8192

/* How the points of a frame are expressed (same values as grasp.h's GRASP_COORDS_*). */
#define GRASP_PLUGIN_COORDS_BASE 0   /* base frame, z up: the camera knows its extrinsics */
#define GRASP_PLUGIN_COORDS_SENSOR 1 /* camera frame; "up" unknown */

/* The header every table starts with. */
typedef struct grasp_plugin_header {
  uint32_t struct_size; /* sizeof the whole table as the driver was compiled (>= the first
                           version's size) */
  uint32_t abi_major;   /* GRASP_PLUGIN_ABI_VERSION the driver was built with */
  uint32_t api_minor;   /* GRASP_PLUGIN_API_MINOR the driver was built with */
  uint32_t reserved;    /* 0 */
  const char *name;     /* short driver name, e.g. "arm_dh"; static storage, non-empty */
  const char *version;  /* driver release, e.g. "1.2.0"; static storage, non-empty */
} grasp_plugin_header;

/* ------------------------------------------------------------------------------------------ */
/* Cameras                                                                                    */
/* ------------------------------------------------------------------------------------------ */

/* What a camera delivers. Filled by describe(); the host zeroes it and sets struct_size. */
typedef struct grasp_plugin_camera_info {
  uint32_t struct_size;
  uint32_t width;          /* pixels per row of every captured frame, >= 1 */
  uint32_t height;         /* rows, >= 1 */
  uint32_t coords;         /* GRASP_PLUGIN_COORDS_* of captured frames */
  uint32_t has_intrinsics; /* 1 when fx, fy, cx, cy are known */
  uint32_t has_extrinsics; /* 1 when extrinsics is known (then coords is BASE) */
  double fx, fy, cx, cy;   /* pinhole intrinsics, pixels (optical frame: x right, y down) */
  double extrinsics[16];   /* camera-to-base pose (maps camera points into the base frame) */
} grasp_plugin_camera_info;

/* One organized frame (same layout as grasp.h's grasp_frame, plus a timestamp): width x height
 * pixels, one xyz float triple per pixel in metres, NaN where nothing was measured; optional
 * 8-bit RGB. Filled by capture(); the host zeroes it and sets struct_size. The buffers belong to
 * the driver and stay valid until the next capture() or close() on the same handle. */
typedef struct grasp_plugin_frame {
  uint32_t struct_size;
  uint32_t width, height; /* must equal describe()'s */
  uint32_t coords;        /* GRASP_PLUGIN_COORDS_* */
  const float *xyz;       /* required */
  size_t xyz_stride;      /* bytes per row, >= width * 12; 0 means packed */
  const uint8_t *rgb;     /* optional (NULL) */
  size_t rgb_stride;      /* bytes per row, >= width * 3; 0 means packed */
  double timestamp;       /* seconds, driver's clock (0 when unknown) */
  uint64_t sequence;      /* frame counter, 0 for the first frame after open */
} grasp_plugin_frame;

typedef struct grasp_camera_plugin_api {
  grasp_plugin_header header;

  /* ---- API minor 1: all entries mandatory (non-NULL) ---- */

  /* Open a camera. config_json: the driver's configuration as a JSON text (never NULL; "{}"
   * for defaults). On success *out_handle receives a handle (non-NULL). On failure *out_handle
   * is untouched and last_error(NULL), called next on the same thread, explains why. */
  int (*open)(const char *config_json, void **out_handle);
  /* Release a handle and every buffer it handed out. NULL is a no-op. */
  void (*close)(void *handle);
  /* One line explaining the last failure on `handle` (NULL: the last failed open on the
   * calling thread). Never NULL; valid until the next call on the same handle (or thread). */
  const char *(*last_error)(void *handle);
  /* Describe the frames this camera delivers. */
  int (*describe)(void *handle, grasp_plugin_camera_info *info);
  /* Capture the next frame into *frame (buffers valid until the next capture or close). */
  int (*capture)(void *handle, grasp_plugin_frame *frame);
} grasp_camera_plugin_api;

/* The entry symbol of a camera driver (see the top of this file). */
typedef const grasp_camera_plugin_api *(*grasp_camera_plugin_entry_fn)(uint32_t host_abi_major,
                                                                        uint32_t host_api_minor);

/* ------------------------------------------------------------------------------------------ */
/* Arms                                                                                       */
/* ------------------------------------------------------------------------------------------ */

/* Kinematic description. Filled by describe(); the host zeroes it and sets struct_size. */
typedef struct grasp_plugin_arm_info {
  uint32_t struct_size;
  uint32_t dof;                              /* 1..GRASP_PLUGIN_MAX_DOF */
  double lower[GRASP_PLUGIN_MAX_DOF];        /* joint limits, radians (prismatic: metres), */
  double upper[GRASP_PLUGIN_MAX_DOF];        /* lower[i] < upper[i], first dof entries used */
  double base[16];                           /* arm base (kinematic frame 0) in the base frame */
  double tool[16];                           /* tool frame relative to the flange */
} grasp_plugin_arm_info;

typedef struct grasp_arm_plugin_api {
  grasp_plugin_header header;

  /* ---- API minor 1: mandatory entries ---- */

  /* Open an arm (see the camera's open for config_json, out_handle and errors). The joint
   * state starts at a configuration within the limits; teach mode starts off. */
  int (*open)(const char *config_json, void **out_handle);
  /* Release a handle. NULL is a no-op. */
  void (*close)(void *handle);
  /* As for cameras. */
  const char *(*last_error)(void *handle);
  /* Describe the arm. */
  int (*describe)(void *handle, grasp_plugin_arm_info *info);
  /* Forward kinematics: the tool pose in the base frame (base, chain and tool offset) for
   * joints q[0..dof). It must not depend on the joint state; q may lie outside the limits. */
  int (*fk)(void *handle, const double *q, double *out_pose);
  /* Current joints (dof values). In teach mode: where the operator has moved the arm. */
  int (*read_joints)(void *handle, double *out_q);
  /* Move to joints q (dof values, within the limits; else GRASP_PLUGIN_E_INVALID_ARGUMENT).
   * Returns when the motion is finished. GRASP_PLUGIN_E_STATE in teach mode. */
  int (*move_to)(void *handle, const double *q);
  /* Teach mode on (nonzero) or off (0): in teach mode the arm is moved by an operator (as in
   * gravity-compensation mode) and read_joints reports where it was moved. */
  int (*set_teach)(void *handle, int on);

  /* ---- API minor 1: optional entries (NULL when not provided) ---- */

  /* Inverse kinematics: joints within the limits whose fk is `pose`, preferring the solution
   * nearest `seed` (dof values, never NULL). GRASP_PLUGIN_E_UNREACHABLE when none is found.
   * NULL: the host solves numerically over fk (damped least squares, several seeds). */
  int (*ik)(void *handle, const double *pose, const double *seed, double *out_q);
  /* Teach mode only: set the joints from outside, as an operator moving the arm would (for
   * simulated arms, fed from a simulator or a recording). A hardware driver reads its encoders
   * instead and leaves this NULL. GRASP_PLUGIN_E_STATE outside teach mode. */
  int (*teach_set_joints)(void *handle, const double *q);

  /* ---- API minor 2: optional entries (NULL when not provided) ---- */

  /* The name of joint `index` (0 <= index < dof) as the arm's own description calls it (a
   * URDF's <joint name>, a controller's joint), which the host reports to its callers (e.g.
   * sensor_msgs/JointState.name). A NUL-terminated text of 1..GRASP_PLUGIN_MAX_JOINT_NAME-1
   * printable ASCII characters other than space (0x21..0x7e), different from every other
   * joint's name; owned by the driver, valid until close(). NULL for an index out of range.
   * The host reads all names once, right after describe() at open, and refuses the driver
   * (GRASP_E_PLUGIN, naming the joint) when one breaks these rules.
   * NULL entry (or a driver built before API minor 2): the host names the joints
   * "joint_1" .. "joint_<dof>". */
  const char *(*joint_name)(void *handle, uint32_t index);
} grasp_arm_plugin_api;

/* The entry symbol of an arm driver (see the top of this file). */
typedef const grasp_arm_plugin_api *(*grasp_arm_plugin_entry_fn)(uint32_t host_abi_major,
                                                                  uint32_t host_api_minor);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* GRASP_PLUGIN_H */
