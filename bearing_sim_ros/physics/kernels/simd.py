"""The map kernel's inner loop in 4-wide vectors: a block of steps, each its map row pair
interpolated and applied to the state held in one vector register.

numba does not vectorise a recurrence over the four state components (its SLP vectoriser
is off, and on it made this loop slower), so the block is written in LLVM IR through
numba's extension API (``numba.extending.intrinsic``, whose IR builder is numba's own
llvmlite). Per step it:

- interpolates the step's row between the map rows j and j + 1 with weight w, six 4-vectors
  (the four diagonals of M, g, and c0, c1, c2, N_LZ): off the state's critical path;
- moves the state y to M y + g as sum_k d_k * rot_k(y) + g, with d_k[r] = M[r, (r + k) % 4]
  and rot_k(y)[r] = y[(r + k) % 4] (one lane permutation each): a chain of a permutation,
  two fused multiply-adds and an add, the same for every component;
- writes the outputs at the step start (off the critical path): the equations of
  :func:`.equations.rows` with no impact force, from the ball springs' force on the load
  line e = c1 ((x_s - x_h) - c0) + c2 (v_s - v_h), which acts on the two masses with
  opposite signs (fewer operations, and the small deflection formed before it is
  multiplied): a_s = ((S_s + F_sh) - (k_s x_s + c_s v_s) - e) / m_s,
  a_h = (S_h + e - (k_h x_h + c_h v_h)) / m_h; N_LZ of the nearer row; with full outputs,
  the state and C_e.

With a shaft force (``forced``), the step's unit response, interpolated and times the force
at the step's middle, joins g, and the force at the step start enters a_s.
Every multiply-add is llvm.fma (one rounding, on every machine), so the samples do not
depend on the compiler's contraction choices.
"""

from __future__ import annotations

import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

#: steps whose rows and weights are found together before the vector block applies them
#: (linear_map.map_run); the forces of a block are fb[0, b] (step start), fb[1, b] (middle)
MAP_BLOCK = 256
#: the map-table row: columns 4 k + r hold d_k[r] = M[r, (r + k) % 4] (k, r = 0..3), 16-19
#: g, 20-23 c0, c1, c2, N_LZ at the step start
MAP_COLUMNS = 24
#: a load that follows the shaft force: its shifts are read from the shift table at the
#: absolute steps that are multiples of this (a power of two; linear_map.turned_shifts), and
#: the loaded block interpolates them linearly in between (the table's phases are 4 rows of
#: the phase table, about 4 steps, apart: the same resolution, at a quarter of the lookups)
SHIFT_EVERY = 4
_SHIFT_BITS = SHIFT_EVERY.bit_length() - 1

_F64 = ir.DoubleType()
_V4 = ir.VectorType(_F64, 4)
_I64 = ir.IntType(64)
_I32 = ir.IntType(32)
_UNDEF = ir.Constant(_V4, ir.Undefined)


#: MATRIX_COLUMNS[r, c] = diagonal_column(r, c): M of a row (a numpy array) is
#: row[MATRIX_COLUMNS]
MATRIX_COLUMNS = np.array([[4 * ((c - r) % 4) + r for c in range(4)] for r in range(4)])


def _i64(v: int) -> ir.Constant:
    return ir.Constant(_I64, v)


def _mask(lanes) -> ir.Constant:
    return ir.Constant(ir.VectorType(_I32, 4), list(lanes))


class _Emit:
    """The IR of one block (helpers bound to a builder)."""

    def __init__(self, builder):
        self.b = builder
        self.fma4 = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(_V4, [_V4, _V4, _V4]), "llvm.fma.v4f64")

    def at(self, ptr, off):
        return self.b.gep(ptr, [off])

    def load(self, ptr, off):
        return self.b.load(self.at(ptr, off))

    def vload(self, ptr, off):
        return self.b.load(self.b.bitcast(self.at(ptr, off), _V4.as_pointer()), align=8)

    def vstore(self, v, ptr, off):
        self.b.store(v, self.b.bitcast(self.at(ptr, off), _V4.as_pointer()), align=8)

    def splat(self, x):
        v = self.b.insert_element(_UNDEF, x, ir.Constant(_I32, 0))
        return self.b.shuffle_vector(v, _UNDEF, _mask([0, 0, 0, 0]))

    def lane(self, v, i):
        return self.b.extract_element(v, ir.Constant(_I32, i))

    def fma(self, a, x, c):
        return self.b.call(self.fma4, [a, x, c])

    def rotate(self, v, q):
        """rot_q(v)[r] = v[(r + q) % 4] (v itself for q = 0)."""
        if q == 0:
            return v
        return self.b.shuffle_vector(v, _UNDEF, _mask((r + q) % 4 for r in range(4)))

    def lerp(self, ptr, off_lo, off_hi, w):
        lo, hi = self.vload(ptr, off_lo), self.vload(ptr, off_hi)
        return self.fma(w, self.b.fsub(hi, lo), lo)


#: the Outputs fields (kernels/types.py) the block writes, by their index in the tuple
_FULL, _XS, _VS, _XH, _VH, _AS, _AH, _NLZ, _CE = range(9)


def _codegen(forced: bool, loaded: bool = False):
    def codegen(context, builder, signature, args):
        sig_out = signature.args[6]
        data = [context.make_array(t)(context, builder, a).data if isinstance(t, types.Array)
                else a for t, a in zip(signature.args, args)]
        maps, rows, weights, nb, y, kc, out, off, fm, fb = data[:10]
        hm, sx, base = data[10:13] if loaded else (None, None, None)
        b = builder
        fields = [b.extract_value(out, i) for i in range(len(sig_out.types))]
        o = [context.make_array(t)(context, builder, v).data if isinstance(t, types.Array)
             else v for t, v in zip(sig_out.types, fields)]
        e = _Emit(builder)
        static_s, static_h, ks, cs, kh, ch, inv_ms, inv_mh = (e.load(kc, _i64(i))
                                                               for i in range(8))
        keep = e.load(kc, _i64(8)) if loaded else None
        half = ir.Constant(_F64, 0.5)
        cell = cgutils.alloca_once(builder, _V4)
        b.store(e.vload(y, _i64(0)), cell)
        with cgutils.for_range(builder, nb) as loop:
            k = loop.index
            yv = b.load(cell)
            j = e.load(rows, k)
            ws = e.load(weights, k)
            w = e.splat(ws)
            row = e.at(maps, b.mul(j, _i64(MAP_COLUMNS)))
            m = [e.lerp(row, _i64(4 * q), _i64(MAP_COLUMNS + 4 * q), w) for q in range(6)]
            fsh = ir.Constant(_F64, 0.0)
            fh = None
            if loaded:
                # the shifts (x_q, K_b, C_e, 0) at the step's start and middle, linear between
                # the grid rows of the multiples of SHIFT_EVERY around it (row (base + k) >>
                # bits and the next; t = the step's place between them)
                at_k = b.add(base, k)
                g = b.lshr(at_k, _i64(_SHIFT_BITS))
                frac = b.and_(at_k, _i64(SHIFT_EVERY - 1))
                t = b.fmul(b.sitofp(frac, _F64), ir.Constant(_F64, 1.0 / SHIFT_EVERY))
                lo = e.vload(sx, b.mul(g, _i64(4)))
                dsx = b.fsub(e.vload(sx, b.mul(b.add(g, _i64(1)), _i64(4))), lo)
                s_start = e.fma(e.splat(t), dsx, lo)
                t_mid = b.fadd(t, ir.Constant(_F64, 0.5 / SHIFT_EVERY))
                dx_mid = e.lane(e.fma(e.splat(t_mid), dsx, lo), 0)
                dx, dk, dc = (e.lane(s_start, i) for i in range(3))
                # the linearised equilibrium moved: c1 x the shift of x_q, between the rings
                c1s = e.lane(m[5], 1)
                q0, qm = b.fmul(c1s, dx), b.fmul(c1s, dx_mid)
            if forced:  # the shaft's force: fb[0] at the start, fb[1] at the middle
                fsh = e.load(fb, k)
                fmid = e.load(fb, b.add(k, _i64(MAP_BLOCK)))
                if loaded:  # the shaft's share of it (keep = 1 - share), and c1 dx at the
                    # start (the middle's c1 dx acts between the rings, below)
                    fsh = b.fadd(b.fmul(keep, fsh), q0)
                    fmid = b.fmul(keep, fmid)
                unit = e.lerp(fm, b.mul(j, _i64(4)), b.mul(b.add(j, _i64(1)), _i64(4)), w)
                m[4] = e.fma(e.splat(fmid), unit, m[4])
            if loaded:  # the force on the housing at the start; the step's response to a
                # unit force between the rings (+ on the housing, - on the shaft)
                fh = b.fneg(q0)
                between = e.lerp(hm, b.mul(j, _i64(4)), b.mul(b.add(j, _i64(1)), _i64(4)), w)
            rot = [e.rotate(yv, q) for q in range(4)]
            lead = e.fma(m[1], rot[1], e.fma(m[0], rot[0], m[4]))
            tail = e.fma(m[3], rot[3], b.fmul(m[2], rot[2]))
            xs, vs, xh, vh = (e.lane(yv, i) for i in range(4))
            c0, c1, c2 = (e.lane(m[5], i) for i in range(3))
            nxt = b.fadd(lead, tail)
            if loaded:
                # between the rings: the springs' stiffness and damping shifts, r = dk x
                # (deflection - c0 - dx) + dc x (v_s - v_h) from the step start's state
                # (held over the step), less the middle's c1 dx: a rank-one change of the
                # map applied to the state (fewer operations than on the map's diagonals;
                # the same samples but for their last bits)
                r = b.fadd(b.fmul(dk, b.fsub(b.fsub(b.fsub(xs, xh), c0), dx)),
                           b.fmul(dc, b.fsub(vs, vh)))
                nxt = e.fma(e.splat(b.fsub(r, qm)), between, nxt)
                fsh = b.fsub(fsh, r)  # for the outputs: that force at the step start
                fh = b.fadd(fh, r)
            b.store(nxt, cell)
            # the outputs at the step start (the module's docstring)
            force = b.fadd(b.fmul(c1, b.fsub(b.fsub(xs, xh), c0)), b.fmul(c2, b.fsub(vs, vh)))
            a_s = b.fmul(b.fsub(b.fsub(b.fadd(static_s, fsh),
                                       b.fadd(b.fmul(ks, xs), b.fmul(cs, vs))), force), inv_ms)
            lift = static_h if fh is None else b.fadd(static_h, fh)
            a_h = b.fmul(b.fsub(b.fadd(lift, force),
                                b.fadd(b.fmul(kh, xh), b.fmul(ch, vh))), inv_mh)
            at = b.add(off, k)
            b.store(a_s, e.at(o[_AS], at))
            b.store(a_h, e.at(o[_AH], at))
            nlz = b.select(b.fcmp_ordered("<", ws, half), e.load(row, _i64(23)),
                           e.load(row, _i64(MAP_COLUMNS + 23)))
            b.store(b.fptosi(nlz, ir.IntType(8)), e.at(o[_NLZ], at))
            with cgutils.if_unlikely(builder, o[_FULL]):
                for f, v in ((_XS, xs), (_VS, vs), (_XH, xh), (_VH, vh), (_CE, c2)):
                    b.store(v, e.at(o[f], at))
        e.vstore(b.load(cell), y, _i64(0))
        return context.get_dummy_value()
    return codegen


def _block(forced: bool):
    def typer(typingctx, maps, rows, weights, nb, y, kc, out, off, fm, fb):
        arrays = (maps, rows, weights, y, kc, fm, fb, *out.types[1:])
        if not _typed(out, arrays):
            return None
        sig = types.void(maps, rows, weights, nb, y, kc, out, off, fm, fb)
        return sig, _codegen(forced)
    typer.__name__ = "advance_block_forced" if forced else "advance_block"
    return intrinsic(typer)


def _typed(out, arrays) -> bool:
    return (isinstance(out, types.BaseNamedTuple) and out.types[_FULL] == types.boolean
            and all(isinstance(a, types.Array) and a.layout == "C" for a in arrays))


def _loaded_typer(typingctx, maps, rows, weights, nb, y, kc, out, off, fm, fb, hm, sx,
                  base):
    if not _typed(out, (maps, rows, weights, y, kc, fm, fb, hm, sx, *out.types[1:])):
        return None
    return (types.void(maps, rows, weights, nb, y, kc, out, off, fm, fb, hm, sx, base),
            _codegen(True, loaded=True))


_loaded_typer.__name__ = "advance_block_loaded"


#: advance_block(maps, rows, weights, nb, y, kc, out, off, fm, fb): steps b = 0 .. nb - 1
#: of a block from the state y[0:4] (left at the block's end), step b on the map rows
#: rows[b], rows[b] + 1 with weight weights[b]; the outputs (kernels/types.Outputs: the
#: state at the step start and C_e too when out.full) at off + b; kc the constants
#: (static_s, static_h, k_s, c_s, k_h, c_h, 1/m_s, 1/m_h; then 1 - share, which only the
#: loaded variant reads). All arrays C-contiguous float64 (rows int64, n_lz int8). The
#: forced variant also reads the unit responses fm (n_map + 1, 4) and the forces fb (2,
#: MAP_BLOCK): fb[0, b] at the step start, fb[1, b] at its middle.
advance_block = _block(False)
advance_block_forced = _block(True)
#: advance_block_loaded(..., fm, fb, hm, sx, base): the forced variant under a load that
#: follows the shaft force (linear_map.map_run): kc[8] the shaft's share of the shaft force
#: (1 - share) of fb[0], fb[1]; sx (rows, 4) the shifts of x_q, K_b, C_e (and
#: 0) under the turned load at the absolute steps s0, s0 + SHIFT_EVERY, ..., ``base`` (int64)
#: the block's first step minus s0: step k's shifts are linear between rows (base + k) //
#: SHIFT_EVERY and the next. From them, per step: c1 x the shift of x_q between the rings
#: (+ on the shaft, - on the housing, at the start and the middle), and dK x ((x_s - x_h) -
#: c0 - dx) + dC x (v_s - v_h) from the step start's state, held over the step (the shifts
#: of the ball springs' stiffness and damping; + on the housing), the middle's total
#: through hm (n_map + 1, 4), the step's responses to a unit force between the rings (+ on
#: the housing, - on the shaft): a rank-one change of the step's map applied to the state
advance_block_loaded = intrinsic(_loaded_typer)


def _shift_row_typer(typingctx, shift, j, i, w, wa, wb, wc, wd, sx, m):
    arrays = (shift, sx)
    if not (all(isinstance(a, types.Array) and a.layout == "C" and a.dtype == types.float64
                for a in arrays) and shift.ndim == 3 and sx.ndim == 2):
        return None
    f, n = types.float64, types.int64
    return types.void(shift, n, n, f, f, f, f, f, sx, n), _shift_row_codegen


def _shift_row_codegen(context, builder, signature, args):
    b = builder
    table = context.make_array(signature.args[0])(context, builder, args[0])
    rows = context.make_array(signature.args[8])(context, builder, args[8])
    j, i = args[1], args[2]
    e = _Emit(builder)
    w, wa, wb, wc, wd = (e.splat(x) for x in args[3:8])
    loads = b.extract_value(table.shape, 1)

    def weighted(jj):  # wa s[jj, i] + wb s[jj, i + 1] + wc s[jj, i + 2] + wd s[jj, i + 3]
        off = b.mul(b.add(b.mul(jj, loads), i), _i64(4))
        v = [e.vload(table.data, b.add(off, _i64(4 * q))) for q in range(4)]
        return b.fadd(b.fadd(b.fmul(wa, v[0]), b.fmul(wb, v[1])),
                      b.fadd(b.fmul(wc, v[2]), b.fmul(wd, v[3])))

    lo, hi = weighted(j), weighted(b.add(j, _i64(1)))
    e.vstore(b.fadd(lo, b.fmul(w, b.fsub(hi, lo))), rows.data, b.mul(args[9], _i64(4)))
    return context.get_dummy_value()


_shift_row_typer.__name__ = "shift_row"

#: shift_row(shift, j, i, w, wa, wb, wc, wd, sx, m): sx[m, 0:4] = the shift table's rows j
#: and j + 1 (weight w), each its load columns i .. i + 3 weighted by wa .. wd
#: (quasi_static.shift_weights): quasi_static.shift_at's operations, in its order and
#: without fused multiply-adds, on the table's four columns (x_q, K_b, C_e, 0) at once
#: (the same bits: tested). shift (rows, loads, 4) and sx (rows, 4) C-contiguous float64.
shift_row = intrinsic(_shift_row_typer)
