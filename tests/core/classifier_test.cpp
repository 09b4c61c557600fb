#include "core/classifier.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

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

// ---- class probabilities --------------------------------------------------------------------

namespace {

// The coupling's optimum by brute force: minimise pᵀQp subject to Σp = 1 from its KKT system
// [2Q 1; 1ᵀ 0] [p; λ] = [0; 1] (Wu, Lin & Weng 2004, eq. (21)).
Eigen::VectorXd coupled_by_kkt(const Eigen::MatrixXd& r) {
  const Eigen::Index k = r.rows();
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(k, k);
  for (Eigen::Index t = 0; t < k; ++t)
    for (Eigen::Index j = 0; j < k; ++j) {
      if (j == t) continue;
      q(t, t) += r(j, t) * r(j, t);
      q(t, j) = -r(j, t) * r(t, j);
    }
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(k + 1, k + 1);
  a.topLeftCorner(k, k) = 2 * q;
  a.block(0, k, k, 1).setOnes();
  a.block(k, 0, 1, k).setOnes();
  Eigen::VectorXd b = Eigen::VectorXd::Zero(k + 1);
  b(k) = 1;
  return a.fullPivLu().solve(b).head(k);
}

}  // namespace

TEST(SvmProbability, CouplingMatchesTheQuadraticProgramsSolution) {
  Rng rng(5);
  std::vector<double> scratch;
  for (uint32_t k : {2u, 3u, 6u, 12u}) {
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::MatrixXd r = Eigen::MatrixXd::Zero(k, k);
      for (uint32_t i = 0; i < k; ++i)
        for (uint32_t j = i + 1; j < k; ++j) {
          r(i, j) = 0.02 + 0.96 * rng.uniform();
          r(j, i) = 1 - r(i, j);
        }
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rr = r;
      std::vector<double> p(k);
      couple_probabilities(rr.data(), k, p.data(), scratch);
      const Eigen::VectorXd want = coupled_by_kkt(r);
      double sum = 0;
      for (uint32_t i = 0; i < k; ++i) {
        sum += p[i];
        EXPECT_GE(p[i], 0.0);
        EXPECT_NEAR(p[i], want(i), 1e-6) << "k " << k << " class " << i;
      }
      EXPECT_NEAR(sum, 1.0, 1e-12);
    }
  }
  // Consistent pairwise probabilities r_ij = p_i / (p_i + p_j) give back p exactly.
  const std::vector<double> truth = {0.5, 0.3, 0.15, 0.05};
  Eigen::Matrix<double, 4, 4, Eigen::RowMajor> r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r(i, j) = i == j ? 0 : truth[i] / (truth[i] + truth[j]);
  std::vector<double> p(4);
  couple_probabilities(r.data(), 4, p.data(), scratch);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(p[i], truth[i], 1e-8);
}

TEST(SvmProbability, SigmoidFitRecoversAKnownSigmoid) {
  // Labels drawn from P(+1 | f) = 1 / (1 + exp(a f + b)) with a = −2, b = 0.5.
  Rng rng(8);
  std::vector<double> f;
  std::vector<int8_t> y;
  for (int i = 0; i < 20000; ++i) {
    const double v = 6 * rng.uniform() - 3;
    f.push_back(v);
    y.push_back(rng.uniform() < 1 / (1 + std::exp(-2 * v + 0.5)) ? +1 : -1);
  }
  const Sigmoid s = fit_sigmoid(f, y);
  EXPECT_NEAR(s.a, -2.0, 0.08);
  EXPECT_NEAR(s.b, 0.5, 0.05);
}

TEST(SvmProbability, ProbabilitiesSumToOneAndAreLowBetweenClasses) {
  Matrix x;
  std::vector<uint32_t> y;
  blobs(4, 25, 10, 3, &x, &y);
  SvmOptions o;
  o.select = false;
  o.params = SvmParams{1, 10, 0, 0};
  const SvmClassifier svm = SvmClassifier::train(x, y, 4, o, 1, nullptr, nullptr);
  ASSERT_TRUE(svm.has_probability());
  std::vector<double> scratch, probs;
  std::vector<uint32_t> votes;
  double on_centre = 0;
  for (uint32_t i = 0; i < 100; i += 5) {
    const SvmPrediction p = svm.predict(x.row(i).data(), scratch, votes, &probs);
    ASSERT_EQ(probs.size(), 4u);
    double sum = 0;
    for (double v : probs) sum += v;
    EXPECT_NEAR(sum, 1.0, 1e-9);
    EXPECT_DOUBLE_EQ(p.probability, probs[p.label]);
    on_centre += p.probability;
  }
  EXPECT_GT(on_centre / 20, 0.8);  // training points of well-separated blobs: confident
  // Halfway between two blobs the probability is split between them.
  const Eigen::RowVectorXf mid = 0.5f * (x.row(0) + x.row(25));
  const SvmPrediction p = svm.predict(mid.data(), scratch, votes, &probs);
  EXPECT_LT(p.probability, 0.8);
  EXPECT_GT(probs[0] + probs[1], 0.8);
  // The state round-trips with its sigmoids; without them there are no probabilities.
  const SvmClassifier back = SvmClassifier::from_state(svm.state());
  EXPECT_DOUBLE_EQ(back.predict(mid.data(), scratch, votes).probability, p.probability);
  SvmClassifier::State st = svm.state();
  st.prob_a.clear();
  st.prob_b.clear();
  const SvmPrediction none = SvmClassifier::from_state(st).predict(mid.data(), scratch, votes, &probs);
  EXPECT_EQ(none.probability, -1.0);
  EXPECT_TRUE(probs.empty());
  EXPECT_EQ(none.label, p.label);
  st = svm.state();
  st.prob_a.pop_back();
  EXPECT_THROW(SvmClassifier::from_state(st), Error);
  o.probability = false;
  EXPECT_FALSE(SvmClassifier::train(x, y, 4, o, 1, nullptr, nullptr).has_probability());
}
