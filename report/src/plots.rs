//! SVG plots of a solved motion: contact normal forces, the base wrench's vertical force,
//! joint torques against their limits and friction-cone usage, each over time with the
//! phase boundaries marked.
//!
//! Text is emitted as SVG `<text>` elements (`font-family="sans-serif"`), so no font is
//! read from the system when plotting.

use crate::atomic::write_atomic;
use crate::error::ReportError;
use crate::record::Motion;
use mcmotion_core::Model;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// File name of the contact normal force plot.
pub const CONTACT_FORCES: &str = "contact_forces.svg";
/// File name of the base wrench F_z plot.
pub const BASE_WRENCH_FZ: &str = "base_wrench_fz.svg";
/// File name of the joint torque plot.
pub const TORQUES: &str = "torques.svg";
/// File name of the friction-cone usage plot.
pub const FRICTION: &str = "friction.svg";

/// Title of the contact normal force plot.
pub const CONTACT_FORCES_TITLE: &str = "Contact normal forces";
/// Title of the base wrench F_z plot.
pub const BASE_WRENCH_FZ_TITLE: &str = "Base wrench D2: vertical force Fz";
/// Title of the joint torque plot.
pub const TORQUES_TITLE: &str = "Joint torques / effort limit";
/// Title of the friction-cone usage plot.
pub const FRICTION_TITLE: &str = "Friction cone usage |Ft| / (mu Fz)";

/// Colour of the data curve in every panel of the torque plot (one curve per joint).
pub const TORQUE_SERIES_COLOUR: RGBColor = RGBColor(0x1f, 0x77, 0xb4);

const PALETTE: [RGBColor; 10] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x7f, 0x7f, 0x7f),
    RGBColor(0xbc, 0xbd, 0x22),
    RGBColor(0x17, 0xbe, 0xcf),
];
const LIMIT: RGBColor = RGBColor(0xd6, 0x27, 0x28);
const PHASE: RGBColor = RGBColor(0x99, 0x99, 0x99);
const REFERENCE: RGBColor = RGBColor(0x33, 0x33, 0x33);

fn plot_err(what: &str) -> impl Fn(String) -> ReportError + '_ {
    move |reason| ReportError::Io {
        path: what.to_string(),
        reason: format!("plotting failed: {reason}"),
    }
}

/// A curve, possibly broken into several runs (where it is undefined in between).
struct Series {
    name: String,
    runs: Vec<Vec<(f64, f64)>>,
    colour: RGBColor,
}

/// A horizontal reference line.
struct Reference {
    value: f64,
    label: String,
    colour: RGBColor,
}

/// Splits `(t, Option<v>)` into runs of defined values.
fn runs(points: impl IntoIterator<Item = (f64, Option<f64>)>) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur = Vec::new();
    for (t, v) in points {
        match v.filter(|v| v.is_finite()) {
            Some(v) => cur.push((t, v)),
            None if !cur.is_empty() => out.push(std::mem::take(&mut cur)),
            None => {}
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

fn t_range(rec: &dyn Motion) -> (f64, f64) {
    let end = rec.samples().last().map(|s| s.t).unwrap_or(0.0);
    let end = rec
        .phases()
        .last()
        .map(|p| p.start + p.duration)
        .unwrap_or(end)
        .max(end);
    (0.0, if end > 0.0 { end } else { 1.0 })
}

/// `[lo, hi]` covering every value, padded by 5 % (and never empty).
fn y_range(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 1e-9 {
        0.05 * span
    } else {
        0.5 * hi.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

/// One time plot: curves, horizontal references, phase boundaries and a legend.
// Why long: one chart: its axes, phase bands, series and legend.
fn time_chart(
    rec: &dyn Motion,
    title: &str,
    y_desc: &str,
    series: &[Series],
    refs: &[Reference],
    note: Option<&str>,
) -> Result<String, String> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (900, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (t0, t1) = t_range(rec);
        let (y0, y1) = y_range(
            series
                .iter()
                .flat_map(|s| s.runs.iter().flatten().map(|p| p.1))
                .chain(refs.iter().map(|r| r.value))
                .chain([0.0]),
        );
        // Headroom for the phase names at the top.
        let y1 = y1 + 0.06 * (y1 - y0);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(y_desc)
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(|e| e.to_string())?;
        draw_phases(&mut chart, rec, y0, y1)?;
        for r in refs {
            let colour = r.colour;
            chart
                .draw_series(DashedLineSeries::new(
                    [(t0, r.value), (t1, r.value)],
                    8,
                    5,
                    colour.stroke_width(1),
                ))
                .map_err(|e| e.to_string())?
                .label(r.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
        }
        for s in series {
            let colour = s.colour;
            for (k, run) in s.runs.iter().enumerate() {
                let drawn = chart
                    .draw_series(LineSeries::new(run.iter().copied(), colour.stroke_width(2)))
                    .map_err(|e| e.to_string())?;
                if k == 0 {
                    drawn.label(s.name.clone()).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
                }
            }
        }
        if let Some(note) = note {
            chart
                .draw_series(std::iter::once(Text::new(
                    note.to_string(),
                    (t0 + 0.02 * (t1 - t0), y0 + 0.5 * (y1 - y0)),
                    ("sans-serif", 16).into_font().color(&REFERENCE),
                )))
                .map_err(|e| e.to_string())?;
        }
        if !series.is_empty() || !refs.is_empty() {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(buf)
}

type Chart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Dashed vertical lines at the phase boundaries and each phase's name at the top.
fn draw_phases(chart: &mut Chart, rec: &dyn Motion, y0: f64, y1: f64) -> Result<(), String> {
    let (_, t1) = t_range(rec);
    for (j, p) in rec.phases().iter().enumerate() {
        if j > 0 {
            phase_line(chart, p.start, (y0, y1), 4)?;
        }
        chart
            .draw_series(std::iter::once(Text::new(
                p.name.clone(),
                (p.start + 0.005 * t1, y1 - 0.015 * (y1 - y0)),
                ("sans-serif", 13).into_font().color(&PHASE),
            )))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// One dashed vertical line at a phase boundary `t`, dashes and gaps `dash` pixels long.
fn phase_line(chart: &mut Chart, t: f64, (y0, y1): (f64, f64), dash: u32) -> Result<(), String> {
    chart
        .draw_series(DashedLineSeries::new(
            [(t, y0), (t, y1)],
            dash,
            dash,
            PHASE.stroke_width(1),
        ))
        .map_err(|e| e.to_string())?;
    Ok(())
}

fn times(rec: &dyn Motion) -> impl Iterator<Item = f64> + '_ {
    rec.samples().iter().map(|s| s.t)
}

/// SVG: the normal force of each contact (sum of its points' contact-frame z) over time;
/// zero while the contact is inactive (the paper's Fig. 4).
pub fn contact_forces_svg(rec: &dyn Motion) -> Result<String, ReportError> {
    let series: Vec<Series> = rec
        .contacts()
        .iter()
        .enumerate()
        .map(|(k, c)| Series {
            name: c.name.clone(),
            runs: runs(rec.samples().iter().map(|s| {
                let fz: f64 = s
                    .forces
                    .iter()
                    .filter(|f| f.contact == c.name)
                    .map(|f| f.local[2])
                    .sum();
                (s.t, Some(fz))
            })),
            colour: PALETTE[k % PALETTE.len()],
        })
        .collect();
    time_chart(
        rec,
        CONTACT_FORCES_TITLE,
        "normal force (N)",
        &series,
        &[],
        None,
    )
    .map_err(plot_err(CONTACT_FORCES))
}

/// SVG: the base wrench D2's vertical force F_z over time, with the static value m g and,
/// when given, the bounds of a base-wrench constraint on F_z (the paper's Fig. 6).
pub fn base_wrench_fz_svg(
    rec: &dyn Motion,
    model: &Model,
    fz_bounds: Option<(f64, f64)>,
) -> Result<String, ReportError> {
    let has_d2 = rec.samples().iter().any(|s| s.d2.is_some());
    let series = vec![Series {
        name: "Fz".into(),
        runs: runs(rec.samples().iter().map(|s| (s.t, s.d2.map(|d| d[5])))),
        colour: PALETTE[0],
    }];
    let mg = model.total_mass() * model.gravity.norm();
    let mut refs = vec![Reference {
        value: mg,
        label: format!("m g = {mg:.1} N"),
        colour: REFERENCE,
    }];
    if let Some((lo, hi)) = fz_bounds {
        for (v, which) in [(lo, "lower"), (hi, "upper")] {
            if v.is_finite() {
                refs.push(Reference {
                    value: v,
                    label: format!("{which} bound {v:.1} N"),
                    colour: LIMIT,
                });
            }
        }
    }
    let note = (!has_d2).then_some("no base wrench: the robot has a fixed base");
    time_chart(
        rec,
        BASE_WRENCH_FZ_TITLE,
        "Fz (N)",
        if has_d2 { &series } else { &[] },
        &refs,
        note,
    )
    .map_err(plot_err(BASE_WRENCH_FZ))
}

/// Friction-cone usage above this is drawn at this value (a point with no normal force but
/// a tangential one has infinite usage).
pub const FRICTION_CLIP: f64 = 5.0;

/// SVG: friction-cone usage of each contact, the largest over its points of
/// `|F_t| / (mu F_z)` (1 is the cone's edge, values are drawn at most [`FRICTION_CLIP`]);
/// undefined (a gap) while the contact is inactive.
pub fn friction_svg(rec: &dyn Motion) -> Result<String, ReportError> {
    let series: Vec<Series> = rec
        .contacts()
        .iter()
        .enumerate()
        .map(|(k, c)| Series {
            name: format!("{} (mu = {})", c.name, c.mu),
            runs: runs(rec.samples().iter().map(|s| {
                let usage = s
                    .forces
                    .iter()
                    .filter(|f| f.contact == c.name)
                    .map(|f| {
                        let ft = f.local[0].hypot(f.local[1]);
                        let cap = c.mu * f.local[2];
                        if cap > 1e-9 {
                            ft / cap
                        } else if ft > 1e-9 {
                            f64::INFINITY
                        } else {
                            0.0
                        }
                    })
                    .fold(None, |m: Option<f64>, u| Some(m.map_or(u, |m| m.max(u))));
                // A point with no normal force but a tangential one is off the chart.
                (s.t, usage.map(|u| u.min(FRICTION_CLIP)))
            })),
            colour: PALETTE[k % PALETTE.len()],
        })
        .collect();
    let refs = [Reference {
        value: 1.0,
        label: "cone edge (1)".into(),
        colour: LIMIT,
    }];
    let y_desc = format!("usage (-), drawn at most {FRICTION_CLIP}");
    time_chart(rec, FRICTION_TITLE, &y_desc, &series, &refs, None).map_err(plot_err(FRICTION))
}

/// SVG: small multiples, one panel per joint, of its torque divided by its effort limit
/// (±1 marked). A joint without an effort limit is plotted in N·m (said in its caption).
/// Every panel's curve is drawn in [`TORQUE_SERIES_COLOUR`].
pub fn torques_svg(rec: &dyn Motion, model: &Model) -> Result<String, ReportError> {
    torques_inner(rec, model).map_err(plot_err(TORQUES))
}

// Why long: one chart: its axes, limits, series and legend.
fn torques_inner(rec: &dyn Motion, model: &Model) -> Result<String, String> {
    let n = model.joints.len();
    let cols = match n {
        0..=4 => n.max(1),
        5..=12 => 4,
        _ => 6,
    };
    let rows = n.div_ceil(cols).max(1);
    let (pw, ph) = (240u32, 150u32);
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (pw * cols as u32, ph * rows as u32 + 40))
            .into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(
                &format!("{TORQUES_TITLE} (time in s; red: ±1)"),
                ("sans-serif", 22),
            )
            .map_err(|e| e.to_string())?;
        if n == 0 {
            root.draw(&Text::new(
                "no joints",
                (20, 20),
                ("sans-serif", 16).into_font(),
            ))
            .map_err(|e| e.to_string())?;
        }
        let panels = root.split_evenly((rows, cols));
        let (t0, t1) = t_range(rec);
        for (joint, area) in model.joints.iter().zip(panels.iter()) {
            let dof = joint.idx_v;
            let limit = joint.limits.effort_limit();
            let scale = limit.unwrap_or(1.0);
            let pts: Vec<(f64, f64)> = times(rec)
                .zip(rec.samples().iter())
                .filter_map(|(t, s)| s.tau.get(dof).map(|v| (t, v / scale)))
                .collect();
            let peak = pts.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
            let (y0, y1) = match limit {
                Some(_) => (-(peak.max(1.0) * 1.15), peak.max(1.0) * 1.15),
                None => y_range(pts.iter().map(|p| p.1).chain([0.0])),
            };
            let caption = match limit {
                Some(_) => format!("{}  peak {:.2}", joint.name, peak),
                None => format!("{}  (N·m, no limit)", joint.name),
            };
            let mut chart = ChartBuilder::on(area)
                .caption(caption, ("sans-serif", 13))
                .margin(6)
                .x_label_area_size(18)
                .y_label_area_size(34)
                .build_cartesian_2d(t0..t1, y0..y1)
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .x_labels(4)
                .y_labels(5)
                .label_style(("sans-serif", 10))
                .light_line_style(WHITE.mix(0.0))
                .draw()
                .map_err(|e| e.to_string())?;
            if limit.is_some() {
                for v in [-1.0, 1.0] {
                    chart
                        .draw_series(DashedLineSeries::new(
                            [(t0, v), (t1, v)],
                            5,
                            4,
                            LIMIT.stroke_width(1),
                        ))
                        .map_err(|e| e.to_string())?;
                }
            }
            for p in rec.phases().iter().skip(1) {
                phase_line(&mut chart, p.start, (y0, y1), 3)?;
            }
            chart
                .draw_series(LineSeries::new(pts, TORQUE_SERIES_COLOUR.stroke_width(2)))
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(buf)
}

/// Writes the four plots ([`CONTACT_FORCES`], [`BASE_WRENCH_FZ`], [`TORQUES`],
/// [`FRICTION`]) into `dir`, each atomically, and returns their paths.
///
/// `fz_bounds` are the bounds of a base-wrench constraint on F_z, if the problem has one
/// (mcmotion's `output::fz_bounds` gives them).
pub fn write_plots(
    dir: &Path,
    rec: &dyn Motion,
    model: &Model,
    fz_bounds: Option<(f64, f64)>,
) -> Result<Vec<PathBuf>, ReportError> {
    let plots = [
        (CONTACT_FORCES, contact_forces_svg(rec)?),
        (BASE_WRENCH_FZ, base_wrench_fz_svg(rec, model, fz_bounds)?),
        (TORQUES, torques_svg(rec, model)?),
        (FRICTION, friction_svg(rec)?),
    ];
    let mut paths = Vec::with_capacity(plots.len());
    for (name, svg) in plots {
        let path = dir.join(name);
        write_atomic(&path, svg.as_bytes())?;
        paths.push(path);
    }
    Ok(paths)
}
