//! A whole results folder in one call: `motion.json`, `trajectory.csv`, the four plots and
//! `viewer.html`, written into a hidden sibling folder and then swapped in, so a reader sees
//! the previous run or the new one, never a mix.

use super::{write_results, MotionRecord};
use crate::problem::{ProblemError, Resolved, ResolvedQuantity};
use crate::report::{self, mesh_search::MeshSearch};
use crate::solve::Solution;
use mcmotion_report::atomic::{io_error, sweep_stale, temp_name, TempGuard};
use std::path::{Path, PathBuf};

/// The bounds on the base wrench's vertical force F_z (D2 component 5) of a resolved
/// problem, intersected over every such constraint (drawn on the F_z plot); `None` when it
/// has none.
pub fn fz_bounds(resolved: &Resolved) -> Option<(f64, f64)> {
    resolved
        .bounds
        .iter()
        .filter(|b| b.quantity == ResolvedQuantity::BaseWrench(5))
        .map(|b| (b.lower, b.upper))
        .reduce(|a, b| (a.0.max(b.0), a.1.min(b.1)))
}

/// A results folder checked writable before the solve (see [`OutputDir::prepare`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutputDir {
    path: PathBuf,
}

/// What [`OutputDir::write_with`] writes besides the fixed set of files.
#[derive(Clone, Debug)]
pub struct ResultsOptions {
    /// Sampling step of `motion.json`, `trajectory.csv`, the plots and the viewer (s).
    pub dt: f64,
    /// Where the viewer looks for mesh files.
    pub meshes: MeshSearch,
}

impl Default for ResultsOptions {
    /// 0.01 s samples, meshes searched through `ROS_PACKAGE_PATH` and the URDF's folders.
    fn default() -> Self {
        ResultsOptions {
            dt: 0.01,
            meshes: MeshSearch::from_env(),
        }
    }
}

/// A written results folder.
#[derive(Clone, Debug)]
pub struct Results {
    /// The folder.
    pub dir: PathBuf,
    /// The sampled motion (as in `motion.json`).
    pub record: MotionRecord,
    /// Every file written, inside `dir`.
    pub files: Vec<PathBuf>,
    /// Meshes the viewer skipped, and why.
    pub warnings: Vec<String>,
}

impl OutputDir {
    /// Creates the folder `path` (and its parents) and checks that a results folder can be
    /// swapped in there, by creating and removing a probe next to it. Call it before solving:
    /// an unwritable place is then found in milliseconds rather than after the solve.
    pub fn prepare(path: impl Into<PathBuf>) -> Result<OutputDir, ProblemError> {
        let path: PathBuf = path.into();
        let (parent, name) = split(&path)?;
        std::fs::create_dir_all(&path).map_err(|e| io_error(&path, e))?;
        if !path.is_dir() {
            return Err(io_error(&path, "not a folder").into());
        }
        let probe = TempGuard::new(parent.join(temp_name(&name)));
        std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(probe.path())
            .map_err(|e| io_error(probe.path(), e))?;
        drop(probe);
        Ok(OutputDir { path })
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes the results of `sol` with the default options (see [`ResultsOptions`]).
    pub fn write(&self, sol: &Solution) -> Result<Results, ProblemError> {
        self.write_with(sol, &ResultsOptions::default())
    }

    /// Writes `motion.json`, `trajectory.csv`, the four plots and `viewer.html` for `sol`,
    /// replacing the folder as a whole (see [`OutputDir::replace_with`]).
    pub fn write_with(
        &self,
        sol: &Solution,
        options: &ResultsOptions,
    ) -> Result<Results, ProblemError> {
        let r = &sol.transcription.resolved;
        let (record, names, warnings) = self.replace_with(|dir| {
            let rec = write_results(dir, sol, options.dt)?;
            let mut names = vec![dir.join("motion.json"), dir.join("trajectory.csv")];
            names.extend(report::write_plots(dir, &rec, &r.model, fz_bounds(r))?);
            let page = dir.join("viewer.html");
            let warnings = report::write_viewer(&page, &rec, &r.model, &options.meshes)?;
            names.push(page);
            let names = names
                .iter()
                .filter_map(|p| p.file_name().map(PathBuf::from))
                .collect::<Vec<_>>();
            Ok((rec, names, warnings))
        })?;
        Ok(Results {
            dir: self.path.clone(),
            record,
            files: names.iter().map(|n| self.path.join(n)).collect(),
            warnings,
        })
    }

    /// Fills a fresh hidden sibling folder with `fill`, then swaps it in: the old folder is
    /// renamed away, the new one renamed in, the old one removed. If `fill` or a rename
    /// fails, the hidden folder is removed and the old folder stays as it was. Between the
    /// two renames the folder is briefly absent; it never holds files of two runs.
    pub fn replace_with<T>(
        &self,
        fill: impl FnOnce(&Path) -> Result<T, ProblemError>,
    ) -> Result<T, ProblemError> {
        let (parent, name) = split(&self.path)?;
        sweep_stale(&parent);
        let staging = TempGuard::new(parent.join(temp_name(&name)));
        std::fs::create_dir(staging.path()).map_err(|e| io_error(staging.path(), e))?;
        let value = fill(staging.path())?;
        let old = match std::fs::symlink_metadata(&self.path) {
            Ok(_) => {
                let old = parent.join(temp_name(&name));
                std::fs::rename(&self.path, &old).map_err(|e| io_error(&self.path, e))?;
                Some(old)
            }
            Err(_) => None,
        };
        if let Err(e) = std::fs::rename(staging.path(), &self.path) {
            if let Some(old) = &old {
                // Put the previous run back; if even that fails, the sweep finds it later.
                let _ = std::fs::rename(old, &self.path);
            }
            return Err(io_error(&self.path, e).into());
        }
        staging.keep();
        if let Some(old) = old {
            // A leftover (removal refused) carries this pid and is swept once it exits.
            drop(TempGuard::new(old));
        }
        Ok(value)
    }
}

/// The parent folder (`.` for a bare name) and the file name of a results folder.
fn split(path: &Path) -> Result<(PathBuf, String), ProblemError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| io_error(path, "a results folder needs a name (not `/` or `..`)"))?;
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .to_path_buf();
    Ok((parent, name))
}

impl Solution {
    /// Prepares `dir` and writes the results there with the default options: the one-call
    /// form of [`OutputDir::prepare`] then [`OutputDir::write`] (prefer those two when the
    /// folder should be checked before solving).
    pub fn write_to(&self, dir: impl Into<PathBuf>) -> Result<Results, ProblemError> {
        OutputDir::prepare(dir)?.write(self)
    }
}
