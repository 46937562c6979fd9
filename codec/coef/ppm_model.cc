// spec §10.4: the PPM model. See ppm_model.h for the invariants.
#include "codec/coef/ppm_model.h"

#include <algorithm>

namespace csrbf {

PpmModel::PpmModel(uint32_t alphabet, int order, uint64_t expected_symbols)
    : alphabet_(alphabet), order_(order), stamp_(alphabet, 0) {
  // The hash table only has to hold the live contexts at load <= 1/2; its size
  // never changes what is coded.
  const uint64_t most = std::min<uint64_t>(kPpmMaxContexts, (order + 1) * expected_symbols + 2);
  uint32_t size = 16;
  while (size < 2 * most) size <<= 1;
  slots_.assign(size, 0);
  slot_keys_.resize(size);
  slot_mask_ = size - 1;
  contexts_.reserve(std::min<uint64_t>(kPpmMaxContexts, most));
  entries_.reserve(std::min<uint64_t>(kPpmMaxEntries, most));
}

PpmModel::Key PpmModel::MakeKey(int cls, int order) const {
  Key k;
  k.a = uint64_t(cls) | uint64_t(order) << 1;
  for (int i = 0; i < order && i < 4; ++i) k.a |= uint64_t(history_[i]) << (5 + 12 * i);
  for (int i = 4; i < order; ++i) k.b |= uint64_t(history_[i]) << (12 * (i - 4));
  return k;
}

static uint32_t HashKey(uint64_t a, uint64_t b) {
  uint64_t h = (a ^ (b * 0x9E3779B97F4A7C15ull)) * 0xBF58476D1CE4E5B9ull;
  h ^= h >> 31;
  return uint32_t(h) ^ uint32_t(h >> 32);
}

uint32_t PpmModel::Find(const Key& key) const {
  for (uint32_t i = HashKey(key.a, key.b) & slot_mask_;; i = (i + 1) & slot_mask_) {
    if (slots_[i] == 0) return kNil;
    if (slot_keys_[i] == key) return slots_[i] - 1;
  }
}

uint32_t PpmModel::FindOrCreate(const Key& key) {
  uint32_t i = HashKey(key.a, key.b) & slot_mask_;
  for (; slots_[i] != 0; i = (i + 1) & slot_mask_) {
    if (slot_keys_[i] == key) return slots_[i] - 1;
  }
  contexts_.push_back(Context{});
  slots_[i] = uint32_t(contexts_.size());
  slot_keys_[i] = key;
  return uint32_t(contexts_.size() - 1);
}

// spec §10.4.3: the restart rule.
void PpmModel::MaybeRestart() {
  const uint32_t need = uint32_t(order_) + 1;
  if (contexts_.size() + need <= kPpmMaxContexts && entries_.size() + need <= kPpmMaxEntries) {
    return;
  }
  contexts_.clear();
  entries_.clear();
  std::fill(slots_.begin(), slots_.end(), 0);
  ++restarts_;
}

uint32_t PpmModel::VisibleTotal(uint32_t ci, bool* any) const {
  uint32_t sum = 0;
  *any = false;
  for (uint32_t e = contexts_[ci].first; e != kNil; e = entries_[e].next) {
    if (Excluded(entries_[e].symbol)) continue;
    *any = true;
    sum += 2 * uint32_t{entries_[e].count} - 1;
  }
  return sum;
}

void PpmModel::ExcludeAll(uint32_t ci) {
  for (uint32_t e = contexts_[ci].first; e != kNil; e = entries_[e].next) {
    if (!Excluded(entries_[e].symbol)) {
      stamp_[entries_[e].symbol] = generation_;
      ++excluded_count_;
    }
  }
}

void PpmModel::Update(uint32_t symbol, int found_order, int cls, uint32_t found_entry) {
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
    bump_total(visited_[found_order]);
  }
  for (int j = found_order + 1; j <= order_; ++j) {
    const uint32_t ci = visited_[j] != kNil ? visited_[j] : FindOrCreate(MakeKey(cls, j));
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

void PpmModel::PushHistory(uint32_t symbol) {
  for (int i = kPpmMaxOrder - 1; i > 0; --i) history_[i] = history_[i - 1];
  history_[0] = uint16_t(symbol);
}

void PpmModel::Encode(RangeEncoder& enc, int cls, uint32_t symbol) {
  MaybeRestart();
  ++generation_;
  excluded_count_ = 0;
  int found = -1;
  uint32_t found_entry = kNil;
  for (int j = order_; j >= 0; --j) {
    const uint32_t ci = Find(MakeKey(cls, j));
    visited_[j] = ci;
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

uint32_t PpmModel::Decode(RangeDecoder& dec, int cls) {
  MaybeRestart();
  ++generation_;
  excluded_count_ = 0;
  int found = -1;
  uint32_t found_entry = kNil;
  uint32_t symbol = 0;
  for (int j = order_; j >= 0; --j) {
    const uint32_t ci = Find(MakeKey(cls, j));
    visited_[j] = ci;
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
