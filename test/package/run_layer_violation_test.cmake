# Configures test/package/layer_violation and expects CMake to refuse the forbidden link map -> world.
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}/test/package/layer_violation" -B "${WORK_DIR}"
                        -DHITMAP_SOURCE_DIR=${SOURCE_DIR}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "a module linking ground truth was accepted:\n${out}")
endif()
if(NOT err MATCHES "module 'map' may not depend on 'world'")
  message(FATAL_ERROR "configure failed, but not for the layering rule:\n${err}")
endif()
message(STATUS "layering rule refused map -> world as expected")
