# Run by CTest after the GoogleTest discovery of tests/bad-input/CMakeLists.txt: the generated
# sweeps (rths_numeric_field_sweep_tests, the discovered names) run in the plain build only.
foreach(test ${rths_numeric_field_sweep_tests})
  set_tests_properties(${test} PROPERTIES LABELS "bad_input;plain")
endforeach()
