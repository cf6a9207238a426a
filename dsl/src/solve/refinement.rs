//! The refinement rounds of [`super::solve`]: while the verifier finds a Taylor-enclosed
//! bound broken after Ipopt's success, the failing phases are refined ([`crate::refine`])
//! and solved again from the same motion.

use super::{solve_from, Solution, SolveSettings, STAY_AT_START};
use crate::enclosure::Enclosure;
use crate::nlp::Transcription;
use crate::problem::{Problem, ProblemError};
use crate::refine::{phases_to_refine, refined, refined_duals, Refinement};
use crate::working_set::WARM_START_PUSHES;

/// The refinement rounds after the first solve `sol` of `problem`.
pub(super) fn refine_while_violated(
    problem: &Problem,
    mut sol: Solution,
    settings: &SolveSettings,
) -> Result<Solution, ProblemError> {
    let mut current = problem.clone();
    let mut rounds = Vec::new();
    // The grid is the sampled baseline: what it lets through between samples is its result.
    let guaranteed = !matches!(problem.options.enclosure, Enclosure::Grid(_));
    while guaranteed && rounds.len() < problem.options.refine && sol.succeeded() && !sol.interrupted
    {
        let phases = phases_to_refine(&sol.transcription, &sol.report);
        if phases.is_empty() {
            break;
        }
        let worst_before = sol
            .report
            .violations
            .iter()
            .map(|v| v.worst)
            .fold(0.0, f64::max);
        let names = phases
            .iter()
            .map(|&j| current.phases[j].name.clone())
            .collect();
        let next = refined(&current, &sol.transcription, &sol.x, &phases).and_then(|p| {
            let mut r = p.resolve()?;
            r.chosen_intervals = sol.transcription.resolved.chosen_intervals.clone();
            let t = Transcription::new(r)?;
            let duals = refined_duals(&sol.transcription, &sol.duals, &t, &phases);
            // With the working set on, every row from the start (see `crate::working_set`).
            Ok((
                solve_from(t, &refine_settings(settings), Some(duals), true)?,
                p,
            ))
        });
        let (s, next) = match next {
            Ok(n) => n,
            // The refined problem is refused (past the interval caps) or its solve could not
            // run: the converged solve stands, and the round says why.
            Err(e) => {
                rounds.push(Refinement {
                    phases: names,
                    intervals: current.phases.iter().map(|p| p.count()).collect(),
                    worst_before,
                    status: format!("not solved: {e}"),
                    iterations: 0,
                    seconds: 0.0,
                });
                break;
            }
        };
        rounds.push(Refinement {
            phases: names,
            intervals: next.phases.iter().map(|p| p.count()).collect(),
            worst_before,
            status: format!("{:?}", s.status),
            iterations: s.iterations,
            seconds: s.solve_time,
        });
        let (iterations, time, timing) = (sol.iterations, sol.solve_time, sol.timing);
        // A refined solve that fails leaves the converged one: reported, not replaced.
        if !(s.succeeded() || s.interrupted) {
            sol.iterations += s.iterations;
            sol.solve_time += s.solve_time;
            sol.timing.add(&s.timing);
            break;
        }
        // The first solve's exchange stays in the report (the refined ones send every row).
        let first = sol.report.first_working_set.take();
        let first = first.or_else(|| sol.report.working_set.take());
        sol = s;
        sol.report.first_working_set = first;
        sol.iterations += iterations;
        sol.solve_time += time;
        sol.timing.add(&timing);
        current = next;
    }
    sol.refinements = rounds;
    Ok(sol)
}

/// Ipopt options of a solve from a refined start unless `settings` sets them:
/// [`STAY_AT_START`], and the same small pushes for the multipliers' warm start
/// ([`WARM_START_PUSHES`]). The
/// multipliers of inactive rows, zero at the converged point, start at 1e-2: on the beam
/// pendulum of `dsl/tests/refine.rs` (Extrema order 3 on 2 intervals, order 4 on 2, order 3
/// on 3; a throwaway probe) the refined rounds took 55 iterations in all with it, against 73
/// with 1e-6 and 66 without multipliers. `warm_start_init_point no` (in `settings`) starts
/// Ipopt's multipliers afresh instead.
fn refine_settings(settings: &SolveSettings) -> SolveSettings {
    let solver = (settings.solver.clone())
        .with_defaults(&STAY_AT_START)
        .with_defaults(&WARM_START_PUSHES)
        .with_defaults(&[("warm_start_mult_bound_push", 1e-2)]);
    SolveSettings {
        solver,
        ..settings.clone()
    }
}
