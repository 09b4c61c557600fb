#include "core/classifier.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/random.h"

namespace grasp {

void SvmOptions::validate() const {
  auto check_params = [](const SvmParams& p) {
    require(p.degree >= 1 && p.degree <= 10, "svm degree must be in 1..10");
    require(std::isfinite(p.c) && p.c > 0, "svm C must be positive");
    require(std::isfinite(p.coef0) && p.coef0 >= 0, "svm coef0 must be finite and ≥ 0");
    require(std::isfinite(p.gamma) && p.gamma >= 0, "svm gamma must be finite and ≥ 0 (0: auto)");
  };
  check_params(params);
  require(std::isfinite(tolerance) && tolerance > 0, "svm tolerance must be positive");
  require(max_iterations >= 10, "svm max_iterations must be at least 10");
  require(probability_folds >= 2 && probability_folds <= 20, "svm probability_folds must be in 2..20");
  if (select) {
    require(folds >= 2 && folds <= 100, "svm folds must be in 2..100");
    require(!degrees.empty() && !cs.empty() && !coef0s.empty(), "svm selection grids must not be empty");
    for (uint32_t d : degrees) check_params(SvmParams{d, 1, 0, 0});
    for (double c : cs) check_params(SvmParams{1, c, 0, 0});
    for (double c0 : coef0s) check_params(SvmParams{1, 1, c0, 0});
  }
}

namespace {

using RowMatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A binary C-SVM on the samples `idx` of the kernel matrix K, labels y = ±1 (per entry of
// idx). Returns α·y per entry of idx and rho: f(x) = Σ α_s y_s K(s, x) − rho.
struct BinarySvm {
  std::vector<double> alpha_y;
  double rho = 0;
};

BinarySvm smo(const Eigen::MatrixXd& kernel, const std::vector<uint32_t>& idx,
              const std::vector<int8_t>& y, double c, double tol, uint32_t max_iter) {
  const size_t n = idx.size();
  std::vector<double> alpha(n, 0.0), grad(n, -1.0);
  auto q = [&](size_t i, size_t j) { return double(y[i] * y[j]) * kernel(idx[i], idx[j]); };
  auto upper = [&](size_t t) { return alpha[t] >= c; };
  auto lower = [&](size_t t) { return alpha[t] <= 0; };
  constexpr double kTau = 1e-12;
  for (uint32_t iter = 0; iter < max_iter; ++iter) {
    // Second-order working-set selection (Fan, Chen & Lin 2005, as in libsvm).
    double gmax = -INFINITY, gmax2 = -INFINITY;
    long i = -1, j = -1;
    for (size_t t = 0; t < n; ++t) {
      if (y[t] == +1) {
        if (!upper(t) && -grad[t] >= gmax) { gmax = -grad[t]; i = long(t); }
      } else {
        if (!lower(t) && grad[t] >= gmax) { gmax = grad[t]; i = long(t); }
      }
    }
    if (i < 0) break;
    double obj_min = INFINITY;
    const double qii = q(size_t(i), size_t(i));
    for (size_t t = 0; t < n; ++t) {
      const double qit = kernel(idx[size_t(i)], idx[t]);
      if (y[t] == +1) {
        if (lower(t)) continue;
        const double diff = gmax + grad[t];
        gmax2 = std::max(gmax2, grad[t]);
        if (diff > 0) {
          double a = qii + q(t, t) - 2.0 * y[size_t(i)] * qit;
          if (a <= 0) a = kTau;
          const double obj = -(diff * diff) / a;
          if (obj <= obj_min) { obj_min = obj; j = long(t); }
        }
      } else {
        if (upper(t)) continue;
        const double diff = gmax - grad[t];
        gmax2 = std::max(gmax2, -grad[t]);
        if (diff > 0) {
          double a = qii + q(t, t) + 2.0 * y[size_t(i)] * qit;
          if (a <= 0) a = kTau;
          const double obj = -(diff * diff) / a;
          if (obj <= obj_min) { obj_min = obj; j = long(t); }
        }
      }
    }
    if (gmax + gmax2 < tol || j < 0) break;
    const size_t a = size_t(i), b = size_t(j);
    const double old_a = alpha[a], old_b = alpha[b];
    const double qab = q(a, b);
    if (y[a] != y[b]) {
      double quad = q(a, a) + q(b, b) + 2 * qab;
      if (quad <= 0) quad = kTau;
      const double delta = (-grad[a] - grad[b]) / quad;
      const double diff = alpha[a] - alpha[b];
      alpha[a] += delta;
      alpha[b] += delta;
      if (diff > 0) {
        if (alpha[b] < 0) { alpha[b] = 0; alpha[a] = diff; }
      } else {
        if (alpha[a] < 0) { alpha[a] = 0; alpha[b] = -diff; }
      }
      if (diff > 0) {
        if (alpha[a] > c) { alpha[a] = c; alpha[b] = c - diff; }
      } else {
        if (alpha[b] > c) { alpha[b] = c; alpha[a] = c + diff; }
      }
    } else {
      double quad = q(a, a) + q(b, b) - 2 * qab;
      if (quad <= 0) quad = kTau;
      const double delta = (grad[a] - grad[b]) / quad;
      const double sum = alpha[a] + alpha[b];
      alpha[a] -= delta;
      alpha[b] += delta;
      if (sum > c) {
        if (alpha[a] > c) { alpha[a] = c; alpha[b] = sum - c; }
      } else {
        if (alpha[b] < 0) { alpha[b] = 0; alpha[a] = sum; }
      }
      if (sum > c) {
        if (alpha[b] > c) { alpha[b] = c; alpha[a] = sum - c; }
      } else {
        if (alpha[a] < 0) { alpha[a] = 0; alpha[b] = sum; }
      }
    }
    const double da = alpha[a] - old_a, db = alpha[b] - old_b;
    for (size_t t = 0; t < n; ++t) grad[t] += q(t, a) * da + q(t, b) * db;
  }
  // rho from the free vectors (or the midpoint of the feasible interval).
  double ub = INFINITY, lb = -INFINITY, sum_free = 0;
  size_t free = 0;
  for (size_t t = 0; t < n; ++t) {
    const double yg = y[t] * grad[t];
    if (upper(t)) {
      if (y[t] == -1) ub = std::min(ub, yg); else lb = std::max(lb, yg);
    } else if (lower(t)) {
      if (y[t] == +1) ub = std::min(ub, yg); else lb = std::max(lb, yg);
    } else {
      ++free;
      sum_free += yg;
    }
  }
  BinarySvm out;
  out.rho = free > 0 ? sum_free / double(free) : (std::isfinite(ub) && std::isfinite(lb) ? (ub + lb) / 2 : 0.0);
  out.alpha_y.resize(n);
  for (size_t t = 0; t < n; ++t) out.alpha_y[t] = alpha[t] * y[t];
  return out;
}

// All pairwise machines on the samples `train` (indices into K), by class.
std::vector<BinarySvm> train_pairs(const Eigen::MatrixXd& kernel, const std::vector<uint32_t>& train,
                                   const std::vector<uint32_t>& labels, uint32_t classes,
                                   double c, const SvmOptions& o,
                                   std::vector<std::vector<uint32_t>>* pair_idx) {
  std::vector<BinarySvm> machines;
  pair_idx->clear();
  for (uint32_t a = 0; a < classes; ++a)
    for (uint32_t b = a + 1; b < classes; ++b) {
      std::vector<uint32_t> idx;
      std::vector<int8_t> y;
      for (uint32_t s : train) {
        if (labels[s] == a) { idx.push_back(s); y.push_back(+1); }
        else if (labels[s] == b) { idx.push_back(s); y.push_back(-1); }
      }
      machines.push_back(smo(kernel, idx, y, c, o.tolerance, o.max_iterations));
      pair_idx->push_back(std::move(idx));
    }
  return machines;
}

// f(sample) = Σ_s α_s y_s K(idx_s, sample) − rho of a machine trained on the samples `idx`.
double decision_value(const BinarySvm& m, const std::vector<uint32_t>& idx, const Eigen::MatrixXd& kernel,
                      uint32_t sample) {
  double sum = -m.rho;
  for (size_t s = 0; s < idx.size(); ++s) sum += m.alpha_y[s] * kernel(idx[s], sample);
  return sum;
}

// P(+1 | f) = 1 / (1 + e^z) for z = a f + b of Platt's sigmoid, without overflow.
double platt_probability(double z) {
  if (z >= 0) {
    const double e = std::exp(-z);
    return e / (1 + e);
  }
  return 1 / (1 + std::exp(z));
}

// Decision values of a pair's samples (idx, y) from machines trained without them: the
// pair's samples shuffled and dealt into `folds` folds, each predicted by a machine on the
// others. A fold whose training part holds one class only gets the value its label implies.
std::vector<double> held_out_decisions(const Eigen::MatrixXd& kernel, const std::vector<uint32_t>& idx,
                                       const std::vector<int8_t>& y, double c, const SvmOptions& o, Rng& rng) {
  const size_t n = idx.size();
  std::vector<uint32_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = uint32_t(i);
  for (size_t i = n; i > 1; --i) std::swap(order[i - 1], order[rng.below(uint32_t(i))]);
  const uint32_t folds = std::min<uint32_t>(o.probability_folds, uint32_t(n));
  std::vector<double> dec(n, 0.0);
  for (uint32_t f = 0; f < folds; ++f) {
    std::vector<uint32_t> tr_idx, te;
    std::vector<int8_t> tr_y;
    bool pos = false, neg = false;
    for (size_t i = 0; i < n; ++i) {
      if (i % folds == f) {
        te.push_back(order[i]);
      } else {
        tr_idx.push_back(idx[order[i]]);
        tr_y.push_back(y[order[i]]);
        (y[order[i]] > 0 ? pos : neg) = true;
      }
    }
    if (!pos || !neg) {
      for (uint32_t t : te) dec[t] = pos ? 1.0 : neg ? -1.0 : 0.0;
      continue;
    }
    const BinarySvm m = smo(kernel, tr_idx, tr_y, c, o.tolerance, o.max_iterations);
    for (uint32_t t : te) dec[t] = decision_value(m, tr_idx, kernel, idx[t]);
  }
  return dec;
}

uint32_t vote(const std::vector<double>& decisions, uint32_t classes, std::vector<uint32_t>& votes) {
  votes.assign(classes, 0);
  size_t p = 0;
  for (uint32_t a = 0; a < classes; ++a)
    for (uint32_t b = a + 1; b < classes; ++b, ++p) ++votes[decisions[p] > 0 ? a : b];
  return uint32_t(std::max_element(votes.begin(), votes.end()) - votes.begin());
}

}  // namespace

Sigmoid fit_sigmoid(const std::vector<double>& f, const std::vector<int8_t>& y) {
  require(f.size() == y.size() && !f.empty(), "fit_sigmoid: decision values and labels differ in number");
  double n_pos = 0, n_neg = 0;
  for (int8_t v : y) (v > 0 ? n_pos : n_neg) += 1;
  // Platt's targets: (N+ + 1)/(N+ + 2) and 1/(N− + 2) instead of 1 and 0 (a prior that keeps
  // a separable pair's sigmoid from becoming a step).
  const double hi = (n_pos + 1) / (n_pos + 2), lo = 1 / (n_neg + 2);
  const size_t n = f.size();
  auto loss = [&](double a, double b) {
    double v = 0;
    for (size_t i = 0; i < n; ++i) {
      const double t = y[i] > 0 ? hi : lo, z = f[i] * a + b;
      v += z >= 0 ? t * z + std::log1p(std::exp(-z)) : (t - 1) * z + std::log1p(std::exp(z));
    }
    return v;
  };
  Sigmoid s;
  s.a = 0;
  s.b = std::log((n_neg + 1) / (n_pos + 1));
  double value = loss(s.a, s.b);
  constexpr double kSigma = 1e-12, kMinStep = 1e-10, kEps = 1e-5;
  for (int iter = 0; iter < 100; ++iter) {
    double h11 = kSigma, h22 = kSigma, h21 = 0, g1 = 0, g2 = 0;
    for (size_t i = 0; i < n; ++i) {
      const double t = y[i] > 0 ? hi : lo, z = f[i] * s.a + s.b;
      const double p = platt_probability(z), q = platt_probability(-z);  // q = 1 − p, exactly where p ≈ 1
      const double d2 = p * q, d1 = t - p;
      h11 += f[i] * f[i] * d2;
      h22 += d2;
      h21 += f[i] * d2;
      g1 += f[i] * d1;
      g2 += d1;
    }
    if (std::abs(g1) < kEps && std::abs(g2) < kEps) break;
    const double det = h11 * h22 - h21 * h21;
    const double da = -(h22 * g1 - h21 * g2) / det, db = -(-h21 * g1 + h11 * g2) / det;
    const double slope = g1 * da + g2 * db;
    double step = 1;
    while (step >= kMinStep) {
      const double na = s.a + step * da, nb = s.b + step * db, nv = loss(na, nb);
      if (nv < value + 1e-4 * step * slope) {
        s.a = na;
        s.b = nb;
        value = nv;
        break;
      }
      step /= 2;
    }
    if (step < kMinStep) break;  // no decrease along the Newton direction: as good as it gets
  }
  return s;
}

namespace {

// couple_probabilities with the caller's k² + k doubles of scratch.
void couple_into(const double* r, uint32_t k, double* p, double* scratch) {
  // Q_tt = Σ_{j≠t} r_jt², Q_tj = −r_jt r_tj; minimise pᵀQp on the simplex by the fixed-point
  // sweeps of Wu, Lin & Weng (2004): each p_t moves to zero its coordinate of the optimality
  // condition (Qp)_t = pᵀQp, then p is renormalised.
  double* q = scratch;
  double* qp = q + size_t(k) * k;
  for (uint32_t t = 0; t < k; ++t) {
    p[t] = 1.0 / k;
    q[size_t(t) * k + t] = 0;
    for (uint32_t j = 0; j < k; ++j) {
      if (j == t) continue;
      const double r_jt = r[size_t(j) * k + t], r_tj = r[size_t(t) * k + j];
      q[size_t(t) * k + t] += r_jt * r_jt;
      q[size_t(t) * k + j] = -r_jt * r_tj;
    }
  }
  const uint32_t sweeps = std::max<uint32_t>(100, k);
  for (uint32_t it = 0; it < sweeps; ++it) {
    double pqp = 0;
    for (uint32_t t = 0; t < k; ++t) {
      qp[t] = 0;
      for (uint32_t j = 0; j < k; ++j) qp[t] += q[size_t(t) * k + j] * p[j];
      pqp += p[t] * qp[t];
    }
    double worst = 0;
    for (uint32_t t = 0; t < k; ++t) worst = std::max(worst, std::abs(qp[t] - pqp));
    if (worst < 1e-9) break;
    for (uint32_t t = 0; t < k; ++t) {
      const double qtt = q[size_t(t) * k + t];
      if (!(qtt > 0)) continue;
      const double diff = (pqp - qp[t]) / qtt;
      p[t] += diff;
      pqp = (pqp + diff * (diff * qtt + 2 * qp[t])) / ((1 + diff) * (1 + diff));
      for (uint32_t j = 0; j < k; ++j) {
        qp[j] = (qp[j] + diff * q[size_t(t) * k + j]) / (1 + diff);
        p[j] /= 1 + diff;
      }
    }
  }
}

}  // namespace

void couple_probabilities(const double* r, uint32_t k, double* p, std::vector<double>& scratch) {
  if (scratch.size() < size_t(k) * k + k) scratch.resize(size_t(k) * k + k);
  couple_into(r, k, p, scratch.data());
}

SvmClassifier SvmClassifier::train(const Eigen::Ref<const RowMatrixF>& x,
                                   const std::vector<uint32_t>& labels, uint32_t classes,
                                   const SvmOptions& o, uint64_t seed,
                                   const std::function<bool(double)>& progress, SvmReport* report) {
  o.validate();
  const size_t n = size_t(x.rows()), d = size_t(x.cols());
  require(n >= 1 && d >= 1, "svm training needs at least one sample and one feature");
  require(labels.size() == n, "svm labels and samples differ in number");
  require(classes >= 1, "svm needs at least one class");
  std::vector<uint32_t> per_class(classes, 0);
  for (uint32_t l : labels) {
    require(l < classes, "svm label out of range");
    ++per_class[l];
  }
  for (uint32_t k = 0; k < classes; ++k)
    require(per_class[k] > 0, "class " + std::to_string(k) + " has no training view");
  require(x.allFinite(), "svm features contain a non-finite value");

  const Eigen::MatrixXd dots = (x * x.transpose()).cast<double>();
  SvmParams base = o.params;
  if (base.gamma == 0) {
    const double mean = double(x.cast<double>().mean());
    const double var = double(x.cast<double>().array().square().mean()) - mean * mean;
    base.gamma = var > 0 ? 1.0 / (double(d) * var) : 1.0 / double(d);
  }

  SvmReport rep;
  SvmParams chosen = base;
  const uint32_t smallest = *std::min_element(per_class.begin(), per_class.end());
  const uint32_t folds = std::min(o.folds, smallest);
  if (o.select && classes > 1 && folds >= 2) {
    // Stratified folds: each class's samples shuffled, then dealt round-robin.
    Rng rng(seed);
    std::vector<uint32_t> fold(n);
    for (uint32_t k = 0; k < classes; ++k) {
      std::vector<uint32_t> members;
      for (uint32_t s = 0; s < n; ++s)
        if (labels[s] == k) members.push_back(s);
      for (size_t i = members.size(); i > 1; --i) std::swap(members[i - 1], members[rng.below(uint32_t(i))]);
      for (size_t i = 0; i < members.size(); ++i) fold[members[i]] = uint32_t(i % folds);
    }
    const size_t total = o.degrees.size() * o.cs.size() * o.coef0s.size();
    // Candidates are ranked by held-out accuracy, then by held-out hinge score: the mean over
    // held-out samples and the pair machines of their class of min(1, y·f), f in units of the
    // machine's margin (free support vectors have y·f = 1). On small sets most candidates reach
    // the same accuracy; the most regularised of them (degree 1, C 0.1) can hold every α at its
    // bound, its decisions then set by the bias, i.e. by class counts: it classified perfectly
    // under stratified folds and every view wrongly under leave-one-out (mug, coffee_can, drill;
    // 12 views; head camera 0.5 m, 45°: 0 %, and 100 % with the hinge score, which chose
    // degree 1, C 10, coef0 1 there on seeds 1-3).
    double best_acc = -1, best_hinge = -std::numeric_limits<double>::infinity();
    Eigen::MatrixXd kernel(n, n);
    std::vector<std::vector<uint32_t>> pair_idx;
    std::vector<double> decisions;
    std::vector<uint32_t> votes;
    for (uint32_t degree : o.degrees)
      for (double coef0 : o.coef0s) {
        SvmParams p = base;
        p.degree = degree;
        p.coef0 = coef0;
        for (Eigen::Index r = 0; r < kernel.rows(); ++r)
          for (Eigen::Index cc = 0; cc < kernel.cols(); ++cc) kernel(r, cc) = poly_kernel(dots(r, cc), p);
        for (double c : o.cs) {
          p.c = c;
          size_t correct = 0, judged = 0;
          double hinge = 0;
          for (uint32_t f = 0; f < folds; ++f) {
            std::vector<uint32_t> train_set;
            for (uint32_t s = 0; s < n; ++s)
              if (fold[s] != f) train_set.push_back(s);
            const auto machines = train_pairs(kernel, train_set, labels, classes, c, o, &pair_idx);
            for (uint32_t t = 0; t < n; ++t) {
              if (fold[t] != f) continue;
              decisions.resize(machines.size());
              for (size_t m = 0; m < machines.size(); ++m)
                decisions[m] = decision_value(machines[m], pair_idx[m], kernel, t);
              if (vote(decisions, classes, votes) == labels[t]) ++correct;
              size_t m = 0;
              for (uint32_t a = 0; a < classes; ++a)
                for (uint32_t b = a + 1; b < classes; ++b, ++m)
                  if (labels[t] == a || labels[t] == b) {
                    hinge += std::min(1.0, (labels[t] == a ? 1.0 : -1.0) * decisions[m]);
                    ++judged;
                  }
            }
          }
          const double acc = double(correct) / double(n);
          hinge /= double(std::max<size_t>(judged, 1));
          ++rep.candidates_tried;
          // Strict: of candidates equal in both, the earlier (simpler) one is kept.
          if (acc > best_acc || (acc == best_acc && hinge > best_hinge)) {
            best_acc = acc;
            best_hinge = hinge;
            chosen = p;
          }
          if (progress && !progress(0.95 * rep.candidates_tried / double(total)))
            fail(Status::kCancelled, "training was cancelled by the progress callback");
        }
      }
    rep.cv_accuracy = best_acc;
  }

  // Final machines on every sample.
  Eigen::MatrixXd kernel(n, n);
  for (Eigen::Index r = 0; r < kernel.rows(); ++r)
    for (Eigen::Index cc = 0; cc < kernel.cols(); ++cc) kernel(r, cc) = poly_kernel(dots(r, cc), chosen);
  std::vector<uint32_t> all(n);
  for (uint32_t s = 0; s < n; ++s) all[s] = s;
  std::vector<std::vector<uint32_t>> pair_idx;
  const auto machines = train_pairs(kernel, all, labels, classes, chosen.c, o, &pair_idx);

  // Support vectors: samples with a nonzero coefficient in any pair.
  std::vector<int32_t> sv_of(n, -1);
  std::vector<uint32_t> svs;
  for (size_t m = 0; m < machines.size(); ++m)
    for (size_t s = 0; s < pair_idx[m].size(); ++s)
      if (machines[m].alpha_y[s] != 0 && sv_of[pair_idx[m][s]] < 0) {
        sv_of[pair_idx[m][s]] = int32_t(svs.size());
        svs.push_back(pair_idx[m][s]);
      }
  if (svs.empty()) svs.push_back(0), sv_of[0] = 0;  // one class: keep a row so shapes are valid
  State st;
  st.params = chosen;
  st.classes = classes;
  st.support.resize(Eigen::Index(svs.size()), Eigen::Index(d));
  for (size_t i = 0; i < svs.size(); ++i) st.support.row(Eigen::Index(i)) = x.row(Eigen::Index(svs[i]));
  st.coef = Eigen::MatrixXd::Zero(Eigen::Index(machines.size()), Eigen::Index(svs.size()));
  st.rho.resize(machines.size());
  for (size_t m = 0; m < machines.size(); ++m) {
    st.rho[m] = machines[m].rho;
    for (size_t s = 0; s < pair_idx[m].size(); ++s)
      if (machines[m].alpha_y[s] != 0) st.coef(Eigen::Index(m), sv_of[pair_idx[m][s]]) = machines[m].alpha_y[s];
  }
  if (o.probability && classes > 1) {
    // The pairs' sigmoids, from held-out decision values (their own stream of the seed).
    Rng rng(seed ^ 0x9e3779b97f4a7c15ull);
    for (size_t m = 0; m < machines.size(); ++m) {
      std::vector<int8_t> y;
      y.reserve(pair_idx[m].size());
      const uint32_t a = labels[pair_idx[m].front()];
      for (uint32_t s : pair_idx[m]) y.push_back(labels[s] == a ? +1 : -1);
      const Sigmoid sg = fit_sigmoid(held_out_decisions(kernel, pair_idx[m], y, chosen.c, o, rng), y);
      st.prob_a.push_back(sg.a);
      st.prob_b.push_back(sg.b);
    }
  }
  rep.chosen = chosen;
  rep.support_vectors = uint32_t(svs.size());
  if (report) *report = rep;
  if (progress && !progress(1.0)) fail(Status::kCancelled, "training was cancelled by the progress callback");
  return from_state(std::move(st));
}

SvmClassifier SvmClassifier::from_state(State st) {
  auto corrupt = [](const std::string& what) { fail(Status::kCorrupt, "classifier: " + what); };
  if (st.classes < 1 || st.classes > 1024) corrupt("class count out of range");
  const size_t pairs = size_t(st.classes) * (st.classes - 1) / 2;
  if (st.support.rows() < 1 || st.support.cols() < 1) corrupt("no support vectors");
  if (st.rho.size() != pairs || size_t(st.coef.rows()) != pairs ||
      (pairs > 0 && st.coef.cols() != st.support.rows()))
    corrupt("pair tables do not match the class count");
  if (!st.support.allFinite() || !st.coef.allFinite()) corrupt("non-finite coefficient");
  for (double r : st.rho)
    if (!std::isfinite(r)) corrupt("non-finite rho");
  if (st.prob_a.size() != st.prob_b.size() || (!st.prob_a.empty() && st.prob_a.size() != pairs))
    corrupt("probability tables do not match the class count");
  for (size_t i = 0; i < st.prob_a.size(); ++i)
    if (!std::isfinite(st.prob_a[i]) || !std::isfinite(st.prob_b[i])) corrupt("non-finite probability sigmoid");
  const SvmParams& p = st.params;
  if (p.degree < 1 || p.degree > 10 || !(p.c > 0) || !std::isfinite(p.c) || !(p.gamma > 0) ||
      !std::isfinite(p.gamma) || !std::isfinite(p.coef0) || p.coef0 < 0)
    corrupt("kernel parameters out of range");
  SvmClassifier out;
  out.s_ = std::move(st);
  return out;
}

SvmPrediction SvmClassifier::predict(const float* x, std::vector<double>& k,
                                     std::vector<uint32_t>& votes, std::vector<double>* probabilities) const {
  SvmPrediction out;
  if (s_.classes == 1) {
    out.label = 0;
    out.confidence = 1;
    if (has_probability()) out.probability = 1;
    if (probabilities) probabilities->assign(1, 1.0);
    return out;
  }
  const Eigen::Index m = s_.support.rows(), pairs = Eigen::Index(s_.rho.size());
  const size_t nc = s_.classes;
  // Kernel values, the pairs' decision values, then (probabilities) r, p and the coupling's
  // k² + k.
  const size_t need = size_t(m + pairs) + (has_probability() ? 2 * nc * nc + 2 * nc : 0);
  if (k.size() < need) k.resize(need);
  const Eigen::Map<const Eigen::VectorXf> q(x, s_.support.cols());
  for (Eigen::Index i = 0; i < m; ++i) k[size_t(i)] = poly_kernel(double(s_.support.row(i).dot(q.transpose())), s_.params);
  votes.assign(s_.classes, 0);
  const Eigen::Map<const Eigen::VectorXd> kv(k.data(), m);
  // All pairs' sums at once: one column-major matrix-vector product over `coef` (a row-by-row
  // dot walked the column-major matrix with a stride of `pairs`: at 60 classes most of the
  // prediction time). Only the summation order of each decision value changes.
  Eigen::Map<Eigen::VectorXd> dv(k.data() + m, pairs);
  dv.noalias() = s_.coef * kv;
  size_t p = 0;
  for (uint32_t a = 0; a < s_.classes; ++a)
    for (uint32_t b = a + 1; b < s_.classes; ++b, ++p) {
      const double f = dv[Eigen::Index(p)] - s_.rho[p];
      ++votes[f > 0 ? a : b];
    }
  out.label = uint32_t(std::max_element(votes.begin(), votes.end()) - votes.begin());
  out.votes = votes[out.label];
  out.confidence = double(out.votes) / double(s_.classes - 1);
  out.most_probable = out.label;
  if (probabilities) probabilities->clear();
  if (!has_probability()) return out;
  double* r = k.data() + m + pairs;
  double* prob = r + nc * nc;
  p = 0;
  for (uint32_t a = 0; a < s_.classes; ++a)
    for (uint32_t b = a + 1; b < s_.classes; ++b, ++p) {
      const double f = dv[Eigen::Index(p)] - s_.rho[p];
      // libsvm's clamp: no pair is certain.
      const double pa = std::clamp(platt_probability(s_.prob_a[p] * f + s_.prob_b[p]), 1e-7, 1 - 1e-7);
      r[a * nc + b] = pa;
      r[b * nc + a] = 1 - pa;
    }
  couple_into(r, s_.classes, prob, prob + nc);  // its scratch lies after p inside k: no allocation
  out.probability = prob[out.label];
  out.most_probable = uint32_t(std::max_element(prob, prob + nc) - prob);
  if (probabilities) probabilities->assign(prob, prob + nc);
  return out;
}

}  // namespace grasp
