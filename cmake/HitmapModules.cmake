# hitmap_add_module(NAME DIR <dir> [DEPS <modules>...] [LIBS <external targets>...] [PRIVATE_LIBS ...])
#
# One static library per module, `hitmap_<NAME>` with the alias and export name `hitmap::<NAME>`.
# Sources are the .cpp files under DIR; headers install to include/hitmap/<NAME>/ and are included as
# "hitmap/<NAME>/File.h" in the build tree too (through a link farm in the binary dir).
# Module dependencies are checked against cmake/layers.txt.

file(STRINGS "${CMAKE_CURRENT_LIST_DIR}/layers.txt" _hitmap_layer_lines REGEX "^[a-z_]+:")
foreach(_line IN LISTS _hitmap_layer_lines)
  string(REGEX MATCH "^([a-z_]+):(.*)$" _m "${_line}")
  string(STRIP "${CMAKE_MATCH_2}" _allowed)
  separate_arguments(_allowed)
  set(HITMAP_LAYER_${CMAKE_MATCH_1} "${_allowed}")
  set(HITMAP_LAYER_KNOWN_${CMAKE_MATCH_1} TRUE)
endforeach()

set(HITMAP_INCLUDE_FARM "${CMAKE_BINARY_DIR}/include/hitmap")
file(MAKE_DIRECTORY "${HITMAP_INCLUDE_FARM}")

function(hitmap_add_module name)
  cmake_parse_arguments(ARG "" "DIR" "DEPS;LIBS;PRIVATE_LIBS" ${ARGN})
  if(NOT HITMAP_LAYER_KNOWN_${name})
    message(FATAL_ERROR "module '${name}' is not listed in cmake/layers.txt")
  endif()
  foreach(dep IN LISTS ARG_DEPS)
    if(NOT dep IN_LIST HITMAP_LAYER_${name})
      message(FATAL_ERROR "module '${name}' may not depend on '${dep}' (cmake/layers.txt allows: ${HITMAP_LAYER_${name}})")
    endif()
  endforeach()

  set(dir "${CMAKE_SOURCE_DIR}/${ARG_DIR}")
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${dir}/*.cpp")
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS RELATIVE "${dir}" "${dir}/*.h")
  file(CREATE_LINK "${dir}" "${HITMAP_INCLUDE_FARM}/${name}" SYMBOLIC)

  # A module with headers only (so far) is an INTERFACE library; the same links, nothing to compile.
  if(sources)
    add_library(hitmap_${name} STATIC ${sources})
    set(public PUBLIC)
    set_target_properties(hitmap_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(hitmap_${name} PRIVATE ${HITMAP_WARNING_FLAGS})
    target_link_libraries(hitmap_${name} PRIVATE ${ARG_PRIVATE_LIBS})
  else()
    add_library(hitmap_${name} INTERFACE)
    set(public INTERFACE)
  endif()
  add_library(hitmap::${name} ALIAS hitmap_${name})
  set_target_properties(hitmap_${name} PROPERTIES EXPORT_NAME ${name})
  target_compile_features(hitmap_${name} ${public} cxx_std_17)
  target_include_directories(hitmap_${name} ${public}
    $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  foreach(dep IN LISTS ARG_DEPS)
    target_link_libraries(hitmap_${name} ${public} hitmap_${dep})
  endforeach()
  target_link_libraries(hitmap_${name} ${public} ${ARG_LIBS})

  foreach(header IN LISTS headers)
    get_filename_component(subdir "${header}" DIRECTORY)
    install(FILES "${dir}/${header}" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/hitmap/${name}/${subdir}")
  endforeach()
  install(TARGETS hitmap_${name} EXPORT hitmapTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()
