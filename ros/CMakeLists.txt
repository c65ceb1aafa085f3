# Optional ROS 1 node gvdtg_explore (Debian's ROS: headers in /usr/include, found by pkg-config).
# GVDTG_ROS=ON requires ROS, AUTO builds when found, OFF never gets here.
find_package(PkgConfig QUIET)
# The explore node sends move_base action goals and serves std_srvs services.
set(GVDTG_ROS_MODULES roscpp tf2_ros nav_msgs map_msgs geometry_msgs visualization_msgs std_msgs sensor_msgs
                      actionlib actionlib_msgs move_base_msgs std_srvs)
# The simulator node also publishes /clock.
set(GVDTG_ROS_SIM_MODULES rosgraph_msgs)
if(PkgConfig_FOUND)
  pkg_check_modules(GVDTG_ROS_DEPS QUIET IMPORTED_TARGET ${GVDTG_ROS_MODULES})
  pkg_check_modules(GVDTG_ROS_SIM_DEPS QUIET IMPORTED_TARGET ${GVDTG_ROS_SIM_MODULES})
endif()
if(NOT GVDTG_ROS_DEPS_FOUND)
  if(GVDTG_ROS STREQUAL "ON")
    message(FATAL_ERROR "GVDTG_ROS=ON but the ROS 1 packages (${GVDTG_ROS_MODULES}) were not found; "
                        "run scripts/install-deps.sh --ros")
  endif()
  message(STATUS "gvdtg: ROS 1 not found, skipping the ROS node (scripts/install-deps.sh --ros installs it)")
  return()
endif()
message(STATUS "gvdtg: building the ROS 1 node gvdtg_explore")

# ROS 1 headers vs C++20: patched copies of the few headers using allocator::rebind.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/RosCxx20Compat.cmake)
set(GVDTG_ROS_COMPAT_DIR ${CMAKE_CURRENT_BINARY_DIR}/cxx20_compat_include)
gvdtg_ros_cxx20_compat(${GVDTG_ROS_COMPAT_DIR} /usr/include)

# Message conversions: pure functions, unit-tested without a roscore.
add_library(gvdtg_ros_conversions STATIC src/conversions.cpp src/status.cpp)
target_include_directories(gvdtg_ros_conversions BEFORE PUBLIC ${GVDTG_ROS_COMPAT_DIR})
target_include_directories(gvdtg_ros_conversions PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gvdtg_ros_conversions PUBLIC gvdtg::registry PkgConfig::GVDTG_ROS_DEPS
                                            PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(gvdtg_ros_conversions PRIVATE ${GVDTG_WARNINGS})

add_executable(gvdtg_explore src/main.cpp src/explore_node.cpp)
target_link_libraries(gvdtg_explore PRIVATE gvdtg_ros_conversions)
# Stage a catkin-free ROS package in <build>/ros/gvdtg so `roslaunch gvdtg explore.launch` works
# with ROS_PACKAGE_PATH=<build>/ros.
set(GVDTG_ROS_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/gvdtg)
set_target_properties(gvdtg_explore PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${GVDTG_ROS_PACKAGE_DIR})
foreach(_f package.xml launch/explore.launch launch/sim.launch rviz/explore.rviz)
  configure_file(${_f} ${GVDTG_ROS_PACKAGE_DIR}/${_f} COPYONLY)
endforeach()
target_compile_options(gvdtg_explore PRIVATE ${GVDTG_WARNINGS})
install(TARGETS gvdtg_explore RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The simulated robot, navigation and SLAM window: no ROS, unit-tested without a roscore.
add_library(gvdtg_ros_sim STATIC src/sim_robot.cpp)
target_include_directories(gvdtg_ros_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gvdtg_ros_sim PUBLIC gvdtg::sim)
target_compile_options(gvdtg_ros_sim PRIVATE ${GVDTG_WARNINGS})

if(GVDTG_ROS_SIM_DEPS_FOUND)
  message(STATUS "gvdtg: building the ROS 1 simulator node gvdtg_sim_node")
  add_executable(gvdtg_sim_node src/sim_node.cpp)
  target_link_libraries(gvdtg_sim_node PRIVATE gvdtg_ros_conversions gvdtg_ros_sim PkgConfig::GVDTG_ROS_SIM_DEPS)
  set_target_properties(gvdtg_sim_node PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${GVDTG_ROS_PACKAGE_DIR})
  target_compile_options(gvdtg_sim_node PRIVATE ${GVDTG_WARNINGS})
  install(TARGETS gvdtg_sim_node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  message(STATUS "gvdtg: ${GVDTG_ROS_SIM_MODULES} not all found, skipping gvdtg_sim_node "
                 "(scripts/install-deps.sh --ros installs them)")
endif()
install(DIRECTORY launch rviz DESTINATION ${CMAKE_INSTALL_DATADIR}/gvdtg/ros)

if(GVDTG_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(gvdtg_ros_conversions_tests test/conversions_test.cpp test/status_test.cpp)
  target_link_libraries(gvdtg_ros_conversions_tests PRIVATE gvdtg_ros_conversions GTest::gtest_main
                                                            nlohmann_json::nlohmann_json)
  target_compile_options(gvdtg_ros_conversions_tests PRIVATE ${GVDTG_WARNINGS})
  gtest_discover_tests(gvdtg_ros_conversions_tests TEST_PREFIX "ros." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
  add_executable(gvdtg_ros_sim_tests test/sim_robot_test.cpp)
  target_link_libraries(gvdtg_ros_sim_tests PRIVATE gvdtg_ros_sim gvdtg_ros_conversions GTest::gtest_main)
  target_compile_options(gvdtg_ros_sim_tests PRIVATE ${GVDTG_WARNINGS})
  target_compile_definitions(gvdtg_ros_sim_tests PRIVATE GVDTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(gvdtg_ros_sim_tests TEST_PREFIX "ros." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

  find_program(GVDTG_ROSCORE roscore)
  if(GVDTG_ROSCORE)
    add_executable(gvdtg_ros_node_tests test/node_test.cpp)
    target_link_libraries(gvdtg_ros_node_tests PRIVATE gvdtg_ros_conversions GTest::gtest nlohmann_json::nlohmann_json)
    target_compile_options(gvdtg_ros_node_tests PRIVATE ${GVDTG_WARNINGS})
    target_compile_definitions(gvdtg_ros_node_tests PRIVATE
      GVDTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GVDTG_ROSCORE="${GVDTG_ROSCORE}"
      GVDTG_EXPLORE_NODE="$<TARGET_FILE:gvdtg_explore>" GVDTG_ROS_TEST_PLANNER="gvdtg")
    add_dependencies(gvdtg_ros_node_tests gvdtg_explore)
    # One process: one roscore on a free loopback port for all cases; a watchdog bounds it.
    add_test(NAME gvdtg_ros_node_tests COMMAND gvdtg_ros_node_tests)
    set_tests_properties(gvdtg_ros_node_tests PROPERTIES TIMEOUT 240)
    if(TARGET gvdtg_sim_node)
      add_executable(gvdtg_ros_sim_node_tests test/sim_node_test.cpp)
      target_link_libraries(gvdtg_ros_sim_node_tests PRIVATE PkgConfig::GVDTG_ROS_DEPS PkgConfig::GVDTG_ROS_SIM_DEPS
                                                             GTest::gtest)
      target_include_directories(gvdtg_ros_sim_node_tests BEFORE PRIVATE ${GVDTG_ROS_COMPAT_DIR})
      target_include_directories(gvdtg_ros_sim_node_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
      target_compile_options(gvdtg_ros_sim_node_tests PRIVATE ${GVDTG_WARNINGS})
      target_compile_definitions(gvdtg_ros_sim_node_tests PRIVATE
        GVDTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GVDTG_ROSCORE="${GVDTG_ROSCORE}"
        GVDTG_SIM_NODE="$<TARGET_FILE:gvdtg_sim_node>")
      add_dependencies(gvdtg_ros_sim_node_tests gvdtg_sim_node)
      add_test(NAME gvdtg_ros_sim_node_tests COMMAND gvdtg_ros_sim_node_tests)
      set_tests_properties(gvdtg_ros_sim_node_tests PROPERTIES TIMEOUT 180)
      # Closed loop: gvdtg_explore explores S1, a real map and a map corrected mid-run against
      # gvdtg_sim_node in lock-step; the CLI's run of the same map is the reference time and goals.
      add_executable(gvdtg_ros_explore_sim_tests test/explore_sim_test.cpp)
      target_link_libraries(gvdtg_ros_explore_sim_tests PRIVATE gvdtg_ros_conversions PkgConfig::GVDTG_ROS_SIM_DEPS
                                                                GTest::gtest nlohmann_json::nlohmann_json)
      target_compile_options(gvdtg_ros_explore_sim_tests PRIVATE ${GVDTG_WARNINGS})
      target_compile_definitions(gvdtg_ros_explore_sim_tests PRIVATE
        GVDTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GVDTG_ROSCORE="${GVDTG_ROSCORE}"
        GVDTG_SIM_NODE="$<TARGET_FILE:gvdtg_sim_node>" GVDTG_EXPLORE_NODE="$<TARGET_FILE:gvdtg_explore>"
        GVDTG_CLI="$<TARGET_FILE:gvdtg_cli>")
      # sim.launch record:=true: roslaunch finds the staged package here and rosbag's package.xml
      # where Debian installs it.
      find_program(GVDTG_ROSLAUNCH_FOR_TESTS roslaunch)
      find_program(GVDTG_ROSBAG rosbag)
      if(GVDTG_ROSLAUNCH_FOR_TESTS AND GVDTG_ROSBAG)
        target_compile_definitions(gvdtg_ros_explore_sim_tests PRIVATE
          GVDTG_ROSLAUNCH="${GVDTG_ROSLAUNCH_FOR_TESTS}" GVDTG_ROSBAG="${GVDTG_ROSBAG}"
          GVDTG_ROS_PACKAGE_PATH="${CMAKE_CURRENT_BINARY_DIR}:/usr/share")
      endif()
      add_dependencies(gvdtg_ros_explore_sim_tests gvdtg_sim_node gvdtg_explore gvdtg_cli)
      add_test(NAME gvdtg_ros_explore_sim_tests COMMAND gvdtg_ros_explore_sim_tests)
      set_tests_properties(gvdtg_ros_explore_sim_tests PROPERTIES TIMEOUT 720 COST 240)  # started first (tests/CMakeLists.txt)
    endif()
  else()
    message(STATUS "gvdtg: roscore not found; the ROS node integration test is not registered")
  endif()
  # The launch file resolves (package found, node found, args valid) without starting anything.
  find_program(GVDTG_ROSLAUNCH roslaunch)
  if(GVDTG_ROSLAUNCH)
    add_test(NAME gvdtg_ros_launch_file
             COMMAND ${CMAKE_COMMAND} -E env ROS_PACKAGE_PATH=${CMAKE_CURRENT_BINARY_DIR} ROS_HOME=${CMAKE_CURRENT_BINARY_DIR}/roshome
                     ${GVDTG_ROSLAUNCH} --args gvdtg_explore gvdtg explore.launch)
    set_tests_properties(gvdtg_ros_launch_file PROPERTIES TIMEOUT 60 PASS_REGULAR_EXPRESSION "gvdtg/gvdtg_explore")
    # sim.launch: both nodes resolve, and the explore node gets the goal interface.
    foreach(_node gvdtg_sim gvdtg_explore)
      add_test(NAME gvdtg_ros_sim_launch_file_${_node}
               COMMAND ${CMAKE_COMMAND} -E env ROS_PACKAGE_PATH=${CMAKE_CURRENT_BINARY_DIR} ROS_HOME=${CMAKE_CURRENT_BINARY_DIR}/roshome
                       ${GVDTG_ROSLAUNCH} --args ${_node} gvdtg sim.launch map:=${PROJECT_SOURCE_DIR}/maps/S1.yaml record:=true)
    endforeach()
    set_tests_properties(gvdtg_ros_sim_launch_file_gvdtg_sim PROPERTIES TIMEOUT 60 PASS_REGULAR_EXPRESSION "gvdtg/gvdtg_sim_node")
    set_tests_properties(gvdtg_ros_sim_launch_file_gvdtg_explore PROPERTIES TIMEOUT 60 PASS_REGULAR_EXPRESSION "gvdtg/gvdtg_explore")
  endif()
endif()
