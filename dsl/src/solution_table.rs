//! The result table of a solve, as text: sizes, Ipopt's outcome, where the time went, the
//! phases, the floating components, the verifier's worst violation per family, contact drift
//! and the worst violated rows. `println!("{sol}")` prints it under the problem's name;
//! [`Solution::table`] puts another title on it.

use crate::solve::working_set::WorkingSetReport;
use crate::solve::Solution;
use std::fmt;

/// A [`Solution`]'s result table under a title (see [`Solution::table`]).
#[derive(Clone, Copy, Debug)]
pub struct SolutionTable<'a> {
    sol: &'a Solution,
    title: &'a str,
}

impl Solution {
    /// The result table headed `== title ==` (`Display` of a solution uses the problem name).
    pub fn table<'a>(&'a self, title: &'a str) -> SolutionTable<'a> {
        SolutionTable { sol: self, title }
    }
}

impl fmt::Display for Solution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.table(&self.transcription.resolved.name).fmt(f)
    }
}

impl fmt::Display for SolutionTable<'_> {
    // Why long: the table's sections in print order, one block each, on one formatter.
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sol = self.sol;
        let t = &sol.transcription;
        writeln!(out, "== {} ==", self.title)?;
        // What the URDF reader accepted with a warning stays in sight of the results.
        for warning in &t.resolved.model.source.warnings {
            writeln!(out, "URDF warning: {warning}")?;
        }
        writeln!(
            out,
            "variables {}  constraints {}  jacobian non-zeros {}  intervals {}",
            t.layout.n,
            t.plan.m,
            t.plan.nnz,
            t.plan.intervals.len()
        )?;
        writeln!(
            out,
            "ipopt: {:?}{} after {} iterations, {:.1} s, objective {:.6}",
            sol.status,
            if sol.interrupted {
                " (interrupted: the last iterate, verified)"
            } else if sol.timed_out {
                " (stopped at its time bound: the last iterate, verified)"
            } else {
                ""
            },
            sol.iterations,
            sol.solve_time,
            sol.objective
        )?;
        for (i, r) in sol.refinements.iter().enumerate() {
            let what = match r.margins {
                0 => format!("{:?} intervals", r.intervals),
                n => format!("{n} margins raised to their proved tails"),
            };
            writeln!(
                out,
                "refinement {}: {} (worst verified {:.3e}) to {}: {} after {} iterations, {:.1} s of {:.0}{}",
                i + 1,
                r.phases.join(", "),
                r.worst_before,
                what,
                r.status,
                r.iterations,
                r.seconds,
                r.time_limit,
                match (r.improved, r.timed_out) {
                    (true, _) => "",
                    (false, true) => " (stopped at the bound; an earlier motion is kept)",
                    (false, false) => " (not better; an earlier motion is kept)",
                }
            )?;
        }
        if sol.timing.lock_wait > 0.05 {
            writeln!(
                out,
                "waited {:.1} s for another solve of this process (not counted above)",
                sol.timing.lock_wait
            )?;
        }
        let tm = &sol.timing;
        let (si, sa, sh, sp) = tm.shares();
        write!(
            out,
            "time: interval jets {:.1} s ({si:.0}%), jacobian assembly {:.1} s ({sa:.0}%), hessian {:.1} s ({sh:.0}%), ipopt {:.1} s ({sp:.0}%); ",
            tm.callbacks.intervals, tm.callbacks.assembly, tm.callbacks.hessian, tm.ipopt,
        )?;
        writeln!(
            out,
            "{} value, {} derivative and {} hessian evaluations",
            tm.callbacks.value_evaluations,
            tm.callbacks.derivative_evaluations,
            tm.callbacks.hessian_evaluations
        )?;
        if tm.kkt.factorisations > 0 {
            writeln!(
                out,
                "kkt: {} factorisations ({:.2} per iteration, {} more answered as the one before), {:.2} s (condensing {:.2} s, envelope {:.2} s, order {} with {} entries); {} solves, {:.2} s",
                tm.kkt.factorisations,
                tm.kkt.factorisations as f64 / sol.iterations.max(1) as f64,
                tm.kkt.answered,
                tm.kkt.factor_time,
                tm.kkt.condense_time,
                tm.kkt.ldlt_time,
                tm.kkt.condensed_order,
                tm.kkt.envelope,
                tm.kkt.solves,
                tm.kkt.solve_time
            )?;
        }
        for (j, ph) in sol.trajectory.phases.iter().enumerate() {
            let chosen = if t.resolved.chosen_intervals[j] {
                " (chosen)"
            } else {
                ""
            };
            writeln!(
                out,
                "phase {:10} starts {:6.3} s  lasts {:6.3} s  on {} intervals{chosen}",
                t.resolved.phases[j].name, ph.start, ph.duration, t.layout.spans[j]
            )?;
        }
        for f in &sol.floating {
            writeln!(
                out,
                "floating {} {} = {:.4} (bounds {} .. {})",
                f.contact, f.component, f.value, f.lower, f.upper
            )?;
        }
        write!(
            out,
            "verifier ({} samples per interval, {:.2} s; proof {:.2} s): worst violation per \
             family relative to its bound (<= 0 holds), at the samples and proved over every t:",
            sol.report.samples_per_interval, sol.report.sampled_seconds, sol.report.proof_seconds
        )?;
        for f in &sol.report.families {
            let at =
                f.at.as_ref()
                    .map(|w| format!(" at {} t={:.3}s {}", w.phase, w.t, w.item))
                    .unwrap_or_default();
            let bound = f
                .proved
                .as_ref()
                .map_or("-".to_string(), |p| format!("{:.3e}", p.bound));
            write!(
                out,
                "\n  {:24} {:>11.3e} {:>11} {:16}{at}",
                f.family,
                f.worst,
                bound,
                f.verdict.label()
            )?;
        }
        for c in &sol.report.clearance {
            let at =
                c.at.as_ref()
                    .map(|w| format!(" at {} t={:.3}s ({})", w.phase, w.t, w.item))
                    .unwrap_or_default();
            let row = c
                .row
                .map(|v| format!(", smallest row {v:.4} m"))
                .unwrap_or_default();
            write!(
                out,
                "\n  clearance {}: smallest distance {:.4} m (min {}){row}{at}",
                c.pair, c.distance, c.min
            )?;
        }
        if let Some(ws) = &sol.report.first_working_set {
            exchange(out, "first solve's working set", ws)?;
        }
        if let Some(ws) = &sol.report.working_set {
            exchange(out, "working set", ws)?;
        }
        for d in &sol.report.drift {
            write!(
                out,
                "\n  drift {:10} in {:10} {:8.3} mm",
                d.contact, d.phase, d.max_mm
            )?;
        }
        for tr in &sol.report.transitions {
            let speed = tr
                .touchdown_speed
                .map(|v| format!(", touch-down {v:.2e} m/s"))
                .unwrap_or_default();
            let at = tr.jump_at.as_deref().unwrap_or("-");
            write!(
                out,
                "\n  {} -> {} at t={:.3}s: force jump {:.3e} N ({at}){speed}",
                tr.from, tr.to, tr.t, tr.force_jump
            )?;
        }
        if !sol.worst_rows.is_empty() {
            write!(out, "\nworst violated rows at the returned point:")?;
            for v in &sol.worst_rows {
                write!(out, "\n  {:.3e}  {}", v.amount, v.what)?;
            }
        }
        Ok(())
    }
}

/// The lines of a working-set exchange: rows sent and checked, then each round's iterations
/// and the rows that joined after it, by family.
fn exchange(out: &mut fmt::Formatter<'_>, label: &str, ws: &WorkingSetReport) -> fmt::Result {
    let tight = ws
        .tightest_outside
        .as_ref()
        .map(|r| format!(", tightest {:.3e} ({})", r.relative_slack, r.what))
        .unwrap_or_default();
    write!(
        out,
        "\n  {label}: {} of {} rows sent to Ipopt after {} round{}{}; {} rows checked outside it, {} violated{tight}",
        ws.working_rows,
        ws.full_rows,
        ws.rounds.len(),
        if ws.rounds.len() == 1 { "" } else { "s" },
        ws.fallback
            .describe()
            .map(|d| format!(" ({d})"))
            .unwrap_or_default(),
        ws.checked_outside,
        ws.violated_outside,
    )?;
    if ws.rounds.len() > 1 {
        write!(out, "\n  {label} rounds:")?;
        for (i, r) in ws.rounds.iter().enumerate() {
            let sep = if i == 0 { " " } else { "; " };
            write!(out, "{sep}{} it", r.iterations)?;
            let joined: Vec<String> = r
                .joined
                .iter()
                .map(|j| format!("{} {} ({} violated)", j.family, j.rows, j.violated))
                .collect();
            if !joined.is_empty() {
                write!(out, ", then +{}", joined.join(", +"))?;
            }
        }
    }
    Ok(())
}
