#pragma once
/// TRIPLA_ASSERT(cond): checked in the dev and ci presets (TRIPLA_ENABLE_ASSERTS), compiled
/// out in release and bench. A failed assertion prints the condition and location and aborts.
#include <cstdio>
#include <cstdlib>

#if defined(TRIPLA_ENABLE_ASSERTS)
#define TRIPLA_ASSERT(cond)                                                                  \
    do {                                                                                     \
        if (!(cond)) {                                                                       \
            std::fprintf(stderr, "%s:%d: TRIPLA_ASSERT(%s) failed\n", __FILE__, __LINE__, #cond); \
            std::abort();                                                                    \
        }                                                                                    \
    } while (0)
#else
#define TRIPLA_ASSERT(cond) ((void)0)
#endif
