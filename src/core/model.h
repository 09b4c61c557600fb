// The trained model and the two operations on it: train (dataset → model) and orient
// (model + frame + p_g → approach). A Model is immutable once built: any number of threads may
// orient with one Model at once, each with its own OrientWorkspace.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/approach.h"
#include "core/hand_fit.h"
#include "core/arm.h"
#include "core/classifier.h"
#include "core/camera_geometry.h"
#include "core/dataset.h"
#include "core/error.h"
#include "core/feature.h"
#include "core/preprocess.h"
#include "core/rotation.h"

namespace grasp {

struct TrainOptions {
  PreprocessOptions preprocess;  // also used when orienting with the model
  uint32_t grid_size = 50;       // paper: 50 → 7500 features
  SvmOptions svm;
  RotationOptions rotation;
  // A GRASP_DEMO_REF_VIEW demonstration belongs to the view of its class whose α is within
  // this of its own (radians).
  double view_match_tolerance = 1e-3;
  // false (the default): a view whose object is not found fails training, named. true: such a
  // view is left out, with the demonstrations that refer to it, and the report lists it (a
  // class left without views or demonstrations still fails). Training only: cross-validation
  // judges every view.
  bool skip_unusable_views = false;
  // The metric-size extension of layer 1's feature (core/feature.h, size_feature): 0 (the
  // default) is the paper's grid feature alone; > 0 appends the object's extents in metres
  // times this weight, so that objects of one shape and different sizes are told apart.
  // Measurements: docs/ARCHITECTURE.md, "Layer 1 and size".
  double size_weight = 0;
  void validate() const;
  // Layer 1's feature length with these options.
  size_t feature_length() const { return grasp::feature_length(grid_size, size_weight); }
};

// A view training left out (TrainOptions::skip_unusable_views): its dataset index and why.
struct SkippedView {
  uint32_t view = 0;
  std::string reason;
};

// Training stages reported to the progress callback.
enum class TrainStage : int { kViews = 0, kClassifier = 1, kDemonstrations = 2 };

// progress(stage, fraction of the whole training in [0, 1]) returns false to cancel.
using TrainProgress = std::function<bool(TrainStage, double)>;

struct TrainReport {
  SvmReport svm;
  uint32_t classes = 0, views = 0, demonstrations = 0;  // what the model holds
  std::vector<SkippedView> skipped_views;                // skip_unusable_views: left out
  uint32_t skipped_demonstrations = 0;                   // ... with their views
  uint64_t ns_views = 0, ns_classifier = 0, ns_demonstrations = 0;
};

struct Model {
  TrainOptions options;
  uint64_t seed = 1;
  std::vector<std::string> class_names;
  SvmClassifier classifier;
  // Per training view, grouped by class (class c owns [class_view_begin[c], class_view_begin[c+1])).
  std::vector<uint32_t> class_view_begin;
  std::vector<ShapeSignature> view_shapes;
  std::vector<double> view_alphas;
  // Bearing of each view's camera as seen from the object (core/view.h; 0 when unknown), and
  // the apparent rotation α − bearing in [0, 2π) layer 2 matches on (set by index_views).
  std::vector<double> view_bearings;
  std::vector<double> view_apparent;
  std::vector<uint32_t> view_dataset_index;
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> view_features;  // same order
  // Layer 2's rotation features of the views (core/rotation.h), derived from view_features,
  // and row pointers into them.
  FeatureRows view_rotation_features;
  std::vector<const float*> view_feature_rows;

  // Views of class c for layer 2 (pointers into this model).
  ClassRotationViews rotation_views(uint32_t c) const;
  // Layer 2 for an object of class c seen as `view`, whose layer-1 grid feature is `feature`:
  // the rotation estimate with dataset view indices and α as seen from this view's camera
  // bearing. rotation_scratch holds the rotation feature (kFeature).
  RotationEstimate estimate_rotation(uint32_t c, const CanonicalView& view, const float* feature,
                                     std::vector<float>& rotation_scratch) const;
  // Sets view_rotation_features, view_feature_rows and view_apparent from view_features,
  // view_alphas and view_bearings (after building or loading).
  void index_views();
  ApproachTable approach;
  TrainReport report;
  // The camera the model was trained for: the dataset's, else measured from its views
  // (training_camera()); source kNone when unknown (model files of format 3 and older).
  CameraGeometry training_camera;

  uint32_t class_count() const { return uint32_t(class_names.size()); }
};

// What training computes for each view of a dataset: its grid feature (one row each), shape
// signature, camera bearing, preprocessed cloud mean and class.
struct TrainingViews {
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> features;
  std::vector<ShapeSignature> shapes;
  std::vector<double> bearings;
  std::vector<Eigen::Vector3d> means;
  std::vector<uint32_t> labels;
  std::vector<uint32_t> dataset_index;  // row i is dataset view dataset_index[i]
  std::vector<SkippedView> skipped;     // options.skip_unusable_views: the views left out
};

// Preprocesses every view (the largest object above its table; view i seeded with seed + i).
// Throws Error naming the view that failed — unless options.skip_unusable_views, when a view
// whose object is not found (kNoObject) is left out and listed. progress(fraction) after each
// view.
TrainingViews process_views(const Dataset& dataset, const TrainOptions& options, uint64_t seed,
                       const std::function<void(double)>& progress);

// The camera `dataset`'s views were taken with: its recorded camera, else the median-height
// measurement (measure_camera) of the first view of each class, up to 8; source kNone when
// none could be measured.
CameraGeometry training_camera(const Dataset& dataset, const PreprocessOptions& options, uint64_t seed);

// Trains on every view and demonstration of `dataset`. Throws Error: kInvalidArgument for an
// unusable dataset (no views, a class without demonstrations, a demonstration without its
// view), kNoObject naming the view whose object could not be found, kCancelled.
std::shared_ptr<const Model> train(const Dataset& dataset, const TrainOptions& options,
                                   uint64_t seed, const TrainProgress& progress,
                                   TrainReport* report = nullptr);

struct OrientOptions {
  const Arm* arm = nullptr;        // when set, joint angles are computed
  const double* ik_seed = nullptr; // arm->dof() values, or null: the arm's current joints
  // Position of the returned pose: the demonstrated hand position brought back (true, the
  // default: the hand is placed as the operator placed it relative to the object, which keeps
  // its fingers around the object), or p_g itself (false: the paper's T = [R_g | p_g]).
  // Measured on the simulated end-to-end experiment (`grasp demo`, 60 grasps of the trained
  // objects with the WAM): 45.0% succeed with p_g, 76.7% with the demonstrated position.
  bool demonstrated_position = true;
  // Layer 3's fit check (core/hand_fit.h): off unless hand.max_aperture > 0.
  HandFit hand;
  // > 0: an object whose class probability is below it throws kUnknownObject after layer 1
  // (kInvalidArgument when the model has no probabilities). [0, 1).
  double min_class_probability = 0;
};

// What orient answers, the one record of it: every field in the caller's (input) coordinates
// — layer 3 works in the working frame (PreprocessResult::working_from_input) and its answer
// is brought back once, in orient(). The C ABI's grasp_orient_result and Python's OrientResult
// are each filled from this by one function.
struct OrientResult {
  // Layer 1.
  uint32_t class_id = 0;
  uint32_t votes = 0;
  double confidence = 0;
  double class_probability = -1;  // SvmPrediction::probability
  uint32_t most_probable_class = 0;
  // Layer 2: candidate views as dataset view indices, α in this camera's bearing.
  RotationEstimate rotation;
  double alpha_g = 0;
  // Layer 3: the demonstration taken (dataset index), its view's α_d, α_t (radians, (−π, π]),
  // |demonstrated relative position − (p_p − p_m)| (metres).
  uint32_t demonstration = 0;
  double view_alpha = 0, alpha_t = 0, demonstration_distance = 0;
  // The fit check (HandFit; zeros when off): candidates examined, whether the returned one
  // fits, the observed width between its plates and depth over its palm (m), the shift along
  // its closing axis (m) and the turn about the vertical (rad) it was fitted with
  // (ApproachResult).
  uint32_t fit_tried = 0;
  bool fits = false;
  double fit_width = 0, fit_depth = 0, fit_shift = 0, fit_yaw = 0;
  // The answer: T = [R_g | p] (R_g is its rotation; p the hand's position, or p_g with the
  // paper's position), p_g as given, p_p, where the demonstrated hand was, and p_m.
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
  Eigen::Vector3d grasp_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d projected_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d demonstrated_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d object_mean = Eigen::Vector3d::Zero();
  // The object: points kept by preprocessing; it touches the image border (PreprocessResult),
  // and the share of its pixel box's outline on the border.
  uint32_t kept_points = 0;
  bool truncated = false;
  double border_fraction = 0;
  // Joint angles (arm set): ik_status is kOk and q[0..dof) holds them, or kUnreachable.
  Status ik_status = Status::kOk;
  uint32_t dof = 0;
  double q[kMaxDof] = {};
  uint64_t ns_preprocess = 0, ns_classify = 0, ns_rotation = 0, ns_approach = 0, ns_ik = 0, ns_total = 0;
};

// Per-thread scratch: after the first call for a frame size, orienting allocates nothing.
struct OrientWorkspace {
  PreprocessWorkspace pre;
  PreprocessResult object;
  CanonicalView view;
  std::vector<float> feature, rotation_feature;
  std::vector<Eigen::Vector3f> fit_points;  // layer 3's fit check: fit_samples
  std::vector<uint32_t> fit_pixels;
  std::vector<uint32_t> counts;
  std::vector<double> kernel;
  std::vector<uint32_t> votes;
};

// The options of one orient call from what a caller gives (the C ABI's grasp_orient_options,
// Python's keyword arguments): the arm (may be null), an IK seed of ik_seed_count values (may
// be null; it needs an arm and must have its dof), the paper's T = [R_g | p_g] or the
// demonstrated position, and the hand. Throws Error(kInvalidArgument) naming a bad hand
// field, a seed without an arm, or a seed of the wrong length.
OrientOptions orient_options(const Arm* arm, const double* ik_seed, size_t ik_seed_count, bool paper_position,
                             const HandFit& hand, double min_class_probability = 0);

// Orients on one frame. grasp_point is in the frame's coordinates. Throws Error: kNoObject
// (preprocessing found nothing near p_g), kUnknownObject (below min_class_probability), kInvalidArgument (non-finite p_g, an arm with a
// sensor-frame capture whose base frame is unknown), kPlugin (the arm driver failed).
void orient(const Model& model, const FrameRef& frame, const Eigen::Vector3d& grasp_point,
            const OrientOptions& options, OrientWorkspace& ws, OrientResult& out);

// The fit check at a pose a person placed (grasp_fit_check, `grasp teach`), no model needed:
// the object nearest the point between the plates (hand.finger_length / 2 ahead of the pose
// along its approach) isolated as orient isolates p_g's (`options`, `seed`), its points and
// normals as layer 3 reads them, and fit_at_pose there. `pose` in the frame's coordinates.
// ws.object holds the object afterwards. Throws kInvalidArgument (the hand off or invalid, a
// pose that is not rigid), kNoObject (nothing there).
PoseFit fit_check(const FrameRef& frame, const Eigen::Matrix4d& pose, const HandFit& hand,
                  const PreprocessOptions& options, uint64_t seed, OrientWorkspace& ws);

// Model files: one file, magic + format version + CRC-32-checked sections; written to a
// temporary file in the same folder, fsync'ed and renamed over `path`, so a crash leaves the
// old file or the new one. load validates every field: kIo (cannot read), kCorrupt
// (truncated, checksum, impossible value), kVersion (a newer format).
// Largest model file (and serialized model) in bytes: grasp.h's GRASP_MAX_MODEL_BYTES.
inline constexpr uint64_t kMaxModelBytes = uint64_t(1) << 31;

// An upper bound of the serialized size of a model trained on `views` views of `classes`
// classes with `demonstrations` demonstrations at `grid_size`: train refuses (kInvalidArgument)
// a dataset whose bound exceeds kMaxModelBytes before it allocates anything.
uint64_t model_bytes_bound(uint64_t classes, uint64_t views, uint64_t demonstrations, uint32_t grid_size);

void save_model(const Model& model, const std::string& path);
std::shared_ptr<const Model> load_model(const std::string& path);

// The same in memory (what save/load use; fuzzers use these directly).
std::string serialize_model(const Model& model);
std::shared_ptr<const Model> deserialize_model(const std::string& bytes);

}  // namespace grasp
