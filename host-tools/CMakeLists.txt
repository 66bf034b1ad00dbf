# Host tools: the `rths` command (design, analyze, identify, run, sweep, upload, status) and the
# libraries behind it, one CMake target per library with the include paths it may use
# (cmake/rths_module.cmake, docs/architecture.md). A folder is a library; its *_command.cpp
# files are the commands, which rths_host_commands compiles on top of every library.
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 2 REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/rths_module.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/command_line/build_identity.cmake)
configure_file(command_line/build_identity.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/build_identity.cpp @ONLY)
set(RTHS_COMMAND_FILES "_command\\.cpp$")

# The command line's common parts (subcommands, exit status, usage errors, build identity).
file(GLOB RTHS_COMMAND_LINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/command_line/*.cpp)
rths_module(rths_host_command_line DIRECTORIES host-tools/command_line NO_HEADER_CHECK
            SOURCES ${RTHS_COMMAND_LINE_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/build_identity.cpp LINKS CLI11::CLI11)
# Reports: text, CSV, gnuplot figures.
rths_module(rths_host_report DIRECTORIES host-tools/report NO_HEADER_CHECK)
# Ground-motion records (PEER/plain text) resampled to the tick.
rths_module(rths_host_ground_motion DIRECTORIES host-tools/ground_motion NO_HEADER_CHECK)
# Generic control mathematics: polynomials, linear systems, Riccati equations, balanced
# truncation (Eigen only; nothing of RTHS).
rths_module(rths_host_control_math DIRECTORIES host-tools/control_math NO_HEADER_CHECK LINKS Eigen3::Eigen)
# The configuration readers, controller synthesis and frequency-domain analysis: one library,
# because they use each other (a test file names its design, the design checks itself on the
# analysis's loop model, the analysis reads designs).
rths_module(rths_host_models DIRECTORIES host-tools/config host-tools/design host-tools/analysis NO_HEADER_CHECK
            EXCLUDE ${RTHS_COMMAND_FILES}
            LINKS rths_host_command_line rths_host_control_math rths_host_report rths_host_ground_motion rths_specimen rths_tick rths_signal
                  rths_substructure rths_core nlohmann_json::nlohmann_json Eigen3::Eigen)
# `rths run`'s engine: one test in host emulation, its reference solution, metrics and verdict,
# and the RTHS error predicted from the loop's transfer functions (control_math's linear systems).
rths_module(rths_host_run DIRECTORIES host-tools/run NO_HEADER_CHECK EXCLUDE ${RTHS_COMMAND_FILES}
            LINKS rths_host_command_line rths_host_models rths_host_control_math rths_host_report rths_host_emu
                  rths_specimen rths_tick rths_substructure rths_core)
# Matrices of tests and Monte Carlo studies.
rths_module(rths_host_sweep DIRECTORIES host-tools/sweep NO_HEADER_CHECK EXCLUDE ${RTHS_COMMAND_FILES}
            LINKS rths_host_run rths_host_models rths_host_report)
# Transfer-function identification.
rths_module(rths_host_identify DIRECTORIES host-tools/identify NO_HEADER_CHECK EXCLUDE ${RTHS_COMMAND_FILES}
            LINKS rths_host_models rths_host_control_math)
# Q31 and float against double.
rths_module(rths_host_arithmetic DIRECTORIES host-tools/arithmetic NO_HEADER_CHECK EXCLUDE ${RTHS_COMMAND_FILES}
            LINKS rths_host_models rths_signal)
# A test as C++ for the images, and the summary in the image's format.
rths_module(rths_host_export_target DIRECTORIES host-tools/export_target NO_HEADER_CHECK EXCLUDE ${RTHS_COMMAND_FILES}
            LINKS rths_host_models rths_host_run rths_host_report rths_specimen rths_tick)
# The XCP master, CAN options and bus time (the upload side of CAN).
rths_module(rths_host_upload DIRECTORIES host-tools/upload NO_HEADER_CHECK EXCLUDE ${RTHS_COMMAND_FILES}
            LINKS rths_host_command_line rths_host_models rths_xcp rths_calibration rths_signal rths_tick rths_core
                  rths_driver_can rths_socketcan)

# The commands: every *_command.cpp, and the seal-image command's folder, over the libraries.
file(GLOB_RECURSE RTHS_HOST_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cpp)
list(FILTER RTHS_HOST_COMMAND_SOURCES EXCLUDE REGEX "/host-tools/dashboard/")
file(GLOB RTHS_SEAL_IMAGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/seal_image/*.cpp)
add_library(rths_host_commands STATIC ${RTHS_HOST_COMMAND_SOURCES} ${RTHS_SEAL_IMAGE_SOURCES})
target_include_directories(rths_host_commands PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rths_host_commands PUBLIC rths_host_command_line rths_host_models rths_host_run rths_host_sweep
                      rths_host_identify rths_host_arithmetic rths_host_export_target rths_host_upload rths_host_emu
                      rths_firmware rths_drivers CLI11::CLI11)

# Everything above, for the dashboard and the tests (which sit on top of all of it and include
# by the path from the repository root).
add_library(rths_host_tools INTERFACE)
target_include_directories(rths_host_tools INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(rths_host_tools INTERFACE rths_host_commands)
add_subdirectory(dashboard)
add_executable(rths rths_main.cpp)
target_link_libraries(rths PRIVATE rths_host_tools rths_dashboard)

# The seed & key library a calibration tool loads (the A2L's SEED_AND_KEY_EXTERNAL_FUNCTION):
# compiled from the shared algorithm's sources, position-independent.
add_library(rths_seed_key SHARED seed_key/xcp_seed_key_library.cpp ${PROJECT_SOURCE_DIR}/firmware/xcp/xcp_seed_key.cpp
                                 ${PROJECT_SOURCE_DIR}/firmware/core/crc32.cpp)
target_include_directories(rths_seed_key PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(rths_seed_key PROPERTIES CXX_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
