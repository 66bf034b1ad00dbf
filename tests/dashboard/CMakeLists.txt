# The dashboard (`rths dashboard`): the steppable run and the operator's controls, the server's
# refusals of bad and hostile requests over real HTTP on 127.0.0.1, and the page in a real
# browser (Debian's chromium driven by puppeteer-core from npm, host-tools/dashboard).
file(GLOB RTHS_DASHBOARD_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(rths_dashboard_tests ${RTHS_DASHBOARD_TEST_SOURCES})
target_link_libraries(rths_dashboard_tests PRIVATE rths_dashboard PkgConfig::CPP_HTTPLIB GTest::gtest_main)
target_compile_definitions(rths_dashboard_tests PRIVATE
  RTHS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RTHS_DASHBOARD_PAGE_DIR="${PROJECT_SOURCE_DIR}/host-tools/dashboard/page"
  RTHS_DASHBOARD_VENDOR_DIR="${PROJECT_SOURCE_DIR}/host-tools/dashboard/node_modules"
  RTHS_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/out")
include(GoogleTest)
gtest_discover_tests(rths_dashboard_tests PROPERTIES LABELS dashboard TIMEOUT 300)

# The page in headless chromium (puppeteer-core); screenshots in the build tree. On by default
# (part of `make test`); -DRTHS_DASHBOARD_BROWSER_TESTS=OFF leaves it out on a machine without a
# browser. It was off for a while as flaky: its E-stop check counted its window from the press
# instead of the trip, and an E-stop in strong motion ended the run 0.44 s after the trip (the
# divergence abort on the held substructure's drift; fixed in bsp/host-emu/lockstep_emulation.cpp).
option(RTHS_DASHBOARD_BROWSER_TESTS "run the dashboard's headless-chromium tests" ON)
if(RTHS_DASHBOARD_BROWSER_TESTS)
  find_program(RTHS_NODE node)
  add_test(NAME dashboard_in_the_browser
    COMMAND ${RTHS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_browser.mjs --rths $<TARGET_FILE:rths>
            --source ${PROJECT_SOURCE_DIR} --out ${CMAKE_CURRENT_BINARY_DIR}/browser)
  # About 40 s on an idle machine; the timeout leaves room for one shared with parallel builds.
  set_tests_properties(dashboard_in_the_browser PROPERTIES LABELS dashboard TIMEOUT 600)
  # Ten runs in one page session (some replaced before or while they run) and five pages that
  # go away with their streams open: every run still streams (the stream used to stop).
  add_test(NAME dashboard_many_runs_in_one_page
    COMMAND ${RTHS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_many_runs.mjs --rths $<TARGET_FILE:rths>
            --source ${PROJECT_SOURCE_DIR} --out ${CMAKE_CURRENT_BINARY_DIR}/many-runs)
  set_tests_properties(dashboard_many_runs_in_one_page PROPERTIES LABELS dashboard TIMEOUT 600)
endif()
