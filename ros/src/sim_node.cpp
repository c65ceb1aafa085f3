// SPDX-License-Identifier: BSD-3-Clause
// gvdtg_sim_node: the library's simulator as a ROS 1 node on simulated time. It is the clock
// (/clock), the robot (/odom, TF, /scan), a SLAM node (/map growing with what was seen,
// /map_updates) and an ideal move_base (action server and move_base_simple/goal). The simulation
// itself lives in gvdtg_ros/sim_robot.hpp; this file converts and publishes.
// Exit codes: 0 on shutdown, 2 on invalid parameters or input files, 1 on any other start-up error.
#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <map_msgs/OccupancyGridUpdate.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "gvdtg/common/error.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg/io/params_file.hpp"
#include "gvdtg_ros/conversions.hpp"
#include "gvdtg_ros/sim_robot.hpp"
#include "param_read.hpp"

namespace gvdtg::ros1 {
namespace {

using MoveBaseServer = actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>;

// The clock starts here rather than at 0: a zero stamp means "latest" to TF and "no time yet" to
// nodes on simulated time.
constexpr double kEpochS = 1.0;

// Wall time given to subscribers between a step's state and the clock of a lock-step wait [s],
// plus this much per cell of a full map published at that step (a big map takes a while to be
// taken in under load).
constexpr double kSettleS = 0.02;
constexpr double kSettlePerMapCellS = 2e-7;
// Quiet time after the last message of a planning cycle before a lock-step hold ends [wall s].
constexpr double kQuietS = 0.02;
// In lock-step, until the explore node's first planning cycle has answered, every step is a hold
// of this long [wall s]: connecting to the action server and the first map and transform then
// happen at the same simulated time in every run, however long the processes took to start.
constexpr double kStartHoldS = 0.25;

ros::Time stampOf(double t_s) {
  return ros::Time(kEpochS + t_s);
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

struct SimNodeParams {
  std::string map;            ///< ground-truth map YAML (map_server format), required
  std::vector<double> start;  ///< [x, y, yaw]; empty = the map YAML's `start`
  std::string params_file;    ///< library params file ("" = defaults): robot, lidar, mapper, follower, dt
  int seed = 1;               ///< lidar noise seed, >= 0
  double rate = 1.0;          ///< simulated seconds per wall second, > 0 (ignored in lock-step)
  bool lockstep = false;
  double lockstep_period = 1.0;   ///< simulated time between two waits for an answer [s], >= dt
  double lockstep_timeout = 2.0;  ///< longest wait for an answer [wall s], > 0
  double map_period = 2.0;        ///< full /map every this long [s], >= dt
  double map_margin = 2.0;        ///< unknown margin kept around the known part [m], >= 0
  double map_growth = 1.0;        ///< an edge that moves out moves this much further [m], >= 0
  /// A test of the explore node's response to a SLAM loop closure: at this simulated time [s] the
  /// explored cells of correction_block move by correction_offset; < 0 = never.
  double correction_time = -1.0;
  std::vector<double> correction_block;                ///< [x0, y0, x1, y1] in the map frame [m]
  std::vector<double> correction_offset = {0.2, 0.0};  ///< [dx, dy] [m], rounded to whole cells
  std::string global_frame = "map";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  DriveParams drive;

  void validate(double dt) const {
    if (map.empty()) throw InvalidParamsError("~map is not set; give the map YAML path (e.g. maps/S1.yaml)");
    if (!start.empty() && start.size() != 3)
      throw InvalidParamsError("~start has " + std::to_string(start.size()) + " values; expected [x, y, yaw]");
    for (double v : start)
      if (!std::isfinite(v)) throw InvalidParamsError("~start has a value that is not finite");
    if (seed < 0) throw InvalidParamsError("~seed = " + std::to_string(seed) + "; must be >= 0");
    if (!std::isfinite(rate) || rate <= 0.0) throw InvalidParamsError("~rate = " + num(rate) + "; must be > 0");
    if (!std::isfinite(lockstep_period) || lockstep_period < dt - 1e-9)
      throw InvalidParamsError("~lockstep_period = " + num(lockstep_period) + "; must be >= the step " + num(dt) +
                               " s");
    if (!std::isfinite(lockstep_timeout) || lockstep_timeout <= 0.0)
      throw InvalidParamsError("~lockstep_timeout = " + num(lockstep_timeout) + "; must be > 0");
    if (!std::isfinite(map_period) || map_period < dt - 1e-9)
      throw InvalidParamsError("~map_period = " + num(map_period) + "; must be >= the step " + num(dt) + " s");
    if (!std::isfinite(correction_time))
      throw InvalidParamsError("~correction_time is not finite; give a time in s, or < 0 for none");
    if (correction_time >= 0.0) {
      if (correction_block.size() != 4)
        throw InvalidParamsError("~correction_block has " + std::to_string(correction_block.size()) +
                                 " values; expected [x0, y0, x1, y1] (m) with ~correction_time set");
      for (double v : correction_block)
        if (!std::isfinite(v)) throw InvalidParamsError("~correction_block has a value that is not finite");
      if (correction_block[2] <= correction_block[0] || correction_block[3] <= correction_block[1])
        throw InvalidParamsError("~correction_block is empty; expected x0 < x1 and y0 < y1");
      if (correction_offset.size() != 2)
        throw InvalidParamsError("~correction_offset has " + std::to_string(correction_offset.size()) +
                                 " values; expected [dx, dy] (m)");
      for (double v : correction_offset)
        if (!std::isfinite(v)) throw InvalidParamsError("~correction_offset has a value that is not finite");
    }
    if (global_frame.empty() || odom_frame.empty() || base_frame.empty())
      throw InvalidParamsError("~global_frame, ~odom_frame and ~base_frame must not be empty");
    try {
      drive.validate();
    } catch (const InvalidParamsError& e) {
      throw InvalidParamsError(std::string("~") + e.what());
    }
  }
};

SimNodeParams readSimParams(const ros::NodeHandle& nh) {
  SimNodeParams p;
  readParam(nh, "map", p.map, "string");
  readParam(nh, "start", p.start, "list of 3 doubles");
  readParam(nh, "params_file", p.params_file, "string");
  readParam(nh, "seed", p.seed, "int");
  readParam(nh, "rate", p.rate, "double");
  readParam(nh, "lockstep", p.lockstep, "bool");
  readParam(nh, "lockstep_period", p.lockstep_period, "double");
  readParam(nh, "lockstep_timeout", p.lockstep_timeout, "double");
  readParam(nh, "map_period", p.map_period, "double");
  readParam(nh, "map_margin", p.map_margin, "double");
  readParam(nh, "map_growth", p.map_growth, "double");
  readParam(nh, "correction_time", p.correction_time, "double");
  readParam(nh, "correction_block", p.correction_block, "list of 4 doubles");
  readParam(nh, "correction_offset", p.correction_offset, "list of 2 doubles");
  readParam(nh, "global_frame", p.global_frame, "string");
  readParam(nh, "odom_frame", p.odom_frame, "string");
  readParam(nh, "base_frame", p.base_frame, "string");
  readParam(nh, "path_goal_tolerance", p.drive.path_goal_tolerance_m, "double");
  readParam(nh, "path_clearance", p.drive.path_clearance_m, "double");
  readParam(nh, "goal_snap", p.drive.goal_snap_m, "double");
  readParam(nh, "no_progress_timeout", p.drive.no_progress_timeout_s, "double");
  readParam(nh, "no_progress_distance", p.drive.no_progress_distance_m, "double");
  readParam(nh, "no_progress_turn", p.drive.no_progress_turn_rad, "double");
  return p;
}

geometry_msgs::Quaternion yawQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

class SimNode {
 public:
  SimNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), params_(readSimParams(pnh)) {
    io::ParamsFile file;
    if (!params_.params_file.empty()) {
      try {
        file = io::loadParams(params_.params_file);
      } catch (const Error& e) {
        throw InvalidParamsError("~params_file '" + params_.params_file + "': " + e.what());
      }
    }
    sim::SimParams sp = file.sim;
    sp.episode.seed = static_cast<std::uint64_t>(params_.seed < 0 ? 0 : params_.seed);
    params_.validate(sp.episode.dt_s);
    io::LoadedMap loaded;
    try {
      loaded = io::loadMap(params_.map);
    } catch (const Error& e) {
      throw InvalidParamsError("~map '" + params_.map + "': " + e.what());
    }
    Pose2 start;
    if (!params_.start.empty()) {
      start = {params_.start[0], params_.start[1], params_.start[2]};
    } else if (loaded.meta.start) {
      start = *loaded.meta.start;
    } else {
      throw InvalidParamsError("~start is not set and the map '" + params_.map + "' has no `start` key");
    }
    try {
      robot_ = std::make_unique<SimRobot>(loaded.grid, start, sp, params_.drive);
      window_ = std::make_unique<SlamWindow>(params_.map_margin, params_.map_growth, loaded.grid.resolution());
    } catch (const InvalidParamsError& e) {
      throw InvalidParamsError("~map '" + params_.map + "' / ~start / ~params_file: " + e.what());
    }
    const double dt = robot_->dt();
    map_every_ = std::max(1L, std::lround(params_.map_period / dt));
    lockstep_every_ = std::max(1L, std::lround(params_.lockstep_period / dt));
    scan_time_ = 1.0 / sp.lidar.rate_hz;

    bool use_sim_time = false;
    if (!ros::param::get("/use_sim_time", use_sim_time) || !use_sim_time)
      ROS_WARN("gvdtg_sim_node: /use_sim_time is not true; other nodes will not follow /clock");

    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("scan", 5);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 20);
    map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    update_pub_ = nh_.advertise<map_msgs::OccupancyGridUpdate>("map_updates", 20);
    path_pub_ = nh_.advertise<nav_msgs::Path>("sim/path", 1, true);

    // The answers of a planning cycle are small: without TCP_NODELAY each may wait tens of ms for
    // the ACK of the one before, longer than a lock-step hold waits for the next.
    const ros::TransportHints no_delay = ros::TransportHints().tcpNoDelay();
    path_sub_ = nh_.subscribe("gvdtg/path", 2, &SimNode::onPath, this, no_delay);
    frontiers_sub_ = nh_.subscribe("gvdtg/frontiers", 2, &SimNode::onFrontiers, this, no_delay);
    status_sub_ = nh_.subscribe<std_msgs::String>(
        "gvdtg/status", 10, [this](const std_msgs::String::ConstPtr&) { last_activity_ = ros::WallTime::now(); },
        ros::VoidConstPtr(), no_delay);
    simple_goal_sub_ = nh_.subscribe("move_base_simple/goal", 2, &SimNode::onSimpleGoal, this);
    server_ = std::make_unique<MoveBaseServer>(nh_, "move_base", false);
    server_->registerGoalCallback([this] { onActionGoal(); });
    server_->registerPreemptCallback([this] { onActionPreempt(); });
    server_->start();

    geometry_msgs::TransformStamped map_odom;
    map_odom.header.frame_id = params_.global_frame;
    map_odom.child_frame_id = params_.odom_frame;
    map_odom.transform.rotation.w = 1.0;  // ideal localisation: odom never drifts from map
    static_tf_.sendTransform(map_odom);

    ROS_INFO("gvdtg_sim_node: %s (%dx%d cells), start (%.3f, %.3f, %.3f), dt %.3f s, %s", params_.map.c_str(),
             loaded.grid.width(), loaded.grid.height(), start.x, start.y, start.yaw, dt,
             params_.lockstep ? ("lock-step every " + num(params_.lockstep_period) + " s").c_str()
                              : ("rate x" + num(params_.rate)).c_str());
  }

  /// Steps until ROS shuts down or `stop()` returns true.
  void run(const std::function<bool()>& stop) {
    stop_ = stop;
    const double dt = robot_->dt();
    ros::WallTime next = ros::WallTime::now();
    while (ros::ok() && !stop_()) {
      ros::spinOnce();
      if (!corrected_ && params_.correction_time >= 0.0 && robot_->time() >= params_.correction_time - 1e-9)
        correctMap();
      const ros::Time now = stampOf(robot_->time());
      ros::Time::setNow(now);  // this node is the clock: actionlib's stamps follow it
      const std::optional<sim::Scan> scan = robot_->sense();
      publishState(now, scan);
      const bool starting = params_.lockstep && answers_ == 0;
      const bool wait = starting || (params_.lockstep && robot_->step() >= next_wait_step_);
      const std::uint64_t answers = answers_;
      // The clock is what fires the other nodes' timers: let them take in this step's TF, scan
      // and map first, or a planning cycle may see the pose of a step before.
      if (wait) ros::WallDuration(kSettleS + kSettlePerMapCellS * static_cast<double>(map_cells_sent_)).sleep();
      rosgraph_msgs::Clock clock;
      clock.clock = now;
      clock_pub_.publish(clock);
      if (starting) {
        waitForFirstAnswer();
      } else if (wait) {
        waitForAnswer(answers, now);
      } else if (!params_.lockstep) {
        next += ros::WallDuration(dt / params_.rate);
        const ros::WallTime wall = ros::WallTime::now();
        if (next > wall) {
          (next - wall).sleep();
        } else if ((wall - next).toSec() > 1.0) {
          next = wall;  // far behind (machine busy): do not race to catch up
        }
      }
      ros::spinOnce();
      const Point2 before = robot_->pose().position();
      robot_->move();
      distance_m_ += distance(before, robot_->pose().position());
      if (!target_logged_ && robot_->coverage() >= robot_->params().episode.coverage_target) {
        target_logged_ = true;  // the CLI's success criterion, for comparing a run with it
        ROS_INFO("gvdtg_sim_node: coverage %.1f %% (target %.0f %%) at t=%.1f s, driven %.1f m",
                 100.0 * robot_->coverage(), 100.0 * robot_->params().episode.coverage_target, robot_->time(),
                 distance_m_);
      }
      reportGoal(stampOf(robot_->time()));
    }
    ROS_INFO("gvdtg_sim_node: stopped at t=%.1f s, coverage %.1f %%, driven %.1f m", robot_->time(),
             100.0 * robot_->coverage(), distance_m_);
    if (params_.lockstep)
      ROS_INFO(
          "gvdtg_sim_node: lock-step: %llu holds, %llu ended by the timeout, %llu moved onto the explore "
          "node's ticks",
          static_cast<unsigned long long>(waits_), static_cast<unsigned long long>(timeouts_),
          static_cast<unsigned long long>(rephased_));
  }

 private:
  // Spins every 0.5 ms until `done()` or `seconds` of wall time have passed.
  template <typename Done>
  void spinUntil(Done&& done, double seconds) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && !done() && ros::WallTime::now() < end) {
      ros::spinOnce();
      ros::WallDuration(0.0005).sleep();
    }
  }

  void waitForFirstAnswer() {
    spinUntil([&] { return stop_() || answers_ > 0; }, kStartHoldS);
    if (answers_ > 0)
      spinUntil([&] { return (ros::WallTime::now() - last_activity_).toSec() >= kQuietS; }, params_.lockstep_timeout);
  }

  // In lock-step the clock stands still until one answer of a planning cycle stamped at or after
  // `now` arrives (the explore node stamps its messages with the time it planned at), or the
  // timeout passes. The next wait is one period after the answer's stamp, so the waits fall on
  // the explore node's own timer ticks.
  void waitForAnswer(std::uint64_t before, const ros::Time& now) {
    ++waits_;
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(params_.lockstep_timeout);
    auto answered = [&] { return answers_ > before && last_answer_stamp_ >= now - ros::Duration(1e-6); };
    // A planning cycle sends several messages (frontiers, path, goal, status) on separate
    // connections: the clock moves on only once they have stopped coming, so that all of them,
    // not just the first, are taken in at the held time.
    auto quiet = [&] { return (ros::WallTime::now() - last_activity_).toSec() >= kQuietS; };
    // A cycle stamped between the last hold and this one: the explore node's timer is out of
    // phase with the holds (it started while the clock ran); waiting for an answer at this time
    // would only run into the timeout.
    auto early = [&] { return answers_ > before && last_answer_stamp_ > last_hold_ + ros::Duration(1e-6); };
    while (ros::ok() && !stop_()) {
      ros::spinOnce();
      if (answered() && quiet()) break;
      if (early() && !answered() && quiet()) break;
      if (ros::WallTime::now() >= end && !answered()) break;
      if (ros::WallTime::now() >= end + ros::WallDuration(params_.lockstep_timeout)) break;
      ros::WallDuration(0.0005).sleep();
    }
    const long step = robot_->step();
    next_wait_step_ = step + lockstep_every_;
    if (!answered() && early()) {
      // Move the holds onto the explore node's ticks: the next one is a period after that cycle.
      long next = std::lround((last_answer_stamp_.toSec() - kEpochS) / robot_->dt()) + lockstep_every_;
      while (next <= step) next += lockstep_every_;
      next_wait_step_ = next;
      ++rephased_;
    } else if (!answered()) {
      ++timeouts_;
      ROS_DEBUG("gvdtg_sim_node: no answer at t=%.3f within %.2f s", now.toSec(), params_.lockstep_timeout);
    }
    last_hold_ = now;
  }

  // As a loop closure of slam_toolbox or gmapping: a part of the map moves, and the full map goes
  // out at once.
  void correctMap() {
    corrected_ = true;
    const OccupancyGrid& g = robot_->explored();
    const double res = g.resolution();
    const std::vector<double>& b = params_.correction_block;
    const CellIndex lo = g.worldToCell({b[0], b[1]});
    const CellIndex hi = g.worldToCell({b[2], b[3]});
    const CellRect block{lo.x, lo.y, hi.x + 1, hi.y + 1};
    const int dx = static_cast<int>(std::lround(params_.correction_offset[0] / res));
    const int dy = static_cast<int>(std::lround(params_.correction_offset[1] / res));
    if (std::abs(dx * res - params_.correction_offset[0]) > 1e-6 ||
        std::abs(dy * res - params_.correction_offset[1]) > 1e-6)
      ROS_WARN("gvdtg_sim_node: ~correction_offset (%g, %g) m rounded to whole cells (%d, %d)",
               params_.correction_offset[0], params_.correction_offset[1], dx, dy);
    const std::size_t changed = robot_->shiftMap(block, dx, dy);
    force_map_ = true;
    ROS_INFO(
        "gvdtg_sim_node: map correction at t=%.1f s: the cells of [%.2f, %.2f] x [%.2f, %.2f] m moved by (%.2f, "
        "%.2f) m, %zu cells changed; coverage %.1f %%",
        robot_->time(), b[0], b[2], b[1], b[3], dx * res, dy * res, changed, 100.0 * robot_->coverage());
  }

  // An answer of a planning cycle: every message the explore node sends after planning.
  void answer(const ros::Time& stamp) {
    last_activity_ = ros::WallTime::now();
    ++answers_;
    last_answer_stamp_ = stamp;
    if (!params_.lockstep) return;
    // Follow the planner's phase: its next cycle is one period after this one.
    const long step = std::lround((stamp.toSec() - kEpochS) / robot_->dt());
    if (step + lockstep_every_ > robot_->step()) next_wait_step_ = step + lockstep_every_;
  }

  void publishState(const ros::Time& now, const std::optional<sim::Scan>& scan) {
    map_cells_sent_ = 0;
    // Map data first, the pose after it: a planning cycle that has the pose of this step has its map.
    const OccupancyGrid& explored = robot_->explored();
    if (robot_->step() % map_every_ == 0 || force_map_) {
      force_map_ = false;
      window_->cover(robot_->knownBox(), explored.worldToCell(robot_->pose().position()));
      robot_->takeChangedBox();  // the full map holds every change so far
      const OccupancyGrid map = window_->crop(explored);
      map_cells_sent_ = map.size();
      map_pub_.publish(toMessage(map, params_.global_frame, now));
    } else if (scan) {
      const CellRect patch = window_->patch(robot_->takeChangedBox());
      if (!patch.empty()) {
        // The patch is cut from the window's map so that its cells and offsets are the published map's.
        const CellRect& b = window_->bounds();
        OccupancyGrid part(patch.width(), patch.height(), explored.resolution());
        for (int y = 0; y < patch.height(); ++y)
          for (int x = 0; x < patch.width(); ++x)
            part(x, y) = explored.get(b.x0 + patch.x0 + x, b.y0 + patch.y0 + y, CellState::Unknown);
        map_msgs::OccupancyGridUpdate u =
            toUpdate(part, {0, 0, patch.width(), patch.height()}, params_.global_frame, now);
        u.x = patch.x0;
        u.y = patch.y0;
        update_pub_.publish(u);
      }
    }
    const Pose2& p = robot_->pose();
    geometry_msgs::TransformStamped t;
    t.header.stamp = now;
    t.header.frame_id = params_.odom_frame;
    t.child_frame_id = params_.base_frame;
    t.transform.translation.x = p.x;
    t.transform.translation.y = p.y;
    t.transform.rotation = yawQuaternion(p.yaw);
    tf_.sendTransform(t);

    nav_msgs::Odometry odom;
    odom.header.stamp = now;
    odom.header.frame_id = params_.odom_frame;
    odom.child_frame_id = params_.base_frame;
    odom.pose.pose.position.x = p.x;
    odom.pose.pose.position.y = p.y;
    odom.pose.pose.orientation = t.transform.rotation;
    odom.twist.twist.linear.x = robot_->twist().v;
    odom.twist.twist.angular.z = robot_->twist().omega;
    odom_pub_.publish(odom);

    if (scan) scan_pub_.publish(toLaserScan(*scan, scan_time_, params_.base_frame, now));
  }

  // Goals are taken in the global frame; the odom frame is the same here (ideal localisation).
  std::optional<Point2> goalPoint(const geometry_msgs::PoseStamped& g, std::string& why) const {
    const std::string& f = g.header.frame_id;
    if (!f.empty() && f != params_.global_frame && f != params_.odom_frame) {
      why = "goal frame '" + f + "' is neither '" + params_.global_frame + "' nor '" + params_.odom_frame + "'";
      return std::nullopt;
    }
    if (!std::isfinite(g.pose.position.x) || !std::isfinite(g.pose.position.y)) {
      why = "goal position is not finite";
      return std::nullopt;
    }
    return Point2{g.pose.position.x, g.pose.position.y};
  }

  void onPath(const nav_msgs::Path::ConstPtr& msg) {
    last_path_ = fromPath(*msg);
    if (robot_->goalState() == GoalState::Active && robot_->offerPath(last_path_)) publishPath();
    answer(msg->header.stamp);
  }

  void onFrontiers(const geometry_msgs::PoseArray::ConstPtr& msg) { answer(msg->header.stamp); }

  void onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    answer(msg->header.stamp);
    std::string why;
    const std::optional<Point2> g = goalPoint(*msg, why);
    if (!g) {
      ROS_WARN("gvdtg_sim_node: move_base_simple/goal ignored: %s", why.c_str());
      return;
    }
    if (server_->isActive()) {
      move_base_msgs::MoveBaseResult r;
      server_->setPreempted(r, "preempted by a goal on move_base_simple/goal");
    }
    startGoal(*g, "move_base_simple/goal");
  }

  void onActionGoal() {
    const auto goal = server_->acceptNewGoal();
    if (!goal) return;
    answer(goal->target_pose.header.stamp);
    std::string why;
    const std::optional<Point2> g = goalPoint(goal->target_pose, why);
    if (!g) {
      ROS_WARN("gvdtg_sim_node: action goal aborted: %s", why.c_str());
      server_->setAborted(move_base_msgs::MoveBaseResult(), why);
      return;
    }
    startGoal(*g, "action");
  }

  // A cancel request (a new goal also preempts, but then the goal callback follows and the robot
  // drives on without stopping).
  void onActionPreempt() {
    if (server_->isNewGoalAvailable()) return;
    robot_->cancelGoal();
    publishPath();
    server_->setPreempted(move_base_msgs::MoveBaseResult(), "cancelled");
    ROS_INFO("gvdtg_sim_node: goal cancelled; stopped");
  }

  void startGoal(Point2 g, const char* via) {
    if (robot_->setGoal(g, last_path_)) {
      ROS_INFO("gvdtg_sim_node: goal (%.2f, %.2f) from %s, driving the %s path", g.x, g.y, via,
               robot_->pathSource() == "offered" ? "gvdtg/path" : "own A*");
    }
    publishPath();
    reportGoal(stampOf(robot_->time()));
  }

  void publishPath() { path_pub_.publish(toPath(robot_->path(), params_.global_frame, stampOf(robot_->time()))); }

  // Turns the robot's goal state into action results (and logs for the simple goal).
  void reportGoal(const ros::Time& now) {
    const GoalState s = robot_->goalState();
    if (s == GoalState::Active) {
      if (server_->isActive()) {
        move_base_msgs::MoveBaseFeedback fb;
        fb.base_position.header.stamp = now;
        fb.base_position.header.frame_id = params_.global_frame;
        fb.base_position.pose.position.x = robot_->pose().x;
        fb.base_position.pose.position.y = robot_->pose().y;
        fb.base_position.pose.orientation = yawQuaternion(robot_->pose().yaw);
        server_->publishFeedback(fb);
      }
      return;
    }
    if (s == GoalState::Idle) return;
    const Point2 g = robot_->goal();
    if (s == GoalState::Reached) {
      ROS_INFO("gvdtg_sim_node: goal (%.2f, %.2f) reached at t=%.1f s", g.x, g.y, now.toSec());
      if (server_->isActive()) server_->setSucceeded(move_base_msgs::MoveBaseResult(), "goal reached");
    } else {
      ROS_WARN("gvdtg_sim_node: goal (%.2f, %.2f) aborted: %s", g.x, g.y, robot_->abortReason().c_str());
      if (server_->isActive()) server_->setAborted(move_base_msgs::MoveBaseResult(), robot_->abortReason());
    }
    robot_->cancelGoal();
    publishPath();
  }

  ros::NodeHandle nh_;
  SimNodeParams params_;
  std::unique_ptr<SimRobot> robot_;
  std::unique_ptr<SlamWindow> window_;
  long map_every_ = 1;
  long lockstep_every_ = 1;
  long next_wait_step_ = 0;
  double scan_time_ = 0.2;
  std::uint64_t answers_ = 0;
  std::function<bool()> stop_ = [] { return false; };
  ros::WallTime last_activity_;
  double distance_m_ = 0.0;
  bool target_logged_ = false;
  bool corrected_ = false;          // the map correction is done (or none is asked for)
  bool force_map_ = false;          // publish the full map at the next step
  std::size_t map_cells_sent_ = 0;  // cells of the full map published at this step, 0 when none
  std::uint64_t waits_ = 0;
  std::uint64_t timeouts_ = 0;
  std::uint64_t rephased_ = 0;  // holds that ended on a cycle stamped before them
  ros::Time last_hold_;         // held time of the previous hold
  ros::Time last_answer_stamp_;
  std::vector<Point2> last_path_;
  ros::Publisher clock_pub_, scan_pub_, odom_pub_, map_pub_, update_pub_, path_pub_;
  ros::Subscriber path_sub_, frontiers_sub_, status_sub_, simple_goal_sub_;
  std::unique_ptr<MoveBaseServer> server_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
};

}  // namespace
}  // namespace gvdtg::ros1

namespace {
std::atomic<bool> g_stop{false};
extern "C" void onStop(int) {
  g_stop = true;
}
}  // namespace

int main(int argc, char** argv) {
  // Own SIGINT handling: the loop ends while ROS is still up, so its last log line gets out.
  ros::init(argc, argv, "gvdtg_sim", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, onStop);
  std::signal(SIGTERM, onStop);
  // Kept alive outside the try: when the last handle dies ROS shuts down, logging included.
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    gvdtg::ros1::SimNode node{nh, pnh};
    node.run([] { return g_stop.load(); });
    ros::shutdown();
  } catch (const gvdtg::InvalidParamsError& e) {
    ROS_ERROR("gvdtg_sim_node: invalid parameter: %s", e.what());
    return 2;
  } catch (const std::exception& e) {
    ROS_ERROR("gvdtg_sim_node: %s", e.what());
    return 1;
  }
  return 0;
}
