// Max "winner tree" over items 0..n-1 whose keys only decrease: a complete
// binary tree stored bottom-up (leaves at n..2n-1, node v over 2v and 2v+1),
// each inner node holding the best item of its subtree, so node 1 holds the
// best of all.
//
// Why not a heap: in the subsampler each removal lowers the keys of about a
// dozen neighbours. A decrease here climbs only while the item is the winner
// of the node above (usually zero or one level), and removing the top
// replays one leaf-to-root path of two-way comparisons; a heap re-sifts from
// the top for every stale or removed entry, which measured 3x slower.
// Keys in the nodes (no indirection, 32 bytes per item) measured no faster
// on the bunny and doubled the memory, so the nodes hold item numbers.
//
// Order: best = larger key, ties to the smaller rank (ranks distinct; the
// subsampler's rank is the input index, its items are cell-order slots), so
// Top() is the unique maximum of that total order: the same item any exact
// priority queue with this tie rule returns. Absent items carry key -1 (keys
// are > 0). Memory: 12 bytes per item. Internal to csrbf_fit_subsample.
#ifndef CSRBF_FIT_SUBSAMPLE_WINNER_TREE_H_
#define CSRBF_FIT_SUBSAMPLE_WINNER_TREE_H_

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace csrbf::subsample_internal {

class WinnerTree {
 public:
  static constexpr uint32_t kNone = ~uint32_t{0};

  // keys > 0; items with include[i] == 0 start absent. rank[i] breaks ties
  // (smaller first); `rank` must outlive the tree. n >= 1.
  WinnerTree(const std::vector<double>& keys, const std::vector<uint8_t>& include,
             const uint32_t* rank)
      : WinnerTree(keys.size(), [&](size_t i) { return include[i] ? keys[i] : kAbsentKey; },
                   rank) {}

  // The same with key_of(i) giving item i's key, negative for an absent item
  // (no temporary arrays).
  template <typename KeyOf>
  WinnerTree(size_t n, KeyOf&& key_of, const uint32_t* rank)
      : n_(n), key_(n), rank_(rank), node_(2 * n_) {
    for (size_t i = 0; i < n_; ++i) {
      const double k = key_of(i);
      key_[i] = k >= 0 ? k : kAbsentKey;
      node_[n_ + i] = static_cast<uint32_t>(i);
    }
    for (size_t v = n_; v-- > 1;) node_[v] = Best(node_[2 * v], node_[2 * v + 1]);
  }

  bool contains(uint32_t item) const { return key_[item] >= 0; }
  // A hint: item's key will be read soon.
  void Prefetch(uint32_t item) const { __builtin_prefetch(&key_[item]); }
  double key(uint32_t item) const { return key_[item]; }

  // The present item with the largest key (ties: smaller rank), or kNone.
  uint32_t Top() const {
    const uint32_t t = n_ > 1 ? node_[1] : 0;
    return key_[t] >= 0 ? t : kNone;
  }

  // Removes a present item (the top or any other).
  void Erase(uint32_t item) { Decrease(item, kAbsentKey); }

  // Precondition: contains(item), new_key <= key(item).
  void Decrease(uint32_t item, double new_key) {
    key_[item] = new_key;
    // Ancestors change only where the item was the winner.
    for (size_t v = (n_ + item) >> 1; v >= 1 && node_[v] == item; v >>= 1) {
      node_[v] = Best(node_[2 * v], node_[2 * v + 1]);
    }
  }

 private:
  static constexpr double kAbsentKey = -1.0;

  uint32_t Best(uint32_t a, uint32_t b) const {
    const double ka = key_[a], kb = key_[b];
    if (ka != kb) return ka > kb ? a : b;
    return rank_[a] < rank_[b] ? a : b;
  }

  size_t n_;
  std::vector<double> key_;
  const uint32_t* rank_;
  std::vector<uint32_t> node_;  // [1, n): inner winners; [n, 2n): leaves
};

}  // namespace csrbf::subsample_internal

#endif  // CSRBF_FIT_SUBSAMPLE_WINNER_TREE_H_
