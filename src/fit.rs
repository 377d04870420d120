//! Kernels of `subdiv.fit`: the periodic interpolation solve by recursive filters, and the
//! least-squares normal equations of a limit-curve fit assembled in one pass.
//!
//! Periodic solve. A closed interpolation system `W P = Q` with the circulant stencil
//! `W = c E^-s C(E^-1)^-1 ... ` is factored (by the caller) into real first- and
//! second-order sections, `W^-1 = g E^-s C(E^-1)^-1 A(E)^-1` with `C(z) = prod (1 - b1 z -
//! b2 z^2)` over the roots inside the unit circle and `A` over the reciprocals of those
//! outside (the recursive-filter interpolation of Unser, Aldroubi and Eden 1991). Each
//! section runs as the recursion `y_j = x_j + b1 y_{j-1} + b2 y_{j-2}` (causal, `C`) or
//! `y_j = x_j + b1 y_{j+1} + b2 y_{j+2}` (anti-causal, `A`). The periodic start value is
//! found by running the cascade over the `warm` samples before a block (cyclically) from a
//! zero state: the caller picks `warm` where the cascade's impulse response has fallen
//! below 1e-18 of its peak, so blocks are independent and run in parallel. The residual
//! `W P - Q` is recomputed from the result in the same call.
//!
//! Least squares. With the limit basis sampled (`values`, optional `slopes`, Hermite
//! interpolation as in `subdiv.fit.basis.design_matrix`), data point `i` at parameter
//! `t_i` sees columns `base_i - r`, `r = 0 .. width - 1`, with weights `v_r`; the kernel sums
//! `v_r v_r'` into the upper band of `A^T A` and `v_r q_i` into `A^T q`, over the extended
//! (unfolded) column range, without forming `A`. The caller folds the range onto the
//! control points (periodic wrap or ghost rule).

use crate::refine::{KernelError, Result};
use rayon::prelude::*;

/// One real recursive section `y_j = x_j + b1 y_{j-/+1} + b2 y_{j-/+2}`.
pub type Section = (f64, f64);

fn check_sections(s: &[Section], what: &str) -> Result<()> {
    if s.iter().any(|&(a, b)| !a.is_finite() || !b.is_finite()) {
        return Err(KernelError::new(format!("{what} sections must be finite")));
    }
    Ok(())
}

/// Cyclic index `(j + delta) mod n` for `|delta|` of any size.
#[inline]
fn wrap(j: usize, delta: i64, n: usize) -> usize {
    (j as i64 + delta).rem_euclid(n as i64) as usize
}

/// Run the cascade `sections` over one sample (all `d` values) in place.
#[inline(always)]
fn step(x: &mut [f64], state: &mut [f64], sections: &[Section], d: usize) {
    for (s, &(b1, b2)) in sections.iter().enumerate() {
        let st = &mut state[2 * s * d..2 * (s + 1) * d];
        let (y1, y2) = st.split_at_mut(d);
        for k in 0..d {
            let y = x[k] + b1 * y1[k] + b2 * y2[k];
            y2[k] = y1[k];
            y1[k] = y;
            x[k] = y;
        }
    }
}

/// Run the cascade over one sample of `D` values (state kept in fixed-size rows).
#[inline(always)]
fn step_fixed<const D: usize>(x: &mut [f64; D], state: &mut [[[f64; D]; 2]], sections: &[Section]) {
    for (st, &(b1, b2)) in state.iter_mut().zip(sections) {
        let [y1, y2] = st;
        for k in 0..D {
            let y = x[k] + b1 * y1[k] + b2 * y2[k];
            y2[k] = y1[k];
            y1[k] = y;
            x[k] = y;
        }
    }
}

/// The two passes of [`periodic_solve`] for rows of `D` values (`q`, `out` as rows).
#[allow(clippy::too_many_arguments)]
fn passes_fixed<const D: usize>(
    q: &[[f64; D]],
    out: &mut [[f64; D]],
    causal: &[Section],
    anti: &[Section],
    gain: f64,
    sh: usize,
    warm: (usize, usize),
    rows: usize,
) {
    let n = q.len();
    let (warm_c, warm_a) = warm;
    let mut tmp = vec![[0.0f64; D]; n];
    tmp.par_chunks_mut(rows).enumerate().for_each(|(b, chunk)| {
        let a = b * rows;
        let mut state = vec![[[0.0f64; D]; 2]; causal.len()];
        let mut j = wrap(a, -(warm_c as i64), n);
        for _ in 0..warm_c {
            let mut x = q[j];
            step_fixed(&mut x, &mut state, causal);
            j = if j + 1 == n { 0 } else { j + 1 };
        }
        let len = chunk.len();
        for (o, x) in chunk.iter_mut().zip(&q[a..a + len]) {
            let mut y = *x;
            step_fixed(&mut y, &mut state, causal);
            *o = y;
        }
    });
    out.par_chunks_mut(rows).enumerate().for_each(|(b, chunk)| {
        let big_a = b * rows;
        let len = chunk.len();
        let j_last = wrap(big_a + len - 1, -(sh as i64), n);
        let mut state = vec![[[0.0f64; D]; 2]; anti.len()];
        let mut j = wrap(j_last, warm_a as i64, n);
        for _ in 0..warm_a {
            let mut x = tmp[j];
            step_fixed(&mut x, &mut state, anti);
            j = if j == 0 { n - 1 } else { j - 1 };
        }
        // out[J] for J = j + sh: walk J down from the block's end, j with it (cyclically)
        let mut j = j_last;
        for o in chunk.iter_mut().rev() {
            let mut y = tmp[j];
            step_fixed(&mut y, &mut state, anti);
            for k in 0..D {
                o[k] = gain * y[k];
            }
            j = if j == 0 { n - 1 } else { j - 1 };
        }
    });
}

/// `(sum |W P - Q|^2, sum |Q|^2)` for rows of `D` values.
fn residual_fixed<const D: usize>(
    p: &[[f64; D]],
    q: &[[f64; D]],
    offs: &[i64],
    ws: &[f64],
    rows: usize,
) -> (f64, f64) {
    let n = p.len();
    let lo = *offs.iter().min().unwrap_or(&0);
    let hi = *offs.iter().max().unwrap_or(&0);
    let parts: Vec<(f64, f64)> = q
        .par_chunks(rows)
        .enumerate()
        .map(|(b, qc)| {
            let a = b * rows;
            let (mut res, mut norm) = (0.0, 0.0);
            for (i, qr) in qc.iter().enumerate() {
                let j = a + i;
                let mut acc = [0.0f64; D];
                if j as i64 + lo >= 0 && j as i64 + hi < n as i64 {
                    for (&o, &w) in offs.iter().zip(ws) {
                        let pr = &p[(j as i64 + o) as usize];
                        for k in 0..D {
                            acc[k] += w * pr[k];
                        }
                    }
                } else {
                    for (&o, &w) in offs.iter().zip(ws) {
                        let pr = &p[wrap(j, o, n)];
                        for k in 0..D {
                            acc[k] += w * pr[k];
                        }
                    }
                }
                for k in 0..D {
                    let r = acc[k] - qr[k];
                    res += r * r;
                    norm += qr[k] * qr[k];
                }
            }
            (res, norm)
        })
        .collect();
    parts.iter().fold((0.0, 0.0), |s, p| (s.0 + p.0, s.1 + p.1))
}

/// [`periodic_solve`] for `D` values per row, or None for another `d`.
#[allow(clippy::too_many_arguments)]
fn solve_fixed<const D: usize>(
    q: &[f64],
    causal: &[Section],
    anti: &[Section],
    gain: f64,
    sh: usize,
    warm: (usize, usize),
    stencil: (&[i64], &[f64]),
    rows: usize,
) -> (Vec<f64>, f64, f64) {
    let qrows: &[[f64; D]] = as_rows(q);
    let mut out = vec![0.0f64; q.len()];
    let (res, norm) = {
        let orows: &mut [[f64; D]] = as_rows_mut(&mut out);
        passes_fixed(qrows, orows, causal, anti, gain, sh, warm, rows);
        residual_fixed(orows, qrows, stencil.0, stencil.1, rows)
    };
    (out, res, norm)
}

fn as_rows<const D: usize>(v: &[f64]) -> &[[f64; D]] {
    let (rows, rest) = v.as_chunks::<D>();
    debug_assert!(rest.is_empty());
    rows
}

fn as_rows_mut<const D: usize>(v: &mut [f64]) -> &mut [[f64; D]] {
    let (rows, rest) = v.as_chunks_mut::<D>();
    debug_assert!(rest.is_empty());
    rows
}

/// Solve the periodic system `W P = Q` given its factored inverse (module notes).
///
/// `q` holds `n` rows of `d` values. Returns `(P, |W P - Q|^2 summed, |Q|^2 summed)`, with
/// `P[(j + shift) mod n] = gain * (A^-1 C^-1 Q)_j` and the residual of the stencil
/// `(offsets, weights)`: `(W P)_j = sum_o w_o P_{j + o}`.
#[allow(clippy::too_many_arguments)]
pub fn periodic_solve(
    q: &[f64],
    n: usize,
    d: usize,
    causal: &[Section],
    anti: &[Section],
    gain: f64,
    shift: i64,
    warm: (usize, usize),
    stencil: (&[i64], &[f64]),
    blocks: usize,
) -> Result<(Vec<f64>, f64, f64)> {
    let (offsets, weights) = stencil;
    if n == 0 || d == 0 || q.len() != n * d {
        return Err(KernelError::new(format!(
            "points must hold n * d values with n, d >= 1, got {} for n = {n}, d = {d}",
            q.len()
        )));
    }
    if offsets.len() != weights.len() || offsets.is_empty() {
        return Err(KernelError::new(
            "stencil offsets and weights must match, non-empty",
        ));
    }
    check_sections(causal, "causal")?;
    check_sections(anti, "anti-causal")?;
    let blocks = blocks.clamp(1, n.div_ceil(1024).max(1));
    let rows = n.div_ceil(blocks);
    let sh = shift.rem_euclid(n as i64) as usize;
    let fixed = match d {
        1 => Some(solve_fixed::<1>(
            q, causal, anti, gain, sh, warm, stencil, rows,
        )),
        2 => Some(solve_fixed::<2>(
            q, causal, anti, gain, sh, warm, stencil, rows,
        )),
        3 => Some(solve_fixed::<3>(
            q, causal, anti, gain, sh, warm, stencil, rows,
        )),
        4 => Some(solve_fixed::<4>(
            q, causal, anti, gain, sh, warm, stencil, rows,
        )),
        _ => None,
    };
    if let Some(found) = fixed {
        return Ok(found);
    }
    let (warm_c, warm_a) = warm;
    // causal pass: tmp[j] = (C^-1 Q)_j
    let mut tmp = vec![0.0f64; n * d];
    tmp.par_chunks_mut(rows * d)
        .enumerate()
        .for_each(|(b, chunk)| {
            let a = b * rows;
            let mut state = vec![0.0f64; 2 * causal.len() * d];
            let mut x = vec![0.0f64; d];
            let mut j = wrap(a, -(warm_c as i64), n);
            for _ in 0..warm_c {
                x.copy_from_slice(&q[j * d..(j + 1) * d]);
                step(&mut x, &mut state, causal, d);
                j = if j + 1 == n { 0 } else { j + 1 };
            }
            for (i, out) in chunk.chunks_exact_mut(d).enumerate() {
                let j = a + i;
                out.copy_from_slice(&q[j * d..(j + 1) * d]);
                step(out, &mut state, causal, d);
            }
        });
    // anti-causal pass, written rotated: out[J] with J = j + shift, chunks of J
    let mut out = vec![0.0f64; n * d];
    out.par_chunks_mut(rows * d)
        .enumerate()
        .for_each(|(b, chunk)| {
            let big_a = b * rows;
            let len = chunk.len() / d;
            let j_last = wrap(big_a + len - 1, -(sh as i64), n);
            let mut state = vec![0.0f64; 2 * anti.len() * d];
            let mut x = vec![0.0f64; d];
            let mut j = wrap(j_last, warm_a as i64, n);
            for _ in 0..warm_a {
                x.copy_from_slice(&tmp[j * d..(j + 1) * d]);
                step(&mut x, &mut state, anti, d);
                j = if j == 0 { n - 1 } else { j - 1 };
            }
            let mut j = j_last;
            for i in (0..len).rev() {
                let o = &mut chunk[i * d..(i + 1) * d];
                o.copy_from_slice(&tmp[j * d..(j + 1) * d]);
                step(o, &mut state, anti, d);
                for v in o.iter_mut() {
                    *v *= gain;
                }
                j = if j == 0 { n - 1 } else { j - 1 };
            }
        });
    drop(tmp);
    let (res, norm) = residual(&out, q, n, d, offsets, weights, rows);
    Ok((out, res, norm))
}

/// `(sum |W P - Q|^2, sum |Q|^2)` for the periodic stencil, in blocks of `rows`.
fn residual(
    p: &[f64],
    q: &[f64],
    n: usize,
    d: usize,
    offs: &[i64],
    ws: &[f64],
    rows: usize,
) -> (f64, f64) {
    let lo = *offs.iter().min().unwrap_or(&0);
    let hi = *offs.iter().max().unwrap_or(&0);
    let parts: Vec<(f64, f64)> = q
        .par_chunks(rows * d)
        .enumerate()
        .map(|(b, qc)| {
            let a = b * rows;
            let mut acc = vec![0.0f64; d];
            let (mut res, mut norm) = (0.0, 0.0);
            for (i, qr) in qc.chunks_exact(d).enumerate() {
                let j = a + i;
                acc.iter_mut().for_each(|v| *v = 0.0);
                let inside = j as i64 + lo >= 0 && j as i64 + hi < n as i64;
                for (&o, &w) in offs.iter().zip(ws) {
                    let c = if inside {
                        (j as i64 + o) as usize
                    } else {
                        wrap(j, o, n)
                    };
                    let pr = &p[c * d..(c + 1) * d];
                    for k in 0..d {
                        acc[k] += w * pr[k];
                    }
                }
                for k in 0..d {
                    let r = acc[k] - qr[k];
                    res += r * r;
                    norm += qr[k] * qr[k];
                }
            }
            (res, norm)
        })
        .collect();
    parts.iter().fold((0.0, 0.0), |s, p| (s.0 + p.0, s.1 + p.1))
}

/// The sampled limit basis (see `subdiv.fit.basis.LimitBasis`) and the column layout.
pub struct Basis<'a> {
    pub values: &'a [f64],
    /// Empty for linear interpolation between the samples.
    pub slopes: &'a [f64],
    pub start: f64,
    pub step: f64,
    /// Lower end of the support.
    pub lo: f64,
    /// Columns per data point.
    pub width: usize,
    /// Samples per unit of the parameter, `1 / step`.
    pub per_unit: usize,
}

impl Basis<'_> {
    fn check(&self) -> Result<()> {
        let ok = self.values.len() >= 2
            && (self.slopes.is_empty() || self.slopes.len() == self.values.len())
            && self.width >= 1
            && self.width <= 64
            && self.per_unit >= 1
            && self.step > 0.0
            && self.start.is_finite()
            && self.lo.is_finite();
        if !ok {
            return Err(KernelError::new(
                "basis: need >= 2 values, matching slopes (or none), 1 <= width <= 64, step > 0",
            ));
        }
        Ok(())
    }

    /// `(base, weights of columns base - r)` of one parameter, as design_matrix computes them.
    #[inline(always)]
    fn eval(&self, t: f64, v: &mut [f64]) -> i64 {
        let base = (t - self.lo).floor();
        let pos = (t - base - self.start) / self.step;
        let k0f = pos.floor();
        let frac = pos - k0f;
        let k0 = k0f as i64;
        let last = (self.values.len() - 2) as i64;
        if self.slopes.is_empty() {
            let (wl, wr) = (1.0 - frac, frac);
            for (r, out) in v.iter_mut().enumerate() {
                let k = (k0 + (r * self.per_unit) as i64).clamp(0, last) as usize;
                *out = wl * self.values[k] + wr * self.values[k + 1];
            }
        } else {
            let f2 = frac * frac;
            let f3 = f2 * frac;
            let (h00, h01) = (2.0 * f3 - 3.0 * f2 + 1.0, 3.0 * f2 - 2.0 * f3);
            let h10 = (f3 - 2.0 * f2 + frac) * self.step;
            let h11 = (f3 - f2) * self.step;
            for (r, out) in v.iter_mut().enumerate() {
                let k = (k0 + (r * self.per_unit) as i64).clamp(0, last) as usize;
                *out = h00 * self.values[k]
                    + h10 * self.slopes[k]
                    + h01 * self.values[k + 1]
                    + h11 * self.slopes[k + 1];
            }
        }
        base as i64
    }
}

/// Result of [`normal_equations`].
pub struct Normal {
    /// First column of the extended range.
    pub cmin: i64,
    /// Columns `cmin .. cmin + cols`.
    pub cols: usize,
    /// `band[c * width + k] = (A^T A)[c, c + k]` (upper band, extended columns).
    pub band: Vec<f64>,
    /// `rhs[c * d + k] = (A^T q)[c, k]`.
    pub rhs: Vec<f64>,
    /// Smallest and largest column with a non-zero weight (`None` when all are zero).
    pub used: Option<(i64, i64)>,
}

fn check_params(t: &[f64], q: &[f64], d: usize) -> Result<()> {
    if t.is_empty() || d == 0 || q.len() != t.len() * d {
        return Err(KernelError::new(format!(
            "data must hold len(parameters) * d values, got {} for {} parameters and d = {d}",
            q.len(),
            t.len()
        )));
    }
    if t.iter().any(|x| !x.is_finite()) {
        return Err(KernelError::new("parameters must be finite"));
    }
    Ok(())
}

/// The most columns [`normal_equations`] accepts (the band is `cols * width` values).
pub const MAX_COLUMNS: i64 = 1 << 28;

/// Points per block of the parallel passes over the data.
const BLOCK: usize = 32768;

/// [`normal_equations`] of one block of points, over the block's own column range.
fn block_normal(t: &[f64], q: &[f64], d: usize, basis: &Basis<'_>) -> Normal {
    let w = basis.width;
    let (bmin, bmax) = t
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            let base = (x - basis.lo).floor();
            (a.min(base), b.max(base))
        });
    let cmin = bmin as i64 - (w as i64 - 1);
    let cols = (bmax as i64 - cmin + 1) as usize;
    let mut band = vec![0.0f64; cols * w];
    let mut rhs = vec![0.0f64; cols * d];
    let mut v = vec![0.0f64; w];
    let (mut umin, mut umax) = (i64::MAX, i64::MIN);
    for (ti, qi) in t.iter().zip(q.chunks_exact(d)) {
        let base = basis.eval(*ti, &mut v);
        // column of r is base - r; index into the block's range
        let top = (base - cmin) as usize;
        for r in 0..w {
            let vr = v[r];
            if vr == 0.0 {
                continue;
            }
            let c = base - r as i64;
            umin = umin.min(c);
            umax = umax.max(c);
            let col = top - r;
            let rr = &mut rhs[col * d..(col + 1) * d];
            for k in 0..d {
                rr[k] += vr * qi[k];
            }
            // (col, col + k) with col + k = top - r2 for r2 = r - k <= r
            let row = &mut band[col * w..(col + 1) * w];
            for r2 in 0..=r {
                row[r - r2] += vr * v[r2];
            }
        }
    }
    let used = (umin <= umax).then_some((umin, umax));
    Normal {
        cmin,
        cols,
        band,
        rhs,
        used,
    }
}

/// `A^T A` (upper band) and `A^T q` over the extended column range (module notes).
pub fn normal_equations(t: &[f64], q: &[f64], d: usize, basis: &Basis<'_>) -> Result<Normal> {
    basis.check()?;
    check_params(t, q, d)?;
    let w = basis.width;
    let (bmin, bmax) = t
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            let base = (x - basis.lo).floor();
            (a.min(base), b.max(base))
        });
    let cmin = bmin as i64 - (w as i64 - 1);
    let span = bmax as i64 - cmin + 1;
    if !(1..=MAX_COLUMNS).contains(&span) {
        return Err(KernelError::new(format!(
            "parameters span {span} columns; at most {MAX_COLUMNS} are accepted"
        )));
    }
    let cols = span as usize;
    // blocks of points in parallel, each into the band of its own column range (narrow for
    // sorted parameters), then added up in block order: the sums do not depend on threads
    let parts: Vec<Normal> = t
        .par_chunks(BLOCK)
        .zip(q.par_chunks(BLOCK * d))
        .map(|(tb, qb)| block_normal(tb, qb, d, basis))
        .collect();
    let mut band = vec![0.0f64; cols * w];
    let mut rhs = vec![0.0f64; cols * d];
    let (mut umin, mut umax) = (i64::MAX, i64::MIN);
    for p in parts {
        let off = (p.cmin - cmin) as usize;
        for (g, l) in band[off * w..(off + p.cols) * w].iter_mut().zip(&p.band) {
            *g += l;
        }
        for (g, l) in rhs[off * d..(off + p.cols) * d].iter_mut().zip(&p.rhs) {
            *g += l;
        }
        if let Some((a, b)) = p.used {
            umin = umin.min(a);
            umax = umax.max(b);
        }
    }
    let used = (umin <= umax).then_some((umin, umax));
    Ok(Normal {
        cmin,
        cols,
        band,
        rhs,
        used,
    })
}

/// `(sum_i |F(t_i) - q_i|^2, max_i |F(t_i) - q_i|)` with `F(t_i) = sum_r v_r C[base_i - r]`,
/// `C` the control points on the extended columns `cmin ..` (`cols` rows of `d`).
pub fn residual_norms(
    t: &[f64],
    q: &[f64],
    d: usize,
    basis: &Basis<'_>,
    control: &[f64],
    cmin: i64,
) -> Result<(f64, f64)> {
    basis.check()?;
    check_params(t, q, d)?;
    let cols = (control.len() / d) as i64;
    if !control.len().is_multiple_of(d) {
        return Err(KernelError::new("control must hold rows of d values"));
    }
    let w = basis.width as i64;
    let parts: Vec<Result<(f64, f64)>> = t
        .par_chunks(BLOCK)
        .enumerate()
        .map(|(b, tc)| {
            let mut v = vec![0.0f64; basis.width];
            let mut f = vec![0.0f64; d];
            let (mut sum, mut worst) = (0.0f64, 0.0f64);
            for (i0, &ti) in tc.iter().enumerate() {
                let i = b * BLOCK + i0;
                let base = basis.eval(ti, &mut v);
                if base - cmin - (w - 1) < 0 || base - cmin >= cols {
                    return Err(KernelError::new(
                        "a parameter's columns lie outside the control range",
                    ));
                }
                f.iter_mut().for_each(|x| *x = 0.0);
                for (r, &vr) in v.iter().enumerate() {
                    let c = (base - cmin - r as i64) as usize;
                    let cr = &control[c * d..(c + 1) * d];
                    for k in 0..d {
                        f[k] += vr * cr[k];
                    }
                }
                let mut dist = 0.0;
                for k in 0..d {
                    let e = f[k] - q[i * d + k];
                    dist += e * e;
                }
                sum += dist;
                worst = worst.max(dist);
            }
            Ok((sum, worst))
        })
        .collect();
    let mut total = (0.0f64, 0.0f64);
    for p in parts {
        let (s, w2) = p?;
        total = (total.0 + s, total.1.max(w2));
    }
    Ok((total.0, total.1.sqrt()))
}

#[cfg(feature = "python")]
pub mod python {
    use super::{Basis, Section};
    use crate::python::{guard, value_error};
    use crate::stencil::effective_threads;
    use numpy::ndarray::{Array2, ArrayView2};
    use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
    use pyo3::exceptions::PyValueError;
    use pyo3::prelude::*;
    use std::borrow::Cow;

    /// Row-major data of a 2-D view (copied only when not C-contiguous).
    fn flat<'a>(v: &'a ArrayView2<'a, f64>) -> Cow<'a, [f64]> {
        match v.as_slice() {
            Some(s) => Cow::Borrowed(s),
            None => Cow::Owned(v.iter().copied().collect()),
        }
    }

    fn sections(a: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<Section>> {
        let v = a.as_array();
        if v.ncols() != 2 {
            return Err(PyValueError::new_err("sections must have shape (k, 2)"));
        }
        Ok(v.rows().into_iter().map(|r| (r[0], r[1])).collect())
    }

    fn shaped<'py>(
        py: Python<'py>,
        data: Vec<f64>,
        rows: usize,
        cols: usize,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        Array2::from_shape_vec((rows, cols), data)
            .map(|a| a.into_pyarray(py))
            .map_err(|e| PyValueError::new_err(format!("internal shape error: {e}")))
    }

    /// Periodic interpolation solve by recursive filters (see the stub).
    #[pyfunction]
    #[pyo3(signature = (points, causal, anti, gain, shift, warm, offsets, weights, threads))]
    #[allow(clippy::too_many_arguments)]
    fn periodic_solve<'py>(
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
        causal: PyReadonlyArray2<'py, f64>,
        anti: PyReadonlyArray2<'py, f64>,
        gain: f64,
        shift: i64,
        warm: (usize, usize),
        offsets: Vec<i64>,
        weights: Vec<f64>,
        threads: usize,
    ) -> PyResult<(Bound<'py, PyArray2<f64>>, f64, f64)> {
        guard(|| {
            let (c, a) = (sections(&causal)?, sections(&anti)?);
            let v = points.as_array();
            let (n, d) = v.dim();
            let q = flat(&v);
            let blocks = effective_threads(threads);
            let (p, res, norm) = py
                .allow_threads(|| {
                    super::periodic_solve(
                        &q,
                        n,
                        d,
                        &c,
                        &a,
                        gain,
                        shift,
                        warm,
                        (&offsets, &weights),
                        blocks,
                    )
                })
                .map_err(value_error)?;
            Ok((shaped(py, p, n, d)?, res, norm))
        })
    }

    fn basis<'a>(
        values: &'a [f64],
        slopes: &'a [f64],
        layout: (f64, f64, f64, usize, usize),
    ) -> Basis<'a> {
        let (start, step, lo, width, per_unit) = layout;
        Basis {
            values,
            slopes,
            start,
            step,
            lo,
            width,
            per_unit,
        }
    }

    /// Banded normal equations of a least-squares fit (see the stub).
    #[pyfunction]
    #[pyo3(signature = (parameters, data, values, slopes, layout))]
    #[allow(clippy::type_complexity)]
    fn lsq_normal<'py>(
        py: Python<'py>,
        parameters: PyReadonlyArray1<'py, f64>,
        data: PyReadonlyArray2<'py, f64>,
        values: PyReadonlyArray1<'py, f64>,
        slopes: PyReadonlyArray1<'py, f64>,
        layout: (f64, f64, f64, usize, usize),
    ) -> PyResult<(
        i64,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
        Option<(i64, i64)>,
    )> {
        guard(|| {
            let tv = parameters.as_array();
            let t = tv
                .as_slice()
                .map_or_else(|| Cow::Owned(tv.to_vec()), Cow::Borrowed);
            let dv = data.as_array();
            let d = dv.ncols();
            let q = flat(&dv);
            let (vals, sl) = (values.as_array().to_vec(), slopes.as_array().to_vec());
            let b = basis(&vals, &sl, layout);
            let nrm = py
                .allow_threads(|| super::normal_equations(&t, &q, d, &b))
                .map_err(value_error)?;
            Ok((
                nrm.cmin,
                shaped(py, nrm.band, nrm.cols, layout.3)?,
                shaped(py, nrm.rhs, nrm.cols, d)?,
                nrm.used,
            ))
        })
    }

    /// Residual norms of a least-squares fit (see the stub).
    #[pyfunction]
    #[pyo3(signature = (parameters, data, values, slopes, layout, control, cmin))]
    #[allow(clippy::too_many_arguments)]
    fn lsq_residual(
        py: Python<'_>,
        parameters: PyReadonlyArray1<'_, f64>,
        data: PyReadonlyArray2<'_, f64>,
        values: PyReadonlyArray1<'_, f64>,
        slopes: PyReadonlyArray1<'_, f64>,
        layout: (f64, f64, f64, usize, usize),
        control: PyReadonlyArray2<'_, f64>,
        cmin: i64,
    ) -> PyResult<(f64, f64)> {
        guard(|| {
            let tv = parameters.as_array();
            let t = tv
                .as_slice()
                .map_or_else(|| Cow::Owned(tv.to_vec()), Cow::Borrowed);
            let dv = data.as_array();
            let d = dv.ncols();
            let cv = control.as_array();
            if cv.ncols() != d {
                return Err(PyValueError::new_err(
                    "control and data must have d columns",
                ));
            }
            let q = flat(&dv);
            let c = flat(&cv);
            let (vals, sl) = (values.as_array().to_vec(), slopes.as_array().to_vec());
            let b = basis(&vals, &sl, layout);
            py.allow_threads(|| super::residual_norms(&t, &q, d, &b, &c, cmin))
                .map_err(value_error)
        })
    }

    pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add_function(wrap_pyfunction!(periodic_solve, m)?)?;
        m.add_function(wrap_pyfunction!(lsq_normal, m)?)?;
        m.add_function(wrap_pyfunction!(lsq_residual, m)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn apply(p: &[f64], n: usize, d: usize, offs: &[i64], ws: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; n * d];
        for j in 0..n {
            for (&o, &w) in offs.iter().zip(ws) {
                let c = wrap(j, o, n);
                for k in 0..d {
                    out[j * d + k] += w * p[c * d + k];
                }
            }
        }
        out
    }

    #[test]
    fn cubic_bspline_periodic_solve_reproduces_the_data() {
        // W = (E^-1 + 4 + E) / 6 = E^-1 (E - rho)(E - 1/rho) / (6) with rho = -2 + sqrt 3:
        // W^-1 = g E^-s C^-1 A^-1, C(z) = 1 - rho z, A(z) = 1 - rho z, g = -6/rho... derived:
        // (E - rho) = E (1 - rho E^-1); (E - 1/rho) = -(1/rho)(1 - rho E)
        // W = (1/6) E^-1 E (1 - rho E^-1) (-(1/rho)) (1 - rho E), so g = -6 rho, s = 0.
        let rho = -2.0 + 3f64.sqrt();
        for &(n, d, blocks) in &[(5usize, 2usize, 1usize), (4096, 3, 4), (10_000, 1, 3)] {
            let q: Vec<f64> = (0..n * d)
                .map(|i| ((i * 7919) % 101) as f64 / 7.0 - 3.0)
                .collect();
            let warm = 40;
            let (p, res, norm) = periodic_solve(
                &q,
                n,
                d,
                &[(rho, 0.0)],
                &[(rho, 0.0)],
                -6.0 * rho,
                0,
                (warm, warm),
                (&[-1, 0, 1], &[1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0]),
                blocks,
            )
            .unwrap();
            let back = apply(&p, n, d, &[-1, 0, 1], &[1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0]);
            let err: f64 = back.iter().zip(&q).map(|(a, b)| (a - b).powi(2)).sum();
            assert!(err.sqrt() < 1e-12 * norm.sqrt(), "n {n}: {err}");
            assert!((res - err).abs() <= 1e-20 + 1e-6 * err, "{res} vs {err}");
            let qn: f64 = q.iter().map(|x| x * x).sum();
            assert!((norm - qn).abs() <= 1e-12 * qn);
        }
    }

    #[test]
    fn second_order_sections_and_shift() {
        // W = E^2 (E - a)(E - conj a) with a = 0.3 + 0.4i: inverse E^-3 C^-1 with
        // C(z) = (1 - a z)(1 - conj a z) = 1 - 0.6 z + 0.25 z^2 -> y = x + 0.6 y1 - 0.25 y2.
        // W = E^2 (E^2 - 0.6 E + 0.25): offsets 2, 3, 4 -> P = E^-4 (1 - 0.6 E^-1 + 0.25 E^-2)^-1
        let (n, d) = (777usize, 2usize);
        let q: Vec<f64> = (0..n * d).map(|i| (i as f64 * 0.37).sin()).collect();
        let (p, res, _) = periodic_solve(
            &q,
            n,
            d,
            &[(0.6, -0.25)],
            &[],
            1.0,
            4,
            (200, 0),
            (&[2, 3, 4], &[0.25, -0.6, 1.0]),
            2,
        )
        .unwrap();
        let back = apply(&p, n, d, &[2, 3, 4], &[0.25, -0.6, 1.0]);
        let err: f64 = back.iter().zip(&q).map(|(a, b)| (a - b).powi(2)).sum();
        assert!(err < 1e-24, "{err}");
        assert!(res < 1e-24);
    }

    #[test]
    fn normal_equations_match_a_dense_design() {
        // linear hat basis on [-1, 1], sampled at step 1/4: phi(u) = 1 - |u|
        let per = 4usize;
        // (the table runs past the support with zeros, as the sampled bases do)
        let values: Vec<f64> = (0..=12)
            .map(|k| (1.0 - ((k as f64 - 4.0) / 4.0).abs()).max(0.0))
            .collect();
        let basis = Basis {
            values: &values,
            slopes: &[],
            start: -1.0,
            step: 0.25,
            lo: -1.0,
            width: 3,
            per_unit: per,
        };
        let t = [0.0, 0.3, 1.7, 2.5, 3.0];
        let d = 2;
        let q = [1.0, 2.0, 3.0, -1.0, 0.5, 0.5, 2.0, 0.0, 1.0, 1.0];
        let nrm = normal_equations(&t, &q, d, &basis).unwrap();
        // dense A over the extended columns
        let cols = nrm.cols;
        let mut a = vec![0.0; t.len() * cols];
        for (i, &ti) in t.iter().enumerate() {
            for c in 0..cols {
                let u: f64 = ti - (nrm.cmin + c as i64) as f64;
                a[i * cols + c] = (1.0 - u.abs()).max(0.0);
            }
        }
        for c in 0..cols {
            for k in 0..3 {
                let mut g = 0.0;
                if c + k < cols {
                    for i in 0..t.len() {
                        g += a[i * cols + c] * a[i * cols + c + k];
                    }
                }
                assert!((nrm.band[c * 3 + k] - g).abs() < 1e-14, "G[{c},{k}]");
            }
            for k in 0..d {
                let r: f64 = (0..t.len()).map(|i| a[i * cols + c] * q[i * d + k]).sum();
                assert!((nrm.rhs[c * d + k] - r).abs() < 1e-14);
            }
        }
        assert_eq!(nrm.used, Some((0, 3)));
        let control: Vec<f64> = (0..cols * d).map(|i| i as f64).collect();
        let (sum, worst) = residual_norms(&t, &q, d, &basis, &control, nrm.cmin).unwrap();
        let mut s2 = 0.0f64;
        let mut w2 = 0.0f64;
        for i in 0..t.len() {
            let mut dist = 0.0;
            for k in 0..d {
                let f: f64 = (0..cols)
                    .map(|c| a[i * cols + c] * control[c * d + k])
                    .sum();
                dist += (f - q[i * d + k]).powi(2);
            }
            s2 += dist;
            w2 = w2.max(dist);
        }
        assert!((sum - s2).abs() < 1e-12 && (worst - w2.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn refusals() {
        assert!(periodic_solve(&[1.0], 2, 1, &[], &[], 1.0, 0, (0, 0), (&[0], &[1.0]), 1).is_err());
        assert!(periodic_solve(
            &[1.0],
            1,
            1,
            &[(f64::NAN, 0.0)],
            &[],
            1.0,
            0,
            (0, 0),
            (&[0], &[1.0]),
            1
        )
        .is_err());
        let values = [0.0, 1.0, 0.0];
        let b = Basis {
            values: &values,
            slopes: &[1.0],
            start: -1.0,
            step: 1.0,
            lo: -1.0,
            width: 2,
            per_unit: 1,
        };
        assert!(normal_equations(&[0.0], &[1.0], 1, &b).is_err());
        let b = Basis { slopes: &[], ..b };
        assert!(normal_equations(&[f64::INFINITY], &[1.0], 1, &b).is_err());
        assert!(normal_equations(&[0.0, 1.0], &[1.0], 1, &b).is_err());
    }
}
