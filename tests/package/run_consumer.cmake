# Installs the build tree BUILD into a fresh prefix, then configures, builds and runs the
# consumer project against it with find_package(dpb 0.1 CONFIG REQUIRED): its consumer program,
# and pool_consumer when the package has dpb::pool_files.
set(prefix ${WORK}/prefix)
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix} RESULT_VARIABLE r OUTPUT_QUIET)
if(NOT r EQUAL 0)
  message(FATAL_ERROR "cmake --install failed")
endif()
foreach(step
    "${CMAKE_COMMAND};-S;${SOURCE};-B;${WORK}/build;-G;${GENERATOR};-DCMAKE_BUILD_TYPE=Release;-DCMAKE_PREFIX_PATH=${prefix}"
    "${CMAKE_COMMAND};--build;${WORK}/build"
    "${WORK}/build/consumer")
  execute_process(COMMAND ${step} RESULT_VARIABLE r OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  if(NOT r EQUAL 0)
    message(FATAL_ERROR "step failed: ${step}\n${out}\n${err}")
  endif()
endforeach()
if(EXISTS ${WORK}/build/pool_consumer)
  execute_process(COMMAND ${WORK}/build/pool_consumer RESULT_VARIABLE r OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  if(NOT r EQUAL 0)
    message(FATAL_ERROR "pool_consumer failed\n${out}\n${err}")
  endif()
endif()
