# Tests of include/dpb/core and include/dpb/io, one file per header.
dpb_add_test(dpb_core_tests
  SOURCES link_test.cpp discount_test.cpp radius_test.cpp pool_test.cpp design_matrix_test.cpp
          discounted_mle_test.cpp preference_bandit_test.cpp published_options_test.cpp
  LABELS core)
