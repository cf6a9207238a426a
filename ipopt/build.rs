//! Links Ipopt as reported by pkg-config and tells the FFI which C `Bool` it uses.

use std::path::Path;
use std::process::{exit, Command};

const INSTALL_HINT: &str = "apt-get install pkg-config coinor-libipopt-dev";

/// Runs `pkg-config ARGS ipopt`; stops the build with an install hint on failure.
fn pkg_config(args: &[&str]) -> String {
    let out = Command::new("pkg-config").args(args).arg("ipopt").output();
    match out {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).trim().to_string(),
        Ok(o) => fail(&format!(
            "`pkg-config {} ipopt` failed: {}",
            args.join(" "),
            String::from_utf8_lossy(&o.stderr).trim()
        )),
        Err(e) => fail(&format!("cannot run pkg-config: {e}")),
    }
}

fn fail(why: &str) -> ! {
    eprintln!("error: mcmotion-ipopt needs the Ipopt C library, found through pkg-config.");
    eprintln!("error: {why}");
    eprintln!("error: on Debian/Ubuntu install it with: {INSTALL_HINT}");
    exit(1);
}

/// `(major, minor)` of a version string such as `3.11.9`.
fn major_minor(v: &str) -> (u32, u32) {
    let mut it = v.split('.').map(|p| p.trim().parse::<u32>());
    match (it.next(), it.next()) {
        (Some(Ok(a)), Some(Ok(b))) => (a, b),
        _ => fail(&format!("unrecognised Ipopt version `{v}`")),
    }
}

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-env-changed=PKG_CONFIG_PATH");
    println!("cargo::rerun-if-env-changed=PKG_CONFIG_LIBDIR");
    println!("cargo::rustc-check-cfg=cfg(ipopt_bool_is_c_bool)");
    println!("cargo::rustc-check-cfg=cfg(ipopt_lsl_ma27)");

    let version = pkg_config(&["--modversion"]);
    // Ipopt 3.14 switched the C interface's `Bool` from `int` to C99 `bool`.
    // It also dropped the C linear-solver loader (`LSL_setMA27`) that takes our KKT solver.
    if major_minor(&version) >= (3, 14) {
        println!("cargo::rustc-cfg=ipopt_bool_is_c_bool");
    } else {
        println!("cargo::rustc-cfg=ipopt_lsl_ma27");
    }

    let libs = pkg_config(&["--libs"]);
    let dirs: Vec<&str> = libs
        .split_whitespace()
        .filter_map(|f| f.strip_prefix("-L"))
        .collect();
    // Debian's ipopt.pc lists Ipopt's private dependencies (lapack, blas, ...)
    // whose dev symlinks may be absent; a shared libipopt records them itself.
    let shared = dirs
        .iter()
        .any(|d| Path::new(d).join("libipopt.so").exists());
    for dir in &dirs {
        println!("cargo::rustc-link-search=native={dir}");
    }
    for flag in libs.split_whitespace() {
        if let Some(lib) = flag.strip_prefix("-l") {
            if !shared || lib == "ipopt" {
                println!("cargo::rustc-link-lib={lib}");
            }
        } else if !flag.starts_with("-L") {
            // A library's link arguments reach only its own targets, not the crates that
            // link it (Debian's ipopt.pc has none).
            println!("cargo::warning=ipopt.pc link flag `{flag}` is not passed on");
        }
    }
}
