// Fuzz target: the container reader (spec §2-§4). Invariant: splitting the
// input at points chosen by the input's last byte gives the same events and
// the same outcome (a reader fed in pieces keeps reading after DONE, so that
// trailing data fails there too).
#include <string>

#include "csrbf/container.h"
#include "fuzz/fuzz_util.h"

namespace {

std::string Read(csrbf::ByteView data, size_t step) {
  csrbf::Limits limits;
  limits.max_chunk_payload = 1 << 20;
  csrbf::ContainerReader r(limits);
  std::string log;
  size_t pos = 0;
  for (;;) {
    if (pos < data.size()) {
      size_t n = std::min(step, data.size() - pos);
      r.Push(data.subspan(pos, n));
      pos += n;
    } else {
      r.Close();
    }
    for (;;) {
      auto e = r.Next();
      if (!e.ok()) return log + "E" + std::to_string(int(e.status().code()));
      if (*e == csrbf::ContainerEvent::kNeedMoreInput) break;
      if (*e == csrbf::ContainerEvent::kDone) {
        // DONE seen; bytes still to come must turn into "trailing data".
        if (pos >= data.size()) return log + "D";
        break;
      }
      log += csrbf::TagName(r.chunk().tag) + std::to_string(r.chunk().payload.size()) + ";";
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  csrbf::ByteView all(data, size);
  const size_t step = size ? 1 + data[size - 1] % 61 : 1;
  if (Read(all, all.size() + 1) != Read(all, step)) csrbf::fuzz::Violated();
  (void)csrbf::ListChunks(all);
  return 0;
}
