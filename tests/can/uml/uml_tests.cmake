# The SocketCAN scenarios inside User-Mode Linux: one guest boot (fixture can_uml) runs them all;
# each scenario is then its own CTest test reading the guest's verdict.
set(RTHS_CAN_SESSION_DIR ${CMAKE_BINARY_DIR}/can-uml-session)
add_test(NAME can_uml_session
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/uml/run_session.sh ${RTHS_CAN_SESSION_DIR} $<TARGET_FILE:rths>
                 $<TARGET_FILE_DIR:can_fault_relay> ${PROJECT_SOURCE_DIR})
set_tests_properties(can_uml_session PROPERTIES LABELS can TIMEOUT 600 FIXTURES_SETUP can_uml)
foreach(scenario upload_activate wrong_crc wrong_layout wrong_key upload_while_running relay_faults relay_blackout node_killed
                 two_masters session_timeout fd_upload dashboard_node)
  add_test(NAME can_uml_${scenario} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/uml/check_result.sh ${RTHS_CAN_SESSION_DIR} ${scenario})
  set_tests_properties(can_uml_${scenario} PROPERTIES LABELS can FIXTURES_REQUIRED can_uml)
endforeach()
