# Container, bounded byte I/O, CRC32C, Status, Limits (spec §2-§4, §11).
set(h format/include/csrbf)
csrbf_add_module(csrbf_format DIR format DECODER
  HEADERS ${h}/bytes.h ${h}/container.h ${h}/crc32c.h ${h}/header.h ${h}/limits.h ${h}/status.h
          ${h}/vec3.h)
# The writing halves (container writer, HEAD serialization, ByteWriter):
# full library only, so libcsrbfcodec_dec holds no encoder.
csrbf_add_module(csrbf_format_encode DIR format/encode PRIVATE csrbf_format)
