// A small open-addressing hash map from uint64 keys to uint32 values, for the
// mesher's sparse grid (cells, grid points, edges). Linear probing, power-of-
// two capacity, load factor <= 1/2; the all-ones key is reserved as "empty".
// About 24 bytes per entry at the worst load, far less than std::unordered_map.
#ifndef CSRBF_FIT_MESH_FLAT_HASH_H_
#define CSRBF_FIT_MESH_FLAT_HASH_H_

#include <cstdint>
#include <utility>
#include <vector>

namespace csrbf::mesh_internal {

class FlatHash {
 public:
  static constexpr uint64_t kEmpty = ~uint64_t{0};

  explicit FlatHash(size_t expected = 1024) {
    size_t cap = 16;
    while (cap < 2 * expected) cap *= 2;
    slots_.assign(cap, Slot{kEmpty, 0});
  }

  size_t size() const { return size_; }

  // Returns {value, inserted}: the stored value for `key`, inserting
  // `value_if_new` first when the key is absent. Precondition: key != kEmpty.
  std::pair<uint32_t, bool> FindOrInsert(uint64_t key, uint32_t value_if_new) {
    if (2 * (size_ + 1) > slots_.size()) Grow();
    size_t i = Index(key);
    while (true) {
      Slot& s = slots_[i];
      if (s.key == key) return {s.value, false};
      if (s.key == kEmpty) {
        s = Slot{key, value_if_new};
        ++size_;
        return {value_if_new, true};
      }
      i = (i + 1) & (slots_.size() - 1);
    }
  }

  // The value for `key`, or nullptr.
  const uint32_t* Find(uint64_t key) const {
    size_t i = Index(key);
    while (true) {
      const Slot& s = slots_[i];
      if (s.key == key) return &s.value;
      if (s.key == kEmpty) return nullptr;
      i = (i + 1) & (slots_.size() - 1);
    }
  }

 private:
  struct Slot {
    uint64_t key;
    uint32_t value;
  };

  size_t Index(uint64_t key) const {
    // splitmix64 finalizer: grid keys are highly regular.
    uint64_t z = key + 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return size_t(z) & (slots_.size() - 1);
  }

  void Grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(old.size() * 2, Slot{kEmpty, 0});
    size_ = 0;
    for (const Slot& s : old)
      if (s.key != kEmpty) FindOrInsert(s.key, s.value);
  }

  std::vector<Slot> slots_;
  size_t size_ = 0;
};

}  // namespace csrbf::mesh_internal

#endif  // CSRBF_FIT_MESH_FLAT_HASH_H_
