# Developer tools. make_maps regenerates the built-in maps:
#   build/tools/make_maps --out maps --preview docs/img/maps_preview.png
# It draws on the map families' canvas (src/experiments/internal/map_canvas.hpp).
add_executable(make_maps make_maps.cpp)
target_link_libraries(make_maps PRIVATE gvdtg::experiments OpenCVModules::OpenCVModules)
target_include_directories(make_maps PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(make_maps PRIVATE ${GVDTG_WARNINGS})
# The maps test reruns the generator and compares its output with the committed maps.
if(TARGET gvdtg_maps_tests)
  add_dependencies(gvdtg_maps_tests make_maps)
  target_compile_definitions(gvdtg_maps_tests PRIVATE GVDTG_MAKE_MAPS_EXE="$<TARGET_FILE:make_maps>")
endif()
# make_families writes the generated benchmark worlds (experiments/map_families.hpp):
#   build/tools/make_families --out out/families --seeds 1-3 --preview out/families/preview.png
add_executable(make_families make_families.cpp)
target_link_libraries(make_families PRIVATE gvdtg::gvdtg OpenCVModules::OpenCVModules)
target_compile_options(make_families PRIVATE ${GVDTG_WARNINGS})

# make_suites writes the benchmark suite files:  build/tools/make_suites --root . --out bench/suites
add_executable(make_suites make_suites.cpp)
target_link_libraries(make_suites PRIVATE gvdtg::experiments)
target_compile_options(make_suites PRIVATE ${GVDTG_WARNINGS})
