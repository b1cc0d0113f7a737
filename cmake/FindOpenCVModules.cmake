# Finds the few OpenCV modules hedcut uses from Debian's per-module -dev packages.
# Debian's libopencv-dev (which ships OpenCVConfig.cmake) drags in every module, VTK
# included; the per-module packages ship headers and libraries but no CMake config.
find_path(OpenCVModules_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
# The tool itself needs core, imgproc and video (DIS flow); imgcodecs is for the tests'
# and benchmarks' own image files only (OpenCVModules::imgcodecs).
set(_hedcut_cv_modules core imgproc video imgcodecs)
set(OpenCVModules_LIBRARIES)
foreach(m ${_hedcut_cv_modules})
  find_library(OpenCVModules_${m}_LIBRARY opencv_${m})
  if(NOT m STREQUAL "imgcodecs")
    list(APPEND OpenCVModules_LIBRARIES ${OpenCVModules_${m}_LIBRARY})
  endif()
  list(APPEND _hedcut_cv_vars OpenCVModules_${m}_LIBRARY)
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVModules REQUIRED_VARS OpenCVModules_INCLUDE_DIR ${_hedcut_cv_vars})
if(OpenCVModules_FOUND AND NOT TARGET OpenCVModules::OpenCV)
  add_library(OpenCVModules::OpenCV INTERFACE IMPORTED)
  set_target_properties(OpenCVModules::OpenCV PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OpenCVModules_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${OpenCVModules_LIBRARIES}")
endif()
if(OpenCVModules_FOUND AND NOT TARGET OpenCVModules::imgcodecs)
  add_library(OpenCVModules::imgcodecs INTERFACE IMPORTED)
  set_target_properties(OpenCVModules::imgcodecs PROPERTIES
    INTERFACE_LINK_LIBRARIES "${OpenCVModules_imgcodecs_LIBRARY};OpenCVModules::OpenCV")
endif()
