cmake_minimum_required(VERSION 3.25)
project(gvdtg VERSION 0.1.0 LANGUAGES CXX)

option(GVDTG_BUILD_TESTS "Build the gtest suites" ON)
option(GVDTG_BUILD_BENCHMARKS "Build the Google Benchmark programs" OFF)
option(GVDTG_BUILD_APPS "Build the gvdtg command-line tool" ON)
set(GVDTG_ROS AUTO CACHE STRING "Build the ROS 1 node in ros/: ON, OFF or AUTO (when the ROS 1 dev packages are found)")
set_property(CACHE GVDTG_ROS PROPERTY STRINGS ON OFF AUTO)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(OpenCVModules REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nanoflann REQUIRED)
find_package(nlohmann_json REQUIRED)

set(GVDTG_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)

# The library: every module under src/. One target so users link one thing (gvdtg::gvdtg).
file(GLOB_RECURSE GVDTG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gvdtg ${GVDTG_SOURCES})
add_library(gvdtg::gvdtg ALIAS gvdtg)
target_include_directories(gvdtg
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gvdtg PRIVATE OpenCVModules::OpenCVModules yaml-cpp nanoflann::nanoflann nlohmann_json::nlohmann_json)
target_compile_options(gvdtg PRIVATE ${GVDTG_WARNINGS})
set_target_properties(gvdtg PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(GVDTG_BUILD_APPS)
  add_subdirectory(apps/gvdtg)
endif()
if(GVDTG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GVDTG_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(NOT GVDTG_ROS STREQUAL "OFF")
  include(GNUInstallDirs)
  add_subdirectory(ros)
endif()
add_subdirectory(tools)

# Install + package config so another project can find_package(gvdtg).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS gvdtg EXPORT gvdtgTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/gvdtg DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT gvdtgTargets NAMESPACE gvdtg:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gvdtg)
configure_package_config_file(cmake/gvdtgConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/gvdtgConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gvdtg)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gvdtgConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES cmake/FindOpenCVModules.cmake ${CMAKE_CURRENT_BINARY_DIR}/gvdtgConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/gvdtgConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gvdtg)
