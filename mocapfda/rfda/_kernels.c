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
 * The product takes one of three forms (smooth_basis picks it, see _smooth.py): the dense map; folded
 * over mirror pairs of points, for a map with the basis' mirror symmetry (half the multiply-adds); or
 * banded, for basis functions of short support (B-splines): Phi'y over each support, then B's banded
 * Cholesky solves. The same pass can also form the coefficients' shifted moments for pca_fd, from each
 * chunk of coefficients while it is in cache.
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

/*
 * Second moments of coefficient vectors (pca_fd), shifted by s (a pilot mean) so that the centred moments
 * stay exact to rounding where the mean is large against the spread. A chunk of curves is held shifted in
 * d (P3 x MW, row k the chunk's values of coefficient k, rows past P zero), and the lower triangle of its
 * Gram matrix is taken in GR x GR blocks of vector accumulators in registers (gemm's register blocking, as
 * BLAS does; 3 x 3 blocks, exact for P = 21 and P = 30, made fewer products but ran 10-30 % slower), then
 * added into vacc once per chunk. vacc holds nb (nb + 1) / 2 blocks of GR x GR
 * vectors, then P3 vectors of sums; the eight lanes of each entry are added at the end (mom_finish).
 */
#define GR 4 /* rows of a register block; P is padded to a multiple */
#define MCHUNK 256

static inline Py_ssize_t
mom_vectors(Py_ssize_t P)
{
    Py_ssize_t nb = (P + GR - 1) / GR;
    return nb * (nb + 1) / 2 * GR * GR + nb * GR;
}

/* Add the Gram blocks and the row sums of the first `width` columns (a multiple of TILE) of d (row stride MW)
   into vacc. */
static inline __attribute__((always_inline)) void
gram_chunk(const double *restrict d, Py_ssize_t nb, Py_ssize_t MW, Py_ssize_t width, double *restrict vacc)
{
    double *blk = vacc;
    for (Py_ssize_t kb = 0; kb < nb; kb++) {
        const double *r0 = d + GR * kb * MW;
        for (Py_ssize_t lb = 0; lb < kb; lb++, blk += GR * GR * TILE) {
            const double *c0 = d + GR * lb * MW;
            v8d a[GR][GR];
            for (int r = 0; r < GR; r++)
                for (int c = 0; c < GR; c++) a[r][c] = (v8d){0};
            for (Py_ssize_t t = 0; t < width; t += TILE) {
                v8d dk[GR], dl[GR];
                for (int r = 0; r < GR; r++) dk[r] = LD(r0 + r * MW + t);
                for (int c = 0; c < GR; c++) dl[c] = LD(c0 + c * MW + t);
                for (int r = 0; r < GR; r++)
                    for (int c = 0; c < GR; c++) a[r][c] += dk[r] * dl[c];
            }
            for (int r = 0; r < GR; r++)
                for (int c = 0; c < GR; c++) ST(blk + (r * GR + c) * TILE, LD(blk + (r * GR + c) * TILE) + a[r][c]);
        }
        /* the diagonal block: its lower triangle only, and the sums of its rows */
        v8d a[GR][GR], sk[GR];
        for (int r = 0; r < GR; r++) {
            sk[r] = (v8d){0};
            for (int c = 0; c <= r; c++) a[r][c] = (v8d){0};
        }
        for (Py_ssize_t t = 0; t < width; t += TILE) {
            v8d dk[GR];
            for (int r = 0; r < GR; r++) dk[r] = LD(r0 + r * MW + t);
            for (int r = 0; r < GR; r++) {
                sk[r] += dk[r];
                for (int c = 0; c <= r; c++) a[r][c] += dk[r] * dk[c];
            }
        }
        for (int r = 0; r < GR; r++)
            for (int c = 0; c <= r; c++) ST(blk + (r * GR + c) * TILE, LD(blk + (r * GR + c) * TILE) + a[r][c]);
        double *sacc = vacc + nb * (nb + 1) / 2 * GR * GR * TILE + GR * kb * TILE;
        for (int r = 0; r < GR; r++) ST(sacc + r * TILE, LD(sacc + r * TILE) + sk[r]);
        blk += GR * GR * TILE;
    }
}

/* gram (P x P row-major, lower triangle) and sums (P,) from the lanes of vacc. */
static void
mom_finish(const double *vacc, Py_ssize_t P, double *gram, double *sums)
{
    Py_ssize_t nb = (P + GR - 1) / GR;
    const double *sacc = vacc + nb * (nb + 1) / 2 * GR * GR * TILE;
    for (Py_ssize_t k = 0; k < P; k++) {
        double total = 0.0;
        for (int c = 0; c < TILE; c++) total += sacc[k * TILE + c];
        sums[k] = total;
    }
    const double *blk = vacc;
    for (Py_ssize_t kb = 0; kb < nb; kb++)
        for (Py_ssize_t lb = 0; lb <= kb; lb++, blk += GR * GR * TILE)
            for (int r = 0; r < GR; r++)
                for (int c = 0; c < GR; c++) {
                    Py_ssize_t k = GR * kb + r, l = GR * lb + c;
                    if (k >= P || l > k) continue;
                    double g = 0.0;
                    for (int e = 0; e < TILE; e++) g += blk[(r * GR + c) * TILE + e];
                    gram[k * P + l] = g;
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
 * What one pass reads and writes. Folded (h > 0), the points come in mirror pairs (i, n-1-i) and the map
 * has the basis' mirror symmetry (smooth_basis checks both): with e_i = y_i + y_{n-1-i} (and the middle
 * point, n odd) and o_i = y_i - y_{n-1-i}, the even part u = mape' e and the odd part v = mapo' o hold
 * every coefficient, c_j = we_j u_{ie_j} + wo_j v_{io_j} (comb), for half the multiply-adds of c = map' y.
 */
typedef struct {
    const double *y;     /* (n, b), row stride ldy */
    Py_ssize_t n, ldy, b;
    Py_ssize_t h;        /* mirror pairs of points when folded, else 0 */
    const double *mape;  /* (ne, ke) row-major: the map (transposed) of y, or of e when folded */
    Py_ssize_t ne, ke;
    const double *mapo;  /* (h, ko) row-major: the map of o (folded only) */
    Py_ssize_t ko;
    const double *comb;  /* (K, 4): ie, we, io, wo per coefficient (folded only; small integers as doubles) */
    Py_ssize_t K;
    const double *m2;    /* (K, K): the lower triangle of M, off-diagonal doubled, bandwidth bw */
    Py_ssize_t bw;
    double *coefs;       /* (K, b), row stride ldc */
    Py_ssize_t ldc;
    double *yy, *quad;   /* (b,) */
    const double *shift; /* (K,): the moments of the coefficients are wanted (else NULL) */
    /* banded (bmap not NULL): basis functions of compact support (B-splines), c = B^-1 (Phi'y) */
    const double *bmap;  /* (K, blen) row-major: Phi[blo_j + i, j] for i < blen (zero past its support) */
    Py_ssize_t blen;
    const double *blo;   /* (K,): the first point of each support (small integers as doubles) */
    const double *lband; /* (lbw + 1, K): the banded Cholesky factor of B, lband[d K + j] = L[j + d, j] */
    Py_ssize_t lbw;
    const double *linv;  /* (K,): 1 / L[j, j] */
} pass_t;

/* The map's products with the packed rows of two tiles (pk0, pk1: rows x TILE each) into u0, u1. */
static inline __attribute__((always_inline)) void
product2(const double *pk0, const double *pk1, Py_ssize_t rows, const double *map, Py_ssize_t k, double *u0,
         double *u1)
{
    if (k == 0) return; /* folded, with no odd (or even) coefficients */
    const Py_ssize_t psize = group_size(k, PAIR_GROUP);
    for (Py_ssize_t k0 = 0; k0 < k; k0 += psize) {
        switch (k - k0 < psize ? k - k0 : psize) {
#define CASE(x) \
    case x:     \
        group2(pk0, pk1, rows, map, k, k0, x, u0, u1); \
        break;
            CASE(1) CASE(2) CASE(3) CASE(4) CASE(5) CASE(6) CASE(7)
            CASE(8) CASE(9) CASE(10) CASE(11) CASE(12) CASE(13)
#undef CASE
        }
    }
}

/* Pack a chunk of w curves: tile t, packed row r holds curves j + TILE t .. j + TILE t + 7 of row r (folded:
   of e, rows 0 .. ne - 1, then of o); past the last curve, zeros. */
static inline __attribute__((always_inline)) void
pack(const pass_t *a, Py_ssize_t j, Py_ssize_t w, double *pk)
{
    const Py_ssize_t n = a->n, ntiles = (w + TILE - 1) / TILE;
    const Py_ssize_t rows = a->h > 0 ? a->ne : n; /* packed rows read from one row of y each */
    for (Py_ssize_t i = 0; i < rows; i++) {
        const double *row = a->y + i * a->ldy + j;
        /* folded: pairs i < h combine with their mirror row; the middle row (n odd) is copied */
        const double *mir = a->h > 0 && i < a->h ? a->y + (n - 1 - i) * a->ldy + j : NULL;
        if (w == CHUNK) {
            /* the next chunk of the rows, while this one is copied (prefetcht2: into L2; a
               non-temporal hint, prefetchnta, made the moments kernel 2.5x slower) */
            const int next = j + 2 * CHUNK <= a->b; /* a whole chunk follows: no address past the row */
            if (next)
                for (Py_ssize_t q = 0; q < CHUNK; q += 8) __builtin_prefetch(row + CHUNK + q, 0, 1);
            if (mir == NULL) {
                for (Py_ssize_t t = 0; t < CHUNK / TILE; t++) ST(pk + (t * n + i) * TILE, LD(row + t * TILE));
            } else {
                if (next)
                    for (Py_ssize_t q = 0; q < CHUNK; q += 8) __builtin_prefetch(mir + CHUNK + q, 0, 1);
                for (Py_ssize_t t = 0; t < CHUNK / TILE; t++) {
                    v8d p = LD(row + t * TILE), m = LD(mir + t * TILE);
                    ST(pk + (t * n + i) * TILE, p + m);
                    ST(pk + (t * n + a->ne + i) * TILE, p - m);
                }
            }
        } else {
            for (Py_ssize_t t = 0; t < ntiles; t++) {
                Py_ssize_t have = w - t * TILE < TILE ? w - t * TILE : TILE;
                double *dst = pk + (t * n + i) * TILE, *dsto = pk + (t * n + a->ne + i) * TILE;
                for (Py_ssize_t c = 0; c < TILE; c++) {
                    double p = c < have ? row[t * TILE + c] : 0.0, m = c < have && mir ? mir[t * TILE + c] : 0.0;
                    if (mir == NULL) {
                        dst[c] = p;
                    } else {
                        dst[c] = p + m;
                        dsto[c] = p - m;
                    }
                }
            }
        }
    }
}

/* ||y||^2 (from the packed tile p), c'Mc and the stores of one tile whose coefficients are in ct (K x TILE).
   c'Mc costs K (bw + 1) products (B-splines: bw = norder - 1), not K (K + 1) / 2.
   With a->shift, the shifted coefficients also go to dcol (K rows, stride CHUNK; zero past `have`), for the
   chunk's moments. */
static inline __attribute__((always_inline)) void
finish(const pass_t *a, const double *p, const double *ct, Py_ssize_t col, Py_ssize_t have, double *dcol)
{
    const Py_ssize_t K = a->K;
    const double *m2 = a->m2;
    v8d ss = {0};
    if (a->h > 0) { /* y_i^2 + y_{n-1-i}^2 = (e_i^2 + o_i^2) / 2 */
        for (Py_ssize_t i = 0; i < a->h; i++) {
            v8d e = LD(p + i * TILE), o = LD(p + (a->ne + i) * TILE);
            ss += e * e + o * o;
        }
        ss *= 0.5;
        if (a->ne > a->h) {
            v8d mid = LD(p + a->h * TILE);
            ss += mid * mid;
        }
    } else {
        for (Py_ssize_t i = 0; i < a->n; i++) {
            v8d v = LD(p + i * TILE);
            ss += v * v;
        }
    }
    /* c'Mc = sum_k c_k (M_kk c_k + sum_{l<k} 2 M_kl c_l) */
    v8d q = {0};
    for (Py_ssize_t k = 0; k < K; k++) {
        v8d ck = LD(ct + k * TILE);
        v8d mk = m2[k * K + k] * ck;
        for (Py_ssize_t l = k > a->bw ? k - a->bw : 0; l < k; l++) mk += m2[k * K + l] * LD(ct + l * TILE);
        q += ck * mk;
    }
    if (a->shift != NULL) {
        for (Py_ssize_t k = 0; k < K; k++) {
            v8d dk = LD(ct + k * TILE) - a->shift[k];
            for (Py_ssize_t c = have; c < TILE; c++) dk[c] = 0.0; /* past the last curve of a partial tile */
            ST(dcol + k * CHUNK, dk);
        }
    }
    double *coefs = a->coefs + col;
    if (have == TILE) {
        for (Py_ssize_t k = 0; k < K; k++) ST(coefs + k * a->ldc, LD(ct + k * TILE));
        ST(a->yy + col, ss);
        ST(a->quad + col, q);
    } else {
        for (Py_ssize_t c = 0; c < have; c++) {
            for (Py_ssize_t k = 0; k < K; k++) coefs[k * a->ldc + c] = ct[k * TILE + c];
            a->yy[col + c] = ss[c];
            a->quad[col + c] = q[c];
        }
    }
}

/* Banded: Phi'y for functions j .. j + g - 1 of two tiles, each over its support: 2 g independent chains. */
static inline __attribute__((always_inline)) void
support_sums(const pass_t *a, const double *p0, const double *p1, Py_ssize_t j, const int g, double *ct0, double *ct1)
{
    v8d s0[4], s1[4];
    const double *vals[4], *q0[4], *q1[4];
    for (int r = 0; r < g; r++) {
        const Py_ssize_t lo = (Py_ssize_t)a->blo[j + r];
        s0[r] = s1[r] = (v8d){0};
        vals[r] = a->bmap + (j + r) * a->blen;
        q0[r] = p0 + lo * TILE;
        q1[r] = p1 + lo * TILE;
    }
    for (Py_ssize_t i = 0; i < a->blen; i++)
        for (int r = 0; r < g; r++) {
            s0[r] += vals[r][i] * LD(q0[r] + i * TILE);
            s1[r] += vals[r][i] * LD(q1[r] + i * TILE);
        }
    for (int r = 0; r < g; r++) {
        ST(ct0 + (j + r) * TILE, s0[r]);
        ST(ct1 + (j + r) * TILE, s1[r]);
    }
}

/*
 * Banded: the coefficients of two tiles as B^-1 (Phi'y). Phi'y over each basis function's support only
 * (n norder products per curve for B-splines, against n K for the dense map), four functions at a time,
 * then the two triangular solves with B's banded Cholesky factor (2 K (lbw + 1) products). ct0, ct1: K x
 * TILE each.
 */
static inline __attribute__((always_inline)) void
banded2(const pass_t *a, const double *p0, const double *p1, double *ct0, double *ct1)
{
    const Py_ssize_t K = a->K, bw = a->lbw;
    for (Py_ssize_t j = 0; j < K; j += 4) {
        switch (K - j < 4 ? K - j : 4) {
        case 1: support_sums(a, p0, p1, j, 1, ct0, ct1); break;
        case 2: support_sums(a, p0, p1, j, 2, ct0, ct1); break;
        case 3: support_sums(a, p0, p1, j, 3, ct0, ct1); break;
        default: support_sums(a, p0, p1, j, 4, ct0, ct1);
        }
    }
    const double *lb = a->lband;
    /* the solves run down a chain: each unknown's nearest neighbour is subtracted last, so that the
       chain waits on one product per step */
    for (Py_ssize_t k = 0; k < K; k++) { /* L z = Phi'y */
        v8d z0 = LD(ct0 + k * TILE), z1 = LD(ct1 + k * TILE);
        for (Py_ssize_t d = bw < k ? bw : k; d >= 1; d--) {
            double l = lb[d * K + k - d];
            z0 -= l * LD(ct0 + (k - d) * TILE);
            z1 -= l * LD(ct1 + (k - d) * TILE);
        }
        ST(ct0 + k * TILE, z0 * a->linv[k]);
        ST(ct1 + k * TILE, z1 * a->linv[k]);
    }
    for (Py_ssize_t k = K - 1; k >= 0; k--) { /* L' c = z */
        v8d c0 = LD(ct0 + k * TILE), c1 = LD(ct1 + k * TILE);
        for (Py_ssize_t d = bw < K - 1 - k ? bw : K - 1 - k; d >= 1; d--) {
            double l = lb[d * K + k];
            c0 -= l * LD(ct0 + (k + d) * TILE);
            c1 -= l * LD(ct1 + (k + d) * TILE);
        }
        ST(ct0 + k * TILE, c0 * a->linv[k]);
        ST(ct1 + k * TILE, c1 * a->linv[k]);
    }
}

/* Folded: the coefficients of a tile from its even and odd parts, by the comb table. */
static inline __attribute__((always_inline)) void
combine(const pass_t *a, const double *ue, const double *uo, double *ct)
{
    for (Py_ssize_t k = 0; k < a->K; k++) {
        const double *r = a->comb + 4 * k;
        ST(ct + k * TILE, r[1] * LD(ue + (Py_ssize_t)r[0] * TILE) + r[3] * LD(uo + (Py_ssize_t)r[2] * TILE));
    }
}

/*
 * The pass over the b curves. pk: CHUNK * n doubles; ct: 2 K TILE doubles; folded, ue and uo: 2 ke TILE and
 * 2 ko TILE doubles (scratch, 64-byte aligned). With a->shift, also the moments of the coefficients, as
 * moments() gives them, into vacc (mom_vectors(K) vectors, zeroed), through d (K rounded up to GR rows x
 * CHUNK, zeroed): each chunk's coefficients are still in cache, so pca_fd's moments cost arithmetic but no
 * read of memory.
 */
MULTIVERSION static void
one_pass(const pass_t *a, double *pk, double *ct, double *ue, double *uo, double *d, double *vacc)
{
    const Py_ssize_t n = a->n, K = a->K, nb = (K + GR - 1) / GR;
    double *ct0 = ct, *ct1 = ct + K * TILE;
    for (Py_ssize_t j = 0; j < a->b; j += CHUNK) {
        Py_ssize_t w = a->b - j < CHUNK ? a->b - j : CHUNK;
        Py_ssize_t ntiles = (w + TILE - 1) / TILE;
        pack(a, j, w, pk);
        /* tiles in pairs; an odd last one (a partial chunk only) is paired with itself and stored once */
        for (Py_ssize_t t = 0; t < ntiles; t += 2) {
            int pair = t + 1 < ntiles;
            const double *p0 = pk + t * n * TILE, *p1 = pair ? p0 + n * TILE : p0;
            if (a->bmap != NULL) {
                banded2(a, p0, p1, ct0, ct1);
            } else if (a->h > 0) {
                product2(p0, p1, a->ne, a->mape, a->ke, ue, ue + a->ke * TILE);
                product2(p0 + a->ne * TILE, p1 + a->ne * TILE, a->h, a->mapo, a->ko, uo, uo + a->ko * TILE);
                combine(a, ue, uo, ct0);
                combine(a, ue + a->ke * TILE, uo + a->ko * TILE, ct1);
            } else {
                product2(p0, p1, n, a->mape, K, ct0, ct1);
            }
            Py_ssize_t col = j + t * TILE;
            Py_ssize_t have0 = w - t * TILE < TILE ? w - t * TILE : TILE;
            finish(a, p0, ct0, col, have0, d + t * TILE);
            if (pair) {
                Py_ssize_t have1 = w - (t + 1) * TILE < TILE ? w - (t + 1) * TILE : TILE;
                finish(a, p1, ct1, col + TILE, have1, d + (t + 1) * TILE);
            }
        }
        if (a->shift != NULL) gram_chunk(d, nb, CHUNK, ntiles * TILE, vacc);
    }
}

/*
 * pca_fd's moments of a block of coefficient vectors, without a shifted copy of them in memory:
 * x: (P, b) with row stride ldx (unit stride along the curves), shift: (P,); gram (P x P, row-major, lower
 * triangle filled) = sum_j (x_j - s)(x_j - s)', sums (P,) = sum_j (x_j - s).
 * d: P3 x MCHUNK and vacc: mom_vectors(P) vectors (scratch, 64-byte aligned).
 */
MULTIVERSION static void
moments(const double *x, Py_ssize_t P, Py_ssize_t ldx, Py_ssize_t b, const double *shift, double *gram, double *sums,
        double *restrict d, double *restrict vacc)
{
    const Py_ssize_t nb = (P + GR - 1) / GR;
    for (Py_ssize_t p = 0; p < mom_vectors(P); p++) ST(vacc + p * TILE, (v8d){0});
    memset(d, 0, sizeof(double) * (size_t)(nb * GR * MCHUNK));
    for (Py_ssize_t j = 0; j < b; j += MCHUNK) {
        Py_ssize_t w = b - j < MCHUNK ? b - j : MCHUNK;
        for (Py_ssize_t k = 0; k < P; k++) {
            const double *row = x + k * ldx + j;
            double *dst = d + k * MCHUNK;
            double s = shift[k];
            if (w == MCHUNK) {
                for (Py_ssize_t c = 0; c < MCHUNK; c += TILE) {
                    if (j + 2 * MCHUNK <= b) __builtin_prefetch(row + MCHUNK + c, 0, 1); /* the row's next chunk */
                    ST(dst + c, LD(row + c) - s);
                }
            } else {
                for (Py_ssize_t c = 0; c < MCHUNK; c++) dst[c] = c < w ? row[c] - s : 0.0;
            }
        }
        gram_chunk(d, nb, MCHUNK, (w + TILE - 1) / TILE * TILE, vacc);
    }
    mom_finish(vacc, P, gram, sums);
}

/*
 * pca_fd's scores of a block of coefficient vectors: out[j, h] = sum_k x[k, j] bmat[k, h] - offset[h],
 * x: (P, b) with row stride ldx (unit stride along the curves), bmat: (P, H) row-major,
 * out: element strides so (curves) and sh (harmonics). Vectors over 8 curves, at most
 * GROUP harmonics accumulated in registers at once.
 */
static inline __attribute__((always_inline)) void
score_group(const double *x, Py_ssize_t P, Py_ssize_t ldx, Py_ssize_t col, Py_ssize_t b, const double *bmat,
            Py_ssize_t H, Py_ssize_t h0, const int g, double *st)
{
    v8d acc[GROUP];
    for (int r = 0; r < g; r++) acc[r] = (v8d){0};
    for (Py_ssize_t k = 0; k < P; k++) {
        const double *row = x + k * ldx + col;
        if (col + 9 * TILE <= b) __builtin_prefetch(row + 8 * TILE, 0, 1);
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
        score_group(x, P, ldx, j, b, bmat, H, h0, x_, st); \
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

/* The views of arguments first .. first + size - 1, appended at v + *count; NULL with the exception set (and
   every view taken so far released) when one cannot be read. */
static Py_buffer *
take_group(PyObject **obj, Py_buffer *v, int *count, int first, int size, const char *const *names, const int *dims,
           const int *writes)
{
    Py_buffer *group = v + *count;
    if (get_all(obj + first, group, size, names + first, dims + first, writes + first) < 0) {
        for (int i = 0; i < *count; i++) PyBuffer_Release(&v[i]);
        return NULL;
    }
    *count += size;
    return group;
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
py_smooth_pass(PyObject *self, PyObject *args, PyObject *kwargs)
{
    (void)self;
    static char *kwlist[] = {"y",    "cmapt", "m2",    "coefs", "yy",   "quad", "bw",    "shift",
                             "gram", "sums",  "cmapo", "comb",  "bmap", "blo",  "lband", NULL};
    PyObject *o[14] = {NULL};
    Py_ssize_t bw;
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "OOOOOOn|OOOOOOOO:smooth_pass", kwlist, &o[0], &o[1], &o[2],
                                     &o[3], &o[4], &o[5], &bw, &o[6], &o[7], &o[8], &o[9], &o[10], &o[11], &o[12],
                                     &o[13]))
        return NULL;
    /* each optional group is given whole or not at all */
#define GIVEN(i) (o[i] != NULL && o[i] != Py_None)
    int with_moments = GIVEN(6) + GIVEN(7) + GIVEN(8), folded = GIVEN(9) + GIVEN(10);
    int banded = GIVEN(11) + GIVEN(12) + GIVEN(13);
#undef GIVEN
    if (with_moments % 3 != 0) {
        PyErr_SetString(PyExc_TypeError, "smooth_pass: give shift, gram and sums together, or none of them");
        return NULL;
    }
    if (folded % 2 != 0) {
        PyErr_SetString(PyExc_TypeError, "smooth_pass: give cmapo and comb together, or neither");
        return NULL;
    }
    if (banded % 3 != 0) {
        PyErr_SetString(PyExc_TypeError, "smooth_pass: give bmap, blo and lband together, or none of them");
        return NULL;
    }
    with_moments = with_moments > 0;
    folded = folded > 0;
    banded = banded > 0;
    if (banded && folded) {
        PyErr_SetString(PyExc_TypeError, "smooth_pass: a pass is banded (bmap) or folded (cmapo), not both");
        return NULL;
    }
    static const char *const names[14] = {"y",    "coefs", "yy",  "quad", "m2",   "cmapt", "cmapo",
                                           "comb", "bmap",  "blo", "lband", "shift", "gram", "sums"};
    static const int dims[14] = {2, 2, 1, 1, 2, 2, 2, 2, 2, 1, 2, 1, 2, 1};
    static const int writes[14] = {0, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1};
    /* in the order of names: the six always given, then the optional groups */
    PyObject *obj[14] = {o[0], o[3], o[4], o[5], o[2], o[1], o[9], o[10], o[11], o[12], o[13], o[6], o[7], o[8]};
    Py_buffer v[14];
    int count = 6;
    if (get_all(obj, v, 6, names, dims, writes) < 0) return NULL;
    /* the optional groups' views follow, each group's together: (cmapo, comb), (bmap, blo, lband), (shift, ...) */
    Py_buffer *vmo = NULL, *vbm = NULL, *vs = NULL;
    if (folded && (vmo = take_group(obj, v, &count, 6, 2, names, dims, writes)) == NULL) return NULL;
    if (banded && (vbm = take_group(obj, v, &count, 8, 3, names, dims, writes)) == NULL) return NULL;
    if (with_moments && (vs = take_group(obj, v, &count, 11, 3, names, dims, writes)) == NULL) return NULL;
    Py_buffer *vcomb = vmo ? vmo + 1 : NULL, *vblo = vbm ? vbm + 1 : NULL, *vlb = vbm ? vbm + 2 : NULL;
    Py_buffer *vg = vs ? vs + 1 : NULL, *vsum = vs ? vs + 2 : NULL;
    Py_buffer *vy = &v[0], *vc = &v[1], *vyy = &v[2], *vq = &v[3], *vm2 = &v[4], *vme = &v[5];
    pass_t a = {0};
    a.y = vy->buf;
    a.n = vy->shape[0];
    a.ldy = vy->strides[0] / 8;
    a.b = vy->shape[1];
    a.K = vc->shape[0];
    a.coefs = vc->buf;
    a.ldc = vc->strides[0] / 8;
    a.yy = vyy->buf;
    a.quad = vq->buf;
    a.m2 = vm2->buf;
    a.bw = bw;
    a.mape = vme->buf;
    a.ne = vme->shape[0];
    a.ke = vme->shape[1];
    Py_ssize_t K = a.K, n = a.n;
    double *combc = NULL, *bloc = NULL; /* private copies of the index tables */
    int bad_table = 0;
    int bad = vc->shape[1] != a.b || vyy->shape[0] != a.b || vq->shape[0] != a.b || n < 1 || K < 1 ||
              vm2->shape[0] != K || vm2->shape[1] != K || vm2->strides[0] != 8 * K || vme->strides[0] != 8 * a.ke;
    if (folded) {
        a.h = n / 2;
        a.mapo = vmo->buf;
        a.ko = vmo->shape[1];
        a.comb = vcomb->buf;
        bad = bad || n < 2 || a.ne != n - a.h || vmo->shape[0] != a.h || vmo->strides[0] != 8 * a.ko ||
              vcomb->shape[0] != K || vcomb->shape[1] != 4 || vcomb->strides[0] != 32 || (a.ke < 1 && a.ko < 1);
        if (!bad) { /* a private copy: checked here, it is what the pass reads after the GIL is released */
            combc = malloc(sizeof(double) * 4 * (size_t)K);
            if (combc == NULL) {
                release(v, count, 0);
                return PyErr_NoMemory();
            }
            memcpy(combc, vcomb->buf, sizeof(double) * 4 * (size_t)K);
            a.comb = combc;
        }
        for (Py_ssize_t k = 0; !bad && k < K; k++) { /* every index names a row of its part */
            const double *r = a.comb + 4 * k;
            bad_table = !(r[0] >= 0 && r[0] < (a.ke > 0 ? a.ke : 1) && r[0] == (double)(Py_ssize_t)r[0] &&
                          r[2] >= 0 && r[2] < (a.ko > 0 ? a.ko : 1) && r[2] == (double)(Py_ssize_t)r[2] &&
                          (a.ke > 0 || r[1] == 0) && (a.ko > 0 || r[3] == 0));
            bad = bad_table;
        }
    } else {
        bad = bad || a.ne != n || a.ke != K;
    }
    if (banded) {
        a.bmap = vbm->buf;
        a.blen = vbm->shape[1];
        a.blo = vblo->buf;
        a.lband = vlb->buf;
        a.lbw = vlb->shape[0] - 1;
        bad = bad || vbm->shape[0] != K || vbm->strides[0] != 8 * a.blen || a.blen < 1 || a.blen > n ||
              vblo->shape[0] != K || vlb->shape[1] != K || vlb->strides[0] != 8 * K || a.lbw >= K;
        if (!bad) { /* a private copy, as comb's */
            bloc = malloc(sizeof(double) * (size_t)K);
            if (bloc == NULL) {
                free(combc);
                release(v, count, 0);
                return PyErr_NoMemory();
            }
            memcpy(bloc, vblo->buf, sizeof(double) * (size_t)K);
            a.blo = bloc;
        }
        for (Py_ssize_t k = 0; !bad && k < K; k++) { /* each support inside the points, each pivot positive */
            double lo = a.blo[k];
            bad_table = !(lo >= 0 && lo <= (double)(n - a.blen) && lo == (double)(Py_ssize_t)lo && a.lband[k] > 0);
            bad = bad_table;
        }
    }
    if (with_moments) {
        a.shift = vs->buf;
        bad = bad || vs->shape[0] != K || vg->shape[0] != K || vg->shape[1] != K || vg->strides[0] != 8 * K ||
              vsum->shape[0] != K;
    }
    if (bad_table) {
        PyErr_SetString(PyExc_ValueError,
                        "smooth_pass: comb's indices must be whole and name rows of the even and odd maps (weight 0 "
                        "where a part is empty), blo's starts whole in [0, n - blen], and lband's diagonal positive");
        free(combc);
        free(bloc);
        return release(v, count, 0);
    }
    if (bad) {
        free(combc);
        free(bloc);
        PyErr_SetString(PyExc_ValueError,
                        "smooth_pass: shapes must be y (n, b), coefs (K, b), yy and quad (b,), m2 (K, K) and cmapt "
                        "(n, K) row-major; folded, cmapt (n - n // 2, ke), cmapo (n // 2, ko) and comb (K, 4) "
                        "row-major; banded, bmap (K, blen <= n), blo (K,) and lband (lbw + 1 <= K, K) row-major; "
                        "with moments, shift (K,), gram (K, K) row-major and sums (K,)");
        return release(v, count, 0);
    }
    if (bw < 0 || bw >= K) {
        free(combc);
        free(bloc);
        PyErr_Format(PyExc_ValueError, "smooth_pass: bw must be between 0 and K - 1 = %zd, got %zd", K - 1, bw);
        return release(v, count, 0);
    }
    /* 64-byte aligned: a tile's row is one cache line (unaligned, every load would span two) */
    double *pk = aligned_alloc(64, sizeof(double) * CHUNK * (size_t)n);
    double *ct = aligned_alloc(64, sizeof(double) * 2 * TILE * (size_t)K);
    double *ue = NULL, *uo = NULL, *d = NULL, *vacc = NULL, *linv = NULL;
    int ok = pk != NULL && ct != NULL;
    if (ok && banded) {
        linv = malloc(sizeof(double) * (size_t)K);
        ok = linv != NULL;
        for (Py_ssize_t k = 0; ok && k < K; k++) linv[k] = 1.0 / a.lband[k];
        a.linv = linv;
    }
    if (ok && folded) {
        ue = aligned_alloc(64, sizeof(double) * 2 * TILE * (size_t)(a.ke > 0 ? a.ke : 1));
        uo = aligned_alloc(64, sizeof(double) * 2 * TILE * (size_t)(a.ko > 0 ? a.ko : 1));
        ok = ue != NULL && uo != NULL;
        if (ok) { /* a part with no coefficients is read with weight 0 */
            memset(ue, 0, sizeof(double) * 2 * TILE * (size_t)(a.ke > 0 ? a.ke : 1));
            memset(uo, 0, sizeof(double) * 2 * TILE * (size_t)(a.ko > 0 ? a.ko : 1));
        }
    }
    if (ok && with_moments) {
        size_t dsize = sizeof(double) * (size_t)((K + GR - 1) / GR * GR * CHUNK);
        size_t vsize = sizeof(double) * TILE * (size_t)mom_vectors(K);
        d = aligned_alloc(64, dsize);
        vacc = aligned_alloc(64, vsize);
        ok = d != NULL && vacc != NULL;
        if (ok) {
            memset(d, 0, dsize);
            memset(vacc, 0, vsize);
        }
    }
    if (ok) {
        Py_BEGIN_ALLOW_THREADS
        one_pass(&a, pk, ct, ue, uo, d, vacc);
        if (with_moments) mom_finish(vacc, K, vg->buf, vsum->buf);
        Py_END_ALLOW_THREADS
    } else {
        PyErr_NoMemory();
    }
    free(pk);
    free(ct);
    free(ue);
    free(uo);
    free(d);
    free(vacc);
    free(linv);
    free(combc);
    free(bloc);
    return release(v, count, ok);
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
    double *d = aligned_alloc(64, sizeof(double) * (size_t)((P + GR - 1) / GR * GR * MCHUNK));
    double *acc = aligned_alloc(64, sizeof(double) * TILE * (size_t)mom_vectors(P));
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
    {"smooth_pass", (PyCFunction)(void (*)(void))py_smooth_pass, METH_VARARGS | METH_KEYWORDS,
     "smooth_pass(y, cmapt, m2, coefs, yy, quad, bw, shift=None, gram=None, sums=None, cmapo=None, comb=None, "
     "bmap=None, blo=None, lband=None): "
     "coefs = cmapt.T @ y, yy = ||y||^2 and quad = c'Mc per column, from one read of y (m2: the lower triangle of "
     "M, off-diagonal doubled, bandwidth bw). With shift, gram and sums, also moments(coefs, shift, gram, sums); "
     "with cmapo and comb, folded over the mirror pairs of points (cmapt then maps their sums, cmapo their "
     "differences, comb combines the two); with bmap, blo and lband, banded: coefs = B^-1 (Phi'y) with Phi's "
     "columns on their supports (bmap, blo) and B's banded Cholesky factor (lband). Releases the GIL."},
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
