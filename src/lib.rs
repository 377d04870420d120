//! `subdiv._kernel`: refinement kernels for stationary subdivision curves.
//!
//! The numeric code lives in [`refine`] (pure Rust, no Python dependency);
//! the `python` feature adds thin PyO3 wrappers.

pub mod format;
pub mod fused;
pub mod refine;
#[cfg(test)]
mod test_rng;

#[cfg(feature = "python")]
mod python {
    use crate::fused::{Fused, Real, Stencils};
    use crate::refine::{self, KernelError, PlanRow};
    use numpy::ndarray::{Array2, ArrayView1, ArrayView2};
    use numpy::{
        Element, IntoPyArray, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray1,
        PyReadonlyArray2, PyUntypedArrayMethods,
    };
    use pyo3::exceptions::{PyTypeError, PyValueError};
    use pyo3::prelude::*;
    use std::borrow::Cow;

    fn value_error(e: KernelError) -> PyErr {
        PyValueError::new_err(e.0)
    }

    /// Row-major contiguous data of a 2-D view (copies only when needed).
    fn c_data<'a, T: Copy>(v: &'a ArrayView2<'a, T>) -> Cow<'a, [T]> {
        match v.as_slice() {
            Some(s) => Cow::Borrowed(s),
            None => Cow::Owned(v.iter().copied().collect()),
        }
    }

    fn c_data1<'a, T: Copy>(v: &'a ArrayView1<'a, T>) -> Cow<'a, [T]> {
        match v.as_slice() {
            Some(s) => Cow::Borrowed(s),
            None => Cow::Owned(v.iter().copied().collect()),
        }
    }

    fn to_pyarray<'py>(
        py: Python<'py>,
        data: Vec<f64>,
        rows: usize,
        d: usize,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let arr = Array2::from_shape_vec((rows, d), data)
            .map_err(|e| PyValueError::new_err(format!("internal shape error: {e}")))?;
        Ok(arr.into_pyarray(py))
    }

    /// Periodic refinement of a closed polygon, `levels` times.
    #[pyfunction]
    #[pyo3(signature = (points, coeffs, start, arity, levels))]
    fn refine_closed<'py>(
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
        coeffs: PyReadonlyArray1<'py, f64>,
        start: i64,
        arity: i64,
        levels: i64,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let pv = points.as_array();
        let cv = coeffs.as_array();
        let (n, d) = pv.dim();
        let (data, rows) = py
            .allow_threads(|| {
                let p = c_data(&pv);
                let c = c_data1(&cv);
                refine::refine_closed(&p, n, d, &c, start, arity, levels)
            })
            .map_err(value_error)?;
        to_pyarray(py, data, rows, d)
    }

    /// Open-polygon refinement following a per-level plan.
    #[pyfunction]
    #[pyo3(signature = (points, coeffs, start, arity, plan, ghost_mode))]
    fn refine_open<'py>(
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
        coeffs: PyReadonlyArray1<'py, f64>,
        start: i64,
        arity: i64,
        plan: PyReadonlyArray2<'py, i64>,
        ghost_mode: i64,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let pv = points.as_array();
        let cv = coeffs.as_array();
        let plv = plan.as_array();
        let (n, d) = pv.dim();
        if plv.ncols() != 5 {
            return Err(PyValueError::new_err(format!(
                "plan must have shape (levels, 5), got ({}, {})",
                plv.nrows(),
                plv.ncols()
            )));
        }
        let rows: Vec<PlanRow> = plv
            .rows()
            .into_iter()
            .map(|r| PlanRow::from([r[0], r[1], r[2], r[3], r[4]]))
            .collect();
        let (data, out_rows) = py
            .allow_threads(|| {
                let p = c_data(&pv);
                let c = c_data1(&cv);
                refine::refine_open(&p, n, d, &c, start, arity, &rows, ghost_mode)
            })
            .map_err(value_error)?;
        to_pyarray(py, data, out_rows, d)
    }

    fn plan_rows(plan: &PyReadonlyArray2<'_, i64>) -> PyResult<Vec<PlanRow>> {
        let plv = plan.as_array();
        if plv.ncols() != 5 {
            return Err(PyValueError::new_err(format!(
                "plan must have shape (levels, 5), got ({}, {})",
                plv.nrows(),
                plv.ncols()
            )));
        }
        Ok(plv
            .rows()
            .into_iter()
            .map(|r| PlanRow::from([r[0], r[1], r[2], r[3], r[4]]))
            .collect())
    }

    /// Contiguous input and output slices of 3-D arrays of one dtype, then `f`
    /// with the GIL released.
    fn with_arrays<T: Real + Element>(
        py: Python<'_>,
        points: &Bound<'_, PyAny>,
        out: &Bound<'_, PyAny>,
        f: impl FnOnce(usize, usize, &[T], &mut [T]) -> refine::Result<()> + Send,
    ) -> PyResult<()> {
        let p = points.downcast::<PyArray3<T>>()?.try_readonly()?;
        let o = out.downcast::<PyArray3<T>>()?;
        let mut ow = o.try_readwrite().map_err(|e| {
            PyValueError::new_err(format!("out is not writeable or aliases points: {e}"))
        })?;
        if !p.is_c_contiguous() {
            return Err(PyValueError::new_err("points must be C-contiguous"));
        }
        if !ow.is_c_contiguous() {
            return Err(PyValueError::new_err("out must be C-contiguous"));
        }
        let (n, d) = (p.shape()[1], p.shape()[2]);
        let ps = p
            .as_slice()
            .map_err(|_| PyValueError::new_err("points must be C-contiguous"))?;
        let os = ow
            .as_slice_mut()
            .map_err(|_| PyValueError::new_err("out must be C-contiguous"))?;
        py.allow_threads(|| f(n, d, ps, os)).map_err(value_error)
    }

    fn is_f64(a: &Bound<'_, PyAny>) -> bool {
        a.downcast::<PyArray3<f64>>().is_ok()
    }

    fn check_3d(points: &Bound<'_, PyAny>, out: &Bound<'_, PyAny>) -> PyResult<bool> {
        let f64s = is_f64(points) && is_f64(out);
        let f32s =
            points.downcast::<PyArray3<f32>>().is_ok() && out.downcast::<PyArray3<f32>>().is_ok();
        if !f64s && !f32s {
            return Err(PyTypeError::new_err(
                "points and out must be 3-D arrays (b, n, d) of the same dtype, float64 or float32",
            ));
        }
        Ok(f64s)
    }

    /// Fused multi-level refinement of a batch into `out` (see the stub).
    #[pyfunction]
    #[pyo3(signature = (points, out, coeffs, start, arity, levels, plan, ghost_mode, closed, threads))]
    #[allow(clippy::too_many_arguments)]
    fn refine_into(
        py: Python<'_>,
        points: &Bound<'_, PyAny>,
        out: &Bound<'_, PyAny>,
        coeffs: PyReadonlyArray1<'_, f64>,
        start: i64,
        arity: i64,
        levels: i64,
        plan: PyReadonlyArray2<'_, i64>,
        ghost_mode: i64,
        closed: bool,
        threads: usize,
    ) -> PyResult<()> {
        let f64s = check_3d(points, out)?;
        let cv = coeffs.as_array();
        let c = c_data1(&cv).into_owned();
        let rows = if closed {
            Vec::new()
        } else {
            plan_rows(&plan)?
        };
        fn go<T: Real>(
            n: usize,
            d: usize,
            p: &[T],
            o: &mut [T],
            c: &[f64],
            (start, arity, levels, ghost_mode, closed, threads): (i64, i64, i64, i64, bool, usize),
            rows: &[PlanRow],
        ) -> refine::Result<()> {
            let f = if closed {
                Fused::<T>::closed(n, d, c, start, arity, levels)?
            } else {
                Fused::<T>::open(n, d, c, start, arity, rows, ghost_mode)?
            };
            f.run(p, o, threads)
        }
        let args = (start, arity, levels, ghost_mode, closed, threads);
        if f64s {
            with_arrays::<f64>(py, points, out, |n, d, p, o| {
                go(n, d, p, o, &c, args, &rows)
            })
        } else {
            with_arrays::<f32>(py, points, out, |n, d, p, o| {
                go(n, d, p, o, &c, args, &rows)
            })
        }
    }

    /// Apply a CSR stencil table to a batch into `out` (see the stub).
    #[pyfunction]
    #[pyo3(signature = (indptr, indices, weights, points, out, threads))]
    fn apply_stencils(
        py: Python<'_>,
        indptr: PyReadonlyArray1<'_, i64>,
        indices: PyReadonlyArray1<'_, i64>,
        weights: PyReadonlyArray1<'_, f64>,
        points: &Bound<'_, PyAny>,
        out: &Bound<'_, PyAny>,
        threads: usize,
    ) -> PyResult<()> {
        let f64s = check_3d(points, out)?;
        let (ip, ix, w) = (indptr.as_array(), indices.as_array(), weights.as_array());
        let (ip, ix, w) = (c_data1(&ip), c_data1(&ix), c_data1(&w));
        fn go<T: Real>(
            n: usize,
            d: usize,
            p: &[T],
            o: &mut [T],
            (ip, ix, w): (&[i64], &[i64], &[f64]),
            threads: usize,
        ) -> refine::Result<()> {
            Stencils::<T>::new(ip, ix, w, n)?.apply(p, d, o, threads)
        }
        let t = (&ip[..], &ix[..], &w[..]);
        if f64s {
            with_arrays::<f64>(py, points, out, |n, d, p, o| go(n, d, p, o, t, threads))
        } else {
            with_arrays::<f32>(py, points, out, |n, d, p, o| go(n, d, p, o, t, threads))
        }
    }

    /// Number of threads of the default pool (all cores).
    #[pyfunction]
    fn default_threads() -> usize {
        rayon::current_num_threads()
    }

    #[pymodule]
    fn _kernel(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        m.add_function(wrap_pyfunction!(refine_closed, m)?)?;
        m.add_function(wrap_pyfunction!(refine_open, m)?)?;
        m.add_function(wrap_pyfunction!(refine_into, m)?)?;
        m.add_function(wrap_pyfunction!(apply_stencils, m)?)?;
        m.add_function(wrap_pyfunction!(default_threads, m)?)?;
        crate::format::python::register(m)?;
        Ok(())
    }
}
