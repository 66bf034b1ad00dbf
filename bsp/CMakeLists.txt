# Boards. The specimen simulator is shared: the host-emulation board runs it in lockstep, and the
# QEMU image compiles it in to replay the same rig.
add_subdirectory(specimen)
if(RTHS_TARGET_BUILD AND RTHS_TARGET_BOARD STREQUAL "qemu-virt-a53")
  add_subdirectory(qemu-virt-a53)  # AArch64 (bsp/qemu-virt-a53/aarch64-none.cmake sets the board)
elseif(RTHS_TARGET_BUILD)
  add_subdirectory(mps2-an386)
else()
  add_subdirectory(host-emu)
endif()
