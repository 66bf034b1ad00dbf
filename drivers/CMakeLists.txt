# Drivers: count-level types and the small interfaces the tick binds at compile time (ADC frames,
# the DAC's range, SC6000 interlock words, CAN frames and controllers) and their
# implementations. They include nothing of the firmware: engineering units are firmware/io's.
include(${PROJECT_SOURCE_DIR}/cmake/rths_module.cmake)
rths_module(rths_driver_adc DIRECTORIES drivers/adc)
rths_module(rths_driver_dac DIRECTORIES drivers/dac)
rths_module(rths_driver_interlock DIRECTORIES drivers/interlock)
# The portable CAN frame and controller interface; the SocketCAN binding in the same folder is
# its own library (drivers/can/CMakeLists.txt, Linux only).
rths_module(rths_driver_can DIRECTORIES drivers/can NO_SOURCES)
# The emulated boards' converters (volts <-> counts with the real converters' quantisation).
rths_module(rths_driver_emulated DIRECTORIES drivers/emulated LINKS rths_driver_adc)

add_library(rths_drivers INTERFACE)
target_link_libraries(rths_drivers INTERFACE rths_driver_adc rths_driver_dac rths_driver_interlock rths_driver_can
                                             rths_driver_emulated)
if(NOT RTHS_TARGET_BUILD AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/can/CMakeLists.txt)
  add_subdirectory(can)
endif()
