# Container, bounded byte I/O, CRC32C, Status, Limits (spec §2-§4, §11).
csrbf_add_module(csrbf_format DIR format DECODER)
# The writing halves (container writer, HEAD serialization, ByteWriter):
# full library only, so libcsrbfcodec_dec holds no encoder.
csrbf_add_module(csrbf_format_encode DIR format/encode)
