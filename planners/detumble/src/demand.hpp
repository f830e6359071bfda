// GRAPPLE_DEMAND(condition, message): a broken internal invariant (a caller's contract, not user
// input) stops the program with where and why on stderr, in every build type
// (docs/CONVENTIONS.md "Errors"). Private to the detumble planner, its only user.
#pragma once

#include <cstdio>
#include <cstdlib>

#define GRAPPLE_DEMAND(condition, message)                                                        \
  do {                                                                                           \
    if (!(condition)) [[unlikely]] {                                                             \
      std::fprintf(stderr, "%s:%d: invariant broken: %s (%s)\n", __FILE__, __LINE__, (message), \
                   #condition);                                                                  \
      std::abort();                                                                              \
    }                                                                                            \
  } while (false)
