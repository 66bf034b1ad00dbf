# The template port (docs/architecture.md, "Adding a board"): the board contract met with a
# loopback instead of hardware, and a main that configures and runs the tick. Built on the host;
# tests/architecture/ runs it. A new board copies this folder, adds its startup and linker script
# as bsp/mps2-an386/ does, and lists itself in bsp/CMakeLists.txt.
include(${PROJECT_SOURCE_DIR}/cmake/rths_module.cmake)
rths_module(rths_board_template DIRECTORIES bsp/template NO_SOURCES
            LINKS rths_tick rths_signal rths_core rths_driver_adc rths_driver_interlock)
add_executable(rths_template_board main.cpp)
target_link_libraries(rths_template_board PRIVATE rths_board_template)
