// The C++ side of python/bench/overhead.py: the same three calls the binding
// makes, timed in-process, for the binding's overhead.
//
//   csrbf_python_overhead_ref MODEL.ply QUERIES.f64 POINTS REPEATS OUT_PREFIX
//
// Reads MODEL with ReadPlyFile (as csrbf.read_ply does), then times REPEATS
// runs of each of
//   encode:   Encode(positions, normals, {target_points = POINTS})
//   decode:   DecodeFile + MakeImplicit (what csrbf.decode needs to evaluate)
//   evaluate: EvaluateMany over QUERIES (raw little-endian float64 x y z),
//             values and gradients, one thread
// and prints {"wall": {"encode": [s...], "decode": [...], "evaluate": [...]},
// "cpu": {...}} on stdout: wall-clock seconds, and process CPU seconds (all
// threads), which a loaded machine disturbs far less. Repeats in one process, as the binding's are: a fresh process pays
// for first-touch page faults and glibc's mmap of large blocks that a warm
// one does not (measured: its first encode ~25% slower). It writes
// OUT_PREFIX.csrbf and OUT_PREFIX.values (float64 f then grad f per query) so
// the driver can check that the binding did the same work bit for bit.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "csrbf/decoder.h"
#include "csrbf/encoder.h"
#include "csrbf/implicit.h"
#include "csrbf/ply.h"

namespace {

using Clock = std::chrono::steady_clock;

double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Wall and CPU seconds of one call, appended to a call's lists.
class Timer {
 public:
  Timer(std::vector<double>* wall, std::vector<double>* cpu)
      : wall_(wall), cpu_(cpu), wall0_(Clock::now()), cpu0_(CpuSeconds()) {}
  void Stop() {
    cpu_->push_back(CpuSeconds() - cpu0_);
    wall_->push_back(std::chrono::duration<double>(Clock::now() - wall0_).count());
  }

 private:
  std::vector<double>* wall_;
  std::vector<double>* cpu_;
  Clock::time_point wall0_;
  double cpu0_;
};

std::string JsonList(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

int Fail(const std::string& what, const csrbf::Status& s) {
  std::fprintf(stderr, "overhead_ref: %s: %s\n", what.c_str(), s.ToString().c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: %s MODEL.ply QUERIES.f64 POINTS REPEATS OUT_PREFIX\n", argv[0]);
    return 2;
  }
  const int repeats = std::max(1, std::stoi(argv[4]));
  const std::string prefix = argv[5];
  auto cloud = csrbf::ReadPlyFile(argv[1]);
  if (!cloud.ok()) return Fail(argv[1], cloud.status());
  std::ifstream qf(argv[2], std::ios::binary);
  std::vector<char> raw((std::istreambuf_iterator<char>(qf)), std::istreambuf_iterator<char>());
  std::vector<csrbf::Vec3> queries(raw.size() / sizeof(csrbf::Vec3));
  std::copy(raw.begin(), raw.begin() + queries.size() * sizeof(csrbf::Vec3),
            reinterpret_cast<char*>(queries.data()));

  csrbf::EncodeOptions options;
  options.target_points = uint32_t(std::stoul(argv[3]));
  std::vector<double> wall[3], cpu[3];  // encode, decode, evaluate
  csrbf::Bytes file;
  for (int r = 0; r < repeats; ++r) {
    Timer t(&wall[0], &cpu[0]);
    auto encoded = csrbf::Encode(cloud->positions, cloud->normals, options, nullptr);
    t.Stop();
    if (!encoded.ok()) return Fail("encode", encoded.status());
    file = std::move(encoded).value();
  }
  std::optional<csrbf::Implicit> f;
  for (int r = 0; r < repeats; ++r) {
    Timer t(&wall[1], &cpu[1]);
    auto decoded = csrbf::DecodeFile(file);
    if (!decoded.ok()) return Fail("decode", decoded.status());
    auto implicit = decoded->MakeImplicit();
    t.Stop();
    if (!implicit.ok()) return Fail("implicit", implicit.status());
    f.emplace(std::move(implicit).value());
  }
  std::vector<double> values(queries.size());
  std::vector<csrbf::Vec3> gradients(queries.size());
  for (int r = 0; r < repeats; ++r) {
    Timer t(&wall[2], &cpu[2]);
    csrbf::Status s = f->EvaluateMany(queries, values, gradients, 1);
    t.Stop();
    if (!s.ok()) return Fail("evaluate", s);
  }

  std::ofstream(prefix + ".csrbf", std::ios::binary)
      .write(reinterpret_cast<const char*>(file.data()), std::streamsize(file.size()));
  std::ofstream out(prefix + ".values", std::ios::binary);
  out.write(reinterpret_cast<const char*>(values.data()), std::streamsize(values.size() * 8));
  out.write(reinterpret_cast<const char*>(gradients.data()), std::streamsize(gradients.size() * 24));
  const char* kCalls[] = {"encode", "decode", "evaluate"};
  std::string json = "{";
  for (const char* clock : {"wall", "cpu"}) {
    json += std::string(json.size() > 1 ? ", " : "") + "\"" + clock + "\": {";
    for (int c = 0; c < 3; ++c)
      json += std::string(c ? ", " : "") + "\"" + kCalls[c] + "\": " +
              JsonList(clock[0] == 'w' ? wall[c] : cpu[c]);
    json += "}";
  }
  std::printf("%s}\n", json.c_str());
  return 0;
}
