# The simulated servo-actuator, specimen and sensors (both boards run it): it drives the
# converters at count level and fills the run summary from the tick's records.
include(${PROJECT_SOURCE_DIR}/cmake/rths_module.cmake)
rths_module(rths_specimen DIRECTORIES bsp/specimen
            LINKS rths_core rths_io rths_tick rths_driver_adc rths_driver_interlock rths_driver_emulated)
