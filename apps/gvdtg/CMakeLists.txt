find_package(CLI11 REQUIRED)
file(GLOB GVDTG_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(gvdtg_cli ${GVDTG_APP_SOURCES})
set_target_properties(gvdtg_cli PROPERTIES OUTPUT_NAME gvdtg)
target_link_libraries(gvdtg_cli PRIVATE gvdtg::gvdtg CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(gvdtg_cli PRIVATE ${GVDTG_WARNINGS})
# `gvdtg view` finds the viewer's files in the source tree when not installed.
target_compile_definitions(gvdtg_cli PRIVATE GVDTG_VIEWER_SOURCE_DIR="${PROJECT_SOURCE_DIR}/viewer"
                                            GVDTG_SUITES_DIR="${PROJECT_SOURCE_DIR}/bench/suites")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/viewer/ DESTINATION share/gvdtg/viewer)  # found from <prefix>/bin/gvdtg
install(TARGETS gvdtg_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
