//! Where a URDF mesh name (`package://PKG/rest`, `file://...`, a path) is on disk.
//!
//! `package://PKG/rest` is looked up, first found wins, in:
//! 1. each folder `D` of the search path: `D/PKG/rest`, or `D/rest` when `D` is named PKG;
//! 2. the URDF's own folder and each of its ancestors `A`: `A/rest` when `A` is named PKG,
//!    else `A/PKG/rest`.
//!
//! `package:///PKG/rest`, with a third slash, is read as `package://PKG/rest`
//! (example-robot-data's `talos_full_v2.urdf` names its meshes so).
//!
//! `file:///abs` is that path; a relative name (with or without `file://`) is relative to the
//! URDF's folder (the current folder for a model not read from a file).

use std::path::{Path, PathBuf};

/// `PKG` and `rest` of a `package://PKG/rest` name (`package:///PKG/rest` read the same), or
/// `None` for any other name or one without both parts.
pub fn package_parts(filename: &str) -> Option<(&str, &str)> {
    let (pkg, rest) = filename
        .strip_prefix("package://")?
        .trim_start_matches('/')
        .split_once('/')?;
    (!pkg.is_empty() && !rest.is_empty()).then_some((pkg, rest))
}

/// The package folders searched for `package://` names (before the URDF's own folders).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MeshSearch {
    /// Folders holding packages (or being one), in search order.
    pub package_dirs: Vec<PathBuf>,
}

impl MeshSearch {
    /// Searches `package_dirs` (then the URDF's folders); the environment is not read.
    pub fn new(package_dirs: Vec<PathBuf>) -> Self {
        MeshSearch { package_dirs }
    }

    /// Searches the entries of `ROS_PACKAGE_PATH` (then the URDF's folders).
    pub fn from_env() -> Self {
        let dirs = std::env::var_os("ROS_PACKAGE_PATH")
            .map(|v| {
                std::env::split_paths(&v)
                    .filter(|p| !p.as_os_str().is_empty())
                    .collect()
            })
            .unwrap_or_default();
        MeshSearch::new(dirs)
    }

    /// The file `filename` names, for a URDF at `urdf`; the error says where it looked.
    pub fn resolve(&self, filename: &str, urdf: Option<&Path>) -> Result<PathBuf, String> {
        let base = urdf
            .and_then(Path::parent)
            .map(|d| d.canonicalize().unwrap_or_else(|_| d.to_path_buf()))
            .unwrap_or_else(|| PathBuf::from("."));
        if filename.starts_with("package://") {
            let (pkg, rest) = package_parts(filename)
                .ok_or_else(|| format!("`{filename}` names no file inside a package"))?;
            let ancestors = base.ancestors().map(Path::to_path_buf);
            let candidates = self
                .package_dirs
                .iter()
                .cloned()
                .chain(ancestors)
                .flat_map(|d| {
                    if d.file_name().is_some_and(|n| n == pkg) {
                        vec![d.join(rest), d.join(pkg).join(rest)]
                    } else {
                        vec![d.join(pkg).join(rest)]
                    }
                });
            let mut looked = Vec::new();
            for c in candidates {
                if c.is_file() {
                    return Ok(c);
                }
                looked.push(c.display().to_string());
            }
            return Err(format!(
                "`{filename}` not found (looked for {})",
                looked.join(", ")
            ));
        }
        let plain = filename.strip_prefix("file://").unwrap_or(filename);
        let path = Path::new(plain);
        let path = if path.is_absolute() {
            path.to_path_buf()
        } else {
            base.join(path)
        };
        if path.is_file() {
            Ok(path)
        } else {
            Err(format!("`{filename}` not found at {}", path.display()))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_third_slash_after_package_names_the_same_file() {
        let dir = std::env::temp_dir().join(format!("mcmotion_mesh_search_{}", std::process::id()));
        let file = dir.join("pkg/meshes/a.stl");
        std::fs::create_dir_all(file.parent().unwrap()).unwrap();
        std::fs::write(&file, b"solid a\nendsolid a\n").unwrap();
        let search = MeshSearch::new(vec![dir.clone()]);
        let two = search.resolve("package://pkg/meshes/a.stl", None);
        let three = search.resolve("package:///pkg/meshes/a.stl", None);
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!(two, Ok(file.clone()));
        assert_eq!(three, Ok(file));
        assert_eq!(
            package_parts("package:///pkg/meshes/a.stl"),
            Some(("pkg", "meshes/a.stl"))
        );
        assert_eq!(package_parts("file:///pkg/meshes/a.stl"), None);
        for bad in [
            "package://",
            "package:///",
            "package:///pkg",
            "package:///pkg/",
        ] {
            assert_eq!(package_parts(bad), None, "{bad}");
            let e = search.resolve(bad, None).unwrap_err();
            assert!(e.contains("names no file inside a package"), "{bad}: {e}");
        }
    }
}
