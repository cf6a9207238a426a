//! The refinement rounds of [`super::solve`]: while the verifier finds a Taylor-enclosed
//! bound broken after Ipopt's success, or a family it does not prove, the motion is solved
//! again, warm, from the motion and multipliers of the round before, on rows that cover what
//! the last motion showed:
//! - a **margin round** first, where the proved tail of some constraint function of a family
//!   the proof leaves open exceeds the margin its rows add for it ([`tail_floors`]): those
//!   margins are raised to the tails on the same intervals. Where every margin covers its
//!   proved tail, rows that hold imply the constraint holds, so this is the remedy for a
//!   failure the margin caused, without growing the program;
//! - otherwise an **interval round**: the phases with a violation get twice their intervals
//!   ([`crate::solve::refine`]); the raised margins of the other phases stay.
//!
//! Refinement only improves: each round is bounded in wall time (`Options::refine_time`),
//! every round's motion is ranked against the best one seen ([`Rank`]: verified and
//! optimal, then verified, then the smallest verified violation), and the best is what the
//! solve returns, whichever round found it. A round that fails, stalls past its bound or is
//! interrupted ends the refinement; its iterations and time still count in the totals.

use super::{solve_from, Solution, SolveSettings, STAY_AT_START};
use crate::check::tail::tail_floors;
use crate::check::Verdict;
use crate::enclosure::Enclosure;
use crate::nlp::Transcription;
use crate::problem::{
    InitialGuess, MarginKey, Problem, ProblemError, REFINE_TIME_FACTOR, REFINE_TIME_FLOOR,
};
use crate::solve::refine::{phases_to_refine, refined, refined_duals, Refinement};
use crate::solve::working_set::WARM_START_PUSHES;
use crate::trajectory::Trajectory;
use std::cmp::Ordering;
use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Duration;

/// How good a solve's motion is, best last: (class, tie-break). Class 3: Ipopt's success
/// and the verifier holds; 2: the verifier holds and every row is within its tolerance (a
/// round stopped at its time bound on a feasible iterate); 1: Ipopt's success only; 0:
/// neither. The tie-break prefers the lower objective in classes 2-3 and the smaller worst
/// verified violation in 0-1.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Rank(u8, f64);

impl Rank {
    fn of(sol: &Solution) -> Rank {
        let holds = sol.report.holds() && sol.worst_rows.is_empty();
        match (holds, sol.succeeded()) {
            (true, true) => Rank(3, -sol.objective),
            (true, false) => Rank(2, -sol.objective),
            (false, true) => Rank(1, -sol.report.worst()),
            (false, false) => Rank(0, -sol.report.worst()),
        }
    }

    fn better_than(self, other: Rank) -> bool {
        (self.0, self.1).partial_cmp(&(other.0, other.1)) == Some(Ordering::Greater)
    }
}

/// The refinement rounds after the first solve `sol` of `problem`.
// Why long: the round loop carries the best motion, the totals and the rounds' records.
pub(super) fn refine_while_violated(
    problem: &Problem,
    sol: Solution,
    settings: &SolveSettings,
) -> Result<Solution, ProblemError> {
    let limit = problem
        .options
        .refine_time
        .unwrap_or((REFINE_TIME_FACTOR * sol.solve_time).max(REFINE_TIME_FLOOR));
    let round_settings = refine_settings(settings, limit);
    let mut current = problem.clone();
    let mut rounds = Vec::new();
    let (mut iterations, mut time, mut timing) = (sol.iterations, sol.solve_time, sol.timing);
    // The first solve's exchange stays in the report (the refined ones send every row).
    let first_exchange = sol.report.working_set.clone();
    let mut best = sol.clone();
    let mut interrupted = false;
    let mut refined_best = false;
    let mut last = sol;
    // The grid is the sampled baseline: what it lets through between samples is its result.
    let guaranteed = !matches!(problem.options.enclosure, Enclosure::Grid(_));
    while guaranteed && rounds.len() < problem.options.refine && last.succeeded() {
        let Some(step) = next_step(&last) else {
            break;
        };
        let (phases, margins) = match &step {
            Step::Margins(f) => {
                let mut p: Vec<usize> = f.keys().map(|k| k.0).collect();
                p.dedup();
                (p, f.len())
            }
            Step::Intervals(p) => (p.clone(), 0),
        };
        let mut round = Refinement {
            phases: phases
                .iter()
                .map(|&j| current.phases[j].name.clone())
                .collect(),
            intervals: current.phases.iter().map(|p| p.count()).collect(),
            margins,
            worst_before: last.report.worst(),
            status: String::new(),
            iterations: 0,
            seconds: 0.0,
            time_limit: limit,
            timed_out: false,
            improved: false,
        };
        let solved = match &step {
            Step::Margins(f) => {
                solve_margins(&last, f, &round_settings).map(|s| (s, current.clone()))
            }
            Step::Intervals(p) => solve_round(&current, &last, p, &round_settings),
        };
        let (s, next) = match solved {
            Ok(n) => n,
            // The refined problem is refused (past the interval caps) or its solve could not
            // run: the best solve stands, and the round says why.
            Err(e) => {
                round.status = format!("not solved: {e}");
                rounds.push(round);
                break;
            }
        };
        round.intervals = next.phases.iter().map(|p| p.count()).collect();
        round.status = format!("{:?}", s.status);
        (round.iterations, round.seconds) = (s.iterations, s.solve_time);
        round.timed_out = s.timed_out;
        iterations += s.iterations;
        time += s.solve_time;
        timing.add(&s.timing);
        round.improved = Rank::of(&s).better_than(Rank::of(&best));
        let stop = !s.succeeded() || s.interrupted || s.timed_out;
        interrupted |= s.interrupted;
        rounds.push(round);
        if rounds.last().is_some_and(|r| r.improved) {
            best = s.clone();
            refined_best = true;
        }
        if stop {
            break;
        }
        last = s;
        current = next;
    }
    if refined_best {
        best.report.first_working_set = first_exchange;
    }
    best.interrupted |= interrupted;
    best.iterations = iterations;
    best.solve_time = time;
    best.timing = timing;
    best.refinements = rounds;
    Ok(best)
}

/// What the next round changes.
enum Step {
    /// Raise these margins (`Resolved::margin_floors`) on the same intervals.
    Margins(BTreeMap<MarginKey, f64>),
    /// Halve the intervals of these phases.
    Intervals(Vec<usize>),
}

/// The round that `last` calls for, if any (module doc): none where the verifier proves every
/// family; margins where a proved tail exceeds its margin in a family that is not proved;
/// intervals where a violation remains that no margin explains.
fn next_step(last: &Solution) -> Option<Step> {
    let phases = phases_to_refine(&last.transcription, &last.report);
    let proved = (last.report.families.iter()).all(|f| f.verdict == Verdict::Proved);
    if phases.is_empty() && proved {
        return None;
    }
    let traj = Trajectory::from_x(&last.transcription, &last.x);
    // Only the families the proof leaves open: a raised margin elsewhere only moves rows
    // that already hold.
    let open = |f| (last.report.family(f)).is_some_and(|r| r.verdict != Verdict::Proved);
    let floors = tail_floors(&last.transcription, &last.x, &traj, open);
    if !floors.is_empty() {
        Some(Step::Margins(floors))
    } else {
        (!phases.is_empty()).then_some(Step::Intervals(phases))
    }
}

/// The problem of `last` with the margins `floors` raised, solved warm from its motion and
/// multipliers. The rows, their pattern and the Hessian's are the same (only the margins'
/// values move), so `last`'s transcription is kept with the new floors.
fn solve_margins(
    last: &Solution,
    floors: &BTreeMap<MarginKey, f64>,
    settings: &SolveSettings,
) -> Result<Solution, ProblemError> {
    let mut r = (*last.transcription.resolved).clone();
    for (k, v) in floors {
        let f = r.margin_floors.entry(*k).or_insert(0.0);
        *f = f.max(*v);
    }
    r.initial = InitialGuess::Warm(last.x.clone());
    let mut t = last.transcription.clone();
    t.resolved = Arc::new(r);
    t.start.x = last.x.clone();
    t.projection = None;
    solve_from(t, settings, Some(last.duals.clone()), true)
}

/// `current` with `phases` refined from the motion of `last`, solved warm from it: the
/// solve and the refined problem. The raised margins of the other phases stay.
fn solve_round(
    current: &Problem,
    last: &Solution,
    phases: &[usize],
    settings: &SolveSettings,
) -> Result<(Solution, Problem), ProblemError> {
    let p = refined(current, &last.transcription, &last.x, phases)?;
    let mut r = p.resolve()?;
    r.chosen_intervals = last.transcription.resolved.chosen_intervals.clone();
    r.margin_floors = (last.transcription.resolved.margin_floors.iter())
        .filter(|(k, _)| !phases.contains(&k.0))
        .map(|(k, v)| (*k, *v))
        .collect();
    let t = Transcription::new(r)?;
    let duals = refined_duals(&last.transcription, &last.duals, &t, phases);
    // With the working set on, every row from the start (see `crate::solve::working_set`).
    Ok((solve_from(t, settings, Some(duals), true)?, p))
}

/// Ipopt options of a solve from a refined start unless `settings` sets them:
/// [`STAY_AT_START`], and the same small pushes for the multipliers' warm start
/// ([`WARM_START_PUSHES`]), and the round's wall-time bound `limit` (s). The
/// multipliers of inactive rows, zero at the converged point, start at 1e-2: on the beam
/// pendulum of `dsl/tests/refine.rs` (Extrema order 3 on 2 intervals, order 4 on 2, order 3
/// on 3; a throwaway probe) the refined rounds took 55 iterations in all with it, against 73
/// with 1e-6 and 66 without multipliers. `warm_start_init_point no` (in `settings`) starts
/// Ipopt's multipliers afresh instead.
fn refine_settings(settings: &SolveSettings, limit: f64) -> SolveSettings {
    let mut solver = (settings.solver.clone())
        .with_defaults(&STAY_AT_START)
        .with_defaults(&WARM_START_PUSHES)
        .with_defaults(&[("warm_start_mult_bound_push", 1e-2)]);
    if solver.wall_time_limit().is_none() && limit.is_finite() && limit > 0.0 {
        solver = solver.time_limit(Duration::from_secs_f64(limit));
    }
    SolveSettings {
        solver,
        ..settings.clone()
    }
}
