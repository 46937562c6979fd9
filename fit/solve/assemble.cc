#include "fit/solve/assemble.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "csrbf/kernel.h"
#include "format/cell_grid.h"
#include "format/parallel_blocks.h"

namespace csrbf {

namespace {

// Pairs within sigma from a uniform grid, each column built independently
// (so columns can be split across threads with identical results). Column j
// holds the rows i >= j when lower_only, else every row; inner indices sorted.
// The value of (i, j) is computed from c_i - c_j and that of (j, i) from
// c_j - c_i: the squared lengths are bit-identical, so Phi is exactly symmetric.
Status AssembleColumns(std::span<const Vec3> centers, Kernel kernel, double sigma,
                       bool lower_only, int threads, CsrbfMatrix* out,
                       std::span<const uint32_t> names) {
  const size_t m = centers.size();
  const Box box = BoundingBox(centers);
  // Cell edge >= sigma so the 27 cells around a center hold all its
  // neighbours; grown when the box would need too many cells.
  const CellGrid grid(centers, CellGrid::SupportCell(sigma, box.lo, box.hi, m),
                      std::max<uint64_t>(4 * m, 4096));
  const std::span<const uint32_t> order = grid.order();
  // Positions in cell order: the inner loop reads contiguous memory.
  std::vector<Vec3> sorted(m);
  for (size_t k = 0; k < m; ++k) sorted[k] = centers[order[k]];

  const double s2 = sigma * sigma;
  // Two centers r = |c_i - c_j| / sigma apart give Phi a pivot of about
  // 10 r^2 (Wendland C2: phi(r) = 1 - 10 r^2 + O(r^3)); r < 1e-7 is the
  // 1e-13 pivot LDL^T refuses, and CG would return cancelling coefficients
  // of 1 / r^2 that float32 cannot carry. Refused on every path.
  const double near2 = s2 * kNearCenterRatio * kNearCenterRatio;
  const double diag = KernelValue(kernel, 0.0);
  struct Part {
    std::vector<int> count;  // entries per column of this part
    std::vector<int> inner;  // parts 1.. only: part 0 writes into *out
    std::vector<double> values;
    size_t size = 0;
    size_t dup_i = 0, dup_j = 0;
    bool dup = false, dup_exact = false;
  };
  const size_t blocks = SolveBlockCount(m);
  const int t = EffectiveThreads(threads, m);
  std::vector<Part> parts(static_cast<size_t>(t));
  const size_t per_column = lower_only ? 48 : 96;
  // Part 0 (all of it on one thread) is built in the matrix's own storage:
  // a copy of tens of MB, and the page faults of a second buffer, saved.
  out->resize(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
  const size_t cols0 = std::min(m, blocks / static_cast<size_t>(t) * kSolveBlockRows);
  out->resizeNonZeros(static_cast<Eigen::Index>(std::max<size_t>(cols0 * per_column, 1)));
  // Part k is the k-th contiguous run of columns.
  ParallelBlocks(blocks, t, [&](size_t k, size_t b0, size_t b1) {
    Part& part = parts[k];
    const size_t j0 = b0 * kSolveBlockRows, j1 = std::min(m, b1 * kSolveBlockRows);
    if (j1 <= j0) return;
    part.count.assign(j1 - j0, 0);
    int* inner = nullptr;
    double* values = nullptr;
    size_t cap = 0;
    auto grow = [&](size_t need) {
      cap = std::max(need, cap + cap / 2 + 1024);
      if (k == 0) {
        out->resizeNonZeros(static_cast<Eigen::Index>(cap));  // keeps [0, size)
        inner = out->innerIndexPtr();
        values = out->valuePtr();
      } else {
        part.inner.resize(cap);
        part.values.resize(cap);
        inner = part.inner.data();
        values = part.values.data();
      }
    };
    if (k == 0) {
      cap = static_cast<size_t>(out->data().allocatedSize());
      inner = out->innerIndexPtr();
      values = out->valuePtr();
    } else {
      grow((j1 - j0) * per_column);
    }
    std::vector<std::pair<int, double>> col;
    for (size_t j = j0; j < j1; ++j) {
      const Vec3& cj = centers[j];
      const int64_t x = grid.Coord(cj.x, 0), y = grid.Coord(cj.y, 1), z = grid.Coord(cj.z, 2);
      col.clear();
      col.emplace_back(static_cast<int>(j), diag);
      for (int64_t zz = z - 1; zz <= z + 1; ++zz) {
        for (int64_t yy = y - 1; yy <= y + 1; ++yy) {
          uint32_t b = 0, e = 0;
          grid.Row(x - 1, x + 1, yy, zz, &b, &e);
          for (uint32_t q = b; q < e; ++q) {
            const uint32_t i = order[q];
            if (i == j || (lower_only && i < j)) continue;
            const Vec3 d = sorted[q] - cj;
            const double d2 = Dot(d, d);
            if (!(d2 < s2)) continue;
            if (d2 < near2) {  // coincident, or so near that Phi is singular
              part.dup = true;
              part.dup_exact = d2 == 0.0;
              part.dup_i = i;
              part.dup_j = j;
              return;
            }
            col.emplace_back(static_cast<int>(i), KernelValue(kernel, std::sqrt(d2) / sigma));
          }
        }
      }
      std::sort(col.begin(), col.end());
      if (part.size + col.size() > cap) grow(part.size + col.size());
      for (const auto& [i, v] : col) {
        inner[part.size] = i;
        values[part.size] = v;
        ++part.size;
      }
      part.count[j - j0] = static_cast<int>(col.size());
    }
  });
  for (const Part& part : parts) {
    if (!part.dup) continue;  // the first part with a duplicate: lowest column
    const size_t a = names.empty() ? part.dup_i : names[part.dup_i];
    const size_t b = names.empty() ? part.dup_j : names[part.dup_j];
    const std::string pair = std::to_string(std::min(a, b)) + " and " + std::to_string(std::max(a, b));
    if (part.dup_exact) {
      return Status(ErrorCode::kInvalidArgument,
                    "centers " + pair + " coincide (deduplicate the points before fitting)");
    }
    return Status(ErrorCode::kNumericalFailure,
                  "centers " + pair + " are less than 1e-7 sigma apart: Phi is numerically "
                  "singular (near-coincident centers, or delta far below the point spacing)");
  }
  size_t total = 0;
  for (const Part& part : parts) total += part.size;
  if (total > static_cast<size_t>(std::numeric_limits<int>::max())) {
    return Status(ErrorCode::kLimitExceeded, "CSRBF matrix has too many nonzeros");
  }
  out->resizeNonZeros(static_cast<Eigen::Index>(total));  // part 0 stays in place
  int* outer = out->outerIndexPtr();
  outer[0] = 0;
  size_t j = 0, at = 0;
  for (size_t k = 0; k < parts.size(); ++k) {
    const Part& part = parts[k];
    for (int c : part.count) {
      outer[j + 1] = outer[j] + c;
      ++j;
    }
    if (k > 0) {
      std::copy(part.inner.begin(), part.inner.begin() + static_cast<std::ptrdiff_t>(part.size),
                out->innerIndexPtr() + at);
      std::copy(part.values.begin(), part.values.begin() + static_cast<std::ptrdiff_t>(part.size),
                out->valuePtr() + at);
    }
    at += part.size;
  }
  return Status::Ok();
}

}  // namespace

Status AssembleCsrbfMatrix(std::span<const Vec3> centers, Kernel kernel, double sigma,
                           bool lower_only, CsrbfMatrix* out, std::span<const uint32_t> names,
                           int threads) {
  return AssembleColumns(centers, kernel, sigma, lower_only, threads, out, names);
}

}  // namespace csrbf
