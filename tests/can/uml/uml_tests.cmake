# The SocketCAN scenarios inside User-Mode Linux: one guest boot (fixture can_uml) runs them all;
# each scenario is then its own CTest test reading the guest's verdict.
set(RTHS_CAN_SESSION_DIR ${CMAKE_BINARY_DIR}/can-uml-session)
add_test(NAME can_uml_session
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/uml/run_session.sh ${RTHS_CAN_SESSION_DIR} $<TARGET_FILE:rths>
                 $<TARGET_FILE_DIR:can_fault_relay> ${PROJECT_SOURCE_DIR})
# COST: the longest tests start first (about 170 s here, the A53 session 220 s), so on a fresh
# clone, with no CTest timing record yet, neither is left running alone at the end of the run.
set_tests_properties(can_uml_session PROPERTIES LABELS "can;plain" TIMEOUT 600 FIXTURES_SETUP can_uml COST 170)
foreach(scenario upload_activate wrong_crc wrong_layout wrong_key upload_while_running relay_faults relay_blackout node_killed
                 two_masters session_timeout fd_upload dashboard_node)
  add_test(NAME can_uml_${scenario} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/uml/check_result.sh ${RTHS_CAN_SESSION_DIR} ${scenario})
  set_tests_properties(can_uml_${scenario} PROPERTIES LABELS "can;plain" FIXTURES_REQUIRED can_uml)
endforeach()
# The session runs the plain build's programs inside the guest (label "plain", tests/CMakeLists.txt).
rths_plain_suite_programs(can_fault_relay can_make_image)
