# The result of orienting one object (grasp_orient): what grasp_ros publishes on ~result and
# the Orient service returns. Frames: header.frame_id is the base frame (the node's base_frame
# parameter), or the cloud's frame when base_frame is empty.
Header header
bool success                  # false: nothing below but `error` is meaningful
string error                  # why not (empty on success)
string class_name             # layer 1: the object's class
uint32 class_id
float64 class_probability     # the SVM's pairwise-coupled probability of class_name, (0, 1]
float64 confidence            # share of the one-against-one votes the class won, (0, 1]
float64 alpha_g               # estimated rotation of the object about the vertical, radians
geometry_msgs/PoseStamped pose    # the tool frame's pose (z approach, y finger closing, x = y × z)
geometry_msgs/Point object_mean   # p_m, the isolated object's mean, header frame, metres
string ik_status              # GRASP_OK, GRASP_E_UNREACHABLE, ... ; "" without an arm
sensor_msgs/JointState joints # the arm's joints reaching pose (empty without an arm or IK)
uint32 kept_points            # object points after table and outlier removal
float64 preprocess_s          # wall time per stage, seconds
float64 classify_s
float64 rotation_s
float64 approach_s
float64 ik_s
float64 total_s               # grasp_orient alone
float64 node_s                # message received to result built (conversion, tf, orient)
