//! The viewer page, opened in headless Chromium, renders frames of the motion: the page's
//! own status element (read from the dumped DOM) counts the frames it drew and the samples
//! it knows, and a screenshot of it is a real picture.
//!
//! The mesh robot (`dsl/tests/data/mesh_robot/`) is drawn from its STL and OBJ meshes, the
//! Collada robot (`dsl/tests/data/collada_robot/`) from its `.dae` ones: the page reports the
//! mesh faces it drew.
//!
//! Needs Chromium (`chromium`, or `chromium-browser` / `google-chrome` on PATH, or the path
//! in `CHROMIUM`): when it is missing the test fails under `CI=true` and is skipped (with a
//! notice) otherwise. `MCMOTION_REPORT_DIR` keeps the page and screenshot there.

use crate::common;

use mcmotion::output::{record, MotionRecord};
use mcmotion::problem::{Duration, Phase};
use mcmotion::report::viewer::{visual_shapes, write_viewer};
use mcmotion::report::MeshSearch;
use mcmotion::solve::{default_solver, solve, SolveSettings};
use mcmotion_core::Model;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration as Wall, Instant};

/// The weight shift followed by a phase on the left foot only; 15 Ipopt iterations at
/// most (a valid motion, not an optimal one).
fn motion() -> (MotionRecord, Model) {
    let mut p = common::biped_weight_shift(3);
    p.phase(Phase::new("stand_left", Duration::Fixed(0.4), 2, &["left"]));
    let settings = SolveSettings {
        solver: default_solver().max_iter(15),
        progress: false,
    };
    let sol = solve(&p, &settings).expect("solve runs");
    (record(&sol, 0.02).expect("record"), (*p.model).clone())
}

fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    for dir in std::env::split_paths(&path) {
        for name in ["chromium", "chromium-browser", "google-chrome"] {
            let p = dir.join(name);
            if p.is_file() {
                return Some(p);
            }
        }
    }
    None
}

/// Runs Chromium headless on `page` with `extra` arguments and a fresh profile; returns
/// its standard output. Killed after 120 s.
fn run_chromium(exe: &Path, page: &Path, profile: &Path, extra: &[String]) -> String {
    let _ = std::fs::remove_dir_all(profile);
    std::fs::create_dir_all(profile).unwrap();
    let mut args: Vec<String> = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--window-size=800,600",
        "--virtual-time-budget=1700",
    ]
    .map(String::from)
    .to_vec();
    args.push(format!("--user-data-dir={}", profile.display()));
    args.extend_from_slice(extra);
    args.push(format!("file://{}", page.display()));
    let out_path = profile.with_extension("stdout");
    let out = std::fs::File::create(&out_path).unwrap();
    let mut child = Command::new(exe)
        .args(&args)
        .stdin(Stdio::null())
        .stdout(out)
        .stderr(Stdio::null())
        .spawn()
        .expect("chromium starts");
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.success(), "chromium failed: {status} ({args:?})");
            break;
        }
        if start.elapsed() > Wall::from_secs(120) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium took more than 120 s ({args:?})");
        }
        std::thread::sleep(Wall::from_millis(100));
    }
    std::fs::read_to_string(&out_path).unwrap()
}

/// The attributes of the `<div id="status" ...>` element of a dumped DOM.
fn status_attributes(dom: &str) -> Vec<(String, String)> {
    let start = dom
        .find("id=\"status\"")
        .expect("status element in the DOM");
    let open = dom[..start].rfind('<').unwrap();
    let end = open + dom[open..].find('>').unwrap();
    let tag = &dom[open..end];
    let mut out = Vec::new();
    let mut rest = tag;
    while let Some(eq) = rest.find("=\"") {
        let name = rest[..eq]
            .rsplit(char::is_whitespace)
            .next()
            .unwrap()
            .to_string();
        let after = &rest[eq + 2..];
        let close = after.find('"').unwrap();
        out.push((name, after[..close].to_string()));
        rest = &after[close + 1..];
    }
    out
}

fn attr<'a>(attrs: &'a [(String, String)], name: &str) -> Option<&'a str> {
    attrs
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, v)| v.as_str())
}

/// Chromium, or `None` (with a notice) when it is missing outside CI.
fn chromium_or_skip() -> Option<PathBuf> {
    let exe = chromium();
    if exe.is_none() {
        if std::env::var("CI").as_deref() == Ok("true") {
            panic!("chromium is not installed (apt-get install -y chromium)");
        }
        eprintln!("NOTICE: chromium not found; skipping the viewer rendering check");
    }
    exe
}

/// The status attributes of `page` after Chromium ran it, checked free of script errors.
fn rendered_status(exe: &Path, page: &Path, dir: &Path) -> Vec<(String, String)> {
    let dom = run_chromium(
        exe,
        page,
        &dir.join("profile-dom"),
        &["--dump-dom".to_string()],
    );
    let attrs = status_attributes(&dom);
    assert_eq!(attr(&attrs, "data-error"), None, "script error: {attrs:?}");
    attrs
}

fn num_attr(attrs: &[(String, String)], name: &str) -> usize {
    attr(attrs, name)
        .unwrap_or_else(|| panic!("status lacks {name}: {attrs:?}"))
        .parse()
        .unwrap()
}

fn scratch(tag: &str) -> (PathBuf, bool) {
    match std::env::var_os("MCMOTION_REPORT_DIR") {
        Some(d) => (PathBuf::from(d).join(tag), true),
        None => (
            std::env::temp_dir().join(format!("mcmotion_report_{tag}_{}", std::process::id())),
            false,
        ),
    }
}

#[test]
fn viewer_draws_the_mesh_robot_in_chromium() {
    let model = common::mesh_robot();
    let rec = common::swing_record(&model, 41);
    let (dir, keep) = scratch("mesh_viewer");
    let page = dir.join("viewer.html");
    let search = MeshSearch::new(vec![common::mesh_robot_dir().join("share")]);
    let warnings = write_viewer(&page, &rec, &model, &search).expect("viewer written");
    assert_eq!(
        warnings.len(),
        1,
        "only the ghost mesh is missing: {warnings:?}"
    );
    let Some(exe) = chromium_or_skip() else {
        return;
    };
    let attrs = rendered_status(&exe, &page.canonicalize().unwrap(), &dir);
    // Box 12 + cylinder 96 + cylinder 64 + OBJ box 12, none culled.
    assert_eq!(num_attr(&attrs, "data-mesh-faces"), 184, "{attrs:?}");
    assert!(num_attr(&attrs, "data-frames-rendered") > 1, "{attrs:?}");
    assert_eq!(num_attr(&attrs, "data-samples"), 41, "{attrs:?}");
    if !keep {
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn viewer_draws_the_collada_robot_in_chromium() {
    let model = common::collada_robot();
    let rec = common::swing_record(&model, 21);
    let (dir, keep) = scratch("collada_viewer");
    let page = dir.join("viewer.html");
    let warnings =
        write_viewer(&page, &rec, &model, &MeshSearch::new(vec![])).expect("viewer written");
    assert!(warnings.is_empty(), "{warnings:?}");
    let Some(exe) = chromium_or_skip() else {
        return;
    };
    let attrs = rendered_status(&exe, &page.canonicalize().unwrap(), &dir);
    // Cube 12 + pyramid 6 + pyramid 6, none culled.
    assert_eq!(num_attr(&attrs, "data-mesh-faces"), 24, "{attrs:?}");
    assert!(num_attr(&attrs, "data-frames-rendered") > 1, "{attrs:?}");
    if !keep {
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn viewer_renders_the_motion_in_chromium() {
    let (rec, model) = motion();
    let keep = std::env::var_os("MCMOTION_REPORT_DIR").map(PathBuf::from);
    let dir = keep.clone().unwrap_or_else(|| {
        std::env::temp_dir().join(format!("mcmotion_report_viewer_{}", std::process::id()))
    });
    let page = dir.join("viewer.html");
    let warnings =
        write_viewer(&page, &rec, &model, &MeshSearch::new(Vec::new())).expect("viewer written");
    assert!(warnings.is_empty(), "{warnings:?}");
    let html = std::fs::read_to_string(&page).unwrap();
    // Self-contained: no external resource.
    for bad in ["<script src", "<link", "http://", "https://", "@import"] {
        assert!(
            !html.contains(bad),
            "viewer.html refers to an outside resource ({bad})"
        );
    }
    // Every link of the biped has a box visual.
    let links = model.frames.iter().filter(|f| f.is_link).count();
    assert_eq!(visual_shapes(&model).len(), links);

    let Some(exe) = chromium_or_skip() else {
        return;
    };
    let page = page.canonicalize().unwrap();

    let attrs = rendered_status(&exe, &page, &dir);
    let num = |name: &str| num_attr(&attrs, name);
    assert_eq!(num("data-mesh-faces"), 0, "the biped has no meshes");
    assert_eq!(num("data-samples"), rec.samples.len(), "{attrs:?}");
    assert!(num("data-frames-rendered") > 1, "{attrs:?}");
    assert!(
        num("data-samples-shown") > 1,
        "played more than one sample: {attrs:?}"
    );
    assert!(num("data-sample") < rec.samples.len(), "{attrs:?}");

    let shot = dir.join("viewer.png");
    let _ = std::fs::remove_file(&shot);
    run_chromium(
        &exe,
        &page,
        &dir.join("profile-shot"),
        &[format!("--screenshot={}", shot.display())],
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&shot).expect("screenshot written"),
    ));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG decodes");
    assert_eq!((info.width, info.height), (800, 600));
    let channels = info.color_type.samples();
    let pixels: Vec<&[u8]> = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|p| &p[..3])
        .collect();
    let mut colours: Vec<&[u8]> = pixels.clone();
    colours.sort();
    colours.dedup();
    assert!(colours.len() > 50, "only {} colours", colours.len());
    // The robot's default body colours are bluish/brownish/greenish, far from the grey
    // background: a good share of the picture must be strongly coloured.
    let coloured = pixels
        .iter()
        .filter(|p| {
            let (mx, mn) = (p.iter().max().unwrap(), p.iter().min().unwrap());
            mx - mn > 40
        })
        .count();
    assert!(
        coloured > pixels.len() / 100,
        "only {coloured} coloured pixels: no robot drawn?"
    );
    if keep.is_none() {
        let _ = std::fs::remove_dir_all(&dir);
    }
}
