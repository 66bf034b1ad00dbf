# Accuracy of the tracking reference path (issue 14): the prefilter's design, the predicted
# and emulated RTHS error against stated bounds, the one-tick floor, the adaptive stage.
add_executable(accuracy_tests reference_prefilter_test.cpp accuracy_emulation_test.cpp analysis_prediction_test.cpp sweep_noise_free_test.cpp
                              adaptive_accuracy_test.cpp physical_plant_analysis_test.cpp
                              robust_design_accuracy_test.cpp rate_limit_noise_test.cpp loop_noise_prediction_test.cpp mode_band_accuracy_test.cpp
                             dac_noise_shaping_accuracy_test.cpp reference_path_bound_test.cpp)
target_link_libraries(accuracy_tests PRIVATE rths_host_tools GTest::gtest_main)
target_compile_definitions(accuracy_tests PRIVATE RTHS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(accuracy_tests PROPERTIES LABELS accuracy TIMEOUT 300 DISCOVERY_TIMEOUT 60)
