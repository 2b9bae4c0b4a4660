# libFuzzer targets, one per input format (issue 7). Clang only: scripts/fuzz.sh configures build-fuzz/ with
# CC=clang CXX=clang++ -DHITMAP_BUILD_FUZZERS=ON and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HITMAP_BUILD_FUZZERS needs clang (libFuzzer); configure with CC=clang CXX=clang++")
endif()

set(HITMAP_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

# Our libraries get the sanitizers and libFuzzer's coverage instrumentation (fuzzer-no-link: no main());
# the system libraries (PCL, OpenCV, sdformat, octomap, yaml-cpp) stay as Debian built them.
foreach(module common io world sim map frontier roadmap topology hitmap state_spaces planners navigation bench)
  if(TARGET hitmap_${module})
    get_target_property(_type hitmap_${module} TYPE)
    if(_type STREQUAL "STATIC_LIBRARY")
      target_compile_options(hitmap_${module} PRIVATE ${HITMAP_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
    endif()
  endif()
endforeach()

set(HITMAP_FUZZERS)
function(hitmap_add_fuzzer name)
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp)
  target_include_directories(${name}_fuzzer PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_options(${name}_fuzzer PRIVATE ${HITMAP_FUZZ_FLAGS} -fsanitize=fuzzer)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name}_fuzzer PRIVATE ${ARGN})
  set(HITMAP_FUZZERS ${HITMAP_FUZZERS} ${name}_fuzzer PARENT_SCOPE)
endfunction()

hitmap_add_fuzzer(sdf hitmap::world)
hitmap_add_fuzzer(mapserver_yaml hitmap::world)
hitmap_add_fuzzer(mapserver_pgm hitmap::world)
hitmap_add_fuzzer(movingai_map hitmap::world)
hitmap_add_fuzzer(movingai_scen hitmap::world)
hitmap_add_fuzzer(pcd hitmap::world)
hitmap_add_fuzzer(octomap hitmap::world)
hitmap_add_fuzzer(param_yaml hitmap::navigation hitmap::planners)
hitmap_add_fuzzer(experiment_yaml hitmap::bench)

add_custom_target(hitmap_fuzzers DEPENDS ${HITMAP_FUZZERS})
