# Find the OpenCV 4 modules cgakin uses from Debian's per-module -dev packages
# (libopencv-core-dev, ...).  Those ship headers and libraries but not
# OpenCVConfig.cmake (which only the whole libopencv-dev has), so each module
# becomes an imported target opencv::<module> here.
#
#   find_package(OpenCVModules REQUIRED COMPONENTS core imgproc calib3d ...)
find_path(OpenCVModules_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(OpenCVModules_LIBRARIES "")
foreach(mod ${OpenCVModules_FIND_COMPONENTS})
  find_library(OpenCVModules_${mod}_LIBRARY NAMES opencv_${mod})
  if(OpenCVModules_${mod}_LIBRARY AND OpenCVModules_INCLUDE_DIR)
    set(OpenCVModules_${mod}_FOUND TRUE)
    if(NOT TARGET opencv::${mod})
      add_library(opencv::${mod} UNKNOWN IMPORTED)
      set_target_properties(opencv::${mod} PROPERTIES
        IMPORTED_LOCATION "${OpenCVModules_${mod}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${OpenCVModules_INCLUDE_DIR}")
    endif()
    list(APPEND OpenCVModules_LIBRARIES opencv::${mod})
  endif()
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVModules REQUIRED_VARS OpenCVModules_INCLUDE_DIR HANDLE_COMPONENTS)
