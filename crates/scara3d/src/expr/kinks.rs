//! Where a formula's non-smooth operations switch branch: the parameters at which the
//! argument of an `abs`, or the difference of the two arguments of a `min` or `max`,
//! changes sign. A path splits its arc-length table there and the planner checks both
//! sides of each such point, so a corner written as `abs(t - 1)` is reported as one.

use super::Formula;
use super::jet::Jet3;
use super::tape::{self, Func1, Func2, Op};

/// Uniform cells the domain is first cut into.
const GRID: usize = 4096;

/// How often a cell that may hide several sign changes is halved, at most.
const MAX_SPLIT_DEPTH: u32 = 24;

/// The most halvings of cells per switching function (bounds the set-up cost of
/// wildly oscillating formulas).
const MAX_SPLITS: u32 = 1 << 18;

/// The most instructions run for halvings and bisections in one [`Formula::kinks`]
/// call, over all its switching functions (a few tenths of a second): a long formula
/// with many `abs` cannot make the set-up take hours. The grid itself costs
/// 4097 evaluations of the formula on top.
const MAX_STEPS: u64 = 1 << 25;

/// The switching functions of a formula at one parameter, one per non-smooth
/// instruction in tape order: the argument of `abs`, a − b for `min(a, b)` and
/// `max(a, b)`. Allocates (set-up only).
fn switching(f: &Formula, t: f64, out: &mut Vec<Jet3>) {
    out.clear();
    let mut st = vec![Jet3::default(); f.stack.max(1)];
    let mut sp = 0usize;
    for &op in &f.ops {
        match op {
            Op::F1(Func1::Abs) => out.push(st[sp - 1]),
            Op::F2(Func2::Min | Func2::Max) => out.push(st[sp - 2] - st[sp - 1]),
            _ => {}
        }
        tape::step(&mut st, &mut sp, op, t);
    }
}

/// Strict opposite signs (zero counts as neither).
fn opposite(a: f64, b: f64) -> bool {
    (a < 0.0 && b > 0.0) || (a > 0.0 && b < 0.0)
}

impl Formula {
    /// The parameters strictly inside (t0, t1) where an `abs`, `min` or `max` of this
    /// formula switches branch (its argument, or the difference of its arguments,
    /// changes sign): where the formula's derivatives may jump. Increasing, without
    /// duplicates; empty for a smooth formula ([`Formula::is_smooth`]).
    ///
    /// Found by sign changes on a grid of 4096 uniform cells, each bisected to the
    /// neighbouring floating-point numbers (the result is the end of the bracket on
    /// the far side of the switch, so evaluating there takes the new branch). A cell
    /// is first halved (up to 24 times, 2^18 halvings in all per switching function,
    /// and at most 2^25 instructions of halvings and bisections over the formula)
    /// until the switching function is monotone across it, or its values at the ends
    /// are far from zero for its derivatives (Taylor estimates from the ends): then
    /// it holds one switch or none. Switches closer together than
    /// that resolution, beyond that budget, or where the switching function is not
    /// finite, may go unseen. A tangency (sign not changing, as `abs(t²)` at 0) is not
    /// a switch: the formula is smooth there. Set-up cost: 4097 step-by-step
    /// evaluations and the bisections; allocates.
    #[must_use]
    pub fn kinks(&self, t0: f64, t1: f64) -> Vec<f64> {
        if self.smooth || !(t0.is_finite() && t1.is_finite() && t0 < t1) {
            return Vec::new();
        }
        let at = |k: usize| {
            if k == GRID {
                t1
            } else {
                t0 + (t1 - t0) * (k as f64 / GRID as f64)
            }
        };
        let mut grid: Vec<Vec<Jet3>> = Vec::with_capacity(GRID + 1);
        let mut buf = Vec::new();
        for k in 0..=GRID {
            switching(self, at(k), &mut buf);
            grid.push(buf.clone());
        }
        let m = grid[0].len();
        let mut found = Vec::new();
        // Evaluations left for halvings and bisections, over all switching functions.
        let mut evals = MAX_STEPS / (self.ops.len().max(1) as u64);
        for j in 0..m {
            let mut value = |t: f64| {
                if evals == 0 {
                    return None;
                }
                evals -= 1;
                switching(self, t, &mut buf);
                Some(buf[j])
            };
            let mut budget = MAX_SPLITS;
            for k in 0..GRID {
                let (ta, tb) = (at(k), at(k + 1));
                let (fa, fb) = (grid[k][j], grid[k + 1][j]);
                // A switch exactly on an interior grid point.
                if k > 0 && fa.v == 0.0 && opposite(grid[k - 1][j].v, fb.v) {
                    found.push(ta);
                    continue;
                }
                self.cell(ta, tb, fa, fb, 0, &mut budget, &mut value, &mut found);
            }
        }
        found.retain(|&t| t > t0 && t < t1);
        found.sort_by(f64::total_cmp);
        found.dedup();
        found
    }

    /// The switches of one switching function `g` in the cell [ta, tb] with end jets
    /// `fa`, `fb`, pushed onto `found`; `budget` counts the evaluations left.
    ///
    /// A cell is simple when |g| at both ends exceeds twice what its end derivatives
    /// let it change by across the cell (no switch), or when g' keeps its sign and
    /// exceeds twice what g'' and g''' let it change by (g monotone: a sign change of
    /// g is one switch), or when g vanishes identically at both ends. Other cells
    /// are halved. The bounds are Taylor estimates from the ends, not rigorous.
    #[allow(clippy::too_many_arguments, reason = "a private recursive helper")]
    fn cell(
        &self,
        ta: f64,
        tb: f64,
        fa: Jet3,
        fb: Jet3,
        depth: u32,
        budget: &mut u32,
        g: &mut impl FnMut(f64) -> Option<Jet3>,
        found: &mut Vec<f64>,
    ) {
        let h = tb - ta;
        let reach = |d: fn(&Jet3) -> f64| d(&fa).abs().max(d(&fb).abs());
        let change =
            h * reach(|j| j.d1) + 0.5 * h * h * reach(|j| j.d2) + h * h * h / 6.0 * reach(|j| j.d3);
        // No switch: the values are far from zero for what the derivatives allow.
        let far = fa.v.abs().min(fb.v.abs()) > 2.0 * change;
        // At most one: the slope keeps its sign, and is large for what the higher
        // derivatives let it change by across the cell.
        let bend = h * reach(|j| j.d2) + 0.5 * h * h * reach(|j| j.d3);
        let monotone = same_sign(fa.d1, fb.d1) && fa.d1.abs().min(fb.d1.abs()) > 2.0 * bend;
        // Identically zero on the cell (abs of something that vanishes on a range).
        let flat = [fa, fb]
            .iter()
            .all(|j| j.v == 0.0 && j.d1 == 0.0 && j.d2 == 0.0);
        let simple = far || monotone || flat || depth >= MAX_SPLIT_DEPTH || *budget == 0;
        let tm = 0.5 * (ta + tb);
        if simple || !(tm > ta && tm < tb) {
            if opposite(fa.v, fb.v) {
                found.push(bisect(ta, tb, fa.v, g));
            }
            return;
        }
        *budget -= 1;
        let Some(fm) = g(tm) else {
            // Out of evaluations: keep what this cell shows at its ends.
            if opposite(fa.v, fb.v) {
                found.push(bisect(ta, tb, fa.v, g));
            }
            return;
        };
        if fm.v == 0.0 && opposite(fa.v, fb.v) && !(opposite(fa.v, fm.v) || opposite(fm.v, fb.v)) {
            // Exactly zero at the midpoint, between ends of opposite signs.
            found.push(tm);
        }
        self.cell(ta, tm, fa, fm, depth + 1, budget, g, found);
        self.cell(tm, tb, fm, fb, depth + 1, budget, g, found);
    }
}

/// Both ≥ 0 or both ≤ 0.
fn same_sign(a: f64, b: f64) -> bool {
    (a >= 0.0 && b >= 0.0) || (a <= 0.0 && b <= 0.0)
}

/// Bisection of a sign change of `g` on [a, b] (`ga` = g(a).v) down to adjacent
/// floating-point numbers (or until `g` has no evaluations left); returns the end on
/// b's side of the switch.
fn bisect(mut a: f64, mut b: f64, ga: f64, g: &mut impl FnMut(f64) -> Option<Jet3>) -> f64 {
    let neg = ga < 0.0;
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if !(m > a && m < b) {
            break;
        }
        // Out of evaluations: the bracket so far (b is on the new branch's side).
        let Some(gm) = g(m).map(|j| j.v) else {
            break;
        };
        if gm.is_nan() {
            break;
        }
        if (gm < 0.0) == neg && gm != 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinks(src: &str, t0: f64, t1: f64) -> Vec<f64> {
        Formula::parse(src, "t").unwrap().kinks(t0, t1)
    }

    #[test]
    fn smooth_formulas_have_none() {
        assert!(kinks("sin(t) + t^2", -5.0, 5.0).is_empty());
        // Non-smooth operations that never switch inside the domain.
        assert!(kinks("abs(t) + max(t, -1)", 0.5, 2.0).is_empty());
        // A tangency is not a switch.
        assert!(kinks("abs((t - 1)^2)", 0.0, 2.0).is_empty());
    }

    #[test]
    fn abs_min_max_switches_at_the_closed_form_roots() {
        let k = kinks("abs(t - 1)", 0.0, 2.0);
        assert_eq!(k.len(), 1);
        assert!((k[0] - 1.0).abs() <= 2.0 * f64::EPSILON, "{k:?}");
        // min/max: where the arguments cross, t² = 2 (t = √2) and cos t = t (Dottie
        // number 0.739085133215160641655...).
        let k = kinks("min(t^2, 2) + 0.1*max(cos(t), t)", 0.0, 3.0);
        assert_eq!(k.len(), 2, "{k:?}");
        assert!((k[0] - 0.739_085_133_215_160_6).abs() < 1e-15, "{k:?}");
        assert!((k[1] - std::f64::consts::SQRT_2).abs() < 1e-15, "{k:?}");
        // Every root of sin(5t) in (0, 2π): kπ/5, k = 1..9.
        let k = kinks("abs(sin(5*t))", 0.0, std::f64::consts::TAU);
        assert_eq!(k.len(), 9, "{k:?}");
        for (i, t) in k.iter().enumerate() {
            let want = (i + 1) as f64 * std::f64::consts::PI / 5.0;
            assert!((t - want).abs() < 1e-14, "{i}: {t} vs {want}");
        }
    }

    #[test]
    fn the_result_is_on_the_new_branch() {
        // Just past the switch of abs(t - 1/3) the argument is ≥ 0.
        let k = kinks("abs(t - 1/3)", 0.0, 1.0);
        assert_eq!(k.len(), 1);
        assert!(k[0] - 1.0 / 3.0 >= 0.0 && k[0] - 1.0 / 3.0 <= 1e-16);
    }

    #[test]
    fn a_pair_inside_one_grid_cell_is_found() {
        // (t − c)² − 1e-9 with c = 0.50006 has roots c ± 3.16e-5, both inside the
        // grid cell [2048/4096, 2049/4096] = [0.5, 0.500244], whose ends are positive.
        let c = 0.50006;
        let k = kinks("abs((t - 0.50006)^2 - 1e-9)", 0.0, 1.0);
        assert_eq!(k.len(), 2, "{k:?}");
        let r = 1e-9f64.sqrt();
        assert!((k[0] - (c - r)).abs() < 1e-12 && (k[1] - (c + r)).abs() < 1e-12);
    }

    /// Found by review: a cell holding three switches gave one (bisection found one
    /// and stopped), and a fast oscillation lost a seventh of its switches.
    #[test]
    fn three_switches_in_one_cell_and_fast_oscillations_are_all_found() {
        // x³ − 1e-8 x = x (x² − 1e-8), x = t − c: roots c − 1e-4, c, c + 1e-4.
        let c = 0.50006;
        let k = kinks("abs((t - 0.50006)^3 - 1e-8*(t - 0.50006))", 0.0, 1.0);
        assert_eq!(k.len(), 3, "{k:?}");
        for (t, want) in k.iter().zip([c - 1e-4, c, c + 1e-4]) {
            assert!((t - want).abs() < 1e-12, "{t} vs {want}");
        }
        // sin(200 t) on (0, 100): kπ/200, k = 1..6366, about 1.55 per grid cell.
        let k = kinks("abs(sin(200*t))", 0.0, 100.0);
        assert_eq!(k.len(), 6366);
        for (i, t) in k.iter().enumerate() {
            let want = (i + 1) as f64 * std::f64::consts::PI / 200.0;
            assert!((t - want).abs() < 1e-12, "{i}: {t} vs {want}");
        }
    }

    /// The set-up work is bounded over all switching functions: 60 fast-oscillating
    /// `abs` terms (about 190 000 switches in all) would cost billions of steps of
    /// halvings and bisections; with the step budget it ends with a partial, sorted
    /// answer inside the domain.
    #[test]
    fn many_oscillating_switches_end_within_the_budget() {
        let src: Vec<String> = (0..60).map(|k| format!("abs(sin(1e3*t+{k}))")).collect();
        let f = Formula::parse(&src.join("+"), "t").unwrap();
        let k = f.kinks(0.0, 10.0);
        assert!(!k.is_empty());
        assert!(k.windows(2).all(|w| w[0] < w[1]));
        assert!(k.iter().all(|&t| t > 0.0 && t < 10.0));
    }

    #[test]
    fn a_switch_on_a_grid_point_is_found_once() {
        // t = 0.5 is grid point 2048 exactly.
        let k = kinks("abs(t - 0.5) + abs(t - 0.5)", 0.0, 1.0);
        assert_eq!(k, vec![0.5]);
    }
}
