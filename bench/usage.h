#pragma once
// --help for the benchmark programs: a run takes minutes, so asking how to call one must not
// start it.
#include <cstdio>
#include <cstring>

namespace kitchenmap::bench {

// True (after printing `usage` on stdout) when the arguments hold -h or --help.
inline bool printedUsage(int argc, char** argv, const char* usage) {
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "--help")) {
      std::printf("usage:\n%s", usage);
      return true;
    }
  return false;
}

}  // namespace kitchenmap::bench
