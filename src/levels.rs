//! Level-dependent (non-stationary) refinement: one mask per level.
//!
//! The masks of all levels share one support (`start`, `taps`), as the exponential
//! families of `subdiv.core.level_mask` do; they arrive as one `(levels, taps)` table and
//! become the per-level stencils of [`Fused::closed_masks`] / [`Fused::open_masks`], so a
//! non-stationary refinement runs through the same fused kernel as a stationary one.

use crate::fused::{Fused, Real};
use crate::refine::{GhostMode, KernelError, Mask, PlanRow, Result};

/// The fused refinement of `levels` steps with the masks of `table` (`levels x taps`).
#[allow(clippy::too_many_arguments)]
pub fn build<T: Real>(
    n: usize,
    d: usize,
    table: &[f64],
    taps: usize,
    start: i64,
    arity: i64,
    levels: usize,
    plan: &[PlanRow],
    ghost_mode: i64,
    closed: bool,
) -> Result<Fused<T>> {
    if levels == 0 {
        return Err(KernelError::new(
            "a level-dependent refinement needs at least one level (copy the points for 0)",
        ));
    }
    if taps == 0 || Some(table.len()) != taps.checked_mul(levels) {
        return Err(KernelError::new(format!(
            "the mask table has {} values, not {levels} levels x {taps} taps",
            table.len()
        )));
    }
    let masks = table
        .chunks(taps)
        .map(|c| Mask::new(c, start, arity))
        .collect::<Result<Vec<_>>>()?;
    if closed {
        Fused::closed_masks(n, d, &masks, levels)
    } else {
        if plan.len() != levels {
            return Err(KernelError::new(format!(
                "{} plan rows for {levels} levels",
                plan.len()
            )));
        }
        Fused::open_masks(n, d, &masks, plan, GhostMode::from_code(ghost_mode)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Per-level masks equal to one stationary mask give the stationary result, and a
    /// different mask at one level changes only what follows it.
    #[test]
    fn per_level_masks_match_level_by_level_refinement() {
        let chaikin = [0.25, 0.75, 0.75, 0.25];
        let other = [0.2, 0.8, 0.8, 0.2];
        let pts: Vec<f64> = vec![0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0];
        let mut table = Vec::new();
        table.extend_from_slice(&other);
        table.extend_from_slice(&chaikin);
        let f = build::<f64>(4, 2, &table, 4, -2, 2, 2, &[], 0, true).unwrap();
        let mut out = vec![0.0; 16 * 2];
        f.run(&pts, &mut out, 1).unwrap();
        let one = |p: &[f64], c: &[f64]| {
            let f = Fused::<f64>::closed(p.len() / 2, 2, c, -2, 2, 1).unwrap();
            let mut o = vec![0.0; p.len() * 2];
            f.run(p, &mut o, 1).unwrap();
            o
        };
        let want = one(&one(&pts, &other), &chaikin);
        for (a, b) in out.iter().zip(&want) {
            assert!((a - b).abs() < 1e-15, "{a} vs {b}");
        }
    }

    #[test]
    fn table_shape_is_checked() {
        assert!(build::<f64>(4, 1, &[0.5; 7], 4, -2, 2, 2, &[], 0, true).is_err());
        assert!(build::<f64>(4, 1, &[0.5; 4], 4, -2, 2, 0, &[], 0, true).is_err());
    }
}

#[cfg(feature = "python")]
pub mod python {
    use super::build;
    use crate::fused::Real;
    use crate::python::{check_3d, check_workspace, guard, plan_rows, with_arrays};
    use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
    use pyo3::prelude::*;

    /// Fused level-dependent refinement of a batch into `out` (see the stub).
    #[pyfunction]
    #[pyo3(signature = (points, out, table, start, arity, plan, ghost_mode, closed, threads, budget=None))]
    #[allow(clippy::too_many_arguments)]
    fn refine_levels_into(
        py: Python<'_>,
        points: &Bound<'_, PyAny>,
        out: &Bound<'_, PyAny>,
        table: PyReadonlyArray2<'_, f64>,
        start: i64,
        arity: i64,
        plan: PyReadonlyArray2<'_, i64>,
        ghost_mode: i64,
        closed: bool,
        threads: usize,
        budget: Option<u64>,
    ) -> PyResult<()> {
        guard(|| {
            let f64s = check_3d(points, out)?;
            let (levels, taps) = (table.shape()[0], table.shape()[1]);
            let values: Vec<f64> = table.as_array().iter().copied().collect();
            let rows = if closed {
                Vec::new()
            } else {
                plan_rows(&plan)?
            };
            #[allow(clippy::too_many_arguments)]
            fn go<T: Real>(
                n: usize,
                d: usize,
                p: &[T],
                o: &mut [T],
                (values, taps, levels): (&[f64], usize, usize),
                (start, arity, rows, ghost_mode, closed): (
                    i64,
                    i64,
                    &[crate::refine::PlanRow],
                    i64,
                    bool,
                ),
                threads: usize,
                budget: Option<u64>,
            ) -> crate::refine::Result<()> {
                let f = build::<T>(
                    n, d, values, taps, start, arity, levels, rows, ghost_mode, closed,
                )?;
                let b = p.len() / (n * d).max(1);
                check_workspace(f.workspace_bytes(b, threads), budget)?;
                f.run(p, o, threads)
            }
            let t = (&values[..], taps, levels);
            let a = (start, arity, &rows[..], ghost_mode, closed);
            if f64s {
                with_arrays::<f64>(py, points, out, |n, d, p, o| {
                    go(n, d, p, o, t, a, threads, budget)
                })
            } else {
                with_arrays::<f32>(py, points, out, |n, d, p, o| {
                    go(n, d, p, o, t, a, threads, budget)
                })
            }
        })
    }

    /// Register the level-dependent functions on the module.
    pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add_function(wrap_pyfunction!(refine_levels_into, m)?)?;
        Ok(())
    }
}
