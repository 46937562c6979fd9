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

#include <array>
#include <cstdint>
#include <vector>

#include "codec/entropy/range_coder.h"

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

}  // namespace csrbf

#endif  // CSRBF_CODEC_COEF_PPM_MODEL_H_
