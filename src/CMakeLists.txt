# The library's modules as targets that enforce the layers of docs/architecture.md: a target links
# only the targets below it, and scripts/check-module-arrows.py checks the includes against the
# same table. Sources are listed, not globbed, so a new file is a visible change of its module.

# gvdtg_module(NAME SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...): a static library gvdtg_NAME,
# aliased gvdtg::NAME and exported as gvdtg::NAME.
function(gvdtg_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(gvdtg_${name} ${M_SOURCES})
  add_library(gvdtg::${name} ALIAS gvdtg_${name})
  target_include_directories(gvdtg_${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(gvdtg_${name} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  target_compile_options(gvdtg_${name} PRIVATE ${GVDTG_WARNINGS})
  set_target_properties(gvdtg_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name})
endfunction()

# common, grid, gvd, topology, frontier: the paper's algorithms. Standard library and nanoflann only.
gvdtg_module(core
  SOURCES
    common/error.cpp common/motion_model.cpp common/worker_pool.cpp
    grid/footprint.cpp grid/grid_algorithms.cpp grid/map_delta.cpp grid/occupancy_grid.cpp grid/polygon.cpp
    grid/robot_reach.cpp
    gvd/denoiser.cpp gvd/hierarchical_sampler.cpp gvd/obstacle_index.cpp
    topology/connectivity_oracle.cpp topology/free_space_probe.cpp topology/mean_shift.cpp
    topology/point_index.cpp topology/topo_graph.cpp topology/graph_store.cpp topology/graph_maintainer.cpp
    topology/component_joiner.cpp topology/graph_search.cpp topology/distance_cache.cpp topology/kept_search.cpp
    topology/regions.cpp
    frontier/grid_frontiers.cpp frontier/morphological_detector.cpp frontier/nearest_frontier_target.cpp
    frontier/frontier_reach.cpp
  PUBLIC_DEPS Threads::Threads nanoflann::nanoflann)

# The planner interface, the GVD-TG planner and the baselines.
gvdtg_module(planners
  SOURCES
    planner/exploration_planner.cpp planner/gvdtg_planner.cpp planner/planner_core.cpp planner/cycle_delta.cpp
    planner/stand_points.cpp planner/ray_visibility.cpp planner/frontier_neighbours.cpp planner/tour_ordering.cpp
    planner/target_selection.cpp planner/path_refinement.cpp planner/grid_frontier_planner.cpp
    planner/viewpoint_selector.cpp planner/blacklist.cpp planner/honest_end.cpp planner/bounded_planner.cpp
    baselines/explore_lite.cpp baselines/nearest_frontier.cpp
  PUBLIC_DEPS gvdtg::core)

# The simulator: world, lidar, mapper, path follower, episode.
gvdtg_module(sim
  SOURCES sim/episode.cpp sim/faults.cpp sim/lidar.cpp sim/mapper.cpp sim/path_follower.cpp sim/sim_params.cpp sim/world.cpp
  PUBLIC_DEPS gvdtg::planners)

# Files and figures: the only module that sees OpenCV, yaml-cpp and nlohmann-json (privately).
gvdtg_module(io
  SOURCES
    io/bench_figures.cpp io/figures.cpp io/graph_output.cpp io/map_io.cpp io/outputs.cpp
    io/params_file.cpp io/replay.cpp io/suite_file.cpp io/topology_figure.cpp
  PUBLIC_DEPS gvdtg::sim
  PRIVATE_DEPS OpenCVModules::OpenCVModules yaml-cpp nlohmann_json::nlohmann_json)

# makePlanner(name) with the presets and ablations.
gvdtg_module(registry SOURCES registry/factory.cpp PUBLIC_DEPS gvdtg::io)

# The bench runner, its reports and the known-map reference tour.
gvdtg_module(experiments
  SOURCES experiments/bench_report.cpp experiments/bench_runner.cpp experiments/reference_tour.cpp
    experiments/suite.cpp experiments/suite_report.cpp
    experiments/map_canvas.cpp experiments/map_checks.cpp experiments/map_families.cpp
    experiments/map_families_open.cpp experiments/map_families_rooms.cpp experiments/map_variants.cpp
  PUBLIC_DEPS gvdtg::registry
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

# Everything, for users who want one name.
add_library(gvdtg INTERFACE)
add_library(gvdtg::gvdtg ALIAS gvdtg)
target_link_libraries(gvdtg INTERFACE gvdtg::experiments)
set(GVDTG_LIBRARY_TARGETS gvdtg_core gvdtg_planners gvdtg_sim gvdtg_io gvdtg_registry gvdtg_experiments gvdtg
    PARENT_SCOPE)
