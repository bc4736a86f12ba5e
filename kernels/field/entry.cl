// field/entry.cl -- the entry points of generated field programs: field_grid (renders) or,
// with TL_ENTRY_POINTS, field_points (samples), one per program so that a render never
// builds the points kernel.
//
// texlib/graph/codegen.py writes, before including this file, the function
//   void tl_field(const coordv *xs, const coordv *ys, const coord_t pixel, realv *out,
//                 TL_GRAPH_PARAMS)
// that evaluates the fused graph at TL_FIELD_ROWS vectors of TL_W sample points (xs[i],
// ys[i]) into out[i * TL_CHANNELS + k] (pixel: the side of a pixel's footprint in texture
// units, max(|dx|, |dy|) for renders and 0 for samples at points, which band-limited
// fractals read), and defines TL_CHANNELS, TL_FIELD_ROWS,
// TL_FOR_FIELD_ROWS(F) (F(0) ... F(TL_FIELD_ROWS - 1)), TL_UNROLL_GRID_ROWS and tl_out_t
// (float or double, also named by the macro TL_OUT_T). TL_GRAPH_PARAMS declares the graph's
// arguments (TL_GRAPH_ARGS names them): P holds its numbers (scales, gains, constants), U its
// integers (seeds, octave counts), B0, B1, ... its images; they are arguments, so a new value
// never needs a rebuild.
//
// On CPU devices each work-item of field_grid covers a block of TL_BLOCK_X x TL_BLOCK_Y
// cells (a cell: TL_W pixels of TL_GRID_ROWS rows) and field_points TL_BLOCK_POINTS vectors,
// in work-groups of one, and the block is a function of its own. PoCL compiles a kernel's body
// three times over (the work-group function and two launchers that each inline it); the block
// function is compiled once, and its loop over the cells gives the compiler what the
// work-item loop of a larger work-group gave (invariants hoisted out of the cells). Elsewhere
// a block is one cell. Build times: docs/performance.md.
//
// field_grid: one cell per TL_W consecutive pixels of TL_GRID_ROWS rows (row-major
//   output, interleaved channels; row r starts `pitch` pixels after row r - 1, so a render
//   can fill a rect of a larger image, an atlas page). Pixel centres follow texlib/graph/grid.py:
//   x = x0 + (gx + c + 0.5) dx, y = y0 + (gy + r + 0.5) dy, the integer offsets exact.
// field_points: TL_W * TL_FIELD_ROWS points of the coordinate arrays per cell (length padded
//   to a multiple of that by the host).

// Unaligned vector access through vector types whose alignment is lowered to the element's:
// PoCL compiles vloadn/vstoren as element-by-element calls, whereas these become one
// unaligned vector move (rows of a render start at any multiple of 4 bytes).
#if TL_W == 1
#define TL_VLOAD(p) (*(p))
#define TL_VSTORE(v, p) (*(p) = (v))
#define TL_VSTORE_PRIVATE(v, p) (*(p) = (v))
#else
typedef coordv __attribute__((aligned(sizeof(coord_t)))) _tl_coordv_u;
typedef TL_V(TL_OUT_T) __attribute__((aligned(sizeof(TL_OUT_T)))) _tl_outv_u;
#define TL_VLOAD(p) (*(__global const _tl_coordv_u *)(p))
#define TL_VSTORE(v, p) (*(__global _tl_outv_u *)(p) = (v))
#define TL_VSTORE_PRIVATE(v, p) (*(_tl_outv_u *)(p) = (v))
#endif
#define TL_OUT(v) TL_CONVERT(TL_OUT_T, v)

// Store the TL_W pixels starting at index `first` (count `valid` <= TL_W of them).
static inline void _tl_store(__global tl_out_t *out, long first, int valid, realv *v)
{
#if TL_CHANNELS == 1
    if (valid == TL_W) {
        TL_VSTORE(TL_OUT(v[0]), out + first);
        return;
    }
#endif
    for (int k = 0; k < TL_CHANNELS; ++k) {
        tl_out_t lanes[TL_W];
        TL_VSTORE_PRIVATE(TL_OUT(v[k]), lanes);
        for (int i = 0; i < valid; ++i)
            out[(first + i) * TL_CHANNELS + k] = lanes[i];
    }
}

#if !TL_ENTRY_POINTS

// |column| below this and every integer from it to column + TL_W - 1 is exact in coord_t
#if TL_COORD_DOUBLE
#define _TL_EXACT_COLUMNS (0x1l << 52)
#else
#define _TL_EXACT_COLUMNS (0x1l << 23)
#endif

// The TL_GRID_ROWS x TL_W pixels from row r0, column c0.
TL_INLINE void _tl_grid_cell(__global tl_out_t *out, const int rows, const int cols,
                            const int pitch,
                            const long gx, const long gy, const coord_t x0, const coord_t y0,
                            const coord_t dx, const coord_t dy, const int r0, const int c0,
                            TL_GRAPH_PARAMS)
{
    // The columns base + 0 ... base + TL_W - 1 in coordinate precision: from one scalar
    // conversion plus the exact lane offsets where base + lane is exact in coord_t (the same
    // values as converting each column; AVX2 has no vector int64 -> double conversion),
    // else column by column
    const long base = (long)c0 + gx;
    coordv column;
    if (base > -_TL_EXACT_COLUMNS && base < _TL_EXACT_COLUMNS)
        column = (coord_t)base + TL_COORD(TL_IOTA);
    else
        column = TL_COORD(base + TL_CONVERT(long, TL_IOTA));
    const coordv x = x0 + (column + (coord_t)0.5) * dx;
    const int valid = cols - c0 < TL_W ? cols - c0 : TL_W;
    // All rows are evaluated before any is stored, so that the compiler can share their
    // x-only work and interleave them, TL_FIELD_ROWS at a time (each row's pixels come out
    // the same either way).
    realv v[TL_GRID_ROWS * TL_CHANNELS];
    // The rows' coordinates are initialisers, not a loop: the compiler then sees each ys[i]
    // as one value in every lane from the start, so the noises' uniform-axis paths
    // (common/lattice.cl) are chosen at compile time, also inside a fused octave loop.
#define _TL_X(i) x,
#define _TL_Y(i) (coordv)(y0 + ((coord_t)(gy + r0 + g + (i)) + (coord_t)0.5) * dy),
#if TL_UNROLL_GRID_ROWS  // graphs without loops (codegen._unrolls_rows)
#pragma unroll
#endif
    for (int g = 0; g < TL_GRID_ROWS; g += TL_FIELD_ROWS) {
        const coordv xs[TL_FIELD_ROWS] = {TL_FOR_FIELD_ROWS(_TL_X)};
        const coordv ys[TL_FIELD_ROWS] = {TL_FOR_FIELD_ROWS(_TL_Y)};
        tl_field(xs, ys, fmax(fabs(dx), fabs(dy)), v + g * TL_CHANNELS, TL_GRAPH_ARGS);
    }
#undef _TL_X
#undef _TL_Y
    for (int i = 0; i < TL_GRID_ROWS && r0 + i < rows; ++i)
        _tl_store(out, (long)(r0 + i) * pitch + c0, valid, v + i * TL_CHANNELS);
}

// Block (bx, by) of cells.
static __attribute__((noinline)) void _tl_grid_block(__global tl_out_t *out, const int rows,
                                                     const int cols, const int pitch,
                                                     const long gx, const long gy,
                                                     const coord_t x0, const coord_t y0,
                                                     const coord_t dx, const coord_t dy,
                                                     const int bx, const int by, TL_GRAPH_PARAMS)
{
    for (int j = 0; j < TL_BLOCK_Y; ++j) {
        const int r0 = (by * TL_BLOCK_Y + j) * TL_GRID_ROWS;
        for (int i = 0; i < TL_BLOCK_X; ++i) {
            const int c0 = (bx * TL_BLOCK_X + i) * TL_W;
            if (r0 < rows && c0 < cols)
                _tl_grid_cell(out, rows, cols, pitch, gx, gy, x0, y0, dx, dy, r0, c0,
                              TL_GRAPH_ARGS);
        }
    }
}

__kernel void field_grid(__global tl_out_t *out, const int rows, const int cols,
                         const int pitch, const long gx, const long gy, const coord_t x0,
                         const coord_t y0, const coord_t dx, const coord_t dy, TL_GRAPH_PARAMS)
{
    _tl_grid_block(out, rows, cols, pitch, gx, gy, x0, y0, dx, dy, get_global_id(0),
                   get_global_id(1), TL_GRAPH_ARGS);
}

#else  // TL_ENTRY_POINTS

// The TL_W * TL_FIELD_ROWS points from index i0.
TL_INLINE void _tl_points_cell(__global tl_out_t *out, __global const coord_t *xs,
                              __global const coord_t *ys, const int i0, TL_GRAPH_PARAMS)
{
    coordv px[TL_FIELD_ROWS], py[TL_FIELD_ROWS];
    for (int i = 0; i < TL_FIELD_ROWS; ++i) {
        px[i] = TL_VLOAD(xs + i0 + i * TL_W);
        py[i] = TL_VLOAD(ys + i0 + i * TL_W);
    }
    realv v[TL_FIELD_ROWS * TL_CHANNELS];
    tl_field(px, py, (coord_t)0, v, TL_GRAPH_ARGS);
    for (int i = 0; i < TL_FIELD_ROWS; ++i)
        _tl_store(out, i0 + i * TL_W, TL_W, v + i * TL_CHANNELS);
}

static __attribute__((noinline)) void _tl_points_block(__global tl_out_t *out, const int n,
                                                       __global const coord_t *xs,
                                                       __global const coord_t *ys,
                                                       const int b, TL_GRAPH_PARAMS)
{
    for (int k = 0; k < TL_BLOCK_POINTS; ++k) {
        const int i0 = (b * TL_BLOCK_POINTS + k) * TL_W * TL_FIELD_ROWS;
        if (i0 < n)
            _tl_points_cell(out, xs, ys, i0, TL_GRAPH_ARGS);
    }
}

__kernel void field_points(__global tl_out_t *out, const int n, __global const coord_t *xs,
                           __global const coord_t *ys, TL_GRAPH_PARAMS)
{
    _tl_points_block(out, n, xs, ys, get_global_id(0), TL_GRAPH_ARGS);
}

#endif
