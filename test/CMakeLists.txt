find_package(GTest REQUIRED)
include(GoogleTest)

# Real data lives beside the repository (../shared/data); tests skip, saying so, when it is absent.
get_filename_component(HITMAP_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" ABSOLUTE)

add_library(hitmap_test_support INTERFACE)
target_include_directories(hitmap_test_support INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(hitmap_test_support INTERFACE
  HITMAP_SHARED_DATA_DIR="${HITMAP_SHARED_DATA_DIR}"
  HITMAP_CLI_PATH="$<TARGET_FILE:hitmap_cli>"
  HITMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# One test executable per test file (test/<module>/<Name>Test.cpp), linked against the module's library.
function(hitmap_add_tests module)
  file(GLOB test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/*Test.cpp")
  foreach(src IN LISTS test_sources)
    get_filename_component(name "${src}" NAME_WE)
    add_executable(${name} "${src}")
    target_link_libraries(${name} PRIVATE ${ARGN} hitmap_test_support GTest::gtest GTest::gtest_main)
    target_compile_options(${name} PRIVATE ${HITMAP_WARNING_FLAGS})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
  endforeach()
endfunction()

hitmap_add_tests(common hitmap::common)
hitmap_add_tests(io hitmap::io)
hitmap_add_tests(world hitmap::world hitmap_ext_pcl hitmap_ext_octomap hitmap_ext_opencv)
hitmap_add_tests(sim hitmap::sim)
hitmap_add_tests(map hitmap::map hitmap::sim)
hitmap_add_tests(frontier hitmap::frontier)
hitmap_add_tests(roadmap hitmap::roadmap hitmap::sim)
hitmap_add_tests(topology hitmap::topology hitmap::sim)
hitmap_add_tests(hitmap hitmap::hitmap hitmap::sim)
# PlannerDataTest reads the GraphML it writes with boost::read_graphml (libboost_graph).
find_package(Boost REQUIRED COMPONENTS graph)
hitmap_add_tests(state_spaces hitmap::state_spaces hitmap::sim Boost::graph)
hitmap_add_tests(planners hitmap::planners hitmap::sim)
hitmap_add_tests(navigation hitmap::navigation)
hitmap_add_tests(bench hitmap::bench)
# Label `conformance`: long, not in the default suite (scripts/test.sh leaves it out; scripts/conformance.sh runs it).
hitmap_add_tests(conformance hitmap::navigation)
hitmap_add_tests(cli hitmap::common nlohmann_json::nlohmann_json hitmap_ext_pcl hitmap_ext_octomap)
# Tests that run the hitmap binary need it built first.
foreach(t CliTest SnapshotTest MappingBenchTest ConfigTest QueryBenchTest NavigateTest BenchCommandTest DeterminismTest)
  if(TARGET ${t})
    add_dependencies(${t} hitmap_cli)
  endif()
endforeach()

# The Python scripts' tests (test/scripts): scripts/plots.py on a synthetic database, scripts/soak_report.py's checks on
# synthetic runs. Debian's python (DESIGN 7): the interpreter CMake finds may be a pyenv build without matplotlib.
add_test(NAME plots COMMAND /usr/bin/python3 -m unittest discover -s "${CMAKE_CURRENT_SOURCE_DIR}/scripts"
         WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}")
set_tests_properties(plots PROPERTIES LABELS scripts TIMEOUT 120)

# Source layering: no #include crosses cmake/layers.txt.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME layers COMMAND ${Python3_EXECUTABLE} "${CMAKE_SOURCE_DIR}/scripts/check_layers.py" "${CMAKE_SOURCE_DIR}")

# The installed package: install into a scratch prefix, then configure and build a consumer against it.
add_test(NAME package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DWORK_DIR=${CMAKE_BINARY_DIR}/package-test -DGENERATOR=${CMAKE_GENERATOR} -DSANITIZE=${HITMAP_SANITIZE}
    -P "${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer_test.cmake")
set_tests_properties(package_consumer PROPERTIES LABELS package TIMEOUT 600)

# The CMake side of the layering: a module that links ground truth is refused at configure time.
add_test(NAME layers_cmake
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DWORK_DIR=${CMAKE_BINARY_DIR}/layer-violation-test
          -P "${CMAKE_CURRENT_SOURCE_DIR}/package/run_layer_violation_test.cmake")
set_tests_properties(layers_cmake PROPERTIES LABELS package)
