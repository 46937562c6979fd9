set(h fit/include/csrbf)
set(ih fit/implicit/include/csrbf)
# fit/implicit: what decode-only applications need (kernels, off-surface
# rebuild, evaluation of f and grad f, PSNR). The rest of fit/ is encoder side.
csrbf_add_module(csrbf_implicit DIR fit/implicit DECODER
  HEADERS ${ih}/implicit.h ${ih}/kernel.h ${ih}/offsurface.h ${ih}/principal_curvatures.h
          ${ih}/psnr.h
  PUBLIC csrbf_format)
# Neighbour queries on point sets: the kd-tree (nanoflann, header only), the
# recommended support size, distinct and nearest points (decoder side:
# csrbf-info measures a decoded file's points with them). Not in the
# WebAssembly module.
if(NOT CSRBF_WASM)
  csrbf_add_module(csrbf_neighbours DIR fit/neighbours DECODER
    HEADERS ${h}/point_queries.h ${h}/support_size.h
    PUBLIC csrbf_format nanoflann::nanoflann)
endif()
# PLY writing, the type names and face normals (decoder side: csrbf-dec
# writes decoded points), and PLY reading without normal estimation
# (fit/ply_read, decoder side but not in the WebAssembly module, whose libc++
# has no from_chars for double: csrbf-dec reads --eval queries, csrbf-info
# the original). ReadPly's normal estimation stays in fit/io.
csrbf_add_module(csrbf_ply DIR fit/ply DECODER HEADERS ${h}/ply.h ${h}/normals.h
  PUBLIC csrbf_format)
if(NOT CSRBF_WASM)
  csrbf_add_module(csrbf_ply_read DIR fit/ply_read DECODER PUBLIC csrbf_format csrbf_ply)
endif()
csrbf_add_module(csrbf_fit_io DIR fit/io HEADERS ${h}/normalize.h
  PUBLIC csrbf_format PRIVATE csrbf_ply csrbf_ply_read csrbf_neighbours Eigen3::Eigen)
csrbf_add_module(csrbf_fit_curvature DIR fit/curvature HEADERS ${h}/curvature.h
  PUBLIC csrbf_format csrbf_implicit csrbf_neighbours Eigen3::Eigen)
csrbf_add_module(csrbf_fit_subsample DIR fit/subsample HEADERS ${h}/subsample.h
  PUBLIC csrbf_format csrbf_implicit PRIVATE csrbf_neighbours)
csrbf_add_module(csrbf_fit_solve DIR fit/solve HEADERS ${h}/csrbf_fit.h ${h}/least_squares_options.h
  PUBLIC csrbf_format Eigen3::Eigen PRIVATE csrbf_implicit csrbf_neighbours)
# Mesh extraction of the decoded zero set (decoder side).
csrbf_add_module(csrbf_mesh DIR fit/mesh DECODER HEADERS ${ih}/mesh.h
  PUBLIC csrbf_format csrbf_implicit PRIVATE csrbf_geom)
# Exact distances between a decoded surface and its input (decoder side).
csrbf_add_module(csrbf_metric DIR fit/metric DECODER HEADERS ${ih}/exact_error.h
  PUBLIC csrbf_format csrbf_implicit csrbf_mesh)
