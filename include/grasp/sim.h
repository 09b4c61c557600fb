/*
 * grasp simulator — a simulated table-top world to train, run and measure the method without a
 * robot (ARCHITECTURE §6, §7). C99.
 *
 * A scene holds a table, one object standing on it at (x, y, θ_z), a stereo camera and an arm
 * base placement. From a scene you can
 *   - render what the camera sees: organized xyz in the base frame (a grasp_frame for
 *     grasp_orient / grasp_dataset_add_view), a colour image and a per-pixel label image, with
 *     a stereo noise model (grasp_sim_render);
 *   - check whether a hand pose would grasp the object, and why not (grasp_sim_check_grasp);
 *   - have a simulated teacher demonstrate many valid grasps (grasp_sim_teach);
 * and in one call generate the paper's whole training set into a grasp_dataset
 * (grasp_sim_generate_dataset).
 *
 * Conventions: those of grasp.h (units metres/radians, base frame z up / x forward / y left,
 * 4x4 row-major poses, int status codes with grasp_error_message(), versioned structs with
 * struct_size + *_INIT + *_init(), outputs untouched on error, no exception crosses the ABI).
 * In addition:
 * Object frame  z up, the object resting on z = 0, origin at the centre of its footprint: a
 *               placement (x, y, θ) puts that origin at (x, y, table height), rotated by θ
 *               about z.
 * Camera frame  the optical frame of the left (reference) camera: x right, y down, z forward.
 * Tool frame    origin at the centre of the palm face; z = approach, y = finger closing
 *               direction, x = y × z (grasp.h "Tool frame").
 * Threads       objects are immutable once created and may be shared by any number of threads
 *               and scenes. Functions taking a `const grasp_sim_scene *` (rendering, grasp
 *               check, teacher, getters) may run concurrently on one scene; the setters need
 *               exclusive access to it.
 * Determinism   every randomised function takes a seed; the same inputs and seed give
 *               bit-identical outputs on the same build (the simulator uses its own PRNG, not
 *               the C++ standard library's distributions).
 */
#ifndef GRASP_SIM_H
#define GRASP_SIM_H

#include <grasp/grasp.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------------------------ */
/* Objects                                                                                    */
/* ------------------------------------------------------------------------------------------ */

/* An immutable triangle mesh in the object frame, with a name and the grasp families the
 * teacher demonstrates on it. Scenes keep their own reference: an object may be destroyed
 * while scenes that hold it live on. */
typedef struct grasp_sim_object grasp_sim_object;

/* Which group a built-in object belongs to. */
#define GRASP_SIM_SET_TRAINING 0 /* the paper's six training objects */
#define GRASP_SIM_SET_NOVEL 1    /* the paper's eight novel objects */
#define GRASP_SIM_SET_MESH 2     /* loaded from a file */

/* The built-in library: procedural analogues of the paper's objects, sized like the real
 * ones. Training: "coffee_can", "drill" (standing on its battery), "mouthwash", "mug" (with
 * handle), "detergent" (jug with handle), "plastic_bottle". Novel: "dvd_case", "drill2",
 * "shampoo", "mug2", "detergent2", "water_bottle", "salt", "box". */
typedef struct grasp_sim_builtin_info {
  uint32_t struct_size;   /* sizeof(grasp_sim_builtin_info) */
  uint32_t set;           /* GRASP_SIM_SET_TRAINING or GRASP_SIM_SET_NOVEL */
  const char *name;       /* static storage */
  const char *similar_to; /* novel objects: the training object it resembles (the paper's
                             "similar novel objects"), "" when completely novel; static */
  uint32_t demos_per_view; /* demonstrations the teacher records per view by default */
  uint32_t symmetry;       /* rotational symmetry about the vertical, for scoring rotation
                              estimates: 0 a solid of revolution (rotation not observable),
                              n ≥ 1 a turn by 360°/n maps it onto itself (1: asymmetric).
                              2 also for a body that a half turn maps onto itself while a
                              small part does not (the detergent jug's handle and cap): the
                              paper's "partially symmetric" objects (Fig. 9). API minor 2:
                              a library of minor 1 leaves it 0 */
} grasp_sim_builtin_info;

#define GRASP_SIM_BUILTIN_INFO_INIT {sizeof(grasp_sim_builtin_info), 0, NULL, NULL, 0, 0}

/* Set *info to GRASP_SIM_BUILTIN_INFO_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, struct_size too small), GRASP_E_VERSION. */
GRASP_API int grasp_sim_builtin_info_init(grasp_sim_builtin_info *info, uint32_t struct_size);

/* Number of built-in objects (14). Errors: GRASP_E_INVALID_ARGUMENT (out_count NULL). */
GRASP_API int grasp_sim_builtin_count(uint32_t *out_count);

/* Describe built-in object `index` (0-based: the six training objects first, in the order
 * above). out_info->struct_size must be set; only that many bytes are written.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, index out of range), GRASP_E_VERSION. */
GRASP_API int grasp_sim_builtin_info_get(uint32_t index, grasp_sim_builtin_info *out_info);

/* The error of a rotation estimate about the vertical, for scoring layer 2 as the paper's
 * Fig. 9 does (API minor 5): the smallest turn from `estimate` to `truth` (radians), counting
 * turns by 2π/symmetry as none (grasp_sim_builtin_info.symmetry: 1 asymmetric, 2 partially
 * symmetric); radians in [0, π/symmetry]. −1 for symmetry 0 (a solid of revolution: rotation is
 * not observable). Never fails; non-finite angles give NaN. */
GRASP_API double grasp_sim_rotation_error(double estimate, double truth, uint32_t symmetry);

/* Create built-in object `name` (see above). The caller owns *out (grasp_sim_object_destroy).
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, unknown name: the message lists the valid ones),
 *         GRASP_E_NO_MEMORY. */
GRASP_API int grasp_sim_object_create_builtin(grasp_sim_object **out, const char *name);

/* Flags of grasp_sim_object_load. */
#define GRASP_SIM_LOAD_RECENTER 1u /* after the correction, translate the mesh so it rests on
                                      z = 0 with the centre of its x-y bounds at the origin */

/* Load a triangle mesh (OBJ, PLY, STL and the other formats Assimp reads; textures and
 * materials are ignored, the mesh is drawn in one grey) as an object named `name` (NULL: the
 * file name without directory and extension).
 *   correction  optional (NULL: identity): 4x4 row-major affine transform applied to every
 *               vertex first, in the file's units — e.g. a rotation that stands up a scan lying
 *               on its side (the YCB drill) or a 0.001 scale for a file in millimetres. Its
 *               3x3 part must be invertible and its last row 0 0 0 1.
 *   flags       0 or GRASP_SIM_LOAD_RECENTER.
 * Grasp families for the teacher are derived from the mesh's bounds (side grasps around the
 * vertical line through its footprint centre, top grasps), 333 demonstrations per view.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL path or out, bad correction or flags),
 *         GRASP_E_IO (unreadable file, unknown format, no triangles), GRASP_E_NO_MEMORY. */
GRASP_API int grasp_sim_object_load(grasp_sim_object **out, const char *path, const char *name,
                                    const double correction[16], uint32_t flags);

/* Create an object from caller arrays (copied): `vertex_count` xyz triples (metres, object
 * frame) and `triangle_count` index triples (0-based, each < vertex_count).
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, zero counts, an index out of range, non-finite
 *         vertex, name NULL/empty/longer than GRASP_MAX_NAME_LENGTH), GRASP_E_NO_MEMORY. */
GRASP_API int grasp_sim_object_create_mesh(grasp_sim_object **out, const char *name,
                                           const double *vertices, uint32_t vertex_count,
                                           const uint32_t *triangles, uint32_t triangle_count);

/* Release an object. NULL is a no-op. Scenes holding it keep their own reference. Like free(), once per handle:
 * a second call on the freed pointer is undefined. */
GRASP_API void grasp_sim_object_destroy(grasp_sim_object *object);

/* The object's name; *out_name is borrowed, valid until the object is destroyed.
 * Errors: GRASP_E_INVALID_ARGUMENT. */
GRASP_API int grasp_sim_object_name(const grasp_sim_object *object, const char **out_name);

/* Triangle count and axis-aligned bounds in the object frame (metres). Any out pointer may
 * be NULL. Errors: GRASP_E_INVALID_ARGUMENT (object NULL). */
GRASP_API int grasp_sim_object_geometry(const grasp_sim_object *object, uint32_t *out_triangles,
                                        double out_min[3], double out_max[3]);

/* Write the object's mesh (object frame, metres) as a Wavefront OBJ file.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_IO. */
GRASP_API int grasp_sim_object_save_obj(const grasp_sim_object *object, const char *path);

/* The real object's mass (API minor 9), kg: what a physics engine gives the object
 * (grasp/physics.h) instead of assuming a density. 0 (every object's default) means not
 * known. Nothing else in libgrasp uses it: the renderer, the teacher and the grasp check are
 * geometric. Setting it gives this handle a new copy of the object: scenes that already hold
 * the object keep the mass it had when they were given it; objects are otherwise immutable,
 * so do not set it while another thread uses the same handle.
 * Errors: GRASP_E_INVALID_ARGUMENT (object NULL, kg negative, not finite or over 1000). */
GRASP_API int grasp_sim_object_set_mass(grasp_sim_object *object, double kg);

/* The object's mass, kg, into *out_kg (0: not known). Errors: GRASP_E_INVALID_ARGUMENT (NULL). */
GRASP_API int grasp_sim_object_mass(const grasp_sim_object *object, double *out_kg);

/* A folder of meshes (API minor 11), read as `grasp simulate|demo --mesh-dir DIR` reads one:
 * one object per DIR/NAME/textured.obj (or DIR/NAME/google_16k/textured.obj, a YCB scan as
 * downloaded) and per DIR/NAME.obj|.ply|.stl, named NAME (its class name), in name order.
 * Meshes named *power_drill* are stood up (+90° about x: the YCB drill lies on its side);
 * every mesh is rested on z = 0 with its footprint centred (GRASP_SIM_LOAD_RECENTER).
 * DIR/masses.csv ("name,mass_kg" lines; '#' comments and a "name,..." header skipped) gives
 * the objects it names their masses (grasp_sim_object_set_mass); it may name only meshes of
 * the folder.
 * The folder's listing and masses are read once, at open; meshes are read at load. A handle
 * is immutable: any number of threads may use one at once. */
typedef struct grasp_sim_mesh_folder grasp_sim_mesh_folder;

/* Read folder `dir`. The caller owns *out (grasp_sim_mesh_folder_close).
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL), GRASP_E_IO (the folder cannot be read or listed,
 *         holds no mesh, two meshes of one name or a name longer than GRASP_MAX_NAME_LENGTH,
 *         or has a masses.csv line it cannot read (the message names the file and line) or
 *         naming no mesh of the folder), GRASP_E_NO_MEMORY. */
GRASP_API int grasp_sim_mesh_folder_open(grasp_sim_mesh_folder **out, const char *dir);

/* Release a folder. NULL is a no-op; once per handle, like free(). Objects loaded from it
 * are not affected. */
GRASP_API void grasp_sim_mesh_folder_close(grasp_sim_mesh_folder *folder);

/* Number of meshes in the folder (at least 1). Errors: GRASP_E_INVALID_ARGUMENT (NULL). */
GRASP_API int grasp_sim_mesh_folder_count(const grasp_sim_mesh_folder *folder, uint32_t *out_count);

/* The name of mesh `index` (0 .. count-1, name order); *out_name is borrowed, valid until the
 * folder is closed. Errors: GRASP_E_INVALID_ARGUMENT (NULL, index out of range). */
GRASP_API int grasp_sim_mesh_folder_name(const grasp_sim_mesh_folder *folder, uint32_t index,
                                         const char **out_name);

/* Load the mesh named `name` as an object (stood up where the rules above say, rested, its
 * mass set). The caller owns *out (grasp_sim_object_destroy).
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL; no mesh of that name: the message lists the
 *         folder's names; a mesh with a non-finite vertex), GRASP_E_IO (the mesh file cannot
 *         be read or holds no triangles), GRASP_E_NO_MEMORY. */
GRASP_API int grasp_sim_mesh_folder_load(const grasp_sim_mesh_folder *folder, const char *name,
                                         grasp_sim_object **out);

/* ------------------------------------------------------------------------------------------ */
/* Cameras                                                                                    */
/* ------------------------------------------------------------------------------------------ */

/* A pinhole stereo camera: intrinsics of the left (reference) image, the baseline the noise
 * model needs, and the pose of its optical frame in the base frame. Pixel (u, v) has its
 * centre at image coordinates (u, v); a point (x, y, z) of the optical frame projects to
 * (fx x / z + cx, fy y / z + cy). */
typedef struct grasp_sim_camera {
  uint32_t struct_size; /* sizeof(grasp_sim_camera) */
  uint32_t width;       /* pixels, 1..GRASP_MAX_FRAME_SIDE */
  uint32_t height;      /* pixels, 1..GRASP_MAX_FRAME_SIDE */
  uint32_t reserved;    /* must be 0 */
  double fx, fy;        /* focal lengths, pixels, > 0 */
  double cx, cy;        /* principal point, pixels */
  double baseline;      /* metres between the left and right cameras, > 0 */
  double pose[16];      /* optical frame in the base frame, 4x4 row-major rigid transform */
  double min_depth;     /* the stereo matcher's range along the optical axis, metres: */
  double max_depth;     /*   0 < min_depth < max_depth; outside it nothing is measured */
} grasp_sim_camera;

/* The default, preset "bumblebee2_head": a Point Grey BumbleBee2 (BB2-03S2C-60: 640x480,
 * 6 mm lens, 7.4 um pixels → f = 810.8 px, 43° horizontal field of view; 12 cm baseline) on
 * the robot's head 0.70 m above the table, straight above the arm base, pitched 45° down: its
 * optical axis meets the scene at (0.60, 0, 0.10), 0.85 m away. Matching range 0.3..4 m. */
#define GRASP_SIM_SQRT1_2 0.70710678118654752440
#define GRASP_SIM_CAMERA_INIT                                                                  \
  {sizeof(grasp_sim_camera),                                                                   \
   640u,                                                                                       \
   480u,                                                                                       \
   0u,                                                                                         \
   810.8,                                                                                      \
   810.8,                                                                                      \
   319.5,                                                                                      \
   239.5,                                                                                      \
   0.12,                                                                                       \
   {0.0, -GRASP_SIM_SQRT1_2, GRASP_SIM_SQRT1_2, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0,                 \
    -GRASP_SIM_SQRT1_2, -GRASP_SIM_SQRT1_2, 0.70, 0.0, 0.0, 0.0, 1.0},                         \
   0.3,                                                                                        \
   4.0}

/* Set *camera to GRASP_SIM_CAMERA_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, struct_size too small), GRASP_E_VERSION. */
GRASP_API int grasp_sim_camera_init(grasp_sim_camera *camera, uint32_t struct_size);

/* Fill *camera (its struct_size set by the caller) with a preset: "bumblebee2_head" (the
 * default above), "bumblebee2_wide_head" (the same with the 3.8 mm lens: f = 513.5 px, 66°)
 * or "realsense_d435" (an Intel RealSense D435, depth aligned to colour at 640x480: f = 615 px,
 * 50 mm baseline, range 0.17..3 m; 0.30 m above the table looking 28.5° down at (0.60, 0,
 * 0.05) from 0.52 m, like the RealSense captures of data/captures; pair it with the noise
 * preset "active_stereo").
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, unknown name), GRASP_E_VERSION. */
GRASP_API int grasp_sim_camera_preset(grasp_sim_camera *camera, const char *name);

/* Set camera->pose to look from `eye` at `target` (base frame, metres) with the image's up
 * towards +z; other fields are kept. camera->struct_size must be set.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, eye == target, vertical view, non-finite),
 *         GRASP_E_VERSION. */
GRASP_API int grasp_sim_camera_look_at(grasp_sim_camera *camera, const double eye[3],
                                       const double target[3]);

/* API minor 6: a camera like the one `geometry` describes — a capture's (grasp_measure_camera)
 * or the one a dataset or model records —, to simulate training data for that rig: the image
 * size and intrinsics (skew dropped); the pose relative to the object as measured
 * (geometry->camera_in_object, with the object's table frame at `position` on the table top
 * of `scene`, its x along the base frame's +x: the camera looks along +x, as the head camera
 * does); a matching range from half the nearest to twice the farthest measured depth (a GIVEN
 * geometry's range as it is). camera->baseline and camera->struct_size are read (the rest is
 * replaced): set them, e.g. by grasp_sim_camera_init, first.
 *   scene     table height (NULL: the defaults).
 *   position  x, y of where the objects stand, base frame (NULL: (0.6, 0), the training
 *             position of grasp_sim_dataset_options).
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, geometry->source NONE, a geometry or camera out of
 *         range), GRASP_E_VERSION. */
struct grasp_sim_scene_options; /* below */
GRASP_API int grasp_sim_camera_like(const grasp_camera_geometry *geometry,
                                    const struct grasp_sim_scene_options *scene,
                                    const double position[2], grasp_sim_camera *camera);

/* ------------------------------------------------------------------------------------------ */
/* Scenes                                                                                     */
/* ------------------------------------------------------------------------------------------ */

typedef struct grasp_sim_scene grasp_sim_scene;

typedef struct grasp_sim_scene_options {
  uint32_t struct_size;   /* sizeof(grasp_sim_scene_options) */
  uint32_t reserved;      /* must be 0 */
  double table_height;    /* z of the table top in the base frame, metres; default 0 (the arm
                             is mounted on the table top at the base-frame origin) */
  double table_center[2]; /* x, y of the table top's centre; default (0.6, 0) */
  double table_size[2];   /* extent along x and y, metres, > 0; default (1.0, 1.4) */
  const char *arm;        /* arm preset: "wam" (default, NULL means "wam"), "panda", "ur5" */
} grasp_sim_scene_options;

#define GRASP_SIM_SCENE_OPTIONS_INIT                                                           \
  {sizeof(grasp_sim_scene_options), 0u, 0.0, {0.6, 0.0}, {1.0, 1.4}, NULL}

/* Set *options to GRASP_SIM_SCENE_OPTIONS_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION. */
GRASP_API int grasp_sim_scene_options_init(grasp_sim_scene_options *options, uint32_t struct_size);

/* Create a scene: the table of `options` (NULL: defaults), no object, the default camera
 * (GRASP_SIM_CAMERA_INIT) and the arm preset's base placement. The caller owns *out
 * (grasp_sim_scene_destroy).
 * Errors: GRASP_E_INVALID_ARGUMENT (bad options, unknown arm), GRASP_E_VERSION,
 *         GRASP_E_NO_MEMORY. */
GRASP_API int grasp_sim_scene_create(grasp_sim_scene **out, const grasp_sim_scene_options *options);

/* Release a scene. NULL is a no-op. Like free(), once per handle:
 * a second call on the freed pointer is undefined. */
GRASP_API void grasp_sim_scene_destroy(grasp_sim_scene *scene);

/* Stand `object` on the table with its origin at (x, y) (base frame, metres) rotated by
 * `theta` (radians) about z; replaces the previous object. The scene keeps its own reference.
 * object NULL removes the object.
 * Errors: GRASP_E_INVALID_ARGUMENT (scene NULL, non-finite placement, (x, y) off the table). */
GRASP_API int grasp_sim_scene_set_object(grasp_sim_scene *scene, const grasp_sim_object *object,
                                         double x, double y, double theta);

/* The object's pose (object frame in the base frame, 4x4 row-major) into out_pose[16].
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL), GRASP_E_NO_OBJECT (the scene has no object). */
GRASP_API int grasp_sim_scene_object_pose(const grasp_sim_scene *scene, double out_pose[16]);

/* Put `object` at an arbitrary rigid `pose` (API minor 9; object frame in the base frame,
 * 4x4 row-major) instead of standing it on the table: a state from a physics engine (a
 * lifted, tilted object) to render. Nothing checks that it rests on or clears the table.
 * grasp_sim_scene_object_pose returns `pose`; the placement (x, y of the origin, theta the
 * heading of the object's x axis about z) is derived from it. The scene keeps its own reference.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, a pose that is not a rigid transform). */
GRASP_API int grasp_sim_scene_set_object_pose(grasp_sim_scene *scene, const grasp_sim_object *object,
                                              const double pose[16]);

/* The mass of the scene's object (API minor 9; grasp_sim_object_mass when it was placed), kg,
 * 0 when not known. Errors: GRASP_E_INVALID_ARGUMENT (NULL), GRASP_E_NO_OBJECT. */
GRASP_API int grasp_sim_scene_object_mass(const grasp_sim_scene *scene, double *out_kg);

/* The scene's object mesh, object frame, metres (API minor 8; what a physics engine or a
 * viewer needs to build the object the renderer and the grasp check use): *out_vertices
 * points to *out_vertex_count x 3 doubles (x, y, z per vertex), *out_triangles to
 * *out_triangle_count x 3 vertex indices, counter-clockwise seen from outside for a mesh
 * with outward normals. Both arrays are borrowed: valid until the scene's object is replaced
 * or removed or the scene is destroyed; the scene is not modified. Any out pointer may be
 * NULL.
 * Errors: GRASP_E_INVALID_ARGUMENT (scene NULL), GRASP_E_NO_OBJECT (no object). */
GRASP_API int grasp_sim_scene_object_mesh(const grasp_sim_scene *scene, const double **out_vertices,
                                          uint32_t *out_vertex_count, const uint32_t **out_triangles,
                                          uint32_t *out_triangle_count);

/* The scene's table (API minor 8): the top's height (z, base frame), its centre (x, y) and
 * its extent along x and y, metres. Any out pointer may be NULL.
 * Errors: GRASP_E_INVALID_ARGUMENT (scene NULL). */
GRASP_API int grasp_sim_scene_table(const grasp_sim_scene *scene, double *out_height,
                                    double out_center[2], double out_size[2]);

/* Replace the scene's camera (copied). Errors: GRASP_E_INVALID_ARGUMENT (NULL, invalid
 * intrinsics, size, depth range or a pose that is not a rigid transform), GRASP_E_VERSION. */
GRASP_API int grasp_sim_scene_set_camera(grasp_sim_scene *scene, const grasp_sim_camera *camera);

/* The scene's camera into *out_camera (its struct_size set by the caller; only that many
 * bytes are written). Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION. */
GRASP_API int grasp_sim_scene_get_camera(const grasp_sim_scene *scene,
                                         grasp_sim_camera *out_camera);

/* The arm placement (chosen at grasp_sim_scene_create): *out_preset (borrowed, valid until the
 * scene is destroyed) and out_base_pose[16], the pose of the arm's kinematic frame 0 in the
 * base frame ("wam": the shoulder, 0.346 m above its base_link at the origin; "panda": its
 * base; "ur5": its DH base, rotated 180° about z from base_link). Either out pointer may be
 * NULL.
 * Errors: GRASP_E_INVALID_ARGUMENT (scene NULL). */
GRASP_API int grasp_sim_scene_arm(const grasp_sim_scene *scene, const char **out_preset,
                                  double out_base_pose[16]);

/* ------------------------------------------------------------------------------------------ */
/* Rendering                                                                                  */
/* ------------------------------------------------------------------------------------------ */

/* The stereo noise model, applied per pixel to the ideal depth z (optical-frame z), in order:
 *  1. z outside the camera's [min_depth, max_depth] is not measured (always, even disabled);
 *     enabled, the block matcher's limits too: the leftmost max_disparity columns (their match
 *     would lie left of the right image), a window_border frame around the image, and points
 *     closer than fx·baseline/max_disparity; with `occlusion`, pixels whose surface point the
 *     right camera (baseline to the right along the optical x axis) does not see — outside its
 *     image or hidden behind a nearer surface: the shadow beside objects;
 *  2. grazing dropout: with θ the angle between pixel ray and surface normal, lost with
 *     probability (θ − grazing_start)/(grazing_end − grazing_start), clamped to [0, 1];
 *  3. random dropout with probability `dropout` (low texture, specularities);
 *  4. mixed pixels: next to a depth jump > edge_threshold in the 4-neighbourhood, with
 *     probability mixed_pixel the depth becomes z + w (z_n − z), w ~ U(0, 1); next to nothing
 *     (background) the pixel is dropped instead;
 *  5. disparity noise: d = fx·baseline/z + σ_d·N(0, 1), z' = fx·baseline/d — to first order
 *     σ_z = z²·σ_d/(fx·baseline), along the pixel's ray;
 *  6. speckle: with probability `speckle`, z' ± U(speckle_min, speckle_max) (wrong matches);
 *  7. quantisation: the disparity rounded to a multiple of disparity_step (the matcher's
 *     sub-pixel resolution), then z' to a multiple of depth_unit (the sensor's output unit).
 * model GRASP_SIM_NOISE_ACTIVE_STEREO (an infrared projector's pattern matched between two
 * imagers, as in a RealSense D4xx) changes three steps:
 *  1. no fixed band of max_disparity columns: only the pixels whose match would lie left of
 *     the right imager (u − fx·baseline/z < 0) are lost;
 *  3. dark dropout too: the pattern is faint on dark surfaces, so a pixel whose shaded
 *     luminance L in [0, 1] (Rec. 601 of the rendered colour) is below dark_threshold is lost
 *     with probability dark_dropout·(1 − L/dark_threshold);
 *  4. next to a depth jump a pixel is dropped (probability mixed_pixel), not mixed: the sensor
 *     invalidates what straddles an edge, leaving a band of holes around objects.
 * Disparities are in pixels of the camera's (reference) image, whatever the sensor's own
 * depth imager resolution: for depth aligned to a colour image, the colour image's pixels.
 * Each pixel draws from its own stream of the seed: a frame is a pure function of the scene,
 * the parameters and the seed. */
#define GRASP_SIM_NOISE_PASSIVE_STEREO 0u
#define GRASP_SIM_NOISE_ACTIVE_STEREO 1u
typedef struct grasp_sim_noise {
  uint32_t struct_size;   /* sizeof(grasp_sim_noise) */
  uint32_t enabled;       /* 0: the ideal frame (only step 1); default 1 */
  double sigma_disparity; /* σ_d, pixels, >= 0; default 0.2 (SAD block matching on texture) */
  double grazing_start;   /* radians, default 70° */
  double grazing_end;     /* radians, > grazing_start, <= π/2; default 85° */
  double dropout;         /* probability, default 0.01 */
  double edge_threshold;  /* metres, > 0; default 0.02 */
  double mixed_pixel;     /* probability, default 0.5 */
  double speckle;         /* probability, default 0.002 */
  double speckle_min;     /* metres, default 0.05 */
  double speckle_max;     /* metres, >= speckle_min; default 0.4 */
  double max_disparity;   /* disparity search range, pixels, >= 0 (0: unlimited); default 160 */
  uint32_t window_border; /* half the matching window, pixels, <= 64; default 4 */
  uint32_t occlusion;     /* 1 (default): drop points the right camera cannot see; 0: keep */
  /* API minor 7 (a caller's smaller struct_size gets the defaults below): */
  uint32_t model;         /* GRASP_SIM_NOISE_PASSIVE_STEREO (default) or _ACTIVE_STEREO */
  uint32_t reserved;      /* must be 0 */
  double disparity_step;  /* pixels, [0, 16]; 0 (default): continuous */
  double depth_unit;      /* metres, [0, 0.1]; 0 (default): continuous */
  double dark_dropout;    /* probability, active model only; default 0 */
  double dark_threshold;  /* luminance, (0, 1]; default 0.15 */
} grasp_sim_noise;

#define GRASP_SIM_NOISE_INIT                                                                   \
  {sizeof(grasp_sim_noise), 1u, 0.2, 1.2217304763960306, 1.4835298641951802, 0.01, 0.02, 0.5,    \
   0.002, 0.05, 0.4, 160.0, 4u, 1u, GRASP_SIM_NOISE_PASSIVE_STEREO, 0u, 0.0, 0.0, 0.0, 0.15}

/* Set *noise to GRASP_SIM_NOISE_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION. */
GRASP_API int grasp_sim_noise_init(grasp_sim_noise *noise, uint32_t struct_size);

/* Fill *noise (its struct_size set by the caller, at least through `dark_threshold`) with a
 * preset:
 *   "passive_stereo": GRASP_SIM_NOISE_INIT, a BumbleBee2-like passive stereo camera (the
 *       comparison with a real stereo capture is in docs/SIMULATOR.md);
 *   "active_stereo": a RealSense D4xx-like active stereo camera with depth aligned to its
 *       colour image, in millimetres — the active model with σ_d, dropouts and edge band
 *       fitted to five of the real RealSense captures of data/captures and checked on the
 *       other five (docs/SIMULATOR.md, "Simulated vs real"). Use it with the camera preset
 *       "realsense_d435" or a camera like such a capture (grasp_sim_camera_like) with a
 *       ~5 cm baseline.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, unknown name), GRASP_E_VERSION (struct_size too
 *         small to hold the preset's fields). */
GRASP_API int grasp_sim_noise_preset(grasp_sim_noise *noise, const char *name);

/* Per-pixel labels of the label image: what the pixel's ray truly hits (independent of
 * noise: a dropped pixel keeps its label). */
#define GRASP_SIM_LABEL_BACKGROUND 0
#define GRASP_SIM_LABEL_TABLE 1
#define GRASP_SIM_LABEL_OBJECT 2

/* Caller-owned output images of width x height pixels (the camera's size). Every pointer but
 * xyz may be NULL (that image is not produced). Strides are bytes from one row to the next;
 * 0 means packed. */
typedef struct grasp_sim_image {
  uint32_t struct_size; /* sizeof(grasp_sim_image) */
  uint32_t width;       /* must equal the scene camera's width */
  uint32_t height;      /* must equal the scene camera's height */
  uint32_t reserved;    /* must be 0 */
  float *xyz;           /* required: 3 floats per pixel, base frame, NaN where nothing measured;
                           4-byte aligned, stride >= width * 12 */
  size_t xyz_stride;
  uint8_t *rgb; /* optional: R G B per pixel (left image); stride >= width * 3 */
  size_t rgb_stride;
  uint8_t *label; /* optional: one GRASP_SIM_LABEL_* per pixel; stride >= width */
  size_t label_stride;
  float *depth; /* optional: measured optical-frame z, NaN where none; stride >= width * 4 */
  size_t depth_stride;
} grasp_sim_image;

#define GRASP_SIM_IMAGE_INIT                                                                   \
  {sizeof(grasp_sim_image), 0u, 0u, 0u, NULL, 0, NULL, 0, NULL, 0, NULL, 0}

/* Set *image to GRASP_SIM_IMAGE_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION. */
GRASP_API int grasp_sim_image_init(grasp_sim_image *image, uint32_t struct_size);

/* Render what the scene's camera sees (z-buffer rasterisation of the table and the object)
 * into the caller's buffers.
 *   noise      NULL: the ideal frame (depth range only); else the model above.
 *   seed       seed of the noise; same scene, noise and seed → bit-identical images.
 *   image      caller buffers; written only on success.
 *   out_frame  optional (NULL): receives a grasp_frame describing image->xyz/rgb (coords
 *              GRASP_COORDS_BASE), ready for grasp_orient or grasp_dataset_add_view; its
 *              struct_size must be set by the caller. It borrows the caller's buffers.
 * A scene without object renders the table alone.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, size different from the camera's, bad strides or
 *         alignment, invalid noise parameters), GRASP_E_VERSION. */
GRASP_API int grasp_sim_render(const grasp_sim_scene *scene, const grasp_sim_noise *noise,
                               uint64_t seed, grasp_sim_image *image, grasp_frame *out_frame);

/* ------------------------------------------------------------------------------------------ */
/* Grasp check                                                                                */
/* ------------------------------------------------------------------------------------------ */

/* What a grip has to carry: the physical facts the two judges of a grasp share — the grasp
 * check's weight rule (grasp_sim_hand.grip_force, pad_friction, lift_accel, and an object's
 * mass) and the physics judge's defaults (grasp/physics.h). */
#define GRASP_SIM_GRIP_FORCE 15.0      /* N each finger presses with: taken as the BH8-280's
                                          fingertip force (a recollection of Barrett's data
                                          sheet, not checked against it here) */
#define GRASP_SIM_PAD_FRICTION 1.0     /* Coulomb μ of rubber finger pads on cardboard or
                                          plastic (0.8–1.5; VGN's PyBullet judge takes 1.0) */
#define GRASP_SIM_LIFT_ACCEL 1.5       /* m/s² an arm accelerates its tool with in a pick
                                          (about 1–2), carried by the grip with gravity */
#define GRASP_SIM_ASSUMED_DENSITY 400.0 /* kg/m³ of an object whose mass is not known
                                           (grasp_sim_object_mass 0), filling the volume its
                                           mesh encloses: an assumed bulk density of packaged
                                           groceries */
#define GRASP_SIM_GRAVITY 9.81         /* m/s² */

/* The hand: a parallel-jaw gripper in the tool frame. Two finger plates (finger_width along
 * x, finger_thickness along y) reach from the palm face (z = 0) to z = finger_length; open,
 * their inner faces are at y = ±max_aperture/2. The palm is a box behind the palm face
 * (z in [−palm_depth, 0], x in ±palm_width/2) spanning both fingers. Metres. */
typedef struct grasp_sim_hand {
  uint32_t struct_size;     /* sizeof(grasp_sim_hand) */
  uint32_t reserved;        /* must be 0 */
  double max_aperture;      /* widest object the open fingers pass around */
  double min_width;         /* a thinner object is not held (the plates meet); < max_aperture */
  double finger_length;
  double finger_width;
  double finger_thickness;
  double palm_width;
  double palm_depth;
  double approach_distance; /* the open hand moves in along +z from this far back, >= 0 */
  double friction;          /* Coulomb μ: contact normals within atan(μ) of the closing axis */
  double table_clearance;   /* the hand must stay this far above the table top */
  double contact_tolerance; /* surface within this of a plate's first touch is in contact, > 0 */
  /* API minor 13 (a shorter, older struct gets the defaults): what the grip carries, the
   * grasp check's rule (7). */
  double grip_force;        /* N each finger presses the object with, >= 0; 0 (default): the
                               weight is not checked (rule 7 off: rules 1-6, the paper's
                               criterion). GRASP_SIM_GRIP_FORCE: the physics judge's grip */
  double pad_friction;      /* Coulomb μ of the finger pads against the object, > 0 (the
                               weight rule's; `friction` above is the friction cone's).
                               Default GRASP_SIM_PAD_FRICTION */
  double lift_accel;        /* m/s² of the lift the grip carries with gravity, >= 0. Default
                               GRASP_SIM_LIFT_ACCEL */
} grasp_sim_hand;

/* The default, preset "barrett": the Barrett BH8-280 as a parallel jaw (fingers 1+2 against
 * finger 3): 15 cm opening, 7 cm reach, 2.5 cm wide and 2 cm thick fingers, 6 cm x 8 cm palm,
 * 10 cm approach, μ = 0.5, 2 mm table clearance, 2 mm contact tolerance; the weight not
 * checked (grip_force 0), pads of GRASP_SIM_PAD_FRICTION lifted at GRASP_SIM_LIFT_ACCEL when
 * it is. (Off by default because on `grasp demo`'s seed 1 weighing makes the check agree less
 * with the physics judge's held verdict — built-in objects
 * trained / similar / completely novel 90.0 / 90.0 / 100 % → 83.3 / 78.3 / 95.0 %, YCB scans
 * 81.7 / 90.0 / 95.0 % → 81.7 / 90.0 / 75.0 % — it refuses grips that turn 7–20° in MuJoCo's
 * hand but stay within its 2 cm of slip, while the drills MuJoCo drops are lost on the
 * approach, not to torque.) */
#define GRASP_SIM_HAND_INIT                                                                    \
  {sizeof(grasp_sim_hand), 0u, 0.15, 0.003, 0.07, 0.025, 0.02, 0.06, 0.08, 0.10, 0.5, 0.002,     \
   0.002, 0.0, GRASP_SIM_PAD_FRICTION, GRASP_SIM_LIFT_ACCEL}

/* Set *hand to GRASP_SIM_HAND_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION. */
GRASP_API int grasp_sim_hand_init(grasp_sim_hand *hand, uint32_t struct_size);

/* Fill *hand (struct_size set by the caller) with a preset: "barrett" (the default above) or
 * "panda" (Franka Hand: 8 cm opening, 4.5 cm fingers).
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, unknown name), GRASP_E_VERSION. */
GRASP_API int grasp_sim_hand_preset(grasp_sim_hand *hand, const char *name);

/* Why a grasp fails (grasp_sim_grasp_result.reason); the first rule broken, in this order. */
#define GRASP_SIM_GRASP_OK 0               /* the grasp holds */
#define GRASP_SIM_GRASP_TABLE_COLLISION 1  /* the swept hand goes below the table top */
#define GRASP_SIM_GRASP_OBJECT_COLLISION 2 /* the palm or a finger hits the object on approach
                                              (or a finger would land on it) */
#define GRASP_SIM_GRASP_TOO_WIDE 3         /* the object is wider than the aperture there */
#define GRASP_SIM_GRASP_NO_CONTACT 4       /* nothing of the object between the fingers */
#define GRASP_SIM_GRASP_TOO_THIN 5         /* thinner than min_width between the fingers */
#define GRASP_SIM_GRASP_FRICTION_CONE 6    /* a contact normal lies outside the friction cone */
#define GRASP_SIM_GRASP_TOO_HEAVY 7        /* API minor 13: the pads' friction does not carry the
                                              object's weight (and the lift's) */
#define GRASP_SIM_GRASP_TURNS 8            /* API minor 13: gravity's torque about the closing
                                              axis, with the weight, exceeds what the pads hold:
                                              the object turns out of the grip */

/* Symbolic name of a reason ("ok", "table_collision", ...); "unknown" otherwise. Static. */
GRASP_API const char *grasp_sim_grasp_reason_name(int reason);

typedef struct grasp_sim_grasp_result {
  uint32_t struct_size; /* sizeof(grasp_sim_grasp_result), set by the caller */
  int32_t reason;       /* GRASP_SIM_GRASP_* */
  double width;         /* object width between the contacts, metres (0 if not reached) */
  double contact[2][3]; /* contacts of the +y plate [0] and the −y plate [1], base frame */
  double normal[2][3];  /* unit contact normals (out of the object, towards the plate), base */
  double normal_angle[2]; /* angle between each normal and the closing axis, radians */
  char message[256];    /* one line saying why it fails (NUL-terminated, "" when it holds) */
  /* API minor 13 (an older, shorter struct is filled up to its size): the weight rule's
   * figures, when the check reached it (rule 7; else 0). */
  double mass;          /* kg: the object's own (grasp_sim_object_mass), else
                           GRASP_SIM_ASSUMED_DENSITY × the volume its mesh encloses */
  double centre_of_mass[3]; /* base frame, m: the solid's its mesh encloses */
  double load_share;    /* the grip's load against its capacity (rule 7 fails above 1):
                           (W_t / 2μF)² + (τ / μF(r₊ + r₋))², see grasp_sim_check_grasp */
  double torque;        /* N·m: gravity's and the lift's torque about the closing axis */
  double torque_capacity; /* N·m: μF(r₊ + r₋), what the two contact patches resist alone */
} grasp_sim_grasp_result;

#define GRASP_SIM_GRASP_RESULT_INIT                                                            \
  {sizeof(grasp_sim_grasp_result), 0, 0.0, {{0, 0, 0}, {0, 0, 0}}, {{0, 0, 0}, {0, 0, 0}},      \
   {0, 0}, {0}, 0.0, {0, 0, 0}, 0.0, 0.0, 0.0}

/* Set *result to GRASP_SIM_GRASP_RESULT_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION. */
GRASP_API int grasp_sim_grasp_result_init(grasp_sim_grasp_result *result, uint32_t struct_size);

/* Would the hand, at tool pose `pose` (4x4 row-major, base frame), grasp the scene's object?
 * Against the object's true mesh and the table: (1) the open hand's volume swept along its
 * approach axis stays above the table; (2) the object's cross-section between the plates
 * fits the aperture and lies between the open fingers; (3) the swept palm and fingers do not
 * penetrate the object; (4) closing, both plates touch it; (5) it is at least min_width thick
 * there; (6) each plate's mean contact normal lies within atan(μ) of the closing axis;
 * (7, API minor 13, when hand->grip_force > 0: off by default) the grip carries the object's weight: each
 * finger pressing with F = grip_force on pads of μ = pad_friction, the object of mass m
 * (result.mass) lifted at a = lift_accel, its weight W = m (g + a) has a part W_t across the
 * closing axis, which the pads' friction carries, and a torque τ about the closing axis (the
 * line along the tool's y through the middle of the two contact patches) from the centre of
 * mass (result.centre_of_mass), which the patches resist by torsional friction μ F r on each,
 * r the mean distance of the patch's contact points from their centre (uniform pressure; at
 * least that of one sampled cell, a few millimetres). Friction and torsion share each contact
 * (a soft finger's limit surface, taken as an ellipse): the grip holds when
 * (W_t / 2μF)² + (τ / μF(r₊ + r₋))² <= 1 (result.load_share); W_t > 2μF alone is
 * GRASP_SIM_GRASP_TOO_HEAVY, else GRASP_SIM_GRASP_TURNS. A 1 kg bar gripped from above 12 cm
 * from its centre of mass (τ 1.36 N·m against the patches' 0.60) turns, through it holds; a
 * 3 kg one slips out either way (tests/physics, where MuJoCo agrees on all three).
 * A failing grasp is a successful check: the function returns GRASP_OK with
 * out_result->reason != GRASP_SIM_GRASP_OK and a message.
 *   hand  NULL: GRASP_SIM_HAND_INIT.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, invalid hand, pose not a rigid transform),
 *         GRASP_E_NO_OBJECT (the scene has no object), GRASP_E_VERSION. */
GRASP_API int grasp_sim_check_grasp(const grasp_sim_scene *scene, const grasp_sim_hand *hand,
                                    const double pose[16], grasp_sim_grasp_result *out_result);

/* A guarded approach, as an arm moving in until contact executes a grasp: `pose` (4x4
 * row-major tool pose, base frame) slid along its own approach axis z so that the hand stops
 * `standoff` metres (>= 0) before its first contact, coming in from 0.5 m behind `pose`: the
 * palm face or the tip of a finger plate (open, at ±max_aperture/2) on the object, or, coming
 * down, a corner of the palm or a finger within hand->table_clearance of the table top
 * (API minor 18), as an arm's guarded move stops at any contact: a rim grasp's fingers stop on
 * the container's bottom. The rotation and the line of approach are kept. Use it to
 * execute the pose a grasp_orient result gives (palm at the grasp point p_g, on the object's
 * surface) before grasp_sim_check_grasp; the teacher places its hands this way with
 * standoffs of 3-15 mm.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, invalid hand, pose not rigid, bad standoff),
 *         GRASP_E_NO_OBJECT (no object in the scene, or neither the palm's nor the fingers'
 *         path meets it; out_pose untouched), GRASP_E_VERSION. */
GRASP_API int grasp_sim_approach(const grasp_sim_scene *scene, const grasp_sim_hand *hand,
                                 const double pose[16], double standoff, double out_pose[16]);

/* The standoff, metres, with which `grasp demo` and grasp.eval execute a grasp_orient pose
 * (grasp_sim_approach, then grasp_sim_check_grasp), and with which the teacher re-approaches
 * the turned poses of grasp_sim_teacher_options.yaw_margin. */
#define GRASP_SIM_EXECUTE_STANDOFF 0.005

/* ------------------------------------------------------------------------------------------ */
/* Teacher                                                                                    */
/* ------------------------------------------------------------------------------------------ */

/* A last judge of a demonstration the teacher would keep (API minor 9): `scene` is the scene
 * taught (borrowed for the call; its object at the view's placement), `tool_pose` the pose
 * (4x4 row-major, base frame). Returns 1 to keep it, 0 to drop it, or a negative GRASP_E_*
 * status to end the teaching call (or the training-set generation) with that status. In
 * grasp_sim_generate_dataset it is called from several threads at once (options->threads):
 * it must be thread-safe. */
typedef int (*grasp_sim_demo_filter_fn)(void *user_data, const grasp_sim_scene *scene,
                                        const double tool_pose[16]);

/* Calls of a demo_filter per demonstration wanted, at most, when demo_filter_calls is 0. */
#define GRASP_SIM_DEMO_FILTER_CALLS_PER_DEMO 3u

/* demo_filter_certain_load's default: a pose whose weight rule (rule 7 of
 * grasp_sim_check_grasp) finds a load share at most this is kept without calling demo_filter.
 * Measured with the physics judge's parallel jaw on 25 random demonstrations per demonstrated
 * view of the built-in and the YCB training objects: below 0.1, 2052 of 2052 held on seed 1
 * (where 0.1 was chosen; 0.1-0.2: 332 of 435) and 2044 of 2046 on seed 2. */
#define GRASP_SIM_DEMO_FILTER_CERTAIN_LOAD 0.1

typedef struct grasp_sim_teacher_options {
  uint32_t struct_size;  /* sizeof(grasp_sim_teacher_options) */
  uint32_t count;        /* demonstrations wanted; 0 (default): the object's demos_per_view */
  uint64_t seed;         /* default 1 */
  uint32_t max_attempts; /* candidate poses tried at most; 0 (default): 60 x count */
  uint32_t reserved;     /* must be 0 */
  double max_heading;    /* radians: approaches whose horizontal heading is further than this
                            from the direction arm base → object are not demonstrated (the
                            operator guides the arm from its side); default 100° */
  const grasp_sim_hand *hand; /* NULL (default): GRASP_SIM_HAND_INIT; copied during the call */
  double cone_share;     /* (0, 1]: poses are kept only when both contact normals lie within
                            cone_share · atan(μ) of the closing axis — a demonstrator shows firm
                            grasps, not ones at the edge of slipping; 1: every pose the grasp
                            check accepts. Default 0.7 (measurements in src/sim/teacher.h).
                            Added in API minor 2: a caller's older, shorter struct gets 0.7 */
  double yaw_margin;     /* radians, [0, π/4]: poses are kept only when they also hold (the
                            grasp check, the full friction cone) with the object turned
                            ±yaw_margin about its vertical axis, each turned pose re-approached
                            with GRASP_SIM_EXECUTE_STANDOFF as an executing arm would — layer 2
                            estimates the rotation to a few degrees, and a demonstration at the
                            edge of holding fails when the object is met that far off. Rim
                            grasps are not turned. 0: not checked. Default 5° (0.0872664626,
                            measurements in src/sim/teacher.h). Added in API minor 8: a caller's
                            older, shorter struct gets 5° */
  grasp_sim_demo_filter_fn demo_filter; /* optional (NULL, default): a last judge of each pose
                            that passed every check above (see grasp_sim_demo_filter_fn), e.g.
                            grasp_physics_filter_keep of grasp/physics.h to keep only grasps
                            that hold in physics; cheap checks first (demo_filter_certain_load).
                            Added in API minor 9 */
  void *demo_filter_user_data;          /* passed to demo_filter */
  /* API minor 16 (a shorter, older struct gets the defaults): */
  double demo_filter_certain_load; /* [0, 1): with demo_filter, a pose the weight rule finds
                            carrying its load with room to spare — load share at most this,
                            weighed with the hand's grip_force, pad_friction and lift_accel
                            (GRASP_SIM_GRIP_FORCE when its grip_force is 0: the physics judge's
                            grip; give the hand the filter's facts when they differ) — is kept
                            without calling demo_filter. 0: every pose is judged. Default
                            GRASP_SIM_DEMO_FILTER_CERTAIN_LOAD */
  uint32_t demo_filter_calls; /* demo_filter calls per teaching call at most; 0 (default):
                            GRASP_SIM_DEMO_FILTER_CALLS_PER_DEMO × count. Once spent, a pose the
                            certain load does not decide is dropped, and teaching stops when as
                            many more were dropped: an object whose grasps the filter must judge
                            gets fewer demonstrations rather than unbounded trials */
  uint32_t reserved2;       /* must be 0 */
} grasp_sim_teacher_options;

#define GRASP_SIM_TEACHER_OPTIONS_INIT                                                         \
  {sizeof(grasp_sim_teacher_options), 0u, 1u, 0u, 0u, 1.7453292519943295, NULL, 0.7,        \
   0.087266462599716478, NULL, NULL, GRASP_SIM_DEMO_FILTER_CERTAIN_LOAD, 0u, 0u}

/* Set *options to GRASP_SIM_TEACHER_OPTIONS_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION. */
GRASP_API int grasp_sim_teacher_options_init(grasp_sim_teacher_options *options,
                                             uint32_t struct_size);

/* Demonstrate grasps on the scene's object as the paper's operator did: side grasps at
 * various heights and azimuths, top grasps on caps and handles, with human-like jitter; each
 * pose is a tool pose (4x4 row-major, base frame) that passes grasp_sim_check_grasp with the
 * same hand. Poses are written to out_poses[16 * i .. 16 * i + 15] for i < *out_count, where
 * *out_count <= min(wanted, capacity) (fewer when the attempts ran out; possibly 0).
 * Deterministic for a seed.
 *   options  NULL: defaults.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL scene/out_poses/out_count, capacity 0, invalid
 *         options or hand), GRASP_E_NO_OBJECT (no object in the scene), GRASP_E_VERSION,
 *         GRASP_E_NO_MEMORY. */
GRASP_API int grasp_sim_teach(const grasp_sim_scene *scene,
                              const grasp_sim_teacher_options *options, double *out_poses,
                              uint32_t capacity, uint32_t *out_count);

/* ------------------------------------------------------------------------------------------ */
/* Training sets                                                                              */
/* ------------------------------------------------------------------------------------------ */

/* Progress of grasp_sim_generate_dataset: `done` of `total` views rendered (and taught, where
 * demonstrated). Return nonzero to cancel. Called on the calling thread, never on one of the
 * generation's worker threads. */
typedef int (*grasp_sim_progress_fn)(uint32_t done, uint32_t total, void *user_data);

typedef struct grasp_sim_dataset_options {
  uint32_t struct_size;   /* sizeof(grasp_sim_dataset_options) */
  uint32_t view_count;    /* views per object at α = 2πk/view_count; default 36 (10°) */
  uint32_t demo_stride;   /* demonstrations at every demo_stride-th view; default 3 (→ 12
                             views at 30°) */
  uint32_t noisy;         /* 1 (default): render with `noise`; 0: ideal frames */
  double position[2];     /* where each object stands (x, y), base frame; default (0.6, 0) */
  uint64_t seed;          /* default 1 */
  double demo_scale;      /* demonstrations per demonstrated view: the object's demos_per_view
                             x demo_scale, varied by ±25 % per view; 0 = none; default 1 */
  const grasp_sim_noise *noise;   /* NULL (default): GRASP_SIM_NOISE_INIT */
  const grasp_sim_camera *camera; /* NULL (default): GRASP_SIM_CAMERA_INIT */
  const grasp_sim_scene_options *scene; /* table and arm (the teacher approaches from the
                                           arm's side); NULL (default): the defaults */
  const grasp_sim_hand *hand;     /* NULL (default): GRASP_SIM_HAND_INIT */
  grasp_sim_progress_fn progress; /* optional */
  void *progress_user_data;
  uint32_t threads;       /* threads rendering and teaching the views: 0 (default): one per
                             core; 1: all on the calling thread. The dataset is the same for
                             any count (each view's noise and demonstrations are seeded by the
                             seed, the object and the view alone); `progress` is always called
                             on the calling thread. Added in API minor 8: an older, shorter
                             struct gets 0 */
  uint32_t reserved;      /* must be 0 */
  grasp_sim_demo_filter_fn demo_filter; /* optional: the teacher's last judge of each
                             demonstration (grasp_sim_teacher_options.demo_filter), called from
                             the generating threads at once. Added in API minor 9 */
  void *demo_filter_user_data;
  /* API minor 16 (a shorter, older struct gets the defaults): the teacher's
   * demo_filter_certain_load and demo_filter_calls (grasp_sim_teacher_options), per
   * demonstrated view. */
  double demo_filter_certain_load; /* default GRASP_SIM_DEMO_FILTER_CERTAIN_LOAD */
  uint32_t demo_filter_calls;      /* default 0: GRASP_SIM_DEMO_FILTER_CALLS_PER_DEMO × count */
  uint32_t reserved2;              /* must be 0 */
} grasp_sim_dataset_options;

#define GRASP_SIM_DATASET_OPTIONS_INIT                                                         \
  {sizeof(grasp_sim_dataset_options), 36u, 3u, 1u, {0.6, 0.0}, 1u, 1.0, NULL, NULL, NULL, NULL, \
   NULL, NULL, 0u, 0u, NULL, NULL, GRASP_SIM_DEMO_FILTER_CERTAIN_LOAD, 0u, 0u}

/* Set *options to GRASP_SIM_DATASET_OPTIONS_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION. */
GRASP_API int grasp_sim_dataset_options_init(grasp_sim_dataset_options *options,
                                             uint32_t struct_size);

/* Generate the paper's training set into `dataset`: for each object, view_count views
 * (class name, α, rendered frame) and, at every demo_stride-th view, the teacher's
 * demonstrations (class name, α, tool pose, GRASP_DEMO_REF_VIEW). Appended object by object,
 * views before demonstrations. With the defaults and the six built-in training objects:
 * 216 views and about 24,000 demonstrations (paper: 23,984).
 *   objects      `object_count` objects, or NULL with object_count 0 for the six built-in
 *                training objects.
 *   class_names  NULL: each object's name; else object_count names (non-empty).
 *   out_views, out_demonstrations  optional (NULL): how many records were appended.
 * Memory: each 640x480 view keeps 4.6 MB in the dataset (about 1 GB for 216 views).
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL dataset, bad options, a NULL object or name, too many
 *         records), GRASP_E_CANCELLED (progress returned nonzero), GRASP_E_VERSION,
 *         GRASP_E_NO_MEMORY. On error the dataset is unchanged. */
GRASP_API int grasp_sim_generate_dataset(grasp_dataset *dataset,
                                         const grasp_sim_object *const *objects,
                                         const char *const *class_names, uint32_t object_count,
                                         const grasp_sim_dataset_options *options,
                                         uint32_t *out_views, uint32_t *out_demonstrations);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* GRASP_SIM_H */
