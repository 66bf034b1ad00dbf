# Boards. The specimen simulator is shared: the host-emulation board runs it in lockstep, and the
# QEMU image compiles it in to replay the same rig.
add_subdirectory(specimen)
if(RTHS_TARGET_BUILD)
  add_subdirectory(mps2-an386)
else()
  add_subdirectory(host-emu)
  # The template port (no hardware: a loopback), which tests/architecture/ runs.
  add_subdirectory(template)
endif()
