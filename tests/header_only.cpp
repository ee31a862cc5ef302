// The public header compiles on its own as C++ and links with C linkage.
#include "gentrack/gentrack.h"

int main()
{
    gentrack_config cfg;
    gentrack_config_default(&cfg);
    static_assert(GENTRACK_ARENA_ALIGN >= 8, "arena alignment");
    return gentrack_config_validate(&cfg) == GENTRACK_OK && gentrack_mem_size(&cfg) > 0 ? 0 : 1;
}
