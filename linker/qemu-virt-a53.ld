/* Memory map of the bare-metal Cortex-A53 image on QEMU's virt machine (bsp/qemu-virt-a53/):
 * RAM from 0x40000000 (-m 64M or more); the image is linked at 0x40080000, past the device tree
 * QEMU may place at the start of RAM. Everything (code, constants, data, bss, stack) is in RAM:
 * QEMU loads the ELF's segments where they are linked. No heap: nothing defines one, and the
 * image links no C library, so a call to malloc cannot link. */
MEMORY
{
  RAM (rwx) : ORIGIN = 0x40080000, LENGTH = 32M
}

ENTRY(_start)

rths_stack_size = 64K;

SECTIONS
{
  .text :
  {
    KEEP(*(.text.boot))
    . = ALIGN(0x800);
    KEEP(*(.text.vectors))
    *(.text .text.*)
  } > RAM

  .rodata : { . = ALIGN(16); *(.rodata .rodata.*) } > RAM

  .init_array :
  {
    . = ALIGN(8);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > RAM

  .data : { . = ALIGN(16); *(.data .data.*) } > RAM

  .bss (NOLOAD) :
  {
    . = ALIGN(16);
    __bss_start__ = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(16);
    __bss_end__ = .;
  } > RAM

  /* The one stack (EL1, SP_EL1): main loop and the tick's interrupt. */
  .stack (NOLOAD) :
  {
    . = ALIGN(16);
    __stack_limit__ = .;
    . = . + rths_stack_size;
    __stack_top__ = .;
  } > RAM

  /DISCARD/ : { *(.eh_frame*) *(.comment) }
}
