# Boards. The specimen simulator is shared: the host-emulation board runs it in lockstep, and the
# QEMU image compiles it in to replay the same rig.
add_subdirectory(specimen)
if(RTHS_TARGET_BUILD)
  # The Cortex-M board as a module (cmake/rths_module.cmake): its code may include the specimen,
  # the tick (and what the tick includes) and core, nothing else. Defined here because both
  # target boards use it: the mps2 images are its own, and the A53 image reuses its
  # board-independent parts (the board as the tick sees it, the run report, the console formats).
  include(${PROJECT_SOURCE_DIR}/cmake/rths_module.cmake)
  rths_module(rths_board_mps2_an386 DIRECTORIES bsp/mps2-an386 NO_SOURCES LINKS rths_specimen rths_tick rths_core)
endif()
if(RTHS_TARGET_BUILD AND RTHS_TARGET_BOARD STREQUAL "qemu-virt-a53")
  add_subdirectory(qemu-virt-a53)  # AArch64 (bsp/qemu-virt-a53/aarch64-none.cmake sets the board)
elseif(RTHS_TARGET_BUILD)
  add_subdirectory(mps2-an386)
else()
  add_subdirectory(host-emu)
  # The template port (no hardware: a loopback), which tests/architecture/ runs.
  add_subdirectory(template)
endif()
