# End-to-end grasp success against the number of demonstrations per view: the paper's six
# built-in training objects seen by its head camera, each run's model tried on every object at
# 10 rotations with layer 3's fit check (as grasp demo), judged by the geometric grasp check and
# by MuJoCo: closed (grasp_success_physics_closed, the paper's criterion) and held
# (grasp_success_physics).
# Run from the repository's root:
#   python -m grasp.sweep examples/sweeps/demonstrations.yaml --out sweeps/demonstrations --local 2 \
#       --plot-logx --plot docs/sweep_demonstrations.png \
#       grasp_success,grasp_success_physics_closed,grasp_success_physics demo_scale
base:
  views: 36
  experiments: [grasp_success]
  rotations: 10
  judge: physics
grid:
  demo_scale: [0.003, 0.01, 0.03, 0.1, 0.3, 1.0]
  seed: [1, 2, 3]
