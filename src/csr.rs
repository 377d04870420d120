//! Batched application of an explicit stencil table (CSR): each output row is a weighted
//! sum of named input rows, for a batch of curves at once (`subdiv.refinement.stencil`
//! tabulates a refinement's rows once and applies them to many point sets).

use crate::fused::{batch_of, check_growth, check_shape, BLOCK_VALUES};
use crate::refine::{KernelError, Result};
use crate::stencil::{for_units, Real};

macro_rules! bail {
    ($($arg:tt)*) => { return Err(KernelError::new(format!($($arg)*))) };
}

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
        let b = batch_of(points.len(), in_len)?;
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
        check_growth(points, out, self.log2_gain)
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
