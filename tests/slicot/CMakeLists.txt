# The H-infinity synthesis against SLICOT (libslicot-dev, Fortran, called through its ABI):
# gamma_min via SB02OD's Riccati solutions and the central controller against SB10ID.
find_library(RTHS_SLICOT_LIBRARY slicot)
if(NOT RTHS_SLICOT_LIBRARY)
  message(FATAL_ERROR "libslicot not found: run host-tools/setup-debian.sh (package libslicot-dev)")
endif()
include(GoogleTest)
add_executable(slicot_cross_check_tests slicot_cross_check_test.cpp)
target_link_libraries(slicot_cross_check_tests PRIVATE rths_host_tools ${RTHS_SLICOT_LIBRARY} GTest::gtest_main)
target_compile_definitions(slicot_cross_check_tests PRIVATE RTHS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(slicot_cross_check_tests PROPERTIES LABELS slicot)
