#!/usr/bin/python3
"""scikit-learn's SVC(kernel="poly") on the features grasp_svm_export wrote, same folds, same
kernel parameters (K = (gamma x.y + coef0)^degree, C). Prints accuracy and median train /
predict times in the same form as grasp_svm_export.
    /usr/bin/python3 bench/svm_vs_sklearn.py OUT_DIR
"""
import sys
import time

import numpy as np
import sklearn
from sklearn.svm import SVC


def main(out):
    n, d, degree, c, coef0, gamma = open(out + "/params.txt").read().split()
    n, d, degree = int(n), int(d), int(degree)
    c, coef0, gamma = float(c), float(coef0), float(gamma)
    x = np.fromfile(out + "/features.f32", dtype=np.float32).reshape(n, d).astype(np.float64)
    lf = np.loadtxt(out + "/labels.txt", dtype=np.int64)
    y, folds = lf[:, 0], lf[:, 1]
    train_s, predict_s, correct = [], [], 0
    for rep in range(3):
        for k in range(5):
            tr, te = folds != k, folds == k
            clf = SVC(kernel="poly", degree=degree, C=c, coef0=coef0, gamma=gamma, tol=1e-3,
                      decision_function_shape="ovo", cache_size=500)
            t0 = time.perf_counter()
            clf.fit(x[tr], y[tr])
            train_s.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            pred = np.array([clf.predict(x[i:i + 1])[0] for i in np.flatnonzero(te)])
            predict_s.append((time.perf_counter() - t0) / te.sum())
            if rep == 0:
                correct += int((pred == y[te]).sum())
    print("sklearn %s SVC(kernel='poly'): 5-fold accuracy %.4f, train per fold %.4f s (median), "
          "predict %.1f us per view (median, one view per call)"
          % (sklearn.__version__, correct / n, np.median(train_s), 1e6 * np.median(predict_s)))
    print("RESULT sklearn accuracy=%.6f train_s=%.6f predict_us=%.3f"
          % (correct / n, np.median(train_s), 1e6 * np.median(predict_s)))


if __name__ == "__main__":
    main(sys.argv[1])
