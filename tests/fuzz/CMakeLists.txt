# libFuzzer target for the XCP command handler (label "fuzz"). libFuzzer needs clang, while the
# project builds with whatever compiler CMake found, so the fuzzer is compiled by a custom
# command that calls clang++ directly on the few sources it needs. Skipped (with a message)
# when clang++ or its fuzzer runtime (libclang-rt-14-dev) is missing.
# The sanitizer builds (presets asan, tsan) leave it out: it is sanitized already, by clang.
option(RTHS_BUILD_FUZZER "build and register the XCP libFuzzer test" ON)
if(NOT RTHS_BUILD_FUZZER)
  return()
endif()
find_program(RTHS_CLANGXX NAMES clang++-14 clang++)
if(NOT RTHS_CLANGXX)
  message(STATUS "tests/fuzz: clang++ not found; the XCP fuzz test is not built (install clang libclang-rt-14-dev)")
  return()
endif()
set(RTHS_FUZZ_SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/xcp_command_fuzzer.cpp
    ${PROJECT_SOURCE_DIR}/firmware/xcp/xcp_slave.cpp
    ${PROJECT_SOURCE_DIR}/firmware/xcp/xcp_protocol.cpp
    ${PROJECT_SOURCE_DIR}/firmware/xcp/xcp_seed_key.cpp
    ${PROJECT_SOURCE_DIR}/firmware/calibration/calibration_pages.cpp
    ${PROJECT_SOURCE_DIR}/firmware/calibration/activation_check.cpp
    ${PROJECT_SOURCE_DIR}/firmware/coefficients/coefficient_image.cpp
    ${PROJECT_SOURCE_DIR}/firmware/core/crc32.cpp
    ${PROJECT_SOURCE_DIR}/firmware/core/status.cpp)
set(RTHS_FUZZER ${CMAKE_CURRENT_BINARY_DIR}/xcp_command_fuzzer.bin)
add_custom_command(
  OUTPUT ${RTHS_FUZZER}
  COMMAND ${RTHS_CLANGXX} -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
          -fno-exceptions -fno-rtti -I${PROJECT_SOURCE_DIR} ${RTHS_FUZZ_SOURCES} -o ${RTHS_FUZZER}
  DEPENDS ${RTHS_FUZZ_SOURCES}
  COMMENT "clang++ -fsanitize=fuzzer,address: XCP command fuzzer"
  VERBATIM)
add_custom_target(xcp_command_fuzzer ALL DEPENDS ${RTHS_FUZZER})
# A fixed number of runs from a fixed seed: the same inputs every time, well under a minute.
add_test(NAME fuzz_xcp_command_handler
         COMMAND ${RTHS_FUZZER} -runs=200000 -seed=1 -max_len=512 -print_final_stats=1)
set_tests_properties(fuzz_xcp_command_handler PROPERTIES LABELS fuzz TIMEOUT 120)
