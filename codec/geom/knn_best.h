// The k best candidates of one nearest-neighbour query under the order of
// spec §9.4.1: (d, j) ascending, d the rounded squared distance, j the index.
// Shared by the single grid and the nested grids so both give the same
// rows. Kept sorted by insertion (measured faster than rescanning for the
// worst entry and than a branch-free insertion network, at k = 8).
#ifndef CSRBF_CODEC_GEOM_KNN_BEST_H_
#define CSRBF_CODEC_GEOM_KNN_BEST_H_

#include <cstdint>
#include <limits>

#include "codec/geom/normal_neighbours.h"

namespace csrbf::geom {

class KnnBest {
 public:
  // k + 1 for the largest row length (the nested grids ask for the k + 1 best
  // of the whole set and drops the query point itself).
  static constexpr int kMaxK = 33;
  // Slots start as (+inf, kNoNeighbour): every real candidate beats them.
  KnnBest(int k, uint32_t self) : k_(k), self_(self) {
    for (int r = 0; r < k; ++r) {
      d_[r] = std::numeric_limits<double>::infinity();
      j_[r] = kNoNeighbour;
    }
  }
  // +infinity until k candidates are held.
  double Worst() const { return d_[k_ - 1]; }
  // The index of the k-th best: kNoNeighbour (above every index) until k
  // candidates are held.
  uint32_t WorstIndex() const { return j_[k_ - 1]; }
  // Takes (j, d) if it is among the k best so far; false when it is not
  // (so no (j', d) with j' > j is either) or j is the query point.
  bool Consider(uint32_t j, double d) {
    if (j == self_) return true;
    if (!Less(d, j, d_[k_ - 1], j_[k_ - 1])) return false;
    int p = k_ - 1;
    for (; p > 0 && Less(d, j, d_[p - 1], j_[p - 1]); --p) {
      d_[p] = d_[p - 1];
      j_[p] = j_[p - 1];
    }
    d_[p] = d;
    j_[p] = j;
    return true;
  }
  // Writes the k entries best first, padded with kNoNeighbour.
  void Write(uint32_t* row) const {
    for (int r = 0; r < k_; ++r) row[r] = j_[r];
  }

 private:
  // Without short-circuit: equal distances are common (positions sit on a
  // lattice), and a branch on them mispredicts.
  static bool Less(double da, uint32_t ja, double db, uint32_t jb) {
    return bool(int(da < db) | (int(da == db) & int(ja < jb)));
  }

  int k_;
  uint32_t self_;
  double d_[kMaxK];  // sorted by (d, j)
  uint32_t j_[kMaxK];
};

}  // namespace csrbf::geom

#endif  // CSRBF_CODEC_GEOM_KNN_BEST_H_
