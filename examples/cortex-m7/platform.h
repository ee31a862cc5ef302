/* The seam between the Cortex-M7 example's scene (main.c, shared by both
 * builds) and where it runs: platform_m7.c (mps2-an500 under QEMU:
 * semihosting, a hardware timer, stack painting) or platform_host.c (Linux:
 * stdout, exit(), no measurements). */
#ifndef GENTRACK_EXAMPLE_PLATFORM_H
#define GENTRACK_EXAMPLE_PLATFORM_H

#include <stdint.h>

/* Once, before anything else is called: starts the clock. */
void platform_init(void);

/* Writes a NUL-terminated string as it is (no newline added). */
void platform_write(const char *s);

/* Ends the program with this exit status; does not return. */
void platform_exit(int status)
#if defined(__GNUC__)
    __attribute__((noreturn))
#endif
    ;

/* 1 when the platform measures stack use and instructions (the target). */
int platform_measures(void);

/* Fills the free stack below the caller's stack pointer with a pattern.
 * Call it from the function that then makes the call to be measured, with
 * nothing in between: the caller's stack pointer is the reference. */
void platform_stack_paint(void);

/* Bytes below the reference stack pointer of the last platform_stack_paint
 * that are no longer the pattern: the high-water mark of the calls since.
 * 0xFFFFFFFF when the whole stack region was used (an overflow). */
uint32_t platform_stack_used(void);

/* Instructions executed so far (modulo 2^32), or 0 when not measured. */
uint32_t platform_instructions(void);

/* What platform_instructions() reads, for the log ("" when nothing). */
const char *platform_clock_source(void);

/* Runs a loop of a known instruction count between two
 * platform_instructions() readings: *expected and *measured. Returns 0 when
 * the platform measures nothing. */
int platform_calibrate(uint32_t *expected, uint32_t *measured);

#endif
