// spec §10.4: the PPM model, decoding half. See ppm_model.h for the
// invariants; the encoding half is codec/coef/encode/ppm_model_encoder.cc.
#include "codec/coef/ppm_model.h"

#include <algorithm>

namespace csrbf {

PpmModel::PpmModel(uint32_t alphabet, int order, uint64_t expected_symbols)
    : alphabet_(alphabet), order_(order), stamp_(alphabet, 0) {
  // The hash table only has to hold the live contexts at load <= 1/2; its size
  // never changes what is coded.
  // At most kPpmMaxContexts (<= kPpmMaxEntries), so it fits uint32_t.
  const auto most = static_cast<uint32_t>(std::min<uint64_t>(
      kPpmMaxContexts, static_cast<uint64_t>(order + 1) * expected_symbols + 2));
  uint32_t size = 16;
  while (size < 2 * most) size <<= 1;
  slots_.assign(size, 0);
  slot_keys_.resize(size);
  slot_mask_ = size - 1;
  contexts_.reserve(most);
  entries_.reserve(most);
}

uint32_t PpmModel::Decode(RangeDecoder& dec, int cls) {
  MaybeRestart();
  ++generation_;
  excluded_count_ = 0;
  int found = -1;
  uint32_t found_entry = kNil;
  uint32_t symbol = 0;
  for (int j = order_; j >= 0; --j) {
    const uint32_t ci = Find(MakeKey(cls, j));
    Visited(j) = ci;
    if (ci == kNil) continue;
    bool any = false;
    const uint32_t sym_total = VisibleTotal(ci, &any);
    if (!any) continue;
    const uint32_t total = sym_total + contexts_[ci].distinct;
    const uint32_t v = dec.DecodeFreq(total);
    if (v >= sym_total) {
      dec.ConsumeRange(sym_total, contexts_[ci].distinct);
      ExcludeAll(ci);
      continue;
    }
    uint32_t cum = 0;
    for (uint32_t e = contexts_[ci].first; e != kNil; e = entries_[e].next) {
      if (Excluded(entries_[e].symbol)) continue;
      const uint32_t f = 2 * uint32_t{entries_[e].count} - 1;
      if (v < cum + f) {
        dec.ConsumeRange(cum, f);
        found_entry = e;
        symbol = entries_[e].symbol;
        break;
      }
      cum += f;
    }
    found = j;
    break;
  }
  if (found < 0) {
    const uint32_t rank = dec.DecodeFreq(alphabet_ - excluded_count_);
    dec.ConsumeRange(rank, 1);
    uint32_t seen = 0;
    symbol = alphabet_ - 1;
    for (uint32_t s = 0; s < alphabet_; ++s) {
      if (Excluded(s)) continue;
      if (seen++ == rank) {
        symbol = s;
        break;
      }
    }
  }
  Update(symbol, found, cls, found_entry);
  PushHistory(symbol);
  return symbol;
}

}  // namespace csrbf
