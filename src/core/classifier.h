// Layer 1: multi-class support vector machine, one-against-one, polynomial kernel
//   K(x, y) = (γ·xᵀy + coef0)^degree
// (paper §III-B). Each pair of classes has a binary C-SVM trained by SMO (Platt's sequential
// minimal optimisation with libsvm's second-order working-set selection) on a precomputed Gram
// matrix; a query is assigned to the class with most pairwise votes, and the vote share
// votes / (classes − 1) is reported as the confidence.
//
// Why not OpenCV's ml::SVM: model selection here evaluates every (degree, C, coef0) on k folds
// from one matrix of dot products (the polynomial kernel is a function of xᵀy), which keeps
// training on the paper-size set (216 × 7500 features) well under the 3 s budget, and libgrasp
// stays free of OpenCV.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

namespace grasp {

struct SvmParams {
  uint32_t degree = 3;
  double c = 10.0;      // box constraint
  double coef0 = 1.0;
  double gamma = 0.0;   // 0: 1 / (features · variance of all feature values) ("scale")
};

struct SvmOptions {
  // Choose degree, C and coef0 by stratified k-fold cross-validation on the training set
  // (grids below); otherwise use `params` as given.
  bool select = true;
  uint32_t folds = 5;
  std::vector<uint32_t> degrees = {1, 2, 3, 4};
  std::vector<double> cs = {0.1, 1, 10, 100, 1000};
  std::vector<double> coef0s = {0, 1};
  SvmParams params;
  double tolerance = 1e-3;     // SMO stopping criterion (libsvm's default)
  uint32_t max_iterations = 100000;

  void validate() const;
};

// What model selection found (or the fixed parameters and their training accuracy).
struct SvmReport {
  SvmParams chosen;
  double cv_accuracy = -1;  // mean held-out accuracy of the chosen parameters; −1 if not selected
  uint32_t candidates_tried = 0;
  uint32_t support_vectors = 0;
};

struct SvmPrediction {
  uint32_t label = 0;
  uint32_t votes = 0;
  double confidence = 0;  // votes / (classes − 1); 1 for a single class
};

class SvmClassifier {
 public:
  // Trains on n rows of X (n × d, row-major), labels in 0..classes−1 (every class present).
  // `progress(fraction)` returns false to cancel (then Error(kCancelled) is thrown).
  static SvmClassifier train(const Eigen::Ref<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& x,
                             const std::vector<uint32_t>& labels, uint32_t classes,
                             const SvmOptions& options, uint64_t seed,
                             const std::function<bool(double)>& progress, SvmReport* report);

  // Classifies one feature vector (d floats). `scratch` holds support_vector_count() + the
  // number of class pairs doubles after the first call; no allocation once it has that size.
  SvmPrediction predict(const float* x, std::vector<double>& scratch, std::vector<uint32_t>& votes) const;

  uint32_t classes() const { return s_.classes; }
  size_t dimension() const { return size_t(s_.support.cols()); }
  size_t support_vector_count() const { return size_t(s_.support.rows()); }
  const SvmParams& params() const { return s_.params; }

  // Serialisation support (model files): the raw state, validated by from_state.
  struct State {
    SvmParams params;
    uint32_t classes = 0;
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> support;
    // Per pair (i < j, in order (0,1), (0,2), …, (1,2), …): rho and one coefficient per support
    // vector (α·y, 0 where the vector is not a support vector of that pair).
    std::vector<double> rho;
    Eigen::MatrixXd coef;  // pairs × support vectors
  };
  const State& state() const { return s_; }
  // Throws Error(kCorrupt) when the state is inconsistent (sizes, non-finite values).
  static SvmClassifier from_state(State state);

 private:
  State s_;
};

// The polynomial kernel from a dot product.
inline double poly_kernel(double dot, const SvmParams& p) {
  const double base = p.gamma * dot + p.coef0;
  double r = 1;
  for (uint32_t i = 0; i < p.degree; ++i) r *= base;
  return r;
}

}  // namespace grasp
