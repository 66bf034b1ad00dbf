# The SocketCAN binding (Linux only): the host-emulation board's XCP node and the host tool use
# it. The portable parts (can_frame.hpp, can_controller.hpp) are the header-only rths_driver_can.
add_library(rths_socketcan STATIC socketcan.cpp can_error_frame.cpp)
target_link_libraries(rths_socketcan PUBLIC rths_driver_can)
