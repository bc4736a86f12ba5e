// filter/tile.cl -- vector loads/stores and tile staging shared by the filter kernels.
//
// The materialising filters (the lecture notes' smoothing, blur, edge detection, averaging)
// read each input pixel many times (2r + 1 taps per pass). Every filter kernel therefore
// stages the input tile it needs, halo included, into local memory once: tl_filter_stage
// applies the border mode there, and only there, so the inner loops are branch-free and
// every mode (wrap included) costs the same. The halo pixels are the only ones read twice
// from global memory (by neighbouring work-groups).
//
// The program defines TL_W, TL_REAL_DOUBLE, TL_COORD_DOUBLE and TL_FAST (common/types.cl).

#include "common/types.cl"
#include "common/border.cl"

// Unaligned vector access. PoCL compiles vloadn/vstoren as a per-element sequence, several
// times slower in a blur (measured: docs/performance.md), whereas a vector type whose
// alignment is lowered to its element's gives one unaligned vector move.
#if TL_W == 1
#define TL_VLOAD_L(p) (*(p))
#define TL_VLOAD_G(p) (*(p))
#define TL_VSTORE_L(v, p) (*(p) = (v))
#define TL_VSTORE_G(v, p) (*(p) = (v))
#define TL_VSTORE_P(v, p) (*(p) = (v))
#else
typedef realv __attribute__((aligned(sizeof(real_t)))) tl_realv_u;
#define TL_VLOAD_L(p) (*(__local const tl_realv_u *)(p))
#define TL_VLOAD_G(p) (*(__global const tl_realv_u *)(p))
#define TL_VSTORE_L(v, p) (*(__local tl_realv_u *)(p) = (v))
#define TL_VSTORE_G(v, p) (*(__global tl_realv_u *)(p) = (v))
#define TL_VSTORE_P(v, p) (*(tl_realv_u *)(p) = (v))
#endif

// Round n up to a multiple of TL_W (the pitch of a staged tile).
#define TL_PITCH(n) (((n) + TL_W - 1) / TL_W * TL_W)

// ---- public device functions --------------------------------------------------------------

// Copy rows [sy0, sy0 + srows) x columns [sx0, sx0 + scols) of the (rows x cols) plane `src`
// into `dst` (row pitch dp >= scols, a multiple of TL_W; columns [scols, dp) are zeroed so
// that whole-vector arithmetic on them stays cheap and finite). Indices outside the plane
// read what `mode` says (common/border.cl); cval for TL_BORDER_CONSTANT. Work-item `lid` of
// `nl` copies rows lid, lid + nl, ...; the caller puts a barrier after it.
static inline void tl_filter_stage(__local real_t *dst, const int dp, const int srows, const int scols,
                            __global const real_t *src, const int rows, const int cols,
                            const int sy0, const int sx0, const int mode, const real_t cval,
                            const int lid, const int nl)
{
    const int inside = sx0 >= 0 && sx0 + scols <= cols;
    for (int s = lid; s < srows; s += nl) {
        const int iy = tl_border_index(sy0 + s, rows, mode);
        __local real_t *d = dst + s * dp;
        int j = 0;
        if (iy < 0) {
            for (; j < scols; ++j)
                d[j] = cval;
        } else {
            __global const real_t *row = src + (long)iy * cols;
            if (inside) {
                __global const real_t *from = row + sx0;
                for (; j + TL_W <= scols; j += TL_W)
                    TL_VSTORE_L(TL_VLOAD_G(from + j), d + j);
                for (; j < scols; ++j)
                    d[j] = from[j];
            } else {
                for (; j < scols; ++j) {
                    const int ix = tl_border_index(sx0 + j, cols, mode);
                    d[j] = ix < 0 ? cval : row[ix];
                }
            }
        }
        for (; j < dp; ++j)
            d[j] = (real_t)0;
    }
}

// Where a work-group's tile lies: tile_rows x (local size 0 * TL_W) outputs from (r0, c0),
// computed from the staged block of input rows [sy0, ...) and columns [sx0, sx0 + scols)
// with row pitch `pitch`.
typedef struct {
    int lx, ly;     // local id (lx: the strip of TL_W outputs)
    int gx, gy;     // local size
    int r0, c0;     // the tile's first output row and column
    int scols;      // staged columns: the tile's width plus halo_cols
    int pitch;      // TL_PITCH(scols)
    int sy0, sx0;   // input position of the staged block's first pixel
} tl_filter_tile;

// Stage this work-group's tile of `src` (one plane, rows x cols): tile_rows + halo_rows rows
// and tile width + halo_cols columns, starting at output position + (dy, dx) (dy, dx <= 0:
// the input offset of the filter's first tap). The caller puts a barrier after it.
static inline tl_filter_tile tl_filter_stage_tile(__local real_t *stage, __global const real_t *src,
                                           const int rows, const int cols, const int dy,
                                           const int dx, const int tile_rows,
                                           const int halo_rows, const int halo_cols,
                                           const int mode, const real_t cval)
{
    tl_filter_tile t;
    t.lx = get_local_id(0);
    t.ly = get_local_id(1);
    t.gx = get_local_size(0);
    t.gy = get_local_size(1);
    t.r0 = get_group_id(1) * tile_rows;
    t.c0 = get_group_id(0) * t.gx * TL_W;
    t.scols = t.gx * TL_W + halo_cols;
    t.pitch = TL_PITCH(t.scols);
    t.sy0 = t.r0 + dy;
    t.sx0 = t.c0 + dx;
    tl_filter_stage(stage, t.pitch, tile_rows + halo_rows, t.scols, src, rows, cols, t.sy0,
                    t.sx0, mode, cval, t.ly * t.gx + t.lx, t.gx * t.gy);
    return t;
}

// Store the TL_W values of v at out[0 .. valid-1] (valid <= TL_W): one vector store when
// the strip is whole, element by element at a ragged right edge.
static inline void tl_filter_store(__global real_t *out, const int valid, const realv v)
{
    if (valid >= TL_W) {
        TL_VSTORE_G(v, out);
        return;
    }
    real_t lanes[TL_W];
    TL_VSTORE_P(v, lanes);
    for (int i = 0; i < valid; ++i)
        out[i] = lanes[i];
}
