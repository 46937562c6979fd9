// No exception escapes the public API (issue 14): an allocation failure
// anywhere inside an entry point comes back as kOutOfMemory. Failures are
// injected through the test binary's counting operator new
// (tests/resources/allocation_meter.cc): for each entry point, the run is
// repeated with the k-th of its allocations failing, for every k (or a
// spread of them when there are many), and must end in kOutOfMemory or, when
// the failure was absorbed (a worker thread that could not start leaves its
// part to the calling thread), in exactly the clean run's result. A thrown
// exception would end the test binary.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "csrbf/decoder.h"
#include "csrbf/dump.h"
#include "csrbf/encoder.h"
#include "csrbf/mesh.h"
#include "csrbf/ply.h"
#include "tests/resources/allocation_meter.h"
#include "tools/common/ply_input.h"

namespace csrbf {
namespace {

using testing::AllocationCount;
using testing::FailAllocations;

// A trial: `run` calls the entry point (with failures injected) and keeps
// its result; `fingerprint` describes that result (called with failures
// off, so the test's own allocations never fail).
struct Trial {
  std::function<Status()> run;
  std::function<std::string()> fingerprint;
};

// Runs the trial once cleanly, then with the k-th allocation failing for up
// to `max_trials` values of k spread over the clean run's allocations; each
// failure either reports kOutOfMemory or yields the clean result. With
// `persistent`, every allocation after the k-th fails too.
void ExpectOutOfMemoryEverywhere(const std::string& what, const Trial& t, size_t max_trials = 400,
                                 bool persistent = false) {
  SCOPED_TRACE(what);
  const size_t before = AllocationCount();
  const Status clean_status = t.run();
  const size_t total = AllocationCount() - before;
  ASSERT_TRUE(clean_status.ok()) << clean_status.ToString();
  const std::string clean = t.fingerprint();
  ASSERT_GT(total, 0u);
  const size_t step = std::max<size_t>(1, total / max_trials);
  size_t oom = 0, absorbed = 0;
  for (size_t k = 0; k < total; k += step) {
    FailAllocations(long(k), persistent);
    const Status s = t.run();
    FailAllocations(-1);
    if (s.ok()) {
      ++absorbed;
      const std::string now = t.fingerprint();
      size_t at = 0;
      while (at < now.size() && at < clean.size() && now[at] == clean[at]) ++at;
      EXPECT_TRUE(now == clean) << "allocation " << k << " of " << total << ": differs at byte "
                                << at << " of " << clean.size() << " (" << now.size() << ")";
    } else {
      ++oom;
      EXPECT_EQ(s.code(), ErrorCode::kOutOfMemory)
          << "allocation " << k << " of " << total << ": " << s.ToString();
    }
  }
  std::printf("%-28s %7zu allocations, %4zu failures: %4zu out of memory, %zu absorbed\n",
              what.c_str(), total, oom + absorbed, oom, absorbed);
  EXPECT_GT(oom, 0u);
  // Only thread starts are absorbed; elsewhere most failures must reach the
  // caller (a harness whose failures miss the call would pass vacuously).
  if (!persistent) {
    EXPECT_GE(oom, absorbed) << "most failures must reach the caller";
  }
}

const Bytes& SmallFile() {
  static const Bytes file = [] {
    auto torus = tools::LoadPointCloud("builtin:torus");
    EncodeOptions o;
    o.target_points = 200;
    o.coefficients.mode = CoefficientMode::kLosslessPpm;  // the prediction allocates too
    o.coefficients.bits = 0;
    auto f = Encode(torus->positions, torus->normals, o, nullptr);
    EXPECT_TRUE(f.ok()) << f.status().ToString();
    return f.ok() ? *f : Bytes();
  }();
  return file;
}

TEST(OutOfMemory, DecodeFileAndMakeImplicit) {
  ASSERT_FALSE(SmallFile().empty());  // encoded before the allocations are counted
  std::optional<DecodedFile> out;
  ExpectOutOfMemoryEverywhere(
      "DecodeFile + MakeImplicit",
      {[&] {
         out.reset();
         auto d = DecodeFile(SmallFile());
         if (!d.ok()) return d.status();
         auto f = d->MakeImplicit();
         if (!f.ok()) return f.status();
         out = std::move(d).value();
         return Status::Ok();
       },
       [&] { return CanonicalDump(*out); }});
}

TEST(OutOfMemory, StreamDecoderInPieces) {
  ASSERT_FALSE(SmallFile().empty());
  std::optional<StreamDecoder> s;
  ExpectOutOfMemoryEverywhere(
      "StreamDecoder::Push/Finish",
      {[&] {
         const Bytes& file = SmallFile();
         s.reset();
         s.emplace();
         for (size_t at = 0; at < file.size(); at += 97) {
           Status st = s->Push(ByteView(file.data() + at, std::min<size_t>(97, file.size() - at)));
           if (!st.ok()) return st;
         }
         return s->Finish();
       },
       [&] { return CanonicalDump(s->result()); }});
}

TEST(OutOfMemory, EvaluateManyOnThreadsAndExtractMesh) {
  auto d = DecodeFile(SmallFile());  // (each test may run in its own process)
  ASSERT_TRUE(d.ok());
  auto f = d->MakeImplicit();
  ASSERT_TRUE(f.ok());
  std::vector<Vec3> queries;
  for (int i = 0; i < 4096; ++i) queries.push_back(d->positions[size_t(i) % d->positions.size()]);
  size_t created = 0;
  ExpectOutOfMemoryEverywhere(
      "MakeImplicit",
      {[&] {
         auto g = d->MakeImplicit();
         created = g.ok() ? g->size() : 0;
         return g.ok() ? Status::Ok() : g.status();
       },
       [&] { return std::to_string(created); }});
  // The threads' own allocations fail too: the failure comes back to the
  // caller, or the part runs on the calling thread.
  std::vector<double> v(queries.size());
  std::vector<Vec3> g(queries.size());
  ExpectOutOfMemoryEverywhere(
      "Implicit::EvaluateMany",
      {[&] { return f->EvaluateMany(queries, v, g, 4); },
       [&] { return std::to_string(v[17]) + " " + std::to_string(g[4000].x); }},
      400, true);
  size_t triangles = 0;
  ExpectOutOfMemoryEverywhere(
      "ExtractMesh",
      {[&] {
         MeshOptions mo;
         mo.resolution = 24;
         auto m = ExtractMesh(*f, d->positions, mo);
         triangles = m.ok() ? m->triangles.size() : 0;
         return m.ok() ? Status::Ok() : m.status();
       },
       [&] { return std::to_string(triangles); }});
}

TEST(OutOfMemory, EncodeAndPly) {
  auto torus = tools::LoadPointCloud("builtin:torus");
  ASSERT_TRUE(torus.ok());
  std::vector<Vec3> p(torus->positions.begin(), torus->positions.begin() + 600);
  std::vector<Vec3> n(torus->normals.begin(), torus->normals.begin() + 600);
  Bytes file;
  ExpectOutOfMemoryEverywhere(
      "Encode",
      {[&] {
         EncodeOptions o;
         o.target_points = 150;
         auto f = Encode(p, n, o, nullptr);
         if (!f.ok()) return f.status();
         file = std::move(f).value();
         return Status::Ok();
       },
       [&] { return std::string(file.begin(), file.end()); }},
      300);
  PointCloud pc;
  pc.positions = p;
  pc.normals = n;
  auto ply = WritePly(pc);
  ASSERT_TRUE(ply.ok());
  Bytes written;
  ExpectOutOfMemoryEverywhere("WritePly", {[&] {
                                            auto b = WritePly(pc);
                                            if (!b.ok()) return b.status();
                                            written = std::move(b).value();
                                            return Status::Ok();
                                          },
                                          [&] { return std::string(written.begin(), written.end()); }});
  size_t read = 0;
  ExpectOutOfMemoryEverywhere("ReadPly", {[&] {
                                           auto r = ReadPly(*ply);
                                           read = r.ok() ? r->positions.size() : 0;
                                           return r.ok() ? Status::Ok() : r.status();
                                         },
                                         [&] { return std::to_string(read); }});
}

}  // namespace
}  // namespace csrbf
