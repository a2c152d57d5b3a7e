# Finds the three OpenCV 4 modules cslens uses (Debian's libopencv-{core,imgproc,imgcodecs}-dev,
# which ship headers and libraries but not OpenCVConfig.cmake) and defines imported targets
# OpenCV::core, OpenCV::imgproc, OpenCV::imgcodecs.
find_path(OpenCVModules_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(_ocv_vars OpenCVModules_INCLUDE_DIR)
foreach(m core imgproc imgcodecs)
  find_library(OpenCVModules_${m}_LIBRARY opencv_${m})
  list(APPEND _ocv_vars OpenCVModules_${m}_LIBRARY)
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVModules REQUIRED_VARS ${_ocv_vars})
if(OpenCVModules_FOUND)
  foreach(m core imgproc imgcodecs)
    if(NOT TARGET OpenCV::${m})
      add_library(OpenCV::${m} UNKNOWN IMPORTED)
      set_target_properties(OpenCV::${m} PROPERTIES
        IMPORTED_LOCATION "${OpenCVModules_${m}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${OpenCVModules_INCLUDE_DIR}")
    endif()
  endforeach()
  set_property(TARGET OpenCV::imgproc APPEND PROPERTY INTERFACE_LINK_LIBRARIES OpenCV::core)
  set_property(TARGET OpenCV::imgcodecs APPEND PROPERTY INTERFACE_LINK_LIBRARIES OpenCV::imgproc)
endif()
