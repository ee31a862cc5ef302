/* The Linux side of the Cortex-M7 example: the same scene and checksums on
 * stdout, so that tests/run_all.sh can compare them with the target's. It
 * measures nothing (stack and instructions are the target's business). */
#include <stdio.h>
#include <stdlib.h>

#include "platform.h"

void platform_init(void)
{
}

void platform_write(const char *s)
{
    fputs(s, stdout);
}

void platform_exit(int status)
{
    if (fflush(stdout) != 0 && status == 0)
        status = 1;
    exit(status);
}

int platform_measures(void)
{
    return 0;
}

void platform_stack_paint(void)
{
}

uint32_t platform_stack_used(void)
{
    return 0;
}

uint32_t platform_instructions(void)
{
    return 0;
}

const char *platform_clock_source(void)
{
    return "";
}

int platform_calibrate(uint32_t *expected, uint32_t *measured)
{
    *expected = 0;
    *measured = 0;
    return 0;
}
