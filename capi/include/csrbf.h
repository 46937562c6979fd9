/*
 * csrbf.h: the C API of libcsrbfcodec (C99; a stable ABI for applications in
 * other languages and the base for bindings).
 *
 * A .csrbf file stores a compactly supported RBF implicit surface
 * f(x) = sum_j lambda_j phi(|x - c_j| / sigma) fitted to a point set
 * (Kitago & Gopi 2006); the bitstream is spec/csrbf.md. This API encodes a
 * point set into a file, decodes a file (whole or pushed in pieces), evaluates
 * the decoded f and its gradient, and extracts a triangle mesh of f = 0.
 *
 * LIBRARIES
 *   libcsrbfcodec (static and shared) holds every function declared here.
 *   libcsrbfcodec_dec, the decoder-only library, holds all but the ENCODING
 *   section (csrbf_encode_options_*, csrbf_encode, csrbf_free): a program
 *   that calls those and links only libcsrbfcodec_dec fails to link.
 *   The libraries are C++: a program linking a static one links it with the
 *   C++ runtime (in CMake: enable the CXX language; with pkg-config: use
 *   --static, or link the shared library).
 *
 * STATUSES
 *   Every function that can fail returns a csrbf_status. The values are the
 *   error codes of the format (spec §11.2) and never change. Functions that
 *   only read a handle (csrbf_decoded_positions, ...) cannot fail; given a
 *   NULL handle they return 0 or NULL. Nothing is ever printed, no exception
 *   leaves the library, and the library never exits or aborts the process.
 *
 * ERROR DETAILS (thread-local)
 *   Every function returning a csrbf_status records, for the calling thread,
 *   a message and a byte offset describing the status it returns:
 *   csrbf_last_error_message() and csrbf_last_error_offset() read them back
 *   on that thread (after CSRBF_OK or CSRBF_NEED_MORE_INPUT the message is ""
 *   and the offset CSRBF_NO_OFFSET). Thread-local storage rather than a
 *   per-handle error because several functions fail before any handle exists
 *   (csrbf_decode, csrbf_encode); it is thread-safe without locks, and a
 *   stream's error is sticky anyway (every later push returns it again).
 *
 * OWNERSHIP AND LIFETIME
 *   Each handle is created by a csrbf_*_create (or csrbf_decode,
 *   csrbf_stream_finish, csrbf_mesh_extract) and released by its
 *   csrbf_*_free; every free function accepts NULL. Handles are independent:
 *   a csrbf_implicit outlives the csrbf_decoded it was made from, a
 *   csrbf_mesh the csrbf_implicit. Pointers returned by accessors point into
 *   their handle and are valid until it is freed. Input arrays are read during
 *   the call only. The buffer of csrbf_encode belongs to the caller, who
 *   releases it with csrbf_free (not free(): the library may use another
 *   allocator or C runtime).
 *
 * THREAD-SAFETY
 *   csrbf_decoded, csrbf_implicit and csrbf_mesh are immutable once created:
 *   any number of threads may use one at the same time. A csrbf_stream and
 *   the option objects may be used by one thread at a time (different
 *   handles in different threads freely). Every function is reentrant.
 *
 * ARRAYS
 *   Points and vectors are arrays of doubles, x y z per point:
 *   positions[3 * i + 0 .. 2]. Counts are numbers of points, not of doubles.
 *
 * ABI STABILITY
 *   Functions, enum values and struct fields are only ever added. Options
 *   are opaque objects with setter functions, so they grow without breaking
 *   callers. Output structs begin with `struct_size`, which the caller sets
 *   to sizeof the struct it was compiled with: the library fills the fields
 *   that fit, and zeroes the part of a larger (newer) struct it does not know.
 */
#ifndef CSRBF_H_
#define CSRBF_H_

#include <stddef.h>
#include <stdint.h>

/* Exported from the shared library even under -fvisibility=hidden. */
#if defined(__GNUC__)
#define CSRBF_API __attribute__((visibility("default")))
#else
#define CSRBF_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------- */
/* VERSIONS                                                                 */
/* ---------------------------------------------------------------------- */

/* The library version this header belongs to. */
#define CSRBF_VERSION_MAJOR 0
#define CSRBF_VERSION_MINOR 1
#define CSRBF_VERSION_PATCH 0
#define CSRBF_VERSION_NUMBER \
  (CSRBF_VERSION_MAJOR * 10000 + CSRBF_VERSION_MINOR * 100 + CSRBF_VERSION_PATCH)

/* The version of the library linked at run time, as CSRBF_VERSION_NUMBER
 * (compare the two to detect a header/library mismatch) and as "0.1.0". */
CSRBF_API unsigned csrbf_version_number(void);
CSRBF_API const char* csrbf_version_string(void);

/* The newest format version this library reads and writes (spec §2.2): it
 * reads every file of this major version, of any minor version. The format
 * version is independent of the library version. */
CSRBF_API unsigned csrbf_format_version_major(void);
CSRBF_API unsigned csrbf_format_version_minor(void);

/* ---------------------------------------------------------------------- */
/* STATUSES AND ERRORS                                                      */
/* ---------------------------------------------------------------------- */

/* spec §11.2; the values of csrbf::ErrorCode. */
typedef enum csrbf_status {
  CSRBF_OK = 0,
  CSRBF_NEED_MORE_INPUT = 1,     /* not an error: a stream wants more bytes */
  CSRBF_TRUNCATED = 2,           /* the input ended inside a structure */
  CSRBF_BAD_MAGIC = 3,           /* not a .csrbf file */
  CSRBF_UNSUPPORTED_VERSION = 4, /* a format_major this library does not read */
  CSRBF_UNSUPPORTED_FEATURE = 5, /* an unknown required feature, chunk or value */
  CSRBF_CORRUPT = 6,             /* a value violates the spec */
  CSRBF_CHECKSUM_MISMATCH = 7,   /* a chunk CRC-32C does not match */
  CSRBF_LIMIT_EXCEEDED = 8,      /* a count or size above a format or caller limit */
  CSRBF_INVALID_ARGUMENT = 9,    /* the caller passed something unusable */
  CSRBF_OUT_OF_MEMORY = 10,      /* memory or another resource (a thread) could not be
                                    had; also reported, with a message saying so, should
                                    any unexpected C++ exception reach the API (a bug) */
  CSRBF_IO_ERROR = 11,           /* (not returned by this API; the tools use it) */
  CSRBF_NUMERICAL_FAILURE = 12   /* the encoder's system could not be solved */
} csrbf_status;

/* "ok", "truncated", "checksum mismatch", ... (the spec's names);
 * "unknown error" for a value not listed above. Never NULL; static storage. */
CSRBF_API const char* csrbf_status_name(csrbf_status status);

/* The message of the status the calling thread's last status-returning call
 * returned ("" after CSRBF_OK / CSRBF_NEED_MORE_INPUT), e.g. "chunk HEAD
 * CRC-32C does not match its contents". At most 1023 bytes (longer messages
 * are cut). Never NULL; valid until the thread's next status-returning call. */
CSRBF_API const char* csrbf_last_error_message(void);

/* The byte offset in the input where that error was found, or
 * CSRBF_NO_OFFSET when none applies. */
#define CSRBF_NO_OFFSET UINT64_MAX
CSRBF_API uint64_t csrbf_last_error_offset(void);

/* ---------------------------------------------------------------------- */
/* HEADER FIELDS                                                            */
/* ---------------------------------------------------------------------- */

/* Wendland kernel (spec §5.4); the values are the header byte. */
typedef enum csrbf_kernel {
  CSRBF_KERNEL_C0 = 0,
  CSRBF_KERNEL_C2 = 1,
  CSRBF_KERNEL_C4 = 2,
  CSRBF_KERNEL_C6 = 3
} csrbf_kernel;

/* How the COEF stream codes the coefficients (spec §10.2); header byte. */
typedef enum csrbf_coefficient_mode {
  CSRBF_COEF_LOSSLESS_PPM = 0,  /* predicted, PPM-coded residuals (bit-exact) */
  CSRBF_COEF_LOSSLESS_ZSTD = 1, /* byte-plane shuffle + zstd (bit-exact, fast) */
  CSRBF_COEF_LOSSY_UNIFORM = 2, /* the paper's B-bit uniform quantization */
  CSRBF_COEF_LOSSY_ADAPTIVE = 3 /* B-bit power-of-two step, PPM-coded (default) */
} csrbf_coefficient_mode;

/* The HEAD chunk (spec §4.1) and the file's version. Field meanings and
 * ranges are the spec's; enumerated fields hold the header byte. */
typedef struct csrbf_header {
  uint32_t struct_size;  /* set by the caller: sizeof(csrbf_header) */
  uint32_t format_major; /* the file's format version (spec §2.2) */
  uint32_t format_minor;
  uint32_t required_features;
  uint32_t optional_features;
  uint32_t point_count;     /* N, surface points */
  uint32_t center_count;    /* M = 2N, RBF centers */
  int32_t kernel;           /* csrbf_kernel */
  int32_t position_scheme;  /* 0 paper, 1 set (spec §8) */
  int32_t position_bits;    /* V, 1..24 */
  int32_t normal_scheme;    /* 0 paper, 1 octahedral, 2 predicted (spec §9) */
  int32_t normal_bits;      /* 2..16 */
  int32_t coefficient_mode; /* csrbf_coefficient_mode */
  int32_t coefficient_bits; /* B in the lossy modes, else 0 */
  int32_t ppm_order;        /* k in CSRBF_COEF_LOSSLESS_PPM, else 0 */
  int32_t offsurface_rule;  /* 0 uniform, 1 halvings (spec §5.3) */
  double sigma;             /* support radius, model units */
  double delta;             /* off-surface distance, model units */
  double bbox_min[3];       /* quantization box corner */
  double bbox_extent[3];    /* quantization box size per axis */
} csrbf_header;

/* ---------------------------------------------------------------------- */
/* DECODING                                                                 */
/* ---------------------------------------------------------------------- */

/* Every byte is treated as hostile: every count is bounded by the bytes that
 * pay for it, memory by the input size (spec §11.3). */

typedef struct csrbf_decode_options csrbf_decode_options;

/* Defaults: the format maxima (N <= 2^24, chunk payload <= 2^30 bytes). */
CSRBF_API csrbf_status csrbf_decode_options_create(csrbf_decode_options** out);
/* Reject files of more than max_points surface points (1 .. 2^24) or with a
 * chunk payload longer than max_bytes (1 .. 2^30): CSRBF_LIMIT_EXCEEDED. */
CSRBF_API csrbf_status csrbf_decode_options_set_max_points(csrbf_decode_options* options,
                                                           uint32_t max_points);
CSRBF_API csrbf_status csrbf_decode_options_set_max_chunk_payload(csrbf_decode_options* options,
                                                                  uint32_t max_bytes);
CSRBF_API void csrbf_decode_options_free(csrbf_decode_options* options);

/* A decoded file: header, positions, normals, halvings, centers and
 * coefficients exactly as spec §12.1 defines them (bit for bit). */
typedef struct csrbf_decoded csrbf_decoded;

/* Decodes the complete file data[0 .. size). options may be NULL (defaults).
 * On CSRBF_OK, *out is a new handle; on any other status *out is NULL.
 * Statuses: the file's error (CSRBF_TRUNCATED .. CSRBF_LIMIT_EXCEEDED, with
 * the offset), CSRBF_INVALID_ARGUMENT (out NULL, or data NULL with size > 0),
 * CSRBF_OUT_OF_MEMORY. */
CSRBF_API csrbf_status csrbf_decode(const uint8_t* data, size_t size,
                                    const csrbf_decode_options* options, csrbf_decoded** out);

/* Copies the header fields into *header (header->struct_size set by the
 * caller, at least sizeof the first version of the struct, which is this
 * one). CSRBF_INVALID_ARGUMENT for a NULL pointer or a too small struct. */
CSRBF_API csrbf_status csrbf_decoded_get_header(const csrbf_decoded* decoded, csrbf_header* header);

CSRBF_API size_t csrbf_decoded_point_count(const csrbf_decoded* decoded);  /* N */
CSRBF_API size_t csrbf_decoded_center_count(const csrbf_decoded* decoded); /* M = 2N */
/* Size of the file in bytes. */
CSRBF_API uint64_t csrbf_decoded_file_bytes(const csrbf_decoded* decoded);
/* 3N doubles: the dequantized surface points (spec §5.2), decoded order. */
CSRBF_API const double* csrbf_decoded_positions(const csrbf_decoded* decoded);
/* 3N doubles: the decoded unit normals (spec §9). */
CSRBF_API const double* csrbf_decoded_normals(const csrbf_decoded* decoded);
/* N bytes: the off-surface halvings h_i (spec §7), all 0 under the uniform rule. */
CSRBF_API const uint8_t* csrbf_decoded_halvings(const csrbf_decoded* decoded);
/* 3M doubles: the rebuilt centers (spec §5.3): [0, N) the surface points,
 * [N, 2N) their off-surface partners. */
CSRBF_API const double* csrbf_decoded_centers(const csrbf_decoded* decoded);
/* M floats: lambda, one per center, in the order of the centers (spec §10.1). */
CSRBF_API const float* csrbf_decoded_coefficients(const csrbf_decoded* decoded);
/* The text of the optional `meta` chunks, concatenated (may hold any bytes;
 * NUL-terminated for convenience); *size (if size is not NULL) its length. */
CSRBF_API const char* csrbf_decoded_meta(const csrbf_decoded* decoded, size_t* size);

CSRBF_API void csrbf_decoded_free(csrbf_decoded* decoded);

/* Streaming: push the file's bytes as they arrive, in any split; each stream
 * is decoded as soon as its chunk is complete, and the result equals
 * csrbf_decode of the whole file. At most one chunk is buffered. */
typedef struct csrbf_stream csrbf_stream;

/* options may be NULL (defaults); they are copied. */
CSRBF_API csrbf_status csrbf_stream_create(const csrbf_decode_options* options, csrbf_stream** out);

/* Feeds data[0 .. size) (size may be 0). Returns CSRBF_NEED_MORE_INPUT when
 * every byte was accepted and the file is not complete yet, CSRBF_OK once its
 * DONE chunk has been decoded, or the file's first error (CSRBF_CORRUPT for
 * bytes after DONE), which every later push and csrbf_stream_finish returns
 * again. CSRBF_INVALID_ARGUMENT (not sticky) for a NULL stream, data NULL
 * with size > 0, or a stream already finished. */
CSRBF_API csrbf_status csrbf_stream_push(csrbf_stream* stream, const uint8_t* data, size_t size);

/* The header, once its chunk has been decoded: CSRBF_OK; before that
 * CSRBF_NEED_MORE_INPUT; the stream's error if it failed first. Arguments as
 * csrbf_decoded_get_header. */
CSRBF_API csrbf_status csrbf_stream_get_header(const csrbf_stream* stream, csrbf_header* header);

/* Declares the end of the input. CSRBF_OK when the file was complete: *out
 * receives the decoded file and the stream is spent (further calls:
 * CSRBF_INVALID_ARGUMENT). Otherwise *out is NULL and the status is the
 * stream's error, or CSRBF_TRUNCATED with the offset where the input ended. */
CSRBF_API csrbf_status csrbf_stream_finish(csrbf_stream* stream, csrbf_decoded** out);

CSRBF_API void csrbf_stream_free(csrbf_stream* stream);

/* ---------------------------------------------------------------------- */
/* THE IMPLICIT FUNCTION                                                    */
/* ---------------------------------------------------------------------- */

/* The decoded f (spec §5.5), with an index over the centers so that a query
 * touches only the centers within sigma. f < 0 inside, f > 0 outside. For a
 * given handle a query's result depends only on the query point.
 *
 * Outside the union of the centers' supports (no center c with
 * |x - c| < sigma: far outside the model, deep inside a part thicker than
 * about 2 sigma, across a hole of the scan) f = 0 and grad f = 0 exactly, as
 * on the surface, but x is neither on the surface, inside nor outside: the
 * file says nothing there. csrbf_implicit_evaluate_coverage tells the two
 * apart: a point's coverage is the number of centers whose support contains
 * it, 0 outside the union. csrbf_mesh_extract leaves the mesh open where the
 * union ends, and where the support weight falls below a floor
 * (csrbf_mesh_extract_advanced). */
typedef struct csrbf_implicit csrbf_implicit;

/* Builds f from a decoded file (which may be freed afterwards). About 48
 * bytes per center. */
CSRBF_API csrbf_status csrbf_implicit_create(const csrbf_decoded* decoded, csrbf_implicit** out);

/* values[i] = f(points[i]) for i < count, and, when gradients is not NULL,
 * gradients[3i .. 3i+2] = grad f(points[i]). A non-finite point gives NaN.
 * count 0 does nothing. CSRBF_INVALID_ARGUMENT for a NULL implicit, or
 * points/values NULL with count > 0. */
CSRBF_API csrbf_status csrbf_implicit_evaluate(const csrbf_implicit* f, const double* points,
                                               size_t count, double* values, double* gradients);

/* csrbf_implicit_evaluate, and, when coverage is not NULL, coverage[i] =
 * the number of centers c with |points[i] - c| < sigma (0: points[i] is
 * outside the union of the supports, where f = 0 says nothing; 0 also for a
 * non-finite point). Found in the same pass as the value, at no extra cost;
 * the same values as csrbf::Implicit's coverage in C++. Same statuses as
 * csrbf_implicit_evaluate. */
CSRBF_API csrbf_status csrbf_implicit_evaluate_coverage(const csrbf_implicit* f,
                                                        const double* points, size_t count,
                                                        double* values, double* gradients,
                                                        uint32_t* coverage);

CSRBF_API void csrbf_implicit_free(csrbf_implicit* f);

/* ---------------------------------------------------------------------- */
/* MESH EXTRACTION                                                          */
/* ---------------------------------------------------------------------- */

/* A triangle mesh of f = 0: indexed, 2-manifold, closed where the surface is
 * closed and supported, open at holes of the data (the C++ header
 * csrbf/mesh.h tells how). */
typedef struct csrbf_mesh csrbf_mesh;

#define CSRBF_MIN_MESH_RESOLUTION 8
#define CSRBF_MAX_MESH_RESOLUTION 2048

/* Polygonizes f = 0 near the given surface points (for a decoded file its
 * positions: csrbf_decoded_positions, csrbf_decoded_point_count; count 0 uses
 * the centers) over a grid of `resolution` cells along the longest side of
 * their bounding box. Work is bounded by the surface, not the grid volume:
 * at most 2^23 cells visited and 2^24 triangles, else CSRBF_LIMIT_EXCEEDED
 * (try a lower resolution). CSRBF_INVALID_ARGUMENT: NULL f or out, points
 * NULL with count > 0, a non-finite point, resolution outside
 * [CSRBF_MIN_MESH_RESOLUTION, CSRBF_MAX_MESH_RESOLUTION]. */
CSRBF_API csrbf_status csrbf_mesh_extract(const csrbf_implicit* f, const double* surface_points,
                                          size_t count, int resolution, csrbf_mesh** out);

/* csrbf_mesh_extract with the support-weight floor given: a grid point whose
 * support weight W(x) = sum over the centers of phi(|x - c| / sigma) / phi(0)
 * (about 1 per center close by) is below min_support_weight is unsupported,
 * and no triangle is made next to it (csrbf/mesh.h,
 * MeshOptions::min_support_weight). csrbf_mesh_extract uses 1, which removes
 * the sheets a fit grows where the support fades out; 0 keeps every grid
 * point that has a center within sigma (for a file sparser than the encoder
 * writes, whose surface the floor can cut). Same statuses as
 * csrbf_mesh_extract, and CSRBF_INVALID_ARGUMENT for a min_support_weight
 * that is negative or not finite. */
CSRBF_API csrbf_status csrbf_mesh_extract_advanced(const csrbf_implicit* f,
                                                   const double* surface_points, size_t count,
                                                   int resolution, double min_support_weight,
                                                   csrbf_mesh** out);

CSRBF_API size_t csrbf_mesh_vertex_count(const csrbf_mesh* mesh);
/* 3V doubles. */
CSRBF_API const double* csrbf_mesh_vertices(const csrbf_mesh* mesh);
/* 3V doubles: unit outward normals (grad f / |grad f|). */
CSRBF_API const double* csrbf_mesh_normals(const csrbf_mesh* mesh);
CSRBF_API size_t csrbf_mesh_triangle_count(const csrbf_mesh* mesh);
/* 3T vertex indices, counter-clockwise seen from outside. */
CSRBF_API const uint32_t* csrbf_mesh_triangles(const csrbf_mesh* mesh);

CSRBF_API void csrbf_mesh_free(csrbf_mesh* mesh);

/* ---------------------------------------------------------------------- */
/* ENCODING (libcsrbfcodec only, not libcsrbfcodec_dec)                     */
/* ---------------------------------------------------------------------- */

typedef struct csrbf_encode_options csrbf_encode_options;

/* Defaults: every input point kept, kernel C2, 12 position bits, 4 normal
 * bits, CSRBF_FIT_AUTOMATIC, CSRBF_COEF_LOSSY_ADAPTIVE with 14 bits where the
 * fit is least squares and 16 where it interpolates (every point kept), PSNR
 * measured (BENCHMARKS.md, "Defaults: least squares, 14-bit coefficients,
 * 4-bit normals"). */
CSRBF_API csrbf_status csrbf_encode_options_create(csrbf_encode_options** out);

/* How many points to keep. These four goals exclude each other: setting one
 * replaces the previous one.
 *  - point_count: keep that many (1 .. 2^24; at most all of them);
 *  - point_ratio: keep that fraction of the input (0 < ratio <= 1);
 *  - target_psnr: the smallest file whose PSNR reaches db (finite, > 0);
 *    CSRBF_INVALID_ARGUMENT from csrbf_encode when no point count reaches it;
 *  - target_size: the highest PSNR whose file has at most `bytes` bytes
 *    (> 0); CSRBF_INVALID_ARGUMENT from csrbf_encode when none fits.
 * The two targets search the point count (and, unless the bits were set,
 * one position bit and two normal bits less); the search encodes several
 * times. csrbf_encode_options_set_all_points restores the default. */
CSRBF_API csrbf_status csrbf_encode_options_set_point_count(csrbf_encode_options* options,
                                                            uint32_t point_count);
CSRBF_API csrbf_status csrbf_encode_options_set_point_ratio(csrbf_encode_options* options,
                                                            double ratio);
CSRBF_API csrbf_status csrbf_encode_options_set_target_psnr(csrbf_encode_options* options,
                                                            double db);
CSRBF_API csrbf_status csrbf_encode_options_set_target_size(csrbf_encode_options* options,
                                                            uint64_t bytes);
CSRBF_API csrbf_status csrbf_encode_options_set_all_points(csrbf_encode_options* options);

/* The reconstruction kernel (a csrbf_kernel value). */
CSRBF_API csrbf_status csrbf_encode_options_set_kernel(csrbf_encode_options* options,
                                                       csrbf_kernel kernel);
/* Bits per axis for positions (1 .. 24) and per octahedral coordinate for
 * normals (2 .. 16). Setting either fixes it for the target searches. */
CSRBF_API csrbf_status csrbf_encode_options_set_position_bits(csrbf_encode_options* options,
                                                              int bits);
CSRBF_API csrbf_status csrbf_encode_options_set_normal_bits(csrbf_encode_options* options,
                                                            int bits);
/* The coefficient mode; bits is B (2 .. 24) for the lossy modes and must be 0
 * for the lossless ones (PPM at order 0). */
CSRBF_API csrbf_status csrbf_encode_options_set_coefficients(csrbf_encode_options* options,
                                                             csrbf_coefficient_mode mode, int bits);
/* How the coefficients are fitted to the kept points' centers. */
typedef enum csrbf_fit {
  CSRBF_FIT_INTERPOLATE = 0,   /* f = 0 at every kept point (the paper's fit) */
  CSRBF_FIT_LEAST_SQUARES = 1, /* and f = 0 at every input point in the least-squares
                                  sense: a smaller error for a slower fit (BENCHMARKS.md,
                                  "Least-squares coefficients") */
  CSRBF_FIT_AUTOMATIC = 2      /* least squares, except interpolation with the predicted
                                  coefficient mode (whose decoder computes the
                                  interpolating coefficients) or when every input point
                                  is kept (default) */
} csrbf_fit;
CSRBF_API csrbf_status csrbf_encode_options_set_fit(csrbf_encode_options* options, csrbf_fit fit);
/* The least-squares fit's center weight: how much the interpolation rows (f
 * at the kept points' centers) count against the input points' rows. 4 by
 * default: the surface follows the input without inventing surface away from
 * it (BENCHMARKS.md, "Center weight"); 1 fits the input more closely but can
 * grow sheets; larger moves toward the interpolating fit. Used by
 * CSRBF_FIT_LEAST_SQUARES and CSRBF_FIT_AUTOMATIC only. CSRBF_INVALID_ARGUMENT
 * unless finite and > 0. */
CSRBF_API csrbf_status csrbf_encode_options_set_least_squares_weight(csrbf_encode_options* options,
                                                                     double weight);
/* Whether to measure the PSNR of the written file against the input (on by
 * default; off saves time; a target_psnr search measures regardless). */
CSRBF_API csrbf_status csrbf_encode_options_set_measure_quality(csrbf_encode_options* options,
                                                                int on);

CSRBF_API void csrbf_encode_options_free(csrbf_encode_options* options);

/* What csrbf_encode did. */
typedef struct csrbf_encode_report {
  uint32_t struct_size; /* set by the caller: sizeof(csrbf_encode_report) */
  uint32_t input_points;
  uint32_t kept_points;       /* after subsampling */
  uint32_t merged_points;     /* kept points merged because they quantized to one cell */
  uint32_t points;            /* N written */
  uint32_t halved_offsurface; /* off-surface points pulled in (spec §5.3, §7) */
  uint64_t file_bytes;
  uint64_t position_bytes;
  uint64_t normal_bytes;
  uint64_t halving_bytes;
  uint64_t coefficient_bytes;
  double sigma;   /* reconstruction support, model units */
  double delta;   /* off-surface distance, model units */
  double psnr_db; /* of the written file over the input; 0 when not measured */
  double psnr_between_centers_db;
  double seconds; /* wall time of the encode */
} csrbf_encode_report;

/* Encodes `count` points: positions[3 count] and unit normals[3 count]
 * (finite; normals non-zero). options may be NULL (defaults). On CSRBF_OK,
 * *out_data is a new buffer of *out_size bytes, the whole .csrbf file, to be
 * released with csrbf_free; and *report, when report is not NULL, is filled
 * (report->struct_size set by the caller; at least this first version).
 * On any other status *out_data is NULL, *out_size 0 and *report untouched.
 * Statuses: CSRBF_INVALID_ARGUMENT (a NULL pointer, count 0, a non-finite
 * coordinate or zero normal, an unreachable target), CSRBF_LIMIT_EXCEEDED
 * (count > 2^24), CSRBF_NUMERICAL_FAILURE, CSRBF_OUT_OF_MEMORY. Reentrant;
 * may use several threads internally. */
CSRBF_API csrbf_status csrbf_encode(const double* positions, const double* normals, size_t count,
                                    const csrbf_encode_options* options, uint8_t** out_data,
                                    size_t* out_size, csrbf_encode_report* report);

/* Releases a buffer returned by csrbf_encode. NULL is allowed. */
CSRBF_API void csrbf_free(void* buffer);

#ifdef __cplusplus
}
#endif

#endif /* CSRBF_H_ */
