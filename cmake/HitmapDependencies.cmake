# Imported wrapper targets around packages whose CMake config gives variables, not targets (PCL, OpenCV,
# OctoMap). Shared by the build and by the installed hitmapConfig.cmake, so consumers get the same targets.
if(NOT TARGET hitmap_ext_opencv)
  add_library(hitmap_ext_opencv INTERFACE IMPORTED)
  set_target_properties(hitmap_ext_opencv PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OpenCV_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OpenCV_LIBS}")
endif()
if(NOT TARGET hitmap_ext_pcl)
  add_library(hitmap_ext_pcl INTERFACE IMPORTED)
  set_target_properties(hitmap_ext_pcl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${PCL_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${PCL_LIBRARIES}"
    INTERFACE_COMPILE_DEFINITIONS "${PCL_DEFINITIONS_LIST}")
endif()
if(NOT TARGET hitmap_ext_octomap)
  add_library(hitmap_ext_octomap INTERFACE IMPORTED)
  set_target_properties(hitmap_ext_octomap PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OCTOMAP_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OCTOMAP_LIBRARIES}")
endif()
if(NOT TARGET hitmap_ext_ompl)
  add_library(hitmap_ext_ompl INTERFACE IMPORTED)
  set_target_properties(hitmap_ext_ompl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()
