# Property tests: Theorems 1 and 2 of the paper checked numerically (proofs/README.md maps each
# TEST_CASE to the claim it checks). All are labelled `property`; the one over ~30 s also `slow`.
dpb_add_test(dpb_property_definitions SOURCES definitions_test.cpp LABELS property)
dpb_add_test(dpb_property_concepts SOURCES concepts_test.cpp LABELS property)
dpb_add_test(dpb_property_theorem1 SOURCES theorem1_coverage_test.cpp LABELS property)
dpb_add_test(dpb_property_design_radius SOURCES design_radius_test.cpp LABELS property)
dpb_add_test(dpb_property_lemmas SOURCES lemmas_test.cpp LABELS property)
dpb_add_test(dpb_property_theorem2 SOURCES theorem2_regret_test.cpp LABELS property)
dpb_add_test(dpb_property_theorem2_slope SOURCES theorem2_slope_test.cpp LABELS property slow)
