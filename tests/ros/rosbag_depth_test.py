#!/usr/bin/python3
"""camera_rosbag on depth Image + CameraInfo bags written here from the repository's depth bag:
a 32FC1 (metres) copy segments as the 16UC1 original does, and each malformed bag (encoding,
byte order, step, data length, CameraInfo size, K, binning) is refused at open with its reason
by `grasp segment`, which exits 1 and does not crash.

usage: rosbag_depth_test.py GRASP_TOOL DATA_DIR SCRATCH
"""
import copy
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import rosbag

TOOL, DATA, SCRATCH = sys.argv[1:4]
SOURCE = os.path.join(DATA, "bags", "blue_mug_depth.bag")
IMAGE = "/camera/aligned_depth_to_color/image_raw"
INFO = "/camera/aligned_depth_to_color/camera_info"
POINT = "0.0156,0.0020,0.4719"  # make_depth_bag.py's point on the mug, camera frame


def read_source():
    messages = []
    with rosbag.Bag(SOURCE) as bag:
        for topic, msg, t in bag.read_messages():
            messages.append((topic, msg, t))
    return messages


def write(name, messages, change_image=None, change_info=None):
    path = os.path.join(SCRATCH, name + ".bag")
    with rosbag.Bag(path, "w") as bag:
        for topic, msg, t in messages:
            msg = copy.deepcopy(msg)
            if topic == IMAGE and change_image:
                change_image(msg)
            if topic == INFO and change_info:
                change_info(msg)
            bag.write(topic, msg, t)
    return path


def segment(path, extra=None):
    config = {"path": path, "base_frame": "no_such_frame"}  # camera coordinates: no pose
    config.update(extra or {})
    return subprocess.run([TOOL, "segment", "--camera", "camera_rosbag", "--camera-config", json.dumps(config),
                           "--point", POINT, "--frame", "camera", "--json"], capture_output=True, text=True)


def main():
    shutil.rmtree(SCRATCH, ignore_errors=True)
    os.makedirs(SCRATCH)
    messages = read_source()
    failures = 0

    def as_metres(img):
        mm = np.frombuffer(bytes(img.data), "<u2").reshape(img.height, img.width)
        metres = np.where(mm == 0, np.nan, mm * 0.001).astype("<f4")
        img.encoding, img.step, img.data = "32FC1", 4 * img.width, metres.tobytes()

    reference = segment(SOURCE)
    metres = segment(write("metres", messages, as_metres))
    if reference.returncode != 0 or metres.returncode != 0:
        print("FAIL: segment on the 16UC1 / 32FC1 bags: %s %s" % (reference.stderr.strip(), metres.stderr.strip()))
        return 1
    a, b = json.loads(reference.stdout), json.loads(metres.stdout)
    shift = max(abs(x - y) for x, y in zip(a["object_mean"], b["object_mean"]))
    print("16UC1: %d object points, 32FC1: %d; their means %.2g m apart" % (a["kept"], b["kept"], shift))
    if a["measured"] != b["measured"] or abs(a["kept"] - b["kept"]) > 0.01 * a["kept"] or shift > 1e-4:
        print("FAIL: the 32FC1 copy isolates a different object")
        failures += 1

    def big_endian(img):
        img.is_bigendian = 1

    def small_step(img):
        img.step = img.width

    def short_data(img):
        img.data = bytes(img.data)[:1000]

    def colour(img):
        img.encoding = "rgb8"

    def info_size(info):
        info.width = 320

    def no_k(info):
        info.K = [0.0] * 9

    def binned(info):
        info.binning_x = 2

    cases = [
        ("big_endian", big_endian, None, None, "is big-endian"),
        ("small_step", small_step, None, None, "step 640 is smaller than width × 2"),
        ("short_data", short_data, None, None, "is shorter than height × step"),
        ("colour", colour, None, {"topic": IMAGE}, "has encoding 'rgb8'"),
        ("colour_auto", colour, None, None, "0 depth image topics with a camera_info"),
        ("info_size", None, info_size, None, "is for 320x480 images, the depth images are 640x480"),
        ("no_k", None, no_k, None, "has no usable K"),
        ("binned", None, binned, None, "binned or cropped"),
    ]
    for name, image_change, info_change, extra, says in cases:
        r = segment(write(name, messages, image_change, info_change), extra)
        if r.returncode != 1 or says not in r.stderr:
            print("FAIL: %s: exit %d, said: %s (wanted '%s')" % (name, r.returncode, r.stderr.strip(), says))
            failures += 1
        else:
            print("%s: refused: %s" % (name, r.stderr.strip().splitlines()[-1]))
    # A /tf_static transform whose quaternion is zero is refused, not taken as the identity.
    from geometry_msgs.msg import TransformStamped
    from tf2_msgs.msg import TFMessage
    image_frame = next(msg.header.frame_id for topic, msg, t in messages if topic == IMAGE)
    stamp = next(t for topic, msg, t in messages if topic == IMAGE)
    bad = TransformStamped()
    bad.header.frame_id = "base"
    bad.child_frame_id = image_frame
    bad.transform.rotation.w = 0.0  # x, y, z are 0 too
    path = write("zero_quaternion", messages + [("/tf_static", TFMessage(transforms=[bad]), stamp)])
    r = segment(path, {"base_frame": "base"})
    if r.returncode != 1 or "quaternion's norm is 0" not in r.stderr:
        print("FAIL: zero_quaternion: exit %d, said: %s" % (r.returncode, r.stderr.strip()))
        failures += 1
    else:
        print("zero_quaternion: refused: %s" % r.stderr.strip().splitlines()[-1])
    print("PASS" if failures == 0 else "%d failure(s)" % failures)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
