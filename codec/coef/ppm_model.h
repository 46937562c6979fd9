// Order-k PPM symbol model over the range coder (spec §10.4).
//
// READ ME FIRST: what encoder and decoder do identically.
// - Alphabet: symbols 0..A-1, A <= 4096 (12 bits, so that a context of up to
//   8 symbols packs into a 128-bit key with its order and class).
// - History: the last k symbols coded in this stream, most recent first,
//   initially all 0. Each symbol also has a class c in {0, 1} (surface or
//   off-surface center) that is part of every context, so order 0 is "the
//   class", and order j is (class, h_1..h_j).
// - Coding symbol s: for j = k down to 0, look up context j. A context that
//   does not exist, or whose symbols are all excluded, is skipped silently.
//   Otherwise code s with frequency 2c(s) - 1 (PPMD, Howard 1993) among the
//   non-excluded symbols, in list order, or the escape with frequency q (the
//   number of distinct symbols in the context, excluded or not) after them;
//   on escape every symbol of the context becomes excluded (exclusion). After
//   order 0, order -1 codes s uniformly among the non-excluded symbols of the
//   alphabet (its rank among them, total A - #excluded).
// - Update exclusion: the context where s was found gets c(s) += 1; every
//   context of higher order gets s appended with count 1 (created if absent).
//   Lower orders are not touched. A context whose count total exceeds
//   kPpmMaxTotal halves every count, c = (c + 1) >> 1 (counts stay >= 1).
//   Totals therefore stay <= 2 * (kPpmMaxTotal + 1) + 4096 < 2^16, the range
//   coder's limit.
// - Memory (spec §10.4.3): at most kPpmMaxContexts contexts and
//   kPpmMaxEntries (context, symbol) entries. Before each symbol, if either
//   pool has fewer than k + 1 free slots, the model restarts: every context is
//   dropped (the history is kept). This is the whole restart rule; it depends
//   only on counts both sides share, so memory is bounded and coding is
//   deterministic. Integer arithmetic only.
#ifndef CSRBF_CODEC_COEF_PPM_MODEL_H_
#define CSRBF_CODEC_COEF_PPM_MODEL_H_

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "codec/entropy/range_decoder.h"

namespace csrbf {

inline constexpr int kPpmMaxOrder = 8;
inline constexpr uint32_t kPpmMaxAlphabet = 4096;
inline constexpr uint32_t kPpmMaxContexts = 1u << 16;
inline constexpr uint32_t kPpmMaxEntries = 1u << 18;
inline constexpr uint32_t kPpmMaxTotal = 1u << 12;

class PpmModel {
 public:
  // Preconditions (checked by callers): 1 <= alphabet <= kPpmMaxAlphabet,
  // 0 <= order <= kPpmMaxOrder. `expected_symbols` only sizes the hash table.
  PpmModel(uint32_t alphabet, int order, uint64_t expected_symbols);

  void Encode(RangeEncoder& enc, int cls, uint32_t symbol);
  // Always returns a symbol < alphabet (garbage if the stream is corrupt;
  // the caller checks the decoder's status at its check points).
  uint32_t Decode(RangeDecoder& dec, int cls);

  // Number of restarts so far (for tests and statistics).
  uint64_t restarts() const { return restarts_; }

 private:
  static constexpr uint32_t kNil = ~0u;
  struct Entry {
    uint16_t symbol;
    uint16_t count;
    uint32_t next;
  };
  struct Context {
    uint32_t first = kNil, last = kNil;
    uint32_t total = 0;     // sum of counts
    uint32_t distinct = 0;  // q
  };
  struct Key {
    uint64_t a = 0, b = 0;
    bool operator==(const Key&) const = default;
  };

  Key MakeKey(int cls, int order) const;
  uint32_t Find(const Key& key) const;     // context index or kNil
  uint32_t FindOrCreate(const Key& key);
  void MaybeRestart();
  // Frequencies of context `ci` under the current exclusions: sum over
  // non-excluded symbols of 2c - 1, and whether any symbol is non-excluded.
  uint32_t VisibleTotal(uint32_t ci, bool* any) const;
  void ExcludeAll(uint32_t ci);
  void Update(uint32_t symbol, int found_order, int cls, uint32_t found_entry);
  void PushHistory(uint32_t symbol);
  bool Excluded(uint32_t s) const { return stamp_[s] == generation_; }
  // The context visited at `order` while coding the current symbol.
  uint32_t& Visited(int order) {
    return visited_[static_cast<size_t>(order)];  // 0 <= order <= order_: not negative
  }

  uint32_t alphabet_;
  int order_;
  std::array<uint16_t, kPpmMaxOrder> history_{};
  std::vector<Context> contexts_;
  std::vector<Entry> entries_;
  std::vector<Key> slot_keys_;
  std::vector<uint32_t> slots_;  // context index + 1, 0 = empty
  uint32_t slot_mask_ = 0;
  std::vector<uint32_t> stamp_;  // stamp_[s] == generation_ <=> s excluded
  uint32_t generation_ = 0;
  uint32_t excluded_count_ = 0;
  uint64_t restarts_ = 0;
  // Contexts visited while coding the current symbol, by order (kNil if absent).
  std::array<uint32_t, kPpmMaxOrder + 1> visited_{};
};

// The model's bookkeeping, shared by Encode (codec/coef/encode/
// ppm_model_encoder.cc) and Decode (ppm_model.cc) and inline so that both
// halves keep it on their hot path.

inline PpmModel::Key PpmModel::MakeKey(int cls, int order) const {
  Key k;
  k.a = uint64_t(cls) | uint64_t(order) << 1;
  const auto n = static_cast<size_t>(order);  // 0 <= order <= order_: not negative
  for (size_t i = 0; i < n && i < 4; ++i) k.a |= uint64_t(history_[i]) << (5 + 12 * i);
  for (size_t i = 4; i < n; ++i) k.b |= uint64_t(history_[i]) << (12 * (i - 4));
  return k;
}

inline uint32_t PpmHashKey(uint64_t a, uint64_t b) {
  uint64_t h = (a ^ (b * 0x9E3779B97F4A7C15ull)) * 0xBF58476D1CE4E5B9ull;
  h ^= h >> 31;
  return uint32_t(h) ^ uint32_t(h >> 32);
}

inline uint32_t PpmModel::Find(const Key& key) const {
  for (uint32_t i = PpmHashKey(key.a, key.b) & slot_mask_;; i = (i + 1) & slot_mask_) {
    if (slots_[i] == 0) return kNil;
    if (slot_keys_[i] == key) return slots_[i] - 1;
  }
}

inline uint32_t PpmModel::FindOrCreate(const Key& key) {
  uint32_t i = PpmHashKey(key.a, key.b) & slot_mask_;
  for (; slots_[i] != 0; i = (i + 1) & slot_mask_) {
    if (slot_keys_[i] == key) return slots_[i] - 1;
  }
  contexts_.push_back(Context{});
  slots_[i] = uint32_t(contexts_.size());
  slot_keys_[i] = key;
  return uint32_t(contexts_.size() - 1);
}

// spec §10.4.3: the restart rule.
inline void PpmModel::MaybeRestart() {
  const uint32_t need = uint32_t(order_) + 1;
  if (contexts_.size() + need <= kPpmMaxContexts && entries_.size() + need <= kPpmMaxEntries) {
    return;
  }
  contexts_.clear();
  entries_.clear();
  std::fill(slots_.begin(), slots_.end(), 0);
  ++restarts_;
}

inline uint32_t PpmModel::VisibleTotal(uint32_t ci, bool* any) const {
  uint32_t sum = 0;
  *any = false;
  for (uint32_t e = contexts_[ci].first; e != kNil; e = entries_[e].next) {
    if (Excluded(entries_[e].symbol)) continue;
    *any = true;
    sum += 2 * uint32_t{entries_[e].count} - 1;
  }
  return sum;
}

inline void PpmModel::ExcludeAll(uint32_t ci) {
  for (uint32_t e = contexts_[ci].first; e != kNil; e = entries_[e].next) {
    if (!Excluded(entries_[e].symbol)) {
      stamp_[entries_[e].symbol] = generation_;
      ++excluded_count_;
    }
  }
}

inline void PpmModel::Update(uint32_t symbol, int found_order, int cls, uint32_t found_entry) {
  auto bump_total = [this](uint32_t ci) {
    Context& c = contexts_[ci];
    if (++c.total <= kPpmMaxTotal) return;
    c.total = 0;
    for (uint32_t e = c.first; e != kNil; e = entries_[e].next) {
      entries_[e].count = uint16_t((entries_[e].count + 1) >> 1);
      c.total += entries_[e].count;
    }
  };
  if (found_order >= 0) {
    ++entries_[found_entry].count;
    bump_total(Visited(found_order));
  }
  for (int j = found_order + 1; j <= order_; ++j) {
    const uint32_t ci = Visited(j) != kNil ? Visited(j) : FindOrCreate(MakeKey(cls, j));
    entries_.push_back(Entry{uint16_t(symbol), 1, kNil});
    const uint32_t ei = uint32_t(entries_.size() - 1);
    Context& c = contexts_[ci];
    if (c.last == kNil) {
      c.first = ei;
    } else {
      entries_[c.last].next = ei;
    }
    c.last = ei;
    ++c.distinct;
    bump_total(ci);
  }
}

inline void PpmModel::PushHistory(uint32_t symbol) {
  for (size_t i = history_.size() - 1; i > 0; --i) history_[i] = history_[i - 1];
  history_[0] = uint16_t(symbol);
}

}  // namespace csrbf

#endif  // CSRBF_CODEC_COEF_PPM_MODEL_H_
