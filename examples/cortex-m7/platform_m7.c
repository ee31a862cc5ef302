/* The target side of the Cortex-M7 example: an ARM MPS2 board with the AN500
 * image (Cortex-M7 with FPU), as QEMU 7.2 models it (-M mps2-an500).
 *
 * - Output and exit: Arm semihosting (bkpt 0xab; QEMU needs -semihosting),
 *   SYS_WRITE0 and SYS_EXIT_EXTENDED. QEMU 7.2 writes the output to stderr.
 * - Instructions: the CMSDK APB timer 0 (0x40000000), a 32-bit down counter
 *   on the board's 25 MHz system clock. Under -icount shift=0 QEMU's virtual
 *   clock advances 1 ns per instruction, so one timer tick is exactly 40
 *   instructions (the DWT cycle counter is not modelled; semihosting
 *   SYS_ELAPSED reads the host's clock). platform_calibrate checks the
 *   ratio with a loop of known length.
 * - Stack: the stack region (__stack_limit .. __stack_top, mps2-an500.ld)
 *   is painted with 0xAA below the caller's stack pointer before a call and
 *   scanned for the lowest changed word after it. Both routines are naked:
 *   they use no stack of their own, so the caller's stack pointer is the
 *   reference exactly.
 */
#include "platform.h"

#define SYS_WRITE0 0x04u
#define SYS_EXIT 0x18u
#define SYS_EXIT_EXTENDED 0x20u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u
#define ADP_STOPPED_RUNTIME_ERROR 0x20023u

#define TIMER0_CTRL (*(volatile uint32_t *)0x40000000u)
#define TIMER0_VALUE (*(volatile uint32_t *)0x40000004u)
#define TIMER0_RELOAD (*(volatile uint32_t *)0x40000008u)
#define TIMER_HZ 25000000u
#define INSNS_PER_TICK (1000000000u / TIMER_HZ) /* 1 ns per instruction */

#define CALIBRATION_LOOPS 500000u /* 2 instructions each */

/* The stack pointer of the last platform_stack_paint's caller (read by the
 * naked routines below, hence not static). */
uint32_t platform_stack_ref;

static uint32_t semihost(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void platform_init(void)
{
    TIMER0_CTRL = 0;
    TIMER0_RELOAD = 0xFFFFFFFFu;
    TIMER0_VALUE = 0xFFFFFFFFu;
    TIMER0_CTRL = 1u; /* enable, internal clock, no interrupt */
}

void platform_write(const char *s)
{
    (void)semihost(SYS_WRITE0, s);
}

void platform_exit(int status)
{
    uint32_t block[2];
    block[0] = ADP_STOPPED_APPLICATION_EXIT;
    block[1] = (uint32_t)status;
    (void)semihost(SYS_EXIT_EXTENDED, block);
    /* a debugger without the extended call: success or failure only */
    (void)semihost(SYS_EXIT, (const void *)(uintptr_t)(status == 0 ? ADP_STOPPED_APPLICATION_EXIT
                                                                    : ADP_STOPPED_RUNTIME_ERROR));
    for (;;)
        __asm__ volatile("wfi");
}

int platform_measures(void)
{
    return 1;
}

__attribute__((naked, noinline)) void platform_stack_paint(void)
{
    __asm__ volatile(
        "mov r0, sp\n"
        "movw r1, #:lower16:platform_stack_ref\n"
        "movt r1, #:upper16:platform_stack_ref\n"
        "str r0, [r1]\n"
        "movw r1, #:lower16:__stack_limit\n"
        "movt r1, #:upper16:__stack_limit\n"
        "movw r2, #0xAAAA\n"
        "movt r2, #0xAAAA\n"
        "1: cmp r1, r0\n"
        "bhs 2f\n"
        "str r2, [r1], #4\n"
        "b 1b\n"
        "2: bx lr\n");
}

__attribute__((naked, noinline)) uint32_t platform_stack_used(void)
{
    __asm__ volatile(
        "movw r1, #:lower16:platform_stack_ref\n"
        "movt r1, #:upper16:platform_stack_ref\n"
        "ldr r0, [r1]\n"
        "movw r1, #:lower16:__stack_limit\n"
        "movt r1, #:upper16:__stack_limit\n"
        "mov r12, r1\n"
        "movw r2, #0xAAAA\n"
        "movt r2, #0xAAAA\n"
        "1: cmp r1, r0\n"
        "bhs 2f\n"
        "ldr r3, [r1]\n"
        "cmp r3, r2\n"
        "bne 2f\n"
        "adds r1, r1, #4\n"
        "b 1b\n"
        "2: cmp r1, r12\n"
        "beq 3f\n"
        "subs r0, r0, r1\n"
        "bx lr\n"
        "3: mvn r0, #0\n" /* the bottom word changed: the stack overflowed */
        "bx lr\n");
}

uint32_t platform_instructions(void)
{
    return (0xFFFFFFFFu - TIMER0_VALUE) * INSNS_PER_TICK;
}

const char *platform_clock_source(void)
{
    return "CMSDK APB timer 0 at 25 MHz, 40 instructions per tick under qemu -icount shift=0";
}

__attribute__((noinline)) static void spin(uint32_t n)
{
    __asm__ volatile("1: subs %0, %0, #1\n"
                     "bne 1b\n"
                     : "+r"(n)
                     :
                     : "cc");
}

int platform_calibrate(uint32_t *expected, uint32_t *measured)
{
    uint32_t t0 = platform_instructions();
    spin(CALIBRATION_LOOPS);
    *measured = platform_instructions() - t0;
    *expected = 2u * CALIBRATION_LOOPS;
    return 1;
}
