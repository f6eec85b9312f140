#pragma once
// Invariant checks that stay on in every build type: a broken invariant inside our own code aborts
// loudly with the place. Bad input from outside is never checked with these; it gets an Error.

#include <cstdio>
#include <cstdlib>

#define NOMO_CHECK(cond)                                                                   \
  do {                                                                                     \
    if (!(cond)) {                                                                         \
      std::fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, __LINE__, #cond);    \
      std::abort();                                                                        \
    }                                                                                      \
  } while (false)
