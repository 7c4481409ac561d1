// poiplan_node: a ROS 1 node around the receding-horizon loop of `poiplan fly` (docs/ros.md).
//
// It maps from a depth camera (sensor_msgs/Image 16UC1 or 32FC1 with its CameraInfo) or a
// point cloud (sensor_msgs/PointCloud2), follows the vehicle's odometry (nav_msgs/Odometry),
// plans to a goal (geometry_msgs/PoseStamped, RViz's 2D Nav Goal) with the configuration's
// map, searcher and optimizer, and replans after every frame by the rules of RecedingHorizon
// (the code `poiplan fly` runs). It publishes the trajectory (trajectory_msgs/
// MultiDOFJointTrajectory), a setpoint stream for a tracking controller (one-point
// MultiDOFJointTrajectory: position, velocity, acceleration, as RotorS' command/trajectory),
// nav_msgs/Path, RViz markers and a diagnostic_msgs/DiagnosticArray status.
//
// Yaw (issue 22): the setpoint's heading is a poiplan::YawReference (poiplan/yaw_reference.hpp), rate- and acceleration-limited
// (fly.max_yaw_rate, fly.max_yaw_acc) toward the reference velocity, reset to the vehicle's
// heading when a goal starts from rest; its rate goes out as the setpoint's angular velocity.
// Frames (issue 22): a sensor message is used only when its frame is ~frame_id or TF places it
// (or, with ~use_tf false, by the explicit odometry fallback); anything else is refused,
// counted in the status and warned about with the parameter that fixes it. Odometry in another
// frame goes through TF or is dropped.
//
// The configuration is a poiplan YAML file (the CLI's schema and errors); ROS parameters name
// it (~config) and its --set overrides (~overrides), plus topics, frames and rates.
//
// Hostile topics (issue 26): every message is checked (msg_convert.hpp) before it is used; a
// malformed one (a PointCloud2 whose layout disagrees with its data, a depth image whose step is
// below its width, CameraInfo with a zero focal length, NaN odometry or goal) is dropped,
// counted in the status (dropped_messages, last_drop) and warned about at most every 5 s per
// topic and field, naming both. The node keeps flying on what it has. When frames stop for
// ~frame_timeout (1 s) during a flight it brakes to a hover (status hover_no_frames) and
// replans when they come back. A goal that is not finite, outside the map or in a known
// obstacle is refused in the status (goal_refused, goal_outside_map, goal_in_obstacle).
//
// Time: the loop's clock is ROS time in seconds since the node started (use_sim_time works).
// When ROS time jumps back (a bag that loops) the clock is rebased so that the loop's time
// goes on from where it was: its timers restart instead of every one firing (no replan storm);
// the jump is counted in the status (clock_jumps).
// Threads: one spinner thread runs every callback; tf2's listener has its own.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/image_encodings.h>
#include <std_msgs/Header.h>
#include <tf2_ros/transform_listener.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "msg_convert.hpp"
#include "poiplan/assembly.hpp"
#include "poiplan/config.hpp"
#include "poiplan/deadline.hpp"
#include "poiplan/depth_image.hpp"
#include "poiplan/error.hpp"
#include "poiplan/experiments/fly_job.hpp"
#include "poiplan/experiments/sections.hpp"
#include "poiplan/param_table.hpp"
#include "poiplan/plugin_registry.hpp"
#include "poiplan/sim/flight.hpp"
#include "poiplan/receding_horizon.hpp"
#include "poiplan/yaw_reference.hpp"
#include "poiplan/sim/scene.hpp"

namespace {

using poiplan::State;
using poiplan::Vec3;

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;

/// R_C_S: the sensor frame S of map.hpp (x forward, y left, z up) in a camera's optical frame C
/// (z forward, x right, y down; REP 103).
Eigen::Matrix3d opticalFromSensor() {
  Eigen::Matrix3d R;
  R << 0, -1, 0,  //
      0, 0, -1,   //
      1, 0, 0;
  return R;
}

Eigen::Isometry3d toIsometry(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Vec3(t.translation.x, t.translation.y, t.translation.z);
  T.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return T;
}

geometry_msgs::Vector3 toVector3(const Vec3& v) {
  geometry_msgs::Vector3 m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

geometry_msgs::Point toPoint(const Vec3& v) {
  geometry_msgs::Point m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

geometry_msgs::Quaternion yawQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.w = std::cos(0.5 * yaw);
  q.z = std::sin(0.5 * yaw);
  return q;
}

/// `~name` as a list of strings: a list (a launch file's rosparam), or one string of items
/// separated by ';' (the command line's _name:=a;b, which roscpp reads as a string).
std::vector<std::string> stringList(const ros::NodeHandle& nh, const std::string& name) {
  std::vector<std::string> list;
  if (nh.getParam(name, list)) return list;
  std::string text;
  if (!nh.getParam(name, text)) return list;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(';', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    if (item.find_first_not_of(" \t") != std::string::npos) list.push_back(item);
    begin = end + 1;
  }
  return list;
}

/// Settings that are ROS's, not poiplan's: topics, frames, rates.
struct NodeOptions {
  std::string config_path;
  std::vector<std::string> overrides;
  std::vector<std::string> plugin_path;
  std::string frame_id = "world";
  std::string depth_topic = "camera/depth/image_rect_raw";
  std::string camera_info_topic = "camera/depth/camera_info";
  std::string cloud_topic = "cloud";
  std::string odom_topic = "odom";
  std::string goal_topic = "/move_base_simple/goal";
  bool use_tf = true;
  double tf_timeout = 0.05;
  poiplan::Vec3 sensor_offset{0.0, 0.0, 0.0};
  double setpoint_rate = 50.0;
  double status_rate = 2.0;
  double marker_rate = 1.0;
  double marker_range = 4.0;
  double trajectory_dt = 0.05;
  double frame_timeout = 1.0;

  /// The private parameters with a value of their own, each stated once (param_table.hpp):
  /// name, range, unit and meaning here, the default the member's.
  static const poiplan::ParamTable<NodeOptions>& table() {
    static const poiplan::ParamTable<NodeOptions> built = [] {
      using O = NodeOptions;
      poiplan::ParamTable<O> t;
      t.text("frame_id", &O::frame_id, {}, "the frame the node plans and publishes in")
          .text("depth_topic", &O::depth_topic, {}, "depth image (16UC1 mm or 32FC1 m)")
          .text("camera_info_topic", &O::camera_info_topic, {}, "the depth image's intrinsics")
          .text("cloud_topic", &O::cloud_topic, {}, "sensor_msgs/PointCloud2, float32 x, y, z")
          .text("odom_topic", &O::odom_topic, {}, "nav_msgs/Odometry of the body")
          .text("goal_topic", &O::goal_topic, {}, "geometry_msgs/PoseStamped goals")
          .flag("use_tf", &O::use_tf, "place sensor messages through TF at their stamp")
          .number("tf_timeout", &O::tf_timeout, 0.0, 10.0, "s",
                  "longest wait for a sensor's transform at its stamp")
          .vec3("sensor_offset", &O::sensor_offset, -100.0, 100.0, "m",
                "with use_tf false: the sensor's offset from the body, along the body's axes")
          .number("setpoint_rate", &O::setpoint_rate, 0.1, 10000.0, "Hz", "rate of ~setpoint")
          .number("status_rate", &O::status_rate, 0.01, 1000.0, "Hz", "rate of ~status")
          .number("marker_rate", &O::marker_rate, 0.01, 1000.0, "Hz",
                  "rate of ~markers, only while someone listens")
          .number("marker_range", &O::marker_range, 0.1, 1000.0, "m",
                  "half-width of the occupied-voxel box drawn around the vehicle")
          .number("trajectory_dt", &O::trajectory_dt, 0.001, 10.0, "s",
                  "between points of the published trajectory")
          .number("frame_timeout", &O::frame_timeout, 0.01, 1000.0, "s",
                  "without a frame for this long during a flight: brake and hover");
      return t;
    }();
    return built;
  }

  static NodeOptions fromParams(const ros::NodeHandle& p) {
    NodeOptions o;
    p.getParam("config", o.config_path);
    o.overrides = stringList(p, "overrides");
    o.plugin_path = stringList(p, "plugin_path");
    if (o.config_path.empty())
      throw poiplan::ConfigError(
          "~config: no configuration given; set the node's private parameter 'config' to a "
          "poiplan YAML file (_config:=configs/ros/pillars_depth.yaml, or <param name=\"config\"> "
          "in a launch file)");
    for (const auto& e : table().entries()) {
      const std::string& name = e.spec.name;
      const poiplan::ParamValue d = e.get(o);
      if (const auto* text = std::get_if<std::string>(&d)) {
        std::string v = *text;
        p.param(name, v, v);
        e.set(o, poiplan::ParamValue(v));
      } else if (const auto* flag = std::get_if<bool>(&d)) {
        bool v = *flag;
        p.param(name, v, v);
        e.set(o, poiplan::ParamValue(v));
      } else if (const auto* number = std::get_if<double>(&d)) {
        double v = *number;
        p.param(name, v, v);
        e.set(o, poiplan::ParamValue(v));
      } else if (const auto* whole = std::get_if<std::int64_t>(&d)) {
        int v = static_cast<int>(*whole);
        p.param(name, v, v);
        e.set(o, poiplan::ParamValue(static_cast<std::int64_t>(v)));
      } else if (const auto* vec = std::get_if<poiplan::Vec3>(&d)) {
        std::vector<double> v{vec->x(), vec->y(), vec->z()};
        p.param(name, v, v);
        if (v.size() != 3)
          throw poiplan::ConfigError("~" + name + ": needs 3 numbers [x, y, z], got " +
                                     std::to_string(v.size()));
        e.set(o, poiplan::ParamValue(poiplan::Vec3(v[0], v[1], v[2])));
      }
    }
    try {
      table().check(o, "poiplan_node");
    } catch (const poiplan::ParamError& e) {
      throw poiplan::ConfigError(std::string(e.what()) + "; fix the private parameter ~" +
                                 e.key());
    }
    return o;
  }
};

/// The node: components, the shared receding-horizon loop, ROS in and out.
class PlannerNode {
 public:
  PlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh, NodeOptions options,
              const poiplan::Configuration& config, const poiplan::PluginRegistry& registry)
      : nh_(nh),
        pnh_(pnh),
        options_(std::move(options)),
        vehicle_(config.vehicle()),
        components_(poiplan::buildComponents(config, registry)),
        fly_(poiplan::experiments::flightOptions(config, *components_.map, *components_.searcher)),
        bounds_(poiplan::sim::sceneBounds(config.section("scene"))),
        loop_(makeLoop(config)),
        t_base_(ros::Time::now()),
        yaw_ref_(fly_.yaw) {
    components_.map->reset(bounds_);
    loop_->begin(bounds_, bounds_.center());
    if (options_.use_tf) {
      tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
      tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
    }
    trajectory_pub_ = pnh_.advertise<trajectory_msgs::MultiDOFJointTrajectory>("trajectory", 1, true);
    setpoint_pub_ = pnh_.advertise<trajectory_msgs::MultiDOFJointTrajectory>("setpoint", 10);
    path_pub_ = pnh_.advertise<nav_msgs::Path>("path", 1, true);
    marker_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
    status_pub_ = pnh_.advertise<diagnostic_msgs::DiagnosticArray>("status", 10);
    depth_sub_ = nh_.subscribe(options_.depth_topic, 2, &PlannerNode::onDepth, this);
    info_sub_ = nh_.subscribe(options_.camera_info_topic, 2, &PlannerNode::onCameraInfo, this);
    cloud_sub_ = nh_.subscribe(options_.cloud_topic, 2, &PlannerNode::onCloud, this);
    odom_sub_ = nh_.subscribe(options_.odom_topic, 10, &PlannerNode::onOdometry, this);
    goal_sub_ = nh_.subscribe(options_.goal_topic, 2, &PlannerNode::onGoal, this);
    setpoint_timer_ = nh_.createTimer(ros::Duration(1.0 / options_.setpoint_rate),
                                      &PlannerNode::onSetpointTimer, this);
    status_timer_ = nh_.createTimer(ros::Duration(1.0 / options_.status_rate),
                                    [this](const ros::TimerEvent&) { publishStatus(); });
    marker_timer_ = nh_.createTimer(ros::Duration(1.0 / options_.marker_rate),
                                    [this](const ros::TimerEvent&) { publishMarkers(); });
    // Wall time: a sensor that went silent is silent whatever a bag's clock does.
    watchdog_timer_ = nh_.createWallTimer(ros::WallDuration(0.1),
                                          [this](const ros::WallTimerEvent&) { checkFrames(); });
    ROS_INFO("poiplan_node: %s, %s, %s; map over [%.1f %.1f %.1f]..[%.1f %.1f %.1f] in '%s'; "
             "depth '%s', cloud '%s', odometry '%s', goal '%s'",
             config.map().plugin.c_str(), config.searcher().plugin.c_str(),
             config.optimizer().plugin.c_str(), bounds_.min().x(), bounds_.min().y(),
             bounds_.min().z(), bounds_.max().x(), bounds_.max().y(), bounds_.max().z(),
             options_.frame_id.c_str(), nh_.resolveName(options_.depth_topic).c_str(),
             nh_.resolveName(options_.cloud_topic).c_str(),
             nh_.resolveName(options_.odom_topic).c_str(),
             nh_.resolveName(options_.goal_topic).c_str());
  }

 private:
  std::unique_ptr<poiplan::RecedingHorizon> makeLoop(const poiplan::Configuration& config) {
    return std::make_unique<poiplan::RecedingHorizon>(
        *components_.map, *components_.searcher, *components_.optimizer, vehicle_,
        config.plannerOptions(), fly_.recedingHorizon(), components_.names);
  }

  /// The loop's clock [s]: ROS time since the start, rebased when ROS time jumps back.
  double now() {
    const ros::Time stamp = ros::Time::now();
    if (!last_ros_time_.isZero() && stamp + ros::Duration(0.5) < last_ros_time_) {
      // Go on from the last loop time: the trajectory keeps its times, the timers restart.
      const double t_last = (last_ros_time_ - t_base_).toSec();
      t_base_ = stamp - ros::Duration(t_last);
      if (yaw_time_) yaw_time_ = stamp;
      ++clock_jumps_;
      ROS_WARN(
          "poiplan_node: ROS time jumped back by %.2f s (a bag that loops?); the loop's "
          "clock goes on from %.2f s",
          (last_ros_time_ - stamp).toSec(), t_last);
    }
    last_ros_time_ = stamp;
    return (stamp - t_base_).toSec();
  }

  /// A malformed message: dropped, counted, warned about at most every 5 s per topic and field.
  void drop(const char* what, const std::string& topic, const poiplan::ros_convert::Refusal& r) {
    ++dropped_messages_;
    last_drop_ = std::string(what) + " on '" + topic + "' dropped: " + r.text();
    const std::string key = topic + "|" + r.field;
    const ros::WallTime t = ros::WallTime::now();
    auto it = last_warned_.find(key);
    if (it == last_warned_.end() || (t - it->second).toSec() >= 5.0) {
      ROS_WARN("poiplan_node: %s (%zu dropped so far)", last_drop_.c_str(), dropped_messages_);
      last_warned_[key] = t;
    }
  }

  /// Frames that stopped during a flight: brake to a hover until they come back.
  void checkFrames() {
    if (!goal_active_ || frames_stale_ || last_frame_wall_.isZero()) return;
    const double silent = (ros::WallTime::now() - last_frame_wall_).toSec();
    if (silent < options_.frame_timeout) return;
    const double t = now();
    const std::optional<State> ref = reference(t);
    if (!ref) return;
    frames_stale_ = true;
    ++frame_timeouts_;
    loop_->stop(t, *ref);
    status_ = "hover_no_frames";
    ROS_WARN(
        "poiplan_node: no sensor frame for %.1f s (~frame_timeout %.1f s); braking to a "
        "hover until frames come back",
        silent, options_.frame_timeout);
    if (loop_->trajectory() != published_) publishTrajectory();
    publishStatus();
  }

  /// T_W_X of `frame` at `stamp` through TF (stamp 0: the latest transform, "now"), waiting at
  /// most `timeout`; with `latest_fallback` the latest transform when TF does not have the stamp
  /// yet. Nothing, and *why, when TF cannot place the frame.
  std::optional<Eigen::Isometry3d> lookup(const std::string& frame, const ros::Time& stamp,
                                          double timeout, std::string* why,
                                          bool latest_fallback = false) {
    if (frame == options_.frame_id) return Eigen::Isometry3d::Identity();
    if (frame.empty()) {
      *why = "the message has no header.frame_id";
      return std::nullopt;
    }
    if (!tf_buffer_) {
      *why = "~use_tf is false";
      return std::nullopt;
    }
    // An unknown frame needs no wait (the spinner thread would stall on every message).
    if (!tf_buffer_->_frameExists(frame)) {
      *why = "frame '" + frame + "' is not on TF";
      return std::nullopt;
    }
    std::string err;
    if (tf_buffer_->canTransform(options_.frame_id, frame, stamp, ros::Duration(timeout), &err))
      return toIsometry(tf_buffer_->lookupTransform(options_.frame_id, frame, stamp).transform);
    if (latest_fallback && !stamp.isZero() &&
        tf_buffer_->canTransform(options_.frame_id, frame, ros::Time(0)))
      return toIsometry(tf_buffer_->lookupTransform(options_.frame_id, frame, ros::Time(0)).transform);
    *why = "no transform " + options_.frame_id + " <- " + frame +
           (stamp.isZero() ? std::string(" (latest)") : " at the message's stamp") + ": " + err;
    return std::nullopt;
  }

  /// A sensor message that cannot be placed: not inserted, counted, warned about with the fix.
  void refuse(const char* what, const std::string& topic, const std::string& frame,
              const std::string& why) {
    ++refused_frames_;
    refusing_ = true;
    const std::string shown = frame.empty() ? std::string("(empty)") : frame;
    last_refusal_ = std::string(what) + " on '" + topic + "' in frame '" + shown + "' refused: " +
                    why + ". If '" + shown + "' is the world frame, set ~frame_id:=" + shown +
                    "; else publish TF " + options_.frame_id + " <- " + shown +
                    "; or set ~use_tf:=false to place it at the odometry pose plus ~sensor_offset";
    ROS_WARN_THROTTLE(5.0, "poiplan_node: %s (%zu refused so far)", last_refusal_.c_str(),
                      refused_frames_);
  }

  /// Where a sensor message's data is (T_W_C: the frame of its points or the camera's optical
  /// frame) and the sensor's origin and axes (T_W_S); false when it is refused or the odometry
  /// it needs has not come yet.
  ///   frame_id, a cloud:  the points are in the world; the sensor at the odometry + offset.
  ///   use_tf, TF has it:  that transform (a camera's optical axes turned to S's).
  ///   use_tf, no TF:      refused (an unknown frame must not be guessed to be the sensor's).
  ///   use_tf false:       the explicit fallback: the sensor at the odometry + offset, its data
  ///                       in that sensor frame (a cloud in frame_id stays in the world).
  bool placeSensor(const std_msgs::Header& header, const char* what, const std::string& topic,
                   bool optical, Eigen::Isometry3d* T_W_C, Eigen::Isometry3d* T_W_S) {
    const std::string& frame = header.frame_id;
    const bool world = frame == options_.frame_id;
    if (options_.use_tf && !(world && !optical)) {
      std::string why;
      if (world) {
        refuse(what, topic, frame, "a depth image in the world frame gives no camera pose");
        return false;
      }
      const auto T = lookup(frame, header.stamp, options_.tf_timeout, &why);
      if (!T) {
        refuse(what, topic, frame, why);
        return false;
      }
      *T_W_C = *T;
      *T_W_S = *T;
      if (optical) T_W_S->linear() = T->linear() * opticalFromSensor();
      refusing_ = false;
      return true;
    }
    const auto S = fallbackSensorPose();
    if (!S) {
      ROS_WARN_THROTTLE(5.0, "poiplan_node: %s on '%s' in '%s' needs the odometry's pose, and no "
                        "odometry has come yet", what, topic.c_str(), frame.c_str());
      return false;
    }
    *T_W_S = *S;
    *T_W_C = world && !optical ? Eigen::Isometry3d::Identity() : *S;
    refusing_ = false;
    return true;
  }

  /// The sensor frame S from odometry and ~sensor_offset (S along the body's axes).
  std::optional<Eigen::Isometry3d> fallbackSensorPose() const {
    if (!T_W_B_) return std::nullopt;
    Eigen::Isometry3d T = *T_W_B_;
    T.translate(options_.sensor_offset);
    return T;
  }

  void onCameraInfo(const sensor_msgs::CameraInfo& info) {
    poiplan::PinholeCamera camera;
    if (auto refused = poiplan::ros_convert::pinholeFromInfo(info, &camera))
      return drop("camera info", nh_.resolveName(options_.camera_info_topic), *refused);
    camera_ = camera;  // a bad one keeps the last good one
  }

  void onOdometry(const nav_msgs::Odometry& odom) {
    Eigen::Isometry3d T_O_B;
    Vec3 v_B;
    if (auto refused = poiplan::ros_convert::odometryState(odom, &T_O_B, &v_B))
      return drop("odometry", nh_.resolveName(options_.odom_topic), *refused);
    // Odometry in another frame goes through TF (at its stamp, or the latest transform while TF
    // has not caught up; no wait: odometry comes often and shares the one spinner thread), or is
    // dropped: a pose in the wrong frame would be flown as if it were right.
    Eigen::Isometry3d T_W_O = Eigen::Isometry3d::Identity();
    if (!odom.header.frame_id.empty() && odom.header.frame_id != options_.frame_id) {
      std::string why;
      const auto T = lookup(odom.header.frame_id, odom.header.stamp, 0.0, &why, true);
      if (!T) {
        ++refused_odometry_;
        last_refusal_ = "odometry on '" + nh_.resolveName(options_.odom_topic) + "' in frame '" +
                        odom.header.frame_id + "' dropped: " + why + ". Publish it in '" +
                        options_.frame_id + "', set ~frame_id:=" + odom.header.frame_id +
                        ", or publish TF " + options_.frame_id + " <- " + odom.header.frame_id;
        ROS_WARN_THROTTLE(5.0, "poiplan_node: %s (%zu dropped so far)", last_refusal_.c_str(),
                          refused_odometry_);
        return;
      }
      T_W_O = *T;
    }
    if (!T_W_O.matrix().allFinite()) {
      return drop("odometry", nh_.resolveName(options_.odom_topic),
                  {"header.frame_id",
                   "TF gives a NaN or infinite transform to '" + odom.header.frame_id + "'"});
    }
    T_W_B_ = T_W_O * T_O_B;
    // The twist is in the child frame (the body).
    v_W_ = T_W_B_->linear() * v_B;
    if (goal_active_ && (T_W_B_->translation() - loop_->goal()).norm() <= fly_.goal_tolerance) {
      goal_active_ = false;
      status_ = "reached_goal";
      ROS_INFO("poiplan_node: reached the goal");
      publishStatus();  // at once, not on the status timer: a mission waits for it
    }
    if (pending_goal_) startGoal(*pending_goal_, pending_goal_received_);
  }

  void onDepth(const sensor_msgs::ImageConstPtr& image) {
    if (!camera_) {
      ROS_WARN_THROTTLE(5.0, "poiplan_node: depth image without camera info yet (waiting on '%s')",
                        nh_.resolveName(options_.camera_info_topic).c_str());
      return;
    }
    const std::string topic = nh_.resolveName(options_.depth_topic);
    if (auto refused = poiplan::ros_convert::depthMetres(*image, &depth_m_))
      return drop("depth image", topic, *refused);
    Eigen::Isometry3d T_W_C, T_W_S;
    if (!placeSensor(image->header, "depth image", topic, true, &T_W_C, &T_W_S)) return;
    poiplan::SensorFrame frame;
    try {
      frame = poiplan::depthImageFrame(T_W_S, depth_m_.data(), static_cast<int>(image->width),
                                       static_cast<int>(image->height), image->width, *camera_,
                                       fly_.camera.max_range);
    } catch (const poiplan::InputError& e) {  // a pose from TF with a NaN, say
      return drop("depth image", topic, {"header.frame_id", e.what()});
    }
    last_frame_stamp_ = image->header.stamp;
    insertFrame(frame);
  }

  void onCloud(const sensor_msgs::PointCloud2ConstPtr& cloud) {
    Eigen::Isometry3d T_W_C, T_W_S;
    if (!placeSensor(cloud->header, "point cloud", nh_.resolveName(options_.cloud_topic), false,
                     &T_W_C, &T_W_S))
      return;
    poiplan::SensorFrame frame;
    frame.T_W_S = T_W_S;
    frame.max_range = fly_.lidar.max_range;
    std::size_t non_finite = 0;
    if (auto refused =
            poiplan::ros_convert::cloudPoints(*cloud, T_W_C, &frame.points_W, &non_finite))
      return drop("point cloud", nh_.resolveName(options_.cloud_topic), *refused);
    last_frame_stamp_ = cloud->header.stamp;
    insertFrame(frame);
  }

  /// The state a replan starts from: the reference of the trajectory being flown, or the
  /// vehicle's odometry before the first plan.
  std::optional<State> reference(double t) const {
    if (auto r = loop_->reference(t)) return r;
    if (!T_W_B_) return std::nullopt;
    return State{T_W_B_->translation(), v_W_, Vec3::Zero()};
  }

  void insertFrame(const poiplan::SensorFrame& frame) {
    const poiplan::Stopwatch watch;
    components_.map->insertFrame(frame);
    last_map_ms_ = watch.elapsedMs();
    ++frames_;
    last_frame_wall_ = ros::WallTime::now();
    if (!goal_active_) return;
    const double t = now();
    const std::optional<State> ref = reference(t);
    if (!ref) return;
    if (frames_stale_) {
      // Frames are back: plan on from the hover at once.
      frames_stale_ = false;
      ROS_INFO("poiplan_node: sensor frames are back; replanning");
      finishAttempt(loop_->replan(t, poiplan::ReplanReason::kTimer, *ref));
      return;
    }
    bool safe = true;
    if (auto rec = loop_->onFrame(t, *ref, &safe)) finishAttempt(*rec);
  }

  void onGoal(const geometry_msgs::PoseStamped& goal) {
    const ros::WallTime received = ros::WallTime::now();
    Vec3 g;
    if (auto refused = poiplan::ros_convert::goalPosition(goal, &g)) {
      refuseGoal("goal_refused", "goal on '" + nh_.resolveName(options_.goal_topic) +
                                     "' refused: " + refused->text());
      return;
    }
    if (!goal.header.frame_id.empty() && goal.header.frame_id != options_.frame_id) {
      std::string why;
      if (auto T = lookup(goal.header.frame_id, ros::Time(0), options_.tf_timeout, &why)) {
        g = *T * g;
      } else {
        ROS_ERROR("poiplan_node: goal in '%s' and no transform to '%s' (%s); goal ignored",
                  goal.header.frame_id.c_str(), options_.frame_id.c_str(), why.c_str());
        return;
      }
    }
    pending_goal_ = g;
    pending_goal_received_ = received;
    if (T_W_B_) startGoal(g, received);
    else ROS_INFO("poiplan_node: goal received; waiting for odometry on '%s'",
                  nh_.resolveName(options_.odom_topic).c_str());
  }

  /// A goal that cannot be flown to: said in the status (and the log); the flight goes on.
  void refuseGoal(const char* status, const std::string& why) {
    status_ = status;
    last_goal_refusal_ = why;
    ++refused_goals_;
    ROS_ERROR("poiplan_node: %s", why.c_str());
    publishStatus();
  }

  void startGoal(Vec3 g, ros::WallTime received) {
    pending_goal_.reset();
    // RViz's 2D Nav Goal lies on the ground: fly there at the vehicle's height.
    if (std::abs(g.z()) < 1e-3) g.z() = T_W_B_->translation().z();
    char where[160];
    std::snprintf(where, sizeof where, "(%.2f, %.2f, %.2f)", g.x(), g.y(), g.z());
    if (!bounds_.contains(g)) {
      char box[160];
      std::snprintf(box, sizeof box, "[%.1f %.1f %.1f]..[%.1f %.1f %.1f]", bounds_.min().x(),
                    bounds_.min().y(), bounds_.min().z(), bounds_.max().x(), bounds_.max().y(),
                    bounds_.max().z());
      refuseGoal("goal_outside_map", std::string("goal ") + where + " is outside the map's box " +
                                         box +
                                         " (the configuration's scene section); goal ignored");
      return;
    }
    if (components_.map->isInflatedOccupied(g)) {
      refuseGoal("goal_in_obstacle", std::string("goal ") + where +
                                         " is inside an obstacle of the map (within the "
                                         "vehicle's radius of one); goal ignored");
      return;
    }
    loop_->setGoal(g);
    if (!loop_->trajectory()) {
      // From rest: the heading starts where the vehicle faces, not where the filter last was.
      const Eigen::Matrix3d& R = T_W_B_->linear();
      yaw_ref_.reset(std::atan2(R(1, 0), R(0, 0)));
      yaw_time_ = ros::Time::now();
    }
    goal_active_ = true;
    status_ = "planning";
    goal_received_ = received;
    awaiting_first_trajectory_ = true;
    const double t = now();
    finishAttempt(loop_->replan(t, poiplan::ReplanReason::kNewGoal, *reference(t)));
  }

  void finishAttempt(const poiplan::ReplanRecord& rec) {
    last_attempt_ = rec;
    ++attempts_;
    if (rec.success) ++replans_;
    status_ = rec.success ? "flying" : "replan_failed";
    if (!rec.success)
      ROS_WARN_THROTTLE(1.0, "poiplan_node: %s: %s", rec.event.c_str(), rec.message.c_str());
    // A brake or an escape replaces the trajectory too: publish whatever is flown now.
    if (loop_->trajectory() && loop_->trajectory() != published_) publishTrajectory();
    publishStatus();  // every attempt, not only at status_rate
  }

  void publishTrajectory() {
    published_ = loop_->trajectory();
    const ros::Time t0 = t_base_ + ros::Duration(loop_->trajectoryStart());
    trajectory_msgs::MultiDOFJointTrajectory msg;
    msg.header.stamp = t0;
    msg.header.frame_id = options_.frame_id;
    msg.joint_names.push_back("base_link");
    nav_msgs::Path path;
    path.header = msg.header;
    // The points' yaw: a copy of the setpoints' heading filter run forward from its state, so
    // that the trajectory's yaw is the one the setpoints will give.
    poiplan::YawReference yaw = yaw_ref_;
    double t_yaw = yaw_time_ ? (*yaw_time_ - t_base_).toSec() : loop_->trajectoryStart();
    for (const poiplan::TrajectorySample& s : published_->sampleEvery(options_.trajectory_dt)) {
      const double t = loop_->trajectoryStart() + s.t;
      if (t > t_yaw) {
        yaw.update(t - t_yaw, s.v);
        t_yaw = t;
      }
      trajectory_msgs::MultiDOFJointTrajectoryPoint point;
      point.time_from_start = ros::Duration(s.t);
      geometry_msgs::Transform tf;
      tf.translation = toVector3(s.p);
      tf.rotation = yawQuaternion(yaw.yaw());
      point.transforms.push_back(tf);
      geometry_msgs::Twist v;
      v.linear = toVector3(s.v);
      v.angular.z = yaw.rate();
      point.velocities.push_back(v);
      geometry_msgs::Twist a;
      a.linear = toVector3(s.a);
      point.accelerations.push_back(a);
      msg.points.push_back(point);
      geometry_msgs::PoseStamped pose;
      pose.header.frame_id = options_.frame_id;
      pose.header.stamp = t0 + ros::Duration(s.t);
      pose.pose.position = toPoint(s.p);
      pose.pose.orientation = tf.rotation;
      path.poses.push_back(pose);
    }
    trajectory_pub_.publish(msg);
    path_pub_.publish(path);
    if (awaiting_first_trajectory_) {
      goal_to_trajectory_ms_ = (ros::WallTime::now() - goal_received_).toSec() * 1e3;
      awaiting_first_trajectory_ = false;
    }
  }

  void onSetpointTimer(const ros::TimerEvent&) {
    // One instant for the reference, the heading filter's step and the stamp: a consumer that
    // differentiates the yaw over the stamps sees the filter's own rate.
    const double t = now();
    const ros::Time stamp = last_ros_time_;
    const auto ref = loop_->reference(t);
    if (!ref) return;
    const double dt = yaw_time_ ? std::max(0.0, (stamp - *yaw_time_).toSec()) : 0.0;
    yaw_time_ = stamp;
    yaw_ref_.update(dt, ref->v);
    trajectory_msgs::MultiDOFJointTrajectory msg;
    msg.header.stamp = stamp;
    msg.header.frame_id = options_.frame_id;
    msg.joint_names.push_back("base_link");
    trajectory_msgs::MultiDOFJointTrajectoryPoint point;
    geometry_msgs::Transform tf;
    tf.translation = toVector3(ref->p);
    tf.rotation = yawQuaternion(yaw_ref_.yaw());
    point.transforms.push_back(tf);
    geometry_msgs::Twist v, a;
    v.linear = toVector3(ref->v);
    v.angular.z = yaw_ref_.rate();
    a.linear = toVector3(ref->a);
    point.velocities.push_back(v);
    point.accelerations.push_back(a);
    msg.points.push_back(point);
    setpoint_pub_.publish(msg);
  }

  static diagnostic_msgs::KeyValue keyValue(const std::string& key, const std::string& value) {
    diagnostic_msgs::KeyValue kv;
    kv.key = key;
    kv.value = value;
    return kv;
  }
  static std::string number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", x);
    return buf;
  }

  void publishStatus() {
    diagnostic_msgs::DiagnosticArray array;
    array.header.stamp = ros::Time::now();
    diagnostic_msgs::DiagnosticStatus s;
    s.name = "poiplan_node: planner";
    s.hardware_id = ros::this_node::getName();
    s.level = status_ == "replan_failed" || status_.rfind("goal_", 0) == 0 ||
                      status_ == "hover_no_frames" || refusing_
                  ? diagnostic_msgs::DiagnosticStatus::WARN
                  : diagnostic_msgs::DiagnosticStatus::OK;
    s.message = refusing_ ? status_ + "; refusing sensor frames: " + last_refusal_ : status_;
    s.values.push_back(keyValue("status", status_));
    s.values.push_back(keyValue("frames", std::to_string(frames_)));
    s.values.push_back(keyValue("refused_frames", std::to_string(refused_frames_)));
    s.values.push_back(keyValue("refused_odometry", std::to_string(refused_odometry_)));
    s.values.push_back(keyValue("dropped_messages", std::to_string(dropped_messages_)));
    s.values.push_back(keyValue("last_drop", last_drop_));
    s.values.push_back(keyValue("refused_goals", std::to_string(refused_goals_)));
    s.values.push_back(keyValue("last_goal_refusal", last_goal_refusal_));
    s.values.push_back(keyValue("frame_timeouts", std::to_string(frame_timeouts_)));
    s.values.push_back(keyValue("clock_jumps", std::to_string(clock_jumps_)));
    s.values.push_back(keyValue("last_refusal", last_refusal_));
    s.values.push_back(keyValue("last_frame_stamp_ns", std::to_string(last_frame_stamp_.toNSec())));
    s.values.push_back(keyValue("map_update_ms", number(last_map_ms_)));
    s.values.push_back(keyValue("attempts", std::to_string(attempts_)));
    s.values.push_back(keyValue("replans", std::to_string(replans_)));
    s.values.push_back(keyValue("goal_to_trajectory_ms", number(goal_to_trajectory_ms_)));
    if (last_attempt_) {
      const auto& r = *last_attempt_;
      s.values.push_back(keyValue("event", r.event));
      s.values.push_back(keyValue("message", r.message));
      s.values.push_back(keyValue("plan_ms", number(r.plan_ms)));
      s.values.push_back(keyValue("plan_cpu_ms", number(r.plan_cpu_ms)));
      s.values.push_back(keyValue("search_ms", number(r.timing.search_ms)));
      s.values.push_back(keyValue("optimize_ms", number(r.timing.optimize_ms)));
      s.values.push_back(keyValue("local_goal", number(r.local_goal.x()) + "," +
                                                    number(r.local_goal.y()) + "," +
                                                    number(r.local_goal.z())));
      s.values.push_back(keyValue("search_fallback", r.used_search_fallback ? "true" : "false"));
      s.values.push_back(keyValue("pois", std::to_string(r.pois)));
    }
    array.status.push_back(s);
    status_pub_.publish(array);
  }

  void publishMarkers() {
    if (marker_pub_.getNumSubscribers() == 0) return;
    visualization_msgs::MarkerArray array;
    const auto marker = [&](int id, const char* ns, int type, double scale, float r, float g, float b) {
      visualization_msgs::Marker m;
      m.header.frame_id = options_.frame_id;
      m.header.stamp = ros::Time::now();
      m.ns = ns;
      m.id = id;
      m.type = type;
      m.action = visualization_msgs::Marker::ADD;
      m.pose.orientation.w = 1.0;
      m.scale.x = m.scale.y = m.scale.z = scale;
      m.color.r = r;
      m.color.g = g;
      m.color.b = b;
      m.color.a = 0.8f;
      return m;
    };
    const auto& plan = loop_->lastPlan();
    auto pois = marker(0, "pois", visualization_msgs::Marker::SPHERE_LIST, 0.15, 1.0f, 0.5f, 0.0f);
    auto search = marker(1, "search_path", visualization_msgs::Marker::LINE_STRIP, 0.03, 0.2f, 0.4f, 1.0f);
    if (plan) {
      for (const Vec3& p : plan->pois) pois.points.push_back(toPoint(p));
      for (const auto& s : plan->search.trajectory.sampleEvery(0.05)) search.points.push_back(toPoint(s.p));
    }
    auto occupied = marker(2, "occupied", visualization_msgs::Marker::CUBE_LIST,
                           components_.map->resolution(), 0.3f, 0.3f, 0.3f);
    if (T_W_B_) {
      // The occupied voxels of a box around the vehicle (the map has no voxel iterator).
      const double res = components_.map->resolution();
      const Vec3 c = T_W_B_->translation();
      const Vec3 half(options_.marker_range, options_.marker_range, std::min(options_.marker_range, 1.5));
      for (double x = c.x() - half.x(); x <= c.x() + half.x(); x += res)
        for (double y = c.y() - half.y(); y <= c.y() + half.y(); y += res)
          for (double z = c.z() - half.z(); z <= c.z() + half.z(); z += res) {
            const Vec3 p(x, y, z);
            if (bounds_.contains(p) && components_.map->occupancy(p) == poiplan::Occupancy::kOccupied)
              occupied.points.push_back(toPoint(components_.map->voxelCenter(p)));
          }
    }
    array.markers = {pois, search, occupied};
    marker_pub_.publish(array);
  }

  ros::NodeHandle nh_, pnh_;
  NodeOptions options_;
  poiplan::Vehicle vehicle_;
  poiplan::Components components_;
  poiplan::sim::FlightOptions fly_;  ///< after components_: its clearance needs the map
  poiplan::Box3 bounds_;
  std::unique_ptr<poiplan::RecedingHorizon> loop_;
  ros::Time t_base_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher trajectory_pub_, setpoint_pub_, path_pub_, marker_pub_, status_pub_;
  ros::Subscriber depth_sub_, info_sub_, cloud_sub_, odom_sub_, goal_sub_;
  ros::Timer setpoint_timer_, status_timer_, marker_timer_;
  ros::WallTimer watchdog_timer_;
  std::optional<poiplan::PinholeCamera> camera_;
  std::optional<Eigen::Isometry3d> T_W_B_;
  Vec3 v_W_{Vec3::Zero()};
  std::vector<float> depth_m_;
  ros::Time last_frame_stamp_;
  std::optional<Vec3> pending_goal_;
  ros::WallTime pending_goal_received_, goal_received_;
  bool goal_active_ = false, awaiting_first_trajectory_ = false;
  std::shared_ptr<const poiplan::Trajectory> published_;
  std::optional<poiplan::ReplanRecord> last_attempt_;
  std::string status_ = "waiting_for_goal";
  std::size_t frames_ = 0, attempts_ = 0, replans_ = 0;
  double last_map_ms_ = 0.0, goal_to_trajectory_ms_ = -1.0;
  /// The setpoints' heading (fly.max_yaw_rate, fly.max_yaw_acc) and when it was last advanced.
  poiplan::YawReference yaw_ref_;
  std::optional<ros::Time> yaw_time_;
  std::size_t refused_frames_ = 0, refused_odometry_ = 0;
  bool refusing_ = false;  ///< the last sensor message was refused
  std::string last_refusal_;
  /// Malformed messages dropped (msg_convert.hpp), the last one, and when each topic and field
  /// was last warned about.
  std::size_t dropped_messages_ = 0, refused_goals_ = 0, frame_timeouts_ = 0, clock_jumps_ = 0;
  std::string last_drop_, last_goal_refusal_;
  std::map<std::string, ros::WallTime> last_warned_;
  ros::WallTime last_frame_wall_;
  bool frames_stale_ = false;  ///< braked to a hover for lack of frames
  ros::Time last_ros_time_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "poiplan_node");
  ros::NodeHandle nh, pnh("~");
  std::unique_ptr<PlannerNode> node;
  try {
    NodeOptions options = NodeOptions::fromParams(pnh);
    const poiplan::PluginRegistry registry(poiplan::defaultSearchDirs(options.plugin_path));
    // The CLI's loader: the same sections, checks and one-line messages as `poiplan check`.
    const poiplan::Configuration config =
        poiplan::experiments::loadConfiguration(options.config_path, options.overrides, registry);
    node = std::make_unique<PlannerNode>(nh, pnh, std::move(options), config, registry);
  } catch (const poiplan::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  }
  ros::spin();
  return kExitOk;
}
