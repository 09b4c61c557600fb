/* grasp/eval.h — the paper's experiments in the simulator, as libgrasp runs them (API minor 12).
 *
 * One home for the protocol (docs/ARCHITECTURE.md §7): a trial runner places an object in a
 * simulated scene, renders a noisy stereo frame, takes the grasp point p_g where a user would
 * click the object (the measured object pixel nearest the centre of the object's pixels; the
 * per-axis median of the measured object points in the 5 × 5 pixels around it), orients on it,
 * and for an end-to-end trial executes the pose — IK on an arm, the hand moved in along its
 * approach until contact (GRASP_SIM_EXECUTE_STANDOFF), the geometric grasp check — and asks a
 * physics judge (a callback; grasp/physics.h provides MuJoCo's, grasp_physics_eval_judge) for
 * its verdicts on the same planned pose. One generator per runner draws every placement and
 * noise seed, so a run is a function of its seed; `grasp demo` and Python's grasp.eval call
 * these functions, so a rule of the protocol is written once.
 *
 * The experiments return their results as a JSON document (the keys `grasp demo` writes into
 * results.json for that experiment, the paper's figure beside the run's): leave-one-out
 * classification and rotation (Table 2, Fig. 9), random placements (Table 3), novel objects
 * (Table 4), end-to-end grasp success (§IV), the stage timings (Table 5), and a model judged on
 * labelled real captures (with the one reader of their folders and their grasp point rule).
 *
 * Units: metres, radians (degrees where a key says _deg), seconds, milliseconds in timings.
 * Poses 4 × 4 row-major, base frame (z up).
 * Threading: a runner is used by one thread at a time (it owns its scene and generator);
 * runners on different threads are independent. The free functions are thread-safe.
 * Errors: every fallible function returns GRASP_OK or a negative GRASP_E_* status and sets
 * grasp_error_message(); on error, out-parameters are untouched. */
#ifndef GRASP_EVAL_H
#define GRASP_EVAL_H

#include <stddef.h>
#include <stdint.h>

#include "grasp/grasp.h"
#include "grasp/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The protocol's placements (m, base frame): random placements stand the object at
 * x ∈ [X_MIN, X_MIN + X_SPAN], y ∈ [Y_MIN, Y_MIN + Y_SPAN], any θ, drawn again while fewer
 * than IN_VIEW_SHARE of its pixels have a stereo measurement (inside both cameras' views
 * 0.8–0.95 of them do with the default noise's dropouts; at the +y edge of the table 0.03–0.6),
 * at most MAX_DRAWS draws; end-to-end grasps stand it at (GRASP_X, GRASP_Y). */
#define GRASP_EVAL_PLACE_X_MIN 0.45
#define GRASP_EVAL_PLACE_X_SPAN 0.3
#define GRASP_EVAL_PLACE_Y_MIN (-0.2)
#define GRASP_EVAL_PLACE_Y_SPAN 0.4
#define GRASP_EVAL_IN_VIEW_SHARE 0.75
#define GRASP_EVAL_MAX_DRAWS 50
#define GRASP_EVAL_GRASP_X 0.6
#define GRASP_EVAL_GRASP_Y 0.0

/* A physics judge's verdicts on one planned pose (filled by a grasp_eval_judge_fn). */
typedef struct grasp_eval_verdict {
  uint32_t struct_size;     /* sizeof(grasp_eval_verdict) */
  int32_t held;             /* 0: lifted and held; > 0 the judge's reason it was not */
  int32_t closed;           /* 0: closed on the object from both sides (the paper's criterion);
                               > 0 the judge's reason it did not */
  uint32_t reserved;        /* 0 */
  double mass;              /* kg the object had in the trial */
  char held_name[32];       /* symbolic names of held and closed ("ok", "slipped", ...) */
  char closed_name[32];
  char message[192];        /* one line, why it was not held; "" when held */
} grasp_eval_verdict;

#define GRASP_EVAL_VERDICT_INIT {sizeof(grasp_eval_verdict), -1, -1, 0u, 0.0, "", "", ""}

/* A physics judge: the scene (its object placed as the trial has it; borrowed for the call)
 * and the planned tool pose. Fill *out and return GRASP_OK, or return a negative GRASP_E_*
 * status when the trial cannot run (the experiment then fails with it). Called on the thread
 * that runs the experiment. */
typedef int (*grasp_eval_judge_fn)(void *user_data, const grasp_sim_scene *scene, const double tool_pose[16],
                                   grasp_eval_verdict *out);

/* A planned grasp as a hand executes it (API minor 18): the tool pose and what the planner saw
 * of the object in the hand, so that a hand whose execution depends on the object — the
 * Barrett's spread for a thin, shallow object (grasp/physics.h, grasp_physics_barrett_spread)
 * — is pre-shaped for it, as a robot's grasp executor pre-shapes its hand from the plan. What
 * layer 3's fit check saw of one view: the unseen side can only add to both figures. */
typedef struct grasp_eval_plan {
  uint32_t struct_size;  /* sizeof(grasp_eval_plan) */
  uint32_t fits;         /* 1: layer 3's fit check found the hand fits around the observed
                            object (grasp_orient_result.fits); 0: it did not, or it is off */
  double pose[16];       /* the planned tool pose, 4x4 row-major, base frame */
  double width;          /* m: the observed object's extent along the closing axis between the
                            fingers (grasp_orient_result.fit_width); 0: not known (the fit
                            check off, or nothing seen between them) */
  double depth;          /* m: how far the observed points over the palm face reach along the
                            approach beyond where the palm meets them; 0: not known (as
                            width) */
} grasp_eval_plan;

#define GRASP_EVAL_PLAN_INIT {sizeof(grasp_eval_plan), 0u, {0}, 0.0, 0.0}

/* A physics judge of a plan (API minor 18): as grasp_eval_judge_fn, with the whole plan
 * (borrowed for the call) instead of its pose alone. */
typedef int (*grasp_eval_plan_judge_fn)(void *user_data, const grasp_sim_scene *scene, const grasp_eval_plan *plan,
                                        grasp_eval_verdict *out);

/* How a runner runs its trials. */
typedef struct grasp_eval_runner_options {
  uint32_t struct_size;  /* sizeof(grasp_eval_runner_options) */
  uint32_t fit_check;    /* 1 (default): orient with layer 3's fit check for the hand the grasps
                            are checked with (`hand` below); 0: the paper's nearest
                            demonstration (grasp demo --no-fit-check) */
  uint64_t seed;         /* the run's seed (default 1): placements and noise seeds follow from it */
  grasp_arm *arm;        /* borrowed, outlives the runner: IK of executed trials (a pose it cannot
                            reach fails as "unreachable"); NULL: executed without IK */
  grasp_eval_judge_fn judge;  /* NULL (default): the geometric check alone */
  void *judge_user_data;      /* passed to judge; outlives the runner */
  /* API minor 13 (a shorter, older struct gets the default): */
  const grasp_sim_hand *hand; /* the hand the grasps are executed and checked with, and the fit
                                 check's; NULL (default): GRASP_SIM_HAND_INIT. Copied */
  uint32_t prefer_centred;    /* with fit_check: 0 (default) the first demonstration that fits,
                                 nearest first; N in 1..32: of the first N that fit, the one whose
                                 closing axis passes nearest the object's estimated centre of
                                 mass (the least lever for gravity's torque about it) */
  uint32_t reserved;          /* must be 0 */
  /* API minor 18 (a shorter, older struct gets NULL): */
  grasp_eval_plan_judge_fn plan_judge; /* NULL (default), or the physics judge given each
                                          trial's plan (pose, fit, observed width and depth), called with
                                          judge_user_data; at most one of judge and plan_judge */
} grasp_eval_runner_options;

#define GRASP_EVAL_RUNNER_OPTIONS_INIT {sizeof(grasp_eval_runner_options), 1u, 1u, NULL, NULL, NULL, NULL, 0u, 0u, NULL}

/* Set *options to GRASP_EVAL_RUNNER_OPTIONS_INIT for the given struct_size.
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_VERSION. */
GRASP_API int grasp_eval_runner_options_init(grasp_eval_runner_options *options, uint32_t struct_size);

typedef struct grasp_eval_runner grasp_eval_runner;

/* A runner over ctx's current model (taken now: retraining ctx later does not change the
 * runner's) and a copy of `scene` (its camera, table and arm placement; its object, if any, is
 * replaced by each trial's). `options` NULL: defaults. The caller owns *out.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL ctx, scene or out; a bad option), GRASP_E_NOT_TRAINED,
 * GRASP_E_VERSION. */
GRASP_API int grasp_eval_runner_create(grasp_eval_runner **out, const grasp_ctx *ctx, const grasp_sim_scene *scene,
                                       const grasp_eval_runner_options *options);

/* Release a runner. NULL is a no-op. */
GRASP_API void grasp_eval_runner_destroy(grasp_eval_runner *runner);

/* An object of an experiment: the object (borrowed for the call), its name as the results
 * name it (a trained object's is its class name), and for a novel object the training class
 * it resembles ("" or NULL for a completely novel one, and for training objects). */
typedef struct grasp_eval_object {
  const grasp_sim_object *object;
  const char *name;
  const char *similar_to;
} grasp_eval_object;

/* A results document: JSON text (UTF-8, NUL-terminated). */
typedef struct grasp_eval_document grasp_eval_document;

/* The document's text: valid until the document is destroyed. NULL for a NULL document. */
GRASP_API const char *grasp_eval_document_json(const grasp_eval_document *document);

/* Release a document. NULL is a no-op. */
GRASP_API void grasp_eval_document_destroy(grasp_eval_document *document);

/* Experiments 1 and 4 (Table 2, Fig. 9): leave-one-out over `dataset`'s views, trained with
 * the default grasp_train_options and ctx's seed (as grasp_cross_validate with folds 0): each
 * held-out view's class, and the rotation the other views of its class give it, its error taken
 * modulo its class's symmetry (grasp_eval_symmetry_order by class name). The document:
 * {"leave_one_out": {accuracy, confusion (true × predicted), classes, paper, target},
 *  "rotation": {step_deg, asymmetric_within_one_step, partially_symmetric_within_one_step
 *  (below 1.5 × view_step_deg; null when none), counts, errors_deg per class, paper, target}}.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL ctx, dataset or out; view_step_deg outside (0, 360]),
 * training's (an unusable dataset). */
GRASP_API int grasp_eval_leave_one_out(const grasp_ctx *ctx, const grasp_dataset *dataset, double view_step_deg,
                                       grasp_eval_document **out);

/* Experiment 2 (Table 3): each of `objects` (training objects, named by their classes)
 * `placements` times at a random placement — x ∈ [0.45, 0.75] m, y ∈ [−0.2, 0.2] m, any θ,
 * drawn again (at most 50 draws) while fewer than 75 % of the object's pixels have a stereo
 * measurement — classified and turned. Keys: trials, redrawn_outside_stereo_view,
 * in_view_share, accuracy, confusion (rows the objects, columns the model's classes and
 * "none"), rotation_asymmetric_within_one_step and rotation_partially_symmetric_within_one_step
 * (share of right classifications whose rotation error, modulo the object's symmetry, is
 * below 1.5 × view_step_deg; null when none), paper, target.
 * `count` may be 0 (objects NULL): the document of no trials.
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL runner or out; objects NULL with count > 0, an object
 * or name NULL; placements 0; view_step_deg outside (0, 360]), GRASP_E_INTERNAL. */
GRASP_API int grasp_eval_random_placements(grasp_eval_runner *runner, const grasp_eval_object *objects,
                                           uint32_t count, uint32_t placements, double view_step_deg,
                                           grasp_eval_document **out);

/* Experiment 3 (Table 4): which class each novel object is taken for over `trials` random
 * placements (as above). Keys: trials_per_object, association (per object: similar_to,
 * taken_for: class → count, "none" when not oriented), similar_taken_for_their_class,
 * paper_association_accuracy. Errors: as grasp_eval_random_placements. */
GRASP_API int grasp_eval_novel_objects(grasp_eval_runner *runner, const grasp_eval_object *objects, uint32_t count,
                                       uint32_t trials, grasp_eval_document **out);

/* One end-to-end trial as the observer of grasp_eval_grasp_trials sees it. Borrowed strings
 * live during the call. */
typedef struct grasp_eval_trial {
  uint32_t struct_size;  /* sizeof(grasp_eval_trial) */
  uint32_t object;       /* index into the objects given */
  uint32_t index;        /* k: the object's k-th angle */
  uint32_t oriented;     /* 1: orient answered */
  double x, y, theta;    /* the placement (m, m, rad) */
  uint64_t render_seed;  /* the noise seed its frame was rendered with (grasp_sim_render, noise
                            GRASP_SIM_NOISE_INIT): rendering it again gives the same frame */
  const char *class_name;  /* "" when not oriented */
  double alpha_g;          /* rad */
  double grasp_point[3];   /* p_g, base frame */
  double pose[16];         /* the planned tool pose (when oriented) */
  int32_t ik_status;       /* GRASP_OK or GRASP_E_UNREACHABLE; GRASP_E_INTERNAL: not executed */
  int32_t grasp;           /* GRASP_SIM_GRASP_* of the check; -1: not checked */
  int32_t held;            /* the judge's verdicts (grasp_eval_verdict); -1: not judged */
  int32_t closed;
  uint32_t success;        /* 1: oriented, reachable, and the check holds */
  uint32_t reserved;
  const char *failure;     /* why it failed the check; "" when it holds */
} grasp_eval_trial;

/* Called after each end-to-end trial; return nonzero to stop (GRASP_E_CANCELLED). */
typedef int (*grasp_eval_trial_fn)(void *user_data, const grasp_eval_trial *trial);

/* The paper's groups of objects in experiment 5 (the figure and target each document carries). */
#define GRASP_EVAL_TRAINED 0u          /* objects of the trained classes (paper 81.66 %) */
#define GRASP_EVAL_SIMILAR_NOVEL 1u    /* novel objects like a trained one (76.66 %) */
#define GRASP_EVAL_COMPLETELY_NOVEL 2u /* completely novel objects (83.33 %) */

/* Experiment 5 (§IV) for one `group` of objects: each at (0.6, 0) m turned to `rotations` angles
 * (2π (k + ½) / rotations), oriented with IK on the runner's arm, executed and checked, and
 * judged by the runner's judge. Keys: trials, successes, success, failures (reason → count),
 * failed_trials (each with object, theta_deg, class, alpha_g_deg, rotation_error_deg, reason,
 * message, grasp_point, fit, pixel), per_object, trials_per_object, per_object_successes; with
 * a judge "physics": the same for held, closed (the paper's verdict) and the check's agreement
 * with each, disagreements_per_object, mass_kg_per_object; paper and target, the group's.
 * `observer` (may be NULL) sees each trial. Errors: as grasp_eval_random_placements (and a
 * group that is none of GRASP_EVAL_*); GRASP_E_CANCELLED; a judge's status. */
GRASP_API int grasp_eval_grasp_trials(grasp_eval_runner *runner, uint32_t group, const grasp_eval_object *objects,
                                      uint32_t count,
                                      uint32_t rotations, grasp_eval_trial_fn observer, void *user_data,
                                      grasp_eval_document **out);

/* Experiment 6 (Table 5): median stage times (ms) of every orient the runner has run, beside
 * the paper's. Keys: orients, preprocess, classify, rotation, approach, ik, total, paper.
 * Errors: GRASP_E_INVALID_ARGUMENT. */
GRASP_API int grasp_eval_timing(const grasp_eval_runner *runner, grasp_eval_document **out);

/* The grasp point of a real capture whose label names none (grasp eval --captures, Python's
 * grasp.eval.real_captures): the mean of the object nearest the image centre — preprocessing
 * (the ctx's model's options, or the defaults untrained) finds the table; of the measured
 * pixels 2 cm to 0.5 m above it, the one nearest the image centre picks the object;
 * preprocessing at that point isolates it. Frame coordinates, in *out_point (3 doubles).
 * Thread-safe on one ctx. Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_NO_OBJECT ("no object
 * stands on the table", or none found), preprocessing's. */
GRASP_API int grasp_eval_capture_point(const grasp_ctx *ctx, const grasp_frame *frame, double out_point[3]);

/* The labelled real captures of folder `dir` (docs/captures-format.md: sub-folders holding
 * label.json, FILE.pcd beside FILE.label.json), in name order, as a document:
 * {"captures": [{"name", "path" (what the camera_files driver opens), "label", "grasp_point"
 * (3 numbers, the capture's coordinates, or null)}], "unlabelled": ["NAME has no label.json",
 * ...]}. Label files are read strictly: a JSON object of "class" (a non-empty string),
 * optional "grasp_point" (3 finite numbers) and "note"; an unknown or repeated key, a file that
 * is not regular or over 1 MiB is refused. Errors: GRASP_E_INVALID_ARGUMENT (NULL dir or out; a
 * malformed label file, named with its cause; not a folder; no labelled capture), GRASP_E_IO. */
GRASP_API int grasp_eval_labelled_captures(const char *dir, grasp_eval_document **out);

/* A trained model judged on the labelled real captures of folder `dir` (as
 * grasp_eval_labelled_captures reads them; `grasp eval --captures`): each read by the
 * camera_files driver, its object the one nearest the label's grasp point or, without one,
 * grasp_eval_capture_point's; oriented with `min_class_probability` ([0, 1); 0: off). A capture
 * that cannot be read or oriented is that capture's failure, one refused as unlike every class
 * "unknown"; where the model knows its training camera, a capture taken from far elsewhere is
 * noted (grasp_camera_mismatch). The document: protocol, captures_folder, classes, rows (the
 * classes, then labels of no trained class), confusion (rows × classes + unknown + failed),
 * judged, correct, failed, min_class_probability, accuracy (null when no capture is of a
 * trained class), captures [{capture, label, trained, and predicted, confidence,
 * class_probability, time_ms, truncated, camera_mismatch — or unknown, or error}], unlabelled
 * (as grasp_eval_labelled_captures lists them). Thread-safe on one ctx. Errors: GRASP_E_INVALID_ARGUMENT (NULL; min_class_probability out of
 * range; the folder's or a label's, as grasp_eval_labelled_captures), GRASP_E_NOT_TRAINED,
 * GRASP_E_IO. */
GRASP_API int grasp_eval_real_captures(const grasp_ctx *ctx, const char *dir, double min_class_probability,
                                       grasp_eval_document **out);

/* Rotational symmetry about the vertical of the object named `name`: 0 a solid of revolution,
 * n ≥ 2 a turn by 360°/n maps it onto itself, 1 none (also for names it does not know). The
 * built-ins report theirs; the YCB scans of data/meshes/ycb are known by name. Never fails;
 * NULL gives 1. */
GRASP_API uint32_t grasp_eval_symmetry_order(const char *name);

/* Rotation error (degrees) between an estimate and the truth (rad) modulo the symmetry of the
 * object named `name`; -1 when rotation is meaningless for it (a solid of revolution). */
GRASP_API double grasp_eval_rotation_error_deg(const char *name, double estimate, double truth);

/* 1 when a rotation error (degrees) counts as right within one view step (below 1.5 steps:
 * the true view or a neighbour), else 0. */
GRASP_API int grasp_eval_within_step(double error_deg, double step_deg);

#ifdef __cplusplus
}
#endif

#endif /* GRASP_EVAL_H */
