//! Tests of the per-level refinement paths against naive implementations.
use super::*;
use crate::test_util::{assert_close, Rng};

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

fn ghost_point(q: &[f64], n: usize, d: usize, first: i64, g_idx: i64, mode: GhostMode) -> Vec<f64> {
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
            GhostMode::Reflect => (rng.range(0, (cn - 1).min(3)), rng.range(0, (cn - 1).min(3))),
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
    let err =
        |plan: &[PlanRow], mode: i64| refine_open(&p, 4, 1, &c, -1, 2, plan, mode).unwrap_err().0;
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
