//! Results as files: `motion.json` (everything) and `trajectory.csv` (the sampled motion),
//! each written atomically (temporary file in the same folder, then rename), so a reader
//! never sees a half-written file; and a whole results folder (those two, the plots and the
//! viewer) written in one call and swapped in as a whole ([`OutputDir`]).
//!
//! ```no_run
//! # fn run(p: &mcmotion::problem::Problem) -> Result<(), mcmotion::problem::ProblemError> {
//! use mcmotion::output::OutputDir;
//! use mcmotion::solve::{solve, SolveSettings};
//! let out = OutputDir::prepare("out/my_motion")?; // fails now, not after the solve
//! let sol = solve(p, &SolveSettings::default())?;
//! println!("{sol}");
//! let written = out.write(&sol)?;
//! for w in &written.warnings { eprintln!("warning: {w}"); }
//! # Ok(()) }
//! ```

mod folder;

pub use folder::{fz_bounds, OutputDir, Results, ResultsOptions};
pub use mcmotion_report::atomic::{sweep_stale, write_atomic};
pub use mcmotion_report::record::{
    ContactRecord, ForceRecord, PhaseRecord, SampleRecord, SurfaceRecord,
};

use mcmotion_report::record::Motion;
use mcmotion_report::ReportError;

use crate::check::{sample, VerifierReport};
use crate::problem::ProblemError;
use crate::separating_planes::PlaneValue;
use crate::solve::refine::Refinement;
use crate::solve::{FloatingValue, Solution, SolveTiming, Violation};
use serde::Serialize;
use std::path::Path;

/// Everything about a solved motion, as written to `motion.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MotionRecord {
    /// Problem name.
    pub name: String,
    /// Robot name.
    pub robot: String,
    /// Dof names (the order of every vector).
    pub dof_names: Vec<String>,
    /// Ipopt status.
    pub status: String,
    /// Whether Ctrl-C (or a cancel) stopped the solve: the motion is its last iterate.
    pub interrupted: bool,
    /// Whether a wall-time bound stopped the solve: the motion is its last iterate.
    pub timed_out: bool,
    /// Ipopt iterations.
    pub iterations: usize,
    /// Solve wall time (s).
    pub solve_time: f64,
    /// Where the solve time went.
    pub timing: SolveTiming,
    /// Objective.
    pub objective: f64,
    /// Number of variables.
    pub variables: usize,
    /// Number of constraint rows.
    pub constraints: usize,
    /// Jacobian non-zeros.
    pub jacobian_nonzeros: usize,
    /// Total intervals.
    pub intervals: usize,
    /// Enclosure mode.
    pub enclosure: String,
    /// Phases.
    pub phases: Vec<PhaseRecord>,
    /// Contacts.
    pub contacts: Vec<ContactRecord>,
    /// Surfaces, then the obstacle boxes (drawn alike; an obstacle's frame is its top face).
    pub surfaces: Vec<SurfaceRecord>,
    /// Floating contact components.
    pub floating: Vec<FloatingValue>,
    /// Separating planes of clearance against boxes (world frame, per interval).
    pub planes: Vec<PlaneValue>,
    /// Refinement rounds after the first solve (`iterations` and `solve_time` are totals).
    pub refinements: Vec<Refinement>,
    /// Verifier report.
    pub verifier: VerifierReport,
    /// Worst violated rows at the returned point.
    pub worst_rows: Vec<Violation>,
    /// Samples.
    pub samples: Vec<SampleRecord>,
    /// Decision vector.
    pub x: Vec<f64>,
}

impl From<ReportError> for ProblemError {
    fn from(e: ReportError) -> Self {
        match e {
            ReportError::Io { path, reason } => ProblemError::Io { path, reason },
            ReportError::Model(e) => ProblemError::Model(e),
            ReportError::Invalid(msg) => ProblemError::Invalid(msg),
        }
    }
}

impl Motion for MotionRecord {
    fn name(&self) -> &str {
        &self.name
    }
    fn robot(&self) -> &str {
        &self.robot
    }
    fn status(&self) -> &str {
        &self.status
    }
    fn phases(&self) -> &[PhaseRecord] {
        &self.phases
    }
    fn contacts(&self) -> &[ContactRecord] {
        &self.contacts
    }
    fn surfaces(&self) -> &[SurfaceRecord] {
        &self.surfaces
    }
    fn samples(&self) -> &[SampleRecord] {
        &self.samples
    }
}

fn arr(v: nalgebra::Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Samples the solution every `dt` seconds (and at the very end).
// Why long: each sample's record (state, torques, forces, D2, frames) comes from one
// evaluation at that instant.
pub fn record(sol: &Solution, dt: f64) -> Result<MotionRecord, ProblemError> {
    let t = &sol.transcription;
    let r = &t.resolved;
    let traj = &sol.trajectory;
    let total = traj.duration();
    let count = (total / dt).ceil().max(1.0) as usize;
    let mut samples = Vec::with_capacity(count + 1);
    for i in 0..=count {
        let time = (i as f64 * dt).min(total);
        let (j, tl) = traj.locate(time);
        let st = traj.state_in(j, tl);
        let fraction = tl / traj.phases[j].duration;
        let qty = sample(t, &sol.x, (j, fraction), &st).map_err(ProblemError::Solver)?;
        let mut forces = Vec::new();
        for (slot, &c) in r.phase_contacts[j].iter().enumerate() {
            for (pi, i) in qty.slot_points[slot].clone().enumerate() {
                let p = &qty.points[i];
                let f = qty.forces[i].re();
                forces.push(ForceRecord {
                    contact: r.contacts[c].name.clone(),
                    point: pi,
                    position: arr(p.p.re()),
                    local: arr(f),
                    world: arr(p.axes[0] * f.x + p.axes[1] * f.y + p.axes[2] * f.z),
                });
            }
        }
        samples.push(SampleRecord {
            t: time,
            phase: j,
            d2: qty.d2.as_ref().map(|w| {
                let (n, f) = (w.n.re(), w.f.re());
                [n.x, n.y, n.z, f.x, f.y, f.z]
            }),
            tau: qty.tau,
            q: st.q,
            qd: st.qd,
            qdd: st.qdd,
            forces,
        });
    }
    Ok(MotionRecord {
        name: r.name.clone(),
        robot: r.model.name.clone(),
        dof_names: r.model.dof_names(),
        status: format!("{:?}", sol.status),
        interrupted: sol.interrupted,
        timed_out: sol.timed_out,
        iterations: sol.iterations,
        solve_time: sol.solve_time,
        timing: sol.timing,
        objective: sol.objective,
        variables: t.layout.n,
        constraints: t.plan.m,
        jacobian_nonzeros: t.plan.nnz,
        intervals: t.plan.intervals.len(),
        enclosure: format!("{:?}", r.options.enclosure),
        phases: traj
            .phases
            .iter()
            .enumerate()
            .map(|(j, p)| PhaseRecord {
                name: r.phases[j].name.clone(),
                start: p.start,
                duration: p.duration,
                intervals: t.layout.spans[j],
                contacts: r.phases[j].contacts.clone(),
            })
            .collect(),
        contacts: r
            .contacts
            .iter()
            .map(|c| ContactRecord {
                name: c.name.clone(),
                frame: r.model.frames[c.frame].name.clone(),
                surface: r.surfaces[c.surface].name.clone(),
                mu: c.mu,
                points: c.points.iter().map(|p| arr(*p)).collect(),
            })
            .collect(),
        surfaces: r
            .surfaces
            .iter()
            .map(|s| SurfaceRecord {
                name: s.name.clone(),
                translation: arr(s.pose.trans),
                rotation: std::array::from_fn(|i| std::array::from_fn(|k| s.pose.rot[(i, k)])),
                extent: s.extent,
            })
            // Obstacles are drawn like surfaces' extents: a box below its top face's centre.
            .chain(r.obstacles.iter().map(|o| SurfaceRecord {
                name: o.name.clone(),
                translation: arr(o.pose.trans + o.pose.rot.column(2) * (o.size[2] / 2.0)),
                rotation: std::array::from_fn(|i| std::array::from_fn(|k| o.pose.rot[(i, k)])),
                extent: Some(o.size),
            }))
            .collect(),
        floating: sol.floating.clone(),
        planes: sol.planes.clone(),
        refinements: sol.refinements.clone(),
        verifier: sol.report.clone(),
        worst_rows: sol.worst_rows.clone(),
        samples,
        x: sol.x.clone(),
    })
}

/// The sampled trajectory as CSV: `t, phase`, then q, qd, qdd, tau of every dof, D2, and the
/// contact-frame force of every contact point (empty when the contact is inactive).
pub fn csv(rec: &MotionRecord) -> String {
    let mut cols: Vec<String> = vec!["t".into(), "phase".into()];
    for pre in ["q", "qd", "qdd", "tau"] {
        cols.extend(rec.dof_names.iter().map(|d| format!("{pre}_{d}")));
    }
    cols.extend(["d2_mx", "d2_my", "d2_mz", "d2_fx", "d2_fy", "d2_fz"].map(String::from));
    let mut force_cols: Vec<(String, usize)> = Vec::new();
    for c in &rec.contacts {
        for p in 0..c.points.len() {
            force_cols.push((c.name.clone(), p));
            cols.extend(["fx", "fy", "fz"].map(|a| format!("{}_{p}_{a}", c.name)));
        }
    }
    let mut out = cols.join(",");
    out.push('\n');
    for s in &rec.samples {
        let mut row: Vec<String> = vec![format!("{}", s.t), rec.phases[s.phase].name.clone()];
        for v in [&s.q, &s.qd, &s.qdd, &s.tau] {
            row.extend(v.iter().map(|x| format!("{x}")));
        }
        match s.d2 {
            Some(d) => row.extend(d.iter().map(|x| format!("{x}"))),
            None => row.extend(std::iter::repeat_n(String::new(), 6)),
        }
        for (c, p) in &force_cols {
            match s.forces.iter().find(|f| &f.contact == c && f.point == *p) {
                Some(f) => row.extend(f.local.iter().map(|x| format!("{x}"))),
                None => row.extend(std::iter::repeat_n(String::new(), 3)),
            }
        }
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// Writes `motion.json` and `trajectory.csv` into `dir` (samples every `dt` seconds).
pub fn write_results(dir: &Path, sol: &Solution, dt: f64) -> Result<MotionRecord, ProblemError> {
    let rec = record(sol, dt)?;
    let json = serde_json::to_vec_pretty(&rec).map_err(|e| ProblemError::Io {
        path: dir.join("motion.json").display().to_string(),
        reason: e.to_string(),
    })?;
    write_atomic(&dir.join("motion.json"), &json)?;
    write_atomic(&dir.join("trajectory.csv"), csv(&rec).as_bytes())?;
    Ok(rec)
}
