// A description of the machine and the baseline tools for BENCHMARKS.md:
// CPU model and count, memory, kernel, compiler, and the versions of the
// external binaries (each "not installed" when absent).
#ifndef CSRBF_TOOLS_BENCH_MACHINE_H_
#define CSRBF_TOOLS_BENCH_MACHINE_H_

#include <string>

namespace csrbf::bench {

// Markdown bullet list, one line per fact.
std::string DescribeMachine();

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_MACHINE_H_
