# Every header under include/dpb compiles on its own: one translation unit per header, which
# includes it twice (the second time checks its #pragma once) and nothing else, compiled with the
# project's warnings. The list is globbed at configure time (CONFIGURE_DEPENDS), so a new header
# is covered as soon as it is added, env/, detail/ and every */detail/ included.
#
# Headers are grouped by what they need, so the heavy dependencies stay in few translation units:
# - MuJoCo (a header that includes <mujoco/...> or env/tosser.hpp): compiled against dpb::tosser,
#   when the Tosser environment is built;
# - libzip (a header that includes <zip.h> or io/pool_file.hpp): compiled against
#   dpb::pool_files, when that target is built;
# - everything else, the Avoiding environment's public headers included, needs only Eigen, Boost
#   and the standard library: compiled against dpb::dpb. dpb::avoiding keeps OMPL, CGAL and Embree
#   private to its own sources, and compiling its headers without them checks that they stay so.
# A header that fails to compile fails the build; the headers.compile_alone test rebuilds the
# targets, so `ctest -L headers` reports the same.
file(GLOB_RECURSE _headers RELATIVE ${PROJECT_SOURCE_DIR}/include CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/include/dpb/*.hpp)
list(SORT _headers)

set(_light_sources "")
set(_mujoco_sources "")
set(_zip_sources "")
foreach(header IN LISTS _headers)
  string(MAKE_C_IDENTIFIER "${header}" _name)
  set(_source ${CMAKE_CURRENT_BINARY_DIR}/alone/${_name}.cpp)
  # Rewritten only when its text changes, so a reconfigure does not rebuild every object.
  file(CONFIGURE OUTPUT ${_source} CONTENT "#include <${header}>\n#include <${header}>\n" @ONLY)
  file(READ ${PROJECT_SOURCE_DIR}/include/${header} _text)
  if(_text MATCHES "#[ \t]*include[ \t]*<(mujoco/|dpb/env/tosser\\.hpp>)")
    list(APPEND _mujoco_sources ${_source})
  elseif(_text MATCHES "#[ \t]*include[ \t]*<(zip\\.h|dpb/io/pool_file\\.hpp)>")
    list(APPEND _zip_sources ${_source})
  else()
    list(APPEND _light_sources ${_source})
  endif()
endforeach()

add_library(dpb_headers_alone OBJECT ${_light_sources})
target_link_libraries(dpb_headers_alone PRIVATE dpb::dpb Threads::Threads dpb_warnings)
set(_header_targets dpb_headers_alone)

if(TARGET dpb::tosser AND _mujoco_sources)
  add_library(dpb_headers_alone_mujoco OBJECT ${_mujoco_sources})
  target_link_libraries(dpb_headers_alone_mujoco PRIVATE dpb::tosser dpb_warnings)
  list(APPEND _header_targets dpb_headers_alone_mujoco)
endif()

if(TARGET dpb::pool_files AND _zip_sources)
  add_library(dpb_headers_alone_zip OBJECT ${_zip_sources})
  target_link_libraries(dpb_headers_alone_zip PRIVATE dpb::pool_files dpb_warnings)
  list(APPEND _header_targets dpb_headers_alone_zip)
endif()

# One entry for all the targets, so two builds never run in one build tree at once.
add_test(NAME headers.compile_alone COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target ${_header_targets})
set_tests_properties(headers.compile_alone PROPERTIES LABELS headers RESOURCE_LOCK dpb_build_tree)

# The #include graph between the folders of include/dpb is the documented tree.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME headers.include_graph
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-includes ${PROJECT_SOURCE_DIR}/include)
  set_tests_properties(headers.include_graph PROPERTIES LABELS headers)
  add_test(NAME headers.include_graph_selftest
           COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE} -DSCRIPT=${PROJECT_SOURCE_DIR}/scripts/check-includes
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/include_graph_selftest
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes_selftest.cmake)
  set_tests_properties(headers.include_graph_selftest PROPERTIES LABELS headers)
endif()
