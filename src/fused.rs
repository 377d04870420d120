//! Fused multi-level refinement: all levels per output block, in cache.
//!
//! For a block of final-level outputs the kernel works out, level by level from the
//! finest to the coarsest, which rows of each coarser level the block needs (the
//! *span*), then computes forward from the control points through small per-thread
//! buffers, so intermediate levels never reach main memory and only the final level
//! is written to the output.
//!
//! Boundaries follow the refinement plan of [`crate::refine::refine_open`]:
//!
//! * closed polygons are periodic sequences, so intermediate levels are computed at
//!   *unwrapped* indices (shift invariance) and only the control points are read
//!   modulo `n`;
//! * open polygons extend each level by ghost points that depend on the level's end
//!   rows (`Q[first]`, `Q[first + g]`, `Q[first + 1]` and their mirror images). A block
//!   whose span reaches a ghost also computes those end rows of that level, so every
//!   ghost is evaluated exactly as the per-level path evaluates it.
//!
//! Data layout: a batch of `b` curves, each `n x d` row-major, contiguous; the output
//! is `b` curves of `N x d`. Work is split across a rayon pool: blocks of one long
//! curve, or whole curves of a batch of small ones.

use crate::refine::{
    ghost_log2_growth, may_overflow, overflow_error, validate_plan, GhostMode, KernelError, Mask,
    PlanRow, Result,
};
use rayon::prelude::*;
use std::ops::{Add, AddAssign, Mul, Sub};

macro_rules! bail {
    ($($arg:tt)*) => { return Err(KernelError::new(format!($($arg)*))) };
}

/// Floating-point element type of the kernels (`f64` or `f32`).
pub trait Real:
    Copy
    + Send
    + Sync
    + Default
    + PartialEq
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + AddAssign
{
    /// Largest finite value, and the dtype's numpy name (for messages).
    const MAX: f64;
    const NAME: &'static str;
    fn from_f64(x: f64) -> Self;
    fn to_f64(self) -> f64;
    /// `self * b + c`, fused (one rounding) where the caller runs with FMA enabled.
    fn mul_add(self, b: Self, c: Self) -> Self;
}

impl Real for f64 {
    const MAX: f64 = f64::MAX;
    const NAME: &'static str = "float64";
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        f64::mul_add(self, b, c)
    }
}

impl Real for f32 {
    const MAX: f64 = f32::MAX as f64;
    const NAME: &'static str = "float32";
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        x as f32
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self as f64
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        f32::mul_add(self, b, c)
    }
}

/// Values (rows x d) per output block: small enough that the intermediate levels of a
/// block (about half of this for arity 2) stay in L2 cache.
const BLOCK_VALUES: usize = 16 * 1024;

/// One level transition `l -> l + 1` in global indices.
#[derive(Debug, Clone, Copy)]
struct Step {
    /// Real rows of level `l`: `in_first ..= in_last`.
    in_first: i128,
    in_last: i128,
}

/// Rows of one level that a block needs.
#[derive(Debug, Clone, Copy, Default)]
struct Span {
    /// Buffer covers `lo ..= hi` (ghost points included).
    lo: i128,
    hi: i128,
    /// Rows computed from the coarser level (or read from the input): `rlo ..= rhi`.
    rlo: i128,
    rhi: i128,
    empty: bool,
}

/// A validated multi-level refinement, ready to run on any number of curves.
#[derive(Clone)]
pub struct Fused<T: Real> {
    m: usize,
    start: i128,
    /// `rules[k0]`: pairs `(t, c)`, output `i` with residue `k0` is `sum c * P[jtop - t]`.
    rules: Vec<Vec<(usize, T)>>,
    /// `(t_min, t_max)` of each residue class with terms.
    trange: Vec<Option<(usize, usize)>>,
    /// Dense form for whole groups of `m` outputs sharing `jtop`: window rows
    /// `jtop - t1 ..= jtop - t0`, `dense[k0 * w + r]` the weight of window row `r`.
    t1: usize,
    w: usize,
    dense: Vec<T>,
    /// Broadcast form: `bg` groups per step, window `bw` rows, `bcast[r * bmd + j]` the
    /// weight of window row `r` for value `j` of the `bg * m * d` values of a step.
    /// Built only where a specialisation of [`dense_bcast`] will use it (so it is tiny).
    bg: usize,
    bw: usize,
    bcast: Vec<T>,
    /// AVX2 copies of the hot loops may run (x86-64, detected at run time).
    avx2: bool,
    closed: bool,
    ghost: GhostMode,
    n: usize,
    d: usize,
    steps: Vec<Step>,
    /// Final level: global indices `first ..= first + rows - 1`.
    first: i128,
    rows: usize,
    /// `log2` of the largest factor by which the refinement may grow magnitudes
    /// (mask gain and ghost points, all levels): results are scanned for overflow only
    /// when this bound cannot prove them finite.
    log2_growth: f64,
}

/// Most bytes of per-thread level buffers before wide data is refined in column chunks
/// (long masks on data with many columns: the buffers hold `span x d` values).
const SCRATCH_BYTES: usize = 32 << 20;

/// Shapes the broadcast kernels are specialised for: `(d, bg * m * d)`, window `<= 8`.
const BCAST_SHAPES: [(usize, usize); 11] = [
    (1, 4),
    (1, 6),
    (2, 4),
    (2, 6),
    (2, 8),
    (3, 6),
    (3, 9),
    (3, 12),
    (4, 8),
    (4, 12),
    (4, 16),
];

fn bcast_fits(d: usize, md: usize, bw: usize) -> bool {
    (1..=8).contains(&bw) && BCAST_SHAPES.contains(&(d, md))
}

/// Zeroed buffer of `len` values; allocation failure is an error, not an abort.
fn try_zeroed<T: Real>(len: usize, what: &str) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| {
        KernelError::budget(format!(
            "cannot allocate the kernel's {what} ({len} values)"
        ))
    })?;
    v.resize(len, T::default());
    Ok(v)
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
        let mut steps = Vec::new();
        let mut rows = n;
        for _ in 0..levels {
            let next = rows.checked_mul(mask.arity).ok_or_else(|| {
                KernelError::new(format!(
                    "output size overflows: {n} * {}^{levels}",
                    mask.arity
                ))
            })?;
            steps.push(Step {
                in_first: 0,
                in_last: rows as i128 - 1,
            });
            rows = next;
        }
        rows.checked_mul(d)
            .ok_or_else(|| KernelError::new(format!("output size overflows ({rows} * {d})")))?;
        let growth = levels as f64 * mask.gain().log2();
        Self::build(&mask, true, GhostMode::None, n, d, steps, 0, rows, growth)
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
        let levels = validate_plan(plan, n, d, &mask, ghost)?;
        let steps: Vec<Step> = levels
            .iter()
            .map(|lv| {
                let in_first = lv.e_first + lv.gl as i128;
                Step {
                    in_first,
                    in_last: in_first + lv.n_in as i128 - 1,
                }
            })
            .collect();
        let (first, rows) = match levels.last() {
            Some(lv) => (lv.out_first, lv.out_count),
            None => (0, n),
        };
        let log2_gain = mask.gain().log2();
        let growth = levels
            .iter()
            .map(|lv| log2_gain + ghost_log2_growth(ghost, lv.gl.max(lv.gr)))
            .sum();
        Self::build(&mask, false, ghost, n, d, steps, first, rows, growth)
    }

    #[allow(clippy::too_many_arguments)]
    fn build(
        mask: &Mask,
        closed: bool,
        ghost: GhostMode,
        n: usize,
        d: usize,
        steps: Vec<Step>,
        first: i128,
        rows: usize,
        log2_growth: f64,
    ) -> Result<Self> {
        let m = mask.arity;
        if T::MAX < f64::MAX {
            if let Some(k) = mask.coeffs.iter().position(|c| c.abs() > T::MAX) {
                return Err(KernelError::float_range(format!(
                    "mask coefficient a_{} = {:e} overflows {} (largest {:e}); compute in \
                     float64",
                    mask.start as i128 + k as i128,
                    mask.coeffs[k],
                    T::NAME,
                    T::MAX
                )));
            }
        }
        // Table sizes follow from the caps on arity and span (MAX_ARITY, MAX_TAPS): the
        // residue tables hold `m` entries, `dense` `m * w <= len + m` values.
        let trange: Vec<Option<(usize, usize)>> = (0..m).map(|k0| mask.nonzero_terms(k0)).collect();
        let t0 = trange.iter().flatten().map(|r| r.0).min().unwrap_or(0);
        let t1 = trange.iter().flatten().map(|r| r.1).max().unwrap_or(0);
        let w = t1 - t0 + 1;
        let dense_len = m
            .checked_mul(w)
            .ok_or_else(|| KernelError::budget("kernel table size overflows"))?;
        let mut dense = try_zeroed::<T>(dense_len, "coefficient table")?;
        let rules: Vec<Vec<(usize, T)>> = trange
            .iter()
            .enumerate()
            .map(|(k0, tr)| match tr {
                None => Vec::new(),
                Some((lo, hi)) => (*lo..=*hi)
                    .filter_map(|t| {
                        let c = mask.coeffs[k0 + t * m];
                        (c != 0.0).then(|| (t, T::from_f64(c)))
                    })
                    .collect(),
            })
            .collect();
        for (k0, rule) in rules.iter().enumerate() {
            for &(t, c) in rule {
                dense[k0 * w + (t1 - t)] = c;
            }
        }
        let mut f = Fused {
            m,
            start: mask.start as i128,
            rules,
            trange,
            t1,
            w,
            dense,
            bg: 1,
            bw: w,
            bcast: Vec::new(),
            avx2: detect_avx2(),
            closed,
            ghost,
            n,
            d,
            steps,
            first,
            rows,
            log2_growth,
        };
        f.set_bcast();
        Ok(f)
    }

    /// The broadcast table for the current `d` (empty where no specialisation fits).
    fn set_bcast(&mut self) {
        let (m, w, d) = (self.m, self.w, self.d);
        // Steps of `bg` groups so that a step holds at least 4 values.
        let md = m.saturating_mul(d);
        let bg = 4usize.div_ceil(md).max(1);
        let bw = w + bg - 1;
        self.bg = bg;
        self.bw = bw;
        self.bcast = Vec::new();
        if !bcast_fits(d, bg * md, bw) {
            return;
        }
        let bmd = bg * md;
        let mut bcast = vec![T::default(); bw * bmd];
        for gi in 0..bg {
            for k0 in 0..m {
                for r in 0..w {
                    let c = self.dense[k0 * w + r];
                    for q in 0..d {
                        bcast[(gi + r) * bmd + gi * md + k0 * d + q] = c;
                    }
                }
            }
        }
        self.bcast = bcast;
    }

    /// The same refinement for curves of `dc` columns (a column chunk of wide data).
    fn with_columns(&self, dc: usize) -> Self {
        let mut f = self.clone();
        f.d = dc;
        f.set_bcast();
        f
    }

    /// Rows of each block of one curve, and whether a batch runs one task per curve.
    fn blocking(&self, b: usize) -> (usize, bool) {
        self.blocking_for(self.d, b)
    }

    fn blocking_for(&self, d: usize, b: usize) -> (usize, bool) {
        let block_rows = (BLOCK_VALUES / d).max(16);
        (block_rows, self.rows <= block_rows * 2 && b > 1)
    }

    /// Upper bound of the values one thread's level buffers hold for blocks of
    /// `block` final rows (levels `0 .. k-1`; the last level is written to `out`).
    fn scratch_rows(&self, block: usize) -> (usize, usize) {
        let k = self.steps.len();
        if k == 0 {
            return (0, 0);
        }
        let m = self.m;
        let (mut need, mut most) = (block, 0usize);
        for _ in 0..k {
            // Rows a level needs for `need` finer rows: `need / m` groups plus the
            // window, plus the end rows ghosts are made of (open polygons).
            let e = (need / m).saturating_add(self.w).saturating_add(2);
            let (buf, real) = if self.closed {
                (e, e)
            } else {
                (e.saturating_mul(2).saturating_add(2), e.saturating_add(2))
            };
            most = most.max(buf);
            need = real;
        }
        (most, need)
    }

    /// Bytes of one thread's working buffers for blocks of `block` rows and `d` columns.
    fn scratch_bytes(&self, block: usize, d: usize) -> usize {
        let buffers = if self.steps.len() >= 2 { 2 } else { 1 };
        let (rows, rows0) = self.scratch_rows(block);
        let values = rows.saturating_mul(d).saturating_mul(buffers);
        // Level-0 copies (one per wrap of a closed polygon), spans and level programs.
        let copies = (rows0 / self.n).saturating_add(2);
        let prog = copies
            .saturating_mul(24)
            .saturating_add(self.steps.len().saturating_mul(256));
        values
            .saturating_mul(std::mem::size_of::<T>())
            .saturating_add(prog)
    }

    /// Column chunk width for wide data: `d` itself unless one thread's buffers would
    /// exceed [`SCRATCH_BYTES`].
    fn column_chunk(&self) -> usize {
        let mut dc = self.d;
        while dc > 1 {
            let block = (BLOCK_VALUES / dc).max(16).saturating_mul(2).min(self.rows);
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
        let m = self.m;
        let nnz: usize = self.rules.iter().map(Vec::len).sum();
        let tables = m
            .checked_mul(48)? // rules and trange headers
            .checked_add(nnz.checked_mul(16)?)?
            .checked_add(self.dense.len().checked_mul(size)?)?
            .checked_add(self.bcast.len().checked_mul(size)?)?;
        let dc = self.column_chunk();
        let (block_rows, per_curve) = self.blocking_for(dc, b);
        let (units, block) = if per_curve {
            (b, self.rows)
        } else {
            (self.rows.div_ceil(block_rows), block_rows.min(self.rows))
        };
        let live = effective_threads(threads).min(units.max(1));
        let scratch = live.checked_mul(self.scratch_bytes(block, dc))?;
        let chunks = if dc < self.d {
            b.checked_mul(self.n.checked_add(self.rows)?)?
                .checked_mul(dc)?
                .checked_mul(size)?
        } else {
            0
        };
        tables.checked_add(scratch)?.checked_add(chunks)
    }

    /// Rows of the final level.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// `(k0, jtop)` of output `i`: its terms are `P[jtop - t]`.
    #[inline]
    fn terms(&self, i: i128) -> (usize, i128) {
        let s = i - self.start;
        let m = self.m as i128;
        (s.rem_euclid(m) as usize, s.div_euclid(m))
    }

    /// Input rows read by outputs `a ..= b` (`None` when they read nothing).
    fn need(&self, a: i128, b: i128) -> Option<(i128, i128)> {
        let m = self.m as i128;
        let mut lo: Option<i128> = None;
        let mut hi: Option<i128> = None;
        for i in a..=b.min(a + m - 1) {
            let (k0, jtop) = self.terms(i);
            if let Some((_, tmax)) = self.trange[k0] {
                let v = jtop - tmax as i128;
                lo = Some(lo.map_or(v, |x| x.min(v)));
            }
        }
        for i in (b - m + 1).max(a)..=b {
            let (k0, jtop) = self.terms(i);
            if let Some((tmin, _)) = self.trange[k0] {
                let v = jtop - tmin as i128;
                hi = Some(hi.map_or(v, |x| x.max(v)));
            }
        }
        Some((lo?, hi?))
    }

    /// Spans of levels `0 .. k-1` for final rows `a ..= b` (global), into `spans`.
    fn plan_block(&self, a: i128, b: i128, spans: &mut Vec<Span>) {
        let k = self.steps.len();
        spans.clear();
        spans.resize(k, Span::default());
        let (mut ra, mut rb, mut empty) = (a, b, false);
        for l in (0..k).rev() {
            let st = self.steps[l];
            let need = if empty { None } else { self.need(ra, rb) };
            let Some((ea, eb)) = need else {
                spans[l] = Span {
                    empty: true,
                    ..Span::default()
                };
                empty = true;
                continue;
            };
            let span = if self.closed {
                Span {
                    lo: ea,
                    hi: eb,
                    rlo: ea,
                    rhi: eb,
                    empty: false,
                }
            } else {
                // Real rows read directly, plus the end rows the ghosts are made of.
                let mut rlo = ea.max(st.in_first);
                let mut rhi = eb.min(st.in_last);
                if ea < st.in_first {
                    let sup = match self.ghost {
                        GhostMode::Reflect => st.in_first - ea,
                        _ => 1,
                    };
                    rlo = st.in_first;
                    rhi = rhi.max((st.in_first + sup).min(st.in_last));
                }
                if eb > st.in_last {
                    let sup = match self.ghost {
                        GhostMode::Reflect => eb - st.in_last,
                        _ => 1,
                    };
                    rhi = st.in_last;
                    rlo = rlo.min((st.in_last - sup).max(st.in_first));
                }
                Span {
                    lo: ea.min(rlo),
                    hi: eb.max(rhi),
                    rlo,
                    rhi,
                    empty: false,
                }
            };
            spans[l] = span;
            ra = span.rlo;
            rb = span.rhi;
        }
    }

    /// Work out everything about final rows `a ..= a + count - 1` that does not depend
    /// on the point values: the spans, the input copies and each level's row split.
    /// A batch of curves shares one program, so this runs once per thread, not per curve.
    fn program(&self, a: i128, count: usize, prog: &mut Program) {
        let d = self.d;
        let k = self.steps.len();
        self.plan_block(a, a + count as i128 - 1, &mut prog.spans);
        prog.copies.clear();
        let s0 = prog.spans[0];
        if !s0.empty {
            let n = self.n as i128;
            let mut j = s0.rlo;
            while j <= s0.rhi {
                // Control point `src` (an open plan's first level may start anywhere).
                let src = if self.closed {
                    j.rem_euclid(n)
                } else {
                    j - self.steps[0].in_first
                };
                let len = if self.closed {
                    (s0.rhi - j + 1).min(n - src)
                } else {
                    s0.rhi - j + 1
                };
                prog.copies
                    .push((src as usize * d, (j - s0.lo) as usize * d, len as usize * d));
                j += len;
            }
        }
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
                    (
                        dst.rlo,
                        (dst.rhi - dst.rlo + 1) as usize,
                        (dst.rlo - dst.lo) as usize * d,
                        (dst.hi - dst.lo + 1) as usize * d,
                    )
                }
            };
            prog.ops
                .push(LevelOp::new(self, src_first, rows_first, rows, o0, len));
        }
        prog.key = Some((a, count));
    }

    /// Compute final rows `a ..= a + out.len()/d - 1` of one curve into `out`.
    fn block(&self, points: &[T], a: i128, out: &mut [T], scratch: &mut Scratch<T>) {
        let d = self.d;
        let k = self.steps.len();
        let count = out.len() / d;
        if count == 0 {
            return;
        }
        if k == 0 {
            let off = (a - self.first) as usize * d;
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
            grow(cur, (s0.hi - s0.lo + 1) as usize * d);
            for &(src, dst, len) in &prog.copies {
                cur[dst..dst + len].copy_from_slice(&points[src..src + len]);
            }
            self.ghosts(cur, &s0, &self.steps[0]);
        }
        for (l, op) in prog.ops.iter().enumerate() {
            let src_buf: &[T] = if prog.spans[l].empty { &[] } else { cur };
            if l + 1 == k {
                op.run(self, src_buf, out);
            } else {
                let dst = prog.spans[l + 1];
                if !dst.empty {
                    grow(next, op.len);
                    op.run(self, src_buf, &mut next[op.o0..op.o0 + op.rows * d]);
                    self.ghosts(next, &dst, &self.steps[l + 1]);
                }
                std::mem::swap(cur, next);
            }
        }
    }

    /// Fill the ghost rows of a span buffer from its real rows.
    fn ghosts(&self, buf: &mut [T], sp: &Span, st: &Step) {
        if self.closed || (sp.lo >= sp.rlo && sp.hi <= sp.rhi) {
            return;
        }
        let d = self.d;
        let at = |j: i128| (j - sp.lo) as usize * d;
        for j in sp.lo..sp.rlo {
            let g = st.in_first - j; // >= 1
            let (a, o) = (at(st.in_first), at(j));
            let b = match self.ghost {
                GhostMode::Reflect => at(st.in_first + g),
                _ => at(st.in_first + 1),
            };
            for q in 0..d {
                let (pa, pb) = (buf[a + q], buf[b + q]);
                buf[o + q] = match self.ghost {
                    GhostMode::Reflect => pa + pa - pb,
                    _ => pa - T::from_f64(g as f64) * (pb - pa),
                };
            }
        }
        for j in sp.rhi + 1..=sp.hi {
            let g = j - st.in_last;
            let (a, o) = (at(st.in_last), at(j));
            let b = match self.ghost {
                GhostMode::Reflect => at(st.in_last - g),
                _ => at(st.in_last - 1),
            };
            for q in 0..d {
                let (pa, pb) = (buf[a + q], buf[b + q]);
                buf[o + q] = match self.ghost {
                    GhostMode::Reflect => pa + pa - pb,
                    _ => pa + T::from_f64(g as f64) * (pa - pb),
                };
            }
        }
    }

    /// Refine a batch: `points` holds `b` curves of `n x d`, `out` `b` curves of
    /// `rows x d`. `threads == 0` uses all cores; more threads than cores are clamped.
    ///
    /// A finite input whose result overflows the dtype is refused (`out` then holds
    /// unspecified values).
    pub fn run(&self, points: &[T], out: &mut [T], threads: usize) -> Result<()> {
        let (n, d, rows) = (self.n, self.d, self.rows);
        let in_len = n * d; // validated at construction
        let out_len = rows * d;
        if !points.len().is_multiple_of(in_len) {
            bail!(
                "points buffer has {} values, not a multiple of n * d = {in_len}",
                points.len()
            );
        }
        let b = points.len() / in_len;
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
        self.check_result(points, out)
    }

    fn run_direct(&self, points: &[T], out: &mut [T], b: usize, threads: usize) {
        let (in_len, out_len, d) = (self.n * self.d, self.rows * self.d, self.d);
        let (block_rows, per_curve) = self.blocking(b);
        if per_curve {
            // Many small curves: one task per curve.
            for_units(out, out_len, threads, 8, |s, c, o| {
                self.block(&points[c * in_len..(c + 1) * in_len], self.first, o, s);
            });
        } else {
            for (o, p) in out.chunks_mut(out_len).zip(points.chunks(in_len)) {
                for_units(o, block_rows * d, threads, 1, |s, t, chunk| {
                    let a = self.first + (t * block_rows) as i128;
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
        let (n, d, rows) = (self.n, self.d, self.rows);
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

    /// Refuse a non-finite result of finite input, scanning only when the growth bound
    /// does not already prove every value finite.
    fn check_result(&self, points: &[T], out: &[T]) -> Result<()> {
        if self.log2_growth <= 0.0 {
            return Ok(()); // |out| <= max |points|: finite
        }
        let max_in = points.iter().fold(0.0f64, |a, &x| a.max(x.to_f64().abs()));
        if may_overflow(max_in, self.log2_growth, T::MAX)
            && !out.iter().all(|&x| x.to_f64().is_finite())
        {
            return Err(overflow_error(T::NAME, self.log2_growth));
        }
        Ok(())
    }
}

/// Threads a call may use: `0` (all) and counts above the global pool's size (the
/// cores) are the pool's size.
pub fn effective_threads(threads: usize) -> usize {
    let all = rayon::current_num_threads();
    if threads == 0 {
        all
    } else {
        threads.min(all)
    }
}

/// `f(scratch, unit_index, unit)` for every chunk of `unit` values of `out`, on at most
/// `threads` threads of rayon's global pool (`0`: all of them).
///
/// One pool for the whole process: a thread count below the pool's size splits the units
/// into that many contiguous runs, so no thread pool is ever made per `threads` value.
/// One thread runs on the calling thread.
fn for_units<T: Send, S: Default>(
    out: &mut [T],
    unit: usize,
    threads: usize,
    min_len: usize,
    f: impl Fn(&mut S, usize, &mut [T]) + Sync + Send,
) {
    let unit = unit.max(1);
    let units = out.len().div_ceil(unit);
    let all = rayon::current_num_threads();
    let threads = effective_threads(threads);
    if threads <= 1 || units <= 1 {
        let mut s = S::default();
        for (i, c) in out.chunks_mut(unit).enumerate() {
            f(&mut s, i, c);
        }
    } else if threads >= all {
        out.par_chunks_mut(unit)
            .enumerate()
            .with_min_len(min_len)
            .for_each_init(S::default, |s, (i, c)| f(s, i, c));
    } else {
        let per = units.div_ceil(threads);
        out.par_chunks_mut(unit * per)
            .enumerate()
            .for_each(|(g, run)| {
                let mut s = S::default();
                for (i, c) in run.chunks_mut(unit).enumerate() {
                    f(&mut s, g * per + i, c);
                }
            });
    }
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
    /// Copies of control-point values into the level-0 buffer: `(from, to, len)`.
    copies: Vec<(usize, usize, usize)>,
    ops: Vec<LevelOp>,
}

/// Grow a level buffer to at least `len` values (never shrinks, so no refilling).
fn grow<T: Real>(buf: &mut Vec<T>, len: usize) {
    if buf.len() < len {
        buf.resize(len, T::default());
    }
}

/// One level's rows of a block with every index worked out: partial groups at the ends
/// go row by row, whole groups of `m` rows in the dense window form.
#[derive(Debug, Clone, Copy, Default)]
struct LevelOp {
    /// Rows computed, written from value `o0` of a destination buffer of `len` values.
    rows: usize,
    o0: usize,
    len: usize,
    /// Residue and source row (relative to the source buffer) of the first row.
    k0: usize,
    idx: isize,
    /// Rows before the first whole group, whole groups, and broadcast steps of them.
    head: usize,
    groups: usize,
    bsteps: usize,
    /// First window row of the first group, as an index into the source buffer.
    w0: usize,
    /// Residue and source row of the first row after the whole groups.
    tail_k0: usize,
    tail_idx: isize,
}

impl LevelOp {
    fn new<T: Real>(
        f: &Fused<T>,
        src_first: i128,
        a: i128,
        rows: usize,
        o0: usize,
        len: usize,
    ) -> Self {
        let m = f.m;
        let (k0, jtop) = f.terms(a);
        let mut op = LevelOp {
            rows,
            o0,
            len,
            k0,
            // May be out of range (negative) only for rows without terms.
            idx: (jtop - src_first) as isize,
            ..LevelOp::default()
        };
        if rows == 0 || f.rules.iter().all(|r| r.is_empty()) {
            return op;
        }
        let head = ((m - k0) % m).min(rows);
        let groups = (rows - head) / m;
        if groups == 0 {
            return op;
        }
        let g0 = a + head as i128;
        let (_, gtop) = f.terms(g0);
        let (tail_k0, ttop) = f.terms(g0 + (groups * m) as i128);
        op.head = head;
        op.groups = groups;
        op.bsteps = groups / f.bg;
        op.w0 = (gtop - f.t1 as i128 - src_first) as usize;
        op.tail_k0 = tail_k0;
        op.tail_idx = (ttop - src_first) as isize;
        op
    }

    /// Compute the rows into `out` (exactly `rows * d` values) from `src`.
    fn run<T: Real>(&self, f: &Fused<T>, src: &[T], out: &mut [T]) {
        let (m, d) = (f.m, f.d);
        if self.groups == 0 {
            return rows_sparse(f, src, self.k0, self.idx, out);
        }
        let (h, rest) = out.split_at_mut(self.head * d);
        rows_sparse(f, src, self.k0, self.idx, h);
        let (body, tail) = rest.split_at_mut(self.groups * m * d);
        let (sb, rest_groups) = body.split_at_mut(self.bsteps * f.bg * m * d);
        if self.bsteps == 0 || !dense_bcast(f, src, self.w0, sb) {
            dense_any(f, src, self.w0, sb);
        }
        dense_any(f, src, self.w0 + self.bsteps * f.bg, rest_groups);
        rows_sparse(f, src, self.tail_k0, self.tail_idx, tail);
    }
}

fn check_shape(n: usize, d: usize) -> Result<()> {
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

fn dense_any<T: Real>(f: &Fused<T>, src: &[T], w0: usize, body: &mut [T]) {
    if body.is_empty() {
        return;
    }
    match f.d {
        1 => dense_w::<T, 1>(f, src, w0, body),
        2 => dense_w::<T, 2>(f, src, w0, body),
        3 => dense_w::<T, 3>(f, src, w0, body),
        4 => dense_w::<T, 4>(f, src, w0, body),
        _ => dense_groups_dyn(f, src, w0, body),
    }
}

fn detect_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

macro_rules! bcast_table {
    ($f:ident, $src:ident, $w0:ident, $body:ident; $( ($d:literal, $md:literal) ),* ) => {
        match ($f.d, $f.bg * $f.m * $f.d) {
            $( ($d, $md) => match $f.bw {
                1 => run_b::<T, $d, $md, 1>($f, $src, $w0, $body),
                2 => run_b::<T, $d, $md, 2>($f, $src, $w0, $body),
                3 => run_b::<T, $d, $md, 3>($f, $src, $w0, $body),
                4 => run_b::<T, $d, $md, 4>($f, $src, $w0, $body),
                5 => run_b::<T, $d, $md, 5>($f, $src, $w0, $body),
                6 => run_b::<T, $d, $md, 6>($f, $src, $w0, $body),
                7 => run_b::<T, $d, $md, 7>($f, $src, $w0, $body),
                8 => run_b::<T, $d, $md, 8>($f, $src, $w0, $body),
                _ => return false,
            }, )*
            _ => return false,
        }
    };
}

/// Whole steps of `bg` groups in the broadcast form; `false` when no specialisation fits.
fn dense_bcast<T: Real>(f: &Fused<T>, src: &[T], w0: usize, body: &mut [T]) -> bool {
    bcast_table!(f, src, w0, body;
        (1, 4), (1, 6), (2, 4), (2, 6), (2, 8), (3, 6), (3, 9), (3, 12),
        (4, 8), (4, 12), (4, 16));
    true
}

#[inline(always)]
fn run_b<T: Real, const D: usize, const MD: usize, const W: usize>(
    f: &Fused<T>,
    src: &[T],
    w0: usize,
    body: &mut [T],
) {
    #[cfg(target_arch = "x86_64")]
    if f.avx2 {
        // SAFETY: `avx2` is set only where the CPU has AVX2 and FMA.
        unsafe { dense_b_avx2::<T, D, MD, W>(&f.bcast, src, w0, f.bg, body) };
        return;
    }
    dense_b::<T, D, MD, W, false>(&f.bcast, src, w0, f.bg, body)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn dense_b_avx2<T: Real, const D: usize, const MD: usize, const W: usize>(
    cvs: &[T],
    src: &[T],
    w0: usize,
    step: usize,
    body: &mut [T],
) {
    dense_b::<T, D, MD, W, true>(cvs, src, w0, step, body)
}

/// Steps of `MD` output values from windows of `W` rows of `D` values, advancing `step`
/// rows per step: value `j` is `sum_r cv[r][j] * win[r][j % D]`. With `FMA` the sums use
/// fused multiply-adds (only where the CPU has them: `mul_add` is slow in software).
#[inline(always)]
fn dense_b<T: Real, const D: usize, const MD: usize, const W: usize, const FMA: bool>(
    cvs: &[T],
    src: &[T],
    w0: usize,
    step: usize,
    body: &mut [T],
) {
    let ns = body.len() / MD;
    if ns == 0 {
        return;
    }
    let mut cv = [[T::default(); MD]; W];
    for (r, row) in cv.iter_mut().enumerate() {
        row.copy_from_slice(&cvs[r * MD..(r + 1) * MD]);
    }
    let sd = step * D;
    let all = &src[w0 * D..w0 * D + (ns - 1) * sd + W * D];
    for (s, grp) in body.chunks_exact_mut(MD).enumerate() {
        let win = &all[s * sd..s * sd + W * D];
        let mut acc = [T::default(); MD];
        for j in 0..MD {
            acc[j] = cv[0][j] * win[j % D];
        }
        for r in 1..W {
            for j in 0..MD {
                let x = win[r * D + j % D];
                acc[j] = if FMA {
                    cv[r][j].mul_add(x, acc[j])
                } else {
                    acc[j] + cv[r][j] * x
                };
            }
        }
        grp.copy_from_slice(&acc);
    }
}

fn dense_w<T: Real, const D: usize>(f: &Fused<T>, src: &[T], w0: usize, body: &mut [T]) {
    match f.w {
        1 => dense_groups::<T, D, 1>(f, src, w0, body),
        2 => dense_groups::<T, D, 2>(f, src, w0, body),
        3 => dense_groups::<T, D, 3>(f, src, w0, body),
        4 => dense_groups::<T, D, 4>(f, src, w0, body),
        5 => dense_groups::<T, D, 5>(f, src, w0, body),
        6 => dense_groups::<T, D, 6>(f, src, w0, body),
        7 => dense_groups::<T, D, 7>(f, src, w0, body),
        8 => dense_groups::<T, D, 8>(f, src, w0, body),
        _ => dense_groups_dyn(f, src, w0, body),
    }
}

#[inline(always)]
fn dense_groups<T: Real, const D: usize, const W: usize>(
    f: &Fused<T>,
    src: &[T],
    w0: usize,
    body: &mut [T],
) {
    let m = f.m;
    let dense = &f.dense[..m * W];
    for (g, grp) in body.chunks_exact_mut(m * D).enumerate() {
        let base = (w0 + g) * D;
        let win = &src[base..base + W * D];
        for (row, c) in grp.chunks_exact_mut(D).zip(dense.chunks_exact(W)) {
            let mut acc = [T::default(); D];
            for r in 0..W {
                for q in 0..D {
                    acc[q] += c[r] * win[r * D + q];
                }
            }
            row.copy_from_slice(&acc);
        }
    }
}

fn dense_groups_dyn<T: Real>(f: &Fused<T>, src: &[T], w0: usize, body: &mut [T]) {
    let (m, d, w) = (f.m, f.d, f.w);
    for (g, grp) in body.chunks_exact_mut(m * d).enumerate() {
        let base = (w0 + g) * d;
        let win = &src[base..base + w * d];
        for (row, c) in grp.chunks_exact_mut(d).zip(f.dense.chunks_exact(w)) {
            row.fill(T::default());
            for (r, &cr) in c.iter().enumerate() {
                if cr != T::default() {
                    for (o, &x) in row.iter_mut().zip(&win[r * d..r * d + d]) {
                        *o += cr * x;
                    }
                }
            }
        }
    }
}

/// Rows one by one from residue `k0` and source row `idx` on (see [`LevelOp`]).
fn rows_sparse<T: Real>(f: &Fused<T>, src: &[T], k0: usize, idx: isize, out: &mut [T]) {
    match f.d {
        1 => rows_d::<T, 1>(f, src, k0, idx, out),
        2 => rows_d::<T, 2>(f, src, k0, idx, out),
        3 => rows_d::<T, 3>(f, src, k0, idx, out),
        4 => rows_d::<T, 4>(f, src, k0, idx, out),
        _ => rows_dyn(f, src, k0, idx, out),
    }
}

#[inline(always)]
fn rows_d<T: Real, const D: usize>(
    f: &Fused<T>,
    src: &[T],
    mut k0: usize,
    mut idx: isize,
    out: &mut [T],
) {
    let m = f.m;
    for row in out.chunks_exact_mut(D) {
        let mut acc = [T::default(); D];
        for &(t, c) in &f.rules[k0] {
            let base = (idx - t as isize) as usize * D;
            let p: &[T; D] = src[base..base + D].try_into().unwrap();
            for q in 0..D {
                acc[q] += c * p[q];
            }
        }
        row.copy_from_slice(&acc);
        k0 += 1;
        if k0 == m {
            k0 = 0;
            idx += 1;
        }
    }
}

fn rows_dyn<T: Real>(f: &Fused<T>, src: &[T], mut k0: usize, mut idx: isize, out: &mut [T]) {
    let (m, d) = (f.m, f.d);
    for row in out.chunks_exact_mut(d) {
        row.fill(T::default());
        for &(t, c) in &f.rules[k0] {
            let base = (idx - t as isize) as usize * d;
            for (o, &p) in row.iter_mut().zip(&src[base..base + d]) {
                *o += c * p;
            }
        }
        k0 += 1;
        if k0 == m {
            k0 = 0;
            idx += 1;
        }
    }
}

// ---------------------------------------------------------------------------
// Stencil tables
// ---------------------------------------------------------------------------

/// A validated sparse stencil table in CSR form: output row `i` is
/// `sum_{k in indptr[i]..indptr[i+1]} weights[k] * P[indices[k]]`.
pub struct Stencils<T> {
    indptr: Vec<usize>,
    indices: Vec<usize>,
    weights: Vec<T>,
    n: usize,
    /// `log2` of the largest row sum of `|weights|` (overflow bound, see `apply`).
    log2_gain: f64,
}

impl<T: Real> Stencils<T> {
    /// Validate CSR arrays for an `n`-column table.
    pub fn new(indptr: &[i64], indices: &[i64], weights: &[f64], n: usize) -> Result<Self> {
        if indptr.is_empty() || indptr[0] != 0 {
            bail!("indptr must be non-empty and start at 0");
        }
        if indices.len() != weights.len() {
            bail!(
                "indices ({}) and weights ({}) differ in length",
                indices.len(),
                weights.len()
            );
        }
        if indptr.windows(2).any(|w| w[1] < w[0]) {
            bail!("indptr must be non-decreasing");
        }
        if *indptr.last().unwrap() as u64 != indices.len() as u64 {
            bail!(
                "indptr must end at the number of entries ({})",
                indices.len()
            );
        }
        if let Some(k) = indices.iter().position(|&j| j < 0 || j as u64 >= n as u64) {
            bail!("indices[{k}] = {} is outside 0..{n}", indices[k]);
        }
        if let Some(k) = weights.iter().position(|w| !w.is_finite()) {
            bail!("weights must be finite (weights[{k}] = {})", weights[k]);
        }
        if let Some(k) = weights.iter().position(|w| w.abs() > T::MAX) {
            return Err(KernelError::float_range(format!(
                "weights[{k}] = {:e} overflows {}; compute in float64",
                weights[k],
                T::NAME
            )));
        }
        let gain = indptr
            .windows(2)
            .map(|r| {
                weights[r[0] as usize..r[1] as usize]
                    .iter()
                    .map(|w| w.abs())
                    .sum::<f64>()
            })
            .fold(0.0, f64::max);
        Ok(Stencils {
            log2_gain: gain.log2(),
            indptr: indptr.iter().map(|&v| v as usize).collect(),
            indices: indices.iter().map(|&v| v as usize).collect(),
            weights: weights.iter().map(|&w| T::from_f64(w)).collect(),
            n,
        })
    }

    /// Output rows.
    pub fn rows(&self) -> usize {
        self.indptr.len() - 1
    }

    /// Apply to `b` curves of `n x d` (`points`) into `b` curves of `rows x d` (`out`).
    pub fn apply(&self, points: &[T], d: usize, out: &mut [T], threads: usize) -> Result<()> {
        check_shape(self.n, d)?;
        let (in_len, rows) = (self.n * d, self.rows());
        let out_len = rows
            .checked_mul(d)
            .ok_or_else(|| KernelError::new("output size overflows"))?;
        if !points.len().is_multiple_of(in_len) {
            bail!(
                "points buffer has {} values, not a multiple of n * d = {in_len}",
                points.len()
            );
        }
        let b = points.len() / in_len;
        if Some(out.len()) != b.checked_mul(out_len) {
            bail!("out has {} values, expected {b} x {out_len}", out.len());
        }
        if b == 0 || rows == 0 {
            return Ok(());
        }
        let chunk = (BLOCK_VALUES / d).max(16);
        if rows <= chunk * 2 && b > 1 {
            for_units(out, out_len, threads, 8, |_: &mut (), c, o| {
                self.rows_into(&points[c * in_len..(c + 1) * in_len], d, 0, o)
            });
        } else {
            for (o, p) in out.chunks_mut(out_len).zip(points.chunks(in_len)) {
                for_units(o, chunk * d, threads, 1, |_: &mut (), t, c| {
                    self.rows_into(p, d, t * chunk, c)
                });
            }
        }
        // Each row's magnitude is at most (sum of its |weights|) x max |points|.
        if self.log2_gain > 0.0 {
            let max_in = points.iter().fold(0.0f64, |a, &x| a.max(x.to_f64().abs()));
            if may_overflow(max_in, self.log2_gain, T::MAX)
                && !out.iter().all(|&x| x.to_f64().is_finite())
            {
                return Err(overflow_error(T::NAME, self.log2_gain));
            }
        }
        Ok(())
    }

    fn rows_into(&self, p: &[T], d: usize, first: usize, out: &mut [T]) {
        for (r, row) in out.chunks_exact_mut(d).enumerate() {
            let i = first + r;
            row.fill(T::default());
            for k in self.indptr[i]..self.indptr[i + 1] {
                let (j, w) = (self.indices[k], self.weights[k]);
                for (o, &x) in row.iter_mut().zip(&p[j * d..j * d + d]) {
                    *o += w * x;
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------
// Tests: the fused kernel against the per-level path
// ---------------------------------------------------------------------------

#[cfg(test)]
mod tests {
    use super::*;
    use crate::refine::{refine_closed, refine_open};

    use crate::test_rng::Rng;

    fn close(a: &[f64], b: &[f64]) -> bool {
        let scale = b.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-12 * scale)
    }

    #[test]
    fn closed_fused_matches_per_level() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for it in 0..300 {
            let (m, len, start) = rng.mask_shape();
            let n = rng.range(1, 40) as usize;
            let d = [1, 2, 3, 4, 5][it % 5];
            let levels = rng.range(0, 5);
            let b = rng.range(1, 5) as usize;
            let coeffs = rng.vec(len);
            let p = rng.vec(b * n * d);
            let f = Fused::<f64>::closed(n, d, &coeffs, start, m, levels).unwrap();
            let mut out = vec![0.0; b * f.rows() * d];
            f.run(&p, &mut out, it % 3).unwrap();
            for c in 0..b {
                let (want, rows) = refine_closed(
                    &p[c * n * d..(c + 1) * n * d],
                    n,
                    d,
                    &coeffs,
                    start,
                    m,
                    levels,
                )
                .unwrap();
                assert_eq!(rows, f.rows());
                let got = &out[c * rows * d..(c + 1) * rows * d];
                assert!(close(got, &want), "case {it}");
            }
        }
    }

    #[test]
    fn portable_and_simd_paths_agree() {
        // The same cases with the run-time SIMD dispatch off.
        let mut rng = Rng(0x1234_5678_9abc_def0);
        for it in 0..200 {
            let (m, len, start) = rng.mask_shape();
            let n = rng.range(1, 40) as usize;
            let d = [1, 2, 3, 4, 5][it % 5];
            let levels = rng.range(0, 5);
            let coeffs = rng.vec(len);
            let p = rng.vec(n * d);
            let mut f = Fused::<f64>::closed(n, d, &coeffs, start, m, levels).unwrap();
            f.avx2 = false;
            let mut out = vec![0.0; f.rows() * d];
            f.run(&p, &mut out, 1).unwrap();
            let (want, _) = refine_closed(&p, n, d, &coeffs, start, m, levels).unwrap();
            assert!(close(&out, &want), "case {it}");
        }
    }

    #[test]
    fn closed_fused_large_blocks() {
        // Several blocks per curve, both thread modes.
        let c = [-1.0, 0.0, 9.0, 16.0, 9.0, 0.0, -1.0].map(|x| x / 16.0);
        let mut rng = Rng(7);
        let p = rng.vec(1000 * 2);
        let (want, rows) = refine_closed(&p, 1000, 2, &c, -3, 2, 6).unwrap();
        for threads in [0, 1, 2] {
            let f = Fused::<f64>::closed(1000, 2, &c, -3, 2, 6).unwrap();
            let mut out = vec![0.0; rows * 2];
            f.run(&p, &mut out, threads).unwrap();
            assert!(close(&out, &want));
        }
    }

    /// Plans as subdiv.plan makes them: ghosts as needed, output = max valid run.
    fn plan_for(
        coeffs: &[f64],
        start: i64,
        m: i64,
        n: usize,
        levels: usize,
        g: i64,
        mode: i64,
    ) -> Option<Vec<PlanRow>> {
        let mask = Mask::new(coeffs, start, m).ok()?;
        let mut plan = Vec::new();
        let (mut first, mut cn) = (0i64, n as i64);
        for _ in 0..levels {
            let (gl, gr) = if mode == 0 {
                (0, 0)
            } else {
                (g.min(cn - 1), g.min(cn - 1))
            };
            let (e_lo, e_hi) = (first - gl, first + cn - 1 + gr);
            // valid outputs: needed range inside [e_lo, e_hi]
            let ok = |i: i64| {
                let (k0, jtop, _) = mask.terms(i as i128);
                match mask.nonzero_terms(k0) {
                    None => true,
                    Some((lo, hi)) => {
                        jtop - hi as i128 >= e_lo as i128 && jtop - lo as i128 <= e_hi as i128
                    }
                }
            };
            let lo = (m * e_lo - 20..m * e_hi + 20).find(|&i| ok(i) && ok(i + 1))?;
            let mut hi = lo;
            while ok(hi + 1) && hi < m * e_hi + 20 {
                hi += 1;
            }
            if hi - lo + 1 < 2 {
                return None;
            }
            plan.push(PlanRow::from([gl, gr, first, lo, hi - lo + 1]));
            first = lo;
            cn = hi - lo + 1;
        }
        Some(plan)
    }

    #[test]
    fn open_fused_matches_per_level() {
        let mut rng = Rng(0xfeed_f00d_1234_5678);
        let mut done = 0;
        for it in 0..600 {
            let (m, len, start) = rng.mask_shape();
            let n = rng.range(2, 30) as usize;
            let d = [1, 2, 3, 5][it % 4];
            let levels = rng.range(0, 4) as usize;
            let mode = (it % 3) as i64;
            let g = rng.range(0, 4);
            let b = rng.range(1, 5) as usize;
            let mut coeffs = rng.vec(len);
            if len > 3 && it % 5 == 0 {
                coeffs[1] = 0.0; // interior zero
                coeffs[0] = 0.0; // zero at a sub-mask end
            }
            let Some(plan) = plan_for(&coeffs, start, m, n, levels, g, mode) else {
                continue;
            };
            let p = rng.vec(b * n * d);
            let f = Fused::<f64>::open(n, d, &coeffs, start, m, &plan, mode).unwrap();
            let mut out = vec![0.0; b * f.rows() * d];
            f.run(&p, &mut out, it % 3).unwrap();
            for c in 0..b {
                let (want, rows) = refine_open(
                    &p[c * n * d..(c + 1) * n * d],
                    n,
                    d,
                    &coeffs,
                    start,
                    m,
                    &plan,
                    mode,
                )
                .unwrap();
                assert_eq!(rows, f.rows());
                assert!(
                    close(&out[c * rows * d..(c + 1) * rows * d], &want),
                    "case {it}"
                );
            }
            done += 1;
        }
        assert!(done > 200, "only {done} cases");
    }

    #[test]
    fn open_fused_long_curve_every_mode() {
        let c = [-1.0, 0.0, 9.0, 16.0, 9.0, 0.0, -1.0].map(|x| x / 16.0);
        let mut rng = Rng(11);
        let n = 3000;
        let p = rng.vec(n * 3);
        for mode in 0..3 {
            let plan = plan_for(&c, -3, 2, n, 5, 2, mode).unwrap();
            let (want, _) = refine_open(&p, n, 3, &c, -3, 2, &plan, mode).unwrap();
            let f = Fused::<f64>::open(n, 3, &c, -3, 2, &plan, mode).unwrap();
            let mut out = vec![0.0; f.rows() * 3];
            f.run(&p, &mut out, 2).unwrap();
            assert!(close(&out, &want));
        }
    }

    #[test]
    fn float32_close_to_float64() {
        let c = [0.25, 0.75, 0.75, 0.25];
        let mut rng = Rng(3);
        let p = rng.vec(50 * 2);
        let p32: Vec<f32> = p.iter().map(|&x| x as f32).collect();
        let (want, rows) = refine_closed(&p, 50, 2, &c, -2, 2, 4).unwrap();
        let f = Fused::<f32>::closed(50, 2, &c, -2, 2, 4).unwrap();
        let mut out = vec![0.0f32; rows * 2];
        f.run(&p32, &mut out, 0).unwrap();
        assert!(out
            .iter()
            .zip(&want)
            .all(|(a, b)| (*a as f64 - b).abs() < 1e-5));
    }

    #[test]
    fn run_rejects_bad_sizes() {
        let f = Fused::<f64>::closed(4, 2, &[0.5, 1.0, 0.5], -1, 2, 2).unwrap();
        let p = vec![0.0; 8];
        assert!(f.run(&p, &mut [0.0; 31], 0).unwrap_err().0.contains("out"));
        assert!(f.run(&p[..7], &mut [0.0; 32], 0).is_err());
        assert!(f.run(&p, &mut [0.0; 32], 3).is_ok());
        assert!(Fused::<f64>::closed(0, 2, &[1.0], 0, 2, 1).is_err());
        assert!(Fused::<f64>::closed(2, 2, &[1.0], 0, 2, -1).is_err());
        assert!(Fused::<f64>::closed(2, 2, &[1.0], 0, 2, 200).is_err());
    }

    #[test]
    fn stencils_apply_and_validate() {
        // Chaikin on 3 closed points as a table.
        let indptr = [0, 2, 4, 6, 8, 10, 12];
        let indices = [0, 2, 0, 1, 1, 0, 1, 2, 2, 1, 2, 0];
        let w = [
            0.75, 0.25, 0.75, 0.25, 0.75, 0.25, 0.75, 0.25, 0.75, 0.25, 0.75, 0.25,
        ];
        let s = Stencils::<f64>::new(&indptr, &indices, &w, 3).unwrap();
        let p = [1.0, 2.0, 3.0];
        let mut out = vec![0.0; 6];
        s.apply(&p, 1, &mut out, 1).unwrap();
        assert!(close(&out, &[1.5, 1.25, 1.75, 2.25, 2.75, 2.5]));
        assert!(Stencils::<f64>::new(&[0, 1], &[3], &[1.0], 3).is_err());
        assert!(Stencils::<f64>::new(&[0, 2], &[0], &[1.0], 3).is_err());
        assert!(Stencils::<f64>::new(&[1, 1], &[0], &[1.0], 3).is_err());
        assert!(Stencils::<f64>::new(&[0, 1], &[0], &[f64::NAN], 3).is_err());
        assert!(s.apply(&p, 1, &mut [0.0; 5], 1).is_err());
    }
}

// ---------------------------------------------------------------------------
// Tests: hardening (caps, tables, chunking, overflow, threads)
// ---------------------------------------------------------------------------

#[cfg(test)]
mod hardening {
    use super::*;
    use crate::refine::{refine_closed, refine_open, ErrorKind, MAX_ARITY, MAX_TAPS};
    use crate::test_rng::Rng;

    fn close(a: &[f64], b: &[f64]) -> bool {
        let scale = b.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-12 * scale)
    }

    #[test]
    fn caps_refuse_before_any_table() {
        for arity in [MAX_ARITY as i64 + 1, 1 << 31, 1 << 62, i64::MAX] {
            let e = Fused::<f64>::closed(2, 1, &[1.0, 1.0], 0, arity, 0)
                .err()
                .unwrap();
            assert!(e.0.contains("arity"), "{}", e.0);
        }
        assert!(Fused::<f64>::closed(2, 1, &[1.0, 1.0], 0, MAX_ARITY as i64, 1).is_ok());
        let long = vec![1.0; MAX_TAPS + 1];
        assert!(Fused::<f64>::closed(2, 1, &long, 0, 2, 1).is_err());
    }

    #[test]
    fn open_plans_may_start_anywhere() {
        // The audit's cases: in_first != 0 on the first plan row.
        let p = [0.0, 1.0];
        let plan = [PlanRow::from([0, 0, -1, 1, 4])];
        let (want, _) = refine_open(&p, 2, 1, &[1.0], 1, 4, &plan, 0).unwrap();
        let f = Fused::<f64>::open(2, 1, &[1.0], 1, 4, &plan, 0).unwrap();
        let mut out = vec![0.0; 4];
        f.run(&p, &mut out, 1).unwrap();
        assert_eq!(out, want);
        let p = [1.0; 6];
        let plan = [PlanRow::from([0, 1, 1, 0, 8])];
        let (want, _) = refine_open(&p, 3, 2, &[0.25], -7, 4, &plan, 2).unwrap();
        let f = Fused::<f64>::open(3, 2, &[0.25], -7, 4, &plan, 2).unwrap();
        let mut out = vec![0.0; 16];
        f.run(&p, &mut out, 1).unwrap();
        assert!(close(&out, &want));
    }

    #[test]
    fn wide_data_runs_in_column_chunks() {
        // A long mask on many columns: buffers of span x d would be large.
        let mut rng = Rng(5);
        let (n, d, len) = (3, 20_000, 1200);
        let c = rng.vec(len);
        let p = rng.vec(n * d);
        for levels in [1, 2] {
            let f = Fused::<f64>::closed(n, d, &c, -600, 2, levels).unwrap();
            assert!(f.column_chunk() < d);
            let ws = f.workspace_bytes(1, 0).unwrap();
            assert!(ws < 4 * SCRATCH_BYTES + 8 * (n + f.rows()) * d, "{ws}");
            let mut out = vec![0.0; f.rows() * d];
            f.run(&p, &mut out, 0).unwrap();
            let (want, _) = refine_closed(&p, n, d, &c, -600, 2, levels).unwrap();
            assert!(close(&out, &want));
        }
    }

    #[test]
    fn tables_stay_small_for_wide_data() {
        // The broadcast table is built only where a specialisation uses it.
        let c = vec![1.0 / 2000.0; 4000];
        let f = Fused::<f64>::closed(2, 100_000, &c, -2000, 2, 1).unwrap();
        assert!(f.bcast.is_empty());
        assert!(f.workspace_bytes(1, 0).unwrap() < 64 << 20);
        for &(d, md) in &BCAST_SHAPES {
            // every listed shape has a kernel: dense_bcast does not fall back
            let m = md / d;
            if m < 2 {
                continue;
            }
            let f = Fused::<f64>::closed(4, d, &vec![0.5; 2 * m], 0, m as i64, 1).unwrap();
            if f.bg * f.m * f.d == md {
                assert!(!f.bcast.is_empty(), "{d} {md}");
            }
        }
    }

    #[test]
    fn float32_range_and_overflow_are_refused() {
        let e = Fused::<f32>::closed(4, 2, &[1e39, 1.0, -1e39], -1, 2, 1)
            .err()
            .unwrap();
        assert_eq!(e.1, ErrorKind::FloatRange);
        let f = Fused::<f64>::closed(4, 1, &[1e256, 1e256], 0, 2, 3).unwrap();
        let p = [1e100, 0.0, 0.0, 0.0];
        let mut out = vec![0.0; 32];
        assert_eq!(f.run(&p, &mut out, 1).unwrap_err().1, ErrorKind::FloatRange);
        let f = Fused::<f32>::closed(4, 1, &[1e20, 1e20], 0, 2, 2).unwrap();
        let mut out = vec![0.0f32; 16];
        let e = f.run(&[1.0, 2.0, 3.0, 4.0], &mut out, 1).unwrap_err();
        assert_eq!(e.1, ErrorKind::FloatRange);
        // the same values are fine when the bound proves them finite
        let f = Fused::<f32>::closed(4, 1, &[0.5, 0.5], 0, 2, 2).unwrap();
        assert!(f.run(&[3e38, 3e38, 3e38, 3e38], &mut out, 1).is_ok());
        let (_, e) = (
            0,
            refine_closed(&p, 4, 1, &[1e256, 1e256], 0, 2, 3).unwrap_err(),
        );
        assert_eq!(e.1, ErrorKind::FloatRange);
    }

    #[test]
    fn every_thread_count_gives_the_same_result() {
        let c = [-1.0, 0.0, 9.0, 16.0, 9.0, 0.0, -1.0].map(|x| x / 16.0);
        let mut rng = Rng(9);
        let p = rng.vec(3 * 700 * 2);
        let f = Fused::<f64>::closed(700, 2, &c, -3, 2, 5).unwrap();
        let mut want = vec![0.0; 3 * f.rows() * 2];
        f.run(&p, &mut want, 1).unwrap();
        for threads in [0, 2, 3, 7, 4096, usize::MAX] {
            let mut out = vec![0.0; want.len()];
            f.run(&p, &mut out, threads).unwrap();
            assert_eq!(out, want, "threads {threads}");
        }
    }
}
