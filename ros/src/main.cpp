// SPDX-License-Identifier: BSD-3-Clause
// gvdtg_explore: ROS 1 exploration node. Exit codes: 0 on shutdown, 2 on invalid parameters,
// 1 on any other start-up error.
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "explore_node.hpp"
#include "gvdtg/common/error.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "gvdtg_explore");
  // Keep a handle alive outside the try: when the last one dies ROS shuts down, logging included,
  // and the error below would be lost.
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  try {
    gvdtg::ros1::ExploreNode node{nh, private_nh};
    while (ros::ok()) {
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.005));
      node.processMaps();
    }
  } catch (const gvdtg::InvalidParamsError& e) {
    ROS_ERROR("gvdtg_explore: invalid parameter: %s", e.what());
    return 2;
  } catch (const std::exception& e) {
    ROS_ERROR("gvdtg_explore: %s", e.what());
    return 1;
  }
  return 0;
}
