/*
 * grasp — how to approach an unknown object to grasp it, learned from human demonstrations.
 *
 * This is the library's stable C ABI (C99). It implements Balaguer & Carpin's three-layer
 * learner ("A learning method to determine how to approach an unknown object to be grasped"):
 * from one organized point cloud of an object on a table and a grasp point p_g, it removes the
 * table and outliers, classifies the object (one-against-one polynomial SVM on a grid feature),
 * estimates its rotation about the vertical, and returns the hand orientation of the nearest
 * human-demonstrated grasp — and joint angles, when an arm is attached.
 *
 * Conventions (valid for every function in this header)
 * ------------------------------------------------------
 * Units        metres, radians, seconds (durations in results: nanoseconds, as uint64_t).
 * Frames       right-handed. The base frame has z up (normal to the support surface), x forward,
 *              y left (ROS REP 103). Rotations are 3x3 row-major double[9]; poses are 4x4
 *              row-major double[16] with the last row 0 0 0 1.
 * Tool frame   z = approach direction (from the palm towards the object), y = finger closing
 *              direction, x = y × z, so that (x, y, z) is right-handed.
 * Status       every fallible function returns int: GRASP_OK (0) or one of the negative
 *              GRASP_E_* codes below. On error, out-parameters are left untouched and
 *              grasp_error_message() describes the failure on the calling thread.
 * Ownership    `T **out` parameters hand ownership to the caller, who releases the object with
 *              the matching grasp_*_destroy(). Destroy functions accept NULL and return void.
 *              Pointers returned as "borrowed" state how long they stay valid.
 * Structs      options and description structs start with `uint32_t struct_size`. Initialise
 *              them with the *_INIT macro or the grasp_*_init() function; fields are only ever
 *              appended, and the library accepts every older struct_size, using defaults for the
 *              fields an older caller does not know. A struct_size larger than this library knows
 *              (a caller compiled against a newer header) is refused with GRASP_E_VERSION.
 * Exceptions   no C++ exception, abort or exit crosses this boundary.
 * Threads      every function may be called from any thread. Objects are not internally locked:
 *              a handle may be used by several threads at once only where its section says so.
 * Limits       every size the library accepts is bounded, and exceeding a bound is refused up
 *              front with a status and a message naming the limit — never an allocation failure
 *              deep inside: GRASP_MAX_FRAME_SIDE pixels per frame side (GRASP_E_INVALID_ARGUMENT;
 *              from a driver GRASP_E_PLUGIN; in a file GRASP_E_CORRUPT), GRASP_MAX_CLASSES,
 *              GRASP_MAX_VIEWS and GRASP_MAX_DEMONSTRATIONS per dataset, GRASP_MAX_NAME_LENGTH
 *              bytes per class name, GRASP_MAX_MODEL_BYTES per model (training refuses a dataset
 *              whose model could exceed it; loading refuses a larger file), GRASP_MAX_DOF joints,
 *              GRASP_MAX_CONFIG_LENGTH bytes of driver configuration. GRASP_E_NO_MEMORY remains
 *              possible within the limits when the machine itself runs out of memory.
 *
 * Linking: `pkg-config --cflags --libs grasp`, CMake `find_package(grasp CONFIG)` then
 * `target_link_libraries(app grasp::grasp)`, or dlopen("libgrasp.so.1") and dlsym().
 */
#ifndef GRASP_GRASP_H
#define GRASP_GRASP_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The one export macro. Everything not marked GRASP_API is hidden inside the library. */
#if defined(_WIN32)
#if defined(GRASP_BUILDING_LIBRARY)
#define GRASP_API __declspec(dllexport)
#else
#define GRASP_API __declspec(dllimport)
#endif
#elif defined(__GNUC__) || defined(__clang__)
#define GRASP_API __attribute__((visibility("default")))
#else
#define GRASP_API
#endif

/* ------------------------------------------------------------------------------------------ */
/* Versions                                                                                   */
/* ------------------------------------------------------------------------------------------ */

/* Release version of this header. */
#define GRASP_VERSION_MAJOR 0
#define GRASP_VERSION_MINOR 1
#define GRASP_VERSION_PATCH 0

/* ABI major: changes only when a binary built against an older header could break. It is the
 * number in the SONAME (libgrasp.so.1). */
#define GRASP_ABI_VERSION 1

/* API minor: grows by one each time functions or struct fields are appended. A library accepts
 * callers compiled with an API minor up to its own.
 *   2: grasp_sim_teacher_options.cone_share appended; grasp_sim_builtin_info's reserved field
 *      became `symmetry` (same layout).
 *   3: layer 3's fit check: grasp_orient_options.hand_* and fit_candidates, and
 *      grasp_orient_result.fit_tried, fits, fit_width and fit_shift appended.
 *   4: grasp_orient_result.fit_yaw appended (the fit check turns a demonstration when none
 *      fits as shown).
 *   5: the smallest object (grasp_preprocess_options.min_object_height, min_object_pixels)
 *      and truncation by the image border (grasp_preprocess_result and grasp_orient_result
 *      .truncated, border_fraction) appended; isolated drivers (grasp_driver_options,
 *      grasp_camera_open_v2, grasp_arm_open_v2; grasp_camera_info and grasp_arm_info
 *      .isolated, driver_pid).
 *   6: the camera a frame was taken with (grasp_camera_geometry, grasp_measure_camera), the
 *      camera a dataset and a model were made for (grasp_dataset_set_camera,
 *      grasp_dataset_get_camera, grasp_ctx_training_camera); sim.h's
 *      grasp_sim_camera_like.
 *   7: sim.h's active-stereo noise model (grasp_sim_noise.model, disparity_step, depth_unit,
 *      dark_dropout, dark_threshold appended; grasp_sim_noise_preset) and the camera preset
 *      "realsense_d435"; class probabilities (grasp_orient_result.class_probability,
 *      most_probable_class; grasp_orient_options.min_class_probability and the status
 *      GRASP_E_UNKNOWN_OBJECT; model file format 5).
 *   8: sim.h's grasp_sim_teacher_options.yaw_margin appended (demonstrations that hold with
 *      the object turned a few degrees) and GRASP_SIM_EXECUTE_STANDOFF;
 *      grasp_sim_dataset_options.threads (and a reserved field) appended; grasp_sim_scene_object_mesh
 *      and grasp_sim_scene_table (what the physics library, grasp/physics.h, builds from).
 *   9: sim.h's object masses (grasp_sim_object_set_mass, grasp_sim_object_mass,
 *      grasp_sim_scene_object_mass), free object poses (grasp_sim_scene_set_object_pose) and
 *      the teacher's demonstration filter (grasp_sim_demo_filter_fn;
 *      grasp_sim_teacher_options and grasp_sim_dataset_options .demo_filter and
 *      .demo_filter_user_data appended).
 *  10: grasp_arm_joint_name (arm drivers of plugin API minor 2 name their joints).
 *  11: sim.h's folders of meshes (grasp_sim_mesh_folder_open, _close, _count, _name, _load).
 *  12: eval.h, the paper's experiments in the simulator (grasp_eval_runner_*, the experiments
 *      and their results documents, grasp_eval_symmetry_order, _rotation_error_deg,
 *      _within_step; real captures: grasp_eval_labelled_captures, _capture_point,
 *      _real_captures); grasp_camera_mismatch.
 *  13: sim.h's grasp check knows the object's weight (rule 7: GRASP_SIM_GRASP_TOO_HEAVY,
 *      _TURNS; grasp_sim_hand.grip_force, pad_friction, lift_accel and grasp_sim_grasp_result's
 *      mass, centre_of_mass, load_share, torque, torque_capacity appended; the shared facts
 *      GRASP_SIM_GRIP_FORCE, _PAD_FRICTION, _LIFT_ACCEL, _ASSUMED_DENSITY, _GRAVITY).
 *  14: training that leaves out the views whose object is not found
 *      (grasp_train_options.skip_unusable_views and a reserved field appended;
 *      grasp_model_info.skipped_views, skipped_demonstrations appended; grasp_ctx_skipped_view).
 *  15: isolation in clutter (grasp_preprocess_options.concavity_angle, normal_radius and a
 *      reserved field appended; GRASP_CLUTTER_CONCAVITY_ANGLE); layer 1's metric-size
 *      extension (grasp_train_options.size_weight appended); model file format 6 stores
 *      both, and grasp_model_info.concavity_angle, size_weight (appended) report them.
 *  16: the teacher's cheap checks before its demo_filter (grasp/sim.h:
 *      grasp_sim_teacher_options and grasp_sim_dataset_options .demo_filter_certain_load,
 *      .demo_filter_calls, a reserved field appended; GRASP_SIM_DEMO_FILTER_CERTAIN_LOAD).
 *  17: teaching sessions on a dataset folder (grasp_teach_open, _close, _add_view,
 *      _add_demonstration, _undo, _dataset, _view_demonstrations; GRASP_TEACH_UNDID_*), and
 *      grasp_dataset_save's refusal of a folder a session holds; layer 3's fit check at a
 *      pose a person placed (grasp_fit_check, grasp_fit_result).
 *  18: plans for the hand that executes them (grasp/eval.h: grasp_eval_plan,
 *      grasp_eval_plan_judge_fn, grasp_eval_runner_options.plan_judge appended;
 *      grasp_orient_result.fit_depth appended); grasp_sim_approach stops at the hand's
 *      first contact (palm, finger or table). */
#define GRASP_API_MINOR 18

/* The value to pass to grasp_ctx_create() as `api_version`: ABI major and API minor, encoded
 * as major * 1000 + minor. */
#define GRASP_API_VERSION (GRASP_ABI_VERSION * 1000 + GRASP_API_MINOR)

/* Release version of the loaded library, "MAJOR.MINOR.PATCH". Static storage, never NULL. */
GRASP_API const char *grasp_version(void);

/* ABI major of the loaded library (compare with GRASP_ABI_VERSION). */
GRASP_API uint32_t grasp_abi_version(void);

/* API version of the loaded library, encoded as GRASP_API_VERSION is. */
GRASP_API uint32_t grasp_api_version(void);

/* ------------------------------------------------------------------------------------------ */
/* Status codes and errors                                                                    */
/* ------------------------------------------------------------------------------------------ */

#define GRASP_OK 0
/* An argument is NULL, out of range, or inconsistent (e.g. a stride smaller than a row). */
#define GRASP_E_INVALID_ARGUMENT (-1)
/* The context has no trained model (grasp_train or grasp_model_load first). */
#define GRASP_E_NOT_TRAINED (-2)
/* Preprocessing left no object near the grasp point: no table, nothing within reach of it,
 * or what is there is too small to be an object (grasp_preprocess_options.min_object_*). A
 * caller should not grasp; the message says which. */
#define GRASP_E_NO_OBJECT (-3)
/* The arm cannot reach the requested pose within its joint limits. */
#define GRASP_E_UNREACHABLE (-4)
/* A file could not be opened, read, written or renamed. */
#define GRASP_E_IO (-5)
/* A file is truncated, fails its checksum, or holds an impossible value. */
#define GRASP_E_CORRUPT (-6)
/* Incompatible versions: a newer file format, struct, header or plugin than this library. */
#define GRASP_E_VERSION (-7)
/* A driver plugin could not be loaded or reported a failure. */
#define GRASP_E_PLUGIN (-8)
/* A progress callback asked to stop. */
#define GRASP_E_CANCELLED (-9)
/* Memory could not be allocated. */
#define GRASP_E_NO_MEMORY (-10)
/* A defect inside the library (an unexpected internal failure). Please report it. */
#define GRASP_E_INTERNAL (-11)
/* (API minor 7) grasp_orient with options->min_class_probability: the object is unlike every
 * trained class — its most probable class is less probable than that. Not a failure of the
 * call: the caller should not grasp it as any class (ask for a demonstration, or leave it).
 * The message names the most probable class and its probability; the result is untouched. */
#define GRASP_E_UNKNOWN_OBJECT (-12)

/* Symbolic name of a status code ("GRASP_E_IO", ...); "GRASP_E_UNKNOWN" for other values.
 * Static storage, never NULL. */
GRASP_API const char *grasp_status_name(int status);

/* One-line description of the last failure on the calling thread, naming the function and the
 * cause, e.g. "grasp_dataset_add_view: frame->xyz is NULL". Never NULL; "" when no call on this
 * thread has failed yet. The text stays valid until the next failing grasp_* call on the same
 * thread. A successful call does not clear it. */
GRASP_API const char *grasp_error_message(void);

/* ------------------------------------------------------------------------------------------ */
/* Frames                                                                                     */
/* ------------------------------------------------------------------------------------------ */

/* How a frame's coordinates are expressed. */
#define GRASP_COORDS_BASE 0   /* base frame: z is up (normal to the table). */
#define GRASP_COORDS_SENSOR 1 /* sensor frame, "up" unknown: the dominant plane is taken as the
                                 support surface and the up direction is estimated from it. */

/* One organized view: width x height pixels, one xyz triple per pixel (metres, float), NaN
 * where the sensor measured nothing; optionally an RGB colour image of the same size.
 * The frame only describes caller-owned memory: functions that keep a frame copy what they
 * need before returning.
 *
 * Pixel (u, v) (column u, row v) has its point at
 *   (const float *)((const char *)xyz + v * xyz_stride) + 3 * u
 * and its colour at rgb + v * rgb_stride + 3 * u. */
typedef struct grasp_frame {
  uint32_t struct_size; /* sizeof(grasp_frame) */
  uint32_t width;       /* pixels per row, 1..GRASP_MAX_FRAME_SIDE */
  uint32_t height;      /* rows, 1..GRASP_MAX_FRAME_SIDE */
  uint32_t coords;      /* GRASP_COORDS_BASE or GRASP_COORDS_SENSOR */
  const float *xyz;     /* required: width * 3 floats per row */
  size_t xyz_stride;    /* bytes from one row to the next; 0 means packed (width * 12) */
  const uint8_t *rgb;   /* optional (NULL): width * 3 bytes per row, R G B */
  size_t rgb_stride;    /* bytes from one row to the next; 0 means packed (width * 3) */
} grasp_frame;

/* Largest width or height accepted for a frame (a frame of 8192 x 8192 pixels holds 805 MB of
 * points). Larger sizes are GRASP_E_INVALID_ARGUMENT. */
#define GRASP_MAX_FRAME_SIDE 8192

#define GRASP_FRAME_INIT {sizeof(grasp_frame), 0, 0, GRASP_COORDS_BASE, NULL, 0, NULL, 0}

/* Set *frame to GRASP_FRAME_INIT for the given struct_size (pass sizeof(grasp_frame)).
 * Errors: GRASP_E_INVALID_ARGUMENT (frame NULL, struct_size too small),
 *         GRASP_E_VERSION (struct_size larger than this library knows). */
GRASP_API int grasp_frame_init(grasp_frame *frame, uint32_t struct_size);

/* Write a frame to an organized PCD file (v0.7, DATA binary, FIELDS x y z [rgb]), readable by
 * PCL and most point-cloud tools. With `mask` (width × height bytes, nonzero = keep), the other
 * pixels are written as NaN — e.g. the object mask of grasp_preprocess. Written atomically
 * (temporary file, fsync, rename).
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION, GRASP_E_IO. */
GRASP_API int grasp_frame_write_pcd(const grasp_frame *frame, const uint8_t *mask, const char *path);

/* ------------------------------------------------------------------------------------------ */
/* Context                                                                                    */
/* ------------------------------------------------------------------------------------------ */

/* A context holds one trained model and the options it was created with. It is the unit of
 * thread safety: once trained (or loaded), a context is read-only and may be used by any
 * number of threads at once for orienting; training replaces its model and must not overlap
 * any other call on the same context. */
typedef struct grasp_ctx grasp_ctx;

/* A camera or an arm driven by a plugin (include/grasp/plugin.h), opened with
 * grasp_camera_open / grasp_arm_open (section "Drivers"). Opaque; owned by the caller who
 * opened it. */
typedef struct grasp_camera grasp_camera;
typedef struct grasp_arm grasp_arm;

/* Severity of a log line passed to grasp_log_fn. */
#define GRASP_LOG_ERROR 0
#define GRASP_LOG_WARNING 1
#define GRASP_LOG_INFO 2
#define GRASP_LOG_DEBUG 3

/* Receives the library's log lines (one line, no trailing newline, valid only during the
 * call). It may be called from any thread that calls into the context; it must not call back
 * into the same context. */
typedef void (*grasp_log_fn)(int level, const char *message, void *user_data);

typedef struct grasp_ctx_options {
  uint32_t struct_size; /* sizeof(grasp_ctx_options) */
  uint32_t log_level;   /* lines up to this level reach log_fn; default GRASP_LOG_WARNING */
  uint64_t seed;        /* seed of every randomised step (RANSAC, cross-validation folds);
                           the same seed and inputs give the same results. Default 1. */
  grasp_log_fn log_fn;  /* NULL (default): log lines are dropped */
  void *log_user_data;  /* passed to log_fn */
} grasp_ctx_options;

#define GRASP_CTX_OPTIONS_INIT {sizeof(grasp_ctx_options), GRASP_LOG_WARNING, 1u, NULL, NULL}

/* Set *options to GRASP_CTX_OPTIONS_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION (see grasp_frame_init). */
GRASP_API int grasp_ctx_options_init(grasp_ctx_options *options, uint32_t struct_size);

/* Create an untrained context.
 *   out          receives the context; the caller owns it (grasp_ctx_destroy).
 *   api_version  pass GRASP_API_VERSION: the library refuses a different ABI major or a newer
 *                API minor than its own with GRASP_E_VERSION and a message naming both.
 *   options      NULL for defaults; copied, need not outlive the call.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION, GRASP_E_NO_MEMORY. */
GRASP_API int grasp_ctx_create(grasp_ctx **out, uint32_t api_version,
                               const grasp_ctx_options *options);

/* Release a context and everything it owns. NULL is a no-op. The context must not be in use
 * by another thread. Like free(), it must be called once per
 * handle: a second call on the freed pointer is undefined (it may crash the process); set
 * your pointer to NULL after it. */
GRASP_API void grasp_ctx_destroy(grasp_ctx *ctx);

/* ------------------------------------------------------------------------------------------ */
/* Camera geometry (API minor 6)                                                              */
/* ------------------------------------------------------------------------------------------ */

/* The camera a frame was taken with, measured from the frame: every measured point of an
 * organized cloud lies on its pixel's ray, so the pinhole projection that maps the points to
 * their pixels is the camera (intrinsics and pose, fitted by a normalised direct linear
 * transform, to a small fraction of a pixel on real RGB-D captures); its height, pitch and
 * roll over the table plane that preprocessing finds; the object's distance. What a simulated
 * training camera is made like (sim.h, grasp_sim_camera_like), what datasets and models
 * record of the camera they were made for, and what `grasp orient` compares a capture with. */
#define GRASP_CAMERA_SOURCE_NONE 0     /* not known (e.g. a model trained before API minor 6) */
#define GRASP_CAMERA_SOURCE_MEASURED 1 /* measured from a frame (grasp_measure_camera) */
#define GRASP_CAMERA_SOURCE_GIVEN 2    /* given exactly (the simulator's camera) */

typedef struct grasp_camera_geometry {
  uint32_t struct_size;    /* sizeof(grasp_camera_geometry) */
  uint32_t source;         /* GRASP_CAMERA_SOURCE_*; the other fields are 0 for NONE */
  uint32_t width, height;  /* image size, pixels */
  double fx, fy, cx, cy;   /* pinhole intrinsics, pixels */
  double skew;             /* fitted K[0][1], pixels: ≈ 0 for a real camera */
  double reprojection_rms; /* pixels, over the points fitted (0 for GIVEN) */
  double height_above_table; /* camera centre above the table plane, metres, > 0 */
  double pitch;            /* optical axis below the table plane, radians (π/2: straight down) */
  double roll;             /* about the optical axis, radians (0: image rows parallel to the
                              table) */
  double object_distance;  /* camera centre to the object's mean, metres */
  double min_depth;        /* depth along the optical axis of the measured points, metres: */
  double max_depth;        /*   1st and 99th percentiles */
  double camera_in_object[16]; /* the optical frame (x right, y down, z forward) in the
                                  object's table frame — origin the object mean's foot on the
                                  table, z up, x along the table away from the camera —, 4x4
                                  row-major */
  /* Where the frame was measured; a record of a dataset or model holds the identity pose,
   * the plane z = 0 (0, 0, 1, 0) and a zero mean here: */
  double camera_pose[16];  /* the optical frame in the frame's coordinates, 4x4 row-major */
  double table_plane[4];   /* as grasp_preprocess_result.table_plane */
  double object_mean[3];   /* frame coordinates, metres */
} grasp_camera_geometry;

#define GRASP_CAMERA_GEOMETRY_INIT {sizeof(grasp_camera_geometry), GRASP_CAMERA_SOURCE_NONE}

/* Set *geometry to GRASP_CAMERA_GEOMETRY_INIT (all zero, source NONE) for struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION. */
GRASP_API int grasp_camera_geometry_init(grasp_camera_geometry *geometry, uint32_t struct_size);

/* Measure the camera `frame` was taken with (source MEASURED). Works for sensor-frame
 * captures (camera_pose ≈ identity) and base-frame ones alike.
 *   ctx          any context: its seed drives preprocessing's sampling; its model's
 *                preprocessing options are used when it has one, else the defaults.
 *   grasp_point  3 doubles, frame coordinates, the object to measure the distance to; NULL:
 *                the largest object.
 *   out          out->struct_size set by the caller.
 * Cost: about one preprocessing of the frame plus a 12x12 fit over at most 40,000 points.
 * Thread safety: as grasp_preprocess.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL; fewer than 100 measured points; points that do not
 *         fit one pinhole camera within 2 pixels rms — a merged, resampled or undistorted
 *         cloud —; a camera not above the table), GRASP_E_NO_OBJECT (as grasp_preprocess),
 *         GRASP_E_VERSION, GRASP_E_NO_MEMORY. On error *out is untouched. */
GRASP_API int grasp_measure_camera(grasp_ctx *ctx, const grasp_frame *frame,
                                   const double *grasp_point, grasp_camera_geometry *out);

/* Whether a capture's camera is far from the camera a model was trained for (API minor 12):
 * writes "" when it is like it (or either source is GRASP_CAMERA_SOURCE_NONE), else one line
 * of what differs — e.g. "taken from 0.30 m above the table (trained at 0.70 m)" — into `out`
 * (NUL-terminated, cut to `size` bytes; 256 hold every line). Far means heights apart by more
 * than 5 cm and 20 %, pitches or rolls by more than 10°, or the object's apparent size (focal
 * length over distance) by more than 25 %: judgement, beyond which the views the model learned
 * from look unlike the capture. `trained` from grasp_ctx_training_camera, `capture` from
 * grasp_measure_camera. Thread-safe. Errors: GRASP_E_INVALID_ARGUMENT (NULL, size 0, a
 * source that is none of GRASP_CAMERA_SOURCE_*), GRASP_E_VERSION. */
GRASP_API int grasp_camera_mismatch(const grasp_camera_geometry *trained, const grasp_camera_geometry *capture,
                                    char *out, size_t size);

/* ------------------------------------------------------------------------------------------ */
/* Datasets: what training learns from                                                         */
/* ------------------------------------------------------------------------------------------ */

/* A training dataset, as in the paper, holds two kinds of records:
 *  - views: (class name, rotation α of the object about the base z axis, frame) — used to
 *    train classification (layer 1) and rotation estimation (layer 2);
 *  - demonstrations: (class name, α of the view it was shown on, end-effector pose T_E in the
 *    base frame, and the object it was recorded against) — used by the approach layer (3).
 * The dataset copies every frame and string it is given. A dataset is not internally locked:
 * concurrent reads are safe, a write must not overlap any other call on the same dataset. */
typedef struct grasp_dataset grasp_dataset;

/* Largest number of classes, views and demonstrations a dataset accepts: adding one more is
 * GRASP_E_INVALID_ARGUMENT (the dataset is unchanged), a dataset folder or model file declaring
 * more is GRASP_E_CORRUPT. */
#define GRASP_MAX_CLASSES 1024
#define GRASP_MAX_VIEWS 100000
#define GRASP_MAX_DEMONSTRATIONS 10000000
/* Longest class name, in bytes (UTF-8, without the terminating NUL). A class name is valid
 * UTF-8 without control characters (NUL, newline, tab, DEL, ...): a dataset refuses another
 * (GRASP_E_INVALID_ARGUMENT), a dataset folder or model file holding one is GRASP_E_CORRUPT. */
#define GRASP_MAX_NAME_LENGTH 255
/* Farthest a demonstration's hand (its pose's translation) or object mean may lie from the
 * base frame's origin, metres: a dataset refuses a farther one (GRASP_E_INVALID_ARGUMENT), a
 * model file holding one is GRASP_E_CORRUPT. No arm reaches that far; an absurd distance
 * would overflow layer 3's nearest-neighbour search. */
#define GRASP_MAX_DEMO_DISTANCE 1000.0

/* Create an empty dataset. The caller owns *out (grasp_dataset_destroy).
 * Errors: GRASP_E_INVALID_ARGUMENT (out NULL), GRASP_E_NO_MEMORY. */
GRASP_API int grasp_dataset_create(grasp_dataset **out);

/* Release a dataset. NULL is a no-op. Like free(), it must be called once per
 * handle: a second call on the freed pointer is undefined (it may crash the process); set
 * your pointer to NULL after it. */
GRASP_API void grasp_dataset_destroy(grasp_dataset *dataset);

/* Append a view.
 *   class_name  non-empty, at most GRASP_MAX_NAME_LENGTH bytes; a new name creates a class.
 *   alpha       rotation of the object about the base z axis, radians, finite; stored
 *               wrapped into [0, 2π).
 *   frame       the view; its pixels are copied. Its coords must be GRASP_COORDS_BASE (a
 *               training view must know "up").
 *   out_index   optional (NULL): receives the new view's index (0-based, in insertion order).
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, empty or long name, non-finite alpha, bad frame
 *         sizes or strides, too many records), GRASP_E_VERSION (frame struct too new),
 *         GRASP_E_NO_MEMORY. On error the dataset is unchanged. */
GRASP_API int grasp_dataset_add_view(grasp_dataset *dataset, const char *class_name, double alpha,
                                     const grasp_frame *frame, uint32_t *out_index);

/* What a demonstration's grasp position is relative to. */
#define GRASP_DEMO_REF_VIEW 0 /* the object of this dataset's view with the same class and α:
                                 its preprocessed cloud mean is computed at training time
                                 (training fails if no such view exists) */
#define GRASP_DEMO_REF_MEAN 1 /* object_mean below: the object's cloud mean, base frame */

typedef struct grasp_demonstration {
  uint32_t struct_size;   /* sizeof(grasp_demonstration) */
  uint32_t reference;     /* GRASP_DEMO_REF_VIEW (default) or GRASP_DEMO_REF_MEAN */
  const char *class_name; /* as for views */
  double alpha;           /* rotation of the object when the grasp was shown, radians */
  double pose[16];        /* T_E: tool pose in the base frame (see "Tool frame" above), 4x4
                             row-major; its rotation must be orthonormal (|RᵀR − I| < 1e-6)
                             with det +1, its last row 0 0 0 1 */
  double object_mean[3];  /* used when reference == GRASP_DEMO_REF_MEAN, metres */
} grasp_demonstration;

#define GRASP_DEMONSTRATION_INIT                                                               \
  {sizeof(grasp_demonstration),                                                                \
   GRASP_DEMO_REF_VIEW,                                                                        \
   NULL,                                                                                       \
   0.0,                                                                                        \
   {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1},                                           \
   {0, 0, 0}}

/* Set *demo to GRASP_DEMONSTRATION_INIT (identity pose) for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION (see grasp_frame_init). */
GRASP_API int grasp_demonstration_init(grasp_demonstration *demo, uint32_t struct_size);

/* Append a demonstration (copied; demo need not outlive the call).
 *   out_index  optional (NULL): receives its index (0-based, in insertion order).
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, bad name, non-finite numbers, a pose that is not a
 *         rigid transform or lies beyond GRASP_MAX_DEMO_DISTANCE, unknown reference),
 *         GRASP_E_VERSION, GRASP_E_NO_MEMORY.
 * On error the dataset is unchanged. */
GRASP_API int grasp_dataset_add_demonstration(grasp_dataset *dataset,
                                              const grasp_demonstration *demo,
                                              uint32_t *out_index);

/* Counts of classes, views and demonstrations. Errors: GRASP_E_INVALID_ARGUMENT. */
GRASP_API int grasp_dataset_class_count(const grasp_dataset *dataset, uint32_t *out_count);
GRASP_API int grasp_dataset_view_count(const grasp_dataset *dataset, uint32_t *out_count);
GRASP_API int grasp_dataset_demonstration_count(const grasp_dataset *dataset,
                                                uint32_t *out_count);

/* Name of class `index` (classes are numbered in order of first appearance). *out_name is
 * borrowed: valid until the dataset is destroyed (names are never removed or moved).
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, index out of range). */
GRASP_API int grasp_dataset_class_name(const grasp_dataset *dataset, uint32_t index,
                                       const char **out_name);

/* Read back view `index`: *out_class receives its class index, *out_alpha its α (radians, in
 * [0, 2π)), and *out_frame a description of the dataset's own copy of the pixels (packed
 * strides; rgb NULL when the view had none). The pointers in *out_frame are borrowed: valid
 * until the dataset is destroyed. out_frame->struct_size must be set by the caller; only that
 * many bytes are written. Any of the out pointers may be NULL.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION. */
GRASP_API int grasp_dataset_get_view(const grasp_dataset *dataset, uint32_t index,
                                     uint32_t *out_class, double *out_alpha,
                                     grasp_frame *out_frame);

/* Read back demonstration `index` into *out_demo (out_demo->struct_size set by the caller;
 * only that many bytes are written). out_demo->class_name is borrowed, valid until the dataset
 * is destroyed. Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION. */
GRASP_API int grasp_dataset_get_demonstration(const grasp_dataset *dataset, uint32_t index,
                                              grasp_demonstration *out_demo);

/* Write the dataset to `folder` (created if missing; an existing dataset there is replaced):
 * dataset.json (the index: classes, views, demonstrations with their poses) and views/NNN.pcd
 * (one organized binary PCD per view, base frame, metres, readable by PCL) — the format is
 * described in docs/dataset-format.md.
 * Crash-safe: the new files are written beside the old ones and dataset.json is replaced last,
 * so an interrupted save leaves the previous dataset or the new one, complete. What crashed
 * or failed saves left (their view files and temporaries) is removed by the next save into
 * the folder; a save that fails removes the views it wrote. Saves into one folder take turns
 * (a file lock; a save waits up to 10 s for another, then fails with GRASP_E_IO). A folder a
 * teaching session holds (grasp_teach_open, API minor 17) is refused with GRASP_E_IO.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_IO (naming the path). */
GRASP_API int grasp_dataset_save(const grasp_dataset *dataset, const char *folder);

/* Read a dataset folder written by grasp_dataset_save (or by hand in that format). The caller
 * owns *out (grasp_dataset_destroy).
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_IO (a missing or unreadable file, named),
 *         GRASP_E_CORRUPT (malformed index, cloud or CSV line, named), GRASP_E_VERSION (a
 *         newer format), GRASP_E_NO_MEMORY. On error *out is untouched. */
GRASP_API int grasp_dataset_load(const char *folder, grasp_dataset **out);

/* API minor 6: the camera the dataset's views were taken with (see "Camera geometry" below),
 * kept in dataset.json's "camera". grasp_sim_generate_dataset records its camera (source
 * GIVEN); `grasp record` the measurement of its first view. Only the recorded fields (source
 * to camera_in_object) are kept; the ones that describe one frame (camera_pose, table_plane,
 * object_mean) are not. NULL or source NONE clears it. Training takes the model's camera from
 * here, or measures the views when the dataset has none.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL dataset, a source out of range, non-finite or out of
 *         range fields), GRASP_E_VERSION. */
GRASP_API int grasp_dataset_set_camera(grasp_dataset *dataset, const grasp_camera_geometry *camera);
/* *out receives the recorded camera, or source NONE (the rest zero) when there is none.
 * out->struct_size set by the caller. Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION. */
GRASP_API int grasp_dataset_get_camera(const grasp_dataset *dataset, grasp_camera_geometry *out);

/* ------------------------------------------------------------------------------------------ */
/* Teaching sessions (API minor 17)                                                           */
/* ------------------------------------------------------------------------------------------ */

/* A person teaching the robot (the paper's demonstrations: grasp_ros_teach on a ROS robot in
 * its freedrive mode, `grasp teach`): views captured and demonstrations recorded into a dataset
 * folder (grasp_dataset_save's format; `grasp train --dataset` reads it) one at a time, each on
 * disk when its call returns.
 *   - Durable: a view's PCD is written once, when it is captured; each change then replaces
 *     dataset.json atomically (written beside it, synced, renamed), so a process killed at any
 *     moment leaves every change whose call had returned, and nothing half-written.
 *   - Exclusive: the session holds the folder's teaching lock (folder/teach.lock, an flock that
 *     the kernel releases when the process dies, the holder's pid inside) from open to close;
 *     a second grasp_teach_open of the folder, by any process or this one, and
 *     grasp_dataset_save into it fail with GRASP_E_IO naming the holder's pid.
 *   - Resumable: opening a folder that holds a dataset continues it (its views and
 *     demonstrations read, grasp_dataset_load's checks; a corrupt one fails the open).
 * Threading: a session is not thread-safe (one thread at a time); sessions on different
 * folders are independent. Errors as everywhere: a negative GRASP_E_* with
 * grasp_error_message(); a failed call changes neither the session nor the folder. */
typedef struct grasp_teach grasp_teach;

/* Open `folder` (created if missing) for teaching; the caller owns *out (grasp_teach_close).
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL or empty), GRASP_E_IO (cannot create or lock; taught
 *         by another session), GRASP_E_CORRUPT / GRASP_E_VERSION (the dataset there),
 *         GRASP_E_NO_MEMORY. */
GRASP_API int grasp_teach_open(const char *folder, grasp_teach **out);

/* End the session and release the folder's lock (everything is already on disk). NULL is a
 * no-op. */
GRASP_API void grasp_teach_close(grasp_teach *teach);

/* Capture a view: `frame` (copied; in GRASP_COORDS_BASE, z up) shows object `class_name` turned
 * `alpha` radians about the vertical from its reference orientation (the paper's α; stored in
 * [0, 2π)). It becomes the current view: demonstrations are recorded for it until the next.
 *   out_index  optional (NULL): its view index.
 * Errors: as grasp_dataset_add_view; GRASP_E_IO (writing the folder). */
GRASP_API int grasp_teach_add_view(grasp_teach *teach, const char *class_name, double alpha, const grasp_frame *frame,
                                   uint32_t *out_index);

/* Record a demonstration of the current view: `pose` the tool pose now (row-major 4×4 rigid
 * transform, base frame, metres; grasp's tool frame: z the approach, y the closing axis), as
 * `grasp record` records the arm's FK (reference GRASP_DEMO_REF_VIEW, the view's class and α).
 *   out_index  optional (NULL): its demonstration index.
 * Errors: GRASP_E_INVALID_ARGUMENT (no view captured yet; a pose that is not a rigid transform
 *         or lies beyond GRASP_MAX_DEMO_DISTANCE), GRASP_E_IO. */
GRASP_API int grasp_teach_add_demonstration(grasp_teach *teach, const double pose[16], uint32_t *out_index);

/* What grasp_teach_undo removed. */
#define GRASP_TEACH_UNDID_NOTHING 0u       /* no view: nothing to undo */
#define GRASP_TEACH_UNDID_DEMONSTRATION 1u /* the current view's last demonstration */
#define GRASP_TEACH_UNDID_VIEW 2u          /* the current view, which had no demonstration (its
                                              file removed; the previous view is current) */

/* Undo the last step of the current view: its last demonstration, or the view itself when it
 * has none. Repeated, it walks back through the session (and through a resumed dataset's
 * views). *out_undid (optional) receives a GRASP_TEACH_UNDID_* value.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL teach), GRASP_E_IO. */
GRASP_API int grasp_teach_undo(grasp_teach *teach, uint32_t *out_undid);

/* The session's dataset, to read (grasp_dataset_*_count, _get_view, _get_demonstration,
 * _class_name; the last view is the current one). *out is borrowed: valid until the session
 * is closed; what it returns (names, frames) until the session's next change.
 * Errors: GRASP_E_INVALID_ARGUMENT. */
GRASP_API int grasp_teach_dataset(const grasp_teach *teach, const grasp_dataset **out);

/* *out_count receives the number of demonstrations recorded for view `view` (those of its
 * class and α). Errors: GRASP_E_INVALID_ARGUMENT (NULL, view out of range). */
GRASP_API int grasp_teach_view_demonstrations(const grasp_teach *teach, uint32_t view, uint32_t *out_count);

/* ------------------------------------------------------------------------------------------ */
/* Preprocessing (step 1 alone)                                                               */
/* ------------------------------------------------------------------------------------------ */

/* Parameters of table removal, object isolation and the outlier rule. The defaults are the
 * paper's where it gives one (IQR step 1.5) and measured values elsewhere (see
 * src/core/preprocess.h for the measurement behind each). */
typedef struct grasp_preprocess_options {
  uint32_t struct_size;          /* sizeof(grasp_preprocess_options) */
  uint32_t neighbourhood_size;   /* side of the pixel window a plane is fitted to; odd, 3..101.
                                    Default 9 */
  double table_tolerance;        /* largest angle between the table normal and up, radians,
                                    (0, π/2). Default 10° */
  double table_epsilon;          /* ε_T: points nearer the table plane are table, metres.
                                    Default 0.01 */
  uint32_t table_neighbourhoods; /* most neighbourhoods tried, 1..100000. Default 200 */
  uint32_t remove_below_table;   /* nonzero: also drop points below the table. Default 1 */
  double table_stop_fraction;    /* stop once a plane holds this share of the points, (0, 1].
                                    Default 0.6 */
  double cluster_distance;       /* neighbouring pixels nearer than this are one object,
                                    metres. Default 0.015 */
  double max_grasp_point_distance; /* p_g farther than this from every point left: no object,
                                      metres. Default 0.05 */
  double iqr_step;               /* outlier rule: drop p < Q1 − k·IQR or p > Q3 + k·IQR, k > 0.
                                    Default 1.5 (paper) */
  uint32_t min_object_points;    /* fewer points left: no object, ≥ 3. Default 30 */
  uint32_t cluster_gap;          /* pixels up to this far apart (row, column, diagonal) are
                                    neighbours, bridging holes in the depth image, 1..16.
                                    Default 4 */
  /* API minor 5: the smallest object. What isolation finds near a grasp point on a bare
   * floor or table is a sliver of sensor noise; below any of min_object_points, these two
   * limits, there is no object (GRASP_E_NO_OBJECT), not a confident grasp of nothing. The
   * defaults lie between the real objects and the slivers measured on real clouds
   * (src/core/preprocess.h). */
  double min_object_height;      /* the object's highest point above the table, metres,
                                    [0, 1). Default 0.025 */
  uint32_t min_object_pixels;    /* the shorter side of the object's pixel box, 1..
                                    GRASP_MAX_FRAME_SIDE. Default 8 */
  uint32_t reserved0;            /* 0 */
  /* API minor 15: isolation in clutter. With concavity_angle > 0, a pixel where the surface
   * folds concavely by more than it — where an object touches another or stands on it — is a
   * seam and joins no object; the object at p_g takes back the seam pixels on its side. It
   * separates touching and stacked objects, and cuts an object made of parts that meet at
   * concave edges (a drill's handle, a mug's handle) at those edges: off by default. For a
   * cluttered table use GRASP_CLUTTER_CONCAVITY_ANGLE with the default normal_radius (measured
   * on real Kinect tabletop scenes: README, "Isolation in clutter"). A model stores both;
   * train with the cut to orient with it. */
  double concavity_angle;        /* radians, [0, π); 0: no cut. Default 0 */
  uint32_t normal_radius;        /* the fold at a pixel is measured between the normals this
                                    many pixels either side of it, 1..16. Default 5 */
  uint32_t reserved1;            /* 0 */
} grasp_preprocess_options;

#define GRASP_PREPROCESS_OPTIONS_INIT                                                          \
  {sizeof(grasp_preprocess_options), 9, 0.17453292519943295, 0.01, 200, 1, 0.6, 0.015, 0.05,  \
   1.5, 30, 4, 0.025, 8, 0, 0.0, 5, 0}

/* grasp_preprocess_options.concavity_angle for a cluttered table: 40° in radians. */
#define GRASP_CLUTTER_CONCAVITY_ANGLE 0.6981317007977318

/* Set *options to GRASP_PREPROCESS_OPTIONS_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION (see grasp_frame_init). */
GRASP_API int grasp_preprocess_options_init(grasp_preprocess_options *options,
                                            uint32_t struct_size);

typedef struct grasp_preprocess_result {
  uint32_t struct_size;       /* set by the caller: sizeof(grasp_preprocess_result) */
  uint32_t measured;          /* finite points in the frame */
  uint32_t removed_table;     /* points within ε_T of the table, or below it */
  uint32_t removed_isolation; /* points above the table in other clusters */
  uint32_t removed_outliers;  /* points removed by the IQR rule */
  uint32_t kept;              /* object points */
  uint32_t neighbourhoods_tried;
  uint32_t bbox[4];           /* object's pixel box: u_min, v_min, u_max, v_max (inclusive) */
  double table_plane[4];      /* a, b, c, d with a x + b y + c z + d = 0, (a, b, c) a unit normal
                                 pointing up; in the frame's own coordinates */
  double object_mean[3];      /* mean of the object points, frame coordinates, metres */
  double working_from_frame[16]; /* 4x4: identity for GRASP_COORDS_BASE; for a sensor-frame
                                    capture the frame implied by its table: z up (the table
                                    normal), x the viewing direction along the table, origin
                                    below the camera on the table */
  /* API minor 5: an object cut by the image border (see grasp_orient_result.truncated). */
  uint32_t truncated;            /* 1: the object's pixel box touches the image border */
  uint32_t reserved0;
  double border_fraction;        /* share of the box's outline on the border, [0, 1] */
} grasp_preprocess_result;

/* Runs step 1 of the pipeline alone: table removal, isolation of the object nearest
 * grasp_point, and the IQR outlier rule.
 *   ctx          any context (trained or not); its seed drives the sampling.
 *   frame        the capture (not kept).
 *   grasp_point  3 doubles, metres, frame coordinates; NULL keeps the largest object.
 *   options      NULL: the trained model's preprocessing options, or the defaults when the
 *                context is untrained.
 *   out          receives the counts and geometry (out->struct_size set by the caller).
 *   mask         optional (NULL): width × height bytes, row-major, caller-owned; receives 1
 *                for each object pixel and 0 elsewhere.
 * Thread safety: may run concurrently with other preprocess and orient calls on the context.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION, GRASP_E_NO_OBJECT (no support plane,
 *         nothing near p_g, too few points — the message says which), GRASP_E_NO_MEMORY.
 *         On error *out and mask are untouched. */
GRASP_API int grasp_preprocess(grasp_ctx *ctx, const grasp_frame *frame,
                               const double *grasp_point,
                               const grasp_preprocess_options *options,
                               grasp_preprocess_result *out, uint8_t *mask);

/* ------------------------------------------------------------------------------------------ */
/* Training                                                                                   */
/* ------------------------------------------------------------------------------------------ */

/* Training stages passed to the progress callback. */
#define GRASP_STAGE_VIEWS 0          /* preprocessing views, computing features */
#define GRASP_STAGE_CLASSIFIER 1     /* SVM model selection and training */
#define GRASP_STAGE_DEMONSTRATIONS 2 /* indexing demonstrations */

/* Progress of a long call: stage (GRASP_STAGE_*) and the fraction of the whole call done, in
 * [0, 1]. Called on the calling thread. Return 0 to go on, nonzero to cancel (the call then
 * returns GRASP_E_CANCELLED and changes nothing). It must not call into the same context. */
typedef int (*grasp_progress_fn)(int stage, double fraction, void *user_data);

typedef struct grasp_train_options {
  uint32_t struct_size;      /* sizeof(grasp_train_options) */
  uint32_t grid_size;        /* feature grid side, 2..256; features = 3·grid². Default 50 */
  const grasp_preprocess_options *preprocess; /* NULL: defaults. Copied; kept in the model
                                                 and used again when orienting */
  uint32_t svm_select;       /* nonzero (default): choose degree ∈ {1,2,3,4}, C ∈ {0.1, 1, 10,
                                100, 1000}, coef0 ∈ {0, 1} by stratified k-fold
                                cross-validation (best held-out accuracy; among equals, the
                                best held-out hinge score: mean min(1, y·f) over the pair
                                machines); 0: use the three fields below */
  uint32_t svm_folds;        /* folds for selection, 2..100 (capped at the smallest class's
                                view count). Default 5 */
  uint32_t svm_degree;       /* polynomial degree, 1..10. Default 3 */
  uint32_t rotation_candidates; /* layer 2, 1..16, default 6: GRASP_ROTATION_MOMENTS compares
                                   this many views (the nearest plane normals);
                                   GRASP_ROTATION_FEATURE compares every view of the class and
                                   reports this many nearest */
  double svm_c;              /* box constraint C > 0. Default 10 */
  double svm_coef0;          /* kernel (γ xᵀy + coef0)^degree, coef0 ≥ 0. Default 1 */
  double svm_gamma;          /* γ ≥ 0; 0 (default): 1 / (features · variance of the features) */
  uint32_t normalize_moments; /* nonzero (default): distance-invariant moments in layer 2
                                 (half's pixel share and μ11/√(μ20 μ02)); 0: the paper's raw
                                 μ00, μ11 */
  uint32_t rotation_method;  /* how layer 2 compares the candidate views with the query:
                                GRASP_ROTATION_FEATURE (default) or GRASP_ROTATION_MOMENTS */
  /* API minor 14. */
  uint32_t skip_unusable_views; /* 0 (default): a view whose object is not found fails
                                   training (GRASP_E_NO_OBJECT, the view named). Nonzero: such
                                   a view is left out, with the GRASP_DEMO_REF_VIEW
                                   demonstrations at its α; grasp_model_info.skipped_views and
                                   grasp_ctx_skipped_view list them. A class left without views
                                   or demonstrations still fails. grasp_train only:
                                   grasp_cross_validate refuses it (GRASP_E_INVALID_ARGUMENT) */
  uint32_t reserved;         /* must be 0 */
  /* API minor 15: layer 1 and size (an extension, not the paper's). The grid feature is laid
   * over the object's own box, so objects of one shape and different sizes (a cracker box
   * and a sugar box) look alike to it. size_weight > 0 appends the object's extents in metres
   * (height, width across the view, depth along it) times the weight; the model keeps it.
   * Measurements: docs/ARCHITECTURE.md, "Layer 1 and size". */
  double size_weight;        /* [0, 1e6]; 0 (default): the paper's feature */
} grasp_train_options;

/* How layer 2 picks the training view whose rotation it returns. */
#define GRASP_ROTATION_MOMENTS 0 /* the paper: among the rotation_candidates views with the
                                    nearest plane normals, least RMS difference of the left/right
                                    halves' moments */
#define GRASP_ROTATION_FEATURE 1 /* among every view of the class, least distance between the
                                    layer-1 grid features smoothed over (2R+1)² cells and sampled
                                    every R cells, R = round(grid_size / 12): on the simulated
                                    training set it places asymmetric objects within one view
                                    step far more often (measurements beside
                                    RotationOptions::method in src/core/rotation.h) */

#define GRASP_TRAIN_OPTIONS_INIT                                                               \
  {sizeof(grasp_train_options), 50, NULL, 1, 5, 3, 6, 10.0, 1.0, 0.0, 1, 1, 0, 0, 0.0}

/* Set *options to GRASP_TRAIN_OPTIONS_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION (see grasp_frame_init). */
GRASP_API int grasp_train_options_init(grasp_train_options *options, uint32_t struct_size);

/* Train the context on a dataset: every view is preprocessed (the largest object above its
 * table), its grid feature, plane normal and moments computed; the SVM is trained (with model
 * selection by default); demonstrations are indexed per class and view. The dataset is read,
 * not kept: it may be destroyed afterwards.
 * Requirements: at least one view; every class has views and demonstrations; a
 * GRASP_DEMO_REF_VIEW demonstration has a view of its class at its α (within 0.001 rad).
 *   options   NULL: defaults.
 *   progress  optional (NULL); user_data is passed to it.
 * On success the new model replaces the context's previous one; on any error the context keeps
 * its previous model (or stays untrained).
 * Thread safety: must not overlap any other call on the same context.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, bad options, unusable dataset — named in the
 *         message —, a model that could exceed GRASP_MAX_MODEL_BYTES), GRASP_E_VERSION, GRASP_E_NO_OBJECT (a view whose object could not be
 *         found; the message names it), GRASP_E_CANCELLED, GRASP_E_NO_MEMORY. */
GRASP_API int grasp_train(grasp_ctx *ctx, const grasp_dataset *dataset,
                          const grasp_train_options *options, grasp_progress_fn progress,
                          void *user_data);

/* What the context's model holds. */
typedef struct grasp_model_info {
  uint32_t struct_size;     /* set by the caller */
  uint32_t trained;         /* 0: untrained (then the other fields are 0) */
  uint32_t classes, views, demonstrations;
  uint32_t grid_size;
  uint32_t svm_degree;
  uint32_t support_vectors;
  double svm_c, svm_coef0, svm_gamma;
  double cv_accuracy;       /* held-out accuracy of the chosen SVM parameters, or −1 when they
                               were given rather than selected */
  /* API minor 7. */
  uint32_t class_probabilities; /* 1: orient reports class_probability (model format 5);
                                   0: an older model file (retrain to get them) */
  uint32_t reserved;        /* 0 */
  /* API minor 14: what training left out (skip_unusable_views), as trained in this context;
     0 for a loaded model (a model file does not record them). views and demonstrations above
     count what the model holds. */
  uint32_t skipped_views;
  uint32_t skipped_demonstrations;
  /* API minor 15: the extensions the model was trained with (0: off). */
  double concavity_angle;   /* grasp_preprocess_options.concavity_angle, radians */
  double size_weight;       /* grasp_train_options.size_weight */
} grasp_model_info;

/* Describe the context's model. out->struct_size set by the caller (a caller built before API
 * minor 7 gets the fields it knows). Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION. */
GRASP_API int grasp_ctx_model_info(const grasp_ctx *ctx, grasp_model_info *out);

/* API minor 14: skipped view `index` (0 .. grasp_model_info.skipped_views − 1) of the context's
 * training: *out_view its index in the dataset, *out_reason why (e.g. "view 7 (class \"mug\",
 * α 70.000000°): no object of at least ..."; borrowed: valid until the context is trained again,
 * loads a model, or is destroyed). Either out pointer may be NULL.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL ctx, index out of range), GRASP_E_NOT_TRAINED. */
GRASP_API int grasp_ctx_skipped_view(const grasp_ctx *ctx, uint32_t index, uint32_t *out_view,
                                     const char **out_reason);

/* Name of class `index` of the trained model. *out_name is borrowed: valid until the context is
 * trained again, loads a model, or is destroyed.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, index out of range), GRASP_E_NOT_TRAINED. */
GRASP_API int grasp_ctx_class_name(const grasp_ctx *ctx, uint32_t index, const char **out_name);

/* API minor 6: the camera the context's model was trained for (as grasp_dataset_get_camera):
 * the dataset's recorded camera, else the camera measured from its views at training (the
 * median-height measurement of the first view of each class, up to 8). source NONE for a
 * model file that does not record one (format 3 and older), or when no view could be
 * measured. out->struct_size set by the caller.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_NOT_TRAINED, GRASP_E_VERSION. */
GRASP_API int grasp_ctx_training_camera(const grasp_ctx *ctx, grasp_camera_geometry *out);

/* Summary of a cross-validation (grasp_cross_validate). */
typedef struct grasp_cv_result {
  uint32_t struct_size;   /* set by the caller */
  uint32_t folds;         /* folds run (the view count for leave-one-out) */
  uint32_t views;
  uint32_t svm_degree;    /* kernel parameters every fold used */
  double svm_c, svm_coef0, svm_gamma;
  double accuracy;        /* share of views whose class was predicted right */
} grasp_cv_result;

/* The paper's leave-one-out protocol on a labelled dataset (classification, Table 2; rotation,
 * Fig. 9). Views are preprocessed once; SVM parameters are chosen once on the whole dataset
 * (when options->svm_select, the default) and fixed; each fold trains the SVM on the other
 * views and estimates each held-out view's rotation among the other views of its true class.
 * The context is not changed (its seed and log are used).
 *   folds            0: leave-one-out; k ≥ 2: stratified k-fold.
 *   predicted_class  optional (NULL): view_count entries, the class predicted for each view.
 *   confidence       optional: view_count entries, the vote share of that prediction.
 *   estimated_alpha  optional: view_count entries, layer 2's α for each view, radians.
 *   out              the summary (out->struct_size set by the caller).
 * Errors: as grasp_train (demonstrations are not needed), GRASP_E_CANCELLED. */
GRASP_API int grasp_cross_validate(grasp_ctx *ctx, const grasp_dataset *dataset,
                                   const grasp_train_options *options, uint32_t folds,
                                   uint32_t *predicted_class, double *confidence,
                                   double *estimated_alpha, grasp_cv_result *out,
                                   grasp_progress_fn progress, void *user_data);

/* ------------------------------------------------------------------------------------------ */
/* Orienting                                                                                  */
/* ------------------------------------------------------------------------------------------ */

/* Largest number of joints of an arm, and of rotation candidates in a result. */
#define GRASP_MAX_DOF 16
#define GRASP_MAX_CANDIDATES 16

typedef struct grasp_orient_options {
  uint32_t struct_size;   /* sizeof(grasp_orient_options) */
  uint32_t ik_seed_count; /* entries of ik_seed (the arm's dof), or 0 */
  grasp_arm *arm;         /* optional (NULL): an opened arm; the result then carries joint
                             angles reaching T (borrowed for the call; calls into one arm are
                             serialised by the library) */
  const double *ik_seed;  /* optional: joints the IK solution should be nearest (radians);
                             NULL: the arm's current joints */
  uint32_t paper_position; /* 0 (default): T's position is where the demonstrated hand was,
                              brought back like its rotation (the operator's placement relative
                              to the object, so the fingers straddle it); nonzero: T's position
                              is p_g, the paper's T = [R_g | p_g] */
  uint32_t reserved0;      /* 0 */
  /* API minor 3: layer 3's fit check (not in the paper). The nearest demonstration of the
   * class the object is taken for may close the hand across a side the hand cannot span (a
   * novel box taken for a can whose demonstrations close from every side). With hand_aperture
   * > 0, of the fit_candidates demonstrations of the chosen view nearest p_p (nearest first)
   * the first is taken around which the hand fits the observed object: the hand at the
   * demonstrated pose, brought back, is moved along its approach axis (tool z) until its palm
   * face (hand_palm_width along x, hand_aperture along y) meets an observed point, and the
   * observed points then between the finger plates (|x| <= hand_finger_width/2, 0 <= z <=
   * hand_finger_length from the palm face) must lie within +-hand_aperture/2 along y (the
   * closing axis), the hand, once it passes the palm, width and normal tests where demonstrated,
   * shifted along y as out->fit_shift says. When none fits as demonstrated (API minor 4),
   * the 4 nearest are tried turned about the vertical through the object's mean, 15° at a
   * time out to ±90° (out->fit_yaw), where the line of sight is at least 53° off the turned
   * closing axis, so that the width the fit relies on is measured, not the unseen depth.
   * When none of those fits either, the nearest is returned and out->fits is 0. The cloud is
   * one view, so a fit is necessary, not sufficient, for a grasp. Up to 16384 of the
   * object's points are read (all of them on a 640x480 frame); a normal is computed only for
   * a point in a contact patch. Its cost is grasp_bench's BM_ApproachFitCheck
   * (bench/RESULTS.md): a fraction of a millisecond when the first candidates fit, more when
   * nothing fits and every candidate and turn is tried. All metres. */
  double hand_aperture;      /* widest object the open hand passes around; 0 (default): off */
  double hand_finger_length; /* palm face to finger tips; 0: 0.07 */
  double hand_finger_width;  /* a finger plate's width along the tool x; 0: 0.025 */
  double hand_palm_width;    /* the palm face's width along the tool x; 0: 0.06 */
  double hand_friction;      /* Coulomb μ of the finger pads, or 0: contact normals are not
                                checked. Else where each plate first touches (the observed
                                points within 5 mm of the extreme along y, each one's normal
                                from its image neighbours) the surface must face the plate
                                within atan(μ) at its median normal. Normals edge-on to the
                                closing axis (over 80° off: a top face beside a side contact)
                                or facing the other plate are not counted; a patch with fewer
                                than 3 normals left is not seen, and not judged */
  uint32_t fit_candidates;   /* demonstrations tried, nearest first, 1..64; 0: 32 */
  uint32_t reserved1;        /* 0 */
  /* API minor 7. */
  double min_class_probability; /* [0, 1); 0 (default): off. Else an object whose class
                                   probability (grasp_orient_result.class_probability) is
                                   below it is refused with GRASP_E_UNKNOWN_OBJECT, before
                                   layers 2 and 3 run. A model without probabilities (a
                                   format-4 file) is then GRASP_E_INVALID_ARGUMENT: retrain */
} grasp_orient_options;

#define GRASP_ORIENT_OPTIONS_INIT \
  {sizeof(grasp_orient_options), 0, NULL, NULL, 0, 0, 0.0, 0.0, 0.0, 0.0, 0.0, 0, 0, 0.0}

/* Set *options to GRASP_ORIENT_OPTIONS_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION (see grasp_frame_init). */
GRASP_API int grasp_orient_options_init(grasp_orient_options *options, uint32_t struct_size);

typedef struct grasp_orient_result {
  uint32_t struct_size;   /* set by the caller: sizeof(grasp_orient_result) */
  uint32_t class_id;      /* layer 1: the class (index into the model's classes) */
  const char *class_name; /* borrowed: valid until the context is retrained, reloaded or
                             destroyed */
  double confidence;      /* share of the one-against-one votes the class won, (0, 1] */
  uint32_t votes;
  uint32_t candidate_count;                  /* layer 2's candidates: GRASP_ROTATION_MOMENTS the
                                                views compared, nearest normal first;
                                                GRASP_ROTATION_FEATURE the nearest views, least
                                                score first */
  uint32_t candidate_view[GRASP_MAX_CANDIDATES];  /* dataset view indices */
  double candidate_normal_angle[GRASP_MAX_CANDIDATES]; /* radians */
  double candidate_score[GRASP_MAX_CANDIDATES];  /* what layer 2 compared: feature distance
                                                   or moment RMS difference (see
                                                   grasp_train_options.rotation_method) */
  uint32_t rotation_view;  /* the chosen view (dataset view index) */
  uint32_t demonstration;  /* layer 3: dataset index of the demonstration used */
  double alpha_g;          /* estimated rotation of the object about up, radians [0, 2π) */
  double view_alpha;       /* α_d of the demonstrated view used, radians [0, 2π) */
  double alpha_t;          /* α_d − α_g wrapped into (−π, π], radians */
  double demonstration_distance; /* metres between p_p and the demonstrated position */
  double projected_point[3];     /* p_p, frame coordinates, metres */
  double object_mean[3];         /* p_m, frame coordinates, metres */
  double rotation[9];            /* R_g, 3x3 row-major, frame coordinates (tool frame axes) */
  double pose[16];               /* T = [R_g | p], 4x4 row-major, frame coordinates; p is the
                                    demonstrated position below (moved by fit_shift when the
                                    fit check shifted the hand), or p_g with paper_position */
  uint32_t kept_points;          /* object points after preprocessing */
  uint32_t reserved0;
  uint64_t ns_preprocess, ns_classify, ns_rotation, ns_approach, ns_total; /* wall time, ns */
  /* Inverse kinematics (when options->arm was given). */
  int32_t ik_status;      /* GRASP_OK: q holds joints reaching T within the limits;
                             GRASP_E_UNREACHABLE: no in-limit solution (the pose is still valid) */
  uint32_t dof;           /* joints of the arm, 0 without one */
  double q[GRASP_MAX_DOF]; /* the first dof entries, radians (metres for prismatic joints) */
  uint64_t ns_ik;         /* wall time of the IK, ns (included in ns_total) */
  double grasp_point[3];  /* p_g as given */
  double demonstrated_position[3]; /* p_m + R_z(−α_t)(p_d − p_m,d): the chosen demonstration's
                                      hand position brought back, frame coordinates */
  /* API minor 3: the fit check (options->hand_aperture > 0). */
  uint32_t fit_tried;      /* demonstrations examined, nearest first; 0 when the check is off */
  uint32_t fits;           /* 1: the returned demonstration's hand fits around the observed
                              object; 0: none of those tried did (the nearest is returned), or
                              the check is off */
  double fit_width;        /* metres: the observed points' extent along the closing axis
                              between the returned demonstration's plates; 0 when off or when
                              nothing is between them */
  double fit_shift;        /* metres along the closing axis (R_g's y) by which T's position was
                              moved from demonstrated_position to fit the hand (0 when off,
                              unshifted, or with paper_position: T's position is then p_g,
                              and fits / fit_width describe the hand where demonstrated):
                              centred on what is seen between the plates when the
                              line of sight crosses the closing axis; as far as it runs along
                              it, the camera-side plate 1 cm from the near extreme, leaving the
                              rest of the aperture to the far side the camera does not see */
  /* API minor 4. */
  double fit_yaw;          /* radians about the vertical (the working frame's z) through the
                              object's mean by which the returned demonstration was turned to
                              fit (rotation, pose and demonstrated_position include it);
                              0 when it fits as demonstrated, or none fits, or off */
  /* API minor 5: an object cut by the image border. Layer 1 and 2 read the object's outline
   * in the image: a part outside it changes the feature, and with it the class and rotation
   * (a real mug cut at column 450 of 640 turned α by 140°). The result is still computed, but
   * it describes the part in view. What a caller should do: re-capture with the whole object
   * in view (move the camera, or the object towards the image centre); where that is not
   * possible, treat the class and rotation as unreliable — do not execute the grasp
   * unattended when truncated is 1 and border_fraction is more than a few percent. */
  uint32_t truncated;      /* 1: the object's pixel box touches the image border */
  uint32_t reserved1;      /* 0 */
  double border_fraction;  /* share of the box's outline lying on the image border, [0, 1]:
                              0 inside the image, 0.25 one whole side of the box cut */
  /* API minor 7: a class probability that means something. `confidence` (above) is the vote
   * share: 1.00 whenever the class wins every pairwise vote, which on real captures it does
   * for objects of no trained class too. class_probability is P(class_id | the object) by
   * pairwise coupling (Wu, Lin & Weng 2004) of Platt-scaled one-against-one decision values,
   * the sigmoids fitted by an internal 5-fold cross-validation at training (what libsvm's
   * "-b 1" does). Calibration measured on held-out views: docs/ARCHITECTURE.md, "Class
   * probabilities". */
  double class_probability; /* (0, 1]; −1 for a model without probabilities (a format-4
                               file: retrain to get them) */
  uint32_t most_probable_class; /* argmax of the class probabilities; class_id when they are
                                   absent. Nearly always class_id (the vote winner) */
  uint32_t reserved2;       /* 0 */
  /* API minor 18: what an executor pre-shapes a hand from (grasp/physics.h,
   * grasp_physics_barrett_spread, with fit_width). */
  double fit_depth;         /* metres: how far beyond where the palm meets them the observed
                               points over the returned demonstration's palm face reach along
                               its approach (tool z) — the depth of the object in the hand that
                               the one view shows, the unseen far side not counted; 0 when the
                               fit check is off or no point is over the palm */
} grasp_orient_result;

/* Orient: the approach for grasping the object at grasp_point in frame.
 *   ctx          a trained context.
 *   frame        the capture, in base coordinates (z up) or sensor coordinates (then up is
 *                estimated from the dominant plane, α is measured in the frame it implies,
 *                and the result is expressed back in sensor coordinates). Not kept.
 *   grasp_point  p_g, 3 doubles, metres, frame coordinates: a point on the object.
 *   options      NULL for defaults.
 *   out          the result (out->struct_size set by the caller; only that many bytes are
 *                written).
 * With options->arm, joint angles for T follow (an unreachable pose is reported in
 * out->ik_status, not as a failure); the frame must then be in base coordinates, the arm's
 * base frame.
 * The frame must be an organized pinhole image (rectified stereo or depth: each pixel's point
 * on that pixel's ray). Classification and rotation read the object as a virtual camera at the
 * real camera's centre, looking straight at it, sees it; that centre is the origin of a
 * sensor-frame capture and is recovered from a base-frame capture's own rows and columns (the
 * points of a pixel row lie on one plane through the camera centre). When it cannot be
 * recovered (fewer than 3 usable rows or columns, or planes more than 5 mm RMS from one point:
 * not a pinhole image), the paper's pixel grid is used instead; the result is still valid,
 * but an object far from the image centre is then classified less reliably.
 * Thread safety: any number of threads may orient on one trained context at once. After the
 * first call on a thread for a given frame size, a call allocates no memory.
 * Errors: GRASP_E_INVALID_ARGUMENT (also: an arm with a sensor-frame capture, ik_seed_count
 *         not the arm's dof, min_class_probability outside [0, 1) or set for a model without
 *         probabilities), GRASP_E_VERSION, GRASP_E_NOT_TRAINED, GRASP_E_NO_OBJECT (no
 *         table, or nothing near p_g), GRASP_E_UNKNOWN_OBJECT (below
 *         options->min_class_probability: do not grasp), GRASP_E_PLUGIN (the arm driver
 *         failed), GRASP_E_NO_MEMORY. On error *out is untouched. */
GRASP_API int grasp_orient(grasp_ctx *ctx, const grasp_frame *frame, const double *grasp_point,
                           const grasp_orient_options *options, grasp_orient_result *out);

/* API minor 17: layer 3's fit check at one pose a person placed (`grasp teach` shows it live as
 * the hand is moved): the hand is not moved along its closing axis nor turned, no model is
 * needed. The object nearest the point between the plates (hand_finger_length / 2 ahead of
 * the pose along tool z) is isolated as grasp_orient isolates p_g's (the context's
 * preprocessing options and seed); the hand at `pose` is moved along its approach until its
 * palm face meets the object's points; the points then between the plates must lie within
 * ±hand_aperture / 2 along tool y and, with hand_friction, each plate's contact patch must face
 * it within the friction cone (as for grasp_orient_options.hand_aperture above).
 *   pose   row-major 4×4 rigid transform, the tool frame (z approach, y closing) in the
 *          frame's coordinates, metres.
 *   hand   the hand_* fields are read (hand_aperture > 0 required; the rest as orient's
 *          zeros-are-defaults); the others are ignored. Copied.
 *   out    out->struct_size set by the caller.
 * Thread safety: as grasp_preprocess. Errors: GRASP_E_INVALID_ARGUMENT (NULL, hand_aperture 0
 *         or a bad hand field, a pose that is not rigid), GRASP_E_VERSION, GRASP_E_NO_OBJECT
 *         (no object near the hand). On error *out is untouched. */
typedef struct grasp_fit_result {
  uint32_t struct_size;    /* set by the caller: sizeof(grasp_fit_result) */
  uint32_t fits;           /* 1: touches, the points between the plates within the aperture, and
                              facing */
  uint32_t touches;        /* 1: the palm, moved along the approach, meets an object point */
  uint32_t facing;         /* 1: every contact patch seen faces its plate within the cone (or
                              hand_friction 0) */
  uint32_t points_between; /* object points between the plates where the palm meets the object */
  uint32_t object_points;  /* the isolated object's points */
  double advance;          /* m along tool z from the pose to where the palm meets the object
                              (negative: object points in the palm's footprint behind it) */
  double y_min, y_max;     /* m, tool y: the extent of the points between the plates (0, 0:
                              none); the plates stand at ±hand_aperture / 2 */
  double width;            /* y_max − y_min */
  double object_mean[3];   /* the isolated object's mean, frame coordinates */
} grasp_fit_result;

GRASP_API int grasp_fit_check(grasp_ctx *ctx, const grasp_frame *frame, const double pose[16],
                              const grasp_orient_options *hand, grasp_fit_result *out);

/* ------------------------------------------------------------------------------------------ */
/* Model files                                                                                */
/* ------------------------------------------------------------------------------------------ */

/* Largest model file, in bytes (2 GiB; a model of the paper's 216 views and 24,004
 * demonstrations at grid size 50 takes 15 MB). The size grows with views × grid_size² and with
 * classes² × views (the one-against-one tables): grasp_train refuses, before any work, a
 * dataset whose model could exceed it (GRASP_E_INVALID_ARGUMENT, naming the sizes), and
 * grasp_model_load refuses a larger file (GRASP_E_CORRUPT). */
#define GRASP_MAX_MODEL_BYTES ((uint64_t)1 << 31)

/* Write the trained model to `path` (UTF-8 file name). The file is written beside its
 * destination under a temporary name, flushed to disk and renamed over `path`: a crash at
 * any moment leaves either the old file or the new one, complete. The temporary name
 * (".grasp-tmp.<pid>.<n>") does not grow with `path`, and temporaries that killed processes
 * left in that folder are removed by the next save into it.
 * Thread safety: may run concurrently with orient calls on the context.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_NOT_TRAINED, GRASP_E_IO. */
GRASP_API int grasp_model_save(const grasp_ctx *ctx, const char *path);

/* Replace the context's model with the one in `path`. Every field is checked: a truncated,
 * corrupted or foreign file is refused and the context keeps its previous model. Files of
 * older formats load: format 4 (before API minor 7) without class probabilities
 * (grasp_orient_result.class_probability −1), format 3 also without a training camera,
 * format 2 also with the smallest object's defaults; formats before 6 without the concavity
 * cut (grasp_preprocess_options.concavity_angle 0, as they were trained); grasp_model_save
 * writes format 6.
 * Thread safety: must not overlap any other call on the same context.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_IO (cannot open or read), GRASP_E_CORRUPT
 *         (truncated, checksum mismatch, impossible value), GRASP_E_VERSION (a newer format,
 *         or format 1, whose layer-1 features were taken on the pixel grid instead of the
 *         canonical view: train such a model again from its dataset),
 *         GRASP_E_NO_MEMORY. */
GRASP_API int grasp_model_load(grasp_ctx *ctx, const char *path);

/* ------------------------------------------------------------------------------------------ */
/* Drivers                                                                                    */
/* ------------------------------------------------------------------------------------------ */

/* grasp_camera and grasp_arm (declared with the context above) are opened and used through
 * the grasp_camera_* and grasp_arm_* functions below. */

/* Finding a driver. `path_or_name` is either a path (it contains a '/': only that file is
 * tried) or a driver name such as "arm_dh" or "camera_files", looked up as grasp_<name>.so,
 * libgrasp_<name>.so and <name>.so (or the name itself when it ends in ".so") in, in order:
 *   1. each folder of the environment variable GRASP_PLUGIN_PATH (':'-separated);
 *   2. the plugin folder next to the loaded library (<dir of libgrasp.so.1>/grasp/plugins);
 *   3. the installed plugin folder (<prefix>/<libdir>/grasp/plugins);
 *   4. the build tree's plugin folder (for running tests and tools uninstalled).
 * The first file that exists is loaded (dlopen, RTLD_NOW | RTLD_LOCAL) and must pass the
 * handshake of plugin.h; a file that fails it is not skipped over, so a broken driver is
 * reported rather than silently shadowed.
 *
 * Refusals and their codes (the message names the file and says which check failed):
 *   GRASP_E_PLUGIN    no such file or driver name (the message lists the folders searched), not a
 *                     loadable shared object, no entry symbol, a table smaller than the first
 *                     version's, a mandatory entry NULL, empty name or version;
 *   GRASP_E_VERSION   the driver returned no table for this host's plugin ABI, or a table with a
 *                     different ABI major;
 *   and whatever the driver's open() reports (GRASP_E_INVALID_ARGUMENT for a bad
 *   configuration, GRASP_E_IO for an unreadable file, GRASP_E_PLUGIN otherwise).
 *
 * Every value a driver returns is checked: wrong sizes, NULL buffers, NaN or non-rigid poses,
 * joints outside the limits give GRASP_E_PLUGIN with a message naming the driver and the
 * entry, never a crash. Driver failures carry the driver's own last_error text.
 *
 * Threads: a camera or arm handle may be used by several threads at once; calls into one
 * driver handle are serialised by the library.
 *
 * Two modes (API minor 5), chosen per open with grasp_camera_open_v2 / grasp_arm_open_v2:
 *   in process  (the default, and grasp_camera_open / grasp_arm_open): the driver is dlopen()ed
 *               into the caller's process. Fastest; but a driver that crashes, aborts or calls
 *               exit() takes the process with it, and one that hangs hangs its caller. Use it
 *               for drivers you trust: the shipped ones, or yours once they pass
 *               `grasp plugin check`.
 *   isolated    the driver runs in a child process the library starts (grasp-driver-host,
 *               installed beside the drivers; GRASP_DRIVER_HOST names another). The same
 *               checks apply to everything it returns. When the driver crashes, exits or does
 *               not answer within the options' timeout (the child is then killed), the call
 *               returns GRASP_E_PLUGIN with a message naming the driver, the call and the
 *               signal or exit status; every later call on that handle fails the same way,
 *               and the caller goes on: close the handle and open it again. Frames cross by
 *               shared memory (one copy of the pixels per capture, in the child); joints and
 *               poses by a socket, one round trip per call. Costs measured by grasp_bench's
 *               BM_Driver_* (bench/RESULTS.md). Use it for drivers in development, drivers of
 *               others, and wherever the host must stay up (a robot's planning process). The
 *               library's numeric IK calls fk many times per solve: with a driver without its
 *               own ik, isolated IK costs that many round trips. */

/* Longest configuration text accepted by the open functions, in bytes. */
#define GRASP_MAX_CONFIG_LENGTH (1u << 20)

/* How a driver is run (see the two modes above). */
#define GRASP_DRIVER_IN_PROCESS 0
#define GRASP_DRIVER_ISOLATED 1

typedef struct grasp_driver_options {
  uint32_t struct_size;        /* sizeof(grasp_driver_options) */
  uint32_t mode;               /* GRASP_DRIVER_IN_PROCESS (default) or GRASP_DRIVER_ISOLATED */
  /* Isolated mode: the longest wait for the child, milliseconds, 1..86400000 (0: default).
   * A driver slower than this is treated as hung: its process is killed. */
  uint32_t open_timeout_ms;    /* loading the driver and its open(). Default 30000 */
  uint32_t call_timeout_ms;    /* describe, capture, fk, ik, read_joints, teach. Default 10000 */
  uint32_t motion_timeout_ms;  /* move_to (an arm's motion). Default 300000 */
  uint32_t reserved0;          /* 0 */
} grasp_driver_options;

#define GRASP_DRIVER_OPTIONS_INIT {sizeof(grasp_driver_options), GRASP_DRIVER_IN_PROCESS, 0, 0, 0, 0}

/* Set *options to GRASP_DRIVER_OPTIONS_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION (see grasp_frame_init). */
GRASP_API int grasp_driver_options_init(grasp_driver_options *options, uint32_t struct_size);

/* A camera's description (grasp_camera_describe). */
typedef struct grasp_camera_info {
  uint32_t struct_size;        /* sizeof(grasp_camera_info) */
  uint32_t width;              /* pixels per row of every captured frame */
  uint32_t height;             /* rows */
  uint32_t coords;             /* GRASP_COORDS_BASE when the camera knows its extrinsics, else
                                  GRASP_COORDS_SENSOR (camera optical frame: x right, y down,
                                  z forward; "up" is estimated from the data) */
  uint32_t has_intrinsics;     /* 1 when fx, fy, cx, cy are known, else 0 */
  uint32_t has_extrinsics;     /* 1 when extrinsics is known, else 0 */
  double fx, fy, cx, cy;       /* pinhole intrinsics, pixels */
  double extrinsics[16];       /* camera-to-base pose, 4x4 row-major (identity when unknown) */
  const char *driver_name;     /* borrowed: valid until grasp_camera_close */
  const char *driver_version;  /* borrowed: valid until grasp_camera_close */
  const char *driver_path;     /* file that was loaded; borrowed: until grasp_camera_close */
  /* API minor 5. */
  uint32_t isolated;           /* 1: the driver runs in a child process (GRASP_DRIVER_ISOLATED) */
  int32_t driver_pid;          /* that process's id, or 0 in process */
} grasp_camera_info;

#define GRASP_CAMERA_INFO_INIT                                                                 \
  {sizeof(grasp_camera_info), 0, 0, GRASP_COORDS_SENSOR, 0, 0, 0.0, 0.0, 0.0, 0.0,             \
   {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}, NULL, NULL, NULL, 0, 0}

/* Set *info to GRASP_CAMERA_INFO_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION (see grasp_frame_init). */
GRASP_API int grasp_camera_info_init(grasp_camera_info *info, uint32_t struct_size);

/* Load a camera driver (see "Finding a driver") and open a camera with it.
 *   path_or_name  driver file or name, e.g. "camera_files".
 *   config_json   the driver's configuration, a JSON text (NULL means "{}"), at most
 *                 GRASP_MAX_CONFIG_LENGTH bytes; copied. For camera_files, e.g.
 *                 {"path": "captures/blue_mug", "extrinsics": [16 numbers, row-major]}.
 *   out           receives the camera; the caller owns it (grasp_camera_close).
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_PLUGIN, GRASP_E_VERSION, GRASP_E_IO,
 *         GRASP_E_NO_MEMORY (see "Finding a driver"). */
GRASP_API int grasp_camera_open(const char *path_or_name, const char *config_json,
                                grasp_camera **out);

/* grasp_camera_open with options (API minor 5): options->mode GRASP_DRIVER_ISOLATED runs the
 * driver in a child process (see "Drivers" above). options NULL: in process, as
 * grasp_camera_open. Errors: as grasp_camera_open; GRASP_E_PLUGIN also when the child cannot be
 * started (grasp-driver-host not found: the message lists where it was looked for) or dies or
 * hangs while loading or opening. */
GRASP_API int grasp_camera_open_v2(const char *path_or_name, const char *config_json,
                                   const grasp_driver_options *options, grasp_camera **out);

/* Describe the camera into *out_info (out_info->struct_size set by the caller; only that many
 * bytes are written). Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION, GRASP_E_PLUGIN. */
GRASP_API int grasp_camera_describe(grasp_camera *camera, grasp_camera_info *out_info);

/* Capture the next frame. *out_frame (out_frame->struct_size set by the caller) receives a
 * description of driver-owned pixels: borrowed, valid until the next grasp_camera_capture or
 * grasp_camera_close on this camera, whichever thread makes it. Its coords are as described,
 * NaN marks pixels without a measurement; it can be passed to any function taking a frame.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION, GRASP_E_IO (a recorded file could not be
 *         read), GRASP_E_PLUGIN (the driver failed, delivered an inconsistent frame, or has no
 *         more frames). On error *out_frame is untouched and the previous frame is released. */
GRASP_API int grasp_camera_capture(grasp_camera *camera, grasp_frame *out_frame);

/* Close a camera and release the driver's buffers. NULL is a no-op. No other call on this
 * camera may be running. Like free(), it must be called once per
 * handle: a second call on the freed pointer is undefined (it may crash the process); set
 * your pointer to NULL after it. */
GRASP_API void grasp_camera_close(grasp_camera *camera);

/* An arm's description (grasp_arm_describe); GRASP_MAX_DOF is defined with orienting above. */
typedef struct grasp_arm_info {
  uint32_t struct_size;        /* sizeof(grasp_arm_info) */
  uint32_t dof;                /* number of joints, 1..GRASP_MAX_DOF */
  double lower[GRASP_MAX_DOF]; /* joint limits, radians (metres for prismatic joints); */
  double upper[GRASP_MAX_DOF]; /* the first dof entries are used, lower < upper */
  double base[16];             /* arm base (kinematic frame 0) in the base frame, 4x4 */
  double tool[16];             /* tool frame (ARCHITECTURE §2) relative to the flange, 4x4 */
  uint32_t driver_ik;          /* 1: the driver solves IK; 0: the library's numeric solver */
  uint32_t can_set_teach_joints; /* 1: grasp_arm_teach_set_joints is supported */
  const char *driver_name;     /* borrowed: valid until grasp_arm_close */
  const char *driver_version;  /* borrowed: valid until grasp_arm_close */
  const char *driver_path;     /* borrowed: valid until grasp_arm_close */
  /* API minor 5. */
  uint32_t isolated;           /* 1: the driver runs in a child process (GRASP_DRIVER_ISOLATED) */
  int32_t driver_pid;          /* that process's id, or 0 in process */
} grasp_arm_info;

#define GRASP_ARM_INFO_INIT                                                                    \
  {sizeof(grasp_arm_info), 0, {0}, {0},                                                        \
   {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1},                                           \
   {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}, 0, 0, NULL, NULL, NULL, 0, 0}

/* Set *info to GRASP_ARM_INFO_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION (see grasp_frame_init). */
GRASP_API int grasp_arm_info_init(grasp_arm_info *info, uint32_t struct_size);

/* Load an arm driver (see "Finding a driver") and open an arm with it.
 *   path_or_name  driver file or name, e.g. "arm_dh".
 *   config_json   as for grasp_camera_open. For arm_dh, e.g. {"preset": "wam7"}.
 *   out           receives the arm; the caller owns it (grasp_arm_close).
 * Errors: as for grasp_camera_open. */
GRASP_API int grasp_arm_open(const char *path_or_name, const char *config_json, grasp_arm **out);

/* grasp_arm_open with options (API minor 5), as grasp_camera_open_v2. */
GRASP_API int grasp_arm_open_v2(const char *path_or_name, const char *config_json,
                                const grasp_driver_options *options, grasp_arm **out);

/* Describe the arm into *out_info (out_info->struct_size set by the caller).
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION. */
GRASP_API int grasp_arm_describe(grasp_arm *arm, grasp_arm_info *out_info);

/* (API minor 10) Name of joint `index` (0 <= index < dof), e.g. for sensor_msgs/JointState:
 * the driver's own name for it (arm_urdf: the URDF's <joint name>; arm_dh: its configuration's
 * "joint_names"), or "joint_<index+1>" when the driver does not name its joints (plugin.h's
 * joint_name). Printable ASCII without spaces, distinct per joint, at most 255 bytes.
 * *out_name is borrowed: valid until grasp_arm_close. Same answer in process and isolated (the
 * names are read once, at open). Thread-safe.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, index out of range; *out_name untouched). */
GRASP_API int grasp_arm_joint_name(grasp_arm *arm, uint32_t index, const char **out_name);

/* Forward kinematics: out_pose (4x4 row-major) receives the tool pose in the base frame for
 * joints q[0..q_count) (q_count must equal the arm's dof; q may lie outside the limits).
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, wrong q_count, non-finite q), GRASP_E_PLUGIN. */
GRASP_API int grasp_arm_fk(grasp_arm *arm, const double *q, uint32_t q_count, double *out_pose);

/* Inverse kinematics: out_q[0..q_count) receives joints within the limits whose forward
 * kinematics is `pose` (tool pose in the base frame, 4x4 row-major, rigid), preferring the
 * solution nearest `seed` (q_count values, or NULL for the arm's current joints). It does not
 * move the arm. The driver's own solver is used when it has one (its answer is checked against
 * fk), else the library's: damped least squares over the driver's fk with a finite-difference
 * Jacobian, restarted from several seeds, converged to 1e-9 m and 1e-9 rad (see README).
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, wrong q_count, a pose that is not rigid),
 *         GRASP_E_UNREACHABLE (no in-limit solution found), GRASP_E_PLUGIN. */
GRASP_API int grasp_arm_ik(grasp_arm *arm, const double *pose, const double *seed,
                           double *out_q, uint32_t q_count);

/* Current joints into out_q[0..q_count) (in teach mode: where the operator moved the arm).
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_PLUGIN. */
GRASP_API int grasp_arm_read_joints(grasp_arm *arm, double *out_q, uint32_t q_count);

/* Move to joints q[0..q_count) (within the limits); returns when the driver reports the motion
 * finished. Errors: GRASP_E_INVALID_ARGUMENT (NULL, wrong count, non-finite or outside the
 * limits), GRASP_E_PLUGIN (driver failure, or the arm is in teach mode). */
GRASP_API int grasp_arm_move_to(grasp_arm *arm, const double *q, uint32_t q_count);

/* Teach mode on (nonzero) or off (0). In teach mode an operator moves the arm by hand (as the
 * paper's gravity-compensation mode) to record demonstrations; grasp_arm_move_to is refused
 * and grasp_arm_read_joints reports where the arm was moved. Errors: GRASP_E_INVALID_ARGUMENT,
 * GRASP_E_PLUGIN. */
GRASP_API int grasp_arm_teach(grasp_arm *arm, int on);

/* Teach mode only, for simulated arms (info.can_set_teach_joints): set the joints from outside,
 * as an operator moving the arm would (q within the limits). Errors: GRASP_E_INVALID_ARGUMENT,
 * GRASP_E_PLUGIN (not in teach mode, or the driver does not support it). */
GRASP_API int grasp_arm_teach_set_joints(grasp_arm *arm, const double *q, uint32_t q_count);

/* Close an arm (it is left where it is). NULL is a no-op. No other call on it may be running. Like free(), it must be called once per
 * handle: a second call on the freed pointer is undefined (it may crash the process); set
 * your pointer to NULL after it. */
GRASP_API void grasp_arm_close(grasp_arm *arm);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* GRASP_GRASP_H */
