/* Minimal bare-metal start-up for a Cortex-M4F under qemu-system-arm -M mps2-an386 (or a real
   board with the same memory map): the vector table, a reset handler that enables the FPU,
   copies .data and zeroes .bss, calls main(), and reports its return value to the host through
   semihosting (no C library start-up files needed). */
#include <stdint.h>

#include "semihost.h"

extern uint32_t __stack_top, __data_load, __data_start, __data_end, __bss_start, __bss_end;
int main(void);

void Reset_Handler(void);
void Default_Handler(void);

void Default_Handler(void)
{
    sh_write0("unexpected exception\n");
    sh_exit(99);
}

/* The first 16 entries of the vector table: initial stack pointer, reset, the system exceptions. */
__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))&__stack_top, Reset_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, 0, 0, 0, 0,
    Default_Handler, Default_Handler, 0, Default_Handler, Default_Handler,
};

void Reset_Handler(void)
{
    uint32_t *src = &__data_load, *dst;
    /* CPACR: full access to the coprocessors CP10 and CP11 (the FPU) before any float code. */
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20;
    __asm volatile("dsb\n\tisb");
    for (dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
    for (dst = &__bss_start; dst < &__bss_end;) *dst++ = 0;
    sh_exit(main());
}
