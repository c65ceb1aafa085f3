// SPDX-License-Identifier: BSD-3-Clause
#include "explore_node.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include <geometry_msgs/TransformStamped.h>
#include <std_msgs/String.h>

#include "gvdtg/common/error.hpp"
#include "param_read.hpp"

namespace gvdtg::ros1 {

namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

const std::set<std::string> kKnownParams = {"planner",
                                            "params_file",
                                            "seed",
                                            "robot_radius",
                                            "max_speed",
                                            "max_turn_rate",
                                            "costmap_inflation_radius",
                                            "global_frame",
                                            "robot_base_frame",
                                            "transform_tolerance",
                                            "planner_frequency",
                                            "progress_timeout",
                                            "visualize",
                                            "goal_topic",
                                            "goal_interface",
                                            "move_base_action",
                                            "goal_update_distance",
                                            "planner_only",
                                            "return_home",
                                            "progress_distance",
                                            "occupied_threshold",
                                            "free_threshold"};

// Longest wait of a planning cycle for the robot's transform at the cycle's time [wall s].
constexpr double kPoseWaitS = 0.2;

}  // namespace

void NodeParams::validate() const {
  auto positive = [](const char* name, double v) {
    if (!std::isfinite(v) || v <= 0.0)
      throw InvalidParamsError(std::string("~") + name + " = " + num(v) + "; must be > 0");
  };
  if (planner.empty()) throw InvalidParamsError("~planner is empty; give a planner name (e.g. gvdtg)");
  if (seed < 0) throw InvalidParamsError("~seed = " + std::to_string(seed) + "; must be >= 0");
  positive("robot_radius", robot_radius);
  positive("max_speed", max_speed);
  positive("max_turn_rate", max_turn_rate);
  if (!std::isfinite(costmap_inflation_radius) || costmap_inflation_radius < 0.0)
    throw InvalidParamsError("~costmap_inflation_radius = " + num(costmap_inflation_radius) + "; must be >= 0");
  positive("transform_tolerance", transform_tolerance);
  positive("planner_frequency", planner_frequency);
  positive("progress_timeout", progress_timeout);
  positive("progress_distance", progress_distance);
  if (global_frame.empty()) throw InvalidParamsError("~global_frame is empty");
  if (robot_base_frame.empty()) throw InvalidParamsError("~robot_base_frame is empty");
  if (goal_topic.empty()) throw InvalidParamsError("~goal_topic is empty");
  if (goal_interface != "action" && goal_interface != "simple")
    throw InvalidParamsError("~goal_interface = '" + goal_interface + "'; must be 'action' or 'simple'");
  if (move_base_action.empty()) throw InvalidParamsError("~move_base_action is empty");
  if (!std::isfinite(goal_update_distance) || goal_update_distance < 0.0)
    throw InvalidParamsError("~goal_update_distance = " + num(goal_update_distance) + "; must be >= 0");
  try {
    grid.validate();
  } catch (const InvalidParamsError& e) {
    throw InvalidParamsError(std::string("~") + e.what());
  }
}

NodeParams readParams(const ros::NodeHandle& nh) {
  NodeParams p;
  readParam(nh, "planner", p.planner, "string");
  readParam(nh, "params_file", p.params_file, "string");
  readParam(nh, "seed", p.seed, "int");
  readParam(nh, "robot_radius", p.robot_radius, "double");
  readParam(nh, "max_speed", p.max_speed, "double");
  readParam(nh, "max_turn_rate", p.max_turn_rate, "double");
  readParam(nh, "costmap_inflation_radius", p.costmap_inflation_radius, "double");
  readParam(nh, "global_frame", p.global_frame, "string");
  readParam(nh, "robot_base_frame", p.robot_base_frame, "string");
  readParam(nh, "transform_tolerance", p.transform_tolerance, "double");
  readParam(nh, "planner_frequency", p.planner_frequency, "double");
  readParam(nh, "progress_timeout", p.progress_timeout, "double");
  readParam(nh, "visualize", p.visualize, "bool");
  readParam(nh, "goal_topic", p.goal_topic, "string");
  readParam(nh, "goal_interface", p.goal_interface, "string");
  readParam(nh, "move_base_action", p.move_base_action, "string");
  readParam(nh, "goal_update_distance", p.goal_update_distance, "double");
  readParam(nh, "planner_only", p.planner_only, "bool");
  readParam(nh, "return_home", p.return_home, "bool");
  readParam(nh, "progress_distance", p.progress_distance, "double");
  readParam(nh, "occupied_threshold", p.grid.occupied_threshold, "int");
  readParam(nh, "free_threshold", p.grid.free_threshold, "int");
  p.validate();
  // Unknown private parameters are most likely typos: say so, but do not fail.
  std::vector<std::string> names;
  if (ros::param::getParamNames(names)) {
    const std::string prefix = nh.getNamespace() + "/";
    for (const std::string& n : names) {
      if (n.rfind(prefix, 0) != 0) continue;
      const std::string local = n.substr(prefix.size());
      if (local.find('/') == std::string::npos && !kKnownParams.count(local))
        ROS_WARN("gvdtg_explore: unknown parameter ~%s is ignored", local.c_str());
    }
  }
  return p;
}

ExploreNode::ExploreNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : params_(readParams(private_nh)), nh_(nh), private_nh_(private_nh), tf_listener_(tf_buffer_) {
  planner_cfg_.params_file = params_.params_file;
  planner_cfg_.seed = static_cast<std::uint64_t>(params_.seed);
  planner_cfg_.robot_radius_m = params_.robot_radius;
  planner_cfg_.v_max_mps = params_.max_speed;
  planner_cfg_.omega_max_radps = params_.max_turn_rate;
  try {
    createPlanner();  // fail early on a bad name or params file
  } catch (const InvalidParamsError& e) {
    throw InvalidParamsError(std::string("~planner / ~params_file: ") + e.what());
  }
  status_.planner_creations = 1;
  status_.goal_interface = params_.goal_interface;
  if (const std::string w = radiusWarning(params_.robot_radius, params_.costmap_inflation_radius); !w.empty())
    ROS_WARN("gvdtg_explore: %s", w.c_str());

  if (params_.goal_interface == "action") {
    // No spin thread: results come through the node's own queue, so they never race a tick.
    move_base_ = std::make_unique<MoveBaseClient>(nh_, params_.move_base_action, false);
  } else {
    goal_pub_ = nh_.advertise<geometry_msgs::PoseStamped>(params_.goal_topic, 1, true);
  }
  path_pub_ = nh_.advertise<nav_msgs::Path>("gvdtg/path", 1, true);
  marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("gvdtg/markers", 1, true);
  status_pub_ = nh_.advertise<std_msgs::String>("gvdtg/status", 10, true);
  frontiers_pub_ = nh_.advertise<geometry_msgs::PoseArray>("gvdtg/frontiers", 1, true);
  blacklisted_pub_ = nh_.advertise<geometry_msgs::PoseArray>("gvdtg/frontiers_blacklisted", 1, true);
  chosen_pub_ = nh_.advertise<geometry_msgs::PointStamped>("gvdtg/frontier_chosen", 1, true);

  map_nh_ = nh_;
  map_nh_.setCallbackQueue(&map_queue_);
  // Without TCP_NODELAY small updates wait for the previous packet's (delayed) ACK, tens of ms.
  const ros::TransportHints no_delay = ros::TransportHints().tcpNoDelay();
  map_sub_ = map_nh_.subscribe("map", 1, &ExploreNode::onMap, this, no_delay);
  update_sub_ = map_nh_.subscribe("map_updates", 10, &ExploreNode::onMapUpdate, this, no_delay);
  resume_sub_ = nh_.subscribe("gvdtg/resume", 1, &ExploreNode::onResume, this);
  boundary_sub_ = nh_.subscribe("gvdtg/boundary", 1, &ExploreNode::onBoundary, this);
  running_srv_ = nh_.advertiseService("gvdtg/set_running", &ExploreNode::onSetRunning, this);
  scheduleTick();
  publishStatus("waiting", "no map yet");
  ROS_INFO("gvdtg_explore: planner '%s', %s -> %s, %.2f Hz, goals %s%s", params_.planner.c_str(),
           params_.global_frame.c_str(), params_.robot_base_frame.c_str(), params_.planner_frequency,
           params_.goal_interface == "action" ? ("to the action server '" + params_.move_base_action + "'").c_str()
                                              : ("on " + params_.goal_topic).c_str(),
           params_.planner_only ? ", planner-only mode" : "");
}

void ExploreNode::createPlanner() {
  planner_ = makePlanner(params_.planner, planner_cfg_);
  bounded_ = dynamic_cast<planner::BoundedPlanner*>(planner_.get());
  if (!bounded_) {
    auto wrapped = std::make_unique<planner::BoundedPlanner>(std::move(planner_), std::vector<Point2>{});
    bounded_ = wrapped.get();
    planner_ = std::move(wrapped);
  }
  if (topic_boundary_) bounded_->setPolygon(*topic_boundary_);
  status_.boundary_vertices = bounded_->polygon().size();
}

void ExploreNode::onBoundary(const geometry_msgs::PolygonStamped::ConstPtr& msg) {
  try {
    std::vector<Point2> polygon = fromPolygon(*msg, params_.global_frame);
    bounded_->setPolygon(polygon);
    topic_boundary_ = std::move(polygon);
  } catch (const InvalidParamsError& e) {
    ROS_ERROR("gvdtg_explore: gvdtg/boundary ignored, the boundary in force stays: %s", e.what());
    status_.last_error = std::string("gvdtg/boundary: ") + e.what();
    return;
  }
  status_.boundary_vertices = bounded_->polygon().size();
  ROS_INFO("gvdtg_explore: exploration boundary %s (%zu vertices)", status_.boundary_vertices > 0 ? "set" : "cleared",
           status_.boundary_vertices);
}

void ExploreNode::publishStatus(const std::string& state, const std::string& detail) {
  status_.state = state;
  status_.detail = detail;
  status_.end_reason = state == "done" || state == "stuck" ? detail : "";
  status_.time_s = ros::Time::now().toSec();
  status_.goal = goal_;
  status_.action_server_connected = move_base_ && move_base_->isServerConnected();
  const std::string text = status_.text();
  if (text != last_status_text_) {
    last_status_text_ = text;
    ROS_INFO("gvdtg_explore: %s", text.c_str());
  }
  std_msgs::String msg;
  msg.data = toJson(status_);
  status_pub_.publish(msg);
}

void ExploreNode::countMapArea() {
  const double cell = map_.resolution() * map_.resolution();
  const std::size_t free = map_.count(CellState::Free);
  status_.explored_area_m2 = static_cast<double>(free) * cell;
  status_.known_area_m2 = static_cast<double>(free + map_.count(CellState::Occupied)) * cell;
}

void ExploreNode::installMap(OccupancyGrid map) {
  if (needsReanchor(map_, map) && planner_) {
    // SLAM maps grow and shift: the planner is told, never re-created, so that what it learned
    // (blacklist, current target) survives a whole-cell change.
    const ReanchorResult r = planner_->reanchor(MapFrame::of(map_), MapFrame::of(map));
    if (r.kept) {
      ++status_.reanchors;
      ROS_INFO("gvdtg_explore: map frame changed; planner re-anchored, %s", r.reason.c_str());
    } else {
      ++status_.planner_resets;
      ROS_WARN("gvdtg_explore: map frame changed; planner %s", r.reason.c_str());
      goal_.reset();
    }
  }
  map_ = std::move(map);
  have_map_ = true;
}

void ExploreNode::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  if (!msg->header.frame_id.empty() && msg->header.frame_id != params_.global_frame) {
    ROS_WARN_THROTTLE(10.0, "gvdtg_explore: map frame '%s' differs from ~global_frame '%s'",
                      msg->header.frame_id.c_str(), params_.global_frame.c_str());
  }
  try {
    installMap(fromMessage(*msg, params_.grid));
    map_stamp_ = msg->header.stamp;
  } catch (const InvalidMapError& e) {
    ROS_ERROR("gvdtg_explore: map rejected: %s", e.what());
    status_.last_error = std::string("map rejected: ") + e.what();
    publishStatus("error", status_.last_error);
  }
}

void ExploreNode::onMapUpdate(const map_msgs::OccupancyGridUpdate::ConstPtr& msg) {
  if (!have_map_) return;
  if (!updateIsCurrent(msg->header.stamp, map_stamp_)) {
    // Published before the full map in force, so its cells are in that map already; after a
    // re-anchor its offsets are cells of the previous frame.
    ++status_.stale_map_updates;
    ROS_DEBUG("gvdtg_explore: map update stamped %.3f s dropped: older than the map (%.3f s)",
              msg->header.stamp.toSec(), map_stamp_.toSec());
    return;
  }
  OccupancyGrid updated = map_;
  try {
    applyUpdate(*msg, params_.grid, updated);
    map_ = std::move(updated);
  } catch (const InvalidMapError& e) {
    ROS_ERROR("gvdtg_explore: map update rejected: %s", e.what());
    status_.last_error = std::string("map update rejected: ") + e.what();
    publishStatus("error", status_.last_error);
  }
}

std::string ExploreNode::setRunning(bool run) {
  if (!run) {
    std::string what = "paused";
    if (!paused_ && move_base_ && goal_) {
      // As explore_lite does when stopped: the robot should not drive on to a goal nobody follows.
      move_base_->cancelGoal();
      what += "; the move_base goal was cancelled";
    }
    paused_ = true;
    goal_.reset();
    publishStatus("paused");
    return what;
  }
  if (paused_) {
    paused_ = false;
    goal_.reset();
    last_progress_ = ros::Time::now();
    ROS_INFO("gvdtg_explore: resumed");
    publishStatus("exploring", "resumed");
    return "resumed";
  }
  return "already running";
}

void ExploreNode::onResume(const std_msgs::Bool::ConstPtr& msg) {
  setRunning(msg->data);
}

bool ExploreNode::onSetRunning(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  res.message = setRunning(req.data);
  res.success = true;
  return true;
}

std::optional<Pose2> ExploreNode::robotPose(const ros::Time& now, std::string& why) {
  geometry_msgs::TransformStamped tf;
  const std::string pair = params_.global_frame + " -> " + params_.robot_base_frame;
  // The pose at the cycle's own time when it comes within kPoseWaitS (odometry at 20 Hz or more
  // brings it in a few ms), else the newest. The wait is in wall time: on simulated time a held
  // clock would never end a wait measured by it.
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(kPoseWaitS);
  while (!tf_buffer_.canTransform(params_.global_frame, params_.robot_base_frame, now) && ros::WallTime::now() < end &&
         ros::ok())
    ros::WallDuration(0.001).sleep();
  const bool at_now = tf_buffer_.canTransform(params_.global_frame, params_.robot_base_frame, now);
  try {
    tf = tf_buffer_.lookupTransform(params_.global_frame, params_.robot_base_frame, at_now ? now : ros::Time(0));
  } catch (const tf2::TransformException& e) {
    why = "no transform " + pair + ": " + e.what();
    return std::nullopt;
  }
  // A stamp of 0 comes from static transforms, which never go stale.
  if (!tf.header.stamp.isZero()) {
    const double age = (ros::Time::now() - tf.header.stamp).toSec();
    if (age > params_.transform_tolerance) {
      // The last stamp, not the age: the text stays the same while TF stays silent, so the
      // status logs it once instead of every cycle.
      std::ostringstream os;
      os << "the newest " << pair << " transform (t=" << tf.header.stamp.toSec() << " s) is older than "
         << "~transform_tolerance " << params_.transform_tolerance << " s";
      why = os.str();
      return std::nullopt;
    }
  }
  return toPose2(tf.transform);
}

bool ExploreNode::goalChannelReady() {
  if (!move_base_) return true;
  const bool connected = move_base_->isServerConnected();
  if (connected && !server_was_connected_) {
    server_seen_ = true;
    ROS_INFO("gvdtg_explore: connected to the move_base action server '%s'", params_.move_base_action.c_str());
  } else if (!connected && server_was_connected_) {
    // The goal in force died with the server; it is sent again (or replaced) once one is back.
    status_.last_error =
        "the move_base action server '" + params_.move_base_action + "' went away; no goals are sent until it is back";
    ROS_ERROR("gvdtg_explore: %s", status_.last_error.c_str());
    goal_.reset();
  }
  server_was_connected_ = connected;
  return connected;
}

void ExploreNode::sendGoal(Point2 goal, double yaw, const ros::Time& now) {
  const geometry_msgs::PoseStamped pose = toPoseStamped(goal, yaw, params_.global_frame, now);
  ++status_.goals_sent;
  if (!move_base_) {
    goal_pub_.publish(pose);
    return;
  }
  move_base_msgs::MoveBaseGoal g;
  g.target_pose = pose;
  const std::uint64_t id = ++goal_id_;
  move_base_->sendGoal(g, [this, id](const actionlib::SimpleClientGoalState& state,
                                     const move_base_msgs::MoveBaseResultConstPtr&) { onGoalDone(id, state); });
}

void ExploreNode::failGoal(const std::string& reason) {
  if (!goal_) return;
  ROS_WARN("gvdtg_explore: goal (%.2f, %.2f) failed: %s; blacklisting it", goal_->x, goal_->y, reason.c_str());
  planner_->reportFailure(*goal_, reason);
  ++status_.goals_failed;
  status_.failed_goals.push_back({*goal_, reason});
  constexpr std::size_t kKeptFailures = 20;  // enough to see a pattern, small enough for 1 Hz
  if (status_.failed_goals.size() > kKeptFailures) status_.failed_goals.erase(status_.failed_goals.begin());
  goal_.reset();
}

void ExploreNode::onGoalDone(std::uint64_t id, const actionlib::SimpleClientGoalState& state) {
  if (id != goal_id_ || !goal_) return;  // an older goal, or one given up already (pause, server lost)
  using S = actionlib::SimpleClientGoalState;
  const std::string text = state.getText();
  switch (state.state_) {
    case S::SUCCEEDED:
      ++status_.goals_succeeded;
      ROS_INFO("gvdtg_explore: goal (%.2f, %.2f) reached", goal_->x, goal_->y);
      goal_.reset();
      break;
    case S::ABORTED:
    case S::REJECTED: {
      const std::string reason = std::string("move_base ") + (state.state_ == S::ABORTED ? "aborted" : "rejected") +
                                 " the goal" + (text.empty() ? std::string() : ": " + text);
      status_.last_error = reason;
      failGoal(reason);
      break;
    }
    default:  // PREEMPTED, RECALLED (someone else's goal or cancel), LOST: plan anew, nothing failed
      ROS_INFO("gvdtg_explore: goal (%.2f, %.2f) ended %s%s", goal_->x, goal_->y, state.toString().c_str(),
               text.empty() ? "" : (": " + text).c_str());
      goal_.reset();
      break;
  }
}

// Cycles fall on whole multiples of the period on the clock rather than one period after the
// node happened to start: a simulator holding its clock for each cycle (lock-step) and a replay
// of a bag then meet the same cycles in every run. Before the first clock message (simulated time)
// now() is 0 and the first cycle comes at one period.
void ExploreNode::scheduleTick() {
  const double period = 1.0 / params_.planner_frequency;
  const double now = ros::Time::now().toSec();
  const double next = (std::floor(now / period + 1e-9) + 1.0) * period;
  timer_ = nh_.createTimer(ros::Duration(next - now), &ExploreNode::onTimer, this, /*oneshot=*/true);
}

void ExploreNode::onTimer(const ros::TimerEvent& event) {
  scheduleTick();
  tick(event);
}

void ExploreNode::tick(const ros::TimerEvent&) {
  if (paused_) {
    publishStatus("paused");
    return;
  }
  if (!have_map_) {
    publishStatus("waiting", "no map yet");
    return;
  }
  const ros::Time now = ros::Time::now();
  std::string pose_why;
  const std::optional<Pose2> pose = robotPose(now, pose_why);
  // Map data published before that pose (a SLAM node sends both from one scan) is taken in now,
  // so that the cycle plans with the map and the pose of one moment.
  processMaps();
  if (!pose) {
    if (!pose_lost_since_) {
      // Before the first pose this is start-up (TF not there yet); after it, localisation or the
      // TF publisher failed, which the user must hear about.
      pose_lost_since_ = ros::Time::now();
      if (home_) ROS_ERROR("gvdtg_explore: robot pose lost: %s; planning stops until it is back", pose_why.c_str());
    }
    if (!home_) {
      ROS_WARN_THROTTLE(5.0, "gvdtg_explore: waiting for the robot pose: %s", pose_why.c_str());
      publishStatus("waiting", "no robot pose yet: " + pose_why);
      return;
    }
    status_.last_error = "robot pose lost: " + pose_why;
    publishStatus("error", status_.last_error);
    return;
  }
  if (pose_lost_since_) {
    const double gap = (ros::Time::now() - *pose_lost_since_).toSec();
    if (home_) ROS_INFO("gvdtg_explore: robot pose back after %.1f s", gap);
    pose_lost_since_.reset();
    // The time without a pose is not the robot's failure to progress.
    last_progress_ = ros::Time::now();
  }
  if (!home_) home_ = *pose;
  if (!planner_) {
    createPlanner();
    ++status_.planner_creations;
  }

  Plan plan;
  try {
    plan = planner_->plan(PlanRequest{map_, *pose, now.toSec(), std::nullopt, params_.visualize});
  } catch (const Error& e) {
    ROS_ERROR_THROTTLE(5.0, "gvdtg_explore: planning failed: %s", e.what());
    status_.last_error = std::string("planning failed: ") + e.what();
    publishStatus("error", status_.last_error);
    return;
  }
  ++status_.cycles;
  countMapArea();
  status_.frontiers = plan.debug.frontiers.size();
  status_.blacklisted = plan.debug.blacklisted.size();
  status_.blacklist.clear();
  for (std::size_t i = 0; i < plan.debug.blacklisted.size(); ++i) {
    const std::vector<std::string>& why = plan.debug.blacklisted_why;
    status_.blacklist.push_back({plan.debug.blacklisted[i], i < why.size() ? why[i] : std::string()});
  }
  status_.frontiers_left = plan.frontiers_left;

  const std::string& frame = params_.global_frame;
  if (params_.visualize) marker_pub_.publish(toMarkers(plan.debug, frame, now));
  frontiers_pub_.publish(toPoseArray(plan.debug.frontiers, frame, now));
  blacklisted_pub_.publish(toPoseArray(plan.debug.blacklisted, frame, now));
  if (plan.debug.chosen) chosen_pub_.publish(toPointStamped(plan.debug.chosen->target, frame, now));
  const bool channel = goalChannelReady();
  const std::string no_channel = server_seen_ ? "error" : "waiting";
  const std::string no_channel_why = server_seen_
                                         ? "the move_base action server '" + params_.move_base_action + "' went away"
                                         : "no move_base action server on '" + params_.move_base_action + "' yet";

  if (plan.status != PlanStatus::Goal) {
    const std::string state = plan.status == PlanStatus::Done ? "done" : "stuck";
    if (!home_sent_) {
      if (move_base_ && goal_) move_base_->cancelGoal();  // nothing left to drive to
      goal_.reset();
      if (plan.status == PlanStatus::Done && params_.return_home && channel) {
        sendGoal(home_->position(), home_->yaw, now);
        goal_ = home_->position();
        path_pub_.publish(toPath({}, frame, now));
        home_sent_ = true;
      }
    }
    publishStatus(state, home_sent_ ? "returning home" : plan.reason);
    return;
  }

  home_sent_ = false;
  path_pub_.publish(toPath(plan.path, frame, now));
  if (!channel) {
    publishStatus(no_channel, no_channel_why);
    return;
  }
  // Goal-update policy: the goal in force is replaced only when the planner's goal moved more
  // than ~goal_update_distance from it (a new target, or the same one drifting as the map grows);
  // replacing it every cycle would make move_base replan its path every cycle.
  const bool replace = !goal_ || distance(*goal_, plan.goal) > params_.goal_update_distance;
  const double dist = distance(pose->position(), replace ? plan.goal : *goal_);
  if (replace) {
    double yaw = pose->yaw;
    if (plan.path.size() >= 2) {
      const Point2 a = plan.path[plan.path.size() - 2], b = plan.path.back();
      if (distance(a, b) > 0.0) yaw = std::atan2(b.y - a.y, b.x - a.x);
    }
    sendGoal(plan.goal, yaw, now);
    goal_ = plan.goal;
    best_goal_distance_ = dist;
    last_progress_ = now;
  } else if (!params_.planner_only) {
    if (dist < best_goal_distance_ - params_.progress_distance) {
      best_goal_distance_ = dist;
      last_progress_ = now;
    } else if ((now - last_progress_).toSec() > params_.progress_timeout) {
      std::ostringstream why;
      why << "no progress for " << params_.progress_timeout << " s";
      if (move_base_) move_base_->cancelGoal();
      failGoal(why.str());
    }
  }
  publishStatus("exploring", plan.reason);
}

}  // namespace gvdtg::ros1
