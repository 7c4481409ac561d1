// The other end of poiplan_node in the ROS integration test (tests/ros/run.sh).
//
//   ros_test_driver CONFIG [--cloud] [--no-tf] [--turn] [--foreign-frame] [--set K=V]...
//
// It loads the node's configuration, builds its scene with a pillar at the origin (between
// query.start and query.goal), and plays a vehicle: depth frames (32FC1 and CameraInfo, the
// camera's optical frame on TF) rendered by the flight simulator's camera, and odometry. The
// vehicle is a sim::QuadrotorModel (QuadrotorParams from the configuration's fly.quadrotor_*),
// stepped with the driver's clock and driven by the last setpoint received: its position,
// velocity, acceleration, yaw (from the quaternion) and yaw rate (angular.z). The odometry
// (50 Hz, and with every frame) carries the model's attitude and its twist in the body frame;
// the camera sits at the body's origin along the body's axes, so it tilts with the body.
// Throughout, it checks (issue 22):
//   (a) the setpoint's yaw never turns faster than fly.max_yaw_rate (+ 0.05 rad/s) from one
//       setpoint to the next (over their stamps), and the first setpoint faces the vehicle's
//       heading (within 0.1 rad);
//   (b) the flown altitude stays within 0.3 m of the start's, and the flown path's true
//       clearance stays at least the vehicle's radius.
// With --cloud the frames are point clouds
// instead (sensor_msgs/PointCloud2 in the world frame: the camera's returns, as a simulator's
// world-frame cloud), which the node places at the odometry's pose. With --no-tf no transform
// is broadcast: the node (started with use_tf false) takes the camera's pose from the
// odometry (the camera sits at the body's origin, looking along its x). Then, unless --turn or
// --foreign-frame:
//   1. after the node has mapped a few frames, it sends the goal behind the pillar and waits
//      for a trajectory; the trajectory must be collision-free against the scene's ground truth
//      (the pillar blocks the straight line, which it checks first);
//   2. it adds a second pillar on that trajectory ahead of the vehicle and waits for a new
//      trajectory, which must keep the vehicle's radius from the new pillar.
// With --turn the vehicle starts facing 2.15 rad away from the goal (issue 22's step), with the
// pillar out of the camera's view: the first trajectory (planned on no sight of the pillar) is
// not judged, the flight is: it flies to the goal (the node's status reached_goal) under checks
// (a) and (b). With --foreign-frame the clouds and the odometry are in frame 'map', which is not
// on TF: the node must insert no frame and use no odometry, and say so in its status
// (refused_frames, refused_odometry, last_refusal naming 'map' and ~frame_id).
// It prints the measured latencies (goal to first trajectory, new obstacle to republish), the
// largest yaw rate seen and the altitude range; they are measurements, the verdicts are the
// checks above. Every wait has a generous timeout.
// With --forest-legs N (issue 22's forest target; CONFIG a generated scene such as
// tests/ros/ros_forest.yaml) there is no pillar: from query.start the driver picks N legs of
// 10 to 15 m (deterministically, pickLegs()), each from the last one's end to a point at the
// start's height with a true clearance of at least 0.6 m, whose straight line the trees block,
// and flies them one after the other: the next goal goes out when the node reports
// reached_goal for this one (and the model is within fly.goal_tolerance of it), or after
// kLegTimeoutS (the leg failed). Per leg and over all it records, from the model: reached,
// collisions (entries into a true clearance below the radius), the least true clearance, the
// altitude range, model steps outside the workspace box (the node's map box shrunk by the
// radius, z within planner.z_min..z_max: SequentialPlanner::workspaceBox), the model's peak
// speed and acceleration (from velocity differences at the driver's step), the setpoints' peak
// yaw rate; from the node's status after every attempt: attempts, failed replans, search-only
// fallbacks (search_fallback), plan_cpu_ms. Verdicts: every leg reached, no collision, no step
// outside the workspace, and check (a); the rest (peaks against the limits, failed and fallback
// shares, plan_cpu_ms median and p90, clearances) is printed as measurements, never judged.
// With --hostile (issue 26) the driver attacks the node's topics once it has mapped a few
// frames: a PointCloud2 whose data is shorter than its rows and one whose z field lies past
// point_step, a depth image whose step is below its width, CameraInfo with zero focal lengths,
// NaN odometry; each must be dropped with the status's dropped_messages counting it and
// last_drop naming the topic and the field. Then goals that are NaN, at 10^30 m and inside the
// pillar must be refused in the status (goal_refused, goal_outside_map, goal_in_obstacle). Then
// the real goal: once the vehicle flies, the frames stop for 1.5 s (odometry goes on): the node
// must report hover_no_frames and its setpoints come to rest; the frames resume and the vehicle
// must reach the goal (status reached_goal), under checks (a) and (b).
// Exit status 0: every check passed; 1: a check failed (the messages say which).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2_ros/transform_broadcaster.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "poiplan/error.hpp"
#include "poiplan/experiments/sections.hpp"
#include "poiplan/plugin_registry.hpp"
#include "poiplan/sequential_planner.hpp"
#include "poiplan/sim/flight.hpp"
#include "poiplan/sim/scene.hpp"
#include "poiplan/sim/sensors.hpp"

namespace {

using poiplan::Vec3;
using poiplan::sim::FlightWorld;

constexpr double kTimeoutS = 60.0;  // any wait; generous for a loaded or sanitized machine
const char* kCameraFrame = "poiplan_test_camera_optical";

struct Received {
  std::vector<trajectory_msgs::MultiDOFJointTrajectory> trajectories;
  std::vector<ros::WallTime> trajectory_wall;
  /// The last setpoint: the model's reference.
  std::optional<poiplan::State> setpoint;
  double setpoint_yaw = 0.0, setpoint_yaw_rate = 0.0;
  ros::Time setpoint_stamp;
  std::size_t setpoints = 0;
  /// Check (a): the largest |yaw change| / stamp difference between consecutive setpoints, the
  /// largest |angular.z|, and the first setpoint's yaw against the vehicle's heading.
  double max_yaw_rate = 0.0, max_published_yaw_rate = 0.0, first_yaw_error = 0.0;
  std::map<std::string, std::string> status;
};

int fail(const std::string& why) {
  std::fprintf(stderr, "FAIL: %s\n", why.c_str());
  return 1;
}

/// Check (a) on what was received: the setpoint's yaw never turned faster than
/// fly.max_yaw_rate + 0.05 rad/s between two setpoints, and the first setpoint's yaw is within
/// 0.1 rad of the vehicle's heading (the heading starts where the vehicle faces). Prints each
/// failure; returns how many.
int yawFailures(const Received& rx, const poiplan::sim::FlightOptions& fly) {
  int failures = 0;
  if (fly.yaw.max_rate > 0.0 && rx.max_yaw_rate > fly.yaw.max_rate + 0.05) {
    std::fprintf(stderr, "FAIL (a): the setpoint's yaw turned at %.3f rad/s between two "
                 "setpoints, more than fly.max_yaw_rate %.3f + 0.05\n", rx.max_yaw_rate,
                 fly.yaw.max_rate);
    ++failures;
  }
  if (rx.setpoints > 0 && rx.first_yaw_error > 0.1) {
    std::fprintf(stderr, "FAIL (a): the first setpoint's yaw is %.3f rad from the vehicle's "
                 "heading (the heading must start where the vehicle faces)\n", rx.first_yaw_error);
    ++failures;
  }
  return failures;
}

/// The smallest true clearance along the trajectory from time t_from on (linear between its
/// points, 1 cm steps), and where.
double minClearance(const trajectory_msgs::MultiDOFJointTrajectory& traj, const FlightWorld& world,
                    double t_from, Vec3* where) {
  double best = INFINITY;
  for (std::size_t i = 0; i + 1 < traj.points.size(); ++i) {
    if (traj.points[i + 1].time_from_start.toSec() < t_from) continue;
    const auto& a = traj.points[i].transforms[0].translation;
    const auto& b = traj.points[i + 1].transforms[0].translation;
    const Vec3 pa(a.x, a.y, a.z), pb(b.x, b.y, b.z);
    const int n = std::max(1, static_cast<int>(std::ceil((pb - pa).norm() / 0.01)));
    for (int k = 0; k <= n; ++k) {
      const Vec3 p = pa + (pb - pa) * (static_cast<double>(k) / n);
      const double c = world.clearance(p);
      if (c < best) {
        best = c;
        *where = p;
      }
    }
  }
  return best;
}

Vec3 pointAt(const trajectory_msgs::MultiDOFJointTrajectory& traj, std::size_t i) {
  const auto& t = traj.points[i].transforms[0].translation;
  return Vec3(t.x, t.y, t.z);
}

Vec3 fromMsg(const geometry_msgs::Vector3& v) { return Vec3(v.x, v.y, v.z); }

constexpr double kLegTimeoutS = 90.0;  // one forest leg (10 to 15 m at 2 m/s take 6 to 15 s)
constexpr double kLegEndClearance = 0.6;  // [m] least true clearance of a leg's ends
constexpr double kLegMargin = 2.0;  // [m] a leg's end keeps this from the box's sides (x, y)

/// The smallest true clearance on the segment a..b (every 1 cm).
double segmentClearance(const FlightWorld& world, const Vec3& a, const Vec3& b) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.01)));
  double c = INFINITY;
  for (int k = 0; k <= n; ++k) c = std::min(c, world.clearance(a + (b - a) * (static_cast<double>(k) / n)));
  return c;
}

/// One forest leg: what it is, and what the driver saw while flying it.
struct Leg {
  Vec3 from{Vec3::Zero()}, to{Vec3::Zero()};
  double line_clearance = 0.0;  ///< of the straight line from..to (below the radius: blocked)
  bool reached = false;
  double time_s = 0.0;  ///< [s] ROS time from the goal sent to reached (or to the timeout)
  // From the model, every step.
  std::size_t steps = 0, collisions = 0, outside_workspace = 0;
  bool in_collision = false;
  double min_clearance = INFINITY, z_lo = INFINITY, z_hi = -INFINITY;
  double peak_speed = 0.0, peak_acc = 0.0;
  double peak_acc_step = 0.0;  ///< the same over fly.step (the flight simulator's log step)
  // From the setpoints.
  double peak_yaw_rate = 0.0, peak_ref_speed = 0.0, peak_ref_acc = 0.0;
  // From the node's status, per attempt.
  std::size_t attempts_before = 0;  ///< the node's attempts when the goal was sent
  std::size_t attempts = 0, failed = 0, fallbacks = 0, unseen = 0;
  std::vector<double> plan_cpu_ms;
  bool node_reached = false;  ///< a status after this goal's first attempt said reached_goal
};

/// N legs from `start`, each from the last one's end: length uniform in [10, 15] m, direction
/// uniform, at the start's height, the end at least kLegMargin inside `box` in x and y with a
/// true clearance of at least kLegEndClearance, and a straight line whose true clearance is
/// below `radius` (it goes through a tree). Deterministic: std::mt19937_64 (fixed by the
/// standard) and our own uniform draw. Empty, with *why, when a leg cannot be found.
std::vector<Leg> pickLegs(const FlightWorld& world, const poiplan::Box3& box, const Vec3& start,
                          int n, double radius, std::uint64_t seed, std::string* why) {
  std::mt19937_64 rng(seed);
  const auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<Leg> legs;
  Vec3 from = start;
  for (int i = 0; i < n; ++i) {
    bool found = false;
    for (int attempt = 0; attempt < 200000 && !found; ++attempt) {
      const double length = 10.0 + 5.0 * uniform();
      const double heading = 2.0 * 3.14159265358979323846 * uniform();
      const Vec3 to = from + length * Vec3(std::cos(heading), std::sin(heading), 0.0);
      if (to.x() < box.min().x() + kLegMargin || to.x() > box.max().x() - kLegMargin ||
          to.y() < box.min().y() + kLegMargin || to.y() > box.max().y() - kLegMargin)
        continue;
      if (world.clearance(to) < kLegEndClearance) continue;
      const double line = segmentClearance(world, from, to);
      if (line >= radius) continue;  // the straight line alone clears: not through the trees
      Leg leg;
      leg.from = from;
      leg.to = to;
      leg.line_clearance = line;
      legs.push_back(leg);
      from = to;
      found = true;
    }
    if (!found) {
      *why = "no leg " + std::to_string(i + 1) + " from (" + std::to_string(from.x()) + ", " +
             std::to_string(from.y()) + ") in 200000 draws";
      return {};
    }
  }
  return legs;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "poiplan_test_driver");
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CONFIG [--cloud] [--no-tf] [--turn] [--foreign-frame] "
                 "[--forest-legs N] [--set K=V]...\n", argv[0]);
    return 2;
  }
  std::vector<std::string> overrides;
  bool cloud_frames = false, broadcast_tf = true, turn = false, foreign_frame = false;
  bool hostile = false;
  int forest_legs = 0;
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--cloud") cloud_frames = true;
    if (std::string(argv[i]) == "--no-tf") broadcast_tf = false;
    if (std::string(argv[i]) == "--turn") turn = true;
    if (std::string(argv[i]) == "--hostile") hostile = true;
    if (std::string(argv[i]) == "--foreign-frame") foreign_frame = cloud_frames = true;
    if (std::string(argv[i]) == "--set" && i + 1 < argc) overrides.push_back(argv[++i]);
    if (std::string(argv[i]) == "--forest-legs" && i + 1 < argc) forest_legs = std::atoi(argv[++i]);
  }
  // The frame of the clouds and the odometry: 'map', on no TF, with --foreign-frame.
  const std::string data_frame = foreign_frame ? "map" : "world";

  poiplan::sim::Scene scene;
  poiplan::sim::FlightOptions fly;
  poiplan::Vehicle vehicle;
  Vec3 start, goal;
  poiplan::Box3 workspace;
  std::uint64_t query_seed = 1;
  try {
    const poiplan::PluginRegistry registry(poiplan::defaultSearchDirs({}));
    const auto config = poiplan::experiments::loadConfiguration(argv[1], overrides, registry);
    fly = poiplan::sim::FlightOptions::fromParams(config.section("fly"));
    vehicle = config.vehicle();
    scene = poiplan::sim::makeScene(config.section("scene"), config.section("query"));
    start = config.section("query").getVec3("start");
    goal = config.section("query").getVec3("goal");
    query_seed = static_cast<std::uint64_t>(config.section("query").getInt("seed"));
    workspace = poiplan::SequentialPlanner::workspaceBox(scene.bounds, vehicle, config.plannerOptions());
  } catch (const poiplan::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  poiplan::sim::Cylinder pillar;
  pillar.axis = 0.5 * (start + goal);
  pillar.radius = 0.5;
  pillar.z_min = scene.bounds.min().z();
  pillar.z_max = scene.bounds.max().z();
  if (forest_legs == 0) scene.cylinders.push_back(pillar);  // the forest has its trees
  auto world = std::make_shared<const FlightWorld>(scene);
  // The premise: the straight line from start to goal hits the pillar.
  if (forest_legs == 0) {
    double c = INFINITY;
    for (int k = 0; k <= 1000; ++k) c = std::min(c, world->clearance(start + (goal - start) * (k / 1000.0)));
    if (c >= vehicle.radius) return fail("the test's scene does not block the straight line");
  }
  std::vector<Leg> legs;
  if (forest_legs > 0) {
    if (!scene.hasPrimitives()) return fail("--forest-legs needs a generated scene (true clearance)");
    if (world->clearance(start) < kLegEndClearance) return fail("query.start is closer than 0.6 m to a tree");
    std::string why;
    legs = pickLegs(*world, scene.bounds, start, forest_legs, vehicle.radius, query_seed, &why);
    if (legs.empty()) return fail("cannot pick the forest legs: " + why);
    goal = legs.front().to;  // the first heading faces it
  }
  poiplan::sim::SimulatedSensor camera = fly.makeSensor();
  if (camera.kind() != poiplan::sim::SensorKind::kDepthCamera)
    return fail("the test needs fly.sensor: depth");
  const int W = fly.camera.width, H = fly.camera.height;
  constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
  // The simulated camera's rays pass through pixel centres (sensors.cpp): these intrinsics.
  const double fx = W / (2.0 * std::tan(0.5 * fly.camera.fov_horizontal_deg * kDegToRad));
  const double fy = H / (2.0 * std::tan(0.5 * fly.camera.fov_vertical_deg * kDegToRad));
  const double cx = 0.5 * W - 0.5, cy = 0.5 * H - 0.5;

  ros::NodeHandle nh;
  Received rx;
  Leg* leg = nullptr;  // the forest leg being flown: the callbacks and the model steps record into it
  std::function<void(const std::map<std::string, std::string>&)> status_hook;
  auto image_pub = nh.advertise<sensor_msgs::Image>("camera/depth/image_rect_raw", 2);
  auto cloud_pub = nh.advertise<sensor_msgs::PointCloud2>("cloud", 2);
  auto info_pub = nh.advertise<sensor_msgs::CameraInfo>("camera/depth/camera_info", 2, true);
  auto odom_pub = nh.advertise<nav_msgs::Odometry>("odom", 10);
  auto goal_pub = nh.advertise<geometry_msgs::PoseStamped>("/move_base_simple/goal", 1, true);
  tf2_ros::TransformBroadcaster tf;
  auto traj_sub = nh.subscribe<trajectory_msgs::MultiDOFJointTrajectory>(
      "/poiplan_node/trajectory", 10, [&](const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& m) {
        rx.trajectories.push_back(*m);
        rx.trajectory_wall.push_back(ros::WallTime::now());
      });
  std::optional<poiplan::sim::QuadrotorModel> model;  // created below, before any spin
  auto setpoint_sub = nh.subscribe<trajectory_msgs::MultiDOFJointTrajectory>(
      "/poiplan_node/setpoint", 100, [&](const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& m) {
        if (m->points.empty() || m->points[0].transforms.empty()) return;
        const auto& pt = m->points[0];
        const auto& t = pt.transforms[0];
        const Eigen::Quaterniond q(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z);
        const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
        const double yaw = std::atan2(R(1, 0), R(0, 0));
        if (rx.setpoints == 0) {
          rx.first_yaw_error = std::abs(poiplan::wrapAngle(yaw - model->yaw()));
        } else if (m->header.stamp > rx.setpoint_stamp) {
          const double rate = std::abs(poiplan::wrapAngle(yaw - rx.setpoint_yaw)) /
                              (m->header.stamp - rx.setpoint_stamp).toSec();
          rx.max_yaw_rate = std::max(rx.max_yaw_rate, rate);
          if (leg) leg->peak_yaw_rate = std::max(leg->peak_yaw_rate, rate);
        }
        poiplan::State ref;
        ref.p = fromMsg(t.translation);
        if (!pt.velocities.empty()) ref.v = fromMsg(pt.velocities[0].linear);
        if (!pt.accelerations.empty()) ref.a = fromMsg(pt.accelerations[0].linear);
        rx.setpoint = ref;
        if (leg) {
          leg->peak_ref_speed = std::max(leg->peak_ref_speed, ref.v.norm());
          leg->peak_ref_acc = std::max(leg->peak_ref_acc, ref.a.norm());
        }
        rx.setpoint_yaw = yaw;
        rx.setpoint_yaw_rate = pt.velocities.empty() ? 0.0 : pt.velocities[0].angular.z;
        rx.max_published_yaw_rate = std::max(rx.max_published_yaw_rate, std::abs(rx.setpoint_yaw_rate));
        rx.setpoint_stamp = m->header.stamp;
        ++rx.setpoints;
      });
  auto status_sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/poiplan_node/status", 10, [&](const diagnostic_msgs::DiagnosticArrayConstPtr& m) {
        std::map<std::string, std::string> values;  // this message's
        for (const auto& s : m->status)
          for (const auto& kv : s.values) rx.status[kv.key] = values[kv.key] = kv.value;
        if (status_hook) status_hook(values);
      });

  sensor_msgs::CameraInfo info;
  info.header.frame_id = kCameraFrame;
  info.width = W;
  info.height = H;
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  info.K = {fx, 0, cx, 0, fy, cy, 0, 0, 1};
  info.P = {fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0};
  info_pub.publish(info);

  const poiplan::PointList dirs_S = camera.directionsS(0);  // fixed for a camera
  const double goal_heading = std::atan2(goal.y() - start.y(), goal.x() - start.x());
  // --turn: facing away from the goal by issue 22's angle (and the pillar out of view).
  const double start_yaw = poiplan::wrapAngle(goal_heading - (turn ? 2.15 : 0.0));
  model.emplace(fly.quadrotor);
  model->reset(start, start_yaw);
  // The model's acceleration from its velocity differences at the driver's step (the spin
  // loop's, about 1 ms; shorter steps are merged until 1 ms has passed).
  Vec3 v_before = Vec3::Zero(), v_before_step = Vec3::Zero();
  double v_before_age = 0.0, v_before_step_age = 0.0;
  ros::Time model_time = ros::Time::now(), last_odom;
  // Check (b), over every model step.
  double z_lo = start.z(), z_hi = start.z(), flown_clearance = INFINITY, max_tilt = 0.0;
  Vec3 flown_where = start;
  Vec3 p = start;
  std::size_t frames = 0;
  ros::Time last_frame_stamp;
  const auto publishOdometry = [&](const ros::Time& stamp) {
    nav_msgs::Odometry odom;
    odom.header.stamp = stamp;
    odom.header.frame_id = data_frame;
    odom.child_frame_id = "base_link";
    const Eigen::Matrix3d& R = model->attitude();
    const Eigen::Quaterniond q(R);
    odom.pose.pose.position.x = p.x();
    odom.pose.pose.position.y = p.y();
    odom.pose.pose.position.z = p.z();
    odom.pose.pose.orientation.w = q.w();
    odom.pose.pose.orientation.x = q.x();
    odom.pose.pose.orientation.y = q.y();
    odom.pose.pose.orientation.z = q.z();
    // nav_msgs/Odometry: the twist is in the child frame (the body).
    const Vec3 v_B = R.transpose() * model->velocity();
    const Vec3& w_B = model->bodyRates();
    odom.twist.twist.linear.x = v_B.x();
    odom.twist.twist.linear.y = v_B.y();
    odom.twist.twist.linear.z = v_B.z();
    odom.twist.twist.angular.x = w_B.x();
    odom.twist.twist.angular.y = w_B.y();
    odom.twist.twist.angular.z = w_B.z();
    odom_pub.publish(odom);
    last_odom = stamp;
  };
  // Steps the model to now along the last setpoint (at rest at the start before the first).
  const auto advance = [&] {
    const ros::Time now = ros::Time::now();
    const double dt = (now - model_time).toSec();
    if (dt <= 0.0) return now;
    model_time = now;
    poiplan::State hold;
    hold.p = start;
    // Between setpoints the controller turns on at the last one's yaw rate (at most 0.1 s), as a
    // controller that runs faster than its setpoints does: the yaw reference is no staircase.
    const double since = std::clamp((now - rx.setpoint_stamp).toSec(), 0.0, 0.1);
    model->step(dt, rx.setpoint ? *rx.setpoint : hold,
                rx.setpoint ? rx.setpoint_yaw + rx.setpoint_yaw_rate * since : start_yaw,
                rx.setpoint ? rx.setpoint_yaw_rate : 0.0);
    p = model->position();
    if (leg) {
      const Vec3& v = model->velocity();
      const double c = world->clearance(p);
      ++leg->steps;
      leg->min_clearance = std::min(leg->min_clearance, c);
      const bool colliding = c < vehicle.radius;
      if (colliding && !leg->in_collision) ++leg->collisions;
      leg->in_collision = colliding;
      leg->z_lo = std::min(leg->z_lo, p.z());
      leg->z_hi = std::max(leg->z_hi, p.z());
      if (!workspace.contains(p)) ++leg->outside_workspace;
      leg->peak_speed = std::max(leg->peak_speed, v.norm());
    }
    v_before_age += dt;
    if (v_before_age >= 0.001) {
      const Vec3& v = model->velocity();
      if (leg) leg->peak_acc = std::max(leg->peak_acc, (v - v_before).norm() / v_before_age);
      v_before = v;
      v_before_age = 0.0;
    }
    v_before_step_age += dt;
    if (v_before_step_age >= fly.step) {
      const Vec3& v = model->velocity();
      if (leg) leg->peak_acc_step = std::max(leg->peak_acc_step, (v - v_before_step).norm() / v_before_step_age);
      v_before_step = v;
      v_before_step_age = 0.0;
    }
    z_lo = std::min(z_lo, p.z());
    z_hi = std::max(z_hi, p.z());
    max_tilt = std::max(max_tilt, model->tilt());
    if (const double c = world->clearance(p); c < flown_clearance) {
      flown_clearance = c;
      flown_where = p;
    }
    if ((now - last_odom).toSec() >= 0.02) publishOdometry(now);
    return now;
  };
  // One frame at the vehicle's pose: TF, odometry, camera info and the depth image, one stamp.
  const auto publishFrame = [&] {
    const ros::Time stamp = advance();
    // The sensor at the body's origin along its axes (x forward, y left, z up).
    Eigen::Isometry3d T_W_S = Eigen::Isometry3d::Identity();
    T_W_S.translation() = p;
    T_W_S.linear() = model->attitude();
    Eigen::Matrix3d R_C_S;  // S (x forward, y left, z up) in the optical frame C
    R_C_S << 0, -1, 0, 0, 0, -1, 1, 0, 0;
    const Eigen::Quaterniond q(Eigen::Matrix3d(T_W_S.linear() * R_C_S.transpose()));
    geometry_msgs::TransformStamped t;
    t.header.stamp = stamp;
    t.header.frame_id = "world";
    t.child_frame_id = kCameraFrame;
    t.transform.translation.x = p.x();
    t.transform.translation.y = p.y();
    t.transform.translation.z = p.z();
    t.transform.rotation.w = q.w();
    t.transform.rotation.x = q.x();
    t.transform.rotation.y = q.y();
    t.transform.rotation.z = q.z();
    if (broadcast_tf) tf.sendTransform(t);
    publishOdometry(stamp);
    const poiplan::sim::SensorScan scan = camera.capture(world->raycast, T_W_S);
    if (cloud_frames) {
      // The returns in the world frame; pixels without one are left out, as simulators do.
      sensor_msgs::PointCloud2 cloud;
      cloud.header.stamp = stamp;
      cloud.header.frame_id = data_frame;
      sensor_msgs::PointCloud2Modifier modifier(cloud);
      modifier.setPointCloud2FieldsByString(1, "xyz");
      std::size_t n = 0;
      for (const double r : scan.ranges) n += std::isfinite(r) ? 1 : 0;
      modifier.resize(n);
      sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
      for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
        if (!std::isfinite(scan.ranges[i])) continue;
        const Vec3 point = T_W_S * (dirs_S[i] * scan.ranges[i]);
        *x = static_cast<float>(point.x());
        *y = static_cast<float>(point.y());
        *z = static_cast<float>(point.z());
        ++x, ++y, ++z;
      }
      cloud_pub.publish(cloud);
      last_frame_stamp = stamp;
      ++frames;
      return;
    }
    sensor_msgs::Image image;
    image.header.stamp = stamp;
    image.header.frame_id = kCameraFrame;
    image.width = W;
    image.height = H;
    image.encoding = sensor_msgs::image_encodings::TYPE_32FC1;
    image.step = W * 4;
    image.data.resize(static_cast<std::size_t>(image.step) * H);
    for (int i = 0; i < W * H; ++i) {
      // z-depth along the optical axis (x of S); no return: 0, as cameras publish.
      const float d = std::isfinite(scan.ranges[i])
                          ? static_cast<float>(scan.ranges[i] * dirs_S[i].x())
                          : 0.0f;
      std::memcpy(image.data.data() + 4 * i, &d, 4);
    }
    info.header.stamp = stamp;
    info_pub.publish(info);
    image_pub.publish(image);
    last_frame_stamp = stamp;
    ++frames;
  };
  // Frames at fly.rate; between them the driver spins every millisecond, so that it sees a
  // message about when it arrives (the latencies it prints).
  const ros::WallDuration period(1.0 / fly.sensor_rate_hz);
  const auto waitFor = [&](const std::string& what, const std::function<bool()>& done,
                           double timeout_s = kTimeoutS) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok()) {
      publishFrame();
      const ros::WallTime next = ros::WallTime::now() + period;
      while (ros::ok() && ros::WallTime::now() < next) {
        advance();
        ros::spinOnce();
        if (done()) return true;
        ros::WallDuration(0.001).sleep();
      }
      if (ros::WallTime::now() > deadline) {
        std::fprintf(stderr, "FAIL: no %s within %.0f s\n", what.c_str(), timeout_s);
        return false;
      }
    }
    return false;
  };

  // Checks (a) and (b), judged at the end of every pass that flew; all failures are printed.
  const auto flightChecks = [&] {
    int failures = 0;
    std::printf("flight: %zu setpoints; max setpoint yaw rate %.3f rad/s over their stamps "
                "(published angular.z up to %.3f, limit fly.max_yaw_rate %.3f); first setpoint's "
                "yaw %.3f rad from the vehicle's heading; altitude %.3f..%.3f m (start %.3f); "
                "flown true clearance %.3f m at (%.2f, %.2f, %.2f); max tilt %.3f rad; mixer "
                "saturated %zu substeps\n",
                rx.setpoints, rx.max_yaw_rate, rx.max_published_yaw_rate, fly.yaw.max_rate,
                rx.first_yaw_error, z_lo, z_hi, start.z(), flown_clearance, flown_where.x(),
                flown_where.y(), flown_where.z(), max_tilt, model->saturatedSubsteps());
    failures += yawFailures(rx, fly);
    if (z_lo < start.z() - 0.3 || z_hi > start.z() + 0.3) {
      std::fprintf(stderr, "FAIL (b): the flown altitude left start +- 0.3 m: %.3f..%.3f m "
                   "(start %.3f)\n", z_lo, z_hi, start.z());
      ++failures;
    }
    if (!(flown_clearance >= vehicle.radius)) {
      std::fprintf(stderr, "FAIL (b): the flown path's true clearance %.3f m at (%.2f, %.2f, "
                   "%.2f) is below the vehicle's radius %.3f m\n", flown_clearance,
                   flown_where.x(), flown_where.y(), flown_where.z(), vehicle.radius);
      ++failures;
    }
    return failures;
  };

  if (forest_legs > 0) {
    // The node's attempts, one status message each (finishAttempt publishes one per attempt;
    // the status timer repeats the last): new ones go to the leg being flown.
    std::size_t seen_attempts = 0, seen_replans = 0;
    status_hook = [&](const std::map<std::string, std::string>& values) {
      const auto attempts_it = values.find("attempts"), replans_it = values.find("replans");
      if (attempts_it == values.end() || replans_it == values.end()) return;
      const std::size_t attempts = std::stoul(attempts_it->second);
      const std::size_t replans = std::stoul(replans_it->second);
      if (attempts > seen_attempts) {
        if (leg) {
          const std::size_t n = attempts - seen_attempts;
          leg->attempts += n;
          leg->failed += (attempts - replans) - (seen_attempts - seen_replans);
          leg->unseen += n - 1;  // attempts whose own status did not reach the driver
          const auto fb = values.find("search_fallback");
          if (fb != values.end() && fb->second == "true") ++leg->fallbacks;
          const auto cpu = values.find("plan_cpu_ms");
          if (cpu != values.end()) leg->plan_cpu_ms.push_back(std::stod(cpu->second));
        }
        seen_attempts = attempts;
        seen_replans = replans;
      }
      const auto st = values.find("status");
      if (leg && attempts > leg->attempts_before && st != values.end() && st->second == "reached_goal")
        leg->node_reached = true;
    };
    if (!waitFor("status with 3 mapped frames from the node", [&] {
          return rx.status.count("frames") && std::stoul(rx.status["frames"]) >= 3;
        }))
      return 1;
    int failures = 0;
    for (std::size_t i = 0; i < legs.size(); ++i) {
      leg = &legs[i];
      leg->attempts_before = seen_attempts;
      geometry_msgs::PoseStamped g;
      g.header.stamp = ros::Time::now();
      g.header.frame_id = "world";
      g.pose.position.x = leg->to.x();
      g.pose.position.y = leg->to.y();
      g.pose.position.z = leg->to.z();
      g.pose.orientation.w = 1.0;
      const ros::Time sent = ros::Time::now();
      goal_pub.publish(g);
      const bool done = waitFor("reached_goal for leg " + std::to_string(i + 1), [&] {
        return leg->node_reached && (p - leg->to).norm() <= fly.goal_tolerance + 0.1;
      }, kLegTimeoutS);
      leg->time_s = (ros::Time::now() - sent).toSec();
      leg->reached = done;
      if (!done) {
        std::fprintf(stderr, "FAIL: leg %zu from (%.2f, %.2f) to (%.2f, %.2f) not reached: the "
                     "vehicle at (%.2f, %.2f, %.2f), %.2f m from the goal; node status '%s', "
                     "event '%s', message '%s'\n", i + 1, leg->from.x(), leg->from.y(),
                     leg->to.x(), leg->to.y(), p.x(), p.y(), p.z(), (p - leg->to).norm(),
                     rx.status["status"].c_str(), rx.status["event"].c_str(),
                     rx.status["message"].c_str());
        ++failures;
      }
      if (!ros::ok()) return 1;
    }
    leg = nullptr;
    // The table: one row per leg, then all of them.
    Leg all;
    std::vector<double> cpu_all, min_clearances;
    std::size_t reached = 0;
    for (const Leg& l : legs) {
      reached += l.reached ? 1 : 0;
      all.steps += l.steps;
      all.collisions += l.collisions;
      all.outside_workspace += l.outside_workspace;
      all.min_clearance = std::min(all.min_clearance, l.min_clearance);
      all.z_lo = std::min(all.z_lo, l.z_lo);
      all.z_hi = std::max(all.z_hi, l.z_hi);
      all.peak_speed = std::max(all.peak_speed, l.peak_speed);
      all.peak_acc = std::max(all.peak_acc, l.peak_acc);
      all.peak_acc_step = std::max(all.peak_acc_step, l.peak_acc_step);
      all.peak_yaw_rate = std::max(all.peak_yaw_rate, l.peak_yaw_rate);
      all.peak_ref_speed = std::max(all.peak_ref_speed, l.peak_ref_speed);
      all.peak_ref_acc = std::max(all.peak_ref_acc, l.peak_ref_acc);
      all.attempts += l.attempts;
      all.failed += l.failed;
      all.fallbacks += l.fallbacks;
      all.unseen += l.unseen;
      all.time_s += l.time_s;
      cpu_all.insert(cpu_all.end(), l.plan_cpu_ms.begin(), l.plan_cpu_ms.end());
      min_clearances.push_back(l.min_clearance);
    }
    std::printf("forest: %zu legs in %s (%zu cylinders, %zu rings); workspace [%.2f %.2f %.2f].."
                "[%.2f %.2f %.2f]; limits max_vel %.2f m/s, max_acc %.2f m/s^2, max_yaw_rate "
                "%.3f rad/s, radius %.2f m\n", legs.size(), scene.description.c_str(),
                scene.cylinders.size(), scene.rings.size(), workspace.min().x(),
                workspace.min().y(), workspace.min().z(), workspace.max().x(), workspace.max().y(),
                workspace.max().z(), vehicle.max_vel, vehicle.max_acc, fly.yaw.max_rate,
                vehicle.radius);
    std::printf("%-4s %-29s %5s %5s %-4s %6s %4s %6s %-11s %4s %5s %5s %5s %5s %5s %4s %4s %4s "
                "%7s %7s\n", "leg", "from -> to", "len", "line", "ok", "time", "coll", "clr",
                "z range", "out", "v", "a", "v_ref", "a_ref", "yaw_r", "att", "fail", "fb",
                "cpu_med", "cpu_p90");
    const auto row = [&](const std::string& name, const std::string& what, double length,
                         double line, const std::string& ok, const Leg& l,
                         const std::vector<double>& cpu) {
      const auto stats = poiplan::sim::timingStats(cpu);
      std::printf("%-4s %-29s %5.1f %5.2f %-4s %6.1f %4zu %6.3f %5.2f-%5.2f %4zu %5.2f %5.2f %5.2f "
                  "%5.2f %5.2f %4zu %4zu %4zu %7.1f %7.1f\n", name.c_str(), what.c_str(), length,
                  line, ok.c_str(), l.time_s, l.collisions, l.min_clearance, l.z_lo, l.z_hi,
                  l.outside_workspace, l.peak_speed, l.peak_acc, l.peak_ref_speed, l.peak_ref_acc,
                  l.peak_yaw_rate, l.attempts, l.failed, l.fallbacks, stats.median, stats.p90);
    };
    double total_length = 0.0;
    for (std::size_t i = 0; i < legs.size(); ++i) {
      const Leg& l = legs[i];
      char what[64];
      std::snprintf(what, sizeof what, "(%5.1f,%5.1f)->(%5.1f,%5.1f)", l.from.x(), l.from.y(),
                    l.to.x(), l.to.y());
      total_length += (l.to - l.from).norm();
      row(std::to_string(i + 1), what, (l.to - l.from).norm(), l.line_clearance,
          l.reached ? "yes" : "NO", l, l.plan_cpu_ms);
    }
    row("all", "", total_length, NAN, std::to_string(reached) + "/" + std::to_string(legs.size()),
        all, cpu_all);
    const auto cpu = poiplan::sim::timingStats(cpu_all);
    const auto clr = poiplan::sim::timingStats(min_clearances);
    const auto pct = [](std::size_t a, std::size_t b) { return b ? 100.0 * a / b : 0.0; };
    std::printf("measured (not judged): peak speed %.3f m/s = %.1f %% of max_vel (reference %.3f); "
                "peak acceleration %.3f m/s^2 = %.1f %% of max_acc (over fly.step %.3f s: %.3f; "
                "reference %.3f); failed "
                "replans %zu of %zu attempts = %.1f %%; search-only fallbacks %zu = %.1f %%; "
                "plan_cpu_ms median %.1f, p90 %.1f, max %.1f over %zu attempts (%zu attempts' "
                "status not seen); min true clearance per leg median %.3f m, worst %.3f m; "
                "altitude %.3f..%.3f m; %.1f s of flight for %.1f m of legs\n",
                all.peak_speed, 100.0 * all.peak_speed / vehicle.max_vel, all.peak_ref_speed,
                all.peak_acc, 100.0 * all.peak_acc / vehicle.max_acc, fly.step, all.peak_acc_step,
                all.peak_ref_acc, all.failed,
                all.attempts, pct(all.failed, all.attempts), all.fallbacks,
                pct(all.fallbacks, all.attempts), cpu.median, cpu.p90, cpu.max, cpu.count,
                all.unseen, clr.median, all.min_clearance,
                all.z_lo, all.z_hi, all.time_s, total_length);
    // The verdicts.
    if (reached != legs.size()) {
      std::fprintf(stderr, "FAIL: %zu of %zu legs reached\n", reached, legs.size());
    }
    if (all.collisions > 0) {
      std::fprintf(stderr, "FAIL: %zu collisions (entries into a true clearance below the radius "
                   "%.2f m; least %.3f m)\n", all.collisions, vehicle.radius, all.min_clearance);
      ++failures;
    }
    if (all.outside_workspace > 0) {
      std::fprintf(stderr, "FAIL: %zu model steps outside the workspace box\n", all.outside_workspace);
      ++failures;
    }
    failures += yawFailures(rx, fly);
    if (failures > 0) return 1;
    std::printf("PASS\n");
    return 0;
  }

  if (foreign_frame) {
    // Clouds and odometry in 'map', which nothing puts on TF: the node must refuse both.
    if (!waitFor("status with 5 refused frames and 5 dropped odometry messages", [&] {
          // A frame inserted ends the wait at once: the verdict below fails on it.
          if (rx.status.count("frames") && rx.status["frames"] != "0") return true;
          return rx.status.count("refused_frames") && std::stoul(rx.status["refused_frames"]) >= 5 &&
                 rx.status.count("refused_odometry") && std::stoul(rx.status["refused_odometry"]) >= 5;
        }))
      return 1;
    const std::string refusal = rx.status["last_refusal"];
    std::printf("foreign frame: %zu clouds sent; node: frames %s, refused_frames %s, "
                "refused_odometry %s; last_refusal: %s\n", frames, rx.status["frames"].c_str(),
                rx.status["refused_frames"].c_str(), rx.status["refused_odometry"].c_str(),
                refusal.c_str());
    if (rx.status["frames"] != "0")
      return fail("the node inserted " + rx.status["frames"] + " clouds in frame 'map' that TF "
                  "does not know (it must refuse them)");
    if (refusal.find("'map'") == std::string::npos || refusal.find("~frame_id") == std::string::npos)
      return fail("the status's last_refusal does not name the frame 'map' and ~frame_id: " + refusal);
    std::printf("PASS\n");
    return 0;
  }

  // 1. Map a few frames, then the goal behind the pillar.
  if (!waitFor("status with 3 mapped frames from the node", [&] {
        return rx.status.count("frames") && std::stoul(rx.status["frames"]) >= 3;
      }))
    return 1;
  if (hostile) {
    // Each malformed message: dropped, counted, and named (topic and field) in the status.
    const auto dropped = [&](const std::string& what, const std::function<void()>& send,
                             const std::string& topic, const std::string& field) {
      const std::size_t before =
          rx.status.count("dropped_messages") ? std::stoul(rx.status["dropped_messages"]) : 0;
      send();
      const bool ok = waitFor("drop of " + what, [&] {
        return rx.status.count("dropped_messages") &&
               std::stoul(rx.status["dropped_messages"]) > before;
      });
      const std::string last = rx.status["last_drop"];
      if (!ok) return false;
      if (last.find(topic) == std::string::npos || last.find(field) == std::string::npos) {
        std::fprintf(stderr,
                     "FAIL: %s: last_drop '%s' does not name the topic '%s' and the field '%s'\n",
                     what.c_str(), last.c_str(), topic.c_str(), field.c_str());
        return false;
      }
      std::printf("hostile: %s dropped: %s\n", what.c_str(), last.c_str());
      return true;
    };
    sensor_msgs::PointCloud2 bad_cloud;
    bad_cloud.header.frame_id = "world";
    sensor_msgs::PointCloud2Modifier(bad_cloud).setPointCloud2FieldsByString(1, "xyz");
    bad_cloud.width = 100;
    bad_cloud.height = 1;
    bad_cloud.row_step = bad_cloud.width * bad_cloud.point_step;
    bad_cloud.data.assign(5 * bad_cloud.point_step + 3, 0);  // 5 points' worth, not 100
    sensor_msgs::PointCloud2 bad_offset = bad_cloud;
    bad_offset.data.assign(static_cast<std::size_t>(bad_cloud.row_step), 0);
    bad_offset.fields[2].offset = bad_offset.point_step - 2;
    sensor_msgs::Image bad_step;
    bad_step.header.frame_id = kCameraFrame;
    bad_step.width = W;
    bad_step.height = H;
    bad_step.encoding = sensor_msgs::image_encodings::TYPE_32FC1;
    bad_step.step = W * 2;  // below width x 4 bytes
    bad_step.data.assign(static_cast<std::size_t>(bad_step.step) * H, 0);
    sensor_msgs::CameraInfo zero_focal = info;
    zero_focal.K = {0, 0, 0, 0, 0, 0, 0, 0, 1};
    nav_msgs::Odometry nan_odom;
    nan_odom.header.frame_id = "world";
    nan_odom.pose.pose.position.x = std::nan("");
    nan_odom.pose.pose.orientation.w = 1.0;
    const bool all_dropped =
        dropped(
            "a cloud shorter than its rows",
            [&] {
              bad_cloud.header.stamp = ros::Time::now();
              cloud_pub.publish(bad_cloud);
            },
            "/cloud", "data") &&
        dropped(
            "a cloud with z past point_step",
            [&] {
              bad_offset.header.stamp = ros::Time::now();
              cloud_pub.publish(bad_offset);
            },
            "/cloud", "fields[z].offset") &&
        dropped(
            "a depth image with step < width",
            [&] {
              bad_step.header.stamp = ros::Time::now();
              image_pub.publish(bad_step);
            },
            "/camera/depth/image_rect_raw", "step") &&
        dropped(
            "CameraInfo with zero focal lengths", [&] { info_pub.publish(zero_focal); },
            "/camera/depth/camera_info", "K") &&
        dropped(
            "NaN odometry",
            [&] {
              nan_odom.header.stamp = ros::Time::now();
              odom_pub.publish(nan_odom);
            },
            "/odom", "pose.pose.position");
    if (!all_dropped) return 1;
    // Goals that cannot be flown to: refused in the status, the node keeps going.
    const auto refusedGoal = [&](const std::string& what, const Vec3& at,
                                 const std::string& status) {
      const std::size_t before =
          rx.status.count("refused_goals") ? std::stoul(rx.status["refused_goals"]) : 0;
      geometry_msgs::PoseStamped bad;
      bad.header.stamp = ros::Time::now();
      bad.header.frame_id = "world";
      bad.pose.position.x = at.x();
      bad.pose.position.y = at.y();
      bad.pose.position.z = at.z();
      bad.pose.orientation.w = 1.0;
      goal_pub.publish(bad);
      if (!waitFor("refusal of " + what, [&] {
            return rx.status.count("refused_goals") &&
                   std::stoul(rx.status["refused_goals"]) > before;
          }))
        return false;
      if (rx.status["status"] != status) {
        std::fprintf(stderr, "FAIL: %s: status '%s', expected '%s' (%s)\n", what.c_str(),
                     rx.status["status"].c_str(), status.c_str(),
                     rx.status["last_goal_refusal"].c_str());
        return false;
      }
      std::printf("hostile: %s refused: %s\n", what.c_str(),
                  rx.status["last_goal_refusal"].c_str());
      return true;
    };
    // Just inside the pillar's face toward the start: seen by the camera by now.
    const Vec3 face = pillar.axis + (start - pillar.axis).normalized() * (pillar.radius - 0.05);
    const Vec3 in_pillar(face.x(), face.y(), start.z());
    if (!refusedGoal("a NaN goal", Vec3(std::nan(""), 0.0, 1.0), "goal_refused") ||
        !refusedGoal("a goal at 1e30 m", Vec3(1e30, 0.0, 1.0), "goal_outside_map") ||
        !refusedGoal("a goal inside the pillar", in_pillar, "goal_in_obstacle"))
      return 1;
    if (rx.trajectories.size() != 0) return fail("a refused goal was planned to");
  }
  geometry_msgs::PoseStamped g;
  g.header.stamp = ros::Time::now();
  g.header.frame_id = "world";
  g.pose.position.x = goal.x();
  g.pose.position.y = goal.y();
  g.pose.position.z = goal.z();
  g.pose.orientation.w = 1.0;
  const ros::WallTime goal_sent = ros::WallTime::now();
  goal_pub.publish(g);
  if (!waitFor("trajectory after the goal", [&] { return !rx.trajectories.empty(); })) return 1;
  const auto first = rx.trajectories.front();
  const double driver_goal_ms = (rx.trajectory_wall.front() - goal_sent).toSec() * 1e3;
  if (first.points.size() < 2) return fail("the first trajectory has fewer than 2 points");
  Vec3 where;
  const double c1 = minClearance(first, *world, 0.0, &where);
  // With --turn the first plan had no sight of the pillar (unknown space is free): printed only.
  std::printf("first trajectory: %zu points over %.2f s from (%.2f, %.2f, %.2f) to (%.2f, %.2f, "
              "%.2f); min true clearance %.3f m at (%.2f, %.2f, %.2f)\n",
              first.points.size(), first.points.back().time_from_start.toSec(), pointAt(first, 0).x(),
              pointAt(first, 0).y(), pointAt(first, 0).z(), pointAt(first, first.points.size() - 1).x(),
              pointAt(first, first.points.size() - 1).y(), pointAt(first, first.points.size() - 1).z(),
              c1, where.x(), where.y(), where.z());
  if (!turn && !(c1 >= vehicle.radius))
    return fail("the first trajectory collides with the scene: clearance " + std::to_string(c1) +
                " m < vehicle radius");
  if ((pointAt(first, 0) - start).norm() > 0.05) return fail("the first trajectory does not start at the vehicle");
  // It gets past the pillar toward the goal (the local goal is at most fly.horizon ahead).
  if (pointAt(first, first.points.size() - 1).x() <= pillar.axis.x() + pillar.radius)
    return fail("the first trajectory does not get past the pillar");
  // Wait for the status to carry the node's own timing of this plan.
  if (!waitFor("status with the goal's timing", [&] {
        return rx.status.count("goal_to_trajectory_ms") && std::stod(rx.status["goal_to_trajectory_ms"]) >= 0.0;
      }))
    return 1;
  const std::string node_goal_ms = rx.status["goal_to_trajectory_ms"];
  const std::string node_plan_ms = rx.status["plan_ms"];

  if (hostile) {
    // Frames stop while the vehicle flies (odometry goes on): after ~frame_timeout the node
    // must brake to a hover; the silence lasts until the setpoints are at rest (at most 8 s).
    if (!waitFor("setpoints faster than 0.5 m/s", [&] { return rx.setpoint && rx.setpoint->v.norm() > 0.5; }))
      return 1;
    const ros::WallTime silent_from = ros::WallTime::now();
    const double speed_before = rx.setpoint ? rx.setpoint->v.norm() : 0.0;
    bool hovered = false, at_rest = false;
    while (ros::ok() && !(hovered && at_rest) &&
           (ros::WallTime::now() - silent_from).toSec() < 8.0) {
      advance();
      ros::spinOnce();
      hovered = hovered || rx.status["status"] == "hover_no_frames";
      at_rest = rx.setpoint && rx.setpoint->v.norm() < 0.05;
      ros::WallDuration(0.001).sleep();
    }
    if (!hovered)
      return fail(
          "the frames stopped for 8 s and the node did not report hover_no_frames (status '" +
          rx.status["status"] + "')");
    if (!at_rest) return fail("the frames stopped for 8 s and the setpoints did not come to rest");
    std::printf(
        "hostile: frames stopped: status hover_no_frames (frame_timeouts %s), setpoints from "
        "%.2f m/s to rest within %.1f s of silence\n",
        rx.status["frame_timeouts"].c_str(), speed_before,
        (ros::WallTime::now() - silent_from).toSec());
    // The frames come back: the node must fly on and reach the goal.
    if (!waitFor("status reached_goal after the frames came back",
                 [&] { return rx.status["status"] == "reached_goal"; })) {
      flightChecks();
      return 1;
    }
    std::printf(
        "hostile: frames back: reached the goal with the vehicle at (%.2f, %.2f, %.2f); node "
        "alive, "
        "dropped_messages %s, refused_goals %s\n",
        p.x(), p.y(), p.z(), rx.status["dropped_messages"].c_str(),
        rx.status["refused_goals"].c_str());
    if (flightChecks() > 0) return 1;
    std::printf("PASS\n");
    return 0;
  }

  if (turn) {
    // Fly to the goal: the node replans as the camera turns toward the pillar.
    if (!waitFor("status reached_goal", [&] { return rx.status["status"] == "reached_goal"; }))
    {
      flightChecks();
      return 1;
    }
    std::printf("turn: reached the goal (node) with the vehicle at (%.2f, %.2f, %.2f), %zu "
                "trajectories, %s attempts; measured: goal to first trajectory %s ms (node), "
                "%.1f ms (driver)\n", p.x(), p.y(), p.z(), rx.trajectories.size(),
                rx.status["attempts"].c_str(), node_goal_ms.c_str(), driver_goal_ms);
    if (flightChecks() > 0) return 1;
    std::printf("PASS\n");
    return 0;
  }

  // 2. A second pillar on the current trajectory ~2.5 m ahead of the vehicle along its path.
  const auto& current = rx.trajectories.back();
  const double t_now = (ros::Time::now() - current.header.stamp).toSec();
  std::optional<Vec3> ahead;
  double along = 0.0;
  for (std::size_t i = 1; i < current.points.size() && !ahead; ++i) {
    if (current.points[i].time_from_start.toSec() < t_now) continue;
    along += (pointAt(current, i) - pointAt(current, i - 1)).norm();
    if (along >= 2.5 && (pointAt(current, i) - p).norm() >= 2.0) ahead = pointAt(current, i);
  }
  if (!ahead) return fail("the trajectory has no point 2.5 m ahead of the vehicle for the new obstacle");
  poiplan::sim::Cylinder second = pillar;
  second.axis = *ahead;
  second.radius = 0.3;
  poiplan::sim::Scene changed = scene;
  changed.cylinders.push_back(second);
  // No frame in flight when the obstacle appears: wait (without frames, so without replans)
  // until the node reports the last frame sent as mapped. A trajectory stamped later was
  // then planned on frames that show the obstacle.
  {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(kTimeoutS);
    const std::string last = std::to_string(last_frame_stamp.toNSec());
    while (ros::ok() && rx.status["last_frame_stamp_ns"] != last) {
      if (ros::WallTime::now() > deadline) return fail("the node did not report the last frame mapped");
      advance();
      ros::spinOnce();
      ros::WallDuration(0.01).sleep();
    }
  }
  world = std::make_shared<const FlightWorld>(changed);
  const std::size_t frames_before = frames;
  const ros::Time obstacle_stamp = ros::Time::now();
  const ros::WallTime obstacle_shown = ros::WallTime::now();
  std::size_t index = 0;
  const auto replannedSince = [&] {
    for (std::size_t i = 0; i < rx.trajectories.size(); ++i)
      if (rx.trajectories[i].header.stamp > obstacle_stamp) {
        index = i;
        return true;
      }
    return false;
  };
  if (!waitFor("new trajectory after the new obstacle", replannedSince)) return 1;
  const std::size_t trajectories_before = index;
  const auto& replanned = rx.trajectories[trajectories_before];
  const double obstacle_ms = (rx.trajectory_wall[trajectories_before] - obstacle_shown).toSec() * 1e3;
  const std::size_t frames_until = frames - frames_before;  // sent until it came, that one included
  ros::spinOnce();
  const double c2 = minClearance(replanned, *world, 0.0, &where);
  std::printf("new obstacle at (%.2f, %.2f): republished while frame %zu showing it was the last sent, %.1f ms after the first (frame period "
              "%.1f ms), event '%s'; min true clearance %.3f m at (%.2f, %.2f, %.2f)\n",
              second.axis.x(), second.axis.y(), frames_until, obstacle_ms, 1e3 / fly.sensor_rate_hz,
              rx.status["event"].c_str(), c2, where.x(), where.y(), where.z());
  // The verdict is the new pillar's true clearance: the trajectory must avoid what made the node
  // replan. Against the whole scene it is printed only: it may pass parts of the first pillar
  // the camera has not seen yet (unknown space is free for the planner, as in `poiplan fly`).
  double c_new = INFINITY;
  for (std::size_t i = 0; i + 1 < replanned.points.size(); ++i) {
    const Vec3 pa = pointAt(replanned, i), pb = pointAt(replanned, i + 1);
    const int n = std::max(1, static_cast<int>(std::ceil((pb - pa).norm() / 0.01)));
    for (int k = 0; k <= n; ++k) c_new = std::min(c_new, second.distance(pa + (pb - pa) * (static_cast<double>(k) / n)));
  }
  std::printf("after the new obstacle: true clearance %.3f m from it\n", c_new);
  if (!(c_new >= vehicle.radius))
    return fail("the trajectory after the new obstacle collides with it: clearance " +
                std::to_string(c_new) + " m < vehicle radius");
  std::printf("measured: goal to first trajectory %s ms (node: goal received to trajectory "
              "published; plan %s ms), %.1f ms (driver: goal sent to trajectory received); new "
              "obstacle to republish %.1f ms (driver: first frame showing it sent to trajectory "
              "received)\n",
              node_goal_ms.c_str(), node_plan_ms.c_str(), driver_goal_ms, obstacle_ms);
  if (flightChecks() > 0) return 1;
  std::printf("PASS\n");
  return 0;
}
