#!/bin/sh
# `grasp orient --camera camera_rosbag` on data/bags/mug_stereo.bag (the PCL mug cloud with its
# /tf_static camera pose) gives the result of `grasp orient --cloud` on the PCD with the same
# extrinsics; on data/bags/blue_mug_depth.bag (a RealSense capture as a depth Image + CameraInfo)
# the result of camera_files on the capture folder — with the bag's camera pose, and exactly
# without one (the same deprojection); a file that is not a bag, a bag without the topic, and a
# depth topic without its CameraInfo are refused with a reason.
# usage: rosbag_orient_test.sh GRASP_TOOL DATA_DIR SCRATCH
set -u
G=$1; DATA=$2; T=$3
rm -rf "$T" && mkdir -p "$T" || exit 1
PCD="$DATA/clouds/pcl/table_scene_mug_stereo_textured.pcd"
BAG="$DATA/bags/mug_stereo.bag"
P=0.063,0.064,0.755
"$G" simulate --out "$T/ds" --objects coffee_can,mug,drill --views 12 --demo-stride 2 --demo-scale 0.1 >/dev/null 2>&1 &&
  "$G" train --dataset "$T/ds" --out "$T/model.grasp" >/dev/null 2>&1 || { echo "FAIL: making the model"; exit 1; }
"$G" segment --cloud "$PCD" --point "$P" --json >"$T/seg.json" 2>/dev/null || { echo "FAIL: segment"; exit 1; }
/usr/bin/python3 -c "import json,sys; print(json.dumps(json.load(open(sys.argv[1]))['working_from_frame']))" "$T/seg.json" >"$T/ext.json"
"$G" orient --model "$T/model.grasp" --camera camera_rosbag --camera-config "{\"path\": \"$BAG\"}" --point "$P" --frame camera --json >"$T/bag.json" 2>"$T/bag.err" ||
  { echo "FAIL: orient --camera camera_rosbag"; cat "$T/bag.err"; exit 1; }
"$G" orient --model "$T/model.grasp" --cloud "$PCD" --extrinsics "$T/ext.json" --point "$P" --frame camera --json >"$T/pcd.json" 2>/dev/null ||
  { echo "FAIL: orient --cloud"; exit 1; }
/usr/bin/python3 - "$T/bag.json" "$T/pcd.json" <<'PY' || exit 1
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
worst = max(abs(x - y) for x, y in zip(a["pose"], b["pose"]))
print("bag: class %s in the %s frame; PCD: class %s; max |pose difference| = %.3g" % (a["class"], a["frame"], b["class"], worst))
if a["class"] != b["class"] or a["frame"] != "base" or worst > 1e-6:
    sys.exit("FAIL: the bag's result differs from the PCD's")
PY
# The depth bag: base coordinates from its /tf_static, and camera coordinates without them.
DBAG="$DATA/bags/blue_mug_depth.bag"
CAP="$DATA/captures/realsense_tabletop/blue_mug"
DP=0.0156,0.0020,0.4719
"$G" segment --camera camera_files --camera-config "{\"path\": \"$CAP\"}" --point "$DP" --json >"$T/dseg.json" 2>/dev/null || { echo "FAIL: segment the capture"; exit 1; }
/usr/bin/python3 -c "import json,sys; print(json.dumps(json.load(open(sys.argv[1]))['working_from_frame']))" "$T/dseg.json" >"$T/dext.json"
orient() {  # OUT CAMERA CONFIG [more options]
  out=$1; cam=$2; conf=$3; shift 3
  "$G" orient --model "$T/model.grasp" --camera "$cam" --camera-config "$conf" --point "$DP" --frame camera --json "$@" >"$out" 2>"$out.err" ||
    { echo "FAIL: orient --camera $cam $conf"; cat "$out.err"; exit 1; }
}
orient "$T/dbag.json" camera_rosbag "{\"path\": \"$DBAG\"}"
"$G" orient --model "$T/model.grasp" --capture "$CAP" --extrinsics "$T/dext.json" --point "$DP" --frame camera --json >"$T/dcap.json" 2>/dev/null ||
  { echo "FAIL: orient --capture"; exit 1; }
orient "$T/dbag_cam.json" camera_rosbag "{\"path\": \"$DBAG\", \"base_frame\": \"no_such_frame\"}"
orient "$T/dcap_cam.json" camera_files "{\"path\": \"$CAP\"}"
/usr/bin/python3 - "$T/dbag.json" "$T/dcap.json" "$T/dbag_cam.json" "$T/dcap_cam.json" <<'PY' || exit 1
import json, sys
a, b, c, d = (json.load(open(p)) for p in sys.argv[1:5])
base = max(abs(x - y) for x, y in zip(a["pose"], b["pose"]))
camera = max(abs(x - y) for x, y in zip(c["pose"], d["pose"]))
print("depth bag: class %s in the %s frame, capture: class %s; max |pose difference| = %.3g with the pose, "
      "%.3g in camera coordinates" % (a["class"], a["frame"], b["class"], base, camera))
if a["class"] != b["class"] or a["frame"] != "base" or base > 1e-6:
    sys.exit("FAIL: the depth bag's result differs from the capture's")
if c["class"] != d["class"] or camera != 0:
    sys.exit("FAIL: without a camera pose the depth bag's result is not the capture's exactly")
PY
failures=0
"$G" orient --model "$T/model.grasp" --camera camera_rosbag --camera-config "{\"path\": \"$DBAG\", \"info_topic\": \"/nothing\"}" --point "$DP" >"$T/o" 2>"$T/e"
[ $? -eq 1 ] && grep -q "no message on '/nothing'" "$T/e" || { echo "FAIL: a depth topic without its CameraInfo"; cat "$T/e"; failures=$((failures + 1)); }
"$G" orient --model "$T/model.grasp" --camera camera_rosbag --camera-config "{\"path\": \"$DBAG\", \"topic\": \"/camera/aligned_depth_to_color/camera_info\"}" --point "$DP" >"$T/o" 2>"$T/e"
[ $? -eq 1 ] && grep -q "carries sensor_msgs/CameraInfo, not a" "$T/e" || { echo "FAIL: a topic of another type"; cat "$T/e"; failures=$((failures + 1)); }
printf 'not a bag' >"$T/not.bag"
"$G" orient --model "$T/model.grasp" --camera camera_rosbag --camera-config "{\"path\": \"$T/not.bag\"}" --point "$P" >"$T/o" 2>"$T/e"
[ $? -eq 1 ] && grep -q "is not a ROS bag" "$T/e" || { echo "FAIL: a file that is not a bag"; cat "$T/e"; failures=$((failures + 1)); }
"$G" orient --model "$T/model.grasp" --camera camera_rosbag --camera-config "{\"path\": \"$BAG\", \"topic\": \"/nothing\"}" --point "$P" >"$T/o" 2>"$T/e"
[ $? -eq 1 ] && grep -q "no message on '/nothing'" "$T/e" || { echo "FAIL: a bag without the topic"; cat "$T/e"; failures=$((failures + 1)); }
[ $failures -eq 0 ] && echo PASS
exit $failures
