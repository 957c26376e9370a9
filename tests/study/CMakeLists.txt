# Tests of include/dpb/study (the protocol) and of src/study (dpb-study: the database, study
# files, the analysis). See tests/CMakeLists.txt for dpb_add_test.
file(GLOB dpb_study_protocol_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/protocol/*_test.cpp)
if(dpb_study_protocol_tests)
  dpb_add_test(study_protocol_test SOURCES ${dpb_study_protocol_tests} LABELS study)
endif()

if(TARGET dpb_study_tool)
  file(GLOB dpb_study_tool_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tool/*_test.cpp)
  if(dpb_study_tool_tests)
    dpb_add_test(study_tool_test SOURCES ${dpb_study_tool_tests} LIBRARIES dpb_study_tool LABELS study)
  endif()
endif()
