/*
 * cm_sections.ld - output sections shared by every Cortex-M image.
 * The port's linker script defines MEMORY regions FLASH and RAM and the
 * symbol _stack_size, then INCLUDEs this file.
 *
 * The main stack (also used by every interrupt) is a reserved block at the
 * top of the used RAM, so "RAM used" in arm-none-eabi-size includes it.
 */
ENTRY(Reset_Handler)

SECTIONS
{
    .isr_vector : ALIGN(4)
    {
        KEEP(*(.isr_vector.core))
        KEEP(*(.isr_vector.irq))
    } > FLASH

    .text : ALIGN(4)
    {
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    .ARM.exidx : ALIGN(4)
    {
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    } > FLASH

    _sidata = LOADADDR(.data);
    .data : ALIGN(4)
    {
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(4);
        _edata = .;
    } > RAM AT > FLASH

    .bss (NOLOAD) : ALIGN(4)
    {
        _sbss = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(4);
        _ebss = .;
    } > RAM

    .stack (NOLOAD) : ALIGN(8)
    {
        . = . + _stack_size;
        . = ALIGN(8);
        _estack = .;
    } > RAM

}
