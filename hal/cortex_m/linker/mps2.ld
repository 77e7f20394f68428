/* Memory map of qemu's mps2-an386 (Cortex-M4) and mps2-an500 (Cortex-M7): ZBT SSRAM1 at 0 holds
 * the image (our "flash"), SSRAM2/3 at 0x20000000 the data (hw/arm/mps2.c). The regions are cut
 * to the size of a mid-range MCU (STM32F4-class: 1 MiB flash, 128 KiB RAM) so an image that would
 * not fit one fails to link; the budgets (64 KiB flash, 16 KiB static RAM, 4 KiB step stack) are
 * checked by tools/target-costs.py. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 1024K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

/* Only when newlib's malloc got in and asks for _sbrk: the link succeeds, so tools/check-no-heap.py
 * can name who pulled the heap in (and fail the build); at run time every heap request fails. */
PROVIDE(_sbrk = sftc_sbrk_trap);

/* Main stack: at the top of RAM. The reservation makes the link fail when data + bss + stack do
 * not fit. */
__stack_size = 16K;

SECTIONS
{
  .isr_vector : ALIGN(4)
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text : ALIGN(4)
  {
    KEEP(*(.text.sftc_sbrk_trap))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
    __preinit_array_start = .;
    KEEP(*(.preinit_array))
    __preinit_array_end = .;
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
    . = ALIGN(4);
  } > FLASH

  /* Exception tables are never needed (-fno-exceptions); keep them out of the image. */
  /DISCARD/ : { *(.ARM.exidx* .ARM.extab* .gnu.linkonce.armexidx.*) *(.fini_array*) *(.init) *(.fini) }

  .data : ALIGN(4)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM

  .stack (NOLOAD) : ALIGN(8)
  {
    __stack_limit = .;
    . = . + __stack_size;
    . = ALIGN(8);
    __stack_top = .;
  } > RAM
  ASSERT(__stack_top <= ORIGIN(RAM) + LENGTH(RAM), "data + bss + stack do not fit in RAM")
}
