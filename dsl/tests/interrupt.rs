//! Ctrl-C and cancels at the level of a motion solve: the last iterate is verified and
//! recorded as interrupted; a real SIGINT cancels, a second one exits at once.

use crate::common;

use mcmotion::solve::{default_solver, solve, SolveSettings};
use mcmotion::solver::{sigint_token, CancelToken, IpoptStatus};

#[test]
fn a_cancelled_solve_returns_its_iterate_verified_and_marked() {
    let token = CancelToken::new();
    token.cancel();
    let settings = SolveSettings {
        solver: default_solver().cancel_on(token),
        progress: false,
    };
    let sol = solve(&common::biped_weight_shift(2), &settings).unwrap();
    assert!(sol.interrupted);
    assert_eq!(sol.status, IpoptStatus::UserRequestedStop);
    assert_eq!(sol.iterations, 0);
    assert!(!sol.succeeded());
    // The verifier ran on the returned point.
    assert!(!sol.report.families.is_empty());
    let rec = mcmotion::output::record(&sol, 0.05).unwrap();
    assert!(rec.interrupted);
    let json = serde_json::to_string(&rec).unwrap();
    assert!(json.contains("\"interrupted\":true"), "{json:.200}");
}

/// Run by [`sigint_twice_cancels_then_exits`] in a child process (it exits the process).
#[test]
#[ignore = "child of sigint_twice_cancels_then_exits"]
fn sigint_child() {
    if std::env::var_os("MCMOTION_SIGINT_CHILD").is_none() {
        return;
    }
    let token = sigint_token().unwrap();
    assert!(!token.is_cancelled());
    // SAFETY: raise only delivers a signal to this thread; the handler is installed.
    unsafe { libc::raise(libc::SIGINT) };
    assert!(token.is_cancelled(), "first SIGINT must only cancel");
    let settings = SolveSettings {
        solver: default_solver().cancel_on(token),
        progress: false,
    };
    let sol = solve(&common::biped_weight_shift(2), &settings).unwrap();
    assert!(sol.interrupted);
    println!("child: interrupted solve returned");
    // SAFETY: as above; the handler exits the process with 130.
    unsafe { libc::raise(libc::SIGINT) };
    println!("child: still alive after the second SIGINT");
}

#[test]
fn sigint_twice_cancels_then_exits() {
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "interrupt::sigint_child",
            "--ignored",
            "--nocapture",
        ])
        .env("MCMOTION_SIGINT_CHILD", "1")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(130),
        "stdout: {stdout}\nstderr: {stderr}"
    );
    assert!(stdout.contains("interrupted solve returned"), "{stdout}");
    assert!(!stdout.contains("still alive"), "{stdout}");
    assert!(
        stderr.contains("stopping at the next iteration"),
        "{stderr}"
    );
}
