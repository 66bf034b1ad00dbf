file(GLOB RTHS_HOST_EMU_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rths_host_emu STATIC ${RTHS_HOST_EMU_SOURCES})
target_link_libraries(rths_host_emu PUBLIC rths_specimen rths_firmware rths_drivers rths_socketcan)
