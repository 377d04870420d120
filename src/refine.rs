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

/// Validate the whole plan against the masks (one for every level, or one per level), the
/// input size and ghost mode.
pub(crate) fn validate_plan(
    plan: &[PlanRow],
    n: usize,
    d: usize,
    masks: &[Mask],
    ghost: GhostMode,
) -> Result<Vec<Level>> {
    let mut levels = Vec::with_capacity(plan.len());
    let mut n_in = n;
    let mut prev_out_first: Option<i64> = None;
    for (k, row) in plan.iter().enumerate() {
        let mask = &masks[k.min(masks.len().saturating_sub(1))];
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
    let levels = validate_plan(plan, n, d, std::slice::from_ref(&mask), ghost)?;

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

#[cfg(test)]
#[path = "refine_tests.rs"]
mod tests;
