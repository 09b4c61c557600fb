#!/usr/bin/python3
"""grasp_ros against a real roscore: the node started on a free loopback port, the real PCL
stereo mug cloud published from rospy, a grasp point sent as RViz's "Publish Point" does, and
the published pose and joints compared with `grasp orient` on the same cloud (same class, pose
within 1e-6); the Orient service the same way; malformed clouds and points get a logged error
and no crash, and the node keeps serving.

usage: ros_node_test.py GRASP_TOOL GRASP_ROS_NODE GEN_PY_DIR BUILD_PYTHON_DIR DATA_DIR PLUGIN_DIR [--bench N]

--bench N: after the checks, the latency benchmark (bench/README.md): N rounds of a cloud
published and then a grasp point, timed from the point's publish to the pose's arrival, beside
the node's own time and grasp_orient's (Result.node_s, total_s); medians.
"""
import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

TOOL, NODE, GEN_PY, BUILD_PY, DATA, PLUGINS = sys.argv[1:7]
BENCH = int(sys.argv[8]) if len(sys.argv) > 8 and sys.argv[7] == "--bench" else 0
sys.path[:0] = [GEN_PY, BUILD_PY]

PCD = os.path.join(DATA, "clouds/pcl/table_scene_mug_stereo_textured.pcd")
URDF = os.path.join(DATA, "arms/urdf/ur5.urdf")
POINT_CAMERA = (0.063, 0.064, 0.755)  # on the mug, camera frame (as tests/tools/cli_test.sh)
TIMEOUT = 30.0
failures = []


def fail(message):
    print("FAIL: " + message, flush=True)
    failures.append(message)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run(*args):
    r = subprocess.run(args, capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        sys.exit("command failed: %s\n%s" % (" ".join(args), r.stderr))
    return r.stdout


def quaternion(m):
    """Unit quaternion (x, y, z, w) of a 3x3 rotation (Shepperd's method)."""
    t = m[0][0] + m[1][1] + m[2][2]
    if t > 0:
        s = math.sqrt(t + 1) * 2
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


def rotation(q):
    """3x3 rotation of a unit quaternion (x, y, z, w), as Eigen computes it."""
    x, y, z, w = q
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    tx, ty, tz = 2 * x, 2 * y, 2 * z
    twx, twy, twz = tx * w, ty * w, tz * w
    txx, txy, txz = tx * x, ty * x, tz * x
    tyy, tyz, tzz = ty * y, tz * y, tz * z
    return [[1 - (tyy + tzz), txy - twz, txz + twy],
            [txy + twz, 1 - (txx + tzz), tyz - twx],
            [txz - twy, tyz + twx, 1 - (txx + tyy)]]


def main():
    work = tempfile.mkdtemp(prefix="grasp-ros-test-")
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_IP="127.0.0.1",
               ROS_HOME=os.path.join(work, "ros_home"), ROS_LOG_DIR=os.path.join(work, "log"),
               GRASP_PLUGIN_PATH=PLUGINS)
    os.environ.update(env)
    procs = []
    try:
        # A model (three simulated objects, small), and the camera-to-base transform the mug
        # cloud's table implies (grasp segment's working frame).
        run(TOOL, "simulate", "--out", work + "/ds", "--objects", "coffee_can,mug,drill", "--views", "12",
            "--demo-stride", "2", "--demo-scale", "0.1")
        model = work + "/model.grasp"
        run(TOOL, "train", "--dataset", work + "/ds", "--out", model)
        seg = json.loads(run(TOOL, "segment", "--cloud", PCD, "--point", "%g,%g,%g" % POINT_CAMERA, "--json"))
        m = seg["working_from_frame"]
        # The transform as tf carries it (translation + quaternion), and the matrix the node
        # rebuilds from it: the reference run gets the same matrix.
        q = quaternion([m[0:3], m[4:7], m[8:11]])
        r = rotation(q)
        t = (m[3], m[7], m[11])
        extrinsics = [r[0][0], r[0][1], r[0][2], t[0], r[1][0], r[1][1], r[1][2], t[1],
                      r[2][0], r[2][1], r[2][2], t[2], 0.0, 0.0, 0.0, 1.0]
        with open(work + "/extrinsics.json", "w") as f:
            json.dump(extrinsics, f)
        pb = [sum(extrinsics[4 * i + k] * POINT_CAMERA[k] for k in range(3)) + extrinsics[4 * i + 3] for i in range(3)]
        arm_config = json.dumps({"urdf": URDF})
        ref = json.loads(run(TOOL, "orient", "--model", model, "--cloud", PCD, "--extrinsics", work + "/extrinsics.json",
                             "--point", "%.17g,%.17g,%.17g" % tuple(pb), "--frame", "base", "--arm", "arm_urdf",
                             "--arm-config", arm_config, "--json"))

        # roscore on the free port (its own ROS_HOME and log folder), waited for (bounded).
        procs.append(subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL, start_new_session=True))
        import rosgraph
        deadline = time.time() + TIMEOUT
        while not rosgraph.is_master_online():
            if time.time() > deadline:
                sys.exit("roscore did not start within %g s" % TIMEOUT)
            time.sleep(0.2)

        import rospy
        import numpy as np
        import grasp
        import tf2_ros
        from geometry_msgs.msg import PointStamped, PoseStamped, TransformStamped
        from sensor_msgs.msg import JointState, PointCloud2, PointField
        from visualization_msgs.msg import MarkerArray
        from grasp_ros.msg import Result
        from grasp_ros.srv import Orient

        rospy.set_param("/grasp_ros/model", model)
        rospy.set_param("/grasp_ros/base_frame", "base_link")
        rospy.set_param("/grasp_ros/arm", "arm_urdf")
        rospy.set_param("/grasp_ros/arm_config", arm_config)
        node_log = open(work + "/node.log", "w")
        node = subprocess.Popen([NODE], env=env, stdout=node_log, stderr=subprocess.STDOUT, start_new_session=True)
        procs.append(node)

        rospy.init_node("grasp_ros_test", anonymous=True, disable_signals=True)
        static = tf2_ros.StaticTransformBroadcaster()
        tf = TransformStamped()
        tf.header.stamp = rospy.Time.now()
        tf.header.frame_id = "base_link"
        tf.child_frame_id = "camera_depth_optical_frame"
        tf.transform.translation.x, tf.transform.translation.y, tf.transform.translation.z = t
        (tf.transform.rotation.x, tf.transform.rotation.y, tf.transform.rotation.z, tf.transform.rotation.w) = q
        static.sendTransform(tf)

        got = {}
        def keep(name):
            return lambda msg: got.setdefault(name, []).append(msg)
        rospy.Subscriber("/grasp_ros/pose", PoseStamped, keep("pose"), tcp_nodelay=True)
        rospy.Subscriber("/grasp_ros/joints", JointState, keep("joints"), tcp_nodelay=True)
        rospy.Subscriber("/grasp_ros/result", Result, keep("result"), tcp_nodelay=True)
        markers_sub = rospy.Subscriber("/grasp_ros/markers", MarkerArray, keep("markers"))
        cloud_pub = rospy.Publisher("/camera/depth_registered/points", PointCloud2, queue_size=2, latch=True)
        point_pub = rospy.Publisher("/clicked_point", PointStamped, queue_size=10)

        # The real cloud (camera_files reads the PCD) as an organized PointCloud2, xyz + rgb
        # packed as PCL packs it.
        cam = grasp.Camera.open("camera_files", json.dumps({"path": PCD}))
        frame = cam.capture()
        xyz = np.ascontiguousarray(frame.xyz, dtype=np.float32)
        rgb = frame.rgb.astype(np.uint32)
        packed = (rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2]
        points = np.zeros((frame.height, frame.width), dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rgb", "<u4")])
        points["x"], points["y"], points["z"], points["rgb"] = xyz[..., 0], xyz[..., 1], xyz[..., 2], packed

        def cloud_msg(arr, fields=("x", "y", "z", "rgb"), height=None):
            msg = PointCloud2()
            msg.header.stamp = rospy.Time.now()
            msg.header.frame_id = "camera_depth_optical_frame"
            msg.height = arr.shape[0] if height is None else height
            msg.width = arr.size // msg.height
            types = {"x": 7, "y": 7, "z": 7, "w": 7, "rgb": 6}
            msg.fields = [PointField(name=n, offset=4 * i, datatype=types[n], count=1) for i, n in enumerate(fields)]
            msg.is_bigendian = False
            msg.point_step = 16
            msg.row_step = 16 * msg.width
            msg.is_dense = False
            msg.data = arr.tobytes()
            return msg

        def wait_for(cond, what):
            deadline = time.time() + TIMEOUT
            while not cond():
                if node.poll() is not None:
                    sys.exit("grasp_ros exited (%s) while waiting for %s; its log:\n%s" %
                             (node.returncode, what, open(work + "/node.log").read()))
                if time.time() > deadline:
                    sys.exit("timed out after %g s waiting for %s; node log:\n%s" % (TIMEOUT, what, open(work + "/node.log").read()))
                time.sleep(0.001)

        wait_for(lambda: cloud_pub.get_num_connections() > 0 and point_pub.get_num_connections() > 0 and
                 len(got) == 0 and rospy.client.get_published_topics() is not None, "the node's subscriptions")
        cloud_pub.publish(cloud_msg(points))
        time.sleep(1.0)  # the latched cloud reaches the node

        def compare(result_pose, joints, cls, where):
            if cls != ref["class"]:
                fail("%s: class %s, grasp orient says %s" % (where, cls, ref["class"]))
            p = result_pose.pose
            R = rotation((p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w))
            mine = [R[0][0], R[0][1], R[0][2], p.position.x, R[1][0], R[1][1], R[1][2], p.position.y,
                    R[2][0], R[2][1], R[2][2], p.position.z]
            worst = max(abs(a - b) for a, b in zip(mine, ref["pose"][:12]))
            print("%s: class %s, max |pose - grasp orient's| = %.3g" % (where, cls, worst), flush=True)
            if worst > 1e-6:
                fail("%s: pose differs from grasp orient's by %.3g" % (where, worst))
            if result_pose.header.frame_id != "base_link":
                fail("%s: pose in frame '%s', not base_link" % (where, result_pose.header.frame_id))
            if ref.get("ik_status") == "GRASP_OK":
                if joints is None or len(joints.position) != len(ref["q"]):
                    fail("%s: no joints published (grasp orient has %s)" % (where, ref["q"]))
                else:
                    dq = max(abs(a - b) for a, b in zip(joints.position, ref["q"]))
                    print("%s: max |q - grasp orient's| = %.3g, names %s" % (where, dq, list(joints.name)), flush=True)
                    if dq > 1e-6:
                        fail("%s: joints differ from grasp orient's by %.3g" % (where, dq))
                    if list(joints.name) != ["joint_%d" % i for i in range(1, 7)]:
                        fail("%s: joint names %s" % (where, list(joints.name)))

        # 1. The topic path: a point in the base frame (tf carries it to the cloud's frame and
        #    back), as RViz's "Publish Point" sends it.
        marker_sub_wait = time.time() + TIMEOUT
        while len(got.get("markers", [])) == 0 and time.time() < marker_sub_wait:
            pt = PointStamped()
            pt.header.stamp = rospy.Time.now()
            pt.header.frame_id = "base_link"
            pt.point.x, pt.point.y, pt.point.z = pb
            n = len(got.get("result", []))
            sent = time.time()
            point_pub.publish(pt)
            wait_for(lambda: len(got.get("result", [])) > n, "a result on ~result")
            latency = time.time() - sent
            res = got["result"][-1]
            if not res.success:
                fail("topic path: the node says: " + res.error)
                break
            wait_for(lambda: len(got.get("pose", [])) > 0, "a pose on ~pose")
            time.sleep(0.3)
        res = got["result"][-1]
        if res.success:
            compare(got["pose"][-1], got["joints"][-1] if got.get("joints") else None, res.class_name, "topic")
            print("topic path: point → result %.1f ms (node %.2f ms, grasp_orient %.2f ms)" %
                  (latency * 1e3, res.node_s * 1e3, res.total_s * 1e3), flush=True)
            if not got.get("markers"):
                fail("no MarkerArray on ~markers")
            else:
                kinds = sorted(mk.type for mk in got["markers"][-1].markers)
                obj = [mk for mk in got["markers"][-1].markers if mk.type == 8]
                if not obj or len(obj[0].points) != res.kept_points:
                    fail("markers: the object's points marker has %s points, kept_points is %d" %
                         (len(obj[0].points) if obj else None, res.kept_points))
                print("markers: types %s, %d object points" % (kinds, len(obj[0].points) if obj else 0), flush=True)

        # 2. The service, with the point in the camera frame.
        rospy.wait_for_service("/grasp_ros/orient", timeout=TIMEOUT)
        orient = rospy.ServiceProxy("/grasp_ros/orient", Orient)
        pt = PointStamped()
        pt.header.frame_id = "camera_depth_optical_frame"
        pt.point.x, pt.point.y, pt.point.z = POINT_CAMERA
        res = orient(cloud_msg(points), pt).result
        if not res.success:
            fail("service: " + res.error)
        else:
            compare(res.pose, res.joints, res.class_name, "service")

        # 3. Malformed input: a logged error, success false, no crash; the node keeps serving.
        nan_point = PointStamped()
        nan_point.header.frame_id = "base_link"
        nan_point.point.x = float("nan")
        flat = cloud_msg(points, height=1)
        no_z = cloud_msg(points, fields=("x", "y", "w", "rgb"))
        short = cloud_msg(points)
        short.data = short.data[: len(short.data) // 2]
        unknown_frame = PointStamped()
        unknown_frame.header.frame_id = "nowhere"
        cases = [("unorganized", flat, pt, "not organized"), ("no z field", no_z, pt, "no x, y and z"),
                 ("short data", short, pt, "shorter than"), ("NaN point", cloud_msg(points), nan_point, "not finite"),
                 ("unknown frame", cloud_msg(points), unknown_frame, "no transform from 'nowhere'")]
        for name, cloud, point, says in cases:
            try:
                bad = orient(cloud, point).result
            except rospy.ServiceException as e:
                fail("%s: the service failed instead of answering: %s" % (name, e))
                continue
            if bad.success or says not in bad.error:
                fail("%s: success %s, error '%s' (wanted '%s')" % (name, bad.success, bad.error, says))
            else:
                print("%s: refused: %s" % (name, bad.error), flush=True)
        if node.poll() is not None:
            fail("grasp_ros died on malformed input (exit %s)" % node.returncode)
        res = orient(cloud_msg(points), pt).result
        if not res.success:
            fail("after the malformed requests the node no longer serves: " + res.error)
        log = open(work + "/node.log").read()
        if "not organized" not in log:
            fail("the node's log has no error for the unorganized cloud")
        if BENCH:
            bench(BENCH, markers_sub, cloud_pub, point_pub, cloud_msg, points, pb, got, wait_for)
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGINT)
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    os.killpg(p.pid, signal.SIGKILL)
                    p.wait()
        if failures:
            print("node log kept in " + work)
        else:
            shutil.rmtree(work, ignore_errors=True)
    if failures:
        sys.exit("%d check(s) failed" % len(failures))
    print("PASS")


def bench(rounds, markers_sub, cloud_pub, point_pub, cloud_msg, points, pb, got, wait_for):
    import rospy
    import statistics
    from geometry_msgs.msg import PointStamped
    markers_sub.unregister()  # markers cost one more preprocessing pass: time the plain path
    time.sleep(1.0)
    from_point, node_s, orient_s = [], [], []
    for _ in range(rounds):
        msg = cloud_msg(points)
        pt = PointStamped()
        pt.header.frame_id = "base_link"
        pt.point.x, pt.point.y, pt.point.z = pb
        n = len(got.get("pose", []))
        cloud_pub.publish(msg)
        time.sleep(0.2)  # the cloud is in (its transport is inside from_cloud)
        t1 = time.perf_counter()
        point_pub.publish(pt)
        wait_for(lambda: len(got.get("pose", [])) > n, "a pose")
        t2 = time.perf_counter()
        res = got["result"][-1]
        from_point.append(t2 - t1)
        node_s.append(res.node_s)
        orient_s.append(res.total_s)
    med = lambda v: statistics.median(v) * 1e3
    print("bench (%d rounds, 640x480 mug cloud, UR5 IK, no markers): medians: point -> pose %.2f ms; "
          "node (conversion, tf, orient) %.2f ms; grasp_orient alone %.2f ms; ratio node/orient %.2f" %
          (rounds, med(from_point), med(node_s), med(orient_s), med(node_s) / med(orient_s)), flush=True)


if __name__ == "__main__":
    main()
