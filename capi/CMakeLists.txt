# The C API (capi/include/csrbf.h). Its decoding half is a decoder module, so
# libcsrbfcodec_dec has it too; the encoding half (capi/encode) is in the full
# library only.
csrbf_add_module(csrbf_capi DIR capi DECODER HEADERS capi/include/csrbf.h
  PUBLIC csrbf_format csrbf_implicit csrbf_mesh csrbf_decode)
csrbf_add_module(csrbf_capi_encode DIR capi/encode
  PUBLIC csrbf_encode PRIVATE csrbf_capi csrbf_format csrbf_coef)
# capi/version.cc checks the header's version macros against project(VERSION).
target_compile_definitions(csrbf_capi PRIVATE CSRBF_PROJECT_VERSION="${PROJECT_VERSION}")
