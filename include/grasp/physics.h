/* grasp/physics.h — end-to-end grasp trials in a physics engine (MuJoCo), libgrasp_physics.
 *
 * A judge that shares no assumption with the planner: the table, the scene's object (its mesh,
 * the one the simulator renders; a rigid free body) and the hand as a MuJoCo model the library
 * generates, and one trial of a planned tool pose executed as a robot executes a grasp:
 *   0. the object rests on the table (it settles for 50 ms: soft contacts sink it a few
 *      micrometres); the open hand is at the stand-off pose, `approach_back` behind the
 *      planned pose along its approach (tool z);
 *   1. the arm moves the hand in along the approach, through free space to 2 mm before its
 *      first touch on its way in, then in a guarded move at `approach_speed` that stops as
 *      soon as the contact force on the hand (palm or fingers, from the object or the table)
 *      exceeds `contact_force`, or `approach_overshoot` past the planned pose. At the stop the
 *      arm backs off (at most 2 mm) until the hand rests on what it touched with less than
 *      contact_force, and holds it there: nothing presses on after it. The arm carries the hand's own weight.
 *      The free-space part is not simulated step by step — nothing touches the object there,
 *      so stepping it would change nothing but the cost — the hand is placed 2 mm before where
 *      a collision sweep along its path (4 mm steps, then 0.5 mm) finds its first touch;
 *   2. the fingers close, each pushed by `grip_force`, until they stop (at most `close_time`);
 *   3. the arm lifts the hand `lift` straight up on a trapezoidal profile (`lift_accel` up to
 *      `lift_speed`, then down to rest) and holds it still for `hold` seconds.
 * Two verdicts, both in grasp_physics_result:
 *   closed (the paper's criterion, "any form-closed grasp"): when the fingers stopped, they
 *     pressed on the object from both sides — each of the jaw's two fingers, or the
 *     Barrett's finger 3 and finger 1 or 2, with a contact force of at least a quarter of
 *     `grip_force` — and the object was not pushed over: the approach did not tilt it past
 *     its tipping angle (the angle at which its centre of mass passes over the edge of what it
 *     stands on), nor did the closing without taking it from both sides;
 *   held (the practical one): after the lift and the hold the object is off the table and the
 *     point of it the fingers closed on has moved less than `max_slip` in the hand. An object
 *     that turns about the fingers but stays in them is held; `turn` says how far it turned.
 * A trial is deterministic: the same model, object pose, tool pose and options give the same
 * result, bit for bit, on one machine and build.
 *
 * libgrasp_physics.so.1 is a separate library, built when MuJoCo (Debian's libmujoco-dev) is
 * found, so that libgrasp and its C ABI stay free of MuJoCo; it uses only libgrasp's public
 * C ABI (grasp/sim.h) to read the scene.
 *
 * The model. Metres, kilograms, seconds, newtons; the base frame is MuJoCo's world frame,
 * gravity −9.81 m/s² along z. Every parameter below says which physical fact or which test of
 * tests/physics (a fact whose answer physics gives: a friction limit, a torque capacity)
 * chose it. None was chosen by watching grasp success rates.
 *   - The table: a plane at the scene's table height. A plane gives a resting object several
 *     contacts, a box a mesh one, on which it rocks between its corners: on a box, the
 *     untouched objects of tests/physics moved up to 2.6 mm and turned up to 5° in 2 s; on
 *     the plane, under 0.003 mm and 0.005° (tests/physics prints both). Object–table
 *     friction μ 0.5 (cardboard or plastic on wood or laminate, 0.3–0.5).
 *   - The object: the scene's mesh on a free joint, at the scene's object pose. It collides as
 *     the convex hull of its vertices (MuJoCo's mesh collision), which fills a mug's handle
 *     opening and a bowl's inside, or as convex pieces (`collision`); its mass is the object's
 *     own (grasp_sim_object_mass: the YCB scans' come from the YCB paper,
 *     data/meshes/ycb/masses.csv) or, when that is not known (0), density × the volume the
 *     mesh's triangles enclose. It weighs as that solid, whatever shape it collides as: its
 *     centre of mass and inertia are those of the volume the triangles enclose (a hull
 *     would fill a drill's trigger guard and move its centre of mass), or its hull's when
 *     those are implausible (a mesh wound inconsistently). A mesh whose
 *     triangles enclose a negative volume (wound clockwise seen from outside: inverted
 *     normals) is refused.
 *   - The pads: every finger's inner face is a rubber pad, μ `pad_friction` against the object
 *     (rubber on cardboard or plastic: 0.8–1.5; VGN's PyBullet judge takes 1.0). A pad is a
 *     grid of small spheres standing 1 mm proud of the finger's face, one at the centre of each of
 *     its equal cells, so that a face pressed flat on it loads every sphere alike, as a
 *     uniform pressure loads each cell. Its torsional capacity — the torque about the closing
 *     axis that the two pads resist before the object turns — is then
 *     pad_friction × grip_force × (the mean distance of a pad's spheres from its centre) per
 *     pad; grasp_physics_pad_capacity() gives it for the jaw. The finger's face between the
 *     spheres is rubber too (μ pad_friction, and the torsional friction of a line across the
 *     finger, pad_friction × width / 4): a cylinder touches a finger along a line that can
 *     fall between the spheres. The spheres' soft contact is the pads' compliance.
 *   - The hand (GRASP_PHYSICS_HAND_PARALLEL_JAW): the grasp_sim_hand geometry — the palm box
 *     (1 kg) behind the palm face, two finger plates (0.05 kg) on slide joints along the
 *     closing axis (tool y), open at ±max_aperture/2 (held there by a tenth of the motor's
 *     force against a joint limit as stiff as the contacts), each pushed closed by a motor of
 *     grip_force, damped so that a free finger closes at 0.15 m/s (taken as the BH8-280
 *     closing its range in about a second; not measured), with 0.1 kg of its drive's inertia
 *     (a geared finger carries its motor's; without it the 50 g plate chattered on a stiff
 *     contact at 2 ms steps and a held box crept 5 mm in the hold, tests/physics). Each
 *     plate's pad is 2 × 2 spheres. The hand is a free body held at the arm's commanded pose
 *     (a mocap body) by a stiff weld — a position-controlled arm far stronger than the
 *     object — so that it moves with a velocity friction acts on.
 *   - The hand (GRASP_PHYSICS_HAND_BARRETT, the paper's): the BH8-280 from GraspIt's
 *     Barrett.xml (data/arms/README.md) — a palm disc (r 45 mm, 1.2 kg); fingers 1 and 2 on
 *     spread joints 25 mm either side of the palm centre along tool x, coupled with opposite
 *     axes, held at `spread` by a position servo; finger 3 fixed opposite, its proximal joint
 *     50 mm along −y; each finger a proximal link (70 mm, 5° inward when open, range 0–144°)
 *     and a distal link (55 mm, 40° further in) whose joint an equality constraint keeps at a
 *     third of the proximal angle (the BH8's coupling; its breakaway clutch is not modelled);
 *     links 25 mm wide, each with a 2 × 2 pad; a torque-limited motor per finger of
 *     grip_force × 0.125 m (the straight finger's length), damped so that a free finger closes
 *     in about a second. At spread 0 fingers 1+2 close along +y onto finger 3 along −y: the
 *     planner's parallel-jaw grasp, the tool frame's origin at the palm face's centre. Link
 *     masses (0.06, 0.04 kg) are estimates.
 *   - Contacts and solver: elliptic friction cones with impratio 10 (MuJoCo's advice against
 *     slip in grasps; at impratio 1 a box held at 80 % of its friction limit slipped 1–2 mm
 *     and a bar held at half the pads' torsional capacity turned 3–5°, tests/physics);
 *     solref 0.004 s (critically damped) and solimp 0.95 0.99 1 mm —
 *     stiffer than MuJoCo's default 0.02 s, under which a 15 N grip sank the plates 1 cm into
 *     a 0.17 kg box; 0.004 s is the stiffest MuJoCo keeps stable at the 2 ms step (twice the
 *     step). Newton solver, 30 iterations, tolerance 1e-6.
 * Threading: a grasp_physics handle is not thread-safe; use one per thread. Handles on
 * different threads are independent.
 * Errors: as in grasp.h — a GRASP_E_* status, with grasp_physics_error_message() (this
 * library's thread-local message) describing it; nothing is written on error. MuJoCo's
 * fatal-error handler (mju_user_error, process-wide), when the host has not set one, is set
 * on the first grasp_physics_create to one that turns the error into GRASP_E_INTERNAL for the
 * call, so that nothing exits the host process; its warning handler (mju_user_warning), when
 * the host has not set one, to one that does nothing — MuJoCo's default prints and appends
 * to MUJOCO_LOG.TXT in the working directory; a trial reads the warnings it needs (contact
 * slots run out: GRASP_PHYSICS_UNSTABLE) from MuJoCo's counters.
 * Python: grasp.sim.PhysicsJudge runs the same trial (the same C++ core) on a grasp.sim.Scene. */
#ifndef GRASP_PHYSICS_H
#define GRASP_PHYSICS_H

#include <stddef.h>
#include <stdint.h>

#include "grasp/eval.h"
#include "grasp/grasp.h"
#include "grasp/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Version of this header's API (grows when functions or fields are appended). */
#define GRASP_PHYSICS_API_MINOR 8 /* 2: grasp_physics_trial_recorded, grasp_physics_state;
                                     3: grasp_physics_filter_* (the teacher's filter);
                                     4: GRASP_PHYSICS_HAND_BARRETT, options.spread;
                                     5: options.collision, collision_parts;
                                     6: the guarded approach and the smooth lift
                                        (options.contact_force, lift_accel), rubber pads
                                        (pad_friction), the closed verdict and what the
                                        trial did to the object (result.closed_reason,
                                        tilt, tipping_angle, turn, approach_push,
                                        approach_peak, approach_load),
                                        grasp_physics_closed_reason_name,
                                        grasp_physics_pad_capacity
                                     7: grasp_physics_eval_judge (the judge of grasp/eval.h's
                                        experiments)
                                     8: plans (grasp_physics_trial_plan,
                                        grasp_physics_eval_plan_judge): the Barrett's spread
                                        for a thin object, grasp_physics_barrett_spread */

/* The hand model. */
#define GRASP_PHYSICS_HAND_PARALLEL_JAW 0u /* two plates, the grasp_sim_hand geometry (its
                                              "panda" preset: the Franka Hand's) */
#define GRASP_PHYSICS_HAND_BARRETT 1u      /* the Barrett BH8-280 (API minor 4), see below */

typedef struct grasp_physics_options {
  uint32_t struct_size;        /* sizeof(grasp_physics_options) */
  uint32_t hand_model;         /* GRASP_PHYSICS_HAND_PARALLEL_JAW (default) or _BARRETT */
  const grasp_sim_hand *hand;  /* geometry, and μ of the palm; NULL (default):
                                  GRASP_SIM_HAND_INIT (the BH8-280 as a parallel jaw, μ 0.5);
                                  copied. The Barrett model takes only its μ (its geometry is
                                  its own). The fingers and their pads are rubber:
                                  pad_friction */
  double grip_force;           /* N pushing each finger closed; default GRASP_SIM_GRIP_FORCE
                                  (15, sim.h: the fact's source), as the grasp check's hand */
  double density;              /* kg/m³ of an object whose mass is not known (uniform, filling
                                  the volume its mesh encloses); default
                                  GRASP_SIM_ASSUMED_DENSITY (400; README: what it gives the YCB
                                  scans against their measured masses) */
  double timestep;             /* s, (0, 0.01]; default 0.002 (MuJoCo's default). A stiff grip
                                  on a light object needs less: a 0.17 kg box in the Franka
                                  Hand's jaw held at 30 and 50 N, and was ejected at 70 N with
                                  2 ms steps; held at 70 N with 1 ms (tests/physics) */
  double approach_back;        /* m behind the planned pose the hand stands off before it moves
                                  in (the arm's pre-grasp pose); default 0.10 */
  double approach_overshoot;   /* m past the planned pose the guarded move may go; default 0.05 */
  double approach_speed;       /* m/s of the guarded move, (0, 5]; default 0.01: the last
                                  millimetres of a grasp are approached at about a centimetre a
                                  second. The first touch's impact, one step long, grows with
                                  it: on 48 of the teacher's grasps of the built-in objects a
                                  mean of 9.4 N at 1 cm/s, at most 30 N (a palm landing on an
                                  object the table holds; tests/physics prints both). (Before
                                  API minor 6, 0.25: the speed of the whole approach; an older
                                  caller's value is the guarded move's speed) */
  double close_time;           /* s the fingers get to close; default 0.5 */
  double lift;                 /* m; default 0.10 */
  double lift_speed;           /* m/s, the lift's top speed; default 0.20 */
  double hold;                 /* s held still after the lift; default 1.0 */
  double max_slip;             /* m the gripped point may move in the hand, lift and hold;
                                  default 0.02 */
  double spread;               /* rad, [0, π], GRASP_PHYSICS_HAND_BARRETT only: the spread of
                                  fingers 1 and 2; 0 (default): side by side, opposing finger
                                  3 along the closing axis, as the parallel-jaw planner assumes.
                                  Added in API minor 4: an older, shorter struct gets 0 */
  uint32_t collision;          /* how the object collides: GRASP_PHYSICS_COLLISION_HULL
                                  (default) or _DECOMPOSED. Added in API minor 5 */
  uint32_t collision_parts;    /* _DECOMPOSED: at most this many convex pieces, [1, 64];
                                  0 (default): 24 */
  /* Added in API minor 6 (an older, shorter struct gets the defaults): */
  double contact_force;        /* N, (0, 100]: the guarded move stops when the contact force on
                                  the hand exceeds it, and backs off until it is below; default
                                  0.2 — a few times a wrist force-torque sensor's resolution,
                                  and less than the friction that holds the lightest built-in
                                  object (the 57 g mug, 0.28 N) on the table, so that the
                                  approach stops at it instead of pushing it along */
  double lift_accel;           /* m/s², (0, 50]: the lift's acceleration and deceleration;
                                  default GRASP_SIM_LIFT_ACCEL (1.5) */
  double pad_friction;         /* Coulomb μ of the pads against the object, (0, 5]; default
                                  GRASP_SIM_PAD_FRICTION (1.0) */
} grasp_physics_options;

/* How the object collides (grasp_physics_options.collision, API minor 5). */
#define GRASP_PHYSICS_COLLISION_HULL 0u       /* as the convex hull of its vertices: fills a
                                                 handle's opening, a bowl's inside */
#define GRASP_PHYSICS_COLLISION_DECOMPOSED 1u /* as an approximate convex decomposition: the
                                                 solid voxelised (about 48 voxels along its
                                                 longest side), clustered into
                                                 collision_parts pieces, each a hull; openings
                                                 wider than a few voxels stay open */

#define GRASP_PHYSICS_OPTIONS_INIT                                                             \
  {sizeof(grasp_physics_options), GRASP_PHYSICS_HAND_PARALLEL_JAW, NULL, GRASP_SIM_GRIP_FORCE,   \
   GRASP_SIM_ASSUMED_DENSITY, 0.002, 0.10, 0.05, 0.01, 0.5, 0.10, 0.20, 1.0, 0.02, 0.0,         \
   GRASP_PHYSICS_COLLISION_HULL, 0u, 0.2, GRASP_SIM_LIFT_ACCEL, GRASP_SIM_PAD_FRICTION}

/* Why a trial was not held (grasp_physics_result.reason): the practical verdict. */
#define GRASP_PHYSICS_OK 0          /* held: lifted, and held through the hold */
#define GRASP_PHYSICS_NO_CONTACT 1  /* the fingers closed without touching the object */
#define GRASP_PHYSICS_DROPPED 2     /* the object stayed on, or fell back to, the table */
#define GRASP_PHYSICS_SLIPPED 3     /* off the table, but the gripped point moved max_slip or
                                       more in the hand */
#define GRASP_PHYSICS_UNSTABLE 4    /* the simulation diverged (a state not finite) or ran out
                                       of contact slots */

/* Why a trial was not closed (grasp_physics_result.closed_reason, API minor 6): the paper's
 * verdict, taken when the fingers stopped. */
#define GRASP_PHYSICS_CLOSED 0             /* closed: pressed from both sides, standing */
#define GRASP_PHYSICS_CLOSED_NO_CONTACT 1  /* no finger presses on the object */
#define GRASP_PHYSICS_CLOSED_ONE_SIDE 2    /* fingers press on it from one side only */
#define GRASP_PHYSICS_CLOSED_PUSHED_OVER 3 /* the approach tilted it past its tipping angle,
                                              or the closing did and did not take it from
                                              both sides */
#define GRASP_PHYSICS_CLOSED_UNSTABLE 4    /* the simulation diverged, or ran out of contact
                                              slots, before the fingers stopped */

/* What the approach stopped at (grasp_physics_result.touched). */
#define GRASP_PHYSICS_TOUCHED_NOTHING 0u /* nothing: it went approach_overshoot past the pose */
#define GRASP_PHYSICS_TOUCHED_OBJECT 1u  /* the hand pressed on the object */
#define GRASP_PHYSICS_TOUCHED_TABLE 2u   /* the hand pressed on the table (and not the object) */

/* Symbolic name of a reason ("ok", "no_contact", ...); "unknown" otherwise. Static. */
GRASP_API const char *grasp_physics_reason_name(int reason);

/* Symbolic name of a closed_reason ("closed", "no_contact", "one_side", "pushed_over",
 * "unstable"); "unknown" otherwise. Static. API minor 6. */
GRASP_API const char *grasp_physics_closed_reason_name(int closed_reason);

typedef struct grasp_physics_result {
  uint32_t struct_size;   /* sizeof(grasp_physics_result) or an older size (API minor 5's ends
                             after message), set by the caller; only that much is written */
  int reason;             /* GRASP_PHYSICS_*: held when GRASP_PHYSICS_OK */
  double rise;            /* m the object's centre of mass rose, start to end */
  double slip;            /* m the gripped point (the centre of the fingers' contacts with the
                             object when they stopped) moved in the hand, closed to end */
  double approach_travel; /* m the hand moved in from the stand-off pose before it stopped */
  double opening;         /* m between the finger plates' inner faces when closed */
  double mass;            /* kg of the object as simulated (its own, or density × volume) */
  uint32_t steps;         /* simulation steps taken */
  uint32_t touched;       /* what the approach stopped at: GRASP_PHYSICS_TOUCHED_* */
  char message[192];      /* one line, NUL-terminated, why it was not held; "" when held */
  /* Added in API minor 6: */
  int closed_reason;      /* GRASP_PHYSICS_CLOSED (0: closed) or why not, see above */
  uint32_t reserved;      /* 0 */
  double tilt;            /* rad the object had tilted, from how it rested, when the fingers
                             stopped */
  double tipping_angle;   /* rad it stands up to, as it rested on the table (its points within
                             2 mm of the table): tilted further, it would fall over; 0 when it
                             has no base to stand on */
  double turn;            /* rad the object turned in the hand, closed to end */
  double approach_push;   /* m the approach moved the object's centre of mass */
  double approach_peak;   /* N, the largest contact force on the hand (the sum of its contacts'
                             normal forces) during the approach: the impact of the first touch,
                             which lasts a step */
  double approach_load;   /* N the hand rests on the object and the table with (likewise) when
                             the fingers begin to close */
} grasp_physics_result;

#define GRASP_PHYSICS_RESULT_INIT                                                              \
  {sizeof(grasp_physics_result), 0, 0, 0, 0, 0, 0, 0u, 0u, {0}, 0, 0u, 0, 0, 0, 0, 0, 0}

/* The parallel jaw's torsional capacity, N·m (API minor 6): the torque about the closing axis
 * its two pads resist, with `options` (NULL: defaults), when a flat face covers both pads and
 * carries no other load: 2 × pad_friction × grip_force × the mean distance of a pad's spheres
 * from its centre. A gravity torque beyond it turns a held object about the closing axis;
 * the weight, which the same friction must carry, lowers it. tests/physics checks the model
 * against it.
 * Errors: GRASP_E_INVALID_ARGUMENT (out NULL, bad options), GRASP_E_VERSION. */
GRASP_API int grasp_physics_pad_capacity(const grasp_physics_options *options, double *out_newton_metres);

typedef struct grasp_physics grasp_physics;

/* Create a physics judge for trials with `options` (NULL: defaults; copied). The model is
 * built on the first trial with a scene and rebuilt only when the scene's object mesh or
 * table changes. The caller owns *out (grasp_physics_destroy).
 * Errors: GRASP_E_INVALID_ARGUMENT (out NULL, an option out of range, an invalid hand),
 *         GRASP_E_VERSION (struct_size), GRASP_E_NO_MEMORY. */
GRASP_API int grasp_physics_create(grasp_physics **out, const grasp_physics_options *options);

/* Release a judge. NULL is a no-op. */
GRASP_API void grasp_physics_destroy(grasp_physics *physics);

/* One trial of `tool_pose` (4x4 row-major, base frame, the tool frame of grasp.h: z the
 * approach, y the closing axis, origin at the palm face's centre) on `scene`'s object at the
 * scene's object pose. The scene is read, not modified. *out is written on GRASP_OK (a failed
 * grasp is GRASP_OK with out->reason set).
 * Cost: about 1,100 steps of timestep with the defaults (bench/physics_bench.cpp measures a
 * trial); building the model for a new object takes longer (its convex hull, MuJoCo's data).
 * Errors: GRASP_E_INVALID_ARGUMENT (NULL, a pose that is not rigid, an object mesh with
 *         inverted triangles or no volume; the message says which), GRASP_E_NO_OBJECT (no
 *         object in the scene), GRASP_E_VERSION, GRASP_E_INTERNAL (MuJoCo refused the
 *         model or failed; its message included). */
GRASP_API int grasp_physics_trial(grasp_physics *physics, const grasp_sim_scene *scene,
                                  const double tool_pose[16], grasp_physics_result *out);

/* The phases of a trial (grasp_physics_state.phase), in order. */
#define GRASP_PHYSICS_PHASE_APPROACH 0u /* settling, and moving in along the approach */
#define GRASP_PHYSICS_PHASE_CLOSE 1u    /* the fingers closing */
#define GRASP_PHYSICS_PHASE_LIFT 2u     /* lifting */
#define GRASP_PHYSICS_PHASE_HOLD 3u     /* holding still */

/* One simulated state of a trial (API minor 2): what is needed to draw or replay it. */
typedef struct grasp_physics_state {
  double time;            /* s since the trial began (a multiple of the timestep) */
  uint32_t phase;         /* GRASP_PHYSICS_PHASE_* the trial was in */
  uint32_t finger_count;  /* fingers in joints and finger_points: 2 (jaw) or 3 (Barrett) */
  double object_pose[16]; /* the object frame (the mesh's) in the base frame, 4x4 row-major */
  double hand_pose[16];   /* the tool frame as simulated (palm face centre; z the approach, y
                             the closing axis), base frame, 4x4 row-major */
  double joints[4];       /* each finger's closing joint: the jaw's m each plate has moved in
                             from open ([0] the +y plate, [1] the −y plate), the Barrett's
                             proximal angle of fingers 1, 2, 3 (rad, 0 open); [3] the
                             Barrett's spread (rad), else 0 */
  double finger_points[3][3][3]; /* per finger (finger_count of them), three points of its
                             inner face — at its base, its knuckle (the jaw: half way) and its
                             tip — base frame, m: enough to draw the hand */
} grasp_physics_state;

/* grasp_physics_trial, recording its states (API minor 2): the first (before any step), one
 * every `interval` seconds (rounded to whole timesteps, at least one) and the last of each
 * phase. The trial and *out are exactly grasp_physics_trial's: recording changes nothing.
 * `states` (caller-owned, `capacity` entries; NULL with capacity 0 to count only) receives
 * the first min(capacity, count) states and *out_count the count the trial produced
 * (ask again with a larger buffer to get them all). With the defaults a trial of about
 * 2.2 s gives about 112 states at interval 0.02.
 * Errors: as grasp_physics_trial, and GRASP_E_INVALID_ARGUMENT (out_count NULL, interval not
 *         in (0, 10] s, states NULL with capacity > 0). */
GRASP_API int grasp_physics_trial_recorded(grasp_physics *physics, const grasp_sim_scene *scene,
                                           const double tool_pose[16], double interval,
                                           grasp_physics_state *states, uint32_t capacity,
                                           uint32_t *out_count, grasp_physics_result *out);

/* The teacher's physics filter (API minor 3): a grasp_sim_demo_filter_fn (grasp/sim.h) that
 * keeps a demonstration only when its pose holds in a trial with `options`, so that a
 * training set teaches only grasps that hold in physics:
 *     grasp_physics_filter *f;  grasp_physics_filter_create(&f, NULL);
 *     dataset_options.demo_filter = grasp_physics_filter_keep;
 *     dataset_options.demo_filter_user_data = f;   ... generate ...
 *     grasp_physics_filter_destroy(f);
 * Thread-safe: grasp_physics_filter_keep may run on many threads at once (each takes a judge
 * of its own from the filter's pool, so a model is built once per thread and object). The
 * filter must outlive every call. A trial costs tens of milliseconds (bench/physics_bench.cpp):
 * filtering the paper-size training set (about 24,000 demonstrations) runs about as many
 * trials as demonstrations kept, up to 3 per demonstration wanted. */
typedef struct grasp_physics_filter grasp_physics_filter;

/* Create a filter trying poses with `options` (NULL: defaults; copied). The caller owns *out.
 * Errors: as grasp_physics_create. */
GRASP_API int grasp_physics_filter_create(grasp_physics_filter **out, const grasp_physics_options *options);

/* Release a filter. NULL is a no-op. */
GRASP_API void grasp_physics_filter_destroy(grasp_physics_filter *filter);

/* The grasp_sim_demo_filter_fn: `filter` a grasp_physics_filter. 1: the pose held in a trial
 * on the scene's object; 0: it did not; a negative GRASP_E_* status when the trial could not
 * run (grasp_physics_error_message on the calling thread says why). */
GRASP_API int grasp_physics_filter_keep(void *filter, const grasp_sim_scene *scene, const double tool_pose[16]);

/* Trials the filter has run and how many held, since it was created. Any out pointer may be
 * NULL. Errors: GRASP_E_INVALID_ARGUMENT (filter NULL). */
GRASP_API int grasp_physics_filter_counts(const grasp_physics_filter *filter, uint64_t *out_trials,
                                          uint64_t *out_held);

/* The grasp_eval_judge_fn of grasp/eval.h (API minor 7): `physics` a grasp_physics; one trial
 * (grasp_physics_trial) of the planned pose on the scene's object, its verdicts in *out — held
 * (reason), closed (closed_reason), their names, the object's mass and the message. Pass it as
 * grasp_eval_runner_options.judge with the grasp_physics as judge_user_data; the runner's
 * trials then run on the runner's thread with that judge. Errors: as grasp_physics_trial
 * (grasp_physics_error_message on the calling thread says why). */
GRASP_API int grasp_physics_eval_judge(void *physics, const grasp_sim_scene *scene, const double tool_pose[16],
                                       grasp_eval_verdict *out);

/* One trial of a plan (API minor 8): grasp_physics_trial of plan->pose, the hand pre-shaped
 * for what the plan says of the object — the Barrett's spread is
 * grasp_physics_barrett_spread(options, plan->width, plan->depth); the parallel jaw opens
 * fully whatever the plan, as the Franka Hand does. `plan` is borrowed for the call.
 * Errors: as grasp_physics_trial, and GRASP_E_INVALID_ARGUMENT (plan NULL, plan->fits not 0
 *         or 1, plan->width or plan->depth not in [0, 10] m), GRASP_E_VERSION
 *         (plan->struct_size). */
GRASP_API int grasp_physics_trial_plan(grasp_physics *physics, const grasp_sim_scene *scene,
                                       const grasp_eval_plan *plan, grasp_physics_result *out);

/* The grasp_eval_plan_judge_fn of grasp/eval.h (API minor 8): as grasp_physics_eval_judge, one
 * trial of the plan (grasp_physics_trial_plan). Pass it as grasp_eval_runner_options
 * .plan_judge with the grasp_physics as judge_user_data (`grasp demo --judge physics` does).
 * Errors: as grasp_physics_trial_plan. */
GRASP_API int grasp_physics_eval_plan_judge(void *physics, const grasp_sim_scene *scene, const grasp_eval_plan *plan,
                                            grasp_eval_verdict *out);

/* The spread (rad) the Barrett is pre-shaped to for an object `width` m wide between its
 * fingers and `depth` m deep beyond where its palm meets it (a grasp_eval_plan's; API minor
 * 8), the rule a robot executing the plan on a BH8-280 can follow too. At spread 0 the
 * opposing fingertips meet at the palm's centre line, their inner faces 8.5 cm from the palm,
 * the proximal links' inner faces then 8.0 cm apart (the kinematics above): an object
 * narrower and shallower than that, gripped with the palm on it, lies between the proximal
 * links, the distal links close behind it and the fingers stop against each other without
 * pressing on it. Such an object — width in (0, 8.0 cm), and seen less than 6.5 cm deep (one
 * view sees the near part of it) — is gripped with fingers 1 and 2 spread 0.8 rad, where
 * they close past finger 3 and wrap it; a figure of 0 (not observed), or a wider object or
 * one seen deeper, keeps options->spread (spread on a deep object the hand does worse).
 * 0.8 rad and 6.5 cm were chosen on seed 1's end-to-end grasps (src/physics/physics.h,
 * kBarrettThinSpread and kBarrettShallowSeen, has the figures). `options` NULL: defaults.
 * Errors: GRASP_E_INVALID_ARGUMENT (out_spread NULL, width or depth not in [0, 10] m, bad
 * options), GRASP_E_VERSION. */
GRASP_API int grasp_physics_barrett_spread(const grasp_physics_options *options, double width, double depth,
                                           double *out_spread);

/* Write the model for `scene` as the trials use it — an MJCF file (MuJoCo XML, the object's
 * mesh inline) that MuJoCo's own `simulate` viewer opens, with the object and the hand at the
 * origin (a trial sets their poses) — to `path`, atomically (a failed write leaves no file).
 * Errors: GRASP_E_INVALID_ARGUMENT, GRASP_E_NO_OBJECT, GRASP_E_IO. */
GRASP_API int grasp_physics_save_mjcf(grasp_physics *physics, const grasp_sim_scene *scene,
                                      const char *path);

/* The calling thread's message for the last failed grasp_physics_* call ("" if none); valid
 * until that thread's next grasp_physics_* call. */
GRASP_API const char *grasp_physics_error_message(void);

#ifdef __cplusplus
}
#endif

#endif /* GRASP_PHYSICS_H */
