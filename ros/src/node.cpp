// grasp_ros: the ROS 1 node (docs/ros.md). It moves messages and transforms in and out of
// orienter.h, which holds everything that is not ROS.
//
//   subscribes  ~cloud_topic (sensor_msgs/PointCloud2, organized; the latest is kept)
//               ~point_topic (geometry_msgs/PointStamped, e.g. RViz's "Publish Point")
//   serves      ~orient      (grasp_ros/Orient: cloud + point → Result)
//   publishes   ~pose (geometry_msgs/PoseStamped), ~joints (sensor_msgs/JointState),
//               ~result (grasp_ros/Result), ~markers (visualization_msgs/MarkerArray)
//
// Frames come from tf2: the cloud's header.frame_id and the point's are transformed into
// ~base_frame (empty: the cloud's own frame, and the pipeline finds "up" from the table).
// A bad message is logged (ROS_ERROR, and Result.error on ~result or in the service's
// response) and dropped; the node keeps serving. Clouds and requests are received as
// checked_message.h's Checked: their lengths are checked before they are deserialized.
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Geometry>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "grasp_ros/Orient.h"
#include "checked_message.h"
#include "grasp_ros/Result.h"
#include "markers.h"
#include "orienter.h"
#include "ros_messages.h"
#include "tf_lookup.h"

namespace {

using grasp_orienter::OrientError;
using CheckedCloud = grasp_orienter::Checked<sensor_msgs::PointCloud2, grasp_orienter::Wire::kPointCloud2>;
using CheckedRequest = grasp_orienter::Checked<grasp_ros::Orient::Request, grasp_orienter::Wire::kOrientRequest>;

class Node {
 public:
  Node() : nh_(), pnh_("~"), listener_(tf_) {
    grasp_orienter::Options o;
    if (!pnh_.getParam("model", o.model)) throw OrientError("the parameter ~model (a model file) is required");
    int seed = 1;
    pnh_.param("seed", seed, 1);
    o.seed = uint64_t(seed);
    pnh_.param<std::string>("arm", o.arm, "");
    pnh_.param<std::string>("arm_config", o.arm_config, "{}");
    pnh_.param("hand_aperture", o.hand_aperture, 0.0);
    pnh_.param("hand_friction", o.hand_friction, 0.0);
    pnh_.param("min_class_probability", o.min_class_probability, 0.0);
    pnh_.param<std::string>("base_frame", base_frame_, "base_link");
    pnh_.param("tf_timeout", tf_timeout_, 0.5);
    pnh_.param("marker_aperture", marker_aperture_, o.hand_aperture > 0 ? o.hand_aperture : 0.08);
    orienter_ = std::make_unique<grasp_orienter::Orienter>(o);
    if (!pnh_.getParam("joint_names", joint_names_)) {
      joint_names_ = orienter_->joint_names();
    } else if (joint_names_.size() != orienter_->dof()) {
      throw OrientError("~joint_names has " + std::to_string(joint_names_.size()) + " names; the arm has " +
                        std::to_string(orienter_->dof()) + " joints");
    }
    std::string cloud_topic, point_topic;
    pnh_.param<std::string>("cloud_topic", cloud_topic, "/camera/depth_registered/points");
    pnh_.param<std::string>("point_topic", point_topic, "/clicked_point");
    pose_pub_ = pnh_.advertise<geometry_msgs::PoseStamped>("pose", 5);
    joints_pub_ = pnh_.advertise<sensor_msgs::JointState>("joints", 5);
    result_pub_ = pnh_.advertise<grasp_ros::Result>("result", 5);
    markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 2);
    // TCP_NODELAY: without it Nagle's algorithm and delayed ACKs hold a small message ~40 ms.
    cloud_sub_ = nh_.subscribe(cloud_topic, 2, &Node::on_cloud, this, ros::TransportHints().tcpNoDelay());
    point_sub_ = nh_.subscribe(point_topic, 10, &Node::on_point, this, ros::TransportHints().tcpNoDelay());
    service_ = pnh_.advertiseService("orient", &Node::on_service, this);
    ROS_INFO("grasp_ros: model %s, clouds on %s, points on %s, base frame '%s'%s", o.model.c_str(),
             cloud_topic.c_str(), point_topic.c_str(), base_frame_.c_str(),
             o.arm.empty() ? "" : (", arm " + o.arm).c_str());
  }

 private:
  void on_cloud(const boost::shared_ptr<const CheckedCloud>& cloud) {
    latest_ = sensor_msgs::PointCloud2::ConstPtr(cloud, &cloud->message);  // shares the message's ownership
  }

  void on_point(const geometry_msgs::PointStamped::ConstPtr& point) {
    if (!latest_) {
      ROS_WARN("grasp_ros: a grasp point arrived before any cloud; dropped");
      return;
    }
    const grasp_ros::Result r = run(*latest_, *point);
    publish(r);
  }

  bool on_service(CheckedRequest& req, grasp_ros::Orient::Response& res) {
    res.result = run(req.message.cloud, req.message.point);
    publish(res.result);
    return true;  // failures are in result.success / result.error: the caller sees why
  }

  Eigen::Matrix4d lookup(const std::string& target, const std::string& source) const {
    return grasp_orienter::lookup(tf_, target, source, ros::Time(0), tf_timeout_);
  }

  grasp_ros::Result run(const sensor_msgs::PointCloud2& cloud, const geometry_msgs::PointStamped& point) {
    const auto start = std::chrono::steady_clock::now();
    grasp_ros::Result out;
    out.header.stamp = cloud.header.stamp;
    const std::string target = base_frame_.empty() ? cloud.header.frame_id : base_frame_;
    out.header.frame_id = target;
    try {
      const Eigen::Matrix4d to_target = lookup(target, cloud.header.frame_id);
      const grasp_orienter::Frame frame = grasp_orienter::convert(grasp_orienter::cloud_view(cloud), to_target, !base_frame_.empty());
      const Eigen::Matrix4d point_to_target = lookup(target, point.header.frame_id);
      const Eigen::Vector3d p =
          (point_to_target * Eigen::Vector4d(point.point.x, point.point.y, point.point.z, 1)).head<3>();
      const bool want_points = markers_pub_.getNumSubscribers() > 0;
      const grasp_orienter::Result r = orienter_->orient(frame, p, want_points);
      fill(r, out);
      if (want_points) markers(out.header, out.pose.pose, r.object_points);
    } catch (const std::exception& e) {
      out.success = false;
      out.error = e.what();
      ROS_ERROR("grasp_ros: %s", e.what());
    }
    out.node_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  }

  // The result message of r; out.header is set (the stamp and frame of every part).
  void fill(const grasp_orienter::Result& r, grasp_ros::Result& out) {
    const std_msgs::Header& header = out.header;
    const grasp_orient_result& g = r.r;
    out.success = true;
    out.class_name = r.class_name;
    out.class_id = g.class_id;
    out.class_probability = g.class_probability;
    out.confidence = g.confidence;
    out.alpha_g = g.alpha_g;
    out.pose.header = header;
    Eigen::Matrix3d rot;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) rot(i, j) = g.pose[4 * i + j];
    const Eigen::Quaterniond q(rot);
    out.pose.pose.position.x = g.pose[3];
    out.pose.pose.position.y = g.pose[7];
    out.pose.pose.position.z = g.pose[11];
    out.pose.pose.orientation.x = q.x();
    out.pose.pose.orientation.y = q.y();
    out.pose.pose.orientation.z = q.z();
    out.pose.pose.orientation.w = q.w();
    out.object_mean.x = g.object_mean[0];
    out.object_mean.y = g.object_mean[1];
    out.object_mean.z = g.object_mean[2];
    if (orienter_->dof() > 0) {
      out.ik_status = grasp_status_name(g.ik_status);
      out.joints.header = header;
      if (g.ik_status == GRASP_OK) {
        out.joints.name = joint_names_;
        out.joints.position.assign(g.q, g.q + g.dof);
      }
    }
    out.kept_points = g.kept_points;
    out.preprocess_s = g.ns_preprocess * 1e-9;
    out.classify_s = g.ns_classify * 1e-9;
    out.rotation_s = g.ns_rotation * 1e-9;
    out.approach_s = g.ns_approach * 1e-9;
    out.ik_s = g.ns_ik * 1e-9;
    out.total_s = g.ns_total * 1e-9;
  }

  void publish(const grasp_ros::Result& r) {
    result_pub_.publish(r);
    if (!r.success) return;
    pose_pub_.publish(r.pose);
    if (!r.joints.position.empty()) joints_pub_.publish(r.joints);
  }

  // The hand at the pose (palm and two fingers, opened to marker_aperture), the approach arrow
  // (along the tool's z, ending at the pose) and the isolated object's points.
  void markers(const std_msgs::Header& header, const geometry_msgs::Pose& pose,
               const std::vector<Eigen::Vector3f>& object_points) {
    visualization_msgs::MarkerArray array;
    array.markers = grasp_markers::hand(header, "grasp", 0, pose, marker_aperture_);
    const Eigen::Quaterniond q(pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z);
    const Eigen::Vector3d p(pose.position.x, pose.position.y, pose.position.z);
    visualization_msgs::Marker arrow = grasp_markers::marker(header, "grasp", 3, visualization_msgs::Marker::ARROW);
    const Eigen::Vector3d from = p - q * Eigen::Vector3d(0, 0, 0.15);
    geometry_msgs::Point a, b;
    a.x = from.x(), a.y = from.y(), a.z = from.z();
    b.x = p.x(), b.y = p.y(), b.z = p.z();
    arrow.points = {a, b};
    arrow.scale.x = 0.008;
    arrow.scale.y = 0.016;
    arrow.scale.z = 0.02;
    arrow.color.r = 1;
    array.markers.push_back(arrow);
    array.markers.push_back(grasp_markers::points(header, "grasp", 4, object_points));
    markers_pub_.publish(array);
  }

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  std::unique_ptr<grasp_orienter::Orienter> orienter_;
  std::vector<std::string> joint_names_;
  std::string base_frame_;
  double tf_timeout_ = 0.5;
  double marker_aperture_ = 0.08;
  sensor_msgs::PointCloud2::ConstPtr latest_;
  ros::Publisher pose_pub_, joints_pub_, result_pub_, markers_pub_;
  ros::Subscriber cloud_sub_, point_sub_;
  ros::ServiceServer service_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "grasp_ros");
  // Started before the node: a node whose constructor throws destroys its own handles, and the
  // last handle's end shuts ROS (and its logging) down before the message below is written.
  ros::NodeHandle started;
  try {
    Node node;
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("grasp_ros: %s", e.what());
    return 1;
  }
  return 0;
}
