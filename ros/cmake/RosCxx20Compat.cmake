# Makes Debian's ROS 1 headers usable from C++20 (see include/gvdtg_ros/cxx20_allocator_compat.hpp):
# copies every header under <sysroot include>/{ros,<msg packages>} that uses
# `ContainerAllocator::template rebind<` into OUT_DIR, patched, and sets ${OUT_VAR} to OUT_DIR.
function(gvdtg_ros_cxx20_compat OUT_DIR INCLUDE_ROOT)
  set(_dirs ros std_msgs geometry_msgs nav_msgs map_msgs visualization_msgs actionlib_msgs
            rosgraph_msgs sensor_msgs tf2_msgs move_base_msgs std_srvs)
  foreach(_d ${_dirs})
    file(GLOB _headers ${INCLUDE_ROOT}/${_d}/*.h)
    foreach(_h ${_headers})
      file(READ ${_h} _text)
      string(FIND "${_text}" "ContainerAllocator::template rebind<" _pos)
      if(_pos EQUAL -1)
        continue()
      endif()
      string(REPLACE "ContainerAllocator::template rebind<"
                     "::gvdtg_ros_compat::Rebind<ContainerAllocator>::template rebind<" _text "${_text}")
      # Quoted includes resolved next to the original file must still find it there.
      string(REGEX REPLACE "#include \"([^\"/]+)\"" "#include <${_d}/\\1>" _text "${_text}")
      get_filename_component(_name ${_h} NAME)
      set(_out "${OUT_DIR}/${_d}/${_name}")
      set(_new "#include <gvdtg_ros/cxx20_allocator_compat.hpp>\n${_text}")
      if(EXISTS ${_out})
        file(READ ${_out} _old)
        if(_old STREQUAL _new)
          continue()
        endif()
      endif()
      file(WRITE ${_out} "${_new}")
    endforeach()
  endforeach()
endfunction()
