# Tests of include/dpb/env (see tests/CMakeLists.txt for dpb_add_test).

dpb_add_test(dpb_env_driver_tests SOURCES driver_test.cpp trajectory_store_test.cpp
             LIBRARIES dpb::driver LABELS env)

if(TARGET dpb::tosser)
  dpb_add_test(dpb_env_tosser_tests SOURCES tosser_test.cpp tosser_published_test.cpp LIBRARIES dpb::tosser LABELS env)
  # Re-used mjData against plain rollouts over thousands of trajectories: seconds, hence `slow`.
  dpb_add_test(dpb_env_tosser_identity_tests SOURCES tosser_identity_test.cpp LIBRARIES dpb::tosser LABELS env slow)
endif()

if(TARGET dpb::avoiding)
  dpb_add_test(dpb_env_avoiding_tests SOURCES avoiding_test.cpp LIBRARIES dpb::avoiding LABELS env)
endif()

if(TARGET dpb::avoiding)
  dpb_add_test(dpb_env_arm_tests SOURCES arm_test.cpp arm_avoiding_test.cpp LIBRARIES dpb::avoiding LABELS env)
endif()
