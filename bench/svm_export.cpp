// Our classifier against scikit-learn on the same features. Reads a model file (bench's
// paper.model), writes its training views' grid features and labels with a fixed stratified
// 5-fold split (fold = rank of the view within its class mod 5) to OUT_DIR/{features.f32,
// labels.txt, params.txt}, then trains and evaluates our SVM (the model's own kernel parameters,
// no model selection) on those folds and prints accuracy and median train / predict times.
// bench/svm_vs_sklearn.py runs SVC(kernel="poly") with the same parameters on the same folds.
//   grasp_svm_export MODEL_FILE OUT_DIR
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/classifier.h"
#include "core/model.h"

namespace {
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s MODEL_FILE OUT_DIR\n", argv[0]);
    return 2;
  }
  try {
    const auto model = grasp::load_model(argv[1]);
    const auto& X = model->view_features;
    const size_t n = size_t(X.rows()), d = size_t(X.cols());
    std::vector<uint32_t> labels(n), folds(n);
    for (uint32_t c = 0; c < model->class_count(); ++c)
      for (uint32_t i = model->class_view_begin[c]; i < model->class_view_begin[c + 1]; ++i) {
        labels[i] = c;
        folds[i] = (i - model->class_view_begin[c]) % 5;
      }
    const std::string out = argv[2];
    {
      std::ofstream f(out + "/features.f32", std::ios::binary);
      f.write(reinterpret_cast<const char*>(X.data()), std::streamsize(n * d * sizeof(float)));
      std::ofstream l(out + "/labels.txt");
      for (size_t i = 0; i < n; ++i) l << labels[i] << ' ' << folds[i] << '\n';
      const grasp::SvmParams& p = model->classifier.params();
      std::ofstream pf(out + "/params.txt");
      pf.precision(17);
      pf << n << ' ' << d << ' ' << p.degree << ' ' << p.c << ' ' << p.coef0 << ' ' << p.gamma << '\n';
      if (!f || !l || !pf) {
        std::fprintf(stderr, "%s: cannot write into %s (it must be an existing folder)\n", argv[0], out.c_str());
        return 1;
      }
    }
    grasp::SvmOptions opt;
    opt.select = false;
    opt.params = model->classifier.params();
    std::vector<double> train_s, predict_s;
    size_t correct = 0;
    std::vector<double> kernel;
    std::vector<uint32_t> votes;
    for (int rep = 0; rep < 3; ++rep)
      for (uint32_t k = 0; k < 5; ++k) {
        std::vector<Eigen::Index> tr, te;
        for (size_t i = 0; i < n; ++i) (folds[i] == k ? te : tr).push_back(Eigen::Index(i));
        Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> xt(Eigen::Index(tr.size()), X.cols());
        std::vector<uint32_t> yt;
        for (size_t j = 0; j < tr.size(); ++j) xt.row(Eigen::Index(j)) = X.row(tr[j]), yt.push_back(labels[size_t(tr[j])]);
        double t0 = now_s();
        const grasp::SvmClassifier svm = grasp::SvmClassifier::train(xt, yt, model->class_count(), opt, 1, nullptr, nullptr);
        train_s.push_back(now_s() - t0);
        t0 = now_s();
        for (Eigen::Index i : te) {
          const grasp::SvmPrediction p = svm.predict(X.row(i).data(), kernel, votes);
          if (rep == 0) correct += p.label == labels[size_t(i)];
        }
        predict_s.push_back((now_s() - t0) / double(te.size()));
      }
    std::printf("grasp SVM: %zu views x %zu features, degree %u C %g coef0 %g gamma %.6g\n", n, d,
                opt.params.degree, opt.params.c, opt.params.coef0, opt.params.gamma);
    std::printf("grasp SVM: 5-fold accuracy %.4f, train per fold %.4f s (median), predict %.1f us per view (median)\n",
                double(correct) / double(n), median(train_s), 1e6 * median(predict_s));
    std::printf("RESULT grasp accuracy=%.6f train_s=%.6f predict_us=%.3f\n", double(correct) / double(n),
                median(train_s), 1e6 * median(predict_s));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grasp_svm_export: %s\n", e.what());
    return 1;
  }
  return 0;
}
