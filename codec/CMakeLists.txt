# Entropy coding (spec §6-§10). One object library per folder so that each can
# be built and tested on its own; the top level combines them.
csrbf_add_module(csrbf_entropy DIR codec/entropy DECODER)
csrbf_add_module(csrbf_geom DIR codec/geom DECODER)
csrbf_add_module(csrbf_coef DIR codec/coef DECODER LINK PkgConfig::ZSTD)
# The encoding halves of the coders (codec/*/encode/): full library only, so
# libcsrbfcodec_dec holds no encoder (scripts/check-dec-symbols.sh).
csrbf_add_module(csrbf_entropy_encode DIR codec/entropy/encode)
csrbf_add_module(csrbf_geom_encode DIR codec/geom/encode)
csrbf_add_module(csrbf_coef_encode DIR codec/coef/encode LINK PkgConfig::ZSTD)
# Whole-file decoder (decoder-only library) and encoder (needs fit/).
csrbf_add_module(csrbf_decode DIR codec/decode DECODER)
csrbf_add_module(csrbf_encode DIR codec/encode LINK Eigen3::Eigen nanoflann::nanoflann)
