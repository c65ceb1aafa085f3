# libFuzzer targets (clang only; configured when -DGVDTG_FUZZ=ON, normally with -DGVDTG_SANITIZE=ON).
#   make fuzz FUZZ_SECONDS=60
# Each fuzz/<target>.cpp becomes fuzz_<target>; seeds live in fuzz/corpus/<target>/.
foreach(target map_loader planner_cycle)
  add_executable(fuzz_${target} ${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE gvdtg::gvdtg)
  target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(fuzz_${target} PRIVATE ${GVDTG_WARNINGS})
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
