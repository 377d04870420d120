//! `subdiv._kernel`: refinement kernels for stationary subdivision curves.
//!
//! The numeric code is pure Rust, no Python dependency: [`stencil`] applies one level of
//! a rule to the rows of a buffer (the core every path computes through), [`axis`] plans
//! one direction's levels and boundaries, [`fused`] refines batches of curves with all
//! levels per cache-sized block, [`csr`] applies explicit stencil tables, and [`refine`]
//! holds the masks, plans, errors and the per-level reference paths. The `python` feature
//! adds thin PyO3 wrappers.

pub mod axis;
pub mod csr;
pub mod fit;
pub mod format;
pub mod fused;
pub mod levels;
pub mod refine;
pub mod stencil;
pub mod surface;
#[cfg(test)]
mod test_util;

#[cfg(feature = "python")]
mod python {
    use crate::fused::{effective_threads, Fused, Real, Stencils};
    use crate::refine::{self, ErrorKind, KernelError as RustError, PlanRow, MAX_ARITY, MAX_TAPS};
    use crate::surface::Surface;
    use numpy::ndarray::{Array2, ArrayView1, ArrayView2};
    use numpy::{
        BorrowError, Element, IntoPyArray, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray1,
        PyReadonlyArray2, PyUntypedArrayMethods,
    };
    use pyo3::exceptions::{PyTypeError, PyValueError};
    use pyo3::prelude::*;
    use rayon::prelude::*;
    use std::borrow::Cow;
    use std::panic::{catch_unwind, AssertUnwindSafe};

    // Every refusal is a `KernelError` (a `ValueError`); the subclasses say which kind,
    // so the Python layer can map each to its `SubdivError` subclass.
    pyo3::create_exception!(
        subdiv._kernel,
        KernelError,
        PyValueError,
        "Invalid kernel arguments."
    );
    pyo3::create_exception!(
        subdiv._kernel,
        BudgetError,
        KernelError,
        "Work tables or buffers over the kernel's or the caller's budget."
    );
    pyo3::create_exception!(
        subdiv._kernel,
        FloatRangeError,
        KernelError,
        "Coefficients outside the dtype's range, or an overflowing result."
    );
    pyo3::create_exception!(
        subdiv._kernel,
        BufferBusyError,
        KernelError,
        "An array another call is writing right now (one out= shared by concurrent calls)."
    );
    pyo3::create_exception!(
        subdiv._kernel,
        InternalError,
        KernelError,
        "A bug in the kernel, caught at the boundary (a panic), instead of a BaseException."
    );

    pub(crate) fn value_error(e: RustError) -> PyErr {
        match e.1 {
            ErrorKind::Invalid => KernelError::new_err(e.0),
            ErrorKind::Budget => BudgetError::new_err(e.0),
            ErrorKind::FloatRange => FloatRangeError::new_err(e.0),
        }
    }

    /// Run a whole entry point, turning any panic (a bug) into `InternalError`: a panic
    /// must never reach Python as `pyo3_runtime.PanicException`, a `BaseException`.
    pub(crate) fn guard<R>(f: impl FnOnce() -> PyResult<R>) -> PyResult<R> {
        match catch_unwind(AssertUnwindSafe(f)) {
            Ok(r) => r,
            Err(payload) => {
                let what = payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "unknown panic".into());
                Err(InternalError::new_err(format!(
                    "internal error in the refinement kernel (please report it): {what}"
                )))
            }
        }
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
            .map_err(|e| KernelError::new_err(format!("internal shape error: {e}")))?;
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
        guard(|| {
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
        })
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
        guard(|| {
            let pv = points.as_array();
            let cv = coeffs.as_array();
            let (n, d) = pv.dim();
            let rows = plan_rows(&plan)?;
            let (data, out_rows) = py
                .allow_threads(|| {
                    let p = c_data(&pv);
                    let c = c_data1(&cv);
                    refine::refine_open(&p, n, d, &c, start, arity, &rows, ghost_mode)
                })
                .map_err(value_error)?;
            to_pyarray(py, data, out_rows, d)
        })
    }

    pub(crate) fn plan_rows(plan: &PyReadonlyArray2<'_, i64>) -> PyResult<Vec<PlanRow>> {
        let plv = plan.as_array();
        if plv.ncols() != 5 {
            return Err(KernelError::new_err(format!(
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

    /// Byte range `[start, end)` of a C-contiguous array's data.
    fn byte_range<T: Element>(a: &Bound<'_, PyArray3<T>>) -> (usize, usize) {
        let start = a.data() as usize;
        (start, start + a.len() * std::mem::size_of::<T>())
    }

    fn busy(what: &str) -> PyErr {
        BufferBusyError::new_err(format!(
            "{what} is being written by another call running at the same time (one buffer \
             shared by concurrent calls); give each concurrent call its own out= array"
        ))
    }

    /// Contiguous input and output slices of 3-D arrays of one dtype, then `f`
    /// with the GIL released.
    pub(crate) fn with_arrays<T: Real + Element>(
        py: Python<'_>,
        points: &Bound<'_, PyAny>,
        out: &Bound<'_, PyAny>,
        f: impl FnOnce(usize, usize, &[T], &mut [T]) -> refine::Result<()> + Send,
    ) -> PyResult<()> {
        let pa = points.downcast::<PyArray3<T>>()?;
        let oa = out.downcast::<PyArray3<T>>()?;
        if !pa.is_c_contiguous() {
            return Err(KernelError::new_err("points must be C-contiguous"));
        }
        if !oa.is_c_contiguous() {
            return Err(KernelError::new_err("out must be C-contiguous"));
        }
        let ((p0, p1), (o0, o1)) = (byte_range(pa), byte_range(oa));
        if p0 < o1 && o0 < p1 {
            return Err(KernelError::new_err(
                "out aliases points (their memory overlaps); pass a separate out buffer",
            ));
        }
        let p = pa.try_readonly().map_err(|_| busy("points"))?;
        let mut ow = oa.try_readwrite().map_err(|e| match e {
            BorrowError::NotWriteable => KernelError::new_err("out is not writeable"),
            _ => busy("out"),
        })?;
        let (n, d) = (p.shape()[1], p.shape()[2]);
        let ps = p
            .as_slice()
            .map_err(|_| KernelError::new_err("points must be C-contiguous"))?;
        let os = ow
            .as_slice_mut()
            .map_err(|_| KernelError::new_err("out must be C-contiguous"))?;
        py.allow_threads(|| f(n, d, ps, os)).map_err(value_error)
    }

    fn is_f64(a: &Bound<'_, PyAny>) -> bool {
        a.downcast::<PyArray3<f64>>().is_ok()
    }

    pub(crate) fn check_3d(points: &Bound<'_, PyAny>, out: &Bound<'_, PyAny>) -> PyResult<bool> {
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

    /// The arguments of a fused refinement that do not depend on the dtype.
    struct FusedArgs {
        coeffs: Vec<f64>,
        start: i64,
        arity: i64,
        levels: i64,
        rows: Vec<PlanRow>,
        ghost_mode: i64,
        closed: bool,
    }

    impl FusedArgs {
        #[allow(clippy::too_many_arguments)]
        fn new(
            coeffs: &PyReadonlyArray1<'_, f64>,
            start: i64,
            arity: i64,
            levels: i64,
            plan: &PyReadonlyArray2<'_, i64>,
            ghost_mode: i64,
            closed: bool,
        ) -> PyResult<Self> {
            let cv = coeffs.as_array();
            Ok(FusedArgs {
                coeffs: c_data1(&cv).into_owned(),
                start,
                arity,
                levels,
                rows: if closed { Vec::new() } else { plan_rows(plan)? },
                ghost_mode,
                closed,
            })
        }

        fn build<T: Real>(&self, n: usize, d: usize) -> refine::Result<Fused<T>> {
            let a = self;
            if a.closed {
                Fused::<T>::closed(n, d, &a.coeffs, a.start, a.arity, a.levels)
            } else {
                Fused::<T>::open(n, d, &a.coeffs, a.start, a.arity, &a.rows, a.ghost_mode)
            }
        }
    }

    /// The kernel's workspace (`need` bytes, `None`: beyond the address space), refused
    /// when over `budget` bytes.
    pub(crate) fn check_workspace(need: Option<usize>, budget: Option<u64>) -> refine::Result<()> {
        let Some(budget) = budget else {
            return Ok(());
        };
        match need {
            Some(need) if need as u64 <= budget => Ok(()),
            need => Err(RustError::budget(format!(
                "the refinement kernel needs {} of working tables and buffers, over the \
                 remaining memory budget of {:.1} MiB",
                need.map_or("more than the address space".into(), |v| {
                    format!("{:.1} MiB", v as f64 / 1048576.0)
                }),
                budget as f64 / 1048576.0
            ))),
        }
    }

    /// Fused multi-level refinement of a batch into `out` (see the stub).
    #[pyfunction]
    #[pyo3(signature = (points, out, coeffs, start, arity, levels, plan, ghost_mode, closed, threads, budget=None))]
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
        budget: Option<u64>,
    ) -> PyResult<()> {
        guard(|| {
            let f64s = check_3d(points, out)?;
            let args = FusedArgs::new(&coeffs, start, arity, levels, &plan, ghost_mode, closed)?;
            fn go<T: Real>(
                n: usize,
                p: &[T],
                d: usize,
                o: &mut [T],
                args: &FusedArgs,
                threads: usize,
                budget: Option<u64>,
            ) -> refine::Result<()> {
                let f = args.build::<T>(n, d)?;
                let b = p.len() / (n * d).max(1);
                check_workspace(f.workspace_bytes(b, threads), budget)?;
                f.run(p, o, threads)
            }
            if f64s {
                with_arrays::<f64>(py, points, out, |n, d, p, o| {
                    go(n, p, d, o, &args, threads, budget)
                })
            } else {
                with_arrays::<f32>(py, points, out, |n, d, p, o| {
                    go(n, p, d, o, &args, threads, budget)
                })
            }
        })
    }

    /// One direction of a surface: `(coeffs, start, arity, levels, plan, ghost_mode, closed)`.
    type Direction<'py> = (
        PyReadonlyArray1<'py, f64>,
        i64,
        i64,
        i64,
        PyReadonlyArray2<'py, i64>,
        i64,
        bool,
    );

    fn direction(a: &Direction<'_>) -> PyResult<FusedArgs> {
        FusedArgs::new(&a.0, a.1, a.2, a.3, &a.4, a.5, a.6)
    }

    /// Fused tensor-product refinement of a batch of nets into `out` (see the stub).
    #[pyfunction]
    #[pyo3(signature = (points, out, d, u, v, threads, budget=None))]
    #[allow(clippy::too_many_arguments)]
    fn refine_surface_into(
        py: Python<'_>,
        points: &Bound<'_, PyAny>,
        out: &Bound<'_, PyAny>,
        d: usize,
        u: Direction<'_>,
        v: Direction<'_>,
        threads: usize,
        budget: Option<u64>,
    ) -> PyResult<()> {
        guard(|| {
            let f64s = check_3d(points, out)?;
            let (u, v) = (direction(&u)?, direction(&v)?);
            fn go<T: Real>(
                m: usize,
                nd: usize,
                d: usize,
                p: &[T],
                o: &mut [T],
                (u, v): (&FusedArgs, &FusedArgs),
                threads: usize,
                budget: Option<u64>,
            ) -> refine::Result<()> {
                if d == 0 || nd % d != 0 {
                    return Err(RustError::new(format!(
                        "rows of {nd} values are not points of d = {d} values"
                    )));
                }
                let s = Surface::new(u.build::<T>(m, nd)?, v.build::<T>(nd / d, d)?)?;
                let b = p.len() / (m * nd).max(1);
                check_workspace(s.workspace_bytes(b, threads), budget)?;
                s.run(p, o, threads)
            }
            let uv = (&u, &v);
            if f64s {
                with_arrays::<f64>(py, points, out, |m, nd, p, o| {
                    go(m, nd, d, p, o, uv, threads, budget)
                })
            } else {
                with_arrays::<f32>(py, points, out, |m, nd, p, o| {
                    go(m, nd, d, p, o, uv, threads, budget)
                })
            }
        })
    }

    /// Bytes `refine_into` allocates beyond `points` and `out` (see the stub).
    #[pyfunction]
    #[pyo3(signature = (n, d, b, coeffs, start, arity, levels, plan, ghost_mode, closed, threads, itemsize))]
    #[allow(clippy::too_many_arguments)]
    fn workspace_bytes(
        n: usize,
        d: usize,
        b: usize,
        coeffs: PyReadonlyArray1<'_, f64>,
        start: i64,
        arity: i64,
        levels: i64,
        plan: PyReadonlyArray2<'_, i64>,
        ghost_mode: i64,
        closed: bool,
        threads: usize,
        itemsize: usize,
    ) -> PyResult<Option<usize>> {
        guard(|| {
            let args = FusedArgs::new(&coeffs, start, arity, levels, &plan, ghost_mode, closed)?;
            let need = match itemsize {
                8 => args
                    .build::<f64>(n, d)
                    .map(|f| f.workspace_bytes(b, threads)),
                4 => args
                    .build::<f32>(n, d)
                    .map(|f| f.workspace_bytes(b, threads)),
                _ => return Err(KernelError::new_err("itemsize must be 8 or 4")),
            };
            need.map_err(value_error)
        })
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
        guard(|| {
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
        })
    }

    /// Panic inside the kernel on purpose (tests of the boundary guard: the caller must see
    /// `InternalError`, an ordinary exception, and the process must keep running).
    #[pyfunction]
    fn _panic_for_tests(inside_pool: bool) -> PyResult<()> {
        guard(|| {
            if inside_pool {
                let v: Vec<usize> = (0..64).collect();
                v.par_iter().for_each(|&i| {
                    if i == 37 {
                        panic!("deliberate panic in a pool thread");
                    }
                });
            }
            panic!("deliberate panic on the calling thread")
        })
    }

    /// Number of threads of the default pool (all cores): the most a call uses.
    #[pyfunction]
    fn default_threads() -> PyResult<usize> {
        guard(|| Ok(effective_threads(0)))
    }

    #[pymodule]
    fn _kernel(m: &Bound<'_, PyModule>) -> PyResult<()> {
        let py = m.py();
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        m.add("MAX_ARITY", MAX_ARITY)?;
        m.add("MAX_TAPS", MAX_TAPS)?;
        m.add("KernelError", py.get_type::<KernelError>())?;
        m.add("BudgetError", py.get_type::<BudgetError>())?;
        m.add("FloatRangeError", py.get_type::<FloatRangeError>())?;
        m.add("BufferBusyError", py.get_type::<BufferBusyError>())?;
        m.add("InternalError", py.get_type::<InternalError>())?;
        m.add_function(wrap_pyfunction!(refine_closed, m)?)?;
        m.add_function(wrap_pyfunction!(refine_open, m)?)?;
        m.add_function(wrap_pyfunction!(refine_into, m)?)?;
        m.add_function(wrap_pyfunction!(refine_surface_into, m)?)?;
        m.add_function(wrap_pyfunction!(workspace_bytes, m)?)?;
        m.add_function(wrap_pyfunction!(apply_stencils, m)?)?;
        m.add_function(wrap_pyfunction!(default_threads, m)?)?;
        crate::format::python::register(m)?;
        crate::fit::python::register(m)?;
        crate::levels::python::register(m)?;
        m.add_function(wrap_pyfunction!(_panic_for_tests, m)?)?;
        Ok(())
    }
}
