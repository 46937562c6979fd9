// Benchmarks of the entropy core and the geometry coders (spec §6-§9), and the
// size comparison against Draco on the same points.
//
//   build/<dir>/tools/codec_bench                      # table + all benchmarks
//   build/<dir>/tools/codec_bench --benchmark_filter=Decode
//   CSRBF_BENCH_NO_TABLES=1 build/<dir>/tools/codec_bench ...   # benchmarks only
//
// The bunny (../shared/data/bunny.ply, area-weighted face normals through
// csrbf::ReadPlyFile) is voxel-grid subsampled to about 1,000, 4,000 and
// 10,000 points (the point nearest each voxel centre; the voxel size is
// bisected to the target). Both coders see the same points and normals: ours
// at V = 12 over the points' cubic bounding box, set positions + predicted
// octahedral normals; Draco as `-point_cloud -qp 12 -qn N -cl 10` through its
// C++ API (kd-tree positions). Normal errors are measured against the input
// normals after matching Draco's reordered output by nearest position.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <random>
#include <unordered_map>
#include <vector>

#include "codec/entropy/encode/range_encoder.h"
#include "codec/entropy/range_decoder.h"
#include "codec/geom/normal_neighbours.h"
#include "csrbf/normal_coder.h"
#include "csrbf/ply.h"
#include "csrbf/position_coder.h"

#ifdef CSRBF_HAVE_DRACO
#include "draco/compression/decode.h"
#include "draco/compression/encode.h"
#include "draco/point_cloud/point_cloud_builder.h"
#endif

namespace csrbf {
namespace {

struct Subsampled {
  std::vector<Vec3> points, normals;
};

const PointCloud* Bunny() {
  static const PointCloud* cloud = [] () -> const PointCloud* {
    Result<PointCloud> r = ReadPlyFile(std::string(CSRBF_SHARED_DATA_DIR) + "/bunny.ply");
    if (!r.ok()) {
      std::fprintf(stderr, "cannot read bunny: %s\n", r.status().ToString().c_str());
      return nullptr;
    }
    return new PointCloud(std::move(r).value());
  }();
  return cloud;
}

Subsampled VoxelSubsample(const PointCloud& c, double h) {
  Vec3 lo = c.positions[0];
  for (const Vec3& p : c.positions)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]);
  struct Best {
    double d2;
    size_t i;
  };
  std::unordered_map<uint64_t, Best> voxels;
  std::vector<uint64_t> order;
  for (size_t i = 0; i < c.positions.size(); ++i) {
    uint64_t k = 0;
    Vec3 centre;
    for (int a = 0; a < 3; ++a) {
      const double q = std::floor((c.positions[i][a] - lo[a]) / h);
      k = k << 21 | static_cast<uint64_t>(q);
      centre[a] = lo[a] + (q + 0.5) * h;
    }
    const double d2 = SquaredDistance(c.positions[i], centre);
    auto [it, inserted] = voxels.emplace(k, Best{d2, i});
    if (inserted) order.push_back(k);
    else if (d2 < it->second.d2) it->second = {d2, i};
  }
  Subsampled s;
  for (uint64_t k : order) {
    s.points.push_back(c.positions[voxels[k].i]);
    s.normals.push_back(c.normals[voxels[k].i]);
  }
  return s;
}

const Subsampled& BunnyAt(size_t target) {
  static std::unordered_map<size_t, Subsampled> cache;
  auto it = cache.find(target);
  if (it != cache.end()) return it->second;
  const PointCloud& c = *Bunny();
  double lo = 1e-5, hi = 1.0;
  Subsampled s;
  for (int iter = 0; iter < 40; ++iter) {
    const double mid = std::sqrt(lo * hi);
    s = VoxelSubsample(c, mid);
    if (std::fabs(double(s.points.size()) - target) < 0.02 * target) break;
    (s.points.size() > target ? lo : hi) = mid;
  }
  return cache[target] = std::move(s);
}

QuantizationGrid CubeGrid(const std::vector<Vec3>& pts, int bits) {
  Vec3 lo = pts[0], hi = pts[0];
  for (const Vec3& p : pts)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  double e = 0;
  for (int a = 0; a < 3; ++a) e = std::max(e, hi[a] - lo[a]);
  e *= 1.0 + 1e-9;  // the max corner falls inside the last cell
  return {lo, {e, e, e}, bits};
}

double Angle(const Vec3& a, const Vec3& b) { return std::atan2(Norm(Cross(a, b)), Dot(a, b)); }

// Our encoder as the whole-file encoder will use it.
struct OursResult {
  size_t n = 0, posn_bytes = 0, norm_bytes = 0;
  double mean_deg = 0, max_deg = 0;
  Bytes posn, norm;
  std::vector<Vec3> decoded_positions;
};

OursResult EncodeOurs(const Subsampled& s, int normal_bits, NormalScheme scheme = NormalScheme::kPredicted,
                      int normal_fine = 0) {
  OursResult r;
  const QuantizationGrid g = CubeGrid(s.points, 12);
  const MergedCells m = QuantizeAndMerge(s.points, g);
  std::vector<uint32_t> order;
  r.posn = EncodePositions(PositionScheme::kSet, 12, m.cells, &order).value();
  std::vector<Vec3> nrm;
  for (uint32_t k : order) {
    r.decoded_positions.push_back(DequantizePosition(m.cells[k], g));
    Vec3 sum{};
    for (uint32_t i : m.members[k]) sum = sum + s.normals[i];
    nrm.push_back((1 / Norm(sum)) * sum);
  }
  std::vector<Vec3> dec;
  r.norm = EncodeNormals(scheme, normal_bits, r.decoded_positions, nrm, &dec, normal_fine).value();
  r.n = m.cells.size();
  r.posn_bytes = r.posn.size();
  r.norm_bytes = r.norm.size();
  for (size_t i = 0; i < nrm.size(); ++i) {
    const double a = Angle(nrm[i], dec[i]) * 180 / M_PI;
    r.mean_deg += a / nrm.size();
    r.max_deg = std::max(r.max_deg, a);
  }
  return r;
}

#ifdef CSRBF_HAVE_DRACO
std::unique_ptr<draco::PointCloud> DracoCloud(const Subsampled& s, bool normals) {
  draco::PointCloudBuilder b;
  b.Start(static_cast<uint32_t>(s.points.size()));
  const int pa = b.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  const int na = normals ? b.AddAttribute(draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32) : -1;
  for (size_t i = 0; i < s.points.size(); ++i) {
    const float p[3] = {float(s.points[i].x), float(s.points[i].y), float(s.points[i].z)};
    b.SetAttributeValueForPoint(pa, draco::PointIndex(uint32_t(i)), p);
    if (normals) {
      const float n[3] = {float(s.normals[i].x), float(s.normals[i].y), float(s.normals[i].z)};
      b.SetAttributeValueForPoint(na, draco::PointIndex(uint32_t(i)), n);
    }
  }
  return b.Finalize(false);
}

draco::EncoderBuffer DracoEncode(const draco::PointCloud& pc, int qn) {
  draco::Encoder enc;
  enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, 12);
  if (qn > 0) enc.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, qn);
  enc.SetSpeedOptions(0, 0);  // -cl 10
  draco::EncoderBuffer buf;
  if (!enc.EncodePointCloudToBuffer(pc, &buf).ok()) std::abort();
  return buf;
}

// Mean/max normal error of Draco's output, matched to the input by position.
void DracoNormalError(const Subsampled& s, const draco::EncoderBuffer& buf, double* mean, double* max) {
  draco::DecoderBuffer db;
  db.Init(buf.data(), buf.size());
  draco::Decoder dec;
  auto pc = std::move(dec.DecodePointCloudFromBuffer(&db)).value();
  const auto* pa = pc->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  const auto* na = pc->GetNamedAttribute(draco::GeometryAttribute::NORMAL);
  const QuantizationGrid g = CubeGrid(s.points, 9);  // coarse hash grid
  std::unordered_map<uint64_t, std::vector<uint32_t>> grid;
  auto key = [&](const Cell& c) { return uint64_t(c.x) << 42 | uint64_t(c.y) << 21 | c.z; };
  for (uint32_t i = 0; i < s.points.size(); ++i) grid[key(QuantizePosition(s.points[i], g))].push_back(i);
  *mean = 0;
  *max = 0;
  for (uint32_t v = 0; v < pc->num_points(); ++v) {
    float p[3], n[3];
    pa->GetMappedValue(draco::PointIndex(v), p);
    na->GetMappedValue(draco::PointIndex(v), n);
    const Vec3 pp{p[0], p[1], p[2]};
    const Cell c = QuantizePosition(pp, g);
    double best = 1e300;
    uint32_t bi = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = grid.find(key({c.x + dx, c.y + dy, c.z + dz}));
          if (it == grid.end()) continue;
          for (uint32_t i : it->second) {
            const double d = SquaredDistance(s.points[i], pp);
            if (d < best) best = d, bi = i;
          }
        }
    const double a = Angle(s.normals[bi], {n[0], n[1], n[2]}) * 180 / M_PI;
    *mean += a / pc->num_points();
    *max = std::max(*max, a);
  }
}
#endif

void PrintSizeTable() {
  if (!Bunny()) return;
  std::printf("\nBunny, voxel subsample, V = 12, bits per point (bpp). ours: POSN set + NORM predicted.\n");
  std::printf("%7s %4s | %7s %7s %7s %9s | %7s %7s %9s | %6s %6s\n", "points", "qn", "posn", "norm",
              "total", "nerr mean", "draco-p", "draco", "nerr mean", "p/gpcc", "t/drc");
  const double gpcc[3] = {26.8, 22.6, 19.8};
  int row = 0;
  for (size_t target : {1000, 4000, 10000}) {
    const Subsampled& s = BunnyAt(target);
    for (int qn : {6, 7, 8, 9, 10}) {
      const OursResult o = EncodeOurs(s, qn);
      const double n = double(o.n);
      double dp = 0, dt = 0, dmean = 0, dmax = 0;
#ifdef CSRBF_HAVE_DRACO
      dp = DracoEncode(*DracoCloud(s, false), 0).size() * 8.0 / s.points.size();
      const draco::EncoderBuffer full = DracoEncode(*DracoCloud(s, true), qn);
      dt = full.size() * 8.0 / s.points.size();
      DracoNormalError(s, full, &dmean, &dmax);
      // CSRBF_BENCH_DUMP_DIR=<dir> writes the Draco files, to time draco_decoder.
      if (const char* dir = std::getenv("CSRBF_BENCH_DUMP_DIR"); dir && qn == 8) {
        const std::string path = std::string(dir) + "/bunny-" + std::to_string(o.n) + ".drc";
        if (FILE* f = std::fopen(path.c_str(), "wb")) {
          std::fwrite(full.data(), 1, full.size(), f);
          std::fclose(f);
        }
      }
#endif
      const double tot = (o.posn_bytes + o.norm_bytes) * 8.0 / n;
      std::printf("%7zu %4d | %7.2f %7.2f %7.2f %8.3f° | %7.2f %7.2f %8.3f° | %6.3f %6.3f\n", o.n, qn,
                  o.posn_bytes * 8.0 / n, o.norm_bytes * 8.0 / n, tot, o.mean_deg, dp, dt, dmean,
                  o.posn_bytes * 8.0 / n / gpcc[row], dt > 0 ? tot / dt : 0.0);
    }
    ++row;
  }
  std::printf("(p/gpcc: our positions / G-PCC reference figure; t/drc: our total / Draco total, same qn)\n\n");
}

// ---- normals at equal or lower error ----

// The fair comparison of issue #3: for each Draco -qn, our smallest normal
// grid (bits, fine step; spec §9.4) whose mean error is at most Draco's, and
// the totals at that point. Then the mean and max error per N = 4..16.
void PrintEqualErrorTable() {
  if (!Bunny()) return;
  std::printf("Normals at equal or lower mean error than Draco (ours: smallest bits/fine with mean <= Draco's)\n");
  std::printf("%7s %4s | %4s %4s %7s %7s %7s %9s %8s | %7s %9s | %6s\n", "points", "qn", "bits", "fine", "posn",
              "norm", "total", "nerr mean", "max", "draco", "nerr mean", "t/drc");
  for (size_t target : {1000, 4000, 10000}) {
    const Subsampled& s = BunnyAt(target);
    for (int qn : {6, 7, 8, 10}) {
      double dt = 0, dmean = 0, dmax = 0;
#ifdef CSRBF_HAVE_DRACO
      const draco::EncoderBuffer full = DracoEncode(*DracoCloud(s, true), qn);
      dt = full.size() * 8.0 / s.points.size();
      DracoNormalError(s, full, &dmean, &dmax);
#else
      continue;
#endif
      OursResult o;
      int bits = qn - 2, fine = 0;
      for (; bits <= 16; ++bits) {
        for (fine = 0; fine <= kMaxNormalFine; ++fine) {
          o = EncodeOurs(s, bits, NormalScheme::kPredicted, fine);
          if (o.mean_deg <= dmean) break;
        }
        if (fine <= kMaxNormalFine) break;
      }
      const double n = double(o.n), tot = (o.posn_bytes + o.norm_bytes) * 8.0 / n;
      std::printf("%7zu %4d | %4d %4d %7.2f %7.2f %7.2f %8.3f° %7.3f° | %7.2f %8.3f° | %6.3f\n", o.n, qn, bits, fine,
                  o.posn_bytes * 8.0 / n, o.norm_bytes * 8.0 / n, tot, o.mean_deg, o.max_deg, dt, dmean,
                  dt > 0 ? tot / dt : 0.0);
    }
  }
  std::printf("\nNormal error per N (predicted, fine 0), bunny subsamples; bound = sqrt(2) / (2^N - 2)\n");
  std::printf("%4s | %9s %9s %9s | %9s %9s %9s | %9s\n", "N", "1k b/nrm", "mean", "max", "10k b/nrm", "mean", "max",
              "bound");
  for (int bits = 4; bits <= 16; ++bits) {
    const OursResult a = EncodeOurs(BunnyAt(1000), bits), b = EncodeOurs(BunnyAt(10000), bits);
    std::printf("%4d | %9.2f %8.4f° %8.4f° | %9.2f %8.4f° %8.4f° | %8.4f°\n", bits, a.norm_bytes * 8.0 / a.n,
                a.mean_deg, a.max_deg, b.norm_bytes * 8.0 / b.n, b.mean_deg, b.max_deg,
                PredictedErrorBound(bits, 0) * 180 / M_PI);
  }
  std::printf("\n");
}

// ---- throughput ----

void BM_RangeCoderBinaryEncode(benchmark::State& state) {
  std::mt19937 rng(1);
  std::vector<uint8_t> bits(1 << 20);
  for (auto& b : bits) b = rng() % 100 < 20;
  for (auto _ : state) {
    RangeEncoder enc;
    BinaryModel m[4];
    for (size_t i = 0; i < bits.size(); ++i) enc.EncodeBit(m[i & 3], bits[i]);
    benchmark::DoNotOptimize(enc.Finish());
  }
  state.SetItemsProcessed(state.iterations() * bits.size());
}
BENCHMARK(BM_RangeCoderBinaryEncode);

void BM_RangeCoderBinaryDecode(benchmark::State& state) {
  std::mt19937 rng(1);
  std::vector<uint8_t> bits(1 << 20);
  for (auto& b : bits) b = rng() % 100 < 20;
  RangeEncoder enc;
  {
    BinaryModel m[4];
    for (size_t i = 0; i < bits.size(); ++i) enc.EncodeBit(m[i & 3], bits[i]);
  }
  const Bytes coded = enc.Finish();
  for (auto _ : state) {
    RangeDecoder dec(coded, 0, "bench");
    BinaryModel m[4];
    int sum = 0;
    for (size_t i = 0; i < bits.size(); ++i) sum += dec.DecodeBit(m[i & 3]);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * bits.size());
}
BENCHMARK(BM_RangeCoderBinaryDecode);

void BM_RangeCoderSymbolDecode(benchmark::State& state) {
  const uint32_t a = static_cast<uint32_t>(state.range(0));
  std::mt19937 rng(2);
  std::geometric_distribution<uint32_t> geo(8.0 / a);
  std::vector<uint32_t> syms(1 << 18);
  for (auto& s : syms) s = std::min(geo(rng), a - 1);
  RangeEncoder enc;
  {
    FrequencyModel m(a);
    for (uint32_t s : syms) enc.EncodeSymbol(m, s);
  }
  const Bytes coded = enc.Finish();
  for (auto _ : state) {
    RangeDecoder dec(coded, 0, "bench");
    FrequencyModel m(a);
    uint32_t sum = 0;
    for (size_t i = 0; i < syms.size(); ++i) sum += dec.DecodeSymbol(m);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * syms.size());
}
BENCHMARK(BM_RangeCoderSymbolDecode)->Arg(4)->Arg(16)->Arg(256);

void BM_EncodePositionsNormals(benchmark::State& state) {
  if (!Bunny()) return state.SkipWithError("no bunny");
  const Subsampled& s = BunnyAt(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(EncodeOurs(s, 8));
  state.SetItemsProcessed(state.iterations() * s.points.size());
}
BENCHMARK(BM_EncodePositionsNormals)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_DecodePositionsNormals(benchmark::State& state) {
  if (!Bunny()) return state.SkipWithError("no bunny");
  const Subsampled& s = BunnyAt(state.range(0));
  const OursResult o = EncodeOurs(s, 8);
  const QuantizationGrid g = CubeGrid(s.points, 12);
  for (auto _ : state) {
    std::vector<Cell> cells =
        DecodePositions(PositionScheme::kSet, 12, uint32_t(o.n), o.posn, 0).value();
    std::vector<Vec3> pos(cells.size());
    for (size_t i = 0; i < cells.size(); ++i) pos[i] = DequantizePosition(cells[i], g);
    benchmark::DoNotOptimize(DecodeNormals(NormalScheme::kPredicted, 8, pos, o.norm, 0).value());
  }
  state.SetItemsProcessed(state.iterations() * o.n);
}
BENCHMARK(BM_DecodePositionsNormals)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

// Normals alone, and their neighbour rows (spec §9.4.1) alone.
void BM_DecodeNormals(benchmark::State& state) {
  if (!Bunny()) return state.SkipWithError("no bunny");
  const Subsampled& s = BunnyAt(state.range(0));
  const OursResult o = EncodeOurs(s, 8);
  for (auto _ : state) {
    benchmark::DoNotOptimize(DecodeNormals(NormalScheme::kPredicted, 8, o.decoded_positions, o.norm, 0).value());
  }
  state.SetItemsProcessed(state.iterations() * o.n);
}
BENCHMARK(BM_DecodeNormals)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

// The single grid the decoder uses, and the nested grids it falls back to.
template <std::vector<uint32_t> (*Rows)(std::span<const Vec3>, int, uint64_t*)>
void NeighbourRowsWith(benchmark::State& state) {
  if (!Bunny()) return state.SkipWithError("no bunny");
  const Subsampled& s = BunnyAt(state.range(0));
  const OursResult o = EncodeOurs(s, 8);
  for (auto _ : state) benchmark::DoNotOptimize(Rows(o.decoded_positions, 8, nullptr));
  state.SetItemsProcessed(state.iterations() * o.n);
}
void BM_NeighbourRows(benchmark::State& state) { NeighbourRowsWith<geom::NearestNeighbours>(state); }
BENCHMARK(BM_NeighbourRows)->Arg(10000)->Unit(benchmark::kMillisecond);
void BM_NeighbourRowsNested(benchmark::State& state) {
  NeighbourRowsWith<geom::NearestNeighboursNested>(state);
}
BENCHMARK(BM_NeighbourRowsNested)->Arg(10000)->Unit(benchmark::kMillisecond);

// The rows on generated sets the single grid does not fit (10,000 points,
// fixed seed): kind 0, a dense core (7 points in 8, sigma 10^-3) inside a
// unit cube of sparse points; kind 1, half the points at one position.
void BM_NeighbourRowsClustered(benchmark::State& state) {
  std::mt19937_64 rng(16);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> p(10000);
  for (size_t i = 0; i < p.size(); ++i) {
    p[i] = Vec3{u(rng), u(rng), u(rng)};
    if (state.range(0) == 0 && i % 8 != 0) p[i] = Vec3{0.5 + 1e-3 * g(rng), 0.5 + 1e-3 * g(rng), 0.5 + 1e-3 * g(rng)};
    if (state.range(0) == 1 && i % 2 != 0) p[i] = Vec3{0.5, 0.5, 0.5};
  }
  for (auto _ : state) benchmark::DoNotOptimize(geom::NearestNeighbours(p, 8, nullptr));
  state.SetItemsProcessed(state.iterations() * int64_t(p.size()));
}
BENCHMARK(BM_NeighbourRowsClustered)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Positions alone (POSN set scheme), to see their share of the decode above.
void BM_DecodePositions(benchmark::State& state) {
  if (!Bunny()) return state.SkipWithError("no bunny");
  const Subsampled& s = BunnyAt(state.range(0));
  const OursResult o = EncodeOurs(s, 8);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        DecodePositions(PositionScheme::kSet, 12, uint32_t(o.n), o.posn, 0).value());
  }
  state.SetItemsProcessed(state.iterations() * o.n);
}
BENCHMARK(BM_DecodePositions)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

#ifdef CSRBF_HAVE_DRACO
void BM_DracoDecode(benchmark::State& state) {
  if (!Bunny()) return state.SkipWithError("no bunny");
  const Subsampled& s = BunnyAt(state.range(0));
  const draco::EncoderBuffer buf = DracoEncode(*DracoCloud(s, true), 8);
  for (auto _ : state) {
    draco::DecoderBuffer db;
    db.Init(buf.data(), buf.size());
    draco::Decoder dec;
    benchmark::DoNotOptimize(dec.DecodePointCloudFromBuffer(&db).value());
  }
  state.SetItemsProcessed(state.iterations() * s.points.size());
}
BENCHMARK(BM_DracoDecode)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
#endif

}  // namespace
}  // namespace csrbf

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  // CSRBF_BENCH_NO_TABLES=1 skips the size tables (profiling the benchmarks).
  if (!std::getenv("CSRBF_BENCH_NO_TABLES")) {
    csrbf::PrintSizeTable();
    csrbf::PrintEqualErrorTable();
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
