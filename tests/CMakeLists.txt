find_package(Catch2 2 REQUIRED)
include(Catch)

# dpb_add_test(<name> SOURCES <cpp...> [LIBRARIES <targets...>] [LABELS <labels...>])
# One executable; one CTest entry per TEST_CASE. Under DPB_SANITIZE the cases tagged [long]
# (Monte Carlo runs of minutes there, each also run in the default build) are not registered.
function(dpb_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE dpb::dpb dpb_warnings Catch2::Catch2WithMain ${ARG_LIBRARIES})
  # catch_discover_tests hands PROPERTIES through two more rounds of list expansion (a -D option,
  # then CatchAddTests.cmake) as one flat list, where a second label would become a property name
  # of its own and be lost. Escaping each separator once per round (\\\\\\\\; here reaches the
  # generated test file as one bracketed "env;slow") keeps every label in LABELS.
  string(REPLACE ";" "\\\\\\\\;" labels "${ARG_LABELS}")
  if(DPB_SANITIZE)
    catch_discover_tests(${name} TEST_PREFIX "${name}:" TEST_SPEC "~[long]" PROPERTIES LABELS "${labels}")
  else()
    catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES LABELS "${labels}")
  endif()
endfunction()

# Under DPB_SANITIZE (the asan preset) every suite that needs neither MuJoCo nor OMPL/Embree
# internals runs under ASan + UBSan; the property suites (minutes of Monte Carlo, 20× slower
# there) and the build-system tests run in the default build only.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(baselines)
add_subdirectory(env)
add_subdirectory(sim)
add_subdirectory(study)
if(TARGET dpb_python)
  add_subdirectory(python)
endif()
if(NOT DPB_SANITIZE)
  add_subdirectory(compile_fail)
  add_subdirectory(headers)
  add_subdirectory(package)
  add_subdirectory(property)
endif()
