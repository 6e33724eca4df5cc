// What the fuzz targets share: a failed invariant aborts with a message, so
// libFuzzer (and the regression test built with g++) report it as a crash.
#pragma once

#include <cstdio>
#include <cstdlib>

#define MAPUNC_FUZZ_CHECK(cond, what)                                  \
  do {                                                                 \
    if (!(cond)) {                                                     \
      std::fprintf(stderr, "fuzz invariant broken: %s (%s)\n", what, #cond); \
      std::abort();                                                    \
    }                                                                  \
  } while (0)
