base: &base
  objects: [mugl drill]
  views: 6
  svm: {folds: 3}
!!float runs:
  - {seed: 1}
  - {seed: 2, noise: {preset: active_stereo, dropout: 0.1}}
  - {preprocess.iqr_step: 2.0, camera: reSalsense_d435}
