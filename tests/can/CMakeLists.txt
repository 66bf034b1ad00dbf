# CAN upload tests (label "can"):
#  - can_unit_tests: the XCP slave, calibration pages, stores, the whole upload over an
#    in-memory faulty bus, CAN bit counting - plain GTest, no CAN needed;
#  - can_uml_*: the real thing over SocketCAN inside User-Mode Linux (the host kernel has no
#    CAN): one guest boot runs every scenario (uml/guest_session.sh), the tests check its results.
file(GLOB RTHS_CAN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
rths_gtest_group(rths_can_tests LABEL can DISCOVERY_TIMEOUT 60 SOURCES ${RTHS_CAN_TEST_SOURCES} asap2_reader.cpp
                 LINKS rths_host_tools ${CMAKE_DL_LIBS}
                 DEFINITIONS RTHS_SEED_KEY_LIBRARY="$<TARGET_FILE:rths_seed_key>")
add_dependencies(rths_can_tests rths_seed_key)

include(${CMAKE_CURRENT_SOURCE_DIR}/uml/uml_tests.cmake OPTIONAL)

# Helpers of the UML scenarios.
add_executable(can_fault_relay can_fault_relay.cpp)
target_link_libraries(can_fault_relay PRIVATE rths_socketcan)
add_executable(can_make_image can_make_image.cpp)
target_link_libraries(can_make_image PRIVATE rths_host_tools)
