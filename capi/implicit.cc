// The decoded implicit function in the C API (csrbf.h, "THE IMPLICIT
// FUNCTION"): csrbf::Implicit behind an opaque handle.
#include "csrbf/implicit.h"

#include "capi/capi_internal.h"

using csrbf::capi::Guarded;
using csrbf::capi::InvalidArgument;

extern "C" {

csrbf_status csrbf_implicit_create(const csrbf_decoded* decoded, csrbf_implicit** out) {
  if (out) *out = nullptr;
  return Guarded([&] {
    if (!decoded) return InvalidArgument("decoded is NULL");
    if (!out) return InvalidArgument("out is NULL");
    auto f = decoded->file.MakeImplicit();
    if (!f.ok()) return f.status();
    *out = new csrbf_implicit(std::move(f).value());
    return csrbf::Status::Ok();
  });
}

csrbf_status csrbf_implicit_evaluate(const csrbf_implicit* f, const double* points, size_t count,
                                     double* values, double* gradients) {
  return csrbf_implicit_evaluate_coverage(f, points, count, values, gradients, nullptr);
}

csrbf_status csrbf_implicit_evaluate_coverage(const csrbf_implicit* f, const double* points,
                                              size_t count, double* values, double* gradients,
                                              uint32_t* coverage) {
  return Guarded([&] {
    if (!f) return InvalidArgument("implicit is NULL");
    if (count > 0 && !points) return InvalidArgument("points is NULL");
    if (count > 0 && !values) return InvalidArgument("values is NULL");
    // Point by point from the caller's arrays: no copy, no allocation.
    for (size_t i = 0; i < count; ++i) {
      const csrbf::Vec3 x{points[3 * i], points[3 * i + 1], points[3 * i + 2]};
      uint32_t* covered = coverage ? &coverage[i] : nullptr;
      if (gradients) {
        csrbf::Vec3 g;
        values[i] = f->implicit.ValueAndGradient(x, &g, nullptr, covered);
        gradients[3 * i] = g.x;
        gradients[3 * i + 1] = g.y;
        gradients[3 * i + 2] = g.z;
      } else {
        values[i] = f->implicit.Value(x, nullptr, covered);
      }
    }
    return csrbf::Status::Ok();
  });
}

void csrbf_implicit_free(csrbf_implicit* f) { delete f; }

}  // extern "C"
