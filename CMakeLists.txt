cmake_minimum_required(VERSION 3.16)
project(hitmap VERSION 0.1.0 LANGUAGES C CXX)

# ompl.pc and fcl.pc inject -std=c++14/-std=c++11; the standard is set here, by CMake, after them.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HITMAP_WERROR "Treat warnings as errors (CI)" OFF)
option(HITMAP_BUILD_TESTS "Build the tests" ON)
option(HITMAP_BUILD_BENCHMARKS "Build the micro-benchmarks" ON)
option(HITMAP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HITMAP_BUILD_FUZZERS "libFuzzer targets (clang)" OFF)

include(GNUInstallDirs)

set(HITMAP_WARNING_FLAGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(HITMAP_WERROR)
  list(APPEND HITMAP_WARNING_FLAGS -Werror)
endif()
if(HITMAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- Dependencies (all Debian packages; scripts/install-deps.sh installs them) ---------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
# PCL io drags in VTK, whose targets name MPI::MPI_C: find MPI first or generation fails on Debian 12.
find_package(MPI COMPONENTS C REQUIRED)
find_package(PCL 1.10 REQUIRED COMPONENTS common io)
find_package(octomap REQUIRED)
find_package(sdformat12 REQUIRED)
find_package(ompl REQUIRED)   # variables only (DESIGN 7): wrapped as hitmap_ext_ompl
find_package(fcl REQUIRED)    # imported target fcl
find_package(Ceres REQUIRED)  # imported target Ceres::ceres
include(cmake/HitmapDependencies.cmake)

include(cmake/HitmapModules.cmake)

# --- Library modules (DESIGN.md section 2; allowed dependencies in cmake/layers.txt) --------------------
hitmap_add_module(common DIR src/common LIBS Eigen3::Eigen)
hitmap_add_module(io DIR src/io DEPS common LIBS hitmap_ext_opencv nlohmann_json::nlohmann_json
                  PRIVATE_LIBS yaml-cpp)
hitmap_add_module(world DIR src/world DEPS common io
                  PRIVATE_LIBS hitmap_ext_opencv hitmap_ext_pcl hitmap_ext_octomap sdformat12::sdformat12 yaml-cpp)
hitmap_add_module(sim DIR src/sim DEPS common io world LIBS hitmap_ext_pcl)
hitmap_add_module(map DIR src/map DEPS common io LIBS hitmap_ext_pcl)
hitmap_add_module(frontier DIR src/frontier DEPS common io map)
hitmap_add_module(roadmap DIR src/roadmap DEPS common io map frontier)
hitmap_add_module(topology DIR src/topology DEPS common io map frontier roadmap PRIVATE_LIBS Ceres::ceres)
hitmap_add_module(hitmap DIR src/hitmap DEPS common io map frontier roadmap topology)
# OMPL's face (DESIGN 5.6): state spaces, validity checkers, motion validators, PlannerData export.
hitmap_add_module(state_spaces DIR state_spaces DEPS common io map frontier roadmap topology hitmap
                  LIBS hitmap_ext_ompl fcl)
# Exploration planners and the shared local controller (DESIGN 5.7).
hitmap_add_module(planners DIR planners DEPS common io map frontier roadmap topology hitmap state_spaces)
hitmap_add_module(navigation DIR experiments/navigation
                  DEPS common io world sim map frontier roadmap topology hitmap state_spaces planners)
hitmap_add_module(bench DIR experiments/bench DEPS common io world navigation planners PRIVATE_LIBS yaml-cpp)

# --- Executables, tests, benchmarks ---------------------------------------------------------------------
add_subdirectory(experiments)
if(HITMAP_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(HITMAP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()

# --- Package export: find_package(hitmap) gives hitmap::common, hitmap::world, ... -----------------------
include(CMakePackageConfigHelpers)
install(EXPORT hitmapTargets NAMESPACE hitmap:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hitmap)
configure_package_config_file(cmake/hitmapConfig.cmake.in "${CMAKE_BINARY_DIR}/hitmapConfig.cmake"
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hitmap)
write_basic_package_version_file("${CMAKE_BINARY_DIR}/hitmapConfigVersion.cmake" COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_BINARY_DIR}/hitmapConfig.cmake" "${CMAKE_BINARY_DIR}/hitmapConfigVersion.cmake"
              cmake/HitmapDependencies.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hitmap)
