# Host tools: the `rths` command (design, analyze, identify, run, sweep, upload, status) and the
# library behind it. Every .cpp below host-tools/ except the main belongs to the library, one
# folder a subcommand or shared idea.
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 2 REQUIRED)
include(${CMAKE_CURRENT_SOURCE_DIR}/command_line/build_identity.cmake)
configure_file(command_line/build_identity.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/build_identity.cpp @ONLY)
file(GLOB_RECURSE RTHS_HOST_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM RTHS_HOST_TOOL_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/rths_main.cpp)
list(FILTER RTHS_HOST_TOOL_SOURCES EXCLUDE REGEX "/host-tools/dashboard/")
list(FILTER RTHS_HOST_TOOL_SOURCES EXCLUDE REGEX "/host-tools/seed_key/")
add_library(rths_host_tools STATIC ${RTHS_HOST_TOOL_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/build_identity.cpp)
# The host tools sit above every module: they include the firmware, drivers and boards by their
# paths from the repository root.
target_include_directories(rths_host_tools PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rths_host_tools PUBLIC rths_host_emu rths_firmware rths_drivers nlohmann_json::nlohmann_json Eigen3::Eigen
                      CLI11::CLI11)
if(TARGET rths_socketcan)
  target_link_libraries(rths_host_tools PUBLIC rths_socketcan)
endif()
add_subdirectory(dashboard)
add_executable(rths rths_main.cpp)
target_link_libraries(rths PRIVATE rths_host_tools rths_dashboard)

# The seed & key library a calibration tool loads (the A2L's SEED_AND_KEY_EXTERNAL_FUNCTION):
# compiled from the shared algorithm's sources, position-independent.
add_library(rths_seed_key SHARED seed_key/xcp_seed_key_library.cpp ${PROJECT_SOURCE_DIR}/firmware/xcp/xcp_seed_key.cpp
                                 ${PROJECT_SOURCE_DIR}/firmware/core/crc32.cpp)
target_include_directories(rths_seed_key PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(rths_seed_key PROPERTIES CXX_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
