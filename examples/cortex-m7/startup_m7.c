/* Startup code for the Cortex-M7 example on mps2-an500 (see mps2-an500.ld):
 * the vector table, the reset handler (FPU on, .data copied, .bss zeroed,
 * then main) and one handler for every other exception, which says which one
 * it was and stops with a failure status. No newlib startup files are linked
 * (-nostartfiles): nothing here needs constructors or a heap. */
#include <stdint.h>
#include <string.h>

#include "platform.h"

int main(void);

/* From the linker script. */
extern uint32_t __stack_top[];
extern uint32_t __data_start[];
extern uint32_t __data_end[];
extern uint32_t __data_load[];
extern uint32_t __bss_start[];
extern uint32_t __bss_end[];

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define SCB_CFSR (*(volatile uint32_t *)0xE000ED28u)
#define SCB_HFSR (*(volatile uint32_t *)0xE000ED2Cu)

void Reset_Handler(void) __attribute__((noreturn));
void Default_Handler(void) __attribute__((noreturn));

void Reset_Handler(void)
{
    /* CP10 and CP11 (the FPU) full access, before any floating-point
     * instruction: the whole program is built for the hard-float ABI. */
    SCB_CPACR |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    memcpy(__data_start, __data_load, (size_t)((char *)__data_end - (char *)__data_start));
    memset(__bss_start, 0, (size_t)((char *)__bss_end - (char *)__bss_start));
    platform_exit(main());
}

static char *put_hex(char *p, uint32_t v)
{
    int i;
    *p++ = '0';
    *p++ = 'x';
    for (i = 28; i >= 0; i -= 4)
        *p++ = "0123456789abcdef"[(v >> i) & 0xFu];
    return p;
}

void Default_Handler(void)
{
    static char line[96];
    const char *s = "unexpected exception ";
    char *p = line;
    uint32_t ipsr;
    __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
    while (*s)
        *p++ = *s++;
    p = put_hex(p, ipsr & 0x1FFu);
    s = " (3 HardFault, 4 MemManage, 5 BusFault, 6 UsageFault), CFSR ";
    while (*s)
        *p++ = *s++;
    p = put_hex(p, SCB_CFSR);
    s = " HFSR ";
    while (*s)
        *p++ = *s++;
    p = put_hex(p, SCB_HFSR);
    *p++ = '\n';
    *p = '\0';
    platform_write(line);
    platform_exit(3);
}

/* The 16 system entries; the example enables no interrupt. */
struct vector_table {
    uint32_t *initial_sp;
    void (*handler[15])(void);
};

__attribute__((section(".vectors"), used)) const struct vector_table vector_table = {
    __stack_top,
    {
        Reset_Handler,   /* 1 reset */
        Default_Handler, /* 2 NMI */
        Default_Handler, /* 3 HardFault */
        Default_Handler, /* 4 MemManage */
        Default_Handler, /* 5 BusFault */
        Default_Handler, /* 6 UsageFault */
        0, 0, 0, 0,      /* 7-10 reserved */
        Default_Handler, /* 11 SVCall */
        Default_Handler, /* 12 DebugMonitor */
        0,               /* 13 reserved */
        Default_Handler, /* 14 PendSV */
        Default_Handler, /* 15 SysTick */
    },
};
