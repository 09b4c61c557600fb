// grasp — the command-line tool: train, orient and evaluate the approach learner, simulate
// training data, record demonstrations on a robot, run the paper's experiments.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "cli.h"

namespace {

// Every command: its name, what runs it, a one-line summary (grasp --help) and its usage
// (grasp COMMAND --help), in one place. A command line is parsed by the command (cli::Args).
struct Command {
  const char* name;
  int (*run)(int, char**);
  const char* summary;
  const char* usage;
};

const Command kCommands[] = {
    {"demo", cli::cmd_demo, "the main job: the paper's experiments in the simulator, with a report",
     "usage: grasp demo [--out DIR] [--arm wam7|panda|ur5] [--quick] [--seed N | --seeds N|A..B|A,B,...] [--json]\n"
     "                  [--mesh-dir DIR [--train LIST] [--novel LIST]] [--grasp-trials N] [--no-fit-check]\n"
     "                  [--judge physics|both|geometric] [--teacher-judge physics|geometric] [--teacher-trials N]\n"
     "                  [--physics-hand jaw|barrett] [--physics-collision hull|decomposed] [--threads N]\n"
     "                  [--check-weight] [--prefer-centred N]\n"
     "  The main job: simulates the paper's training set (6 objects x 36 views, ~24k\n"
     "  demonstrations), trains, and runs the paper's experiments — leave-one-out\n"
     "  classification, random placements, novel objects, rotation errors, end-to-end\n"
     "  grasp success with IK on the chosen arm, per-stage timing — printing each result\n"
     "  beside the paper's. Writes report.md, results.json, model.grasp and figures to DIR\n"
     "  (default grasp-demo). --quick: a reduced run (12 views, fewer trials).\n"
     "  --mesh-dir DIR: the same experiments on meshes, e.g. data/meshes/ycb\n"
     "  (NAME/textured.obj folders or *.obj|*.ply|*.stl files); --train LIST (default\n"
     "  the YCB stand-ins for the paper's six) and --novel LIST (NAME or\n"
     "  NAME=TRAINING_NAME for a novel object resembling a trained one) choose them.\n"
     "  Grasps are oriented with layer 3's fit check for the simulated hand\n"
     "  (grasp_orient_options.hand_*); --no-fit-check: the paper's nearest demonstration.\n"
     "  --prefer-centred N: of the first N (1..32) demonstrations that fit, layer 3 takes the\n"
     "  one whose closing axis passes nearest the object's estimated centre of mass.\n"
     "  --check-weight: the grasp check (the teacher's and the trials') also weighs the\n"
     "  object: the pads' friction must carry its weight and resist its torque about the\n"
     "  closing axis (grasp/sim.h, rule 7). Both are off by default (measured: no gain).\n"
     "  --grasp-trials N: end-to-end grasps per object, at N rotations evenly spaced\n"
     "  (default 10, the paper's; 3 with --quick).\n"
     "  --judge physics|both|geometric: physics or both (one mode; the default when built with\n"
     "  libgrasp_physics, MuJoCo) also tries every executed grasp in MuJoCo and reports\n"
     "  its verdict beside the geometric grasp check's, with their agreement; geometric:\n"
     "  the grasp check alone (the only judge when built without MuJoCo).\n"
     "  --physics-hand: MuJoCo's hand — jaw (default: the parallel jaw the planner and\n"
     "  the check assume) or barrett (the paper's BH8-280, three fingers, spread 0).\n"
     "  --physics-collision: how objects collide in MuJoCo — hull (default: the convex\n"
     "  hull, filling handles and bowls) or decomposed (about 24 convex pieces).\n"
     "  --threads N: threads simulating the training set (0, default: one per core; the\n"
     "  results are the same for any N).\n"
     "  --teacher-judge physics (the default when built with MuJoCo): the teacher keeps\n"
     "  only demonstrations that hold — a grip the weight rule finds carrying the object\n"
     "  with room to spare (load share <= 0.1) is kept at once, any other only when it\n"
     "  holds in a MuJoCo trial, at most --teacher-trials N (default 8) trials a\n"
     "  demonstrated view: an object whose grips the rule cannot decide (a drill gripped\n"
     "  on its handle) gets fewer demonstrations; geometric: the checks alone.\n"
     "  --seeds: the whole demo once per seed (N: the seeds 2..N+1, seed 1 being the one\n"
     "  the demo's constants were chosen on; A..B a range; A,B,... a list); the table gives\n"
     "  each rate over the pooled trials with its 95% Wilson interval, a target met when\n"
     "  the interval's lower bound reaches it, per object too; results.json keeps every\n"
     "  seed's figures (per_seed) and the report details the first seed's run.\n"},
    {"simulate", cli::cmd_simulate, "write a training dataset folder from the simulator",
     "usage: grasp simulate --out DATASET [--objects builtin|novel|LIST] [--mesh-dir DIR]\n"
     "                      [--views 36] [--demo-stride 3] [--demo-scale 1] [--seed N] [--ideal] [--json]\n"
     "                      [--camera-like CAPTURE | --camera FILE.json] [--noise MODEL] [--threads N]\n"
     "  The paper's training set from the simulator: per object, VIEWS rendered views at\n"
     "  360°/VIEWS steps and the teacher's demonstrations at every DEMO-STRIDE-th view.\n"
     "  LIST: comma-separated built-in names, mesh files and NAME=FILE items. Each object's\n"
     "  name is its class: a mesh is named NAME=FILE's NAME, else its YCB folder\n"
     "  (NAME/textured.obj, NAME/google_16k/textured.obj), else its file's stem; two files\n"
     "  that would get one name are an error unless both are given it with NAME=FILE.\n"
     "  --mesh-dir DIR: the meshes of a folder (YCB layout, or *.obj|*.ply|*.stl), all of\n"
     "  them or those --objects names (NAME,NAME,...). Prints views and demonstrations per\n"
     "  class and warns of any class the teacher could not demonstrate (an open container\n"
     "  no side or top grasp fits, such as a wide shallow bowl, is demonstrated by its rim).\n"
     "  --ideal renders without sensor noise. --threads N: threads rendering and teaching\n"
     "  (0, default: one per core; the dataset is the same for any N).\n"
     "  The camera is the paper's head camera unless --camera-like CAPTURE (an RGB-D capture\n"
     "  folder or an organized PCD: its intrinsics, image size, height, pitch and roll over\n"
     "  the table and the object's distance, measured from the capture) or --camera FILE.json\n"
     "  ({width, height, fx, fy, cx, cy} and eye + target, or camera_to_base as 16 numbers;\n"
     "  optional baseline, min_depth, max_depth) gives another. The dataset records it.\n"
     "  --noise passive_stereo|active_stereo: the sensor noise model (docs/SIMULATOR.md);\n"
     "  passive_stereo (a BumbleBee2) unless --camera-like is an RGB-D capture folder, which\n"
     "  gets active_stereo and a RealSense D435's 5 cm baseline.\n"},
    {"record", cli::cmd_record, "teach on a robot: capture views, record demonstrated poses",
     "usage: grasp record --camera PLUGIN [--camera-config F|JSON] --arm PLUGIN [--arm-config F|JSON]\n"
     "                    --out DATASET [--script FILE] [--isolate]\n"
     "  The teaching workflow. Commands, one per line (typed at the prompt, or read from --script):\n"
     "    class NAME          the object now on the table\n"
     "    view ALPHA          capture a view of it, rotated ALPHA degrees about the vertical, and put\n"
     "                        the arm in teach mode\n"
     "    pose  (or Enter)    record the arm's current tool pose as a demonstration of that view\n"
     "    joints Q1 .. Qn     move a simulated arm's joints as an operator would (teach mode)\n"
     "    save                read DATASET back and say what it holds; quit (or end of input) stops\n"
     "  Every view and pose is in DATASET as soon as it is recorded (a dataset there is continued;\n"
     "  DATASET is locked while the command runs). Captures must be in base coordinates (give the\n"
     "  camera its extrinsics). --isolate runs the drivers in child processes: one that crashes or\n"
     "  hangs fails the command with a message.\n"},
    {"teach", cli::cmd_teach, "teach in a browser, without a robot: place the hand on a capture's points",
     "usage: grasp teach --dataset DATASET (--capture DIR | --cloud FILE.pcd | --camera PLUGIN [--camera-config F|JSON])\n"
     "                   [--extrinsics FILE] [--intrinsics FILE] [--hand barrett|panda] [--port N] [--seed N]\n"
     "                   [--web-dir DIR]\n"
     "  Serves a page on 127.0.0.1 (the port it prints; --port 0, the default, takes a free one):\n"
     "  the view's points in 3D and the hand (the --hand preset's geometry) to place with the\n"
     "  mouse (drag the gizmo; W move, E rotate) and the keyboard (arrows, PageUp/PageDown move\n"
     "  5 mm; [ ] , . ; ' turn 5 degrees; Enter records), judged live by the library's fit check.\n"
     "  Capture the view (its class and rotation in degrees), record demonstrations, undo, take\n"
     "  the next view. Every step is in DATASET when the page shows it (grasp train --dataset\n"
     "  reads it); several tabs or a reload see the same session; a second grasp teach (or\n"
     "  grasp_ros_teach) on DATASET is refused while this one runs. A capture without extrinsics\n"
     "  is kept in the frame its table implies (z up). Ctrl-C stops.\n"},
    {"train", cli::cmd_train, "train a model on a dataset folder",
     "usage: grasp train --dataset DATASET --out MODEL [--grid N] [--degree D --c C --coef0 X]\n"
     "                   [--folds K] [--seed N] [--skip-unusable-views] [--concavity-angle DEG]\n"
     "                   [--size-weight W] [--json]\n"
     "  Trains on every view and demonstration of a dataset folder and writes the model.\n"
     "  By default the SVM's degree, C and coef0 are chosen by K-fold cross-validation;\n"
     "  giving any of --degree/--c/--coef0 fixes them instead. A view whose object is not\n"
     "  found fails training, named; --skip-unusable-views leaves such views out (with the\n"
     "  demonstrations at their α) and lists them. --concavity-angle DEG: isolation in\n"
     "  clutter (preprocessing cuts concave folds sharper than DEG, where objects touch or\n"
     "  stand on each other; 40 measured best on real scenes; it also cuts parts that meet\n"
     "  at concave edges, such as a handle); the model keeps it, and orient uses it.\n"
     "  --size-weight W: layer 1 also sees the object's size in metres (an extension, not the\n"
     "  paper's feature: its extents times W appended to the grid feature).\n"},
    {"eval", cli::cmd_eval, "the paper's protocol on a labelled dataset (leave-one-out or a model)",
     "usage: grasp eval --dataset DATASET [--model MODEL] [--folds K] [--seed N]\n"
     "                  [--concavity-angle DEG] [--size-weight W] [--json]\n"
     "       grasp eval --model MODEL --captures DIR [--min-probability P] [--json]\n"
     "  Without --model: the paper's leave-one-out protocol on the dataset (each view\n"
     "  classified by an SVM trained on the others, its rotation estimated among the\n"
     "  other views of its class); --folds K for K-fold instead.\n"
     "  With --model: the model scored on every view of the dataset.\n"
     "  Prints accuracy, the confusion matrix and rotation errors per class.\n"
     "  With --captures DIR: the model judged on labelled real captures, the sub-folders of\n"
     "  DIR holding label.json (RGB-D capture folders) and the FILE.pcd files beside a\n"
     "  FILE.label.json ({\"class\": NAME, optional \"grasp_point\": [x, y, z] in the\n"
     "  capture's coordinates; without it the object nearest the image centre}): per capture\n"
     "  the class, its probability, the vote share and time, accuracy over captures of\n"
     "  trained classes, and the confusion matrix (untrained labels as extra rows);\n"
     "  --min-probability P: captures whose class probability is below P count as\n"
     "  \"unknown\" (grasp_orient_options.min_class_probability). docs/captures-format.md.\n"},
    {"orient", cli::cmd_orient, "the approach for an object in a capture (and joints with an arm)",
     "usage: grasp orient --model MODEL (--cloud FILE.pcd | --capture DIR | --camera PLUGIN\n"
     "                    [--camera-config F]) [--extrinsics F] [--intrinsics F] --point X,Y,Z\n"
     "                    [--frame base|camera] [--arm PLUGIN [--arm-config F]]\n"
     "                    [--hand-aperture M [--hand-friction MU]] [--min-probability P]\n"
     "                    [--isolate] [--json]\n"
     "  The approach for grasping the object at --point: class, its probability and vote\n"
     "  share, rotation α,\n"
     "  the hand pose T = [R | p], and joint angles with --arm (e.g. --arm arm_dh\n"
     "  --arm-config wam.json, or --arm-config '{\"preset\": \"wam7\"}').\n"
     "  --hand-aperture: layer 3's fit check for a hand that opens M metres (the Barrett:\n"
     "  0.15), with --hand-friction its pads' μ (grasp_orient_options.hand_*).\n"
     "  --isolate: the drivers run in child processes (grasp.h, \"Drivers\").\n"
     "  --intrinsics F (JSON: width, height, fx, fy, cx, cy; an RGB-D capture's\n"
     "  intrinsics.json): the camera's, which an unorganized PCD (HEIGHT 1) is projected\n"
     "  through into an image; its points must be in the camera's optical frame.\n"
     "  --min-probability P: an object whose class probability is below P is refused as\n"
     "  unknown (exit 1, GRASP_E_UNKNOWN_OBJECT) instead of given a grasp.\n"},
    {"segment", cli::cmd_segment, "preprocessing alone: table, removed points, the isolated object",
     "usage: grasp segment (--cloud FILE.pcd | --capture DIR | --camera PLUGIN [--camera-config F|JSON])\n"
     "                     [--extrinsics F] [--intrinsics F] [--point X,Y,Z [--frame base|camera]]\n"
     "                     [--out FILE.pcd] [--concavity-angle DEG] [--isolate] [--json]\n"
     "  Preprocessing alone: the table plane found, the points removed at each step, and the\n"
     "  object isolated near --point (the largest object without it). --out writes the object\n"
     "  as an organized PCD (other pixels NaN). --intrinsics as for orient (an unorganized\n"
     "  PCD needs them). --concavity-angle DEG: isolation in clutter, as for train.\n"
     "  --isolate runs the camera driver in a child\n"
     "  process (a driver that crashes or hangs fails the command with a message).\n"},
    {"info", cli::cmd_info, "describe a model file",
     "usage: grasp info MODEL [--json]\n  Classes, views, demonstrations and SVM parameters of a model file.\n"},
    {"plugin", cli::cmd_plugin, "plugin check FILE.so: conformance run of a driver",
     "usage: grasp plugin check [--config JSON] [--samples N] [--no-motion] [--in-process]\n"
     "                          [--timeout SECONDS] FILE.so\n"
     "  The driver conformance run (the same as grasp-plugin-check); each phase runs in a\n"
     "  child process, so a driver that crashes or hangs is reported, not fatal.\n"},
    {"bench", cli::cmd_bench, "the headline performance figures (train, load, orient, memory pass)",
     "usage: grasp bench [--quick] [--calls 30] [--loads 5] [--keep-model FILE] [--json]\n"
     "  The headline performance figures in one run, through the C ABI: the simulator's\n"
     "  paper-size training set (6 objects x 36 views, ~24k demonstrations) generated and\n"
     "  trained (SVM model selection included), the model saved and loaded --loads times,\n"
     "  and --calls orients on each of six simulated 640x480 frames (after one warm-up\n"
     "  call each), per stage, against one pass over the same frames' floats. Medians of\n"
     "  wall and thread-CPU time, with the load average. --quick: a 12-view set and a few\n"
     "  calls (a smoke test: its figures are not the paper-size ones). Progress on stderr.\n"
     "  The full suite, with the side-by-side comparisons: make bench (bench/RESULTS.md).\n"},
    {"version", cli::cmd_version, "library and ABI versions",
     "usage: grasp version [--json]\n  Library release, ABI major and API version.\n"},
};

void usage(FILE* out) {
  std::fprintf(out,
               "usage: grasp <command> [options]   (grasp <command> --help for its options)\n\n"
               "How a robot hand should approach an unknown object, learned from demonstrations\n"
               "(Balaguer & Carpin). Commands:\n");
  for (const Command& c : kCommands) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
  std::fprintf(out,
               "\nEvery command prints text for people, or one JSON document on stdout with --json\n"
               "(progress and logs go to stderr). Exit status: 0 success, 1 failure, 2 bad usage.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? cli::kExitUsage : cli::kExitOk;
  }
  if (!std::strcmp(argv[1], "--version")) return cli::cmd_version(argc, argv);
  for (const Command& c : kCommands) {
    if (std::strcmp(argv[1], c.name) != 0) continue;
    for (int i = 2; i < argc; ++i)
      if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
        std::fputs(c.usage, stdout);
        return cli::kExitOk;
      }
    try {
      return c.run(argc, argv);
    } catch (const cli::UsageError& e) {
      std::fprintf(stderr, "grasp %s: %s\n", c.name, e.what());
      return cli::kExitUsage;
    } catch (const cli::Failure& e) {
      std::fprintf(stderr, "grasp %s: %s\n", c.name, e.what());
      return cli::kExitFailure;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "grasp %s: %s\n", c.name, e.what());
      return cli::kExitFailure;
    }
  }
  std::fprintf(stderr, "grasp: unknown command \"%s\"\n\n", argv[1]);
  usage(stderr);
  return cli::kExitUsage;
}
