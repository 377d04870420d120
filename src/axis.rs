//! One direction of a multi-level refinement: its per-level stencils, the real rows of
//! each level, its boundary, and the per-block bookkeeping that does not depend on the
//! point values.
//!
//! For a block of final-level rows, [`Axis::plan_block`] works out, level by level from
//! the finest to the coarsest, which rows of each coarser level the block needs (the
//! *span*). A driver then computes forward from the control points through small buffers,
//! one [`Stencil::apply`] per level (the fused curve kernel along one axis, the surface
//! kernel along both).
//!
//! Boundaries follow the refinement plan of [`crate::refine::refine_open`]:
//!
//! * closed polygons are periodic sequences, so intermediate levels are computed at
//!   *unwrapped* indices (shift invariance) and only the control points are read
//!   modulo `n`;
//! * open polygons extend each level by ghost points that depend on the level's end
//!   rows (`Q[first]`, `Q[first + g]`, `Q[first + 1]` and their mirror images). A block
//!   whose span reaches a ghost also computes those end rows of that level, so every
//!   ghost is evaluated exactly as the per-level path evaluates it.

use crate::refine::Result;
use crate::refine::{ghost_log2_growth, validate_plan, GhostMode, KernelError, Mask, PlanRow};
use crate::stencil::{Real, Stencil};

/// One level transition `l -> l + 1` in global indices.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Step {
    /// Real rows of level `l`: `in_first ..= in_last`.
    in_first: i128,
    in_last: i128,
}

/// Rows of one level that a block needs.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Span {
    /// Buffer covers `lo ..= hi` (ghost points included).
    pub(crate) lo: i128,
    pub(crate) hi: i128,
    /// Rows computed from the coarser level (or read from the input): `rlo ..= rhi`.
    pub(crate) rlo: i128,
    pub(crate) rhi: i128,
    pub(crate) empty: bool,
}

impl Span {
    /// Rows of the buffer (ghosts included).
    pub(crate) fn len(&self) -> usize {
        (self.hi - self.lo + 1) as usize
    }

    /// Rows computed from the coarser level.
    pub(crate) fn real(&self) -> usize {
        (self.rhi - self.rlo + 1) as usize
    }

    /// Offset of the first computed row in the buffer.
    pub(crate) fn real_at(&self) -> usize {
        (self.rlo - self.lo) as usize
    }
}

/// A validated multi-level refinement along one direction.
#[derive(Clone)]
pub(crate) struct Axis<T: Real> {
    /// The distinct stencils, and the one of each level (`of_level[l]` for step `l`).
    pub(crate) stencils: Vec<Stencil<T>>,
    of_level: Vec<usize>,
    pub(crate) closed: bool,
    ghost: GhostMode,
    /// Control points.
    pub(crate) n: usize,
    steps: Vec<Step>,
    /// Final level: global indices `first ..= first + rows - 1`.
    pub(crate) first: i128,
    pub(crate) rows: usize,
    /// `log2` of the largest factor by which the refinement may grow magnitudes
    /// (mask gain and ghost points, all levels), and of each level.
    pub(crate) log2_growth: f64,
    level_growth: Vec<f64>,
}

/// The mask of level `l`: one mask for all levels, or one per level.
fn mask_of<'m, 'a>(masks: &'m [Mask<'a>], l: usize) -> &'m Mask<'a> {
    &masks[l.min(masks.len() - 1)]
}

fn check_masks(masks: &[Mask], levels: usize) -> Result<()> {
    if masks.is_empty() || (masks.len() != 1 && masks.len() != levels) {
        return Err(KernelError::new(format!(
            "{} masks for {levels} levels: give one mask or one per level",
            masks.len()
        )));
    }
    Ok(())
}

/// Stencils of `masks` for rows of `d` values and the stencil index of each of `levels`.
fn stencils_for<T: Real>(
    masks: &[Mask],
    levels: usize,
    d: usize,
) -> Result<(Vec<Stencil<T>>, Vec<usize>)> {
    check_masks(masks, levels)?;
    let stencils = masks
        .iter()
        .map(|mk| Stencil::new(mk, d))
        .collect::<Result<Vec<_>>>()?;
    let of_level = (0..levels).map(|l| l.min(masks.len() - 1)).collect();
    Ok((stencils, of_level))
}

impl<T: Real> Axis<T> {
    /// Closed (periodic) refinement of `n` control points, `levels` times (validated).
    pub(crate) fn closed(masks: &[Mask], n: usize, d: usize, levels: usize) -> Result<Self> {
        check_masks(masks, levels)?;
        let mut steps = Vec::with_capacity(levels.min(64));
        let mut rows = n;
        for l in 0..levels {
            let arity = mask_of(masks, l).arity;
            let next = rows.checked_mul(arity).ok_or_else(|| {
                KernelError::new(format!("output size overflows: {n} * {arity}^{levels}"))
            })?;
            steps.push(Step {
                in_first: 0,
                in_last: rows as i128 - 1,
            });
            rows = next;
        }
        rows.checked_mul(d)
            .ok_or_else(|| KernelError::new(format!("output size overflows ({rows} * {d})")))?;
        let level_growth: Vec<f64> = (0..levels)
            .map(|l| mask_of(masks, l).gain().log2())
            .collect();
        let growth = if masks.len() == 1 {
            levels as f64 * masks[0].gain().log2()
        } else {
            level_growth.iter().sum()
        };
        let (stencils, of_level) = stencils_for(masks, levels, d)?;
        Ok(Axis {
            stencils,
            of_level,
            closed: true,
            ghost: GhostMode::None,
            n,
            steps,
            first: 0,
            rows,
            log2_growth: growth,
            level_growth,
        })
    }

    /// Open refinement of `n` control points following `plan` (validated here).
    pub(crate) fn open(
        masks: &[Mask],
        n: usize,
        d: usize,
        plan: &[PlanRow],
        ghost: GhostMode,
    ) -> Result<Self> {
        check_masks(masks, plan.len())?;
        let levels = validate_plan(plan, n, d, masks, ghost)?;
        let steps: Vec<Step> = levels
            .iter()
            .map(|lv| {
                let in_first = lv.e_first + lv.gl as i128;
                Step {
                    in_first,
                    in_last: in_first + lv.n_in as i128 - 1,
                }
            })
            .collect();
        let (first, rows) = match levels.last() {
            Some(lv) => (lv.out_first, lv.out_count),
            None => (0, n),
        };
        let level_growth: Vec<f64> = levels
            .iter()
            .enumerate()
            .map(|(l, lv)| {
                mask_of(masks, l).gain().log2() + ghost_log2_growth(ghost, lv.gl.max(lv.gr))
            })
            .collect();
        let growth = level_growth.iter().sum();
        let (stencils, of_level) = stencils_for(masks, levels.len(), d)?;
        Ok(Axis {
            stencils,
            of_level,
            closed: false,
            ghost,
            n,
            steps,
            first,
            rows,
            log2_growth: growth,
            level_growth,
        })
    }

    /// Levels `l0 .. l1` of this refinement as one of their own: from the real rows of
    /// level `l0` (its control points) to those of level `l1`.
    pub(crate) fn slice(&self, l0: usize, l1: usize) -> Self {
        let k = self.steps.len();
        let real = |l: usize| -> (i128, usize) {
            if l == k {
                (self.first, self.rows)
            } else {
                let st = self.steps[l];
                (st.in_first, (st.in_last - st.in_first + 1) as usize)
            }
        };
        let (_, n) = real(l0);
        let (first, rows) = real(l1);
        Axis {
            stencils: self.stencils.clone(),
            of_level: self.of_level[l0..l1].to_vec(),
            closed: self.closed,
            ghost: self.ghost,
            n,
            steps: self.steps[l0..l1].to_vec(),
            first,
            rows,
            log2_growth: self.level_growth[l0..l1].iter().sum(),
            level_growth: self.level_growth[l0..l1].to_vec(),
        }
    }

    /// Levels (refinement steps).
    pub(crate) fn levels(&self) -> usize {
        self.steps.len()
    }

    /// The stencil of step `l` (level `l` to `l + 1`).
    #[inline]
    pub(crate) fn stencil(&self, l: usize) -> &Stencil<T> {
        &self.stencils[self.of_level[l]]
    }

    /// The same refinement with broadcast tables for rows of `d` values.
    pub(crate) fn set_width(&mut self, d: usize) {
        for s in &mut self.stencils {
            s.set_width(d);
        }
    }

    /// Bytes of every stencil's tables (`None` if it overflows).
    pub(crate) fn table_bytes(&self) -> Option<usize> {
        self.stencils
            .iter()
            .try_fold(0usize, |a, s| a.checked_add(s.table_bytes()?))
    }

    /// Spans of levels `0 .. k-1` for final rows `a ..= b` (global), into `spans`.
    pub(crate) fn plan_block(&self, a: i128, b: i128, spans: &mut Vec<Span>) {
        let k = self.steps.len();
        spans.clear();
        spans.resize(k, Span::default());
        let (mut ra, mut rb, mut empty) = (a, b, false);
        for l in (0..k).rev() {
            let st = self.steps[l];
            let need = if empty {
                None
            } else {
                self.stencil(l).need(ra, rb)
            };
            let Some((ea, eb)) = need else {
                spans[l] = Span {
                    empty: true,
                    ..Span::default()
                };
                empty = true;
                continue;
            };
            let span = if self.closed {
                Span {
                    lo: ea,
                    hi: eb,
                    rlo: ea,
                    rhi: eb,
                    empty: false,
                }
            } else {
                // Real rows read directly, plus the end rows the ghosts are made of.
                let mut rlo = ea.max(st.in_first);
                let mut rhi = eb.min(st.in_last);
                if ea < st.in_first {
                    let sup = match self.ghost {
                        GhostMode::Reflect => st.in_first - ea,
                        _ => 1,
                    };
                    rlo = st.in_first;
                    rhi = rhi.max((st.in_first + sup).min(st.in_last));
                }
                if eb > st.in_last {
                    let sup = match self.ghost {
                        GhostMode::Reflect => eb - st.in_last,
                        _ => 1,
                    };
                    rhi = st.in_last;
                    rlo = rlo.min((st.in_last - sup).max(st.in_first));
                }
                Span {
                    lo: ea.min(rlo),
                    hi: eb.max(rhi),
                    rlo,
                    rhi,
                    empty: false,
                }
            };
            spans[l] = span;
            ra = span.rlo;
            rb = span.rhi;
        }
    }

    /// Copies of control points into the level-0 buffer of span `s0`, in rows:
    /// `(from, to, len)` (one per wrap of a closed polygon).
    pub(crate) fn copies(&self, s0: &Span, copies: &mut Vec<(usize, usize, usize)>) {
        copies.clear();
        if s0.empty {
            return;
        }
        let n = self.n as i128;
        let mut j = s0.rlo;
        while j <= s0.rhi {
            // Control point `src` (an open plan's first level may start anywhere).
            let src = if self.closed {
                j.rem_euclid(n)
            } else {
                j - self.steps[0].in_first
            };
            let len = if self.closed {
                (s0.rhi - j + 1).min(n - src)
            } else {
                s0.rhi - j + 1
            };
            copies.push((src as usize, (j - s0.lo) as usize, len as usize));
            j += len;
        }
    }

    /// Fill the ghost rows (of `d` values) of level `l`'s span buffer from its real rows.
    pub(crate) fn ghosts(&self, buf: &mut [T], l: usize, sp: &Span, d: usize) {
        if self.closed || (sp.lo >= sp.rlo && sp.hi <= sp.rhi) {
            return;
        }
        let st = &self.steps[l];
        let at = |j: i128| (j - sp.lo) as usize * d;
        for j in sp.lo..sp.rlo {
            let g = st.in_first - j; // >= 1
            let (a, o) = (at(st.in_first), at(j));
            let b = match self.ghost {
                GhostMode::Reflect => at(st.in_first + g),
                _ => at(st.in_first + 1),
            };
            for q in 0..d {
                let (pa, pb) = (buf[a + q], buf[b + q]);
                buf[o + q] = match self.ghost {
                    GhostMode::Reflect => pa + pa - pb,
                    _ => pa - T::from_f64(g as f64) * (pb - pa),
                };
            }
        }
        for j in sp.rhi + 1..=sp.hi {
            let g = j - st.in_last;
            let (a, o) = (at(st.in_last), at(j));
            let b = match self.ghost {
                GhostMode::Reflect => at(st.in_last - g),
                _ => at(st.in_last - 1),
            };
            for q in 0..d {
                let (pa, pb) = (buf[a + q], buf[b + q]);
                buf[o + q] = match self.ghost {
                    GhostMode::Reflect => pa + pa - pb,
                    _ => pa + T::from_f64(g as f64) * (pa - pb),
                };
            }
        }
    }

    /// Upper bound of the rows a level buffer holds for blocks of `block` final rows
    /// (levels `0 .. k-1`; the last level is written to the output), and the rows of
    /// level 0.
    pub(crate) fn scratch_rows(&self, block: usize) -> (usize, usize) {
        let k = self.steps.len();
        let (mut need, mut most) = (block, 0usize);
        for l in (0..k).rev() {
            let s = self.stencil(l);
            // Rows a level needs for `need` finer rows: `need / m` groups plus the
            // window, plus the end rows ghosts are made of (open polygons).
            let e = (need / s.m).saturating_add(s.w).saturating_add(2);
            let (buf, real) = if self.closed {
                (e, e)
            } else {
                (e.saturating_mul(2).saturating_add(2), e.saturating_add(2))
            };
            most = most.max(buf);
            need = real;
        }
        if k == 0 {
            return (0, 0);
        }
        (most, need)
    }
}
