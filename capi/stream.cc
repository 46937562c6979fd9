// Streaming decoding in the C API (csrbf.h, "Streaming"): csrbf::StreamDecoder
// behind an opaque handle.
#include "capi/capi_internal.h"
#include "csrbf/decoder.h"

using csrbf::capi::Guarded;
using csrbf::capi::InvalidArgument;

namespace {

const char kSpent[] = "the stream has been finished; create a new one";

}  // namespace

extern "C" {

csrbf_status csrbf_stream_create(const csrbf_decode_options* options, csrbf_stream** out) {
  if (out) *out = nullptr;
  return Guarded([&] {
    if (!out) return InvalidArgument("out is NULL");
    *out = new csrbf_stream(options ? options->options : csrbf::DecodeOptions());
    return csrbf::Status::Ok();
  });
}

csrbf_status csrbf_stream_push(csrbf_stream* stream, const uint8_t* data, size_t size) {
  return Guarded([&] {
    if (!stream) return InvalidArgument("stream is NULL");
    if (!data && size > 0) return InvalidArgument("data is NULL");
    if (stream->finished) return InvalidArgument(kSpent);
    if (csrbf::Status s = stream->decoder.Push(csrbf::ByteView(data, size)); !s.ok())
      return stream->error = s;
    if (stream->decoder.done()) return csrbf::Status::Ok();
    return csrbf::Status(csrbf::ErrorCode::kNeedMoreInput, "");
  });
}

csrbf_status csrbf_stream_get_header(const csrbf_stream* stream, csrbf_header* header) {
  return Guarded([&] {
    if (!stream) return InvalidArgument("stream is NULL");
    CSRBF_RETURN_IF_ERROR(csrbf::capi::CheckSized(header, csrbf::capi::kHeaderSizeV1, "header"));
    if (stream->finished) return InvalidArgument(kSpent);
    if (!stream->error.ok()) return stream->error;
    if (!stream->decoder.has_header()) return csrbf::Status(csrbf::ErrorCode::kNeedMoreInput, "");
    const csrbf::DecodedFile& f = stream->decoder.result();
    return csrbf::capi::CopyHeader(f.header, f.format_minor, header);
  });
}

csrbf_status csrbf_stream_finish(csrbf_stream* stream, csrbf_decoded** out) {
  if (out) *out = nullptr;
  return Guarded([&] {
    if (!stream) return InvalidArgument("stream is NULL");
    if (!out) return InvalidArgument("out is NULL");
    if (stream->finished) return InvalidArgument(kSpent);
    if (csrbf::Status s = stream->decoder.Finish(); !s.ok()) return stream->error = s;
    *out = new csrbf_decoded{stream->decoder.TakeResult()};
    stream->finished = true;
    return csrbf::Status::Ok();
  });
}

void csrbf_stream_free(csrbf_stream* stream) { delete stream; }

}  // extern "C"
