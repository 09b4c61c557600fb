# grasp_ros parameters (private: ~name). Load with <rosparam file=... command="load" ns="grasp_ros"/>.
model: /path/to/model.grasp          # required: a model trained by `grasp train`
base_frame: base_link                # results in this frame; "" for the cloud's own frame
cloud_topic: /camera/depth_registered/points   # organized sensor_msgs/PointCloud2
point_topic: /clicked_point          # geometry_msgs/PointStamped (RViz "Publish Point")
tf_timeout: 0.5                      # seconds to wait for a transform
seed: 1                              # the grasp context's seed (as `grasp orient --seed`)
min_class_probability: 0.0           # refuse objects less probable than this (0: never)
hand_aperture: 0.0                   # the fit check's hand opening, metres (0: the check is off)
hand_friction: 0.0                   # the fit check's pad friction μ
marker_aperture: 0.08                # the hand drawn in RViz, metres
# An arm for joints (optional): a driver by name and its JSON configuration, e.g. the UR5 of
# data/arms/urdf as URDF. The JointState names are the driver's (arm_urdf: the URDF's joint
# names); joint_names renames them.
arm: arm_urdf
# initial_joints: where the arm starts, IK's seed (a URDF has no home pose).
arm_config: '{"urdf": "/usr/share/grasp/arms/urdf/ur5.urdf", "initial_joints": [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]}'
# joint_names: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
