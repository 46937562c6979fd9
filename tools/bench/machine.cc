#include "tools/bench/machine.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "tools/bench/mesh_decimate.h"
#include "tools/bench/subprocess.h"

namespace csrbf::bench {
namespace {

std::string ProcField(const char* file, const std::string& key) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) {
      const size_t colon = line.find(':');
      if (colon == std::string::npos) continue;
      std::string v = line.substr(colon + 1);
      while (!v.empty() && (v[0] == ' ' || v[0] == '\t')) v.erase(0, 1);
      return v;
    }
  return "unknown";
}

std::string FirstLine(const std::vector<std::string>& argv) {
  if (FindProgram(argv[0]).empty()) return "not installed";
  auto r = RunProcess(argv, true);
  if (!r.ok()) return "not runnable";
  std::string out = r->output;
  // 7z prints a blank line first.
  while (!out.empty() && (out[0] == '\n' || out[0] == '\r')) out.erase(0, 1);
  const size_t nl = out.find('\n');
  if (nl != std::string::npos) out = out.substr(0, nl);
  return out.empty() ? "installed (no version output)" : out;
}

}  // namespace

std::string DescribeMachine() {
  struct utsname u;
  std::string kernel = uname(&u) == 0 ? std::string(u.sysname) + " " + u.release + " " + u.machine
                                      : "unknown";
  std::string s;
  s += "- CPU: " + ProcField("/proc/cpuinfo", "model name") + ", " +
       std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + " logical CPUs online (shared with "
       "other work during the run; every timing is single-threaded except the fit, whose "
       "assembly and CG products use both threads)\n";
  s += "- Memory: " + ProcField("/proc/meminfo", "MemTotal") + "\n";
  s += "- OS: " + kernel + "\n";
#if defined(__clang__)
  s += "- Compiler: clang " __clang_version__ "\n";
#elif defined(__GNUC__)
  s += "- Compiler: GCC " __VERSION__ "\n";
#endif
#ifdef NDEBUG
  s += "- Build: optimized (NDEBUG)\n";
#else
  s += "- Build: assertions on (not a release build: timings are pessimistic)\n";
#endif
  s += std::string("- VTK: ") + (DecimatorsAvailable() ? "built in" : "**absent** (built without libvtk9-dev)") + "\n";
  // draco_encoder has no --version; its presence is what matters.
  s += "- draco_encoder: " + std::string(FindProgram("draco_encoder").empty() ? "not installed" : FindProgram("draco_encoder")) + "\n";
  s += "- zstd: " + FirstLine({"zstd", "--version"}) + "\n";
  s += "- xz: " + FirstLine({"xz", "--version"}) + "\n";
  s += "- 7z: " + FirstLine({"7z", "-h"}) + "\n";
  return s;
}

}  // namespace csrbf::bench
