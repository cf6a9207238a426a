//! A motion program's `main` in two calls: [`Flags::from_env`] reads the flags every motion
//! program takes (quiet, the solve modes, Ipopt's iteration limit and options, interval
//! counts, the results folder), and [`run`] solves, prints the result table and writes the
//! results folder. The examples use it; so can a user's own binary:
//!
//! ```no_run
//! # fn spec() -> mcmotion::problem::Problem { unimplemented!() }
//! let flags = mcmotion::cli::Flags::from_env(&[]);
//! let (problem, name) = flags.apply(spec(), "my_motion").unwrap_or_else(|e| e.exit());
//! let run = mcmotion::cli::run(&problem, &name, &flags).unwrap_or_else(|e| {
//!     eprintln!("{name}: {e}");
//!     std::process::exit(2)
//! });
//! println!("objective {}", run.solution.objective);
//! ```

use crate::enclosure::Enclosure;
use crate::output::{MotionRecord, OutputDir};
use crate::problem::{
    ContactRows, Friction, Hessian, InitialGuess, Problem, ProblemError, WorkingSet,
};
use crate::solve::{
    default_solver, solve, with_stall_stop, Solution, SolveSettings, STAY_AT_START,
};
use crate::solver::OptionValue;
use std::path::PathBuf;
use std::str::FromStr;

/// What every flag does, for the usage message.
pub const USAGE: &str = "\
  --quiet             no progress line per iteration
  --grid              Grid mode (order + 1 samples per interval), into <name>_grid
  --lbfgs             Ipopt's limited-memory Hessian, into <name>_lbfgs
  --double-hessian    the exact Hessian swept in double precision, into <name>_double
  --cone              the quadratic friction cone, into <name>_cone
  --coefficients      the paper's Taylor-coefficient contact rows, into <name>_coef
  --working-set       the working-set solve, into <name>_ws
  --force-jumps       one force distribution per phase (forces jump where the stance
                      changes; `Options::force_continuity` off), into <name>_jumps
  --stall-stop        accept a feasible point whose objective stopped moving
  --keep-start        start Ipopt from the guess as given (no projection onto the contacts)
  --max-iter N        Ipopt's iteration limit (default 500)
  --refine N          at most N refinement rounds (0: none)
  --drift M           the contact points' drift tolerance, in m (default 3e-4)
  --ipopt NAME=VALUE  any Ipopt option (repeatable)
  --intervals A,B,..  each phase's interval count (`floor`: the duration floor)
  --only NAME         in a program of several motions, solve NAME (repeatable)
  --out DIR           results under DIR/<name>/ (default out)
  --grid-warm         --grid, started from the Bernstein solve's optimum (solved first)
  --lbfgs-first N     N limited-memory iterations, then the exact Hessian from there";

/// A flag that could not be read.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct FlagError(pub String);

impl FlagError {
    /// Prints the error and the usage, and exits with status 2.
    pub fn exit(&self) -> ! {
        eprintln!("{self}\nflags:\n{USAGE}");
        std::process::exit(2)
    }
}

/// Interval counts given on the command line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Intervals {
    /// One count per phase.
    Counts(Vec<usize>),
    /// `Phase::floor_count` of each phase.
    Floor,
}

/// The flags of a motion program (see [`USAGE`]), and the program's own extra ones.
#[derive(Clone, Debug, PartialEq)]
pub struct Flags {
    /// No progress line per iteration.
    pub quiet: bool,
    /// Grid mode with order + 1 samples per interval.
    pub grid: bool,
    /// Limited-memory Hessian.
    pub lbfgs: bool,
    /// `--double-hessian`: `Hessian::Exact` (double-precision sweeps).
    pub double_hessian: bool,
    /// Quadratic friction cone.
    pub cone: bool,
    /// Taylor-coefficient contact rows.
    pub coefficients: bool,
    /// Working-set solve.
    pub working_set: bool,
    /// Stall-based acceptable stop ([`with_stall_stop`]).
    pub stall_stop: bool,
    /// `Options::force_continuity` off.
    pub force_jumps: bool,
    /// `Options::project_start` off.
    pub keep_start: bool,
    /// Ipopt's iteration limit.
    pub max_iter: Option<i32>,
    /// Refinement rounds (`Options::refine`).
    pub refine: Option<usize>,
    /// Contact drift tolerance (`Options::drift`, m).
    pub drift: Option<f64>,
    /// Ipopt options, name and value as given.
    pub ipopt: Vec<(String, String)>,
    /// Interval counts.
    pub intervals: Option<Intervals>,
    /// The motions a program of several solves (all when empty).
    pub only: Vec<String>,
    /// Folder of the results folders.
    pub out: PathBuf,
    /// Grid mode started from the Bernstein optimum (implies `grid`).
    pub grid_warm: bool,
    /// Limited-memory iterations before the exact Hessian takes over.
    pub lbfgs_first: Option<i32>,
    /// The program's own flags that were given, with their values.
    extra: Vec<(String, Option<String>)>,
}

impl Default for Flags {
    fn default() -> Self {
        Flags {
            quiet: false,
            grid: false,
            lbfgs: false,
            double_hessian: false,
            cone: false,
            coefficients: false,
            working_set: false,
            stall_stop: false,
            force_jumps: false,
            keep_start: false,
            max_iter: None,
            drift: None,
            refine: None,
            ipopt: vec![],
            intervals: None,
            only: vec![],
            out: PathBuf::from("out"),
            grid_warm: false,
            lbfgs_first: None,
            extra: vec![],
        }
    }
}

/// A program's own flag: its name and whether a value follows it.
pub type Extra<'a> = (&'a str, bool);

fn number<T: FromStr>(flag: &str, v: Option<String>, what: &str) -> Result<T, FlagError> {
    v.as_deref()
        .and_then(|v| v.parse().ok())
        .ok_or_else(|| FlagError(format!("{flag} takes {what}")))
}

impl Flags {
    /// Reads `args` (without the program name). Flags in `extra` are the program's own
    /// (see [`Flags::has`], [`Flags::value`]); any other unknown flag is an error.
    pub fn parse<I: IntoIterator<Item = String>>(
        args: I,
        extra: &[Extra],
    ) -> Result<Flags, FlagError> {
        let mut f = Flags::default();
        let mut it = args.into_iter();
        while let Some(flag) = it.next() {
            match flag.as_str() {
                "--quiet" => f.quiet = true,
                "--grid" => f.grid = true,
                "--grid-warm" => (f.grid, f.grid_warm) = (true, true),
                "--lbfgs-first" => {
                    f.lbfgs_first = Some(number(&flag, it.next(), "a whole number")?)
                }
                "--lbfgs" => f.lbfgs = true,
                "--double-hessian" => f.double_hessian = true,
                "--cone" => f.cone = true,
                "--coefficients" => f.coefficients = true,
                "--working-set" => f.working_set = true,
                "--stall-stop" => f.stall_stop = true,
                "--force-jumps" => f.force_jumps = true,
                "--keep-start" => f.keep_start = true,
                "--max-iter" => f.max_iter = Some(number(&flag, it.next(), "a whole number")?),
                "--refine" => f.refine = Some(number(&flag, it.next(), "a whole number")?),
                "--drift" => f.drift = Some(number(&flag, it.next(), "a length in m")?),
                "--ipopt" => match it.next().as_deref().and_then(|v| v.split_once('=')) {
                    Some((k, v)) => f.ipopt.push((k.to_string(), v.to_string())),
                    None => return Err(FlagError("--ipopt takes NAME=VALUE".into())),
                },
                "--intervals" => f.intervals = Some(intervals(it.next())?),
                "--only" => match it.next() {
                    Some(n) => f.only.push(n),
                    None => return Err(FlagError("--only takes a motion's name".into())),
                },
                "--out" => match it.next() {
                    Some(d) => f.out = PathBuf::from(d),
                    None => return Err(FlagError("--out takes a folder".into())),
                },
                other => match extra.iter().find(|(name, _)| *name == other) {
                    Some((name, false)) => f.extra.push((name.to_string(), None)),
                    Some((name, true)) => match it.next() {
                        Some(v) => f.extra.push((name.to_string(), Some(v))),
                        None => return Err(FlagError(format!("{name} takes a value"))),
                    },
                    None => return Err(FlagError(format!("unknown flag `{other}`"))),
                },
            }
        }
        Ok(f)
    }

    /// The process's flags; on a flag that cannot be read, prints it with the usage and
    /// exits with status 2.
    pub fn from_env(extra: &[Extra]) -> Flags {
        Flags::parse(std::env::args().skip(1), extra).unwrap_or_else(|e| e.exit())
    }

    /// Whether the program's own flag `name` was given.
    pub fn has(&self, name: &str) -> bool {
        self.extra.iter().any(|(n, _)| n == name)
    }

    /// The value of the program's own flag `name` (its last), parsed.
    pub fn value<T: FromStr>(&self, name: &str) -> Result<Option<T>, FlagError> {
        match self.extra.iter().rev().find(|(n, _)| n == name) {
            Some((_, v)) => number(name, v.clone(), "a value of its kind").map(Some),
            None => Ok(None),
        }
    }

    /// Whether a program of several motions solves `name`: all when no `--only` is given.
    pub fn wanted(&self, name: &str) -> bool {
        self.only.is_empty() || self.only.iter().any(|o| o == name)
    }

    /// `p` as the flags ask (interval counts, mode, refinement, start, Ipopt options over the
    /// spec's) and the name of its
    /// results folder (`name` with a suffix per mode, `_grid`, `_lbfgs`, ...).
    pub fn apply(&self, mut p: Problem, name: &str) -> Result<(Problem, String), FlagError> {
        let mut name = name.to_string();
        match &self.intervals {
            Some(Intervals::Counts(v)) if v.len() != p.phases.len() => {
                return Err(FlagError(format!(
                    "{name} has {} phases, --intervals gives {}",
                    p.phases.len(),
                    v.len()
                )))
            }
            Some(Intervals::Counts(v)) => {
                for (ph, &n) in p.phases.iter_mut().zip(v) {
                    ph.intervals = Some(n);
                }
            }
            Some(Intervals::Floor) => {
                for ph in &mut p.phases {
                    ph.intervals = Some(ph.floor_count());
                }
            }
            None => {}
        }
        let o = &mut p.options;
        for (on, suffix) in [
            (self.grid, "_grid"),
            (self.lbfgs, "_lbfgs"),
            (self.double_hessian, "_double"),
            (self.cone, "_cone"),
            (self.coefficients, "_coef"),
            (self.working_set, "_ws"),
            (self.force_jumps, "_jumps"),
        ] {
            if on {
                name.push_str(suffix);
            }
        }
        if self.grid {
            o.enclosure = Enclosure::Grid(o.order + 1);
        }
        if self.double_hessian {
            o.hessian = Hessian::Exact;
        }
        if self.lbfgs {
            o.hessian = Hessian::LimitedMemory;
        }
        if self.cone {
            o.friction = Friction::Cone;
        }
        if self.coefficients {
            o.contact_rows = ContactRows::Coefficients;
        }
        if self.working_set {
            o.working_set = WorkingSet::On;
        }
        if let Some(n) = self.refine {
            o.refine = n;
        }
        if let Some(d) = self.drift {
            o.drift = d;
        }
        o.project_start &= !self.keep_start;
        o.force_continuity &= !self.force_jumps;
        // After the spec's own: the command line wins.
        o.solver.extend(self.ipopt_options());
        Ok((p, name))
    }

    /// The Ipopt options the flags state (`--max-iter`, then each `--ipopt`), in order: set
    /// over the problem's own (`Options::solver`), so that the command line wins over the
    /// spec's `solver { .. }`.
    pub fn ipopt_options(&self) -> Vec<(String, OptionValue)> {
        let max_iter = (self.max_iter).map(|n| ("max_iter".to_string(), OptionValue::Int(n)));
        max_iter
            .into_iter()
            .chain(
                self.ipopt
                    .iter()
                    .map(|(k, v)| (k.clone(), OptionValue::parse(v))),
            )
            .collect()
    }

    /// Solver settings: [`default_solver`] with the flags' stop rule, iteration limit and
    /// Ipopt options, stopped at its next iteration by Ctrl-C (the last iterate is then
    /// verified and written).
    pub fn settings(&self) -> SolveSettings {
        let mut solver = default_solver();
        if self.stall_stop {
            solver = with_stall_stop(solver);
        }
        for (k, v) in self.ipopt_options() {
            solver = solver.option(&k, v);
        }
        match crate::solver::sigint_token() {
            Ok(token) => solver = solver.cancel_on(token),
            Err(e) => eprintln!("warning: {e}; Ctrl-C will kill the solve"),
        }
        SolveSettings {
            solver,
            progress: !self.quiet,
        }
    }
}

fn intervals(v: Option<String>) -> Result<Intervals, FlagError> {
    let bad = || FlagError("--intervals takes counts such as 2,2,3, or `floor`".into());
    match v.as_deref() {
        Some("floor") => Ok(Intervals::Floor),
        Some(list) => list
            .split(',')
            .map(str::parse)
            .collect::<Result<_, _>>()
            .map(Intervals::Counts)
            .map_err(|_| bad()),
        None => Err(bad()),
    }
}

/// A solved and written motion.
#[derive(Debug)]
pub struct Run {
    /// The solution.
    pub solution: Solution,
    /// Its sampled record, as written to `motion.json`.
    pub record: MotionRecord,
    /// The results folder.
    pub dir: PathBuf,
}

/// Solves `p` with `flags`' settings, prints the result table, and writes the results folder
/// `flags.out/<name>/` (motion.json, trajectory.csv, plots, viewer.html). The folder is
/// checked to be writable before the solve, so a long solve does not end in an unwritable
/// folder.
pub fn run(p: &Problem, name: &str, flags: &Flags) -> Result<Run, ProblemError> {
    let out = OutputDir::prepare(flags.out.join(name))?;
    let solution = solve_staged(p, name, flags)?;
    println!("\n{}", solution.table(name));
    let written = out.write(&solution)?;
    for w in &written.warnings {
        eprintln!("{name}: {w}");
    }
    let dir = out
        .path()
        .canonicalize()
        .unwrap_or(out.path().to_path_buf());
    println!(
        "results written to {} (motion.json, trajectory.csv, *.svg, viewer.html)",
        dir.display()
    );
    Ok(Run {
        solution,
        record: written.record,
        dir,
    })
}

/// The solve, after the first stages the flags ask for (`--lbfgs-first`, `--grid-warm`),
/// each started where the one before ended; an interrupted (Ctrl-C) first stage is the
/// result.
fn solve_staged(p: &Problem, name: &str, flags: &Flags) -> Result<Solution, ProblemError> {
    let mut settings = flags.settings();
    let mut p = p.clone();
    if let Some(n) = flags.lbfgs_first {
        let mut first = p.clone();
        first.options.hessian = Hessian::LimitedMemory;
        // Over the flags' own `max_iter` (`Options::solver` wins over the settings).
        (first.options.solver).push(("max_iter".to_string(), OptionValue::Int(n)));
        let s = solve(&first, &settings)?;
        println!(
            "{name}: limited-memory stage {:?} after {} iterations, {:.1} s, objective {:.6}",
            s.status, s.iterations, s.solve_time, s.objective
        );
        if s.interrupted {
            return Ok(s);
        }
        p.initial = InitialGuess::Warm(s.x);
    }
    if flags.grid_warm {
        let mut first = p.clone();
        first.options.enclosure = Enclosure::Bernstein;
        let s = solve(&first, &settings)?;
        println!(
            "{name}: Bernstein stage {:?} after {} iterations, {:.1} s, objective {:.6}, verifier worst {:.3e}",
            s.status, s.iterations, s.solve_time, s.objective, s.report.worst()
        );
        println!("\n{}", s.table(&format!("{name} (Bernstein stage)")));
        // A refined stage's point is on its refined intervals.
        for (phase, &n) in p.phases.iter_mut().zip(&s.transcription.layout.spans) {
            phase.intervals = Some(n);
        }
        p.initial = InitialGuess::Warm(s.x);
        settings.solver = settings.solver.clone().with_defaults(&STAY_AT_START);
    }
    solve(&p, &settings)
}
