#!/usr/bin/python3
"""Writes blue_mug_depth.bag: the RealSense D435 capture ../captures/realsense_tabletop/blue_mug
as realsense2_camera publishes an aligned depth stream: one sensor_msgs/Image (16UC1, millimetres,
0 = no measurement, REP 118) on /camera/aligned_depth_to_color/image_raw and its
sensor_msgs/CameraInfo (K from the capture's intrinsics.json, plumb_bob with zero distortion) on
/camera/aligned_depth_to_color/camera_info, frame camera_color_optical_frame; and on /tf_static
the camera's pose in base_link that the capture's table implies (`grasp segment`'s working frame,
z up from the table).

usage: /usr/bin/python3 make_depth_bag.py GRASP_TOOL OUT.bag
"""
import json
import os
import subprocess
import sys

import numpy as np
import rosbag
import rospy
from PIL import Image as PilImage
from sensor_msgs.msg import CameraInfo, Image
from tf2_msgs.msg import TFMessage

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_mug_bag import static_transform  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
CAPTURE = os.path.join(HERE, "..", "captures", "realsense_tabletop", "blue_mug")
FRAME = "camera_color_optical_frame"
POINT = "0.0156,0.0020,0.4719"  # the centroid of the capture's object_points.xyz (the mug), camera frame


def main():
    tool, out = sys.argv[1:3]
    intr = json.load(open(os.path.join(CAPTURE, "intrinsics.json")))
    if intr.get("depth_unit_m", 0.001) != 0.001:
        sys.exit("the capture's depth unit is not 1 mm: 16UC1 images carry millimetres")
    depth = np.asarray(PilImage.open(os.path.join(CAPTURE, "depth.png")))
    if depth.dtype != np.uint16 and depth.dtype != np.int32:
        sys.exit("depth.png is not 16-bit")
    depth = depth.astype("<u2")
    seg = json.loads(subprocess.run([tool, "segment", "--camera", "camera_files", "--camera-config",
                                     json.dumps({"path": CAPTURE}), "--point", POINT, "--json"],
                                    check=True, capture_output=True, text=True).stdout)
    stamp = rospy.Time(1700000000, 0)  # fixed: the bag's bytes do not depend on when it was made
    image = Image()
    image.header.stamp, image.header.frame_id = stamp, FRAME
    image.height, image.width = depth.shape
    image.encoding, image.is_bigendian, image.step = "16UC1", 0, 2 * depth.shape[1]
    image.data = depth.tobytes()
    info = CameraInfo()
    info.header = image.header
    info.height, info.width = depth.shape
    info.distortion_model, info.D = "plumb_bob", [0.0] * 5
    fx, fy, cx, cy = intr["fx"], intr["fy"], intr["cx"], intr["cy"]
    info.K = [fx, 0, cx, 0, fy, cy, 0, 0, 1]
    info.R = [1, 0, 0, 0, 1, 0, 0, 0, 1]
    info.P = [fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0]
    with rosbag.Bag(out, "w", compression="lz4") as bag:
        bag.write("/tf_static", TFMessage([static_transform(seg["working_from_frame"], FRAME, stamp)]), stamp)
        bag.write("/camera/aligned_depth_to_color/camera_info", info, stamp)
        bag.write("/camera/aligned_depth_to_color/image_raw", image, stamp)


if __name__ == "__main__":
    main()
