# A wrong policy, or a study learner that is none, must fail to compile with the concept's name
# in the message.
get_target_property(_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
foreach(case_and_concept "1;link_function" "2;discount_scheme" "3;confidence_radius" "4;query_pool"
                         "5;confidence_radius"
                         "6;study_learner" "7;savable_learner" "0;")
  list(GET case_and_concept 0 case)
  list(LENGTH case_and_concept n)
  set(concept "")
  if(n GREATER 1)
    list(GET case_and_concept 1 concept)
  endif()
  add_test(NAME compile_fail.case${case}
           COMMAND ${CMAKE_COMMAND} -DCOMPILER=${CMAKE_CXX_COMPILER} -DCASE=${case} "-DEXPECT=${concept}"
                   -DINCLUDE=${PROJECT_SOURCE_DIR}/include -DEIGEN=${_eigen_include}
                   -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/bad_policy.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
  set_tests_properties(compile_fail.case${case} PROPERTIES LABELS compile_fail)
endforeach()
