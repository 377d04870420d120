//! Fast text formatting of float tables for the CSV/TSV/JSON writers.
//!
//! Two modes, each byte-identical to what Python prints, so the pure-Python fallback in
//! `subdiv.io` and this kernel write the same files:
//!
//! * shortest round-trip (`precision = None`): Python's `repr(float)`, digits from the
//!   Ryu algorithm (Adams 2018, "Ryu: fast float-to-string conversion", PLDI) via the `ryu`
//!   crate, laid out the way CPython's `float_repr_style = 'short'` does (fixed notation for
//!   decimal exponents -4..15, else `d.ddde+XX`);
//! * `precision = Some(n)`: C's `%.{n}g` (as Python's `"%.ng" % x`), from Rust's correctly
//!   rounded `{:.*e}` formatting.

use std::io::Write;

/// Sign, significant digits (no leading/trailing zeros; "0" for zero) and the decimal
/// exponent of the first digit: `value = d1.d2d3... x 10^exp`.
struct Decimal<'a> {
    negative: bool,
    digits: &'a [u8],
    exp: i32,
}

/// Append `x` (finite) as Python's `repr(x)` does.
pub fn push_shortest(out: &mut Vec<u8>, buffer: &mut ryu::Buffer, x: f64) {
    let text = buffer.format_finite(x).as_bytes();
    // Ryu's fixed notation (no exponent) is Python's for decimal exponents -4..15; it also
    // writes exponent -5 in fixed notation ("0.00001"), which Python writes as "1e-05".
    let unsigned = text.strip_prefix(b"-").unwrap_or(text);
    if !unsigned.contains(&b'e') && !unsigned.starts_with(b"0.0000") {
        out.extend_from_slice(text);
        return;
    }
    let mut scratch = [0u8; 32];
    let dec = parse_ryu(text, &mut scratch);
    let exp = dec.exp;
    if dec.negative {
        out.push(b'-');
    }
    let digits = dec.digits;
    if (-4..16).contains(&exp) {
        push_fixed(out, digits, exp, b".0");
    } else {
        push_scientific(out, digits, exp);
    }
}

/// Significant `digits` with decimal exponent `exp` in fixed notation; `whole` follows an
/// integer (`".0"` for repr, nothing for `%g`).
fn push_fixed(out: &mut Vec<u8>, digits: &[u8], exp: i32, whole: &[u8]) {
    if exp >= 0 {
        let int_len = exp as usize + 1;
        if digits.len() <= int_len {
            out.extend_from_slice(digits);
            out.resize(out.len() + int_len - digits.len(), b'0');
            out.extend_from_slice(whole);
        } else {
            out.extend_from_slice(&digits[..int_len]);
            out.push(b'.');
            out.extend_from_slice(&digits[int_len..]);
        }
    } else {
        out.extend_from_slice(b"0.");
        out.resize(out.len() + (-exp - 1) as usize, b'0');
        out.extend_from_slice(digits);
    }
}

/// Significant `digits` with decimal exponent `exp` as `d.ddde+XX`.
fn push_scientific(out: &mut Vec<u8>, digits: &[u8], exp: i32) {
    out.push(digits[0]);
    if digits.len() > 1 {
        out.push(b'.');
        out.extend_from_slice(&digits[1..]);
    }
    push_exponent(out, exp);
}

/// `e+XX` / `e-XX` with at least two exponent digits, as C and Python print it.
fn push_exponent(out: &mut Vec<u8>, exp: i32) {
    out.push(b'e');
    out.push(if exp < 0 { b'-' } else { b'+' });
    let a = exp.unsigned_abs();
    if a < 10 {
        out.push(b'0');
    }
    let _ = write!(out, "{a}");
}

/// Digits and exponent of ryu's output (`1.0`, `0.3`, `123.45`, `1e16`, `1.5e-7`, `-0.0`).
fn parse_ryu<'a>(text: &[u8], scratch: &'a mut [u8; 32]) -> Decimal<'a> {
    let (negative, body) = match text.first() {
        Some(b'-') => (true, &text[1..]),
        _ => (false, text),
    };
    let (mantissa, exp_part) = match body.iter().position(|&c| c == b'e') {
        Some(i) => (&body[..i], Some(&body[i + 1..])),
        None => (body, None),
    };
    let mut exp10: i32 = exp_part.map_or(0, |e| {
        std::str::from_utf8(e)
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(0)
    });
    // Collect mantissa digits; the point position fixes the exponent of the first digit.
    let point = mantissa
        .iter()
        .position(|&c| c == b'.')
        .unwrap_or(mantissa.len());
    let mut n = 0usize;
    let mut first_nonzero: Option<usize> = None; // index in mantissa digits (no point)
    let mut index = 0usize;
    for &c in mantissa {
        if c == b'.' {
            continue;
        }
        if first_nonzero.is_none() && c != b'0' {
            first_nonzero = Some(index);
        }
        if first_nonzero.is_some() {
            scratch[n] = c;
            n += 1;
        }
        index += 1;
    }
    match first_nonzero {
        None => Decimal {
            negative,
            digits: b"0",
            exp: 0,
        },
        Some(first) => {
            while n > 1 && scratch[n - 1] == b'0' {
                n -= 1;
            }
            exp10 += point as i32 - 1 - first as i32;
            Decimal {
                negative,
                digits: &scratch[..n],
                exp: exp10,
            }
        }
    }
}

/// Append `x` (finite) as C's `%.{precision}g` does (`1 <= precision <= 17`).
pub fn push_general(out: &mut Vec<u8>, scratch: &mut Vec<u8>, x: f64, precision: usize) {
    // An integer with at most `precision` digits prints as itself under %g (mesh face
    // indices, counts): integer formatting, several times faster than the decimal route.
    // Below 2^53 every such float is an exact i64; -0.0 keeps its sign ("-0").
    if x.trunc() == x && x.abs() < 9_007_199_254_740_992.0 && x.abs() < 10f64.powi(precision as i32)
    {
        if x == 0.0 && x.is_sign_negative() {
            out.extend_from_slice(b"-0");
        } else {
            let _ = write!(out, "{}", x as i64);
        }
        return;
    }
    scratch.clear();
    // Rust's `{:.*e}` is correctly rounded (exact decimal expansion, ties to even): the
    // same digits as glibc's and CPython's printf.
    let _ = write!(scratch, "{:.*e}", precision - 1, x);
    let text: &[u8] = scratch;
    let (negative, body) = match text.first() {
        Some(b'-') => (true, &text[1..]),
        _ => (false, text),
    };
    let e_at = body.iter().position(|&c| c == b'e').unwrap_or(body.len());
    let exp: i32 = std::str::from_utf8(&body[e_at + 1..])
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    let mut buf = [0u8; 24];
    let mut n = 0usize;
    for &c in &body[..e_at] {
        if c != b'.' {
            buf[n] = c;
            n += 1;
        }
    }
    while n > 1 && buf[n - 1] == b'0' {
        n -= 1;
    }
    let digits = &buf[..n];
    if negative {
        out.push(b'-');
    }
    if exp < -4 || exp >= precision as i32 {
        push_scientific(out, digits, exp);
    } else {
        push_fixed(out, digits, exp, b"");
    }
}

/// Rows formatted by one task when a table is split across threads.
const ROWS_PER_TASK: usize = 16_384;

/// Format a row-major `rows x cols` table: each row is `row_start`, the values joined by
/// `sep`, then `row_end`. Large tables are formatted in parallel blocks (rayon). Returns an
/// error message for a non-finite value.
pub fn format_table(
    values: &[f64],
    cols: usize,
    sep: &[u8],
    row_start: &[u8],
    row_end: &[u8],
    precision: Option<usize>,
) -> Result<Vec<u8>, String> {
    format_table_with(values, cols, &[sep], row_start, row_end, precision)
}

/// [`format_table`] with a separator for each gap between columns: the gap before column
/// `j` (j >= 1) is `seps[(j - 1) % seps.len()]`, so one separator serves every gap and
/// `cols - 1` of them lay out a row such as an OBJ face `f 1//1 2//2 3//3`.
pub fn format_table_with(
    values: &[f64],
    cols: usize,
    seps: &[&[u8]],
    row_start: &[u8],
    row_end: &[u8],
    precision: Option<usize>,
) -> Result<Vec<u8>, String> {
    use rayon::prelude::*;
    if let Some(bad) = values.iter().position(|v| !v.is_finite()) {
        return Err(format!(
            "row {} has a NaN or infinite value; refusing to write it",
            bad / cols.max(1)
        ));
    }
    let cols = cols.max(1);
    let block = ROWS_PER_TASK * cols;
    if values.len() <= block {
        return Ok(format_block(
            values, cols, seps, row_start, row_end, precision,
        ));
    }
    let parts: Vec<Vec<u8>> = values
        .par_chunks(block)
        .map(|part| format_block(part, cols, seps, row_start, row_end, precision))
        .collect();
    Ok(parts.concat())
}

fn format_block(
    values: &[f64],
    cols: usize,
    seps: &[&[u8]],
    row_start: &[u8],
    row_end: &[u8],
    precision: Option<usize>,
) -> Vec<u8> {
    let widest = seps.iter().map(|s| s.len()).max().unwrap_or(0);
    let per_value = precision.map_or(24, |p| p + 8) + widest;
    let rows = values.len() / cols;
    let mut out = Vec::with_capacity(rows * (cols * per_value + row_start.len() + row_end.len()));
    let mut buffer = ryu::Buffer::new();
    let mut scratch = Vec::with_capacity(32);
    for row in values.chunks(cols) {
        out.extend_from_slice(row_start);
        for (j, &v) in row.iter().enumerate() {
            if j > 0 && !seps.is_empty() {
                out.extend_from_slice(seps[(j - 1) % seps.len()]);
            }
            match precision {
                None => push_shortest(&mut out, &mut buffer, v),
                Some(p) => push_general(&mut out, &mut scratch, v, p),
            }
        }
        out.extend_from_slice(row_end);
    }
    out
}

#[cfg(feature = "python")]
pub mod python {
    use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
    use pyo3::exceptions::PyValueError;
    use pyo3::prelude::*;
    use pyo3::types::PyBytes;

    /// Text of a float64 table: per row `row_start`, values joined by `sep`, `row_end`.
    ///
    /// `precision=None` writes Python's `repr` of each value, `precision=n` its `%.{n}g`.
    /// `separators` (optional, non-empty) replaces `sep` by one separator per gap, used
    /// cyclically. Raises `ValueError` for NaN/inf or a precision outside 1..=17.
    #[pyfunction]
    #[pyo3(signature = (values, sep, row_start, row_end, precision=None, separators=None))]
    fn format_table<'py>(
        py: Python<'py>,
        values: PyReadonlyArray2<'py, f64>,
        sep: &str,
        row_start: &str,
        row_end: &str,
        precision: Option<usize>,
        separators: Option<Vec<String>>,
    ) -> PyResult<Bound<'py, PyBytes>> {
        // A panic (a bug) becomes the kernel's InternalError, never a PanicException.
        crate::python::guard(|| {
            format_table_impl(py, values, sep, row_start, row_end, precision, separators)
        })
    }

    fn format_table_impl<'py>(
        py: Python<'py>,
        values: PyReadonlyArray2<'py, f64>,
        sep: &str,
        row_start: &str,
        row_end: &str,
        precision: Option<usize>,
        separators: Option<Vec<String>>,
    ) -> PyResult<Bound<'py, PyBytes>> {
        if separators.as_ref().is_some_and(|s| s.is_empty()) {
            return Err(PyValueError::new_err("separators must not be empty"));
        }
        if let Some(p) = precision {
            if !(1..=17).contains(&p) {
                return Err(PyValueError::new_err(format!(
                    "precision must be 1..17 significant digits, got {p}"
                )));
            }
        }
        let cols = values.shape()[1];
        let view = values.as_array();
        let data: Vec<f64>;
        let slice: &[f64] = match view.as_slice() {
            Some(s) => s,
            None => {
                data = view.iter().copied().collect();
                &data
            }
        };
        let seps: Vec<&[u8]> = match &separators {
            Some(list) => list.iter().map(|s| s.as_bytes()).collect(),
            None => vec![sep.as_bytes()],
        };
        let (row_start, row_end) = (row_start.as_bytes(), row_end.as_bytes());
        let text = py
            .allow_threads(|| {
                super::format_table_with(slice, cols, &seps, row_start, row_end, precision)
            })
            .map_err(PyValueError::new_err)?;
        Ok(PyBytes::new(py, &text))
    }

    /// Add the formatting functions to the `_kernel` module.
    pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add_function(wrap_pyfunction!(format_table, m)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shortest(x: f64) -> String {
        let mut out = Vec::new();
        push_shortest(&mut out, &mut ryu::Buffer::new(), x);
        String::from_utf8(out).unwrap()
    }

    fn general(x: f64, p: usize) -> String {
        let mut out = Vec::new();
        push_general(&mut out, &mut Vec::new(), x, p);
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn shortest_matches_python_repr() {
        // Expected strings are Python's repr of the same values.
        let cases = [
            (0.0, "0.0"),
            (-0.0, "-0.0"),
            (1.0, "1.0"),
            (0.5, "0.5"),
            (100.0, "100.0"),
            (0.1 + 0.2, "0.30000000000000004"),
            (1e16, "1e+16"),
            (1e15, "1000000000000000.0"),
            (1.5e-7, "1.5e-07"),
            (0.0001, "0.0001"),
            (0.00001, "1e-05"),
            (123.456, "123.456"),
            (5e-324, "5e-324"),
            (f64::MAX, "1.7976931348623157e+308"),
            (-2.5e100, "-2.5e+100"),
            (1234567890123456.7, "1234567890123456.8"),
        ];
        for (x, want) in cases {
            assert_eq!(shortest(x), want, "value {x:e}");
        }
    }

    #[test]
    fn general_matches_printf() {
        // Expected strings are Python's "%.{p}g" % x.
        let cases = [
            (0.0, 6, "0"),
            (-0.0, 3, "-0"),
            (1.0, 6, "1"),
            (123456.0, 6, "123456"),
            (1234567.0, 6, "1.23457e+06"),
            (0.0001234, 3, "0.000123"),
            (0.00001234, 3, "1.23e-05"),
            (9.99, 2, "10"),
            (9.96, 2, "10"),
            (0.25, 1, "0.2"),
            (0.35, 1, "0.3"),
            (2.5, 1, "2"),
            (1e100, 17, "1e+100"),
            (0.1, 17, "0.10000000000000001"),
            (999.0, 3, "999"),
            (1000.0, 3, "1e+03"),
            (-1234.0, 4, "-1234"),
            (4000000.0, 17, "4000000"),
            (9007199254740991.0, 17, "9007199254740991"),
            (9007199254740992.0, 17, "9007199254740992"),
            (1e16, 16, "1e+16"),
            (-7.0, 1, "-7"),
            (10.0, 1, "1e+01"),
        ];
        for (x, p, want) in cases {
            assert_eq!(general(x, p), want, "value {x} precision {p}");
        }
    }

    #[test]
    fn parallel_blocks_join_in_order() {
        let values: Vec<f64> = (0..3 * (ROWS_PER_TASK + 123))
            .map(|i| i as f64 / 7.0)
            .collect();
        let whole = format_table(&values, 3, b",", b"", b"\n", None).unwrap();
        assert_eq!(whole, format_block(&values, 3, &[b","], b"", b"\n", None));
    }

    #[test]
    fn table_layout_and_nan_refused() {
        let text = format_table(&[1.0, 2.5, -3.0, 4.0], 2, b",", b"", b"\n", None).unwrap();
        assert_eq!(text, b"1.0,2.5\n-3.0,4.0\n");
        assert!(format_table(&[1.0, f64::NAN], 2, b",", b"", b"\n", None).is_err());
    }

    #[test]
    fn separators_per_gap_lay_out_obj_faces() {
        let faces = [1.0, 1.0, 2.0, 2.0, 3.0, 3.0, 10.0, 10.0, 200.0, 200.0, 4e6, 4e6];
        let seps: [&[u8]; 5] = [b"//", b" ", b"//", b" ", b"//"];
        let text = format_table_with(&faces, 6, &seps, b"f ", b"\n", Some(17)).unwrap();
        assert_eq!(text, b"f 1//1 2//2 3//3\nf 10//10 200//200 4000000//4000000\n");
    }
}
