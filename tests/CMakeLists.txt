find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per module folder: tests/<module>/*_test.cpp -> gvdtg_<module>_tests.
file(GLOB GVDTG_TEST_MODULES LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(module ${GVDTG_TEST_MODULES})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${module} AND NOT module STREQUAL "data")
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
    if(sources)
      add_executable(gvdtg_${module}_tests ${sources})
      target_link_libraries(gvdtg_${module}_tests PRIVATE gvdtg::gvdtg GTest::gtest_main OpenCVModules::OpenCVModules)
          target_include_directories(gvdtg_${module}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
      target_compile_definitions(gvdtg_${module}_tests PRIVATE
        GVDTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GVDTG_BINARY_DIR="${PROJECT_BINARY_DIR}")
      target_compile_options(gvdtg_${module}_tests PRIVATE ${GVDTG_WARNINGS})
      if(module STREQUAL "cli")
        # The CLI tests run the gvdtg binary: build it first and tell the tests where it is.
        if(TARGET gvdtg_cli)
          add_dependencies(gvdtg_${module}_tests gvdtg_cli)
          target_compile_definitions(gvdtg_${module}_tests PRIVATE GVDTG_CLI_PATH="$<TARGET_FILE:gvdtg_cli>")
          target_link_libraries(gvdtg_${module}_tests PRIVATE nlohmann_json::nlohmann_json)
        else()
          target_compile_definitions(gvdtg_${module}_tests PRIVATE GVDTG_CLI_PATH="${PROJECT_BINARY_DIR}/apps/gvdtg/gvdtg")
        endif()
      endif()
      gtest_discover_tests(gvdtg_${module}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
    endif()
  endif()
endforeach()

# make test-tsan: the threaded parts of gvdtg (experiments::runBench and the episodes it runs in
# worker threads; WorkerPool and the sampler passes it runs) in one small executable, so the
# ThreadSanitizer tree builds the library and these two test files only (docs/RELIABILITY.md). Not registered with ctest: the Makefile runs it.
if(GVDTG_TSAN)
  add_executable(gvdtg_tsan_tests experiments/bench_runner_test.cpp common/worker_pool_test.cpp)
  target_link_libraries(gvdtg_tsan_tests PRIVATE gvdtg::gvdtg GTest::gtest_main OpenCVModules::OpenCVModules)
  target_include_directories(gvdtg_tsan_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(gvdtg_tsan_tests PRIVATE ${GVDTG_WARNINGS})
endif()

# CLI smoke test of `gvdtg bench`: one short run, a resumed rerun (must not run again), a merge.
if(TARGET gvdtg_cli)
  set(_bench_dir ${PROJECT_BINARY_DIR}/bench_smoke)
  add_test(NAME gvdtg_cli_bench_smoke COMMAND sh -c
    "set -e; rm -rf '${_bench_dir}'; \
     $<TARGET_FILE:gvdtg_cli> bench --maps '${PROJECT_SOURCE_DIR}/maps/houseexpo_0a1b29.yaml' --planners nearest-frontier --seeds 1 --jobs 1 --out '${_bench_dir}/a' 2>/dev/null >/dev/null; \
     $<TARGET_FILE:gvdtg_cli> bench --maps '${PROJECT_SOURCE_DIR}/maps/houseexpo_0a1b29.yaml' --planners nearest-frontier --seeds 1 --jobs 1 --out '${_bench_dir}/a' 2>&1 >/dev/null | grep -q '(resumed)'; \
     $<TARGET_FILE:gvdtg_cli> bench --merge '${_bench_dir}/a' --out '${_bench_dir}/m' >/dev/null; \
     grep -q '| houseexpo_0a1b29 | nearest-frontier |.*| 300 | [01]/1 |' '${_bench_dir}/m/table.md'; \
     test -s '${_bench_dir}/m/coverage.png' && test -s '${_bench_dir}/m/trajectories.png' && \
     test \"$(wc -l < '${_bench_dir}/m/results.csv')\" -eq 2")
  set_tests_properties(gvdtg_cli_bench_smoke PROPERTIES TIMEOUT 120)
endif()

# End-to-end test of the replay viewer (viewer/, `gvdtg view`) in headless Chromium over WebDriver.
# Exit code 77 (skipped) only where Chromium or chromedriver is missing; scripts/install-deps.sh
# installs both.
if(TARGET gvdtg_cli)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME gvdtg_viewer_e2e COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer_e2e.py
      --gvdtg $<TARGET_FILE:gvdtg_cli> --source-dir ${PROJECT_SOURCE_DIR}
      --work ${PROJECT_BINARY_DIR}/viewer_e2e --screenshot ${PROJECT_BINARY_DIR}/viewer_e2e.png)
  else()
    add_test(NAME gvdtg_viewer_e2e COMMAND sh -c "echo 'SKIP: python3 not found, the viewer test did not run'; exit 77")
  endif()
  set_tests_properties(gvdtg_viewer_e2e PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()

# The viewer's replay model (viewer/replay.js) under Node.js, when Node.js is installed (skipped,
# exit 77, where it is not; the end-to-end test above drives the same model in Chromium).
find_program(GVDTG_NODE NAMES node nodejs)
if(GVDTG_NODE)
  add_test(NAME gvdtg_viewer_model COMMAND ${GVDTG_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/replay_model_test.js
    ${PROJECT_SOURCE_DIR}/viewer)
else()
  add_test(NAME gvdtg_viewer_model COMMAND sh -c "echo 'SKIP: Node.js not found, the viewer model test did not run'; exit 77")
endif()
set_tests_properties(gvdtg_viewer_model PROPERTIES TIMEOUT 30 SKIP_RETURN_CODE 77)

# The installed package, as a downstream project uses it: install into the build tree, then
# configure, build and run tests/package (a planner user who links gvdtg::planners only).
set(_pkg ${PROJECT_BINARY_DIR}/package_test)
add_test(NAME gvdtg_package_consumer COMMAND sh -c
  "set -e; rm -rf '${_pkg}'; \
   '${CMAKE_COMMAND}' --install '${PROJECT_BINARY_DIR}' --prefix '${_pkg}/prefix' >/dev/null; \
   '${CMAKE_COMMAND}' -S '${CMAKE_CURRENT_SOURCE_DIR}/package' -B '${_pkg}/build' -G Ninja \
     -DCMAKE_PREFIX_PATH='${_pkg}/prefix' -DCMAKE_BUILD_TYPE=Release >/dev/null; \
   '${CMAKE_COMMAND}' --build '${_pkg}/build' >/dev/null; \
   '${_pkg}/build/consumer'")
set_tests_properties(gvdtg_package_consumer PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "consumer: goal")

# The smoke suite end to end (bench/suites/smoke.yaml: two maps, three planners, one seed): the
# suite summary exists and parses. No performance threshold: the suite is the instrument.
if(TARGET gvdtg_cli)
  set(_suite_dir ${PROJECT_BINARY_DIR}/suite_smoke)
  add_test(NAME gvdtg_cli_suite_smoke COMMAND sh -c
    "set -e; rm -rf '${_suite_dir}'; \
     $<TARGET_FILE:gvdtg_cli> bench --suite '${PROJECT_SOURCE_DIR}/bench/suites/smoke.yaml' --jobs 2 --quiet --out '${_suite_dir}' >/dev/null; \
     python3 -c \"import json, sys; s = json.load(open(sys.argv[1])); \
assert [p['planner'] for p in s['overall']] == ['gvdtg', 'nearest-frontier', 'explore-lite'], s['overall']; \
assert len(s['maps']) == 2 and all(p['maps'] + len(s['unsolved']) == 2 for p in s['overall']); \
print('suite smoke:', [(p['planner'], round(p['median_ratio'], 3)) for p in s['overall']])\" '${_suite_dir}/suite.json'; \
     test -s '${_suite_dir}/ratios.png' && test -s '${_suite_dir}/coverage_families.png' && grep -q '^## Suite' '${_suite_dir}/table.md'")
  # COST: ctest -j starts the longest tests first (a fresh tree has no timings to go by), so that
  # they do not run alone at the end.
  set_tests_properties(gvdtg_cli_suite_smoke PROPERTIES TIMEOUT 600 COST 140)
endif()
