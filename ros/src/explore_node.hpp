// SPDX-License-Identifier: BSD-3-Clause
// The gvdtg_explore node: map + TF in, goal / path / markers / status out. No algorithms here.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/PolygonStamped.h>
#include <map_msgs/OccupancyGridUpdate.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_srvs/SetBool.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "gvdtg/planner/bounded_planner.hpp"
#include "gvdtg/planner/exploration_planner.hpp"
#include "gvdtg/registry/factory.hpp"
#include "gvdtg_ros/conversions.hpp"
#include "gvdtg_ros/status.hpp"

namespace gvdtg::ros1 {

/// Node parameters (private namespace ~). Names follow explore_lite where it has an equivalent.
struct NodeParams {
  std::string planner = "gvdtg";  ///< planner name for makePlanner()
  std::string params_file;        ///< library YAML params file ("" = defaults)
  int seed = 1;                   ///< seed of every random choice, >= 0
  double robot_radius = 0.105;    ///< robot disk radius [m], > 0
  double max_speed = 0.3;         ///< the robot's speed limit, for the planner's estimates in seconds [m/s], > 0
  double max_turn_rate = 0.3;     ///< the robot's turn-rate limit, for the same [rad/s], > 0
  /// The navigation stack's costmap inflation radius when the user gives it [m], >= 0; 0 = unknown.
  /// A ~robot_radius below it gets a warning at start-up (radiusWarning()).
  double costmap_inflation_radius = 0.0;
  std::string global_frame = "map";                  ///< frame of the map and of published goals
  std::string robot_base_frame = "base_link";        ///< robot frame looked up in TF
  double transform_tolerance = 0.3;                  ///< max age of the robot pose transform [s], > 0
  double planner_frequency = 1.0;                    ///< replanning rate [Hz], > 0
  double progress_timeout = 30.0;                    ///< no progress towards a goal this long -> blacklist [s], > 0
  bool visualize = true;                             ///< publish gvdtg/markers
  std::string goal_interface = "action";             ///< action (move_base action) | simple (goal_topic)
  std::string move_base_action = "move_base";        ///< name of the move_base action server
  std::string goal_topic = "move_base_simple/goal";  ///< where simple goals go (geometry_msgs/PoseStamped)
  /// A goal in force is replaced only when the planner's goal moved more than this from it [m], >= 0
  double goal_update_distance = 0.25;
  bool planner_only = false;       ///< publish goal and path only; nobody drives them
  bool return_home = false;        ///< when done, send the start pose as the last goal
  double progress_distance = 0.1;  ///< getting this much closer to the goal counts as progress [m], > 0
  GridConversionParams grid;       ///< occupied_threshold / free_threshold

  /// @throw InvalidParamsError naming the parameter and its value.
  void validate() const;
};

/// Reads NodeParams from the private handle. Wrongly typed values throw.
/// @throw InvalidParamsError naming the parameter.
NodeParams readParams(const ros::NodeHandle& private_nh);

using MoveBaseClient = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;

class ExploreNode {
 public:
  /// @throw InvalidParamsError for invalid parameters or an unknown planner name.
  ExploreNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  /// Takes in the map messages that have arrived; the spin loop of main() calls it between the
  /// other callbacks.
  void processMaps() { map_queue_.callAvailable(); }

 private:
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onMapUpdate(const map_msgs::OccupancyGridUpdate::ConstPtr& msg);
  void onResume(const std_msgs::Bool::ConstPtr& msg);
  /// A new exploration boundary (no vertices: none); a bad one is logged and the old one kept.
  void onBoundary(const geometry_msgs::PolygonStamped::ConstPtr& msg);
  /// makePlanner(), wrapped in a BoundedPlanner unless the params file's boundary already did.
  void createPlanner();
  bool onSetRunning(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  /// Pauses (cancelling the action goal in force, so the robot stops) or resumes; returns what it did.
  std::string setRunning(bool run);
  /// Arms the one-shot timer for the next planning cycle, at the next whole multiple of the period.
  void scheduleTick();
  void onTimer(const ros::TimerEvent& event);
  void tick(const ros::TimerEvent&);
  /// The robot pose from TF at `now` (or the newest), or nullopt with why it is not there (no
  /// transform, or a stale one).
  std::optional<Pose2> robotPose(const ros::Time& now, std::string& why);
  /// Sets state and detail, logs the line when it changed, and publishes the status.
  void publishStatus(const std::string& state, const std::string& detail = {});
  /// Whether a goal can be sent now (the action server is there, or the simple interface is used).
  bool goalChannelReady();
  void sendGoal(Point2 goal, double yaw, const ros::Time& now);
  void onGoalDone(std::uint64_t id, const actionlib::SimpleClientGoalState& state);
  /// Tells the planner that the goal in force failed, and records why.
  void failGoal(const std::string& reason);
  void installMap(OccupancyGrid map);
  void countMapArea();

  NodeParams params_;
  PlannerConfig planner_cfg_;
  ros::NodeHandle nh_;
  // The map topics have a queue of their own, which a planning cycle drains before it plans: map
  // data that came in while the cycle waited for its pose is planned with at once rather than a
  // cycle later (see processMaps()).
  ros::CallbackQueue map_queue_;
  ros::NodeHandle map_nh_;
  ros::NodeHandle private_nh_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber map_sub_, update_sub_, resume_sub_, boundary_sub_;
  ros::Publisher goal_pub_, path_pub_, marker_pub_, status_pub_;
  ros::Publisher frontiers_pub_, blacklisted_pub_, chosen_pub_;
  ros::ServiceServer running_srv_;
  ros::Timer timer_;
  std::unique_ptr<MoveBaseClient> move_base_;  ///< set with goal_interface action
  bool server_was_connected_ = false;
  bool server_seen_ = false;   ///< connected once: losing it is an error, never having it is waiting
  std::uint64_t goal_id_ = 0;  ///< id of the last goal sent, so that a late result of an older one is ignored

  std::unique_ptr<ExplorationPlanner> planner_;
  planner::BoundedPlanner* bounded_ = nullptr;         ///< planner_ itself, or what it wraps
  std::optional<std::vector<Point2>> topic_boundary_;  ///< the last gvdtg/boundary, over the params file's
  OccupancyGrid map_;
  ros::Time map_stamp_;  ///< of the full map map_ was made from: older map_updates are dropped
  bool have_map_ = false;
  bool paused_ = false;
  std::optional<Pose2> home_;
  bool home_sent_ = false;
  std::optional<Point2> goal_;  ///< the goal in force: sent and not finished
  double best_goal_distance_ = 0.0;
  ros::Time last_progress_;
  std::optional<ros::Time> pose_lost_since_;  ///< since when the pose lookup fails; unset while it works
  std::string last_status_text_;
  ExploreStatus status_;
};

}  // namespace gvdtg::ros1
