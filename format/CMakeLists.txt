# Container, bounded byte I/O, CRC32C, Status, Limits (spec §2-§4, §11).
csrbf_add_module(csrbf_format DIR format DECODER)
