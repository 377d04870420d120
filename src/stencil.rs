//! The stencil-application core: one level of a subdivision rule applied to the rows of a
//! buffer. Every refinement path of the kernel (fused curves, batches of curves, surfaces,
//! level-dependent masks) computes through [`Stencil::apply`].
//!
//! A [`Stencil`] is one level's mask in kernel form: output row `i` (global index) with
//! residue `k0 = (i - start) mod m` and `jtop = (i - start) div m` is
//! `sum_t c_t * P[jtop - t]` over the non-zero coefficients `c_t = a_{start + k0 + t m}`.
//! A row holds `d` values; `d` is an argument of every call, so one stencil serves curves
//! (`d` coordinates), the rows of a net (`n * d` values) and column chunks alike. A
//! multi-level refinement holds one stencil per distinct mask (a stationary scheme one for
//! all levels, a level-dependent one a stencil per level).
//!
//! Partial groups of `m` rows at the ends of a run go row by row (sparse rules); whole
//! groups use a dense window form, and for a few small shapes a broadcast form with
//! AVX2/FMA copies detected at run time.

use crate::refine::{KernelError, Mask, Result};
use rayon::prelude::*;
use std::ops::{Add, AddAssign, Mul, Sub};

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

macro_rules! real_impl {
    ($t:ty, $name:literal) => {
        impl Real for $t {
            const MAX: f64 = <$t>::MAX as f64;
            const NAME: &'static str = $name;
            #[inline(always)]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn mul_add(self, b: Self, c: Self) -> Self {
                <$t>::mul_add(self, b, c)
            }
        }
    };
}
real_impl!(f64, "float64");
real_impl!(f32, "float32");

/// Shapes the broadcast kernels are specialised for: `(d, bg * m * d)`, window `<= 8`.
pub(crate) const BCAST_SHAPES: [(usize, usize); 11] = [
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
pub(crate) fn try_zeroed<T: Real>(len: usize, what: &str) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| {
        KernelError::budget(format!(
            "cannot allocate the kernel's {what} ({len} values)"
        ))
    })?;
    v.resize(len, T::default());
    Ok(v)
}

/// Grow a level buffer to at least `len` values (never shrinks, so no refilling).
pub(crate) fn grow<T: Real>(buf: &mut Vec<T>, len: usize) {
    if buf.len() < len {
        buf.resize(len, T::default());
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

/// One level of a refinement rule in kernel form (see the module docs).
#[derive(Clone)]
pub struct Stencil<T: Real> {
    pub(crate) m: usize,
    start: i128,
    /// `rules[k0]`: pairs `(t, c)`, output `i` with residue `k0` is `sum c * P[jtop - t]`.
    rules: Vec<Vec<(usize, T)>>,
    /// `(t_min, t_max)` of each residue class with terms.
    trange: Vec<Option<(usize, usize)>>,
    /// Dense form for whole groups of `m` outputs sharing `jtop`: window rows
    /// `jtop - t1 ..= jtop - t0`, `dense[k0 * w + r]` the weight of window row `r`.
    t1: usize,
    pub(crate) w: usize,
    dense: Vec<T>,
    /// Broadcast form for rows of `bd` values: `bg` groups per step, window `bw` rows,
    /// `bcast[r * bmd + j]` the weight of window row `r` for value `j` of the `bg * m * bd`
    /// values of a step. Built only where a specialisation of [`dense_bcast`] will use it.
    bd: usize,
    pub(crate) bg: usize,
    bw: usize,
    pub(crate) bcast: Vec<T>,
    /// AVX2 copies of the hot loops may run (x86-64, detected at run time).
    pub(crate) avx2: bool,
}

impl<T: Real> Stencil<T> {
    /// The kernel form of `mask`, with the broadcast table for rows of `d` values.
    pub fn new(mask: &Mask, d: usize) -> Result<Self> {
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
        let mut s = Stencil {
            m,
            start: mask.start as i128,
            rules,
            trange,
            t1,
            w,
            dense,
            bd: d,
            bg: 1,
            bw: w,
            bcast: Vec::new(),
            avx2: detect_avx2(),
        };
        s.set_width(d);
        Ok(s)
    }

    /// Rebuild the broadcast table for rows of `d` values (empty where none fits).
    pub(crate) fn set_width(&mut self, d: usize) {
        let (m, w) = (self.m, self.w);
        // Steps of `bg` groups so that a step holds at least 4 values.
        let md = m.saturating_mul(d);
        let bg = 4usize.div_ceil(md).max(1);
        let bw = w + bg - 1;
        self.bd = d;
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

    /// Bytes of the tables (`None` if the count overflows).
    pub(crate) fn table_bytes(&self) -> Option<usize> {
        let size = std::mem::size_of::<T>();
        let nnz: usize = self.rules.iter().map(Vec::len).sum();
        self.m
            .checked_mul(48)? // rules and trange headers
            .checked_add(nnz.checked_mul(16)?)?
            .checked_add(self.dense.len().checked_mul(size)?)?
            .checked_add(self.bcast.len().checked_mul(size)?)
    }

    /// `(k0, jtop)` of output `i`: its terms are `P[jtop - t]`.
    #[inline]
    pub(crate) fn terms(&self, i: i128) -> (usize, i128) {
        let s = i - self.start;
        let m = self.m as i128;
        (s.rem_euclid(m) as usize, s.div_euclid(m))
    }

    /// Input rows read by outputs `a ..= b` (`None` when they read nothing).
    pub(crate) fn need(&self, a: i128, b: i128) -> Option<(i128, i128)> {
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

    /// The row split of output rows `a .. a + rows` (global) computed from a source buffer
    /// whose first row has global index `src_first`.
    pub(crate) fn op(&self, src_first: i128, a: i128, rows: usize) -> LevelOp {
        let m = self.m;
        let (k0, jtop) = self.terms(a);
        let mut op = LevelOp {
            rows,
            k0,
            // May be out of range (negative) only for rows without terms.
            idx: (jtop - src_first) as isize,
            ..LevelOp::default()
        };
        if rows == 0 || self.rules.iter().all(|r| r.is_empty()) {
            return op;
        }
        let head = ((m - k0) % m).min(rows);
        let groups = (rows - head) / m;
        if groups == 0 {
            return op;
        }
        let g0 = a + head as i128;
        let (_, gtop) = self.terms(g0);
        let (tail_k0, ttop) = self.terms(g0 + (groups * m) as i128);
        op.head = head;
        op.groups = groups;
        op.w0 = (gtop - self.t1 as i128 - src_first) as usize;
        op.tail_k0 = tail_k0;
        op.tail_idx = (ttop - src_first) as isize;
        op
    }

    /// Compute the rows of `op` into `out` (exactly `op.rows * d` values) from `src`,
    /// rows of `d` values.
    pub(crate) fn apply(&self, op: &LevelOp, src: &[T], d: usize, out: &mut [T]) {
        let m = self.m;
        if d >= WIDE {
            return self.apply_wide(op, src, d, out);
        }
        if op.groups == 0 {
            return rows_sparse(self, src, d, op.k0, op.idx, out);
        }
        let (h, rest) = out.split_at_mut(op.head * d);
        rows_sparse(self, src, d, op.k0, op.idx, h);
        let (body, tail) = rest.split_at_mut(op.groups * m * d);
        let bsteps = if d == self.bd { op.groups / self.bg } else { 0 };
        let (sb, rest_groups) = body.split_at_mut(bsteps * self.bg * m * d);
        if bsteps == 0 || !dense_bcast(self, src, op.w0, sb) {
            dense_any(self, src, d, op.w0, sb);
        }
        dense_any(self, src, d, op.w0 + bsteps * self.bg, rest_groups);
        rows_sparse(self, src, d, op.tail_k0, op.tail_idx, tail);
    }

    /// [`Stencil::apply`] for wide rows: each output row in one pass over its values with
    /// all terms in registers (the same sums in the same order as the dense and sparse
    /// loops, so the same bits).
    fn apply_wide(&self, op: &LevelOp, src: &[T], d: usize, out: &mut [T]) {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is set only where the CPU has AVX2 and FMA.
            return unsafe { apply_wide_avx2(self, op, src, d, out) };
        }
        apply_wide_portable(self, op, src, d, out)
    }
}

/// Rows of at least this many values take the one-pass wide loop.
const WIDE: usize = 16;

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn apply_wide_avx2<T: Real>(s: &Stencil<T>, op: &LevelOp, src: &[T], d: usize, out: &mut [T]) {
    apply_wide_portable(s, op, src, d, out)
}

#[inline(always)]
fn apply_wide_portable<T: Real>(s: &Stencil<T>, op: &LevelOp, src: &[T], d: usize, out: &mut [T]) {
    let (h, rest) = out.split_at_mut(op.head.min(op.rows) * d);
    if op.groups == 0 {
        return rows_wide(s, src, d, op.k0, op.idx, false, out);
    }
    rows_wide(s, src, d, op.k0, op.idx, false, h);
    let (body, tail) = rest.split_at_mut(op.groups * s.m * d);
    // Whole groups sum in window order (source rows ascending), as `dense_groups_dyn`.
    rows_wide(s, src, d, 0, (op.w0 + s.t1) as isize, true, body);
    rows_wide(s, src, d, op.tail_k0, op.tail_idx, false, tail);
}

/// Rows one by one from residue `k0` and source row `idx` on, each in one pass; terms in
/// rule order (source rows descending), or reversed.
#[inline(always)]
fn rows_wide<T: Real>(
    s: &Stencil<T>,
    src: &[T],
    d: usize,
    mut k0: usize,
    mut idx: isize,
    reverse: bool,
    out: &mut [T],
) {
    let m = s.m;
    for row in out.chunks_exact_mut(d) {
        let rule = &s.rules[k0];
        let at = |t: usize| {
            let b = (idx - t as isize) as usize * d;
            &src[b..b + d]
        };
        let tap = |k: usize| {
            let (t, c) = rule[if reverse { rule.len() - 1 - k } else { k }];
            (at(t), c)
        };
        match rule.len() {
            0 => row.fill(T::default()),
            1 => combine::<T, 1>(row, [tap(0)]),
            2 => combine::<T, 2>(row, [tap(0), tap(1)]),
            3 => combine::<T, 3>(row, [tap(0), tap(1), tap(2)]),
            4 => combine::<T, 4>(row, [tap(0), tap(1), tap(2), tap(3)]),
            5 => combine::<T, 5>(row, [tap(0), tap(1), tap(2), tap(3), tap(4)]),
            6 => combine::<T, 6>(row, [tap(0), tap(1), tap(2), tap(3), tap(4), tap(5)]),
            len => {
                row.fill(T::default());
                for k in 0..len {
                    let (x, c) = tap(k);
                    for (o, &v) in row.iter_mut().zip(x) {
                        *o += c * v;
                    }
                }
            }
        }
        k0 += 1;
        if k0 == m {
            k0 = 0;
            idx += 1;
        }
    }
}

/// `row[q] = 0 + c_0 x_0[q] + c_1 x_1[q] + ...`, summed left to right.
#[inline(always)]
fn combine<T: Real, const K: usize>(row: &mut [T], taps: [(&[T], T); K]) {
    let n = row.len();
    let xs: [&[T]; K] = std::array::from_fn(|k| &taps[k].0[..n]);
    let cs: [T; K] = std::array::from_fn(|k| taps[k].1);
    for (q, o) in row.iter_mut().enumerate() {
        let mut acc = T::default();
        for k in 0..K {
            acc += cs[k] * xs[k][q];
        }
        *o = acc;
    }
}

/// One run of rows of a level with every index worked out (see [`Stencil::op`]).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct LevelOp {
    /// Rows computed.
    pub(crate) rows: usize,
    /// Residue and source row (relative to the source buffer) of the first row.
    k0: usize,
    idx: isize,
    /// Rows before the first whole group, and whole groups.
    head: usize,
    groups: usize,
    /// First window row of the first group, as an index into the source buffer.
    w0: usize,
    /// Residue and source row of the first row after the whole groups.
    tail_k0: usize,
    tail_idx: isize,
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
pub(crate) fn for_units<T: Send, S: Default>(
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

// ---------------------------------------------------------------------------
// The loops
// ---------------------------------------------------------------------------

fn dense_any<T: Real>(s: &Stencil<T>, src: &[T], d: usize, w0: usize, body: &mut [T]) {
    if body.is_empty() {
        return;
    }
    match d {
        1 => dense_w::<T, 1>(s, src, w0, body),
        2 => dense_w::<T, 2>(s, src, w0, body),
        3 => dense_w::<T, 3>(s, src, w0, body),
        4 => dense_w::<T, 4>(s, src, w0, body),
        _ => dense_groups_dyn(s, src, d, w0, body),
    }
}

macro_rules! bcast_table {
    ($s:ident, $src:ident, $w0:ident, $body:ident; $( ($d:literal, $md:literal) ),* ) => {
        match ($s.bd, $s.bg * $s.m * $s.bd) {
            $( ($d, $md) => match $s.bw {
                1 => run_b::<T, $d, $md, 1>($s, $src, $w0, $body),
                2 => run_b::<T, $d, $md, 2>($s, $src, $w0, $body),
                3 => run_b::<T, $d, $md, 3>($s, $src, $w0, $body),
                4 => run_b::<T, $d, $md, 4>($s, $src, $w0, $body),
                5 => run_b::<T, $d, $md, 5>($s, $src, $w0, $body),
                6 => run_b::<T, $d, $md, 6>($s, $src, $w0, $body),
                7 => run_b::<T, $d, $md, 7>($s, $src, $w0, $body),
                8 => run_b::<T, $d, $md, 8>($s, $src, $w0, $body),
                _ => return false,
            }, )*
            _ => return false,
        }
    };
}

/// Whole steps of `bg` groups in the broadcast form (rows of `s.bd` values); `false` when
/// no specialisation fits.
pub(crate) fn dense_bcast<T: Real>(s: &Stencil<T>, src: &[T], w0: usize, body: &mut [T]) -> bool {
    bcast_table!(s, src, w0, body;
        (1, 4), (1, 6), (2, 4), (2, 6), (2, 8), (3, 6), (3, 9), (3, 12),
        (4, 8), (4, 12), (4, 16));
    true
}

#[inline(always)]
fn run_b<T: Real, const D: usize, const MD: usize, const W: usize>(
    s: &Stencil<T>,
    src: &[T],
    w0: usize,
    body: &mut [T],
) {
    #[cfg(target_arch = "x86_64")]
    if s.avx2 {
        // SAFETY: `avx2` is set only where the CPU has AVX2 and FMA.
        unsafe { dense_b_avx2::<T, D, MD, W>(&s.bcast, src, w0, s.bg, body) };
        return;
    }
    dense_b::<T, D, MD, W, false>(&s.bcast, src, w0, s.bg, body)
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

fn dense_w<T: Real, const D: usize>(s: &Stencil<T>, src: &[T], w0: usize, body: &mut [T]) {
    match s.w {
        1 => dense_groups::<T, D, 1>(s, src, w0, body),
        2 => dense_groups::<T, D, 2>(s, src, w0, body),
        3 => dense_groups::<T, D, 3>(s, src, w0, body),
        4 => dense_groups::<T, D, 4>(s, src, w0, body),
        5 => dense_groups::<T, D, 5>(s, src, w0, body),
        6 => dense_groups::<T, D, 6>(s, src, w0, body),
        7 => dense_groups::<T, D, 7>(s, src, w0, body),
        8 => dense_groups::<T, D, 8>(s, src, w0, body),
        _ => dense_groups_dyn(s, src, D, w0, body),
    }
}

#[inline(always)]
fn dense_groups<T: Real, const D: usize, const W: usize>(
    s: &Stencil<T>,
    src: &[T],
    w0: usize,
    body: &mut [T],
) {
    let m = s.m;
    let dense = &s.dense[..m * W];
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

fn dense_groups_dyn<T: Real>(s: &Stencil<T>, src: &[T], d: usize, w0: usize, body: &mut [T]) {
    let (m, w) = (s.m, s.w);
    for (g, grp) in body.chunks_exact_mut(m * d).enumerate() {
        let base = (w0 + g) * d;
        let win = &src[base..base + w * d];
        for (row, c) in grp.chunks_exact_mut(d).zip(s.dense.chunks_exact(w)) {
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
fn rows_sparse<T: Real>(s: &Stencil<T>, src: &[T], d: usize, k0: usize, idx: isize, out: &mut [T]) {
    match d {
        1 => rows_d::<T, 1>(s, src, k0, idx, out),
        2 => rows_d::<T, 2>(s, src, k0, idx, out),
        3 => rows_d::<T, 3>(s, src, k0, idx, out),
        4 => rows_d::<T, 4>(s, src, k0, idx, out),
        _ => rows_dyn(s, src, d, k0, idx, out),
    }
}

#[inline(always)]
fn rows_d<T: Real, const D: usize>(
    s: &Stencil<T>,
    src: &[T],
    mut k0: usize,
    mut idx: isize,
    out: &mut [T],
) {
    let m = s.m;
    for row in out.chunks_exact_mut(D) {
        let mut acc = [T::default(); D];
        for &(t, c) in &s.rules[k0] {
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

fn rows_dyn<T: Real>(
    s: &Stencil<T>,
    src: &[T],
    d: usize,
    mut k0: usize,
    mut idx: isize,
    out: &mut [T],
) {
    let m = s.m;
    for row in out.chunks_exact_mut(d) {
        row.fill(T::default());
        for &(t, c) in &s.rules[k0] {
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
