# Entropy coding (spec §6-§10). One object library per folder so that each can
# be built and tested on its own; the top level combines them.
set(h codec/include/csrbf)
csrbf_add_module(csrbf_entropy DIR codec/entropy DECODER PUBLIC csrbf_format)
csrbf_add_module(csrbf_geom DIR codec/geom DECODER
  HEADERS ${h}/normal_coder.h ${h}/offsurface_coder.h ${h}/position_coder.h
  PUBLIC csrbf_format csrbf_entropy)
csrbf_add_module(csrbf_coef DIR codec/coef DECODER HEADERS ${h}/coefficient_coder.h ${h}/coding_options.h
  PUBLIC csrbf_format csrbf_entropy PRIVATE csrbf_implicit PkgConfig::ZSTD)
# The encoding halves of the coders (codec/*/encode/): full library only, so
# libcsrbfcodec_dec holds no encoder (scripts/check-dec-symbols.sh).
csrbf_add_module(csrbf_entropy_encode DIR codec/entropy/encode PUBLIC csrbf_format csrbf_entropy)
csrbf_add_module(csrbf_geom_encode DIR codec/geom/encode
  PUBLIC csrbf_geom csrbf_entropy_encode PRIVATE csrbf_format)
csrbf_add_module(csrbf_coef_encode DIR codec/coef/encode
  PUBLIC csrbf_format csrbf_coef PRIVATE csrbf_entropy_encode PkgConfig::ZSTD)
# Whole-file decoder (decoder-only library) and encoder (needs fit/).
csrbf_add_module(csrbf_decode DIR codec/decode DECODER HEADERS ${h}/decoder.h ${h}/dump.h
  PUBLIC csrbf_format csrbf_implicit PRIVATE csrbf_geom csrbf_coef)
csrbf_add_module(csrbf_encode DIR codec/encode HEADERS ${h}/encoder.h
  PUBLIC csrbf_format csrbf_coef csrbf_fit_curvature csrbf_fit_io csrbf_fit_solve
         csrbf_fit_subsample csrbf_metric
  PRIVATE csrbf_implicit csrbf_geom csrbf_decode csrbf_neighbours Eigen3::Eigen)
