// QS_CHECK: an invariant that holds in every build; a broken one aborts with file and line.
#pragma once

#include <cstdio>
#include <cstdlib>

#define QS_CHECK(cond)                                                                  \
  do {                                                                                  \
    if (!(cond)) {                                                                      \
      std::fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                     \
    }                                                                                   \
  } while (0)
