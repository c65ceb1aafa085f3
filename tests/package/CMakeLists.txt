# A downstream project that wants only the planner: find_package(gvdtg COMPONENTS planners) must
# work, and gvdtg::planners must bring no OpenCV, yaml-cpp or nlohmann-json along.
cmake_minimum_required(VERSION 3.25)
project(gvdtg_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(gvdtg REQUIRED COMPONENTS planners)
foreach(t gvdtg::core gvdtg::planners)
  get_target_property(_libs ${t} INTERFACE_LINK_LIBRARIES)
  if(_libs MATCHES "OpenCV|opencv|yaml|nlohmann")
    message(FATAL_ERROR "${t} links ${_libs}: a planner user would inherit a file library")
  endif()
endforeach()
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE gvdtg::planners)
