# The `rths` command line as a user meets it: --help, --version, and bad usage of each
# subcommand refused with exit status 2 and a message naming the option (or the missing
# argument). Each case is one CTest test: `cli_<subcommand>_<what>`.
set(RTHS_CHECK_COMMAND_LINE ${CMAKE_CURRENT_SOURCE_DIR}/check_command_line.sh)

# rths_command_line_case(NAME STATUS TEXT ARGS...)
function(rths_command_line_case name status text)
  add_test(NAME cli_${name} COMMAND ${RTHS_CHECK_COMMAND_LINE} $<TARGET_FILE:rths> ${status} ${text} ${ARGN})
  set_tests_properties(cli_${name} PROPERTIES LABELS cli)
endfunction()

set(missing ${CMAKE_CURRENT_BINARY_DIR}/does-not-exist)

# The whole command.
rths_command_line_case(help_lists_subcommands 0 "seal-image" --help)
rths_command_line_case(version_names_the_commit 0 "(commit " --version)
rths_command_line_case(no_subcommand 2 "subcommand")
rths_command_line_case(unknown_subcommand 2 "frobnicate" frobnicate)
rths_command_line_case(run_help_shows_default 0 "--out TEXT=out/<input's stem>" run --help)

# Each subcommand: a missing argument, a missing value, an unknown option, a value out of range.
rths_command_line_case(run_missing_test 2 "TEST.json is required" run)
rths_command_line_case(run_out_needs_value 2 "--out needs a value" run ${missing}.json --out)
rths_command_line_case(run_unknown_option 2 "--bogus" run ${missing}.json --bogus)
rths_command_line_case(run_priority_range 2 "--realtime-priority" run ${missing}.json --realtime-priority 100)
rths_command_line_case(run_two_tests 2 "second.json" run ${missing}.json second.json)
rths_command_line_case(sweep_missing_sweep 2 "SWEEP.json is required" sweep)
rths_command_line_case(sweep_out_needs_value 2 "--out needs a value" sweep ${missing}.json --out)
rths_command_line_case(design_missing_design 2 "DESIGN.json is required" design)
rths_command_line_case(design_image_needs_value 2 "--image needs a value" design ${missing}.json --image)
rths_command_line_case(design_unknown_option 2 "--imag" design ${missing}.json --imag x)
rths_command_line_case(arithmetic_missing_set 2 "SET is required" arithmetic)
rths_command_line_case(arithmetic_report_needs_value 2 "--report needs a value" arithmetic ${missing}.json --report)
rths_command_line_case(analyze_missing_analysis 2 "ANALYSIS.json is required" analyze)
rths_command_line_case(analyze_out_needs_value 2 "--out needs a value" analyze ${missing}.json --out)
rths_command_line_case(identify_missing_log 2 "LOG.csv is required" identify)
rths_command_line_case(identify_poles_not_a_number 2 "--poles" identify ${missing}.csv --poles many)
rths_command_line_case(identify_band_needs_two 2 "--band" identify ${missing}.csv --band 1)
rths_command_line_case(identify_band_order 2 "--band: LOW must be positive and below HIGH" identify ${missing}.csv --band 5 1)
rths_command_line_case(identify_zeros_above_poles 2 "--zeros: at most as many as --poles" identify ${missing}.csv --poles 2 --zeros 3)
rths_command_line_case(upload_missing_iface 2 "--iface is required" upload ${missing}.rthsc)
rths_command_line_case(upload_missing_image 2 "IMAGE is required" upload --iface vcan0)
rths_command_line_case(upload_identifier_width 2 "--command-id '0x800'" upload --iface vcan0 --command-id 0x800 ${missing}.rthsc)
rths_command_line_case(upload_secret_length 2 "--secret: must be exactly 16 characters" upload --iface vcan0 --secret short ${missing}.rthsc)
rths_command_line_case(status_missing_iface 2 "--iface is required" status)
rths_command_line_case(status_retries_range 2 "--retries" status --iface vcan0 --retries 101)
rths_command_line_case(status_timeout_not_a_number 2 "--timeout-ms" status --iface vcan0 --timeout-ms soon)
rths_command_line_case(node_missing_store 2 "--store is required" node --iface vcan0)
rths_command_line_case(node_same_identifiers 2 "--command-id and --response-id must differ" node --iface vcan0 --store ${missing} --response-id 0x7F0)
rths_command_line_case(bus_time_missing_log 2 "CANDUMP_LOG is required" bus-time)
rths_command_line_case(bus_time_bitrate_positive 2 "--bitrate" bus-time ${missing}.log --bitrate -1)
rths_command_line_case(bus_time_command_id 2 "--command-id 'zz'" bus-time ${missing}.log --command-id zz)
rths_command_line_case(export_target_missing_output 2 "OUT.cpp is required" export-target ${missing}.json)
rths_command_line_case(target_summary_missing_test 2 "TEST.json is required" target-summary)
# One argument seals IMAGE.bin in place (README); without any, IMAGE.bin is missing.
rths_command_line_case(seal_image_missing_image 2 "IMAGE.bin is required" seal-image)
rths_command_line_case(seal_image_unreadable_image 1 "does-not-exist.bin: cannot open" seal-image ${missing}.bin)

# Not usage errors: a file that does not exist is a failure (exit 1) naming the file.
rths_command_line_case(run_missing_file_fails 1 "${missing}.json" run ${missing}.json --no-plots --out ${CMAKE_CURRENT_BINARY_DIR}/unused)

# The README's command-line reference is the binary's own help: regenerate it with
# `host-tools/command_line/readme_help.py write build/bin/rths README.md` when this fails.
add_test(NAME cli_readme_help_matches_binary
         COMMAND python3 ${PROJECT_SOURCE_DIR}/host-tools/command_line/readme_help.py check $<TARGET_FILE:rths>
                 ${PROJECT_SOURCE_DIR}/README.md)
set_tests_properties(cli_readme_help_matches_binary PROPERTIES LABELS cli)

# --json: stdout is one JSON document (the text goes to stderr), naming the commit.
set(RTHS_CHECK_JSON ${CMAKE_CURRENT_SOURCE_DIR}/check_json_output.sh)
set(json_out ${CMAKE_CURRENT_BINARY_DIR}/json)
add_test(NAME cli_design_json COMMAND ${RTHS_CHECK_JSON} gamma_min $<TARGET_FILE:rths> design
         ${PROJECT_SOURCE_DIR}/examples/designs/thesis-hinf.json --out ${json_out}/design --json)
add_test(NAME cli_analyze_json COMMAND ${RTHS_CHECK_JSON} strategies $<TARGET_FILE:rths> analyze
         ${PROJECT_SOURCE_DIR}/examples/designs/thesis-analysis.json --out ${json_out}/analyze --json)
add_test(NAME cli_run_json COMMAND ${RTHS_CHECK_JSON} normalised_rms_rths_error $<TARGET_FILE:rths> run
         ${PROJECT_SOURCE_DIR}/examples/tests/thesis-worst-case-5hz.json --no-plots --out ${json_out}/run --force --json)
set_tests_properties(cli_design_json cli_analyze_json cli_run_json PROPERTIES LABELS cli)

# The --out default: out/<input's stem>/ under the current directory.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/default-out)
add_test(NAME cli_design_default_out
         COMMAND ${CMAKE_COMMAND} -E chdir ${CMAKE_CURRENT_BINARY_DIR}/default-out
                 ${CMAKE_COMMAND} -DRTHS=$<TARGET_FILE:rths> -DDESIGN=${PROJECT_SOURCE_DIR}/examples/designs/thesis-hinf.json
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_default_out.cmake)
set_tests_properties(cli_design_default_out PROPERTIES LABELS cli)
