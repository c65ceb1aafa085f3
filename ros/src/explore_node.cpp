// SPDX-License-Identifier: BSD-3-Clause
#include "explore_node.hpp"

#include <algorithm>
#include <cmath>
#include <set>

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
                                            "global_frame",
                                            "robot_base_frame",
                                            "transform_tolerance",
                                            "planner_frequency",
                                            "progress_timeout",
                                            "visualize",
                                            "goal_topic",
                                            "planner_only",
                                            "return_home",
                                            "progress_distance",
                                            "occupied_threshold",
                                            "free_threshold"};

}  // namespace

void NodeParams::validate() const {
  auto positive = [](const char* name, double v) {
    if (!std::isfinite(v) || v <= 0.0)
      throw InvalidParamsError(std::string("~") + name + " = " + num(v) + "; must be > 0");
  };
  if (planner.empty()) throw InvalidParamsError("~planner is empty; give a planner name (e.g. gvdtg)");
  if (seed < 0) throw InvalidParamsError("~seed = " + std::to_string(seed) + "; must be >= 0");
  positive("robot_radius", robot_radius);
  positive("transform_tolerance", transform_tolerance);
  positive("planner_frequency", planner_frequency);
  positive("progress_timeout", progress_timeout);
  positive("progress_distance", progress_distance);
  if (global_frame.empty()) throw InvalidParamsError("~global_frame is empty");
  if (robot_base_frame.empty()) throw InvalidParamsError("~robot_base_frame is empty");
  if (goal_topic.empty()) throw InvalidParamsError("~goal_topic is empty");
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
  readParam(nh, "global_frame", p.global_frame, "string");
  readParam(nh, "robot_base_frame", p.robot_base_frame, "string");
  readParam(nh, "transform_tolerance", p.transform_tolerance, "double");
  readParam(nh, "planner_frequency", p.planner_frequency, "double");
  readParam(nh, "progress_timeout", p.progress_timeout, "double");
  readParam(nh, "visualize", p.visualize, "bool");
  readParam(nh, "goal_topic", p.goal_topic, "string");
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
  try {
    planner_ = makePlanner(params_.planner, planner_cfg_);  // fail early on a bad name or params file
  } catch (const InvalidParamsError& e) {
    throw InvalidParamsError(std::string("~planner / ~params_file: ") + e.what());
  }

  goal_pub_ = nh_.advertise<geometry_msgs::PoseStamped>(params_.goal_topic, 1, true);
  path_pub_ = nh_.advertise<nav_msgs::Path>("gvdtg/path", 1, true);
  marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("gvdtg/markers", 1, true);
  status_pub_ = nh_.advertise<std_msgs::String>("gvdtg/status", 10, true);
  frontiers_pub_ = nh_.advertise<geometry_msgs::PoseArray>("gvdtg/frontiers", 1, true);
  blacklisted_pub_ = nh_.advertise<geometry_msgs::PoseArray>("gvdtg/frontiers_blacklisted", 1, true);
  chosen_pub_ = nh_.advertise<geometry_msgs::PointStamped>("gvdtg/frontier_chosen", 1, true);

  map_sub_ = nh_.subscribe("map", 1, &ExploreNode::onMap, this);
  update_sub_ = nh_.subscribe("map_updates", 10, &ExploreNode::onMapUpdate, this);
  resume_sub_ = nh_.subscribe("gvdtg/resume", 1, &ExploreNode::onResume, this);
  timer_ = nh_.createTimer(ros::Duration(1.0 / params_.planner_frequency), &ExploreNode::tick, this);
  publishStatus("waiting: no map yet");
  ROS_INFO("gvdtg_explore: planner '%s', %s -> %s, %.2f Hz%s", params_.planner.c_str(), params_.global_frame.c_str(),
           params_.robot_base_frame.c_str(), params_.planner_frequency,
           params_.planner_only ? ", planner-only mode" : "");
}

void ExploreNode::publishStatus(const std::string& text) {
  if (text == last_status_) return;
  last_status_ = text;
  std_msgs::String msg;
  msg.data = text;
  status_pub_.publish(msg);
  ROS_INFO("gvdtg_explore: %s", text.c_str());
}

void ExploreNode::installMap(OccupancyGrid map) {
  if (needsReanchor(map_, map) && planner_) {
    // SLAM maps grow and shift: the planner is told, never re-created, so that what it learned
    // (blacklist, current target) survives a whole-cell change.
    const ReanchorResult r = planner_->reanchor(MapFrame::of(map_), MapFrame::of(map));
    if (r.kept) {
      ROS_INFO("gvdtg_explore: map frame changed; planner re-anchored, %s", r.reason.c_str());
    } else {
      ROS_WARN("gvdtg_explore: map frame changed; planner %s", r.reason.c_str());
      last_goal_.reset();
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
  } catch (const InvalidMapError& e) {
    ROS_ERROR("gvdtg_explore: map rejected: %s", e.what());
    publishStatus(std::string("error: map rejected: ") + e.what());
  }
}

void ExploreNode::onMapUpdate(const map_msgs::OccupancyGridUpdate::ConstPtr& msg) {
  if (!have_map_) return;
  OccupancyGrid updated = map_;
  try {
    applyUpdate(*msg, params_.grid, updated);
    map_ = std::move(updated);
  } catch (const InvalidMapError& e) {
    ROS_ERROR("gvdtg_explore: map update rejected: %s", e.what());
    publishStatus(std::string("error: map update rejected: ") + e.what());
  }
}

void ExploreNode::onResume(const std_msgs::Bool::ConstPtr& msg) {
  paused_ = !msg->data;
  if (paused_) {
    publishStatus("paused");
  } else {
    last_status_.clear();
    last_goal_.reset();
    last_progress_ = ros::Time::now();
    ROS_INFO("gvdtg_explore: resumed");
  }
}

std::optional<Pose2> ExploreNode::robotPose() {
  geometry_msgs::TransformStamped tf;
  try {
    tf = tf_buffer_.lookupTransform(params_.global_frame, params_.robot_base_frame, ros::Time(0));
  } catch (const tf2::TransformException& e) {
    ROS_WARN_THROTTLE(5.0, "gvdtg_explore: no transform %s -> %s: %s", params_.global_frame.c_str(),
                      params_.robot_base_frame.c_str(), e.what());
    return std::nullopt;
  }
  // A stamp of 0 comes from static transforms, which never go stale.
  if (!tf.header.stamp.isZero()) {
    const double age = (ros::Time::now() - tf.header.stamp).toSec();
    if (age > params_.transform_tolerance) {
      ROS_WARN_THROTTLE(5.0, "gvdtg_explore: robot pose is %.2f s old (> ~transform_tolerance %.2f s)", age,
                        params_.transform_tolerance);
      return std::nullopt;
    }
  }
  return toPose2(tf.transform);
}

void ExploreNode::publishGoal(Point2 goal, double yaw, const ros::Time& now) {
  goal_pub_.publish(toPoseStamped(goal, yaw, params_.global_frame, now));
}

void ExploreNode::tick(const ros::TimerEvent&) {
  if (paused_) return;
  if (!have_map_) {
    publishStatus("waiting: no map yet");
    return;
  }
  const std::optional<Pose2> pose = robotPose();
  if (!pose) {
    publishStatus("waiting: no robot pose (" + params_.global_frame + " -> " + params_.robot_base_frame + ")");
    return;
  }
  if (!home_) home_ = *pose;
  const ros::Time now = ros::Time::now();
  if (!planner_) planner_ = makePlanner(params_.planner, planner_cfg_);

  Plan plan;
  try {
    plan = planner_->plan(PlanRequest{map_, *pose, now.toSec(), std::nullopt, params_.visualize});
  } catch (const Error& e) {
    ROS_ERROR_THROTTLE(5.0, "gvdtg_explore: planning failed: %s", e.what());
    publishStatus(std::string("error: planning failed: ") + e.what());
    return;
  }

  const std::string& frame = params_.global_frame;
  if (params_.visualize) marker_pub_.publish(toMarkers(plan.debug, frame, now));
  frontiers_pub_.publish(toPoseArray(plan.debug.frontiers, frame, now));
  blacklisted_pub_.publish(toPoseArray(plan.debug.blacklisted, frame, now));
  if (plan.debug.chosen) chosen_pub_.publish(toPointStamped(plan.debug.chosen->target, frame, now));

  if (plan.status != PlanStatus::Goal) {
    last_goal_.reset();
    if (plan.status == PlanStatus::Done && params_.return_home && !home_sent_) {
      publishGoal(home_->position(), home_->yaw, now);
      path_pub_.publish(toPath({}, frame, now));
      home_sent_ = true;
      publishStatus(statusText(plan.status, "returning home"));
      return;
    }
    if (plan.status == PlanStatus::Done && home_sent_) {
      publishStatus(statusText(plan.status, "returning home"));
      return;
    }
    publishStatus(statusText(plan.status, plan.reason));
    return;
  }

  home_sent_ = false;
  path_pub_.publish(toPath(plan.path, frame, now));
  const double dist = distance(pose->position(), plan.goal);
  const bool new_goal = !last_goal_ || distance(*last_goal_, plan.goal) > 1e-6;
  if (new_goal) {
    double yaw = pose->yaw;
    if (plan.path.size() >= 2) {
      const Point2 a = plan.path[plan.path.size() - 2], b = plan.path.back();
      if (distance(a, b) > 0.0) yaw = std::atan2(b.y - a.y, b.x - a.x);
    }
    publishGoal(plan.goal, yaw, now);
    last_goal_ = plan.goal;
    best_goal_distance_ = dist;
    last_progress_ = now;
  } else if (!params_.planner_only) {
    if (dist < best_goal_distance_ - params_.progress_distance) {
      best_goal_distance_ = dist;
      last_progress_ = now;
    } else if ((now - last_progress_).toSec() > params_.progress_timeout) {
      ROS_WARN("gvdtg_explore: no progress towards goal (%.2f, %.2f) for %.1f s; blacklisting it", plan.goal.x,
               plan.goal.y, params_.progress_timeout);
      planner_->reportFailure(plan.goal, "no progress");
      last_goal_.reset();
    }
  }
  publishStatus(statusText(plan.status, plan.reason));
}

}  // namespace gvdtg::ros1
