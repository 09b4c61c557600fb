#!/usr/bin/python3
"""grasp_ros_teach against a real roscore: a person's teaching on a ROS robot, replayed.

`grasp record --script` records a reference dataset from the real PCL stereo mug cloud
(data/bags/mug_stereo.bag through the camera_rosbag driver) and the WAM's FK at three joint
vectors (arm_dh, with a gripper offset as its "tool"). Then, on roscore on a free loopback
port, two teaching nodes record the same: one reads the tool pose from tf (a broadcaster moves
the flange frame through the reference run's flange poses; the node's ~tool_offset is the
gripper offset), one from /joint_states through arm_dh's FK. The bag's cloud is published as a
PointCloud2, the camera's pose on /tf_static. Checked: every service (capture, record, undo,
list, save, and refusals that change nothing), ~progress and ~markers, a second node on the same
folder refused by its lock, the tf node killed with SIGKILL and nothing lost, both folders equal
to the reference (classes, views' α and points, demonstrations' poses), and a model trained on
the taught folder orients the mug.

usage: ros_teach_test.py GRASP_TOOL GRASP_ROS_TEACH GEN_PY_DIR DATA_DIR PLUGIN_DIR
"""
import json
import math
import os
import signal
import struct
import subprocess
import sys
import tempfile
import time

from ros_test_support import TIMEOUT, fail, finish, free_port, ros_env, rotation, run, start_roscore, stop, wait_for_master

TOOL, NODE, GEN_PY, DATA, PLUGINS = sys.argv[1:6]
sys.path.insert(0, GEN_PY)

PCD = os.path.join(DATA, "clouds/pcl/table_scene_mug_stereo_textured.pcd")
BAG = os.path.join(DATA, "bags/mug_stereo.bag")
POINT_CAMERA = (0.063, 0.064, 0.755)  # on the mug, camera frame (as ros_node_test.py)
JOINTS = [[0, 0.5, 0, 1.5, 0, 0.5, 0], [0.2, 0.6, 0, 1.4, 0, 0.4, 0], [0, 0.7, 0, 1.2, 0, 0.5, 0]]
WAM_JOINTS = ["wam/base_yaw_joint", "wam/shoulder_pitch_joint", "wam/shoulder_yaw_joint", "wam/elbow_pitch_joint",
              "wam/wrist_yaw_joint", "wam/wrist_pitch_joint", "wam/palm_yaw_joint"]  # arm_dh's wam7
WRONG = [0.1, 0.9, 0, 1.0, 0, 0.3, 0]  # recorded and undone
GRIPPER = {"xyz": [0.01, -0.02, 0.12], "rpy": [0.1, -0.2, 0.7]}  # flange -> grasp's tool frame
def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def rigid_inverse(m):
    r = [[m[j][i] for j in range(3)] for i in range(3)]
    t = [-sum(r[i][k] * m[k][3] for k in range(3)) for i in range(3)]
    return [r[0] + [t[0]], r[1] + [t[1]], r[2] + [t[2]], [0, 0, 0, 1]]


def quaternion(m):
    """(x, y, z, w) of a rotation matrix (the largest-component branch)."""
    tr = m[0][0] + m[1][1] + m[2][2]
    if tr > 0:
        s = math.sqrt(tr + 1) * 2
        return ((m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, s / 4)
    i = max(range(3), key=lambda k: m[k][k])
    j, k = (i + 1) % 3, (i + 2) % 3
    s = math.sqrt(1 + m[i][i] - m[j][j] - m[k][k]) * 2
    q = [0, 0, 0, 0]
    q[i] = s / 4
    q[j] = (m[j][i] + m[i][j]) / s
    q[k] = (m[k][i] + m[i][k]) / s
    q[3] = (m[k][j] - m[j][k]) / s
    return tuple(q)


def matrix16(pose):
    return [pose[4 * r:4 * r + 4] for r in range(4)]


def pcd_points(path):
    """The x y z floats of a binary PCD this library wrote."""
    data = open(path, "rb").read()
    at = data.index(b"DATA binary\n") + len(b"DATA binary\n")
    header = data[:at].decode()
    fields = next(line.split()[1:] for line in header.splitlines() if line.startswith("FIELDS"))
    n = int(next(line.split()[1] for line in header.splitlines() if line.startswith("POINTS")))
    step = 4 * len(fields)
    return [struct.unpack_from("<3f", data, at + i * step) for i in range(n)]


def same_points(a, b):
    if len(a) != len(b):
        return "%d points against %d" % (len(a), len(b))
    worst = 0.0
    for p, q in zip(a, b):
        for x, y in zip(p, q):
            if math.isnan(x) != math.isnan(y):
                return "a point measured in one and not the other"
            if not math.isnan(x):
                worst = max(worst, abs(x - y))
    return None if worst < 1e-6 else "points differ by %.3g m" % worst


def compare(folder, ref_folder, tolerance, what):
    """The taught folder against the recorded one: classes, views, demonstrations."""
    got = json.load(open(os.path.join(folder, "dataset.json")))
    ref = json.load(open(os.path.join(ref_folder, "dataset.json")))
    if got["classes"] != ref["classes"]:
        fail("%s: classes %s, recorded %s" % (what, got["classes"], ref["classes"]))
    if [(v["class"], v["alpha"]) for v in got["views"]] != [(v["class"], v["alpha"]) for v in ref["views"]]:
        fail("%s: views %s, recorded %s" % (what, got["views"], ref["views"]))
    for v, r in zip(got["views"], ref["views"]):
        why = same_points(pcd_points(os.path.join(folder, v["file"])), pcd_points(os.path.join(ref_folder, r["file"])))
        if why:
            fail("%s: view %s: %s" % (what, v["file"], why))
    gd, rd = got["demonstrations"], ref["demonstrations"]
    if [(d["class"], d["alpha"], d["reference"]) for d in gd] != [(d["class"], d["alpha"], d["reference"]) for d in rd]:
        fail("%s: demonstrations %s, recorded %s" % (what, [(d["class"], d["alpha"]) for d in gd],
                                                      [(d["class"], d["alpha"]) for d in rd]))
    for k, (d, r) in enumerate(zip(gd, rd)):
        err = max(abs(x - y) for x, y in zip(d["pose"], r["pose"]))
        if err > tolerance:
            fail("%s: demonstration %d's pose differs by %.3g from the recorded one" % (what, k, err))


def main():
    work = tempfile.mkdtemp(prefix="grasp-ros-teach-test-")
    port = free_port()
    env = ros_env(work, port, PLUGINS)
    procs = []
    try:
        # The reference: `grasp record` from the bag's cloud and the WAM's FK, with and without
        # the gripper (the latter gives the flange poses the tf broadcaster moves through).
        def script(path, lines):
            with open(path, "w") as f:
                f.write("\n".join(lines) + "\nquit\n")
            return path
        lines = ["class mug", "view 0"]
        for q in JOINTS[:2]:
            lines += ["joints " + " ".join(map(repr, q)), "pose"]
        lines += ["view 30", "joints " + " ".join(map(repr, JOINTS[2])), "pose"]
        camera = json.dumps({"path": BAG})
        with_gripper = json.dumps({"preset": "wam7", "tool": GRIPPER})
        run(TOOL, "record", "--camera", "camera_rosbag", "--camera-config", camera, "--arm", "arm_dh", "--arm-config",
            with_gripper, "--out", work + "/recorded", "--script", script(work + "/record.txt", lines))
        flange_script = script(work + "/flange.txt", lines + ["joints " + " ".join(map(repr, WRONG)), "pose"])
        run(TOOL, "record", "--camera", "camera_rosbag", "--camera-config", camera, "--arm", "arm_dh", "--arm-config",
            json.dumps({"preset": "wam7"}), "--out", work + "/flange", "--script", flange_script)
        recorded = [matrix16(d["pose"]) for d in json.load(open(work + "/recorded/dataset.json"))["demonstrations"]]
        flange = [matrix16(d["pose"]) for d in json.load(open(work + "/flange/dataset.json"))["demonstrations"]]
        offset = matmul(rigid_inverse(flange[0]), recorded[0])  # the gripper, as the arm applies it
        q = quaternion(offset)
        tool_offset = [offset[0][3], offset[1][3], offset[2][3], q[0], q[1], q[2], q[3]]

        procs.append(start_roscore(port, env))
        wait_for_master()

        import rosbag
        import rospy
        import tf2_ros
        from geometry_msgs.msg import TransformStamped
        from sensor_msgs.msg import JointState, PointCloud2
        from tf2_msgs.msg import TFMessage
        from visualization_msgs.msg import Marker, MarkerArray
        from grasp_ros.msg import TeachStatus
        from grasp_ros.srv import TeachCapture, TeachCommand

        # Two teaching nodes: poses from tf (with the gripper as ~tool_offset), and from joint
        # states through arm_dh's FK (with the gripper as the arm's tool).
        names = {"tf": "/teach_tf", "js": "/teach_js"}
        rospy.set_param(names["tf"] + "/dataset", work + "/taught_tf")
        rospy.set_param(names["tf"] + "/tool_frame", "flange")
        rospy.set_param(names["tf"] + "/tool_offset", tool_offset)
        rospy.set_param(names["js"] + "/dataset", work + "/taught_js")
        rospy.set_param(names["js"] + "/arm", "arm_dh")
        rospy.set_param(names["js"] + "/arm_config", with_gripper)
        logs = {k: work + "/%s.log" % k for k in names}
        nodes = {}
        for k, name in names.items():
            nodes[k] = subprocess.Popen([NODE, "__name:=" + name[1:]], env=env, stdout=open(logs[k], "w"),
                                        stderr=subprocess.STDOUT, start_new_session=True)
            procs.append(nodes[k])

        rospy.init_node("grasp_teach_test", anonymous=True, disable_signals=True)
        with rosbag.Bag(BAG) as bag:
            raw = {topic: data for topic, data, _ in bag.read_messages(raw=True)}
        cloud = PointCloud2().deserialize(raw["/camera/depth_registered/points"][1])
        camera_tf = TFMessage().deserialize(raw["/tf_static"][1]).transforms[0]
        static = tf2_ros.StaticTransformBroadcaster()
        camera_tf.header.stamp = rospy.Time.now()
        static.sendTransform(camera_tf)
        moving = tf2_ros.TransformBroadcaster()
        cloud_pub = rospy.Publisher("/camera/depth_registered/points", PointCloud2, queue_size=2, latch=True)
        joints_pub = rospy.Publisher("/joint_states", JointState, queue_size=10, latch=True)
        progress, markers = {k: [] for k in names}, {k: [] for k in names}
        for k, name in names.items():
            rospy.Subscriber(name + "/progress", TeachStatus, lambda m, k=k: progress[k].append(m))
            rospy.Subscriber(name + "/markers", MarkerArray, lambda m, k=k: markers[k].append(m))

        def wait_for(cond, what):
            deadline = time.time() + TIMEOUT
            while not cond():
                for k, p in nodes.items():
                    if p.poll() is not None:
                        sys.exit("node %s exited (%s) while waiting for %s; its log:\n%s" %
                                 (k, p.returncode, what, open(logs[k]).read()))
                if time.time() > deadline:
                    sys.exit("timed out waiting for %s" % what)
                time.sleep(0.01)

        services = {}
        for k, name in names.items():
            for s, kind in [("capture", TeachCapture), ("record", TeachCommand), ("undo", TeachCommand),
                            ("save", TeachCommand), ("list", TeachCommand)]:
                rospy.wait_for_service(name + "/" + s, timeout=TIMEOUT)
                services[k, s] = rospy.ServiceProxy(name + "/" + s, kind)
        wait_for(lambda: all(progress[k] and progress[k][0].event == "started" for k in names), "the nodes' progress")
        wait_for(lambda: cloud_pub.get_num_connections() >= 2 and joints_pub.get_num_connections() >= 1,
                 "the nodes' subscriptions")

        # The arm at joint vector `q`, flange pose `f`: on /joint_states and tf.
        def arm_at(q, f):
            js = JointState()
            js.header.stamp = rospy.Time.now()
            # The arm's joints by name, in another order than the arm's, and a joint it does not have.
            js.name = ["finger"] + WAM_JOINTS[::-1]
            js.position = [0.3] + list(q)[::-1]
            joints_pub.publish(js)
            t = TransformStamped()
            t.header.stamp = rospy.Time.now()
            t.header.frame_id = "base_link"
            t.child_frame_id = "flange"
            t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = f[0][3], f[1][3], f[2][3]
            qx, qy, qz, qw = quaternion(f)
            t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w = qx, qy, qz, qw
            moving.sendTransform(t)
            time.sleep(1.0)  # both reach the nodes (the tf listener keeps the latest), on a loaded machine too

        def each(service, *args):
            return {k: services[k, service](*args).status for k in names}

        def expect(statuses, success, what, event=None):
            for k, s in statuses.items():
                if s.success != success:
                    fail("%s (%s node): success %s, error '%s'" % (what, k, s.success, s.error))
                if event and s.event != event:
                    fail("%s (%s node): event %s, not %s" % (what, k, s.event, event))

        # Refusals change nothing: record before any view, capture before any cloud, a bad name.
        expect(each("record"), False, "record before a view")
        expect(each("capture", "mug", 0.0), False, "capture before a cloud")
        cloud.header.stamp = rospy.Time.now()
        cloud_pub.publish(cloud)
        time.sleep(1.0)  # the latched cloud reaches the nodes
        expect(each("capture", "", 0.0), False, "capture with an empty class name")
        expect(each("capture", "mug", 0.0), True, "capture view 0", "captured")
        arm_at(JOINTS[0], flange[0])
        first = each("record")
        expect(first, True, "record 1", "recorded")
        arm_at(WRONG, flange[3])
        expect(each("record"), True, "record the wrong pose")
        expect(each("undo"), True, "undo the wrong pose", "undid_demonstration")
        arm_at(JOINTS[1], flange[1])
        expect(each("record"), True, "record 2", "recorded")
        expect(each("capture", "mug", 30 * math.pi / 180), True, "capture view 30", "captured")
        arm_at(JOINTS[2], flange[2])
        third = each("record")
        expect(third, True, "record 3", "recorded")
        for k, s in third.items():
            p = s.pose.position
            err = max(abs(p.x - recorded[2][0][3]), abs(p.y - recorded[2][1][3]), abs(p.z - recorded[2][2][3]))
            if err > 1e-9:
                fail("record 3 (%s node) returned a pose %.3g m from the recorded one" % (k, err))
        listed = each("list")
        expect(listed, True, "list", "listed")
        for k, s in listed.items():
            if (list(s.view_classes), list(s.view_demonstrations), s.views, s.demonstrations, s.current_view) != \
                    (["mug", "mug"], [2, 1], 2, 3, 1):
                fail("list (%s node): %s %s, %d views, %d demonstrations, current %d" % (
                    k, s.view_classes, s.view_demonstrations, s.views, s.demonstrations, s.current_view))
        expect(each("save"), True, "save", "saved")
        wait_for(lambda: all(progress[k] and progress[k][-1].event == "saved" for k in names), "the progress of save")
        for k in names:
            events = [m.event for m in progress[k]]
            if events.count("recorded") != 4 or "undid_demonstration" not in events:
                fail("progress (%s node): events %s" % (k, events))
            drawn = markers[k][-1].markers if markers[k] else []
            hands = [m for m in drawn if m.type == Marker.CUBE]
            clouds = [m for m in drawn if m.type == Marker.POINTS and m.action == Marker.ADD]
            if len(hands) != 3 or len(clouds) != 1 or len(clouds[0].points) < 1000:
                fail("markers (%s node): %d hand parts (3: one hand), %d clouds of %s points" % (
                    k, len(hands), len(clouds), [len(c.points) for c in clouds]))

        # A second node on the tf node's folder is refused by the session's lock, and says why.
        second_log = work + "/second.log"
        rospy.set_param("/teach_second/dataset", work + "/taught_tf")
        second = subprocess.Popen([NODE, "__name:=teach_second"], env=env, stdout=open(second_log, "w"),
                                  stderr=subprocess.STDOUT, start_new_session=True)
        procs.append(second)
        try:
            rc = second.wait(timeout=TIMEOUT)
        except subprocess.TimeoutExpired:
            rc = None
        if rc != 1 or "being taught" not in open(second_log).read():
            fail("a second node on a folder being taught: exit %s; log:\n%s" % (rc, open(second_log).read()))

        # Killed without warning, the tf node has lost nothing; both folders are the recorded one.
        os.killpg(nodes["tf"].pid, signal.SIGKILL)
        nodes["tf"].wait()
        del nodes["tf"]
        compare(work + "/taught_tf", work + "/recorded", 1e-9, "from tf")
        compare(work + "/taught_js", work + "/recorded", 1e-12, "from joint states")

        # A model trained on the taught folder orients the mug in the same cloud.
        model = work + "/taught.grasp"
        run(TOOL, "train", "--dataset", work + "/taught_tf", "--out", model)
        r = camera_tf.transform.rotation
        rot = rotation((r.x, r.y, r.z, r.w))
        t = camera_tf.transform.translation
        ext = [rot[0] + [t.x], rot[1] + [t.y], rot[2] + [t.z], [0, 0, 0, 1]]
        with open(work + "/extrinsics.json", "w") as f:
            json.dump([v for row in ext for v in row], f)
        pb = [sum(ext[i][k] * POINT_CAMERA[k] for k in range(3)) + ext[i][3] for i in range(3)]
        result = json.loads(run(TOOL, "orient", "--model", model, "--cloud", PCD, "--extrinsics", work + "/extrinsics.json",
                                "--point", "%.17g,%.17g,%.17g" % tuple(pb), "--frame", "base", "--json"))
        if result.get("class") != "mug":
            fail("the taught model's orient: %s" % result)
    finally:
        stop(procs)
    finish(work)


if __name__ == "__main__":
    main()
