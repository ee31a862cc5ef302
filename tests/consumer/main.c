#include <gentrack/gentrack.h>

int main(void)
{
    gentrack_config cfg;
    gentrack_config_default(&cfg);
    return gentrack_config_validate(&cfg) == GENTRACK_OK && gentrack_mem_size(&cfg) > 0 ? 0 : 1;
}
