# fit/implicit: what decode-only applications need (kernels, off-surface
# rebuild, evaluation of f and grad f, PSNR). The rest of fit/ is encoder side.
csrbf_add_module(csrbf_implicit DIR fit/implicit DECODER)
csrbf_add_module(csrbf_fit_io DIR fit/io LINK Eigen3::Eigen nanoflann::nanoflann)
csrbf_add_module(csrbf_fit_curvature DIR fit/curvature LINK Eigen3::Eigen nanoflann::nanoflann)
csrbf_add_module(csrbf_fit_subsample DIR fit/subsample LINK Eigen3::Eigen nanoflann::nanoflann)
csrbf_add_module(csrbf_fit_solve DIR fit/solve LINK Eigen3::Eigen nanoflann::nanoflann)
# PLY writing and the PLY type names (decoder side: csrbf-dec writes decoded
# points; reading, with its normal estimation, stays in fit/io).
csrbf_add_module(csrbf_ply DIR fit/ply DECODER)
# Mesh extraction of the decoded zero set (decoder side).
csrbf_add_module(csrbf_mesh DIR fit/mesh DECODER)
# Exact distances between a decoded surface and its input (decoder side).
csrbf_add_module(csrbf_metric DIR fit/metric DECODER)
