// spec §10.4: the PPM model, encoding half (the mirror of PpmModel::Decode in
// codec/coef/ppm_model.cc; invariants in ppm_model.h).
#include "codec/coef/ppm_model.h"

#include "codec/entropy/encode/range_encoder.h"

namespace csrbf {

void PpmModel::Encode(RangeEncoder& enc, int cls, uint32_t symbol) {
  MaybeRestart();
  ++generation_;
  excluded_count_ = 0;
  int found = -1;
  uint32_t found_entry = kNil;
  for (int j = order_; j >= 0; --j) {
    const uint32_t ci = Find(MakeKey(cls, j));
    Visited(j) = ci;
    if (ci == kNil) continue;
    uint32_t cum = 0, start = 0, freq = 0;
    bool any = false;
    for (uint32_t e = contexts_[ci].first; e != kNil; e = entries_[e].next) {
      if (Excluded(entries_[e].symbol)) continue;
      any = true;
      const uint32_t f = 2 * uint32_t{entries_[e].count} - 1;
      if (entries_[e].symbol == symbol) {
        start = cum;
        freq = f;
        found_entry = e;
      }
      cum += f;
    }
    if (!any) continue;
    const uint32_t total = cum + contexts_[ci].distinct;
    if (found_entry != kNil) {
      enc.EncodeRange(start, freq, total);
      found = j;
      break;
    }
    enc.EncodeRange(cum, contexts_[ci].distinct, total);
    ExcludeAll(ci);
  }
  if (found < 0) {
    // spec §10.4.1: order -1, rank among the non-excluded symbols.
    uint32_t rank = symbol;
    for (uint32_t s = 0; s < symbol; ++s) rank -= Excluded(s) ? 1 : 0;
    enc.EncodeRange(rank, 1, alphabet_ - excluded_count_);
  }
  Update(symbol, found, cls, found_entry);
  PushHistory(symbol);
}

}  // namespace csrbf
