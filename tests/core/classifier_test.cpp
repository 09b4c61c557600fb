#include "core/classifier.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/random.h"

using namespace grasp;
using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

namespace {

double gauss(Rng& rng) {
  const double u1 = std::max(rng.uniform(), 1e-300), u2 = rng.uniform();
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

// k Gaussian blobs in d dimensions, n per class.
void blobs(uint32_t k, uint32_t n, uint32_t d, uint64_t seed, Matrix* x, std::vector<uint32_t>* y) {
  Rng rng(seed);
  Matrix centres(k, d);
  for (uint32_t c = 0; c < k; ++c)
    for (uint32_t j = 0; j < d; ++j) centres(c, j) = float(gauss(rng) * 3);
  x->resize(k * n, d);
  y->clear();
  for (uint32_t c = 0; c < k; ++c)
    for (uint32_t i = 0; i < n; ++i) {
      for (uint32_t j = 0; j < d; ++j) (*x)(c * n + i, j) = centres(c, j) + float(gauss(rng) * 0.5);
      y->push_back(c);
    }
}

}  // namespace

TEST(Svm, SeparatesBlobsAndReportsConfidence) {
  Matrix x, test_x;
  std::vector<uint32_t> y, test_y;
  blobs(6, 20, 30, 1, &x, &y);
  blobs(6, 10, 30, 1, &test_x, &test_y);  // same centres (same seed), new draws below
  Rng rng(99);
  for (Eigen::Index i = 0; i < test_x.rows(); ++i)
    for (Eigen::Index j = 0; j < test_x.cols(); ++j) test_x(i, j) += float(gauss(rng) * 0.1);
  SvmReport report;
  const SvmClassifier svm = SvmClassifier::train(x, y, 6, SvmOptions{}, 1, nullptr, &report);
  EXPECT_GE(report.cv_accuracy, 0.99);
  EXPECT_EQ(report.candidates_tried, 4u * 5u * 2u);
  std::vector<double> k;
  std::vector<uint32_t> votes;
  size_t correct = 0;
  for (Eigen::Index i = 0; i < test_x.rows(); ++i) {
    const SvmPrediction p = svm.predict(test_x.row(i).data(), k, votes);
    correct += p.label == test_y[size_t(i)];
    EXPECT_GT(p.confidence, 0.0);
    EXPECT_LE(p.confidence, 1.0);
  }
  EXPECT_EQ(correct, size_t(test_x.rows()));
  const SvmPrediction p0 = svm.predict(x.row(0).data(), k, votes);
  EXPECT_EQ(p0.votes, 5u);
  EXPECT_DOUBLE_EQ(p0.confidence, 1.0);
}

TEST(Svm, ModelSelectionPicksANonlinearKernelForXor) {
  // XOR in 2-D: no linear separator; degree 2 separates it.
  Matrix x(80, 2);
  std::vector<uint32_t> y;
  Rng rng(5);
  for (int i = 0; i < 80; ++i) {
    const float a = float(rng.uniform() * 2 - 1), b = float(rng.uniform() * 2 - 1);
    x(i, 0) = a + (a > 0 ? 0.2f : -0.2f);
    x(i, 1) = b + (b > 0 ? 0.2f : -0.2f);
    y.push_back((x(i, 0) > 0) != (x(i, 1) > 0) ? 1u : 0u);
  }
  SvmReport report;
  SvmOptions o;
  const SvmClassifier svm = SvmClassifier::train(x, y, 2, o, 3, nullptr, &report);
  EXPECT_GE(report.chosen.degree, 2u);
  EXPECT_GE(report.cv_accuracy, 0.95);
  // Degree 1 fixed cannot do it.
  o.select = false;
  o.params.degree = 1;
  o.params.coef0 = 0;
  const SvmClassifier linear = SvmClassifier::train(x, y, 2, o, 3, nullptr, nullptr);
  std::vector<double> k;
  std::vector<uint32_t> votes;
  size_t correct = 0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) correct += linear.predict(x.row(i).data(), k, votes).label == y[size_t(i)];
  EXPECT_LT(correct, 65u);
}

TEST(Svm, RejectsBadInputAndCancels) {
  Matrix x(4, 2);
  x << 0, 0, 0, 1, 1, 0, 1, 1;
  EXPECT_THROW(SvmClassifier::train(x, {0, 0, 1}, 2, SvmOptions{}, 1, nullptr, nullptr), Error);
  EXPECT_THROW(SvmClassifier::train(x, {0, 0, 1, 3}, 2, SvmOptions{}, 1, nullptr, nullptr), Error);
  EXPECT_THROW(SvmClassifier::train(x, {0, 0, 0, 0}, 2, SvmOptions{}, 1, nullptr, nullptr), Error);  // class 1 empty
  Matrix bad = x;
  bad(0, 0) = NAN;
  EXPECT_THROW(SvmClassifier::train(bad, {0, 0, 1, 1}, 2, SvmOptions{}, 1, nullptr, nullptr), Error);
  try {
    SvmClassifier::train(x, {0, 0, 1, 1}, 2, SvmOptions{}, 1, [](double) { return false; }, nullptr);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kCancelled);
  }
  // A single class is trivially that class.
  const SvmClassifier one = SvmClassifier::train(x, {0, 0, 0, 0}, 1, SvmOptions{}, 1, nullptr, nullptr);
  std::vector<double> k;
  std::vector<uint32_t> votes;
  EXPECT_EQ(one.predict(x.row(2).data(), k, votes).label, 0u);
}

TEST(Svm, StateRoundTripsAndCorruptStateIsRefused) {
  Matrix x;
  std::vector<uint32_t> y;
  blobs(3, 10, 5, 2, &x, &y);
  const SvmClassifier svm = SvmClassifier::train(x, y, 3, SvmOptions{}, 1, nullptr, nullptr);
  const SvmClassifier copy = SvmClassifier::from_state(svm.state());
  std::vector<double> k;
  std::vector<uint32_t> votes;
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    EXPECT_EQ(svm.predict(x.row(i).data(), k, votes).label, copy.predict(x.row(i).data(), k, votes).label);
  SvmClassifier::State s = svm.state();
  s.rho.pop_back();
  EXPECT_THROW(SvmClassifier::from_state(s), Error);
  s = svm.state();
  s.params.gamma = -1;
  EXPECT_THROW(SvmClassifier::from_state(s), Error);
}
