// SPDX-License-Identifier: BSD-3-Clause
// Reading private parameters with errors that name them.
#pragma once

#include <string>

#include <ros/ros.h>

#include "gvdtg/common/error.hpp"

namespace gvdtg::ros1 {

/// Reads ~name into `value` when it is set; a value of another type throws, because silently
/// keeping the default would hide a typo in a launch file.
/// @throw InvalidParamsError naming the parameter and the expected type.
template <typename T>
void readParam(const ros::NodeHandle& nh, const std::string& name, T& value, const char* type) {
  if (!nh.hasParam(name)) return;
  if (!nh.getParam(name, value)) throw InvalidParamsError("~" + name + " has the wrong type; expected " + type);
}

}  // namespace gvdtg::ros1
