# Finds the three OpenCV modules gvdtg uses (core, imgproc, imgcodecs) from Debian's per-module
# -dev packages, which ship no OpenCVConfig.cmake (that comes only with the whole libopencv-dev).
# Defines the imported target OpenCVModules::OpenCVModules.
find_path(OpenCVModules_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
foreach(m core imgproc imgcodecs)
  find_library(OpenCVModules_${m}_LIBRARY NAMES opencv_${m})
  list(APPEND OpenCVModules_LIBRARIES ${OpenCVModules_${m}_LIBRARY})
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVModules REQUIRED_VARS OpenCVModules_INCLUDE_DIR
  OpenCVModules_core_LIBRARY OpenCVModules_imgproc_LIBRARY OpenCVModules_imgcodecs_LIBRARY)
if(OpenCVModules_FOUND AND NOT TARGET OpenCVModules::OpenCVModules)
  add_library(OpenCVModules::OpenCVModules INTERFACE IMPORTED)
  set_target_properties(OpenCVModules::OpenCVModules PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OpenCVModules_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${OpenCVModules_LIBRARIES}")
endif()
