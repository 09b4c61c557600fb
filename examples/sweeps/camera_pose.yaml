# Real-capture classification accuracy against the simulated camera's height and pitch.
# Each run trains on the YCB scans of the seven classes the repository's RealSense captures
# show (data/captures/realsense_tabletop, taken 0.30 m above the table, 28° down), rendered by
# a RealSense-like camera (realsense_d435 intrinsics, active-stereo noise) placed at one height
# and pitch, and is judged on the eight labelled captures of those classes.
# Run from the repository's root:
#   python -m grasp.sweep examples/sweeps/camera_pose.yaml --out sweeps/camera_pose --local 2 \
#       --plot docs/sweep_camera_pose.png real_captures_accuracy camera.height camera.pitch
base:
  mesh_dir: data/meshes/ycb
  objects: [025_mug, 003_cracker_box, 004_sugar_box, 006_mustard_bottle, 002_master_chef_can,
            021_bleach_cleanser, 024_bowl]
  camera: {preset: realsense_d435}
  views: 36
  demo_scale: 0.02  # classification needs views, not demonstrations
  experiments: [real_captures]
grid:
  camera.height: [0.2, 0.3, 0.45, 0.6, 0.8]
  camera.pitch: [15, 30, 45, 60]
  seed: [1, 2]
