// Indexed binary max-heap over items 0..n-1 with keys that only decrease.
//
// Invariant: heap_[0] is the item with the largest key; among equal keys the
// smaller item id wins, so the pop sequence is a pure function of the keys
// (the nesting guarantee of subsample.h rests on this). pos_[i] is i's slot in
// heap_, or kAbsent once popped or erased. Decrease and erase are O(log n).
#ifndef CSRBF_FIT_SUBSAMPLE_INDEXED_MAX_HEAP_H_
#define CSRBF_FIT_SUBSAMPLE_INDEXED_MAX_HEAP_H_

#include <cstdint>
#include <vector>

namespace csrbf::subsample_internal {

class IndexedMaxHeap {
 public:
  static constexpr uint32_t kAbsent = ~uint32_t{0};

  // Heapifies `keys`; items with include[i] == false start absent.
  IndexedMaxHeap(std::vector<double> keys, const std::vector<bool>& include)
      : key_(std::move(keys)), pos_(key_.size(), kAbsent) {
    heap_.reserve(key_.size());
    for (uint32_t i = 0; i < key_.size(); ++i) {
      if (include[i]) {
        pos_[i] = static_cast<uint32_t>(heap_.size());
        heap_.push_back(i);
      }
    }
    for (size_t s = heap_.size() / 2; s-- > 0;) SiftDown(static_cast<uint32_t>(s));
  }

  bool empty() const { return heap_.empty(); }
  size_t size() const { return heap_.size(); }
  bool contains(uint32_t item) const { return pos_[item] != kAbsent; }
  uint32_t top() const { return heap_[0]; }
  double key(uint32_t item) const { return key_[item]; }

  void Pop() { Erase(heap_[0]); }

  void Erase(uint32_t item) {
    const uint32_t slot = pos_[item];
    const uint32_t last = heap_.back();
    heap_.pop_back();
    pos_[item] = kAbsent;
    if (last == item) return;
    heap_[slot] = last;
    pos_[last] = slot;
    // The moved item may belong above or below its new slot.
    SiftUp(slot);
    SiftDown(pos_[last]);
  }

  // Precondition: contains(item), new_key <= key(item).
  void Decrease(uint32_t item, double new_key) {
    key_[item] = new_key;
    SiftDown(pos_[item]);
  }

 private:
  bool Above(uint32_t a, uint32_t b) const {
    return key_[a] > key_[b] || (key_[a] == key_[b] && a < b);
  }
  void SiftDown(uint32_t slot) {
    const uint32_t n = static_cast<uint32_t>(heap_.size());
    const uint32_t item = heap_[slot];
    for (;;) {
      uint32_t child = 2 * slot + 1;
      if (child >= n) break;
      if (child + 1 < n && Above(heap_[child + 1], heap_[child])) ++child;
      if (!Above(heap_[child], item)) break;
      heap_[slot] = heap_[child];
      pos_[heap_[slot]] = slot;
      slot = child;
    }
    heap_[slot] = item;
    pos_[item] = slot;
  }
  void SiftUp(uint32_t slot) {
    const uint32_t item = heap_[slot];
    while (slot > 0) {
      const uint32_t parent = (slot - 1) / 2;
      if (!Above(item, heap_[parent])) break;
      heap_[slot] = heap_[parent];
      pos_[heap_[slot]] = slot;
      slot = parent;
    }
    heap_[slot] = item;
    pos_[item] = slot;
  }

  std::vector<double> key_;
  std::vector<uint32_t> pos_;
  std::vector<uint32_t> heap_;
};

}  // namespace csrbf::subsample_internal

#endif  // CSRBF_FIT_SUBSAMPLE_INDEXED_MAX_HEAP_H_
