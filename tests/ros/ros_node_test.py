#!/usr/bin/python3
"""grasp_ros against a real roscore: the node started on a free loopback port, the real PCL
stereo mug cloud (data/bags/mug_stereo.bag: the PCD's points as a PointCloud2, and the camera's
pose on /tf_static) published from rospy, a grasp point sent as RViz's "Publish Point" does, and
the published pose and joints (the node's arm: the UR5 as URDF) compared with `grasp orient` on
the same cloud with the UR5 as DH (same class, pose and joints within 1e-6, joint names the
URDF's); the Orient service the same way; malformed clouds and points get a logged error
and no crash, and the node keeps serving.

usage: ros_node_test.py GRASP_TOOL GRASP_ROS_NODE GEN_PY_DIR DATA_DIR PLUGIN_DIR
                       [--bench N | --launch PACKAGE_PATH]

--bench N: after the checks, the latency benchmark (bench/README.md): N rounds of a cloud
published and then a grasp point, timed from the point's publish to the pose's arrival, beside
the node's own time and grasp_orient's (Result.node_s, total_s); medians.
--launch PACKAGE_PATH: the same checks with everything started by the shipped launch file
(`roslaunch grasp_ros grasp_ros.launch`, grasp_ros found on ROS_PACKAGE_PATH=PACKAGE_PATH, its
master on the free port): its YAML, and its static_transform_publisher carrying the bag's camera
pose instead of the test's.
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import time

from ros_test_support import TIMEOUT, fail, finish, free_port, ros_env, rotation, run, start_roscore, stop, wait_for_master
import xml.etree.ElementTree as ElementTree

TOOL, NODE, GEN_PY, DATA, PLUGINS = sys.argv[1:6]
BENCH = int(sys.argv[7]) if len(sys.argv) > 7 and sys.argv[6] == "--bench" else 0
LAUNCH = sys.argv[7] if len(sys.argv) > 7 and sys.argv[6] == "--launch" else ""
sys.path.insert(0, GEN_PY)

PCD = os.path.join(DATA, "clouds/pcl/table_scene_mug_stereo_textured.pcd")
BAG = os.path.join(DATA, "bags/mug_stereo.bag")  # the PCD's points, and the camera's pose
URDF = os.path.join(DATA, "arms/urdf/ur5.urdf")
POINT_CAMERA = (0.063, 0.064, 0.755)  # on the mug, camera frame (as tests/tools/cli_test.sh)
def main():
    work = tempfile.mkdtemp(prefix="grasp-ros-test-")
    port = free_port()
    env = ros_env(work, port, PLUGINS)
    procs = []
    try:
        # A model (three simulated objects, small); the bag's cloud and camera pose, and the matrix
        # the node rebuilds from that pose (the reference run gets the same matrix).
        run(TOOL, "simulate", "--out", work + "/ds", "--objects", "coffee_can,mug,drill", "--views", "12",
            "--demo-stride", "2", "--demo-scale", "0.1")
        model = work + "/model.grasp"
        run(TOOL, "train", "--dataset", work + "/ds", "--out", model)
        import rosbag
        from sensor_msgs.msg import PointCloud2
        from tf2_msgs.msg import TFMessage
        with rosbag.Bag(BAG) as bag:
            raw = {topic: data for topic, data, _ in bag.read_messages(raw=True)}
        cloud = PointCloud2().deserialize(raw["/camera/depth_registered/points"][1])
        tf = TFMessage().deserialize(raw["/tf_static"][1]).transforms[0]
        rot = tf.transform.rotation
        q = (rot.x, rot.y, rot.z, rot.w)
        r = rotation(q)
        t = (tf.transform.translation.x, tf.transform.translation.y, tf.transform.translation.z)
        extrinsics = [r[0][0], r[0][1], r[0][2], t[0], r[1][0], r[1][1], r[1][2], t[1],
                      r[2][0], r[2][1], r[2][2], t[2], 0.0, 0.0, 0.0, 1.0]
        with open(work + "/extrinsics.json", "w") as f:
            json.dump(extrinsics, f)
        pb = [sum(extrinsics[4 * i + k] * POINT_CAMERA[k] for k in range(3)) + extrinsics[4 * i + 3] for i in range(3)]
        # The node's arm is the UR5 as URDF; the reference's the UR5 as DH (arm_dh's preset):
        # the same pose and joints say the URDF arm plans and solves as the DH one. Both start
        # from one home pose (a URDF has none of its own; IK is seeded by the start joints).
        home = [0, -math.pi / 2, math.pi / 2, -math.pi / 2, -math.pi / 2, 0]
        arm_config = json.dumps({"urdf": URDF, "initial_joints": home})
        ref = json.loads(run(TOOL, "orient", "--model", model, "--cloud", PCD, "--extrinsics", work + "/extrinsics.json",
                             "--point", "%.17g,%.17g,%.17g" % tuple(pb), "--frame", "base", "--arm", "arm_dh",
                             "--arm-config", json.dumps({"preset": "ur5", "initial_joints": home}), "--json"))

        node_log = open(work + "/node.log", "w")
        if LAUNCH:
            # roslaunch starts the master on the free port, the launch file's two nodes, and
            # loads its YAML; the model, the camera pose and the arm are given as its arguments.
            env["ROS_PACKAGE_PATH"] = LAUNCH
            pose = "%r %r %r %r %r %r %r" % (tf.transform.translation.x, tf.transform.translation.y,
                                              tf.transform.translation.z, *q)
            procs.append(subprocess.Popen(
                ["roslaunch", "-p", str(port), "grasp_ros", "grasp_ros.launch", "model:=" + model,
                 "camera_pose:=" + pose, "camera_frame:=" + tf.child_frame_id, "base_frame:=" + tf.header.frame_id,
                 "arm_config:=" + arm_config], env=env, stdout=node_log, stderr=subprocess.STDOUT,
                start_new_session=True))
        else:
            # roscore on the free port (its own ROS_HOME and log folder).
            procs.append(start_roscore(port, env))
        wait_for_master()

        import copy
        import rospy
        import tf2_ros
        from geometry_msgs.msg import PointStamped, PoseStamped
        from sensor_msgs.msg import JointState
        from visualization_msgs.msg import MarkerArray
        from grasp_ros.msg import Result
        from grasp_ros.srv import Orient

        if not LAUNCH:
            rospy.set_param("/grasp_ros/model", model)
            rospy.set_param("/grasp_ros/base_frame", "base_link")
            rospy.set_param("/grasp_ros/arm", "arm_urdf")
            rospy.set_param("/grasp_ros/arm_config", arm_config)
            procs.append(subprocess.Popen([NODE], env=env, stdout=node_log, stderr=subprocess.STDOUT,
                                          start_new_session=True))

        node = procs[-1]  # the node's process, or roslaunch's, which runs it
        rospy.init_node("grasp_ros_test", anonymous=True, disable_signals=True)
        if not LAUNCH:
            static = tf2_ros.StaticTransformBroadcaster()
            tf.header.stamp = rospy.Time.now()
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

        # The bag's cloud, restamped, and variants of it (changes: attributes to replace).
        def cloud_msg(**changes):
            msg = copy.copy(cloud)
            msg.header = copy.copy(cloud.header)
            msg.header.stamp = rospy.Time.now()
            for key, value in changes.items():
                setattr(msg, key, value)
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

        wait_for(lambda: cloud_pub.get_num_connections() > 0 and point_pub.get_num_connections() > 0,
                 "the node's subscriptions")
        cloud_pub.publish(cloud_msg())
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
            if ref.get("ik_status") != "GRASP_OK":
                fail("%s: grasp orient found no joints (%s): nothing to compare them with" % (where, ref.get("ik_status")))
            else:
                if joints is None or len(joints.position) != len(ref["q"]):
                    fail("%s: no joints published (grasp orient has %s)" % (where, ref["q"]))
                else:
                    dq = max(abs(a - b) for a, b in zip(joints.position, ref["q"]))
                    print("%s: max |q - grasp orient's| = %.3g, names %s" % (where, dq, list(joints.name)), flush=True)
                    if dq > 1e-6:
                        fail("%s: joints differ from grasp orient's by %.3g" % (where, dq))
                    # The arm driver's names: the URDF's moving joints, in chain order.
                    urdf_names = [j.get("name") for j in ElementTree.parse(URDF).getroot().findall("joint")
                                  if j.get("type") != "fixed"]
                    if list(joints.name) != urdf_names:
                        fail("%s: joint names %s, the URDF's are %s" % (where, list(joints.name), urdf_names))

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
        res = orient(cloud_msg(), pt).result
        if not res.success:
            fail("service: " + res.error)
        else:
            compare(res.pose, res.joints, res.class_name, "service")

        # 3. Malformed input: a logged error, success false, no crash; the node keeps serving.
        nan_point = PointStamped()
        nan_point.header.frame_id = "base_link"
        nan_point.point.x = float("nan")
        flat = cloud_msg(height=1, width=cloud.width * cloud.height, row_step=cloud.row_step * cloud.height)
        no_z = cloud_msg(fields=[copy.copy(f) for f in cloud.fields])
        no_z.fields[2].name = "w"
        short = cloud_msg(data=cloud.data[: len(cloud.data) // 2])
        unknown_frame = PointStamped()
        unknown_frame.header.frame_id = "nowhere"
        cases = [("unorganized", flat, pt, "not organized"), ("no z field", no_z, pt, "no x, y and z"),
                 ("short data", short, pt, "shorter than"), ("NaN point", cloud_msg(), nan_point, "not finite"),
                 ("unknown frame", cloud_msg(), unknown_frame, "no transform from 'nowhere'")]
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
        res = orient(cloud_msg(), pt).result
        if not res.success:
            fail("after the malformed requests the node no longer serves: " + res.error)
        log = open(work + "/node.log").read()
        if "not organized" not in log:
            fail("the node's log has no error for the unorganized cloud")

        # 4. A cloud whose data claims 1.5 GB in a message of a few hundred bytes: roscpp sized the
        #    vector from the claim (the node reached 1.5 GB); the node refuses it from its lengths.
        import io
        class ClaimingCloud(PointCloud2):
            """Serializes as the bytes given: a PointCloud2 on the wire, whatever they say."""
            __slots__ = ["raw"]
            def serialize(self, buff):
                buff.write(self.raw)
        small = cloud_msg(height=2, width=2, row_step=2 * cloud.point_step,
                          data=bytes(4 * cloud.point_step))
        buff = io.BytesIO()
        small.serialize(buff)
        raw = bytearray(buff.getvalue())
        at = len(raw) - 1 - len(small.data) - 4  # the data's length field, before is_dense
        raw[at:at + 4] = (1500000000).to_bytes(4, "little")
        claiming = ClaimingCloud()
        claiming.header = small.header
        claiming.raw = bytes(raw)
        def peak_kb():
            with open("/proc/%d/status" % node.pid) as f:
                return int(next(line.split()[1] for line in f if line.startswith("VmHWM:")))
        before = peak_kb()
        cloud_pub.publish(claiming)
        deadline = time.time() + TIMEOUT
        while "claims 1500000000 bytes" not in open(work + "/node.log").read() and time.time() < deadline:
            time.sleep(0.05)
        after = peak_kb()
        print("a %d-byte cloud claiming 1.5 GB: node peak %d -> %d MB" % (len(raw), before // 1024, after // 1024),
              flush=True)
        if "claims 1500000000 bytes" not in open(work + "/node.log").read():
            fail("the node's log does not refuse the cloud that claims 1.5 GB")
        if not LAUNCH and after - before > 100 * 1024:  # the node itself (roslaunch's pid in --launch)
            fail("the node's peak memory grew by %d MB on a %d-byte message" % ((after - before) // 1024, len(raw)))
        res = orient(cloud_msg(), pt).result
        if node.poll() is not None or not res.success:
            fail("after the cloud that claims 1.5 GB the node no longer serves: %s" % res.error)
        cloud_pub.publish(cloud_msg())
        if BENCH:
            bench(BENCH, markers_sub, cloud_pub, point_pub, cloud_msg, pb, got, wait_for)
    finally:
        stop(procs)
    finish(work)


def bench(rounds, markers_sub, cloud_pub, point_pub, cloud_msg, pb, got, wait_for):
    import rospy
    import statistics
    from geometry_msgs.msg import PointStamped
    markers_sub.unregister()  # markers cost one more preprocessing pass: time the plain path
    time.sleep(1.0)
    from_point, node_s, orient_s = [], [], []
    for _ in range(rounds):
        msg = cloud_msg()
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
