// The figures Balaguer & Carpin report ("A learning method to determine how to approach an
// unknown object to be grasped"), and the targets this project holds its reproduction to, in
// one place: `grasp demo`'s results, report and figures, `grasp bench`, and the Python
// package's grasp.eval.PAPER / PAPER_TIMING_MS (through the module) all read them here.
// Header-only constants; shares (0..1) unless a name says otherwise.
#pragma once

namespace grasp::paper {

// The training set (§IV): 6 objects × 36 views, with the demonstrations shown.
inline constexpr int kViews = 216;
inline constexpr int kDemonstrations = 23984;

inline constexpr double kLeaveOneOutAccuracy = 0.9769;   // Table 2
inline constexpr double kPlacementAccuracy = 0.90;       // Table 3
inline constexpr double kNovelAssociation = 0.8417;      // Table 4
// Fig. 9: rotation within one step (10°), asymmetric and partially symmetric objects.
inline constexpr double kRotationAsymmetric = 0.875;
inline constexpr double kRotationPartiallySymmetric = 0.75;
// End-to-end grasp success (§IV): trained objects × 10 rotations, similar novel, completely novel.
inline constexpr double kGraspTrained = 0.8166;
inline constexpr double kGraspSimilarNovel = 0.7666;
inline constexpr double kGraspCompletelyNovel = 0.8333;

// Table 5, milliseconds per stage of the Matlab implementation, in the table's order.
struct StageMs {
  const char* stage;
  double ms;
};
inline constexpr StageMs kTimingMs[] = {{"outlier removal", 361.3}, {"classification", 103.1},
                                        {"nearest neighbour", 6.5},  {"wrist", 4.4},
                                        {"IK", 20.0},                {"total", 495.3}};
inline constexpr double kTotalMs = 495.3;

// This project's targets for its reproduction (the issues' acceptance figures).
namespace target {
inline constexpr double kLeaveOneOutAccuracy = 0.99;
inline constexpr double kPlacementAccuracy = 0.95;
inline constexpr double kRotationAsymmetric = 0.95;
inline constexpr double kRotationPartiallySymmetric = 0.90;
inline constexpr double kGraspTrained = 0.90;
inline constexpr double kGraspSimilarNovel = 0.85;
inline constexpr double kGraspCompletelyNovel = 0.85;
inline constexpr double kTotalMs = 5.0;  // time per grasp
}  // namespace target

}  // namespace grasp::paper
