"""What the ROS tests (ros_node_test.py, ros_teach_test.py) share: checks that record a failure
and go on, commands that must succeed, a ROS environment of its own on a free loopback port,
roscore's start, the processes' stop, and quaternion arithmetic as Eigen does it."""
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import time

TIMEOUT = 30.0
failures = []


def fail(message):
    print("FAIL: " + message, flush=True)
    failures.append(message)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run(*args, timeout=300):
    """A command's stdout; the test stops with its stderr when it fails."""
    r = subprocess.run(args, capture_output=True, text=True, timeout=timeout)
    if r.returncode != 0:
        sys.exit("command failed: %s\n%s" % (" ".join(args), r.stderr))
    return r.stdout


def ros_env(work, port, plugins):
    """The environment of a test's ROS processes (its master on 127.0.0.1:port, its own ROS_HOME
    and log folder under `work`, grasp's plugins), also set in this process."""
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_IP="127.0.0.1",
               ROS_HOME=os.path.join(work, "ros_home"), ROS_LOG_DIR=os.path.join(work, "log"),
               GRASP_PLUGIN_PATH=plugins)
    os.environ.update(env)
    return env


def start_roscore(port, env):
    """roscore on `port`, in a session of its own (stop() ends it)."""
    return subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)


def wait_for_master():
    import rosgraph
    deadline = time.time() + TIMEOUT
    while not rosgraph.is_master_online():
        if time.time() > deadline:
            sys.exit("roscore did not start within %g s" % TIMEOUT)
        time.sleep(0.2)


def stop(procs):
    """SIGINT to each process's session, last started first; SIGKILL after 10 s."""
    for p in reversed(procs):
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGINT)
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()


def finish(work):
    """The verdict: `work` kept (and named) when a check failed, else removed."""
    if failures:
        print("logs kept in " + work)
        sys.exit("%d check(s) failed" % len(failures))
    shutil.rmtree(work, ignore_errors=True)
    print("PASS")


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
