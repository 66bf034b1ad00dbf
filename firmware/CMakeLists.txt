# The control image's portable code: compiled for the host (emulation, tests) and for the target.
# One target per module (cmake/rths_module.cmake), each with the modules it may include; the
# arrows below are the firmware's dependency rules (docs/architecture.md draws them).
include(${PROJECT_SOURCE_DIR}/cmake/rths_module.cmake)

# The arithmetic type, status codes, CRC-32, the lock-free ring: used by every module.
rths_module(rths_core DIRECTORIES firmware/core FIRMWARE)
# Counts to engineering units and back (ADC channels, the command DAC).
rths_module(rths_io DIRECTORIES firmware/io LINKS rths_core rths_driver_adc rths_driver_dac FIRMWARE)
# The coefficient image and the blocks it configures (feedback filter, tracking controller, in
# double, float or Q31): one module, because the image's check asks the Q31 forms whether a
# scaled image runs, and the forms are configured from the image.
rths_module(rths_signal DIRECTORIES firmware/coefficients firmware/signal LINKS rths_core FIRMWARE)
# The numerical substructure (MDOF model, integrators, hysteresis, ground motion).
rths_module(rths_substructure DIRECTORIES firmware/substructure LINKS rths_core FIRMWARE)
# The safety supervisor, its limits and causes, anti-windup (which commits the controller).
rths_module(rths_safety DIRECTORIES firmware/safety
            LINKS rths_core rths_signal rths_driver_adc rths_driver_interlock FIRMWARE)
# Calibration pages (two coefficient pages, the activation check, bumpless transfer, stores).
rths_module(rths_calibration DIRECTORIES firmware/calibration LINKS rths_core rths_signal FIRMWARE)
# The transport-free XCP slave and its CAN binding.
rths_module(rths_xcp DIRECTORIES firmware/xcp LINKS rths_core rths_signal rths_calibration rths_driver_can FIRMWARE)
# The control tick: the data path, the rig configuration, the tick record and watchdog. The top
# of the firmware: it includes every module above and nothing includes it but boards and tools.
rths_module(rths_tick DIRECTORIES firmware/tick
            LINKS rths_core rths_io rths_signal rths_substructure rths_safety rths_calibration
                  rths_driver_adc rths_driver_interlock FIRMWARE)

# The whole firmware, for the host tools and tests (which sit above every module).
add_library(rths_firmware INTERFACE)
target_link_libraries(rths_firmware INTERFACE rths_core rths_io rths_signal rths_substructure rths_safety
                                              rths_calibration rths_xcp rths_tick)
