// raster/scanline.cl -- span-parallel scanline polygon fill: binary and exact-area coverage.
//
// The lecture notes' "ordered fill" (docs/lectures.md, Filling, steps 1-9) in parallel form.
// The host builds the edge table (every non-horizontal edge once, oriented top to bottom with
// its direction d = +1 when the contour runs down, -1 when it runs up) sorted by Y. The rows
// are cut into bands; one work-item per band runs that algorithm over its rows: it keeps the
// active edge table (steps 4-5: edges added on the row they start, step 9: dropped on the row
// they end; a band starts from the edges already active on its first row), computes the
// crossings of the active edges only, sorts them (insertion sort on the previous row's order:
// O(n) per row unless the order changes much, heapsort then) and fills the spans (step 7). No
// edge is ever tested against a row it does not cross, and no atomics are used: the result is
// deterministic.
//
// Pixel (r, c) covers [c, c+1) x [r, r+1); its centre is (c + 0.5, r + 0.5).
//
// Binary mode (scanline_fill_spans): row r is sampled at
// sy = r + 0.5. An edge (xt, yt) -> (xb, yb) crosses it when yt <= sy < yb (half-open: a
// centre on a vertex belongs to the edge below it), at
//     x = (xt (yb - sy) + xb (sy - yt)) / (yb - yt)        (tl_raster_cross_x)
// the lecture notes' edge coherence x[i+1] = x[i] + 1/k evaluated afresh on each row, so no
// error accumulates along the edge, in this exact form and order (FP contraction off) so that
// an edge shared by two polygons gives the same x in both, and edges on one line the same x
// (exactly, for vertices on a moderate binary grid: see raster/common.cl). The crossing becomes the first
// column whose centre is at or right of it, k = ceil(x - 0.5): the pixel centres c + 0.5 >= x
// are right of it. The winding number of pixel c is the sum of d over crossings with k <= c,
// and the pixel is inside when it is non-zero (nonzero rule) or odd (even-odd rule). Together
// this is the top-left rule: a centre exactly on a left or top edge is inside, on a right or
// bottom edge outside, so polygons sharing an edge own each pixel on it exactly once.
// Horizontal edges never enter the table (step 6): the centres on them are decided by the
// half-open rule of the edges they join.
//
// Coverage mode (scanline_cover_spans): the value of pixel (r, c) is
// the exact area of ([c, c+1) x [r, r+1)) intersected with the filled region {rule(w) != 0},
// in [0, 1]. Per row strip [r, r+1) the strip's pieces of edges (pre-clipped on the host to
// x in [0, cols], y in [0, rows], which changes no coverage of any pixel) are grouped into
// clusters separated by at least one column that no piece touches (so pieces meeting at a
// vertex share a cluster even when rounding parts them); a vertical line between two clusters
// crosses no edge, so the winding number W left of a cluster is constant over the strip, and
// is summed from the pieces that span the strip's middle. Inside a cluster
// the strip is swept in Y between events (piece ends, and crossings of two pieces found from
// inversions of their order, Bentley-Ottmann style): between events the pieces have a fixed
// left-to-right order, the winding number between neighbours is known, and each piece gets the
// weight s = rule(w_right) - rule(w_left) in {-1, 0, 1}. The coverage is then
//     cov(c) = sum over pieces of s * integral over the piece's y of clamp(c + 1 - x(y), 0, 1) dy,
// which equals the area of the filled part of the pixel exactly (the sum telescopes into the
// filled gaps between neighbouring pieces). The integral of a linear piece from xl to xr over
// height h is h * (R(c + 1) - R(c)) with R(u) = E[max(u - X, 0)], X uniform on [xl, xr]:
//     R(u) = 0 (u <= xl), (u - xl)^2 / (2 (xr - xl)) (xl < u < xr), u - (xl + xr) / 2 (u >= xr).
// Each pixel's term is rounded to fixed point (2^-28) and added as a difference to a per-row
// delta buffer (the canvas row itself, as 32-bit integers with wrap-around), whose prefix sum
// gives the coverage. Integer sums do not depend on the order of the terms, so the result
// does not depend on work-item or edge order, and two abutting polygons' coverages add up to
// their union's to within 2^-27 per edge (no conflation seams). Precision: geometry in double
// (TL_RASTER_FP64), coverage error below 1e-7 per pixel for ordinary inputs.

#include "raster/common.cl"

#define TL_COVER_ONE 268435456.0  // 2^28: fixed-point unit of coverage

// ---- public device functions -------------------------------------------------------------

// 1 when winding number w is inside under the rule (non-zero, or odd), else 0.
static inline int tl_raster_inside(int w, int evenodd) { return evenodd ? (w & 1) : (w != 0); }

// ---- private helpers ----------------------------------------------------------------------

// x of a coverage piece (x0, y0, y1, slope) at height y.
static inline rreal _tl_piece_x(rreal4 e, rreal y) { return e.x + (y - e.y) * e.w; }

static inline int _tl_round_fixed(rreal v) { return (int)(v + (v >= (rreal)0 ? (rreal)0.5 : (rreal)-0.5)); }

// E[max(u - X, 0)] for X uniform on [xl, xr] (a point mass when w = xr - xl = 0).
static inline rreal _tl_ramp_mean(rreal u, rreal xl, rreal xr, rreal w)
{
    if (u <= xl) return (rreal)0;
    if (u >= xr) return u - (rreal)0.5 * (xl + xr);
    rreal t = u - xl;
    return t * t / (w + w);
}

// Adds s * (coverage of the part of a piece between heights y0 < y1) to the row's deltas.
static inline void _tl_cover_emit(__global uint* acc, int cols, rreal4 e, int s, rreal y0, rreal y1)
{
    if (s == 0 || !(y1 > y0)) return;
    rreal xa = _tl_piece_x(e, y0), xb = _tl_piece_x(e, y1);
    rreal fc = (rreal)cols;
    rreal xl = xa < xb ? xa : xb, xr = xa < xb ? xb : xa;
    xl = xl < (rreal)0 ? (rreal)0 : (xl > fc ? fc : xl);
    xr = xr < (rreal)0 ? (rreal)0 : (xr > fc ? fc : xr);
    int c0 = (int)xl;
    if (c0 >= cols) return;
    int c1 = (int)xr;
    if (c1 > cols - 1) c1 = cols - 1;
    rreal scale = (rreal)s * (y1 - y0) * (rreal)TL_COVER_ONE;
    if (c1 == c0) {  // inside one column: the trapezoid right of it, then the full height
        int v = _tl_round_fixed(scale * ((rreal)(c0 + 1) - (rreal)0.5 * (xl + xr)));
        acc[c0] += (uint)v;
        if (c0 + 1 < cols) acc[c0 + 1] += (uint)(_tl_round_fixed(scale) - v);
        return;
    }
    rreal w = xr - xl;
    rreal rprev = _tl_ramp_mean((rreal)c0, xl, xr, w);
    int prev = 0;
    for (int c = c0; c <= c1; ++c) {
        rreal rnext = _tl_ramp_mean((rreal)(c + 1), xl, xr, w);
        int v = _tl_round_fixed(scale * (rnext - rprev));
        acc[c] += (uint)(v - prev);
        prev = v;
        rprev = rnext;
    }
    if (c1 + 1 < cols) acc[c1 + 1] += (uint)(_tl_round_fixed(scale) - prev);
}

// Piece j before piece k in the order (k1, k2, edge id)?
static inline int _tl_piece_less(int j, int k, __global const rreal* k1, __global const rreal* k2,
                          __global const int* pe)
{
    if (k1[j] != k1[k]) return k1[j] < k1[k];
    if (k2[j] != k2[k]) return k2[j] < k2[k];
    return pe[j] < pe[k];
}

static inline void _tl_piece_sift(__global int* a, int root, int end, __global const rreal* k1,
                           __global const rreal* k2, __global const int* pe)
{
    int v = a[root];
    for (;;) {
        int child = 2 * root + 1;
        if (child >= end) break;
        if (child + 1 < end && _tl_piece_less(a[child], a[child + 1], k1, k2, pe)) ++child;
        if (!_tl_piece_less(v, a[child], k1, k2, pe)) break;
        a[root] = a[child];
        root = child;
    }
    a[root] = v;
}

// Sorts the piece ids a[0..n) by (k1, k2, edge id): heapsort when the list is far from sorted
// (full), insertion sort when it is nearly sorted (the order changes little between events).
static inline void _tl_piece_sort(__global int* a, int n, int full, __global const rreal* k1,
                           __global const rreal* k2, __global const int* pe)
{
    if (full && n > 24) {
        for (int s = n / 2 - 1; s >= 0; --s) _tl_piece_sift(a, s, n, k1, k2, pe);
        for (int end = n - 1; end > 0; --end) {
            int t = a[0];
            a[0] = a[end];
            a[end] = t;
            _tl_piece_sift(a, 0, end, k1, k2, pe);
        }
        return;
    }
    for (int i = 1; i < n; ++i) {
        int v = a[i];
        int j = i - 1;
        while (j >= 0 && _tl_piece_less(v, a[j], k1, k2, pe)) {
            a[j + 1] = a[j];
            --j;
        }
        a[j + 1] = v;
    }
}

// Sweeps the active pieces act[0..na) of a cluster over [ylo, yhi], a Y range in which no
// piece starts or ends: orders them, splits the range at crossings, and gives every piece its
// weight s, emitting a piece's coverage whenever its weight changes.
static inline void _tl_cover_sweep(__global uint* acc, int cols, int evenodd, int W, rreal ylo,
                            rreal yhi, __global int* act, int na, int full,
                            __global const int* pe, __global const rreal4* edge,
                            __global const int* edir, __global rreal* k1, __global rreal* k2,
                            __global int* scur, __global rreal* yop)
{
    long cap = 4L * (long)na * (long)na + 16L;
    for (long steps = 0;; ++steps) {
        for (int m = 0; m < na; ++m) {
            int j = act[m];
            rreal4 e = edge[pe[j]];
            k1[j] = _tl_piece_x(e, ylo);
            k2[j] = _tl_piece_x(e, yhi);
        }
        _tl_piece_sort(act, na, full, k1, k2, pe);
        full = 0;
        rreal ynext = yhi;
        for (int m = 0; m + 1 < na;) {
            int ja = act[m], jb = act[m + 1];
            if (k2[ja] > k2[jb]) {
                // ordered at ylo, inverted at yhi: the two pieces cross in (ylo, yhi]
                rreal d0 = k1[jb] - k1[ja], d1 = k2[ja] - k2[jb];
                rreal yc = ylo + (yhi - ylo) * (d0 / (d0 + d1));
                if (!(yc > ylo)) {
                    // they cross at ylo to within rounding: swap now (each swap removes
                    // one inversion at yhi, so this terminates)
                    act[m] = jb;
                    act[m + 1] = ja;
                    if (m > 0) --m;
                    continue;
                }
                if (yc < ynext) ynext = yc;
            }
            ++m;
        }
        int w = W;
        for (int m = 0; m < na; ++m) {
            int j = act[m];
            int d = edir[pe[j]];
            int s = tl_raster_inside(w + d, evenodd) - tl_raster_inside(w, evenodd);
            w += d;
            if (s != scur[j]) {
                _tl_cover_emit(acc, cols, edge[pe[j]], scur[j], yop[j], ylo);
                scur[j] = s;
                yop[j] = ylo;
            }
        }
        if (!(ynext < yhi) || steps >= cap) break;
        ylo = ynext;
    }
}

// Processes one cluster (positions [ka, kb) of the strip's active list, sorted by column) and
// returns the winding number right of it. Per-position state: sya/syb the piece's Y extent in
// the strip, k1/k2 sort keys, scur its current weight, yop where that weight began.
static inline int _tl_cover_cluster(__global uint* acc, int cols, int evenodd, int W, rreal ys,
                             int ka, int kb, __global const int* pe,
                             __global const rreal4* edge, __global const int* edir,
                             __global int* so, __global int* sact, __global rreal* k1,
                             __global rreal* k2, __global const rreal* sya,
                             __global const rreal* syb, __global int* scur, __global rreal* yop)
{
    rreal ye = ys + (rreal)1, ymid = ys + (rreal)0.5;
    int right = W;
    int np = 0;
    __global int* S = so + ka;
    __global int* A = sact + ka;
    int whole = 1;  // every piece spans the whole strip
    for (int j = ka; j < kb; ++j) {
        int d = edir[pe[j]];
        if (d == 0) continue;  // horizontal edges only join clusters
        if (sya[j] <= ymid && ymid < syb[j]) right += d;
        whole &= (sya[j] == ys && syb[j] == ye) ? 1 : 0;
        S[np++] = j;
    }
    if (np == 0) return right;
    if (np == 1) {  // alone in its columns: one weight over its whole extent
        int j = S[0], d = edir[pe[j]];
        int w = tl_raster_inside(W + d, evenodd) - tl_raster_inside(W, evenodd);
        _tl_cover_emit(acc, cols, edge[pe[j]], w, sya[j], syb[j]);
        return right;
    }
    if (whole) {  // no event inside the strip: one order, unless two pieces cross
        for (int m = 0; m < np; ++m) {
            int j = S[m];
            rreal4 e = edge[pe[j]];
            k1[j] = _tl_piece_x(e, ys);
            k2[j] = _tl_piece_x(e, ye);
        }
        _tl_piece_sort(S, np, np > 8, k1, k2, pe);
        int crossing = 0;
        for (int m = 0; m + 1 < np; ++m) crossing |= k2[S[m]] > k2[S[m + 1]];
        if (!crossing) {
            int w = W;
            for (int m = 0; m < np; ++m) {
                int j = S[m], d = edir[pe[j]];
                int sw = tl_raster_inside(w + d, evenodd) - tl_raster_inside(w, evenodd);
                w += d;
                _tl_cover_emit(acc, cols, edge[pe[j]], sw, ys, ye);
            }
            return right;
        }
    }
    _tl_piece_sort(S, np, 1, sya, sya, pe);  // start order
    int na = 0, nx = 0, added = 0;
    rreal y = ys;
    for (;;) {
        while (nx < np && sya[S[nx]] <= y) {
            int j = S[nx++];
            A[na++] = j;
            scur[j] = 0;
            yop[j] = y;
            ++added;
        }
        if (na == 0) {
            if (nx >= np) break;
            y = sya[S[nx]];
            continue;
        }
        rreal yev = ye;
        if (nx < np && sya[S[nx]] < yev) yev = sya[S[nx]];
        for (int m = 0; m < na; ++m) {
            rreal yb = syb[A[m]];
            if (yb < yev) yev = yb;
        }
        _tl_cover_sweep(acc, cols, evenodd, W, y, yev, A, na, added > 8, pe, edge, edir, k1,
                        k2, scur, yop);
        added = 0;
        y = yev;
        int kept = 0;
        for (int m = 0; m < na; ++m) {
            int j = A[m];
            if (syb[j] <= y) {
                _tl_cover_emit(acc, cols, edge[pe[j]], scur[j], yop[j], syb[j]);
            } else {
                A[kept++] = j;
            }
        }
        na = kept;
        if (na == 0 && nx >= np) break;
    }
    return right;
}

// Column range [a, b] (clamped to the canvas) of item e's part in strip [ys, ys + 1), and
// its Y extent there.
static inline int2 _tl_cover_columns(rreal4 g, int d, rreal ys, int cols, rreal* ya, rreal* yb)
{
    rreal xl, xr;
    if (d != 0) {
        rreal ye = ys + (rreal)1;
        *ya = g.y > ys ? g.y : ys;
        *yb = g.z < ye ? g.z : ye;
        rreal xa = _tl_piece_x(g, *ya), xb = _tl_piece_x(g, *yb);
        xl = xa < xb ? xa : xb;
        xr = xa < xb ? xb : xa;
    } else {  // horizontal edge: (xmin, y, y, xmax)
        *ya = g.y;
        *yb = g.y;
        xl = g.x;
        xr = g.w;
    }
    rreal fc = (rreal)cols;
    xl = xl < (rreal)0 ? (rreal)0 : (xl > fc ? fc : xl);
    xr = xr < (rreal)0 ? (rreal)0 : (xr > fc ? fc : xr);
    return (int2)(min((int)xl, cols - 1), min((int)xr, cols - 1));
}

// ---- kernels ------------------------------------------------------------------------------
// Common arguments of the band kernels (see tl_raster_aet_advance in raster/common.cl):
// band_rows rows per band, bands band0 .. band0 + nbands - 1; range, row_start, init_off,
// init_cnt, init_ids the edge table and the bands' init lists; act_off the start of each
// band's scratch in act/key (and the other per-position scratch arrays).

// Binary fill: paints the spans whose winding number passes the rule with `value` (ch floats
// per pixel). Pixels outside the spans are left as they are (the host passes a zero canvas or
// the caller's `out`). edge: (xt, yt, xb, yb) per edge.
__kernel void scanline_fill_spans(__global float* canvas, int rows, int cols, int ch,
                                  int band_rows, int band0, int nbands,
                                  __global const rreal4* edge, __global const int* edir,
                                  __global const int2* range, __global const int* row_start,
                                  __global const int* init_off, __global const int* init_cnt,
                                  __global const int* init_ids, __global const int* act_off,
                                  __global int* act, __global int* key, int evenodd,
                                  __global const float* value)
{
    int b = get_global_id(0);
    if (b >= nbands) return;
    int band = band0 + b;
    int r0 = band * band_rows, r1 = min(r0 + band_rows, rows);
    act += act_off[band];
    key += act_off[band];
    int n = tl_raster_aet_begin(act, key, init_ids, init_off[band], init_cnt[band]);
    int full = 1;
    float v0 = value[0];
    rreal lo = (rreal)-1, hi = (rreal)(cols + 1);
    for (int r = r0; r < r1; ++r) {
        int appended;
        n = tl_raster_aet_advance(act, key, n, r, range, row_start, &appended);
        if (n == 0) continue;
        rreal sy = (rreal)r + (rreal)0.5;
        int sorted = 1, prev = -1;
        for (int q = 0; q < n; ++q) {
            int e = act[q];
            rreal4 g = edge[e];
            rreal x = tl_raster_cross_x(g.x, g.y, g.z, g.w, sy);
            x = x < lo ? lo : (x > hi ? hi : x);
            int k = tl_raster_ceil_int(x - (rreal)0.5);
            k = k < 0 ? 0 : (k > cols ? cols : k);
            int kk = (k << 1) | (edir[e] > 0 ? 1 : 0);
            sorted &= kk >= prev;  // ties in key need no order: spans between them are empty
            prev = kk;
            key[q] = kk;
        }
        if (!sorted) tl_raster_sort_pairs(key, act, n, full || appended > 16);
        full = 0;
        __global float* row = canvas + (size_t)r * (size_t)cols * (size_t)ch;
        int w = 0, pos = 0;
        for (int j = 0; j <= n; ++j) {
            int c = cols, kk = 0;
            if (j < n) {
                kk = key[j];
                c = kk >> 1;
            }
            if (c > pos) {
                if (tl_raster_inside(w, evenodd)) {
                    if (ch == 1) {
                        for (int x = pos; x < c; ++x) row[x] = v0;
                    } else {
                        for (int x = pos; x < c; ++x)
                            for (int q = 0; q < ch; ++q) row[x * ch + q] = value[q];
                    }
                }
                pos = c;
            }
            if (j < n) w += (kk & 1) ? 1 : -1;
        }
    }
}

// Coverage: exact-area coverage (see the header) times `value`, written into the canvas rows.
// The canvas must be zero on entry; each row serves as its own fixed-point delta buffer
// first. edge: pieces (x0, y0, y1, slope), or (xmin, y, y, xmax) for horizontal edges
// (edir 0). The scratch arrays hold one element per active-list position.
__kernel void scanline_cover_spans(__global uint* canvas, int rows, int cols, int band_rows,
                                   int band0, int nbands, __global const rreal4* edge,
                                   __global const int* edir, __global const int2* range,
                                   __global const int* row_start, __global const int* init_off,
                                   __global const int* init_cnt, __global const int* init_ids,
                                   __global const int* act_off, __global int* act,
                                   __global int* key, int evenodd, float value,
                                   __global int* sb, __global int* so, __global int* sact,
                                   __global rreal* k1, __global rreal* k2, __global rreal* sya,
                                   __global rreal* syb, __global int* scur, __global rreal* yop)
{
    int b = get_global_id(0);
    if (b >= nbands) return;
    int band = band0 + b;
    int r0 = band * band_rows, r1 = min(r0 + band_rows, rows);
    int base = act_off[band];
    act += base;
    key += base;
    sb += base;
    so += base;
    sact += base;
    k1 += base;
    k2 += base;
    sya += base;
    syb += base;
    scur += base;
    yop += base;
    int n = tl_raster_aet_begin(act, key, init_ids, init_off[band], init_cnt[band]);
    int full = 1;
    for (int r = r0; r < r1; ++r) {
        int appended;
        n = tl_raster_aet_advance(act, key, n, r, range, row_start, &appended);
        if (n == 0) continue;
        rreal ys = (rreal)r, ya, yb;
        int cmin = cols, cmax = 0;
        for (int pass = 0; pass < 2; ++pass) {
            // pass 0 computes the columns in the order kept from the row above; only when
            // that order no longer holds are the pieces sorted and pass 1 recomputes them
            int sorted = 1, prev = -1;
            for (int q = 0; q < n; ++q) {
                int e = act[q];
                int2 ab = _tl_cover_columns(edge[e], edir[e], ys, cols, &ya, &yb);
                key[q] = ab.x;
                sya[q] = ya;
                syb[q] = yb;
                sb[q] = ab.y;
                sorted &= ab.x >= prev;
                prev = ab.x;
                // one column of margin each side: rounding of x inside the strip may reach it
                cmin = min(cmin, ab.x - 1);
                cmax = max(cmax, ab.y + 2);
            }
            if (sorted) break;
            tl_raster_sort_pairs(key, act, n, full || appended > 16);
            full = 0;
        }
        full = 0;
        cmin = max(cmin, 0);
        cmax = min(cmax, cols - 1);
        __global uint* acc = canvas + (size_t)r * (size_t)cols;
        for (int c = cmin; c <= cmax; ++c) acc[c] = 0u;
        int W = 0;
        for (int m = 0; m < n;) {
            int ka = m;
            int reach = sb[m];
            // a new cluster only across a whole empty column: pieces that touch (at a
            // vertex, up to rounding) always share one, so a vertical line between two
            // clusters really crosses no edge
            for (++m; m < n && key[m] <= reach + 1; ++m) reach = max(reach, sb[m]);
            W = _tl_cover_cluster(acc, cols, evenodd, W, ys, ka, m, act, edge, edir, so, sact, k1,
                                  k2, sya, syb, scur, yop);
        }
        const float unit = value * (float)(1.0 / TL_COVER_ONE);
        uint sum = 0u;
        for (int c = cmin; c <= cmax; ++c) {
            sum += acc[c];
            int v = (int)sum;
            v = v < 0 ? 0 : (v > (int)TL_COVER_ONE ? (int)TL_COVER_ONE : v);
            acc[c] = as_uint((float)v * unit);
        }
        if (sum != 0u) {  // the rest of the row has the last coverage (else it stays zero)
            int v = (int)sum;
            v = v < 0 ? 0 : (v > (int)TL_COVER_ONE ? (int)TL_COVER_ONE : v);
            float tail = (float)v * unit;
            for (int c = cmax + 1; c < cols; ++c) acc[c] = as_uint(tail);
        }
    }
}
