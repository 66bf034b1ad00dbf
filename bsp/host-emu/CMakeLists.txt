# The host-emulation board: lockstep virtual time against the specimen, the real-time pacer, and
# the board's XCP calibration node on SocketCAN with its file store.
include(${PROJECT_SOURCE_DIR}/cmake/rths_module.cmake)
rths_module(rths_host_emu DIRECTORIES bsp/host-emu
            LINKS rths_specimen rths_tick rths_xcp rths_calibration rths_signal rths_core rths_socketcan)
