//! Pure-Rust refinement kernels for stationary univariate subdivision.
//!
//! Mask convention: one level of subdivision with arity `m` maps a polygon
//! `p^k` to `p^{k+1}_i = sum_j a_{i - m j} p^k_j`, where the mask coefficient
//! `a_e` is `coeffs[e - start]` for `e = start .. start + coeffs.len() - 1`
//! and zero elsewhere.  An output point needs only the input points that carry a
//! non-zero coefficient: zero entries at the ends of a sub-mask are skipped, both
//! in the computation and in the open-polygon plan check.
//!
//! Points are stored row-major: `n` rows of `d` columns in a flat `&[f64]`.
//!
//! Index arithmetic on global indices is done in `i128` (all inputs are `i64`
//! or `usize`, so a handful of additions/subtractions can never overflow);
//! sizes are computed with checked `usize` arithmetic.  No function here
//! panics on bad input: everything is reported as a [`KernelError`].

use std::borrow::Cow;
use std::fmt;

/// What kind of refusal a [`KernelError`] is (each maps to its own Python exception).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// Invalid arguments: shapes, mask, plan, caps.
    Invalid,
    /// Work tables or buffers larger than the kernel accepts to allocate.
    Budget,
    /// Coefficients outside the float range of the dtype, or a non-finite result
    /// from finite input (overflow).
    FloatRange,
}

/// Error raised for invalid arguments (mapped to `ValueError` subclasses in Python).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KernelError(pub String, pub ErrorKind);

impl KernelError {
    /// An invalid-argument error.
    pub fn new(msg: impl Into<String>) -> Self {
        KernelError(msg.into(), ErrorKind::Invalid)
    }
    pub fn budget(msg: impl Into<String>) -> Self {
        KernelError(msg.into(), ErrorKind::Budget)
    }
    pub fn float_range(msg: impl Into<String>) -> Self {
        KernelError(msg.into(), ErrorKind::FloatRange)
    }
}

/// Largest arity the kernels accept. No published stationary scheme comes near it; it
/// keeps the per-residue tables (one entry per residue class) small.
pub const MAX_ARITY: usize = 1 << 16;
/// Most mask coefficients (the span `stop - start + 1`, interior zeros included).
pub const MAX_TAPS: usize = 1 << 20;

impl fmt::Display for KernelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for KernelError {}

pub type Result<T> = std::result::Result<T, KernelError>;

macro_rules! bail {
    ($($arg:tt)*) => { return Err(KernelError::new(format!($($arg)*))) };
}

/// Ghost-point extension rule for open polygons.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GhostMode {
    /// No ghost points (ghost counts must be zero).
    None,
    /// Point reflection: `2 Q[first] - Q[first + g]`, `2 Q[last] - Q[last - g]`.
    Reflect,
    /// Linear extrapolation of the first/last edge.
    Linear,
}

impl GhostMode {
    pub fn from_code(code: i64) -> Result<Self> {
        match code {
            0 => Ok(GhostMode::None),
            1 => Ok(GhostMode::Reflect),
            2 => Ok(GhostMode::Linear),
            _ => bail!("ghost_mode must be 0 (none), 1 (reflection) or 2 (linear), got {code}"),
        }
    }
}

/// A validated subdivision mask.
#[derive(Debug, Clone)]
pub struct Mask<'a> {
    pub(crate) coeffs: &'a [f64],
    pub(crate) start: i64,
    pub(crate) arity: usize,
    /// For each residue class `k0 < m`: the range `s_lo..=s_hi` of term numbers whose
    /// coefficient `coeffs[k0 + s m]` is non-zero (`None` when all are zero). Zero
    /// coefficients at the ends of a sub-mask neither read input nor need it to exist,
    /// so interpolatory rules such as `P_{2i} = P_i` stay usable next to a boundary.
    pub(crate) nonzero: Vec<Option<(usize, usize)>>,
}

impl<'a> Mask<'a> {
    pub fn new(coeffs: &'a [f64], start: i64, arity: i64) -> Result<Self> {
        if arity < 2 {
            bail!("arity must be >= 2, got {arity}");
        }
        let arity = usize::try_from(arity)
            .ok()
            .filter(|&m| m <= MAX_ARITY)
            .ok_or_else(|| {
                KernelError::new(format!(
                    "arity {arity} is too large: the kernel accepts 2 <= arity <= {MAX_ARITY} \
                     (its per-residue tables and index arithmetic would overflow beyond that)"
                ))
            })?;
        if coeffs.is_empty() {
            bail!("coeffs must be non-empty");
        }
        if coeffs.len() > MAX_TAPS {
            bail!(
                "the mask has {} coefficients (span); the kernel accepts at most {MAX_TAPS}",
                coeffs.len()
            );
        }
        if let Some(pos) = coeffs.iter().position(|c| !c.is_finite()) {
            return Err(KernelError::float_range(format!(
                "coeffs must be finite (coeffs[{pos}] = {}): a coefficient beyond the float \
                 range",
                coeffs[pos]
            )));
        }
        // Residue classes k0 >= len have no terms at all; store only the others.
        let nonzero = (0..arity.min(coeffs.len()))
            .map(|k0| {
                let count = (coeffs.len() - 1 - k0) / arity + 1;
                let nz: Vec<usize> = (0..count)
                    .filter(|&s| coeffs[k0 + s * arity] != 0.0)
                    .collect();
                nz.first().map(|&lo| (lo, *nz.last().unwrap()))
            })
            .collect();
        Ok(Mask {
            coeffs,
            start,
            arity,
            nonzero,
        })
    }

    /// Largest sum of `|coefficient|` over the residue classes: one level multiplies the
    /// largest magnitude of a polygon by at most this (`inf` if the sum overflows).
    pub(crate) fn gain(&self) -> f64 {
        let m = self.arity;
        (0..m.min(self.coeffs.len()))
            .map(|k0| {
                self.coeffs[k0..]
                    .iter()
                    .step_by(m)
                    .map(|c| c.abs())
                    .sum::<f64>()
            })
            .fold(0.0, f64::max)
    }

    /// Non-zero term range `(s_lo, s_hi)` of residue class `k0`.
    #[inline]
    pub(crate) fn nonzero_terms(&self, k0: usize) -> Option<(usize, usize)> {
        self.nonzero.get(k0).copied().flatten()
    }

    /// For output global index `i`: `(k0, jhi, count)` such that the terms of
    /// `out[i]` are `coeffs[k0 + s m] * P[jhi - s]` for `s = 0 .. count - 1`.
    #[inline]
    pub(crate) fn terms(&self, i: i128) -> (usize, i128, usize) {
        let m = self.arity as i128;
        let s = i - self.start as i128;
        let k0 = s.rem_euclid(m) as usize; // < m
        let jhi = s.div_euclid(m);
        (k0, jhi, self.count(k0))
    }

    /// Number of support exponents congruent to `start + k0` (mod m), `k0 < m`.
    #[inline]
    fn count(&self, k0: usize) -> usize {
        let len = self.coeffs.len();
        if k0 < len {
            (len - 1 - k0) / self.arity + 1
        } else {
            0
        }
    }
}

/// `log2` of the factor by which ghost points may exceed the largest magnitude of the
/// polygon they extend: `2a - b` (reflection) is at most 3 times it, `a - g (b - a)`
/// (linear, `g` up to `gmax`) at most `2 gmax + 1` times.
pub(crate) fn ghost_log2_growth(ghost: GhostMode, gmax: usize) -> f64 {
    match (ghost, gmax) {
        (_, 0) | (GhostMode::None, _) => 0.0,
        (GhostMode::Reflect, _) => 3f64.log2(),
        (GhostMode::Linear, g) => (2.0 * g as f64 + 1.0).log2(),
    }
}

/// Whether a result may have overflowed: inputs of magnitude up to `max_in`, grown by at
/// most `2^log2_growth`, may reach `limit` (one bit of margin for rounding). When this is
/// false the result is proven finite and need not be scanned.
pub(crate) fn may_overflow(max_in: f64, log2_growth: f64, limit: f64) -> bool {
    if max_in == 0.0 {
        return false;
    }
    let bound = max_in.log2() + log2_growth;
    bound.is_nan() || bound >= limit.log2() - 1.0
}

/// The refusal for a non-finite result computed from finite input.
pub(crate) fn overflow_error(dtype: &str, log2_growth: f64) -> KernelError {
    KernelError::float_range(format!(
        "the refined values overflow {dtype}: the input is finite but the result is not \
         (the mask and boundary can grow values by up to 2^{log2_growth:.1}); scale the \
         points or the mask down{}",
        if dtype == "float32" {
            ", or compute in float64"
        } else {
            ""
        }
    ))
}

/// Refuse a non-finite `out` unless the growth bound already proves it finite.
fn check_result(points: &[f64], out: &[f64], log2_growth: f64) -> Result<()> {
    if log2_growth <= 0.0 {
        return Ok(()); // |out| <= max |points|, finite
    }
    let max_in = points.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if may_overflow(max_in, log2_growth, f64::MAX) && !out.iter().all(|x| x.is_finite()) {
        return Err(overflow_error("float64", log2_growth));
    }
    Ok(())
}

fn check_points(points: &[f64], n: usize, d: usize) -> Result<()> {
    if d == 0 {
        bail!("points must have at least one column (d >= 1)");
    }
    if n == 0 {
        bail!("points must have at least one row");
    }
    let total = n
        .checked_mul(d)
        .ok_or_else(|| KernelError::new(format!("points shape ({n}, {d}) overflows")))?;
    if points.len() != total {
        bail!(
            "points buffer has {} values, expected {n} * {d} = {total}",
            points.len()
        );
    }
    Ok(())
}

/// Allocate a zeroed buffer, reporting allocation failure as an error.
fn zeroed(len: usize) -> Result<Vec<f64>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len)
        .map_err(|_| KernelError::new(format!("cannot allocate an output of {len} values")))?;
    v.resize(len, 0.0);
    Ok(v)
}

fn size_mul(a: usize, b: usize, what: &str) -> Result<usize> {
    a.checked_mul(b)
        .ok_or_else(|| KernelError::new(format!("{what} overflows ({a} * {b})")))
}

#[inline]
fn axpy(out: &mut [f64], c: f64, src: &[f64]) {
    for (o, s) in out.iter_mut().zip(src) {
        *o += c * s;
    }
}

// ---------------------------------------------------------------------------
// Closed (periodic) polygons
// ---------------------------------------------------------------------------

/// One periodic level: `p` has `n` rows, `out` has `m n` rows (zeroed).
fn closed_level(p: &[f64], n: usize, d: usize, mask: &Mask, out: &mut [f64]) {
    let m = mask.arity;
    let (mut k0, jhi, _) = mask.terms(0);
    // Wrapped index of jhi; stepping j -> j - 1 wraps n - 1 <- 0, so any number
    // of wraps (n smaller than the support) accumulates correctly.
    let mut jw = jhi.rem_euclid(n as i128) as usize;
    for row in out.chunks_exact_mut(d) {
        let cnt = mask.count(k0);
        let mut j = jw;
        for s in 0..cnt {
            let c = mask.coeffs[k0 + s * m];
            axpy(row, c, &p[j * d..j * d + d]);
            j = if j == 0 { n - 1 } else { j - 1 };
        }
        k0 += 1;
        if k0 == m {
            k0 = 0;
            jw += 1;
            if jw == n {
                jw = 0;
            }
        }
    }
}

/// Periodic refinement, `levels` times.  `points` is `n x d` row-major.
/// Returns `(data, rows)` with `rows = n * arity^levels`.
pub fn refine_closed(
    points: &[f64],
    n: usize,
    d: usize,
    coeffs: &[f64],
    start: i64,
    arity: i64,
    levels: i64,
) -> Result<(Vec<f64>, usize)> {
    let mask = Mask::new(coeffs, start, arity)?;
    check_points(points, n, d)?;
    if levels < 0 {
        bail!("levels must be >= 0, got {levels}");
    }
    // Validate the final size up front (overflow of rows or rows * d).
    let mut rows = n;
    for _ in 0..levels {
        rows = rows.checked_mul(mask.arity).ok_or_else(|| {
            KernelError::new(format!(
                "output size overflows: {n} * {}^{levels}",
                mask.arity
            ))
        })?;
    }
    size_mul(rows, d, "output size")?;
    // The i128 index arithmetic needs m * n to fit comfortably, which it does
    // since it fits in usize.

    let mut cur: Cow<[f64]> = Cow::Borrowed(points);
    let mut cur_n = n;
    for _ in 0..levels {
        let next_n = cur_n * mask.arity; // checked above
        let mut out = zeroed(next_n * d)?;
        closed_level(&cur, cur_n, d, &mask, &mut out);
        cur = Cow::Owned(out);
        cur_n = next_n;
    }
    check_result(points, &cur, levels as f64 * mask.gain().log2())?;
    Ok((cur.into_owned(), cur_n))
}

// ---------------------------------------------------------------------------
// Open polygons with a refinement plan
// ---------------------------------------------------------------------------

/// One row of the open-refinement plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlanRow {
    pub ghost_left: i64,
    pub ghost_right: i64,
    pub in_first: i64,
    pub out_first: i64,
    pub out_count: i64,
}

impl From<[i64; 5]> for PlanRow {
    fn from(r: [i64; 5]) -> Self {
        PlanRow {
            ghost_left: r[0],
            ghost_right: r[1],
            in_first: r[2],
            out_first: r[3],
            out_count: r[4],
        }
    }
}

/// A plan level after validation, with sizes as `usize`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Level {
    pub(crate) gl: usize,
    pub(crate) gr: usize,
    pub(crate) n_in: usize,
    /// Global index of the first extended point (`in_first - gl`).
    pub(crate) e_first: i128,
    pub(crate) out_first: i128,
    pub(crate) out_count: usize,
}

fn to_usize(v: i64, what: &str, k: usize) -> Result<usize> {
    usize::try_from(v)
        .map_err(|_| KernelError::new(format!("plan row {k}: {what} must be >= 0, got {v}")))
}

/// Validate the whole plan against the mask, the input size and ghost mode.
pub(crate) fn validate_plan(
    plan: &[PlanRow],
    n: usize,
    d: usize,
    mask: &Mask,
    ghost: GhostMode,
) -> Result<Vec<Level>> {
    let mut levels = Vec::with_capacity(plan.len());
    let mut n_in = n;
    let mut prev_out_first: Option<i64> = None;
    for (k, row) in plan.iter().enumerate() {
        let gl = to_usize(row.ghost_left, "ghost_left", k)?;
        let gr = to_usize(row.ghost_right, "ghost_right", k)?;
        let out_count = to_usize(row.out_count, "out_count", k)?;
        if out_count == 0 {
            bail!("plan row {k}: out_count must be >= 1");
        }
        if let Some(of) = prev_out_first {
            if row.in_first != of {
                bail!(
                    "plan row {k}: in_first = {} does not match out_first = {of} of row {}",
                    row.in_first,
                    k - 1
                );
            }
        }
        let gmax = gl.max(gr);
        match ghost {
            GhostMode::None => {
                if gmax > 0 {
                    bail!(
                        "plan row {k}: ghost_mode 0 (none) requires zero ghost counts, \
                         got ghost_left = {gl}, ghost_right = {gr}"
                    );
                }
            }
            GhostMode::Reflect => {
                if gmax > n_in - 1 {
                    bail!(
                        "plan row {k}: reflection ghosts need ghost count <= n - 1 = {}, \
                         got ghost_left = {gl}, ghost_right = {gr}",
                        n_in - 1
                    );
                }
            }
            GhostMode::Linear => {
                if gmax > 0 && n_in < 2 {
                    bail!("plan row {k}: linear ghosts need at least 2 points, got {n_in}");
                }
            }
        }
        let e_len = gl
            .checked_add(n_in)
            .and_then(|v| v.checked_add(gr))
            .ok_or_else(|| {
                KernelError::new(format!("plan row {k}: extended polygon size overflows"))
            })?;
        size_mul(e_len, d, "extended polygon size")?;
        size_mul(out_count, d, "output size")?;

        let e_first = row.in_first as i128 - gl as i128;
        let e_last = e_first + e_len as i128 - 1;
        let out_first = row.out_first as i128;
        // For a fixed residue of i mod m the needed j range moves by exactly
        // one per m outputs, so checking the first and last min(count, m)
        // outputs checks every output.
        let edge = out_count.min(mask.arity);
        let firsts = (0..edge).map(|t| out_first + t as i128);
        let lasts = (0..edge).map(|t| out_first + (out_count - 1 - t) as i128);
        for i in firsts.chain(lasts) {
            let (k0, jtop, _) = mask.terms(i);
            let Some((s_lo, s_hi)) = mask.nonzero_terms(k0) else {
                continue;
            };
            let jlo = jtop - s_hi as i128;
            let jhi = jtop - s_lo as i128;
            if jlo < e_first || jhi > e_last {
                bail!(
                    "plan row {k}: output index {i} needs input indices {jlo}..={jhi}, \
                     outside the extended polygon {e_first}..={e_last} \
                     (in_first = {}, n = {n_in}, ghost_left = {gl}, ghost_right = {gr})",
                    row.in_first
                );
            }
        }
        levels.push(Level {
            gl,
            gr,
            n_in,
            e_first,
            out_first,
            out_count,
        });
        n_in = out_count;
        prev_out_first = Some(row.out_first);
    }
    Ok(levels)
}

/// Build the extended polygon (ghost points on both sides).
fn extend(q: &[f64], d: usize, lv: &Level, ghost: GhostMode) -> Result<Vec<f64>> {
    let (n, gl, gr) = (lv.n_in, lv.gl, lv.gr);
    let mut e = zeroed((gl + n + gr) * d)?; // sizes validated
    e[gl * d..(gl + n) * d].copy_from_slice(q);
    let row = |i: usize| &q[i * d..i * d + d];
    let last = n - 1;
    for g in 1..=gl {
        let dst = &mut e[(gl - g) * d..(gl - g + 1) * d];
        match ghost {
            GhostMode::None => unreachable!("validated: no ghosts in mode none"),
            GhostMode::Reflect => {
                for ((o, a), b) in dst.iter_mut().zip(row(0)).zip(row(g)) {
                    *o = 2.0 * a - b;
                }
            }
            GhostMode::Linear => {
                let gf = g as f64;
                for ((o, a), b) in dst.iter_mut().zip(row(0)).zip(row(1)) {
                    *o = a - gf * (b - a);
                }
            }
        }
    }
    for g in 1..=gr {
        let at = gl + last + g;
        let dst = &mut e[at * d..(at + 1) * d];
        match ghost {
            GhostMode::None => unreachable!("validated: no ghosts in mode none"),
            GhostMode::Reflect => {
                for ((o, a), b) in dst.iter_mut().zip(row(last)).zip(row(last - g)) {
                    *o = 2.0 * a - b;
                }
            }
            GhostMode::Linear => {
                let gf = g as f64;
                for ((o, a), b) in dst.iter_mut().zip(row(last)).zip(row(last - 1)) {
                    *o = a + gf * (a - b);
                }
            }
        }
    }
    Ok(e)
}

/// One open level: `e` is the extended polygon whose first row has global
/// index `lv.e_first`; writes `lv.out_count` rows into `out` (zeroed).
fn open_level(e: &[f64], d: usize, mask: &Mask, lv: &Level, out: &mut [f64]) {
    let m = mask.arity;
    let (mut k0, jhi, _) = mask.terms(lv.out_first);
    // Index of jhi into `e`; may be out of range for rows without terms.
    let mut idx = jhi - lv.e_first;
    for row in out.chunks_exact_mut(d) {
        if let Some((s_lo, s_hi)) = mask.nonzero_terms(k0) {
            // Validated: idx - s_hi >= 0 and idx - s_lo < e rows.
            for s in s_lo..=s_hi {
                let j = (idx - s as i128) as usize;
                axpy(row, mask.coeffs[k0 + s * m], &e[j * d..j * d + d]);
            }
        }
        k0 += 1;
        if k0 == m {
            k0 = 0;
            idx += 1;
        }
    }
}

/// Open refinement following `plan` (see the module docs and the Python stub).
/// Returns `(data, rows)` of the final level.
#[allow(clippy::too_many_arguments)]
pub fn refine_open(
    points: &[f64],
    n: usize,
    d: usize,
    coeffs: &[f64],
    start: i64,
    arity: i64,
    plan: &[PlanRow],
    ghost_mode: i64,
) -> Result<(Vec<f64>, usize)> {
    let mask = Mask::new(coeffs, start, arity)?;
    let ghost = GhostMode::from_code(ghost_mode)?;
    check_points(points, n, d)?;
    let levels = validate_plan(plan, n, d, &mask, ghost)?;

    let mut cur: Cow<[f64]> = Cow::Borrowed(points);
    let mut cur_n = n;
    for lv in &levels {
        debug_assert_eq!(lv.n_in, cur_n);
        let ext: Cow<[f64]> = if lv.gl == 0 && lv.gr == 0 {
            Cow::Borrowed(&cur)
        } else {
            Cow::Owned(extend(&cur, d, lv, ghost)?)
        };
        let mut out = zeroed(lv.out_count * d)?;
        open_level(&ext, d, &mask, lv, &mut out);
        drop(ext);
        cur = Cow::Owned(out);
        cur_n = lv.out_count;
    }
    let log2_gain = mask.gain().log2();
    let growth: f64 = levels
        .iter()
        .map(|lv| log2_gain + ghost_log2_growth(ghost, lv.gl.max(lv.gr)))
        .sum();
    check_result(points, &cur, growth)?;
    Ok((cur.into_owned(), cur_n))
}

// ---------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------

#[cfg(test)]
mod tests {
    use super::*;

    use crate::test_rng::Rng;

    fn coef(coeffs: &[f64], start: i64, e: i64) -> Option<f64> {
        let k = e - start;
        if k >= 0 && (k as usize) < coeffs.len() {
            Some(coeffs[k as usize])
        } else {
            None
        }
    }

    fn naive_closed_level(
        p: &[f64],
        n: usize,
        d: usize,
        coeffs: &[f64],
        start: i64,
        m: i64,
    ) -> Vec<f64> {
        let rows = n * m as usize;
        let end = start + coeffs.len() as i64 - 1;
        let mut out = vec![0.0; rows * d];
        for i in 0..rows as i64 {
            // brute force over a generous j window
            let lo = (i - end).div_euclid(m) - 2;
            let hi = (i - start).div_euclid(m) + 2;
            for j in lo..=hi {
                if let Some(c) = coef(coeffs, start, i - m * j) {
                    let jj = j.rem_euclid(n as i64) as usize;
                    for c2 in 0..d {
                        out[i as usize * d + c2] += c * p[jj * d + c2];
                    }
                }
            }
        }
        out
    }

    fn naive_closed(
        p: &[f64],
        n: usize,
        d: usize,
        coeffs: &[f64],
        start: i64,
        m: i64,
        levels: usize,
    ) -> Vec<f64> {
        let mut cur = p.to_vec();
        let mut cn = n;
        for _ in 0..levels {
            cur = naive_closed_level(&cur, cn, d, coeffs, start, m);
            cn *= m as usize;
        }
        cur
    }

    fn ghost_point(
        q: &[f64],
        n: usize,
        d: usize,
        first: i64,
        g_idx: i64,
        mode: GhostMode,
    ) -> Vec<f64> {
        // global index g_idx relative to polygon starting at `first`
        let r = |i: usize| q[i * d..i * d + d].to_vec();
        let last = first + n as i64 - 1;
        if g_idx >= first && g_idx <= last {
            return r((g_idx - first) as usize);
        }
        let (base, other, g) = if g_idx < first {
            let g = first - g_idx;
            (
                r(0),
                if mode == GhostMode::Reflect {
                    r(g as usize)
                } else {
                    r(1)
                },
                g,
            )
        } else {
            let g = g_idx - last;
            (
                r(n - 1),
                if mode == GhostMode::Reflect {
                    r(n - 1 - g as usize)
                } else {
                    r(n - 2)
                },
                g,
            )
        };
        match mode {
            GhostMode::Reflect => base.iter().zip(&other).map(|(a, b)| 2.0 * a - b).collect(),
            GhostMode::Linear => {
                // first - g: Q0 - g (Q1 - Q0); last + g: Ql + g (Ql - Ql-1)
                base.iter()
                    .zip(&other)
                    .map(|(a, b)| a + g as f64 * (a - b))
                    .collect()
            }
            GhostMode::None => unreachable!(),
        }
    }

    /// Naive open refinement; returns Err(()) when a needed j is missing.
    #[allow(clippy::too_many_arguments)]
    fn naive_open(
        p: &[f64],
        n: usize,
        d: usize,
        coeffs: &[f64],
        start: i64,
        m: i64,
        plan: &[PlanRow],
        mode: GhostMode,
    ) -> std::result::Result<Vec<f64>, ()> {
        let end = start + coeffs.len() as i64 - 1;
        let mut cur = p.to_vec();
        let mut cn = n;
        for row in plan {
            let lo_e = row.in_first - row.ghost_left;
            let hi_e = row.in_first + cn as i64 - 1 + row.ghost_right;
            let mut out = vec![0.0; row.out_count as usize * d];
            for t in 0..row.out_count {
                let i = row.out_first + t;
                let lo = (i - end).div_euclid(m) - 2;
                let hi = (i - start).div_euclid(m) + 2;
                for j in lo..=hi {
                    if let Some(c) = coef(coeffs, start, i - m * j) {
                        if j < lo_e || j > hi_e {
                            return Err(());
                        }
                        let pt = ghost_point(&cur, cn, d, row.in_first, j, mode);
                        for c2 in 0..d {
                            out[t as usize * d + c2] += c * pt[c2];
                        }
                    }
                }
            }
            cur = out;
            cn = row.out_count as usize;
        }
        Ok(cur)
    }

    /// Largest contiguous run of outputs fully determined by [e_lo, e_hi].
    fn max_range(coeffs: &[f64], start: i64, m: i64, e_lo: i64, e_hi: i64) -> Option<(i64, i64)> {
        let end = start + coeffs.len() as i64 - 1;
        let ok = |i: i64| {
            let lo = (i - end).div_euclid(m) - 2;
            let hi = (i - start).div_euclid(m) + 2;
            (lo..=hi).all(|j| coef(coeffs, start, i - m * j).is_none() || (j >= e_lo && j <= e_hi))
        };
        let mut best: Option<(i64, i64)> = None;
        let mut run: Option<i64> = None;
        for i in (m * e_lo + start - 3 * m)..=(m * e_hi + end + 3 * m) {
            if ok(i) {
                let s = *run.get_or_insert(i);
                if best.is_none_or(|(a, b)| i - s > b - a) {
                    best = Some((s, i));
                }
            } else {
                run = None;
            }
        }
        best.map(|(a, b)| (a, b - a + 1))
    }

    fn assert_close(a: &[f64], b: &[f64]) {
        assert_eq!(a.len(), b.len());
        let scale = b.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= 1e-12 * scale, "{x} vs {y}");
        }
    }

    #[test]
    fn closed_matches_naive_random() {
        let mut rng = Rng(0x1234_5678_9abc_def1);
        for _ in 0..400 {
            let (m, len, start) = rng.mask_shape();
            let n = rng.range(1, 6) as usize;
            let d = rng.range(1, 3) as usize;
            let levels = rng.range(0, 3) as usize;
            let coeffs = rng.vec(len);
            let p = rng.vec(n * d);
            let (got, rows) = refine_closed(&p, n, d, &coeffs, start, m, levels as i64).unwrap();
            assert_eq!(rows, n * (m as usize).pow(levels as u32));
            assert_close(&got, &naive_closed(&p, n, d, &coeffs, start, m, levels));
        }
    }

    #[test]
    fn closed_wraps_with_tiny_polygon() {
        // n = 1: every output is (sum of the residue-class coefficients) * P0.
        let coeffs = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0];
        let (got, rows) = refine_closed(&[2.0], 1, 1, &coeffs, -3, 2, 1).unwrap();
        assert_eq!(rows, 2);
        // exponents -3..3; i = 0 takes even exponents -2, 0, 2 -> coeffs 2, 4, 6
        assert_eq!(got, vec![2.0 * 12.0, 2.0 * 16.0]);
        // n = 2 with support 7 wraps several times.
        let p = [1.0, 10.0];
        let (got, _) = refine_closed(&p, 2, 1, &coeffs, -3, 2, 1).unwrap();
        assert_close(&got, &naive_closed(&p, 2, 1, &coeffs, -3, 2, 1));
    }

    #[test]
    fn closed_chaikin_known_values() {
        // Chaikin: a = [1,3,3,1]/4 at exponents -2..1 (i - 2j).
        let c = [0.25, 0.75, 0.75, 0.25];
        let p = [0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0];
        let (got, rows) = refine_closed(&p, 4, 2, &c, -2, 2, 1).unwrap();
        assert_eq!(rows, 8);
        // out[0] = a_0 P0 + a_{-2} P1 = .75 P0 + .25 P1
        assert_close(&got[0..2], &[0.25, 0.0]);
        // out[1] = a_1 P0 + a_{-1} P1 = .25 P0 + .75 P1
        assert_close(&got[2..4], &[0.75, 0.0]);
        // out[7] = a_1 P3 + a_{-1} P4 = .25 P3 + .75 P0
        assert_close(&got[14..16], &[0.0, 0.25]);
    }

    #[test]
    fn closed_levels_zero_is_copy() {
        let p = [1.0, 2.0, 3.0, 4.0];
        let (got, rows) = refine_closed(&p, 2, 2, &[1.0], 0, 2, 0).unwrap();
        assert_eq!((got, rows), (p.to_vec(), 2));
    }

    #[test]
    fn closed_errors() {
        let p = [1.0, 2.0];
        assert!(refine_closed(&p, 2, 1, &[1.0], 0, 1, 1)
            .unwrap_err()
            .0
            .contains("arity"));
        assert!(refine_closed(&p, 2, 1, &[], 0, 2, 1)
            .unwrap_err()
            .0
            .contains("coeffs"));
        assert!(refine_closed(&p, 2, 1, &[f64::NAN], 0, 2, 1)
            .unwrap_err()
            .0
            .contains("finite"));
        assert!(refine_closed(&p, 2, 1, &[1.0], 0, 2, -1)
            .unwrap_err()
            .0
            .contains("levels"));
        assert!(refine_closed(&p, 0, 1, &[1.0], 0, 2, 1).is_err());
        assert!(refine_closed(&p, 2, 0, &[1.0], 0, 2, 1).is_err());
        assert!(refine_closed(&p, 3, 1, &[1.0], 0, 2, 1).is_err());
        assert!(refine_closed(&p, 2, 1, &[1.0], 0, 2, 200)
            .unwrap_err()
            .0
            .contains("overflow"));
        assert!(refine_closed(&p, 2, 1, &[1.0], 0, i64::MAX, 2)
            .unwrap_err()
            .0
            .contains("overflow"));
        // extreme start values do not overflow: single exponent i64::MIN
        // (even), so out[i] = P[(i - MIN) / 2 mod 2] for even i, 0 for odd i.
        let (got, _) = refine_closed(&p, 2, 1, &[1.0], i64::MIN, 2, 2).unwrap();
        assert_eq!(got, naive_closed_i128(&p, i64::MIN, 2));
        let (got, _) = refine_closed(&p, 2, 1, &[1.0, 2.0], i64::MAX - 1, 3, 2).unwrap();
        assert_eq!(got.len(), 18);
    }

    /// Two levels of a one-coefficient mask at exponent `start`, with i128 math.
    fn naive_closed_i128(p: &[f64], start: i64, levels: u32) -> Vec<f64> {
        let mut cur = p.to_vec();
        for _ in 0..levels {
            let n = cur.len() as i128;
            cur = (0..2 * n)
                .map(|i| {
                    let s = i - start as i128;
                    if s.rem_euclid(2) == 0 {
                        cur[(s / 2).rem_euclid(n) as usize]
                    } else {
                        0.0
                    }
                })
                .collect();
        }
        cur
    }

    fn random_plan(
        rng: &mut Rng,
        n: usize,
        coeffs: &[f64],
        start: i64,
        m: i64,
        mode: GhostMode,
        levels: usize,
    ) -> Option<Vec<PlanRow>> {
        let mut plan = Vec::new();
        let mut cn = n as i64;
        let mut first = rng.range(-5, 5);
        for _ in 0..levels {
            let (gl, gr) = match mode {
                GhostMode::None => (0, 0),
                GhostMode::Reflect => {
                    (rng.range(0, (cn - 1).min(3)), rng.range(0, (cn - 1).min(3)))
                }
                GhostMode::Linear => {
                    if cn >= 2 {
                        (rng.range(0, 3), rng.range(0, 3))
                    } else {
                        (0, 0)
                    }
                }
            };
            let (of, oc) = max_range(coeffs, start, m, first - gl, first + cn - 1 + gr)?;
            // optionally trim
            let trim_l = if oc > 2 { rng.range(0, 1) } else { 0 };
            let trim_r = if oc > 3 { rng.range(0, 1) } else { 0 };
            let (of, oc) = (of + trim_l, oc - trim_l - trim_r);
            plan.push(PlanRow::from([gl, gr, first, of, oc]));
            first = of;
            cn = oc;
        }
        Some(plan)
    }

    #[test]
    fn open_matches_naive_random() {
        let mut rng = Rng(0xdead_beef_cafe_f00d);
        let mut done = 0;
        for it in 0..1500 {
            let (m, len, start) = rng.mask_shape();
            let n = rng.range(1, 8) as usize;
            let d = rng.range(1, 3) as usize;
            let levels = rng.range(0, 3) as usize;
            let mode = [GhostMode::None, GhostMode::Reflect, GhostMode::Linear][it % 3];
            let code = it as i64 % 3;
            let coeffs = rng.vec(len);
            let p = rng.vec(n * d);
            let Some(plan) = random_plan(&mut rng, n, &coeffs, start, m, mode, levels) else {
                continue;
            };
            let expect = naive_open(&p, n, d, &coeffs, start, m, &plan, mode).expect("plan valid");
            let (got, rows) = refine_open(&p, n, d, &coeffs, start, m, &plan, code).unwrap();
            assert_eq!(rows, plan.last().map_or(n, |r| r.out_count as usize));
            assert_close(&got, &expect);
            done += 1;
        }
        assert!(done > 500, "only {done} cases ran");
    }

    #[test]
    fn open_ghosts_reproduce_lines() {
        // Linear ghosts + linear-reproducing scheme (4-point) keep collinear
        // equally spaced points on the line, including at the ends.
        let c = [-1.0, 0.0, 9.0, 16.0, 9.0, 0.0, -1.0].map(|x| x / 16.0);
        let p: Vec<f64> = (0..5)
            .flat_map(|i| [i as f64, 2.0 * i as f64 + 1.0])
            .collect();
        // exponents -3..3; extended polygon -1..5 (gl = gr = 1) -> outputs i
        // with j in [-1, 5]: i = 2j + e, jlo = ceil((i-3)/2) >= -1 -> i >= 1,
        // jhi = floor((i+3)/2) <= 5 -> i <= 7.
        let plan = [PlanRow::from([1, 1, 0, 1, 7])];
        let (got, rows) = refine_open(&p, 5, 2, &c, -3, 2, &plan, 2).unwrap();
        assert_eq!(rows, 7);
        for t in 0..7 {
            let x = (1 + t) as f64 / 2.0;
            assert_close(&got[2 * t..2 * t + 2], &[x, 2.0 * x + 1.0]);
        }
        // Reflection ghosts: exact values against the naive reference.
        let (got, _) = refine_open(&p, 5, 2, &c, -3, 2, &plan, 1).unwrap();
        let expect = naive_open(&p, 5, 2, &c, -3, 2, &plan, GhostMode::Reflect).unwrap();
        assert_close(&got, &expect);
        // reflection of P0 through itself with g = 1: 2 P0 - P1
        let plan0 = [PlanRow::from([1, 0, 0, -2, 1])];
        let (got, _) = refine_open(&p, 5, 2, &[1.0], 0, 2, &plan0, 1).unwrap();
        assert_close(&got, &[-1.0, -1.0]);
        let (got, _) = refine_open(
            &p,
            5,
            2,
            &[1.0],
            0,
            2,
            &[PlanRow::from([0, 2, 0, 12, 1])],
            1,
        )
        .unwrap();
        // ghost at last + 2 = 6: 2 P4 - P2 = (6, 13)
        assert_close(&got, &[6.0, 13.0]);
        let (got, _) = refine_open(
            &p,
            5,
            2,
            &[1.0],
            0,
            2,
            &[PlanRow::from([3, 0, 0, -6, 1])],
            2,
        )
        .unwrap();
        // linear ghost at -3: P0 - 3 (P1 - P0) = (-3, -5)
        assert_close(&got, &[-3.0, -5.0]);
    }

    #[test]
    fn open_levels_zero_is_copy() {
        let p = [1.0, 2.0, 3.0];
        let (got, rows) = refine_open(&p, 3, 1, &[1.0], 0, 2, &[], 0).unwrap();
        assert_eq!((got, rows), (p.to_vec(), 3));
    }

    #[test]
    fn open_plan_errors() {
        let p = [0.0, 1.0, 2.0, 3.0];
        let c = [0.5, 1.0, 0.5]; // exponents -1..1
        let ok = PlanRow::from([0, 0, 0, 0, 7]);
        assert!(refine_open(&p, 4, 1, &c, -1, 2, &[ok], 0).is_ok());
        let err = |plan: &[PlanRow], mode: i64| {
            refine_open(&p, 4, 1, &c, -1, 2, plan, mode).unwrap_err().0
        };
        // output range too large on either side
        assert!(err(&[PlanRow::from([0, 0, 0, 0, 8])], 0).contains("outside"));
        assert!(err(&[PlanRow::from([0, 0, 0, -1, 8])], 0).contains("outside"));
        // shifted in_first
        assert!(err(&[PlanRow::from([0, 0, 1, 0, 7])], 0).contains("outside"));
        // ghosts in mode 0
        assert!(err(&[PlanRow::from([1, 0, 0, 0, 7])], 0).contains("ghost"));
        // reflection limit g <= n - 1
        assert!(err(&[PlanRow::from([4, 0, 0, 0, 7])], 1).contains("reflection"));
        assert!(refine_open(&p, 4, 1, &c, -1, 2, &[PlanRow::from([3, 3, 0, -6, 19])], 1).is_ok());
        // linear needs n >= 2
        assert!(refine_open(
            &[1.0],
            1,
            1,
            &c,
            -1,
            2,
            &[PlanRow::from([1, 1, 0, -2, 5])],
            2
        )
        .unwrap_err()
        .0
        .contains("linear"));
        // negative counts
        assert!(err(&[PlanRow::from([-1, 0, 0, 0, 7])], 1).contains("ghost_left"));
        assert!(err(&[PlanRow::from([0, -1, 0, 0, 7])], 1).contains("ghost_right"));
        assert!(err(&[PlanRow::from([0, 0, 0, 0, 0])], 0).contains("out_count"));
        assert!(err(&[PlanRow::from([0, 0, 0, 0, -3])], 0).contains("out_count"));
        // chain mismatch
        let e = err(&[ok, PlanRow::from([0, 0, 1, 0, 13])], 0);
        assert!(e.contains("does not match"), "{e}");
        assert!(refine_open(
            &p,
            4,
            1,
            &c,
            -1,
            2,
            &[ok, PlanRow::from([0, 0, 0, 0, 13])],
            0
        )
        .is_ok());
        // second level invalid (validated before any work)
        assert!(err(&[ok, PlanRow::from([0, 0, 0, 0, 14])], 0).contains("plan row 1"));
        // bad ghost mode
        assert!(err(&[ok], 3).contains("ghost_mode"));
        // huge ghosts: overflow / allocation reported as errors
        assert!(!err(&[PlanRow::from([i64::MAX, i64::MAX, 0, 0, 7])], 2).is_empty());
        assert!(!err(&[PlanRow::from([0, 0, i64::MIN, i64::MAX, i64::MAX])], 0).is_empty());
    }

    #[test]
    fn open_without_terms_rows_are_zero() {
        // len < arity: some residues have no terms and give zero rows.
        let p = [1.0, 2.0];
        let (got, _) =
            refine_open(&p, 2, 1, &[3.0], 0, 3, &[PlanRow::from([0, 0, 0, 0, 5])], 0).unwrap();
        assert_eq!(got, vec![3.0, 0.0, 0.0, 6.0, 0.0]);
    }
}
