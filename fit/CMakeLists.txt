# fit/implicit: what decode-only applications need (kernels, off-surface
# rebuild, evaluation of f and grad f, PSNR). The rest of fit/ is encoder side.
csrbf_add_module(csrbf_implicit DIR fit/implicit DECODER)
csrbf_add_module(csrbf_fit_io DIR fit/io LINK Eigen3::Eigen nanoflann::nanoflann)
csrbf_add_module(csrbf_fit_curvature DIR fit/curvature LINK Eigen3::Eigen nanoflann::nanoflann)
# The recommended support size (decoder side: csrbf-info reports it for a
# decoded file; kd-tree, nanoflann header only). Not in the WebAssembly module.
if(NOT CSRBF_WASM)
  csrbf_add_module(csrbf_support DIR fit/support DECODER LINK nanoflann::nanoflann)
endif()
csrbf_add_module(csrbf_fit_subsample DIR fit/subsample LINK Eigen3::Eigen nanoflann::nanoflann)
csrbf_add_module(csrbf_fit_solve DIR fit/solve LINK Eigen3::Eigen nanoflann::nanoflann)
# PLY reading without normal estimation, face normals, writing and the type
# names (decoder side: csrbf-dec reads --eval queries and writes decoded
# points, csrbf-info reads the original). ReadPly's normal estimation stays
# in fit/io.
csrbf_add_module(csrbf_ply DIR fit/ply DECODER)
# Mesh extraction of the decoded zero set (decoder side).
csrbf_add_module(csrbf_mesh DIR fit/mesh DECODER)
# Exact distances between a decoded surface and its input (decoder side).
csrbf_add_module(csrbf_metric DIR fit/metric DECODER)
