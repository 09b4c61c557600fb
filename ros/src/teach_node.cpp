// grasp_ros_teach: a person teaches grasp on a ROS robot (docs/ros.md, "Teaching"). With the
// arm in its own gravity-compensation / freedrive mode, the person shows each view of the
// object to the camera and moves the hand to grasps of it; this node records them into a
// dataset folder (teacher.h: every step on disk when its service returns, the folder locked for
// the node's life) that `grasp train --dataset` reads.
//
//   subscribes  ~cloud_topic (sensor_msgs/PointCloud2, organized; the latest is kept)
//               ~joint_states_topic (sensor_msgs/JointState; with ~arm: poses through its FK)
//   serves      ~capture (grasp_ros/TeachCapture: class_name, alpha → a view of the latest cloud)
//               ~record  (grasp_ros/TeachCommand: a demonstration, the tool pose now)
//               ~undo, ~save, ~list (grasp_ros/TeachCommand)
//   publishes   ~progress (grasp_ros/TeachStatus, latched, after every step)
//               ~markers (visualization_msgs/MarkerArray, latched: the current view's points and
//                         a hand at each of its recorded poses)
//
// The tool pose comes from tf (base_frame → tool_frame) or, with ~arm, from the latest joint
// state through the arm driver's FK; either way times ~tool_offset (the user's flange-to-
// gripper transform, x y z qx qy qz qw). A refused request (no cloud yet, no transform, a bad
// name) is logged, returned with success false and its reason, and changes nothing.
#include <geometry_msgs/Pose.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "checked_message.h"
#include "grasp_ros/TeachCapture.h"
#include "grasp_ros/TeachCommand.h"
#include "grasp_ros/TeachStatus.h"
#include "markers.h"
#include "orienter.h"
#include "ros_messages.h"
#include "teacher.h"
#include "tf_lookup.h"

namespace {

using grasp_orienter::OrientError;
using CheckedCloud = grasp_orienter::Checked<sensor_msgs::PointCloud2, grasp_orienter::Wire::kPointCloud2>;

class TeachNode {
 public:
  TeachNode() : nh_(), pnh_("~"), listener_(tf_) {
    grasp_orienter::TeachOptions o;
    if (!pnh_.getParam("dataset", o.dataset)) throw OrientError("the parameter ~dataset (a dataset folder) is required");
    pnh_.param<std::string>("arm", o.arm, "");
    pnh_.param<std::string>("arm_config", o.arm_config, "{}");
    pnh_.param("tool_offset", o.tool_offset, o.tool_offset);
    pnh_.param<std::string>("base_frame", base_frame_, "base_link");
    if (base_frame_.empty()) throw OrientError("~base_frame must name the robot's base frame (z up): views are kept in it");
    pnh_.param<std::string>("tool_frame", tool_frame_, "tool0");
    pnh_.param("tf_timeout", tf_timeout_, 0.5);
    pnh_.param("marker_aperture", marker_aperture_, 0.08);
    pnh_.param("marker_stride", marker_stride_, 4);
    teacher_ = std::make_unique<grasp_orienter::Teacher>(o);
    std::string cloud_topic, joints_topic;
    pnh_.param<std::string>("cloud_topic", cloud_topic, "/camera/depth_registered/points");
    pnh_.param<std::string>("joint_states_topic", joints_topic, "/joint_states");
    progress_pub_ = pnh_.advertise<grasp_ros::TeachStatus>("progress", 5, true);
    markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 2, true);
    cloud_sub_ = nh_.subscribe(cloud_topic, 2, &TeachNode::on_cloud, this, ros::TransportHints().tcpNoDelay());
    if (teacher_->uses_arm())
      joints_sub_ = nh_.subscribe(joints_topic, 10, &TeachNode::on_joints, this, ros::TransportHints().tcpNoDelay());
    capture_srv_ = pnh_.advertiseService("capture", &TeachNode::on_capture, this);
    record_srv_ = pnh_.advertiseService<grasp_ros::TeachCommand::Request, grasp_ros::TeachCommand::Response>(
        "record", [this](auto&, auto& res) { return step("recorded", res, [this](grasp_ros::TeachStatus& s) { record(s); }); });
    undo_srv_ = pnh_.advertiseService<grasp_ros::TeachCommand::Request, grasp_ros::TeachCommand::Response>(
        "undo", [this](auto&, auto& res) { return step("", res, [this](grasp_ros::TeachStatus& s) { undo(s); }); });
    save_srv_ = pnh_.advertiseService<grasp_ros::TeachCommand::Request, grasp_ros::TeachCommand::Response>(
        "save", [this](auto&, auto& res) { return step("saved", res, [this](grasp_ros::TeachStatus&) { teacher_->verify_on_disk(); }); });
    list_srv_ = pnh_.advertiseService<grasp_ros::TeachCommand::Request, grasp_ros::TeachCommand::Response>(
        "list", [this](auto&, auto& res) { return step("listed", res, [](grasp_ros::TeachStatus&) {}); });
    grasp_ros::TeachStatus started = status("started");
    progress_pub_.publish(started);
    draw();
    ROS_INFO("grasp_ros_teach: teaching into %s (%u views, %u demonstrations there); clouds on %s; tool pose from %s",
             o.dataset.c_str(), started.views, started.demonstrations, cloud_topic.c_str(),
             teacher_->uses_arm() ? ("joint states on " + joints_topic + " through " + o.arm + "'s FK").c_str()
                                  : ("tf " + base_frame_ + " -> " + tool_frame_).c_str());
  }

 private:
  void on_cloud(const boost::shared_ptr<const CheckedCloud>& cloud) {
    latest_cloud_ = sensor_msgs::PointCloud2::ConstPtr(cloud, &cloud->message);
  }
  void on_joints(const sensor_msgs::JointState::ConstPtr& joints) { latest_joints_ = joints; }

  // The session as a status message (success, no error).
  grasp_ros::TeachStatus status(const std::string& event) const {
    grasp_ros::TeachStatus s;
    s.header.stamp = ros::Time::now();
    s.header.frame_id = base_frame_;
    s.success = true;
    s.event = event;
    s.dataset = teacher_->dataset();
    const std::vector<grasp_orienter::TaughtView> views = teacher_->views();
    s.views = uint32_t(views.size());
    s.demonstrations = teacher_->demonstrations();
    s.current_view = teacher_->current_view();
    if (!views.empty()) {
      s.current_class = views.back().class_name;
      s.current_alpha = views.back().alpha;
    }
    for (const grasp_orienter::TaughtView& v : views) {
      s.view_classes.push_back(v.class_name);
      s.view_alphas.push_back(v.alpha);
      s.view_demonstrations.push_back(v.demonstrations);
    }
    s.pose.orientation.w = 1;
    return s;
  }

  // Runs one step: its status (with what `run` adds) as the response and on ~progress; a
  // refusal as success false with the reason, logged.
  template <class Response>
  bool step(const std::string& event, Response& res, const std::function<void(grasp_ros::TeachStatus&)>& run) {
    grasp_ros::TeachStatus extra;
    extra.event = event;
    extra.pose.orientation.w = 1;
    try {
      run(extra);
      grasp_ros::TeachStatus s = status(extra.event);
      s.pose = extra.pose;
      res.status = s;
    } catch (const std::exception& e) {
      ROS_ERROR("grasp_ros_teach: %s", e.what());
      res.status = status("refused");
      res.status.success = false;
      res.status.error = e.what();
    }
    progress_pub_.publish(res.status);
    if (res.status.success && res.status.event != "listed" && res.status.event != "saved") draw();
    return true;  // a refusal is in status.success / status.error: the caller sees why
  }

  bool on_capture(grasp_ros::TeachCapture::Request& req, grasp_ros::TeachCapture::Response& res) {
    return step("captured", res, [&](grasp_ros::TeachStatus&) {
      if (!latest_cloud_) throw OrientError("no cloud has arrived yet: nothing to capture");
      const sensor_msgs::PointCloud2& cloud = *latest_cloud_;
      const Eigen::Matrix4d to_base = lookup(base_frame_, cloud.header.frame_id, cloud.header.stamp);
      teacher_->capture(req.class_name, req.alpha, grasp_orienter::convert(grasp_orienter::cloud_view(cloud), to_base, true));
    });
  }

  void record(grasp_ros::TeachStatus& s) {
    Eigen::Matrix4d read;
    if (teacher_->uses_arm()) {
      if (!latest_joints_) throw OrientError("no joint state has arrived yet: the tool's pose is not known");
      read = teacher_->forward_kinematics(latest_joints_->name, latest_joints_->position);
    } else {
      read = lookup(base_frame_, tool_frame_, ros::Time(0));
    }
    s.pose = grasp_markers::pose_of(teacher_->record(read));
  }

  void undo(grasp_ros::TeachStatus& s) {
    const uint32_t undid = teacher_->undo();
    s.event = undid == GRASP_TEACH_UNDID_DEMONSTRATION ? "undid_demonstration"
              : undid == GRASP_TEACH_UNDID_VIEW        ? "undid_view"
                                                       : "nothing_to_undo";
  }

  Eigen::Matrix4d lookup(const std::string& target, const std::string& source, const ros::Time& when) const {
    return grasp_orienter::lookup(tf_, target, source, when, tf_timeout_);
  }

  // The current view's points and a hand at each of its demonstrations (the previous drawing
  // deleted first).
  void draw() {
    std_msgs::Header header;
    header.stamp = ros::Time::now();
    header.frame_id = base_frame_;
    visualization_msgs::MarkerArray array;
    visualization_msgs::Marker clear = grasp_markers::marker(header, "grasp_teach", 0, visualization_msgs::Marker::POINTS);
    clear.action = visualization_msgs::Marker::DELETEALL;
    array.markers.push_back(clear);
    try {
      array.markers.push_back(
          grasp_markers::points(header, "grasp_teach", 0, teacher_->current_points(uint32_t(std::max(1, marker_stride_)))));
      int id = 1;
      for (const Eigen::Matrix4d& pose : teacher_->current_poses()) {
        for (visualization_msgs::Marker& m : grasp_markers::hand(header, "grasp_teach", id, grasp_markers::pose_of(pose), marker_aperture_))
          array.markers.push_back(m);
        id += 3;
      }
    } catch (const std::exception& e) {
      ROS_ERROR("grasp_ros_teach: drawing the view: %s", e.what());
    }
    markers_pub_.publish(array);
  }

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  std::unique_ptr<grasp_orienter::Teacher> teacher_;
  std::string base_frame_, tool_frame_;
  double tf_timeout_ = 0.5, marker_aperture_ = 0.08;
  int marker_stride_ = 4;
  sensor_msgs::PointCloud2::ConstPtr latest_cloud_;
  sensor_msgs::JointState::ConstPtr latest_joints_;
  ros::Publisher progress_pub_, markers_pub_;
  ros::Subscriber cloud_sub_, joints_sub_;
  ros::ServiceServer capture_srv_, record_srv_, undo_srv_, save_srv_, list_srv_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "grasp_ros_teach");
  // Started before the node: a node whose constructor throws destroys its own handles, and the
  // last handle's end shuts ROS (and its logging) down before the message below is written.
  ros::NodeHandle started;
  try {
    TeachNode node;
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("grasp_ros_teach: %s", e.what());
    return 1;
  }
  return 0;
}
