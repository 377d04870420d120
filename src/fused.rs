//! Fused multi-level refinement of curves: all levels per output block, in cache.
//!
//! For a block of final-level outputs the kernel asks the [`Axis`] which rows of each
//! coarser level the block needs (the spans), then computes forward from the control
//! points through small per-thread buffers, one [`Stencil::apply`](crate::stencil) per
//! level, so intermediate levels never reach main memory and only the final level is
//! written to the output.
//!
//! Data layout: a batch of `b` curves, each `n x d` row-major, contiguous; the output
//! is `b` curves of `N x d`. Work is split across a rayon pool: blocks of one long
//! curve, or whole curves of a batch of small ones.

use crate::axis::{Axis, Span};
use crate::refine::{may_overflow, overflow_error, GhostMode, KernelError, Mask, PlanRow, Result};
pub use crate::stencil::{effective_threads, Real};
use crate::stencil::{for_units, grow, try_zeroed, LevelOp};
// The CSR stencil tables live in `csr`; re-exported where they were.
pub use crate::csr::Stencils;

macro_rules! bail {
    ($($arg:tt)*) => { return Err(KernelError::new(format!($($arg)*))) };
}

/// Values (rows x d) per output block: small enough that the intermediate levels of a
/// block (about half of this for arity 2) stay in L2 cache.
pub(crate) const BLOCK_VALUES: usize = 16 * 1024;

/// Most bytes of per-thread level buffers before wide data is refined in column chunks
/// (long masks on data with many columns: the buffers hold `span x d` values).
const SCRATCH_BYTES: usize = 32 << 20;

/// A validated multi-level refinement, ready to run on any number of curves.
#[derive(Clone)]
pub struct Fused<T: Real> {
    axis: Axis<T>,
    d: usize,
}

pub(crate) fn check_shape(n: usize, d: usize) -> Result<()> {
    if d == 0 {
        bail!("points must have at least one column (d >= 1)");
    }
    if n == 0 {
        bail!("points must have at least one row");
    }
    n.checked_mul(d)
        .ok_or_else(|| KernelError::new(format!("points shape ({n}, {d}) overflows")))?;
    Ok(())
}

impl<T: Real> Fused<T> {
    /// Closed (periodic) refinement of `n`-point polygons, `levels` times.
    pub fn closed(
        n: usize,
        d: usize,
        coeffs: &[f64],
        start: i64,
        arity: i64,
        levels: i64,
    ) -> Result<Self> {
        let mask = Mask::new(coeffs, start, arity)?;
        check_shape(n, d)?;
        if levels < 0 {
            bail!("levels must be >= 0, got {levels}");
        }
        let levels = usize::try_from(levels).unwrap_or(usize::MAX);
        Self::closed_masks(n, d, std::slice::from_ref(&mask), levels)
    }

    /// Closed refinement with one mask for every level or one mask per level
    /// (level-dependent schemes), `levels` times.
    pub fn closed_masks(n: usize, d: usize, masks: &[Mask], levels: usize) -> Result<Self> {
        check_shape(n, d)?;
        Ok(Fused {
            axis: Axis::closed(masks, n, d, levels)?,
            d,
        })
    }

    /// Open refinement of `n`-point polygons following `plan` (validated here).
    pub fn open(
        n: usize,
        d: usize,
        coeffs: &[f64],
        start: i64,
        arity: i64,
        plan: &[PlanRow],
        ghost_mode: i64,
    ) -> Result<Self> {
        let mask = Mask::new(coeffs, start, arity)?;
        let ghost = GhostMode::from_code(ghost_mode)?;
        check_shape(n, d)?;
        Self::open_masks(n, d, std::slice::from_ref(&mask), plan, ghost)
    }

    /// Open refinement with one mask for every level or one per plan row.
    pub fn open_masks(
        n: usize,
        d: usize,
        masks: &[Mask],
        plan: &[PlanRow],
        ghost: GhostMode,
    ) -> Result<Self> {
        check_shape(n, d)?;
        Ok(Fused {
            axis: Axis::open(masks, n, d, plan, ghost)?,
            d,
        })
    }

    /// The same refinement for curves of `dc` columns (a column chunk of wide data).
    fn with_columns(&self, dc: usize) -> Self {
        let mut f = self.clone();
        f.d = dc;
        f.axis.set_width(dc);
        f
    }

    /// Rows of each block of one curve, and whether a batch runs one task per curve.
    fn blocking_for(&self, d: usize, b: usize) -> (usize, bool) {
        let block_rows = (BLOCK_VALUES / d).max(16);
        (block_rows, self.axis.rows <= block_rows * 2 && b > 1)
    }

    /// Bytes of one thread's working buffers for blocks of `block` rows and `d` columns.
    fn scratch_bytes(&self, block: usize, d: usize) -> usize {
        let buffers = if self.axis.levels() >= 2 { 2 } else { 1 };
        let (rows, rows0) = self.axis.scratch_rows(block);
        let values = rows.saturating_mul(d).saturating_mul(buffers);
        // Level-0 copies (one per wrap of a closed polygon), spans and level programs.
        let copies = (rows0 / self.axis.n).saturating_add(2);
        let prog = copies
            .saturating_mul(24)
            .saturating_add(self.axis.levels().saturating_mul(256));
        values
            .saturating_mul(std::mem::size_of::<T>())
            .saturating_add(prog)
    }

    /// Column chunk width for wide data: `d` itself unless one thread's buffers would
    /// exceed [`SCRATCH_BYTES`].
    pub(crate) fn column_chunk(&self) -> usize {
        let mut dc = self.d;
        while dc > 1 {
            let block = (BLOCK_VALUES / dc)
                .max(16)
                .saturating_mul(2)
                .min(self.axis.rows);
            if self.scratch_bytes(block, dc) <= SCRATCH_BYTES {
                break;
            }
            dc = dc.div_ceil(2);
        }
        dc
    }

    /// Bytes the kernel allocates for a batch of `b` curves on `threads` threads (`0`: all
    /// cores), beyond `points` and `out`: the coefficient tables, the per-thread level
    /// buffers and, for wide data, the column-chunk copies. `None` if it overflows.
    pub fn workspace_bytes(&self, b: usize, threads: usize) -> Option<usize> {
        let size = std::mem::size_of::<T>();
        let (n, rows) = (self.axis.n, self.axis.rows);
        let tables = self.axis.table_bytes()?;
        let dc = self.column_chunk();
        let (block_rows, per_curve) = self.blocking_for(dc, b);
        let (units, block) = if per_curve {
            (b, rows)
        } else {
            (rows.div_ceil(block_rows), block_rows.min(rows))
        };
        let live = effective_threads(threads).min(units.max(1));
        let scratch = live.checked_mul(self.scratch_bytes(block, dc))?;
        let chunks = if dc < self.d {
            b.checked_mul(n.checked_add(rows)?)?
                .checked_mul(dc)?
                .checked_mul(size)?
        } else {
            0
        };
        tables.checked_add(scratch)?.checked_add(chunks)
    }

    /// Rows of the final level.
    pub fn rows(&self) -> usize {
        self.axis.rows
    }

    /// The axis and the values per row.
    pub(crate) fn into_parts(self) -> (Axis<T>, usize) {
        (self.axis, self.d)
    }

    /// Switch the run-time SIMD dispatch off (tests of the portable loops).
    #[cfg(test)]
    pub(crate) fn portable(&mut self) {
        for s in &mut self.axis.stencils {
            s.avx2 = false;
        }
    }

    /// Work out everything about final rows `a ..= a + count - 1` that does not depend
    /// on the point values: the spans, the input copies and each level's row split.
    /// A batch of curves shares one program, so this runs once per thread, not per curve.
    fn program(&self, a: i128, count: usize, prog: &mut Program) {
        let d = self.d;
        let k = self.axis.levels();
        self.axis
            .plan_block(a, a + count as i128 - 1, &mut prog.spans);
        self.axis.copies(&prog.spans[0], &mut prog.copies);
        prog.ops.clear();
        for l in 0..k {
            let src = prog.spans[l];
            let src_first = if src.empty { 0 } else { src.lo };
            let (rows_first, rows, o0, len) = if l + 1 == k {
                (a, count, 0, count * d)
            } else {
                let dst = prog.spans[l + 1];
                if dst.empty {
                    (0, 0, 0, 0)
                } else {
                    (dst.rlo, dst.real(), dst.real_at() * d, dst.len() * d)
                }
            };
            let op = self.axis.stencil(l).op(src_first, rows_first, rows);
            prog.ops.push((op, o0, len));
        }
        prog.key = Some((a, count));
    }

    /// Compute final rows `a ..= a + out.len()/d - 1` of one curve into `out`.
    fn block(&self, points: &[T], a: i128, out: &mut [T], scratch: &mut Scratch<T>) {
        let d = self.d;
        let k = self.axis.levels();
        let count = out.len() / d;
        if count == 0 {
            return;
        }
        if k == 0 {
            let off = (a - self.axis.first) as usize * d;
            out.copy_from_slice(&points[off..off + out.len()]);
            return;
        }
        let Scratch { prog, cur, next } = scratch;
        if prog.key != Some((a, count)) {
            self.program(a, count, prog);
        }
        // Level 0 from the control points. The buffers only grow: every value a level
        // reads was written for this curve (rows from the coarser level, then ghosts).
        let s0 = prog.spans[0];
        if !s0.empty {
            grow(cur, s0.len() * d);
            for &(src, dst, len) in &prog.copies {
                let (src, dst, len) = (src * d, dst * d, len * d);
                cur[dst..dst + len].copy_from_slice(&points[src..src + len]);
            }
            self.axis.ghosts(cur, 0, &s0, d);
        }
        for (l, (op, o0, len)) in prog.ops.iter().enumerate() {
            let src_buf: &[T] = if prog.spans[l].empty { &[] } else { cur };
            let stencil = self.axis.stencil(l);
            if l + 1 == k {
                stencil.apply(op, src_buf, d, out);
            } else {
                let dst = prog.spans[l + 1];
                if !dst.empty {
                    grow(next, *len);
                    stencil.apply(op, src_buf, d, &mut next[*o0..o0 + op.rows * d]);
                    self.axis.ghosts(next, l + 1, &dst, d);
                }
                std::mem::swap(cur, next);
            }
        }
    }

    /// Refine a batch: `points` holds `b` curves of `n x d`, `out` `b` curves of
    /// `rows x d`. `threads == 0` uses all cores; more threads than cores are clamped.
    ///
    /// A finite input whose result overflows the dtype is refused (`out` then holds
    /// unspecified values).
    pub fn run(&self, points: &[T], out: &mut [T], threads: usize) -> Result<()> {
        let (n, d, rows) = (self.axis.n, self.d, self.axis.rows);
        let in_len = n * d; // validated at construction
        let out_len = rows * d;
        let b = batch_of(points.len(), in_len)?;
        if Some(out.len()) != b.checked_mul(out_len) {
            bail!(
                "out has {} values, expected {b} curves x {rows} rows x {d}",
                out.len()
            );
        }
        if b == 0 {
            return Ok(());
        }
        let dc = self.column_chunk();
        if dc < d {
            self.run_columns(points, out, b, dc, threads)?;
        } else {
            self.run_direct(points, out, b, threads);
        }
        check_growth(points, out, self.axis.log2_growth)
    }

    fn run_direct(&self, points: &[T], out: &mut [T], b: usize, threads: usize) {
        let (in_len, out_len, d) = (self.axis.n * self.d, self.axis.rows * self.d, self.d);
        let first = self.axis.first;
        let (block_rows, per_curve) = self.blocking_for(d, b);
        if per_curve {
            // Many small curves: one task per curve.
            for_units(out, out_len, threads, 8, |s, c, o| {
                self.block(&points[c * in_len..(c + 1) * in_len], first, o, s);
            });
        } else {
            for (o, p) in out.chunks_mut(out_len).zip(points.chunks(in_len)) {
                for_units(o, block_rows * d, threads, 1, |s, t, chunk| {
                    let a = first + (t * block_rows) as i128;
                    self.block(p, a, chunk, s);
                });
            }
        }
    }

    /// Wide data in chunks of `dc` columns, each copied out, refined and copied back, so
    /// the level buffers stay near [`SCRATCH_BYTES`] whatever the mask's span.
    fn run_columns(
        &self,
        points: &[T],
        out: &mut [T],
        b: usize,
        dc: usize,
        threads: usize,
    ) -> Result<()> {
        let (n, d, rows) = (self.axis.n, self.d, self.axis.rows);
        let size_in = b.checked_mul(n).and_then(|v| v.checked_mul(dc));
        let size_out = b.checked_mul(rows).and_then(|v| v.checked_mul(dc));
        let (Some(size_in), Some(size_out)) = (size_in, size_out) else {
            return Err(KernelError::budget("column chunk size overflows"));
        };
        let mut pin = try_zeroed::<T>(size_in, "column chunk copy")?;
        let mut pout = try_zeroed::<T>(size_out, "column chunk copy")?;
        let mut c0 = 0;
        while c0 < d {
            let wc = dc.min(d - c0);
            let sub = self.with_columns(wc);
            for (dst, src) in pin.chunks_exact_mut(wc).zip(points.chunks_exact(d)) {
                dst.copy_from_slice(&src[c0..c0 + wc]);
            }
            sub.run_direct(&pin[..b * n * wc], &mut pout[..b * rows * wc], b, threads);
            for (dst, src) in out.chunks_exact_mut(d).zip(pout.chunks_exact(wc)) {
                dst[c0..c0 + wc].copy_from_slice(src);
            }
            c0 += wc;
        }
        Ok(())
    }
}

/// Curves in a batch of `len` values, curves of `in_len` values each.
pub(crate) fn batch_of(len: usize, in_len: usize) -> Result<usize> {
    if !len.is_multiple_of(in_len) {
        bail!("points buffer has {len} values, not a multiple of n * d = {in_len}");
    }
    Ok(len / in_len)
}

/// Refuse a non-finite result of finite input, scanning only when the growth bound
/// `2^log2_growth` does not already prove every value finite.
pub(crate) fn check_growth<T: Real>(points: &[T], out: &[T], log2_growth: f64) -> Result<()> {
    if log2_growth <= 0.0 {
        return Ok(()); // |out| <= max |points|: finite
    }
    let max_in = points.iter().fold(0.0f64, |a, &x| a.max(x.to_f64().abs()));
    if may_overflow(max_in, log2_growth, T::MAX) && !out.iter().all(|&x| x.to_f64().is_finite()) {
        return Err(overflow_error(T::NAME, log2_growth));
    }
    Ok(())
}

/// Per-thread buffers of the fused kernel.
struct Scratch<T> {
    prog: Program,
    cur: Vec<T>,
    next: Vec<T>,
}

impl<T> Default for Scratch<T> {
    fn default() -> Self {
        Scratch {
            prog: Program::default(),
            cur: Vec::new(),
            next: Vec::new(),
        }
    }
}

/// The value-independent part of one block (see [`Fused::program`]).
#[derive(Default)]
struct Program {
    /// `(a, count)` of the block this program is for.
    key: Option<(i128, usize)>,
    spans: Vec<Span>,
    /// Copies of control-point rows into the level-0 buffer: `(from, to, len)`.
    copies: Vec<(usize, usize, usize)>,
    /// Each level's row split, with where it writes: from value `o0` of a destination
    /// buffer of `len` values.
    ops: Vec<(LevelOp, usize, usize)>,
}

#[cfg(test)]
#[path = "fused_tests.rs"]
mod tests;
