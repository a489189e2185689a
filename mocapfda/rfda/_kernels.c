/*
 * One pass of smooth_basis's hot path over a block of curves:
 *
 *     coefs = y2cmap @ y,   yy = per-curve ||y||^2,   quad = per-curve c'Mc
 *
 * from a single read of y. numpy cannot do this: BLAS's product and numpy's
 * sum of squares are two calls, and the block does not stay in cache between
 * them, so y is read from memory twice (see crosscheck/README.md, "What
 * smooth_basis + pca_fd do").
 *
 * The layout is smooth_basis's: y is (n_points, n_curves) with unit stride
 * along the curves (each point a row), the coefficients (K, n_curves) with
 * unit stride along the curves. Like BLAS, each chunk of CHUNK curves is first
 * copied ("packed") into a small buffer, tile by tile, point-major: the
 * product then reads its operand sequentially from L1 instead of from n_points
 * rows far apart in memory. The sum of squares is taken from the packed tile
 * while it is in L1, and c'Mc from the tile's coefficients before they are
 * stored. Each tile holds TILE = 8 curves, one 64-byte vector of doubles per
 * point (AVX-512 register; two AVX2 or four SSE2 registers on smaller CPUs).
 *
 * On x86-64 Linux with GCC the kernel is compiled for AVX-512 and for the
 * baseline, and the loader picks one for the CPU it runs on (ifunc); mocapfda
 * uses the kernels only where the CPU has AVX-512 (see MULTIVERSION). The
 * extension is optional: without a C compiler mocapfda uses its numpy path,
 * which gives the same numbers to rounding (tests/test_rfda_one_pass.py).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <stdlib.h>
#include <string.h>

typedef double v8d __attribute__((vector_size(64), aligned(8)));
#define LD(p) ({ v8d v_; memcpy(&v_, (p), 64); v_; })
#define ST(p, v) do { v8d w_ = (v); memcpy((p), &w_, 64); } while (0)

#define TILE 8     /* curves per tile: one vector */
#define CHUNK 128  /* curves packed at a time */
#define GROUP 16   /* most harmonics accumulated in registers at once by scores() (one tile: 16 of 32 registers) */
#define PAIR_GROUP 13 /* most coefficients of two tiles at once: 26 accumulators, two tiles' values, a coefficient */
/* the switch statements below have a case for every group size up to these */
_Static_assert(GROUP == 16 && PAIR_GROUP == 13, "add switch cases for the new group sizes");

/* The kernels hold 64-byte vectors: native on AVX-512, emulated (and slower than numpy's BLAS path,
   measured 10-40x on an SSE2 or AVX2 build) elsewhere. So they are compiled for AVX-512 beside the
   baseline, and the module tells Python (`avx512`) whether this CPU has it; mocapfda uses them only there. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__ELF__)
#define MULTIVERSION __attribute__((target_clones("avx512f", "default")))
#define HAVE_AVX512() (__builtin_cpu_init(), __builtin_cpu_supports("avx512f"))
#else
#define MULTIVERSION
#define HAVE_AVX512() 0
#endif

/* Coefficients k0 .. k0+g-1 of two packed tiles (pk0, pk1: n x TILE each) into ct0, ct1 (K x TILE): each
   coefficient of y2cmap is loaded once for both tiles (half the loads of one tile at a time). */
static inline __attribute__((always_inline)) void
group2(const double *pk0, const double *pk1, Py_ssize_t n, const double *cmapt, Py_ssize_t K, Py_ssize_t k0,
       const int g, double *ct0, double *ct1)
{
    v8d a0[PAIR_GROUP], a1[PAIR_GROUP];
    for (int r = 0; r < g; r++) a0[r] = a1[r] = (v8d){0};
    for (Py_ssize_t i = 0; i < n; i++) {
        v8d v0 = LD(pk0 + i * TILE), v1 = LD(pk1 + i * TILE);
        const double *cp = cmapt + i * K + k0;
        for (int r = 0; r < g; r++) {
            double c = cp[r];
            a0[r] += c * v0;
            a1[r] += c * v1;
        }
    }
    for (int r = 0; r < g; r++) {
        ST(ct0 + (k0 + r) * TILE, a0[r]);
        ST(ct1 + (k0 + r) * TILE, a1[r]);
    }
}

/* ||y||^2 (from the packed tile), c'Mc and the stores of one tile whose coefficients are in ct (K x TILE). */
static inline __attribute__((always_inline)) void
finish(const double *p, Py_ssize_t n, Py_ssize_t K, const double *m2, const double *ct, Py_ssize_t have,
       double *coefs, Py_ssize_t ldc, double *yy, double *quad)
{
    v8d ss = {0};
    for (Py_ssize_t i = 0; i < n; i++) {
        v8d v = LD(p + i * TILE);
        ss += v * v;
    }
    /* c'Mc = sum_k c_k (M_kk c_k + sum_{l<k} 2 M_kl c_l) */
    v8d q = {0};
    for (Py_ssize_t k = 0; k < K; k++) {
        v8d ck = LD(ct + k * TILE);
        v8d mk = m2[k * K + k] * ck;
        for (Py_ssize_t l = 0; l < k; l++) mk += m2[k * K + l] * LD(ct + l * TILE);
        q += ck * mk;
    }
    if (have == TILE) {
        for (Py_ssize_t k = 0; k < K; k++) ST(coefs + k * ldc, LD(ct + k * TILE));
        ST(yy, ss);
        ST(quad, q);
    } else {
        for (Py_ssize_t c = 0; c < have; c++) {
            for (Py_ssize_t k = 0; k < K; k++) coefs[k * ldc + c] = ct[k * TILE + c];
            yy[c] = ss[c];
            quad[c] = q[c];
        }
    }
}

/* Balanced groups of at most `most` coefficients: 21 = 11 + 10, not 16 + 5. */
static inline Py_ssize_t
group_size(Py_ssize_t K, Py_ssize_t most)
{
    Py_ssize_t groups = (K + most - 1) / most;
    return (K + groups - 1) / groups;
}

/*
 * y: (n, b) with row stride ldy; cmapt: (n, K) row-major (y2cmap transposed);
 * m2: (K, K) row-major, the lower triangle of M with its off-diagonal doubled;
 * coefs: (K, b) with row stride ldc; yy, quad: (b,).
 * pk: CHUNK * n doubles, ct: 2 * K * TILE doubles (scratch, 64-byte aligned).
 */
MULTIVERSION static void
one_pass(const double *y, Py_ssize_t n, Py_ssize_t ldy, Py_ssize_t b, const double *cmapt, Py_ssize_t K,
         const double *m2, double *coefs, Py_ssize_t ldc, double *yy, double *quad, double *pk, double *ct)
{
    const Py_ssize_t psize = group_size(K, PAIR_GROUP);
    double *ct0 = ct, *ct1 = ct + K * TILE;
    for (Py_ssize_t j = 0; j < b; j += CHUNK) {
        Py_ssize_t w = b - j < CHUNK ? b - j : CHUNK;
        Py_ssize_t ntiles = (w + TILE - 1) / TILE;
        /* pack: tile t, point i holds curves j + TILE t .. j + TILE t + 7 */
        for (Py_ssize_t i = 0; i < n; i++) {
            const double *row = y + i * ldy + j;
            if (w == CHUNK) {
                /* the next chunk of this row, while this one is copied (prefetcht2: into L2; a
                   non-temporal hint, prefetchnta, made the moments kernel 2.5x slower) */
                for (Py_ssize_t q = 0; q < CHUNK; q += 8) __builtin_prefetch(row + CHUNK + q, 0, 1);
                for (Py_ssize_t t = 0; t < CHUNK / TILE; t++) ST(pk + (t * n + i) * TILE, LD(row + t * TILE));
            } else {
                for (Py_ssize_t t = 0; t < ntiles; t++) {
                    double *dst = pk + (t * n + i) * TILE;
                    Py_ssize_t have = w - t * TILE < TILE ? w - t * TILE : TILE;
                    for (Py_ssize_t c = 0; c < TILE; c++) dst[c] = c < have ? row[t * TILE + c] : 0.0;
                }
            }
        }
        /* tiles in pairs; an odd last one (a partial chunk only) is paired with itself and stored once */
        for (Py_ssize_t t = 0; t < ntiles; t += 2) {
            int pair = t + 1 < ntiles;
            const double *p0 = pk + t * n * TILE, *p1 = pair ? p0 + n * TILE : p0;
            Py_ssize_t col = j + t * TILE;
            for (Py_ssize_t k0 = 0; k0 < K; k0 += psize) {
                switch (K - k0 < psize ? K - k0 : psize) {
#define CASE(x) \
    case x:     \
        group2(p0, p1, n, cmapt, K, k0, x, ct0, ct1); \
        break;
                    CASE(1) CASE(2) CASE(3) CASE(4) CASE(5) CASE(6) CASE(7)
                    CASE(8) CASE(9) CASE(10) CASE(11) CASE(12) CASE(13)
#undef CASE
                }
            }
            Py_ssize_t have0 = w - t * TILE < TILE ? w - t * TILE : TILE;
            finish(p0, n, K, m2, ct0, have0, coefs + col, ldc, yy + col, quad + col);
            if (pair) {
                Py_ssize_t have1 = w - (t + 1) * TILE < TILE ? w - (t + 1) * TILE : TILE;
                finish(p1, n, K, m2, ct1, have1, coefs + col + TILE, ldc, yy + col + TILE, quad + col + TILE);
            }
        }
    }
}

/*
 * pca_fd's moments of a block of coefficient vectors, without a shifted copy of
 * them in memory: x: (P, b) with row stride ldx (unit stride along the curves),
 * shift: (P,); gram (P x P, row-major, lower triangle filled) = sum_j (x_j - s)
 * (x_j - s)', sums (P,) = sum_j (x_j - s). Shifting by s (pca_fd passes a pilot
 * mean) before the products keeps the centred moments exact to rounding where
 * the mean is large against the spread.
 *
 * A chunk of MCHUNK curves is shifted into dch (P4 x MCHUNK, P4 = P rounded up
 * to 4, zero padded: 48 KB for P = 21), then the lower triangle of its Gram
 * matrix is taken in 4 x 4 blocks, sixteen vector accumulators in registers
 * per block (gemm's register blocking, as BLAS does), added into vacc once
 * per chunk. The eight lanes of each entry are added at the end.
 */
#define MCHUNK 256

MULTIVERSION static void
moments(const double *restrict x, Py_ssize_t P, Py_ssize_t ldx, Py_ssize_t b, const double *restrict shift,
        double *restrict gram, double *restrict sums, double *restrict dch, double *restrict vacc)
{
    const Py_ssize_t P4 = (P + 3) / 4 * 4, nb = P4 / 4;
    const Py_ssize_t nvec = nb * (nb + 1) / 2 * 16 + P4; /* 16 vectors per block, then the sums */
    for (Py_ssize_t p = 0; p < nvec; p++) ST(vacc + p * TILE, (v8d){0});
    memset(dch, 0, sizeof(double) * (size_t)(P4 * MCHUNK));
    double *restrict sacc = vacc + (nvec - P4) * TILE;
    for (Py_ssize_t j = 0; j < b; j += MCHUNK) {
        Py_ssize_t w = b - j < MCHUNK ? b - j : MCHUNK;
        for (Py_ssize_t k = 0; k < P; k++) {
            const double *row = x + k * ldx + j;
            double *dst = dch + k * MCHUNK;
            double s = shift[k];
            if (w == MCHUNK) {
                for (Py_ssize_t c = 0; c < MCHUNK; c += TILE) {
                    __builtin_prefetch(row + MCHUNK + c, 0, 1); /* this row's next chunk */
                    ST(dst + c, LD(row + c) - s);
                }
            } else {
                for (Py_ssize_t c = 0; c < MCHUNK; c++) dst[c] = c < w ? row[c] - s : 0.0;
            }
            v8d sk = LD(sacc + k * TILE);
            for (Py_ssize_t c = 0; c < MCHUNK; c += TILE) sk += LD(dst + c);
            ST(sacc + k * TILE, sk);
        }
        double *blk = vacc;
        for (Py_ssize_t kb = 0; kb < nb; kb++) {
            const double *r0 = dch + 4 * kb * MCHUNK;
            for (Py_ssize_t lb = 0; lb <= kb; lb++, blk += 16 * TILE) {
                const double *c0 = dch + 4 * lb * MCHUNK;
                v8d a[4][4];
                for (int r = 0; r < 4; r++)
                    for (int c = 0; c < 4; c++) a[r][c] = (v8d){0};
                for (Py_ssize_t t = 0; t < MCHUNK; t += TILE) {
                    v8d dk[4], dl[4];
                    for (int r = 0; r < 4; r++) dk[r] = LD(r0 + r * MCHUNK + t);
                    for (int c = 0; c < 4; c++) dl[c] = LD(c0 + c * MCHUNK + t);
                    for (int r = 0; r < 4; r++)
                        for (int c = 0; c < 4; c++) a[r][c] += dk[r] * dl[c];
                }
                for (int r = 0; r < 4; r++)
                    for (int c = 0; c < 4; c++) ST(blk + (r * 4 + c) * TILE, LD(blk + (r * 4 + c) * TILE) + a[r][c]);
            }
        }
    }
    for (Py_ssize_t k = 0; k < P; k++) {
        v8d sk = LD(sacc + k * TILE);
        double total = 0.0;
        for (int c = 0; c < TILE; c++) total += sk[c];
        sums[k] = total;
    }
    const double *blk = vacc;
    for (Py_ssize_t kb = 0; kb < nb; kb++)
        for (Py_ssize_t lb = 0; lb <= kb; lb++, blk += 16 * TILE)
            for (int r = 0; r < 4; r++)
                for (int c = 0; c < 4; c++) {
                    Py_ssize_t k = 4 * kb + r, l = 4 * lb + c;
                    if (k >= P || l > k) continue;
                    v8d v = LD(blk + (r * 4 + c) * TILE);
                    double g = 0.0;
                    for (int e = 0; e < TILE; e++) g += v[e];
                    gram[k * P + l] = g;
                }
}

/*
 * pca_fd's scores of a block of coefficient vectors: out[j, h] = sum_k x[k, j] bmat[k, h] - offset[h],
 * x: (P, b) with row stride ldx (unit stride along the curves), bmat: (P, H) row-major,
 * out: element strides so (curves) and sh (harmonics). Vectors over 8 curves, at most
 * GROUP harmonics accumulated in registers at once.
 */
static inline __attribute__((always_inline)) void
score_group(const double *x, Py_ssize_t P, Py_ssize_t ldx, Py_ssize_t col, const double *bmat, Py_ssize_t H,
            Py_ssize_t h0, const int g, double *st)
{
    v8d acc[GROUP];
    for (int r = 0; r < g; r++) acc[r] = (v8d){0};
    for (Py_ssize_t k = 0; k < P; k++) {
        const double *row = x + k * ldx + col;
        __builtin_prefetch(row + 8 * TILE, 0, 1);
        v8d v = LD(row);
        const double *bp = bmat + k * H + h0;
        for (int r = 0; r < g; r++) acc[r] += bp[r] * v;
    }
    for (int r = 0; r < g; r++) ST(st + (h0 + r) * TILE, acc[r]);
}

MULTIVERSION static void
scores(const double *x, Py_ssize_t P, Py_ssize_t ldx, Py_ssize_t b, const double *bmat, Py_ssize_t H,
       const double *offset, double *out, Py_ssize_t so, Py_ssize_t sh, double *st)
{
    const Py_ssize_t gsize = group_size(H, GROUP);
    Py_ssize_t j = 0;
    for (; j + TILE <= b; j += TILE) {
        for (Py_ssize_t h0 = 0; h0 < H; h0 += gsize) {
            switch (H - h0 < gsize ? H - h0 : gsize) {
#define CASE(x_) \
    case x_:     \
        score_group(x, P, ldx, j, bmat, H, h0, x_, st); \
        break;
                CASE(1) CASE(2) CASE(3) CASE(4) CASE(5) CASE(6) CASE(7) CASE(8)
                CASE(9) CASE(10) CASE(11) CASE(12) CASE(13) CASE(14) CASE(15) CASE(16)
#undef CASE
            }
        }
        for (Py_ssize_t c = 0; c < TILE; c++)
            for (Py_ssize_t h = 0; h < H; h++) out[(j + c) * so + h * sh] = st[h * TILE + c] - offset[h];
    }
    for (; j < b; j++) /* the last few curves */
        for (Py_ssize_t h = 0; h < H; h++) {
            double total = 0.0;
            for (Py_ssize_t k = 0; k < P; k++) total += x[k * ldx + j] * bmat[k * H + h];
            out[j * so + h * sh] = total - offset[h];
        }
}

/* A float64 buffer of the given dimensions with unit stride along its last axis. */
static int
get(PyObject *obj, Py_buffer *view, int writable, int ndim, const char *name)
{
    int flags = PyBUF_STRIDES | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0);
    if (PyObject_GetBuffer(obj, view, flags) < 0) return -1;
    if (view->ndim != ndim || view->itemsize != 8 || view->format == NULL || strcmp(view->format, "d") != 0 ||
        view->strides[ndim - 1] != 8 || (ndim == 2 && (view->strides[0] % 8 != 0 || view->strides[0] < 0))) {
        PyErr_Format(PyExc_ValueError, "%s must be a %d-D float64 array with unit stride along its last axis", name,
                     ndim);
        PyBuffer_Release(view);
        return -1;
    }
    return 0;
}

/* get() for the first `count` arguments; on failure the views taken so far are released. */
static int
get_all(PyObject **o, Py_buffer *v, int count, const char *const *names, const int *dims, const int *writes)
{
    for (int i = 0; i < count; i++)
        if (get(o[i], &v[i], writes[i], dims[i], names[i]) < 0) {
            while (i-- > 0) PyBuffer_Release(&v[i]);
            return -1;
        }
    return 0;
}

/* Release the views; None when the call succeeded (ok), NULL with the exception set otherwise. */
static PyObject *
release(Py_buffer *v, int count, int ok)
{
    for (int i = 0; i < count; i++) PyBuffer_Release(&v[i]);
    if (!ok) return NULL;
    Py_RETURN_NONE;
}

static PyObject *
py_smooth_pass(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *o[6];
    if (!PyArg_ParseTuple(args, "OOOOOO:smooth_pass", &o[0], &o[1], &o[2], &o[3], &o[4], &o[5])) return NULL;
    static const char *const names[6] = {"y", "cmapt", "m2", "coefs", "yy", "quad"};
    static const int dims[6] = {2, 2, 2, 2, 1, 1}, writes[6] = {0, 0, 0, 1, 1, 1};
    Py_buffer v[6];
    if (get_all(o, v, 6, names, dims, writes) < 0) return NULL;
    Py_ssize_t n = v[0].shape[0], b = v[0].shape[1], K = v[1].shape[1];
    if (v[1].shape[0] != n || v[2].shape[0] != K || v[2].shape[1] != K || v[3].shape[0] != K ||
        v[3].shape[1] != b || v[4].shape[0] != b || v[5].shape[0] != b || n < 1 || K < 1 ||
        v[1].strides[0] != 8 * K || v[2].strides[0] != 8 * K) {
        PyErr_SetString(PyExc_ValueError,
                        "smooth_pass: shapes must be y (n, b), cmapt (n, K) and m2 (K, K) row-major, coefs (K, b), "
                        "yy and quad (b,)");
        return release(v, 6, 0);
    }
    /* 64-byte aligned: a tile's row is one cache line (unaligned, every load would span two) */
    double *pk = aligned_alloc(64, sizeof(double) * CHUNK * (size_t)n);
    double *ct = aligned_alloc(64, sizeof(double) * 2 * TILE * (size_t)K);
    int ok = pk != NULL && ct != NULL;
    if (ok) {
        Py_BEGIN_ALLOW_THREADS
        one_pass(v[0].buf, n, v[0].strides[0] / 8, b, v[1].buf, K, v[2].buf, v[3].buf, v[3].strides[0] / 8,
                 v[4].buf, v[5].buf, pk, ct);
        Py_END_ALLOW_THREADS
    } else {
        PyErr_NoMemory();
    }
    free(pk);
    free(ct);
    return release(v, 6, ok);
}

static PyObject *
py_moments(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *o[4];
    if (!PyArg_ParseTuple(args, "OOOO:moments", &o[0], &o[1], &o[2], &o[3])) return NULL;
    static const char *const names[4] = {"x", "shift", "gram", "sums"};
    static const int dims[4] = {2, 1, 2, 1}, writes[4] = {0, 0, 1, 1};
    Py_buffer v[4];
    if (get_all(o, v, 4, names, dims, writes) < 0) return NULL;
    Py_ssize_t P = v[0].shape[0], b = v[0].shape[1];
    if (v[1].shape[0] != P || v[2].shape[0] != P || v[2].shape[1] != P || v[2].strides[0] != 8 * P ||
        v[3].shape[0] != P || P < 1) {
        PyErr_SetString(PyExc_ValueError, "moments: shapes must be x (P, b), shift (P,), gram (P, P) row-major, sums (P,)");
        return release(v, 4, 0);
    }
    Py_ssize_t P4 = (P + 3) / 4 * 4, nb = P4 / 4;
    double *d = aligned_alloc(64, sizeof(double) * (size_t)(P4 * MCHUNK));
    double *acc = aligned_alloc(64, sizeof(double) * TILE * (size_t)(nb * (nb + 1) / 2 * 16 + P4));
    int ok = d != NULL && acc != NULL;
    if (ok) {
        Py_BEGIN_ALLOW_THREADS
        moments(v[0].buf, P, v[0].strides[0] / 8, b, v[1].buf, v[2].buf, v[3].buf, d, acc);
        Py_END_ALLOW_THREADS
    } else {
        PyErr_NoMemory();
    }
    free(d);
    free(acc);
    return release(v, 4, ok);
}

static PyObject *
py_scores(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *o[4];
    if (!PyArg_ParseTuple(args, "OOOO:scores", &o[0], &o[1], &o[2], &o[3])) return NULL;
    static const char *const names[3] = {"x", "bmat", "offset"};
    static const int dims[3] = {2, 2, 1}, writes[3] = {0, 0, 0};
    Py_buffer v[4];
    if (get_all(o, v, 3, names, dims, writes) < 0) return NULL;
    /* out: any strides that are whole float64 steps */
    if (PyObject_GetBuffer(o[3], &v[3], PyBUF_STRIDES | PyBUF_FORMAT | PyBUF_WRITABLE) < 0) return release(v, 3, 0);
    Py_ssize_t P = v[0].shape[0], b = v[0].shape[1], H = v[1].shape[1];
    if (v[3].ndim != 2 || v[3].itemsize != 8 || v[3].format == NULL || strcmp(v[3].format, "d") != 0 ||
        v[3].strides[0] % 8 != 0 || v[3].strides[1] % 8 != 0 || v[3].shape[0] != b || v[3].shape[1] != H ||
        v[1].shape[0] != P || v[1].strides[0] != 8 * H || v[2].shape[0] != H || P < 1 || H < 1) {
        PyErr_SetString(PyExc_ValueError, "scores: shapes must be x (P, b), bmat (P, H) row-major, offset (H,), "
                                          "out (b, H) float64");
        return release(v, 4, 0);
    }
    double *st = aligned_alloc(64, sizeof(double) * TILE * (size_t)H);
    int ok = st != NULL;
    if (ok) {
        Py_BEGIN_ALLOW_THREADS
        scores(v[0].buf, P, v[0].strides[0] / 8, b, v[1].buf, H, v[2].buf, v[3].buf, v[3].strides[0] / 8,
               v[3].strides[1] / 8, st);
        Py_END_ALLOW_THREADS
    } else {
        PyErr_NoMemory();
    }
    free(st);
    return release(v, 4, ok);
}

static PyMethodDef methods[] = {
    {"moments", py_moments, METH_VARARGS,
     "moments(x, shift, gram, sums): gram (lower triangle) = sum_j (x_j - s)(x_j - s)' and sums = sum_j (x_j - s) "
     "over the columns x_j of x (P, b). Releases the GIL."},
    {"scores", py_scores, METH_VARARGS,
     "scores(x, bmat, offset, out): out[j, h] = sum_k x[k, j] bmat[k, h] - offset[h] for x (P, b). Releases the GIL."},
    {"smooth_pass", py_smooth_pass, METH_VARARGS,
     "smooth_pass(y, cmapt, m2, coefs, yy, quad): coefs = cmapt.T @ y, yy = ||y||^2 and quad = c'Mc per column, "
     "from one read of y (m2: the lower triangle of M, off-diagonal doubled). Releases the GIL."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_kernels", "smooth_basis's and pca_fd's one-pass kernels", -1, methods, NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC
PyInit__kernels(void)
{
    PyObject *m = PyModule_Create(&module);
    if (m != NULL && PyModule_AddIntConstant(m, "avx512", HAVE_AVX512() ? 1 : 0) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
