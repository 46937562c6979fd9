// The name of a chunk's stream in the JSON reports (`csrbf-info --json`
// "streams", and the WebAssembly module's info object, wasm/decoder_session.cc).
#ifndef CSRBF_TOOLS_STREAM_KEY_H_
#define CSRBF_TOOLS_STREAM_KEY_H_

#include "csrbf/container.h"

namespace csrbf::tools {

// "header", "positions", "normals", "halvings", "coefficients", "meta", or
// nullptr for a chunk that is not reported (DONE, unknown optional chunks).
inline const char* StreamKey(ChunkTag t) {
  if (t == kTagPositions) return "positions";
  if (t == kTagNormals) return "normals";
  if (t == kTagHalvings) return "halvings";
  if (t == kTagCoefficients) return "coefficients";
  if (t == kTagHead) return "header";
  if (t == kTagMeta) return "meta";
  return nullptr;
}

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_STREAM_KEY_H_
