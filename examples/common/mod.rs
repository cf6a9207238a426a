//! Shared pieces of the paper examples: the HRP-2-class humanoid, its standing posture, the
//! specs (in the DSL), the solve-and-report routine. The test suite includes this file too
//! (`dsl/tests/example_specs.rs`), so every spec is built and briefly solved by the tests.
#![allow(dead_code)]

pub mod clear_specs;
mod specs;
mod talos;
pub use specs::*;
pub use talos::talos_walk;

use mcmotion::enclosure::Enclosure;
use mcmotion::output::{MotionRecord, OutputDir};
use mcmotion::problem::Problem;
use mcmotion::solve::{
    default_solver, solve, with_stall_stop, Solution, SolveSettings, STAY_AT_START,
};
use mcmotion_core::dynamics::forward_kinematics;
use mcmotion_core::{BaseKind, Model};
use std::path::{Path, PathBuf};

/// Repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The HRP-2-class humanoid (`examples/robots/hrp2c.urdf`, 36 dofs with the free-flyer).
pub fn hrp2c() -> Model {
    Model::from_urdf_file(
        root().join("examples/robots/hrp2c.urdf"),
        BaseKind::FreeFlyer,
    )
    .expect("hrp2c.urdf")
}

/// Standing with knees slightly bent, arms a little apart, soles flat on z = 0.
pub fn standing(m: &Model) -> Vec<f64> {
    let mut q = vec![0.0; m.nv()];
    let mut set = |name: &str, v: f64| q[m.dof_id(name).expect("dof")] = v;
    for leg in ["LLEG", "RLEG"] {
        set(&format!("{leg}_JOINT2"), -0.35);
        set(&format!("{leg}_JOINT3"), 0.7);
        set(&format!("{leg}_JOINT4"), -0.35);
    }
    set("LARM_JOINT1", 0.15);
    set("RARM_JOINT1", -0.15);
    set("LARM_JOINT3", -0.3);
    set("RARM_JOINT3", -0.3);
    let z = frame(m, &q, "l_sole")[2];
    q[2] = -z;
    q
}

/// World position of a frame at posture `q`.
pub fn frame(m: &Model, q: &[f64], name: &str) -> [f64; 3] {
    let kin = forward_kinematics(m, q);
    let p = kin.frame_pose(m, m.frame_id(name).expect("frame")).1.re();
    [p.x, p.y, p.z]
}

/// Command-line flags every example takes.
#[derive(Clone, Debug, Default)]
pub struct Args {
    /// `--quiet`: no progress line per iteration.
    pub quiet: bool,
    /// `--grid`: solve in `Grid` mode with as many samples per interval as the Bernstein
    /// mode has coefficients (order + 1), writing to `out/<name>_grid/`.
    pub grid: bool,
    /// `--lbfgs`: Ipopt's limited-memory Hessian instead of the exact one, writing to
    /// `out/<name>_lbfgs/` (with `--grid`, `out/<name>_grid_lbfgs/`).
    pub lbfgs: bool,
    /// `--cone`: the paper's quadratic friction cone instead of the default pyramid, writing
    /// to `out/<name>_cone/`.
    pub cone: bool,
    /// `--coefficients`: the paper's Taylor-coefficient contact rows
    /// (`ContactRows::Coefficients`) instead of the default knot rows with their band,
    /// writing to `out/<name>_coef/`.
    pub coefficients: bool,
    /// `--stall-stop`: accept a feasible point whose objective stopped moving (see
    /// `mcmotion::solve::with_stall_stop`).
    pub stall_stop: bool,
    /// `--lbfgs-first N`: first N iterations with the limited-memory Hessian, then the exact
    /// one warm-started from where they ended (a globalisation experiment).
    pub lbfgs_first: Option<i32>,
    /// `--starts N` (`robustness` only): starts per example and mode, the documented one and
    /// N - 1 jittered ones (default 3).
    pub starts: Option<u64>,
    /// `--jitter X` (`robustness` only): half-width of the control points' jitter, rad or m
    /// (default 0.01).
    pub jitter: Option<f64>,
    /// `--max-iter N`: Ipopt's iteration limit (default 500).
    pub max_iter: Option<i32>,
    /// `--refine N`: at most N refinement rounds (`Options::refine`; default `REFINE_ROUNDS`,
    /// 0: none).
    pub refine: Option<usize>,
    /// `--ipopt name=value` (repeatable): any Ipopt option; `value` is an integer, a number
    /// (with `.` or `e`) or a string.
    pub ipopt: Vec<(String, String)>,
    /// `--working-set`: the working-set solve (`Options::working_set`), writing to
    /// `out/<name>_ws/`.
    pub working_set: bool,
    /// `--clear`: the clearance variant of `platform_walk` or `table_lean` (no via points;
    /// feet or arm kept clear by clearance rows), writing to `out/<name>_clear/`.
    pub clear: bool,
    /// `--only NAME` (repeatable): the examples a multi-example run solves (all by default).
    pub only: Vec<String>,
    /// `--intervals 2,2,3` or `--intervals floor`: each phase's interval count, instead of
    /// mcmotion's choice (`floor`: the duration floor alone, without the start-motion check).
    pub intervals: Option<Intervals>,
    /// `--grid-warm`: `--grid`, started from the Bernstein solve's optimum (solved first, in
    /// the same run, its table printed, not written; on its refined intervals if it was
    /// refined) with a small barrier parameter: what the grid then lets through between
    /// samples, from a motion that holds everywhere.
    pub grid_warm: bool,
}

/// Every paper example with its output name, in the order the tables list them; those
/// named by `--only` when any is.
pub fn paper_examples(args: &Args) -> Vec<(&'static str, Problem)> {
    let all = [
        ("table_lean", table_lean()),
        ("platform_walk", platform_walk(None)),
        ("platform_walk_band", platform_walk(Some((560.0, 580.0)))),
        ("kick", kick(false)),
        ("kick_hand", kick(true)),
        ("sit", sit()),
        ("talos_walk", talos_walk(false)),
        ("talos_walk_legs", talos_walk(true)),
    ];
    all.into_iter()
        .filter(|(name, _)| args.wanted(name))
        .collect()
}

/// `p` with the interval counts mcmotion chooses for it written in, so that a start built on
/// its transcription (a jittered one) fits the problem that is solved.
pub fn with_chosen_intervals(p: &Problem) -> Problem {
    let mut p = p.clone();
    match mcmotion::nlp::intervals::with_intervals(&p) {
        Ok(q) => p.phases = q.phases,
        Err(e) => {
            eprintln!("{}: {e}", p.name);
            std::process::exit(2);
        }
    }
    p
}

/// Interval counts given on the command line.
#[derive(Clone, Debug)]
pub enum Intervals {
    /// One count per phase.
    Counts(Vec<usize>),
    /// `Phase::floor_count` of each phase.
    Floor,
}

impl Args {
    /// Whether a run of several motions solves `name`: all when no `--only` is given.
    pub fn wanted(&self, name: &str) -> bool {
        self.only.is_empty() || self.only.iter().any(|o| o == name)
    }
}

/// Parses the flags of [`Args`]; exits with a message on anything else.
pub fn args() -> Args {
    let mut a = Args::default();
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        match flag.as_str() {
            "--quiet" => a.quiet = true,
            "--grid" => a.grid = true,
            "--grid-warm" => (a.grid, a.grid_warm) = (true, true),
            "--lbfgs" => a.lbfgs = true,
            "--cone" => a.cone = true,
            "--coefficients" => a.coefficients = true,
            "--clear" => a.clear = true,
            "--working-set" => a.working_set = true,
            "--stall-stop" => a.stall_stop = true,
            "--lbfgs-first" => match it.next().and_then(|v| v.parse().ok()) {
                Some(n) => a.lbfgs_first = Some(n),
                None => usage("--lbfgs-first takes a whole number"),
            },
            "--max-iter" => match it.next().and_then(|v| v.parse().ok()) {
                Some(n) => a.max_iter = Some(n),
                None => usage("--max-iter takes a whole number"),
            },
            "--refine" => match it.next().and_then(|v| v.parse().ok()) {
                Some(n) => a.refine = Some(n),
                None => usage("--refine takes a whole number"),
            },
            "--ipopt" => match it.next().as_deref().and_then(|v| v.split_once('=')) {
                Some((k, v)) => a.ipopt.push((k.to_string(), v.to_string())),
                None => usage("--ipopt takes name=value"),
            },
            "--starts" => match it.next().and_then(|v| v.parse().ok()) {
                Some(n) if n >= 1 => a.starts = Some(n),
                _ => usage("--starts takes a count of at least 1"),
            },
            "--jitter" => match it.next().and_then(|v| v.parse::<f64>().ok()) {
                Some(x) if x.is_finite() && x >= 0.0 => a.jitter = Some(x),
                _ => usage("--jitter takes a length of at least 0"),
            },
            "--intervals" => match it.next().as_deref() {
                Some("floor") => a.intervals = Some(Intervals::Floor),
                Some(list) => match list.split(',').map(str::parse).collect() {
                    Ok(v) => a.intervals = Some(Intervals::Counts(v)),
                    Err(_) => usage("--intervals takes counts such as 2,2,3, or `floor`"),
                },
                None => usage("--intervals takes counts such as 2,2,3, or `floor`"),
            },
            "--only" => match it.next() {
                Some(n) => a.only.push(n),
                None => usage("--only takes an example name"),
            },
            other => usage(&format!("unknown flag `{other}`")),
        }
    }
    a
}

fn usage(msg: &str) -> ! {
    eprintln!(
        "{msg}\nflags: --quiet, --grid, --grid-warm, --lbfgs, --cone, --coefficients, --clear, --working-set, --stall-stop, --lbfgs-first N, --max-iter N, --refine N, --ipopt name=value, --only NAME, --intervals 2,2,3 | floor, --starts N, --jitter X"
    );
    std::process::exit(2)
}

/// The output name and the problem for the mode `args` asks for (`--grid`: Grid with
/// order + 1 samples, named `<name>_grid`).
pub fn mode(mut p: Problem, name: &str, args: &Args) -> (Problem, String) {
    let mut name = name.to_string();
    match &args.intervals {
        Some(Intervals::Counts(v)) if v.len() == p.phases.len() => {
            for (ph, &n) in p.phases.iter_mut().zip(v) {
                ph.intervals = Some(n);
            }
        }
        Some(Intervals::Counts(v)) => usage(&format!(
            "{name} has {} phases, --intervals gives {}",
            p.phases.len(),
            v.len()
        )),
        Some(Intervals::Floor) => {
            for ph in &mut p.phases {
                ph.intervals = Some(ph.floor_count());
            }
        }
        None => {}
    }
    if args.grid {
        p.options.enclosure = Enclosure::Grid(p.options.order + 1);
        name.push_str("_grid");
    }
    if args.lbfgs {
        p.options.hessian = mcmotion::problem::Hessian::LimitedMemory;
        name.push_str("_lbfgs");
    }
    if args.cone {
        p.options.friction = mcmotion::problem::Friction::Cone;
        name.push_str("_cone");
    }
    if args.coefficients {
        p.options.contact_rows = mcmotion::problem::ContactRows::Coefficients;
        name.push_str("_coef");
    }
    if args.working_set {
        p.options.working_set = mcmotion::problem::WorkingSet::On;
        name.push_str("_ws");
    }
    if let Some(n) = args.refine {
        p.options.refine = n;
    }
    (p, name)
}

/// Solver settings from the flags.
pub fn settings(args: &Args) -> SolveSettings {
    let mut solver = default_solver();
    if args.stall_stop {
        solver = with_stall_stop(solver);
    }
    if let Some(n) = args.max_iter {
        solver = solver.max_iter(n);
    }
    for (k, v) in &args.ipopt {
        solver = solver.option(k, mcmotion::solver::OptionValue::parse(v));
    }
    // Ctrl-C stops Ipopt at its next iteration; the last iterate is verified and written.
    match mcmotion::solver::sigint_token() {
        Ok(token) => solver = solver.cancel_on(token),
        Err(e) => eprintln!("warning: {e}; Ctrl-C will kill the solve"),
    }
    SolveSettings {
        solver,
        progress: !args.quiet,
    }
}

/// Checks that `out/<name>/` can be written, solves with progress lines (unless `--quiet`),
/// prints the result table, writes `out/<name>/`, and returns the solution with its sampled
/// record.
pub fn run(p: &Problem, name: &str, args: &Args) -> (Solution, MotionRecord) {
    let out = match OutputDir::prepare(root().join("out").join(name)) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("{name}: {e}");
            std::process::exit(3);
        }
    };
    let settings = settings(args);
    let mut p = p.clone();
    let mut first_stage = None;
    if let Some(n) = args.lbfgs_first {
        let mut first = p.clone();
        first.options.hessian = mcmotion::problem::Hessian::LimitedMemory;
        let s1 = SolveSettings {
            solver: settings.solver.clone().max_iter(n),
            progress: settings.progress,
        };
        match solve(&first, &s1) {
            Ok(s) => {
                println!(
                    "{name}: limited-memory stage {:?} after {} iterations, {:.1} s, objective {:.6}",
                    s.status, s.iterations, s.solve_time, s.objective
                );
                if s.interrupted {
                    first_stage = Some(s);
                } else {
                    p.initial = mcmotion::problem::InitialGuess::Warm(s.x);
                }
            }
            Err(e) => {
                eprintln!("{name}: {e}");
                std::process::exit(2);
            }
        }
    }
    let mut settings = settings;
    if args.grid_warm {
        let mut first = p.clone();
        first.options.enclosure = Enclosure::Bernstein;
        match solve(&first, &settings) {
            Ok(s) => {
                println!(
                    "{name}: Bernstein stage {:?} after {} iterations, {:.1} s, objective {:.6}, verifier worst {:.3e}",
                    s.status, s.iterations, s.solve_time, s.objective, s.report.worst()
                );
                println!("\n{}", s.table(&format!("{name} (Bernstein stage)")));
                // A refined stage's point is on its refined intervals.
                for (phase, &n) in p.phases.iter_mut().zip(&s.transcription.layout.spans) {
                    phase.intervals = Some(n);
                }
                p.initial = mcmotion::problem::InitialGuess::Warm(s.x);
                settings.solver = settings.solver.clone().with_defaults(&STAY_AT_START);
            }
            Err(e) => {
                eprintln!("{name}: {e}");
                std::process::exit(2);
            }
        }
    }
    // Ctrl-C in the first stage keeps its iterate as the result.
    let sol = match first_stage.map_or_else(|| solve(&p, &settings), Ok) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{name}: {e}");
            std::process::exit(2);
        }
    };
    println!("\n{}", sol.table(name));
    let written = match out.write(&sol) {
        Ok(w) => w,
        Err(e) => {
            eprintln!("{name}: {e}");
            std::process::exit(3);
        }
    };
    for w in &written.warnings {
        eprintln!("{name}: {w}");
    }
    println!(
        "results written to {} (motion.json, trajectory.csv, *.svg, viewer.html)",
        display(out.path())
    );
    (sol, written.record)
}

/// Smallest and largest D2 F_z over the record's samples, in percent of the weight m g.
pub fn fz_range_percent(rec: &MotionRecord, model: &Model) -> (f64, f64) {
    let w = model.total_mass() * model.gravity.norm();
    rec.samples
        .iter()
        .filter_map(|s| s.d2.map(|d| 100.0 * d[5] / w))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        })
}

fn display(p: &Path) -> String {
    p.canonicalize()
        .unwrap_or_else(|_| p.to_path_buf())
        .display()
        .to_string()
}
