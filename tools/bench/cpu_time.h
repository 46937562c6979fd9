// CPU time of this process (every thread), for figures that must mean the
// same on a loaded machine: wall time there includes other users' work.
#ifndef CSRBF_TOOLS_BENCH_CPU_TIME_H_
#define CSRBF_TOOLS_BENCH_CPU_TIME_H_

#include <time.h>

namespace csrbf::bench {

inline double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_CPU_TIME_H_
