// Layer 1: multi-class support vector machine, one-against-one, polynomial kernel
//   K(x, y) = (γ·xᵀy + coef0)^degree
// (paper §III-B). Each pair of classes has a binary C-SVM trained by SMO (Platt's sequential
// minimal optimisation with libsvm's second-order working-set selection) on a precomputed Gram
// matrix; a query is assigned to the class with most pairwise votes, and the vote share
// votes / (classes − 1) is reported as the confidence.
//
// Class probabilities (libsvm's "-b 1"): each pair's decision value f is mapped to
// P(a | a or b) = 1 / (1 + exp(A f + B)) by a sigmoid fitted to decision values of held-out
// samples (Platt 2000, with the Newton method of Lin, Lin & Weng 2007), from an internal
// 5-fold cross-validation of the pair's machine at training; the pairwise probabilities are
// coupled into one distribution over the classes by Wu, Lin & Weng (2004), method 2:
//   min_p Σ_i Σ_{j≠i} (r_ji p_i − r_ij p_j)²  subject to Σ p = 1.
// The reported class stays the vote winner (its probability may, rarely, not be the largest).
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
  // (grids below): the best held-out accuracy, ties broken by the held-out hinge score
  // (classifier.cpp); otherwise use `params` as given.
  bool select = true;
  uint32_t folds = 5;
  std::vector<uint32_t> degrees = {1, 2, 3, 4};
  std::vector<double> cs = {0.1, 1, 10, 100, 1000};
  std::vector<double> coef0s = {0, 1};
  SvmParams params;
  double tolerance = 1e-3;     // SMO stopping criterion (libsvm's default)
  uint32_t max_iterations = 100000;
  // Fit the pairwise sigmoids that give class probabilities (5 more small machines per pair).
  bool probability = true;
  uint32_t probability_folds = 5;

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
  // P(label | x) from the coupled pairwise probabilities, (0, 1]; −1 when the classifier has
  // no probability model (trained with probability off, or read from an older model file).
  double probability = -1;
  uint32_t most_probable = 0;  // argmax of the probabilities (label when there are none)
};

// Platt's sigmoid P(+1 | f) = 1 / (1 + exp(a f + b)) fitted to decision values and labels ±1
// (maximum likelihood with Platt's regularised targets; Newton with backtracking).
struct Sigmoid {
  double a = 0, b = 0;
};
Sigmoid fit_sigmoid(const std::vector<double>& decision, const std::vector<int8_t>& y);

// Wu, Lin & Weng's method 2: the class distribution p (size k) from pairwise probabilities
// r(i, j) = P(i | i or j) (r(j, i) = 1 − r(i, j)), k × k row-major, diagonal ignored.
// `scratch` holds k² + k doubles after the call. Iterates to max_i |(Qp)_i − pᵀQp| < 1e-9 or
// max(100, k) sweeps.
void couple_probabilities(const double* r, uint32_t k, double* p, std::vector<double>& scratch);

class SvmClassifier {
 public:
  // Trains on n rows of X (n × d, row-major), labels in 0..classes−1 (every class present).
  // `progress(fraction)` returns false to cancel (then Error(kCancelled) is thrown).
  static SvmClassifier train(const Eigen::Ref<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& x,
                             const std::vector<uint32_t>& labels, uint32_t classes,
                             const SvmOptions& options, uint64_t seed,
                             const std::function<bool(double)>& progress, SvmReport* report);

  // Classifies one feature vector (d floats). `scratch` holds support_vector_count() + the
  // number of class pairs doubles (+ 2 classes² + 2 classes with probabilities) after the
  // first call; no allocation once it has that size. `probabilities`, when given, receives
  // the classes() class probabilities (left empty without a probability model).
  SvmPrediction predict(const float* x, std::vector<double>& scratch, std::vector<uint32_t>& votes,
                        std::vector<double>* probabilities = nullptr) const;
  bool has_probability() const { return !s_.prob_a.empty(); }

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
    // Per pair, the sigmoid P(i | i or j) = 1 / (1 + exp(prob_a f + prob_b)) of its decision
    // value f; both empty without a probability model.
    std::vector<double> prob_a, prob_b;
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
