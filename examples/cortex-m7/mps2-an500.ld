/* Memory map of the ARM MPS2 board with the AN500 image (Cortex-M7), as
 * QEMU models it (hw/arm/mps2.c, -M mps2-an500):
 *   0x00000000  4 MiB  ZBT SSRAM1: code; QEMU loads the ELF here and the
 *                      core takes its initial SP and PC from 0x0
 *   0x20000000  4 MiB  ZBT SSRAM2/3: data
 * The stack (16 KiB) comes first in SRAM, so an overflow runs off the bottom
 * of the RAM instead of into the arena and the statics; the stack painting of
 * platform_m7.c reports it (the region's lowest word changed). */
MEMORY
{
    CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    SRAM (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(Reset_Handler)

STACK_SIZE = 16K;

SECTIONS
{
    .vectors :
    {
        KEEP(*(.vectors))
    } > CODE

    .text :
    {
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > CODE

    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > CODE
    .ARM.exidx :
    {
        __exidx_start = .;
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
        __exidx_end = .;
    } > CODE

    .stack (NOLOAD) :
    {
        . = ALIGN(8);
        __stack_limit = .;
        . = . + STACK_SIZE;
        . = ALIGN(8);
        __stack_top = .;
    } > SRAM

    .data :
    {
        . = ALIGN(4);
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end = .;
    } > SRAM AT > CODE
    __data_load = LOADADDR(.data);

    .bss (NOLOAD) :
    {
        . = ALIGN(8);
        __bss_start = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(8);
        __bss_end = .;
    } > SRAM
}
