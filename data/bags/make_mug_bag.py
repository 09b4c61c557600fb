#!/usr/bin/python3
"""Writes mug_stereo.bag: the PCL stereo mug cloud (../clouds/pcl) as one organized
sensor_msgs/PointCloud2 on /camera/depth_registered/points (frame camera_depth_optical_frame,
x y z + rgb packed as PCL packs it), and on /tf_static the camera's pose in base_link that the
cloud's table implies (`grasp segment`'s working frame: z up from the table).

usage: PYTHONPATH=build/python make_mug_bag.py GRASP_TOOL OUT.bag
"""
import json
import math
import os
import subprocess
import sys

import numpy as np
import rosbag
import rospy
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import PointCloud2, PointField
from tf2_msgs.msg import TFMessage

HERE = os.path.dirname(os.path.abspath(__file__))
PCD = os.path.join(HERE, "..", "clouds", "pcl", "table_scene_mug_stereo_textured.pcd")
POINT = "0.063,0.064,0.755"  # on the mug, camera frame


def quaternion(m):
    t = m[0][0] + m[1][1] + m[2][2]
    if t > 0:
        s = math.sqrt(t + 1) * 2
        return ((m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, s / 4)
    i = max(range(3), key=lambda k: m[k][k])
    j, k = (i + 1) % 3, (i + 2) % 3
    s = math.sqrt(1 + m[i][i] - m[j][j] - m[k][k]) * 2
    q = [0, 0, 0, 0]
    q[i], q[j], q[k], q[3] = s / 4, (m[j][i] + m[i][j]) / s, (m[k][i] + m[i][k]) / s, (m[k][j] - m[j][k]) / s
    return tuple(q)


def static_transform(m, child, stamp):
    """base_link → child for the camera-to-base pose m (16 numbers, row-major)."""
    tf = TransformStamped()
    tf.header.stamp, tf.header.frame_id, tf.child_frame_id = stamp, "base_link", child
    tf.transform.translation.x, tf.transform.translation.y, tf.transform.translation.z = m[3], m[7], m[11]
    q = quaternion([m[0:3], m[4:7], m[8:11]])
    tf.transform.rotation.x, tf.transform.rotation.y, tf.transform.rotation.z, tf.transform.rotation.w = q
    return tf


def main():
    import grasp
    tool, out = sys.argv[1:3]
    seg = json.loads(subprocess.run([tool, "segment", "--cloud", PCD, "--point", POINT, "--json"],
                                    check=True, capture_output=True, text=True).stdout)
    m = seg["working_from_frame"]
    frame = grasp.Camera.open("camera_files", json.dumps({"path": PCD})).capture()
    rgb = frame.rgb.astype(np.uint32)
    pts = np.zeros((frame.height, frame.width), dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rgb", "<u4")])
    pts["x"], pts["y"], pts["z"] = frame.xyz[..., 0], frame.xyz[..., 1], frame.xyz[..., 2]
    pts["rgb"] = (rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2]
    stamp = rospy.Time(1700000000, 0)  # fixed: the bag's bytes do not depend on when it was made
    cloud = PointCloud2()
    cloud.header.stamp, cloud.header.frame_id = stamp, "camera_depth_optical_frame"
    cloud.height, cloud.width = frame.height, frame.width
    cloud.fields = [PointField(n, 4 * i, t, 1) for i, (n, t) in enumerate([("x", 7), ("y", 7), ("z", 7), ("rgb", 6)])]
    cloud.is_bigendian, cloud.point_step, cloud.row_step, cloud.is_dense = False, 16, 16 * frame.width, False
    cloud.data = pts.tobytes()
    with rosbag.Bag(out, "w", compression="lz4") as bag:
        bag.write("/tf_static", TFMessage([static_transform(m, "camera_depth_optical_frame", stamp)]), stamp)
        bag.write("/camera/depth_registered/points", cloud, stamp)


if __name__ == "__main__":
    main()
