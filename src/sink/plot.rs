//! Plots as SVG (plotters): the study's three figures and the campaign
//! histograms, each rendered to a string that the caller writes atomically.
//! The same inputs give the same bytes.

use crate::campaign::LandingRow;
use crate::damper::DamperKind;
use crate::error::Error;
use crate::study::sweep::Sweep;
use crate::study::table::TableRow;
use crate::trace::Trace;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

const SIZE: (u32, u32) = (1000, 720);
const fn rgb(series: super::style::Series) -> RGBColor {
    let [r, g, b] = series.style().rgb;
    RGBColor(r, g, b)
}
const MR: RGBColor = rgb(super::style::Series::Law(DamperKind::Mr));
const PASSIVE: RGBColor = rgb(super::style::Series::Law(DamperKind::Passive));
/// Axes, borders and the reduction bars: the reference's grey.
const GREY: RGBColor = rgb(super::style::Series::Reference);

fn legend_name(kind: DamperKind) -> &'static str {
    super::style::law(kind).legend
}

fn colour(kind: DamperKind) -> RGBColor {
    rgb(super::style::Series::Law(kind))
}

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// A plotted quantity: its axis title and how to read it (in plot units).
type Quantity<T> = (&'static str, fn(&T) -> f64);

fn plot_err(e: impl std::fmt::Display) -> Error {
    Error::Usage(format!("could not draw the plot: {e}"))
}

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The series' legend, boxed, at `at`.
fn legend<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>, at: SeriesLabelPosition) -> Result<(), Error> {
    chart
        .configure_series_labels()
        .position(at)
        .border_style(GREY)
        .background_style(WHITE)
        .draw()
        .map_err(plot_err)
}

/// A line series and its legend entry, a short stroke of the same style.
fn labelled_line<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    points: impl IntoIterator<Item = (f64, f64)>,
    style: ShapeStyle,
    label: impl Into<String>,
) -> Result<(), Error> {
    chart
        .draw_series(LineSeries::new(points, style))
        .map_err(plot_err)?
        .label(label)
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], style));
    Ok(())
}

/// Axes of peak spring (x) against peak total force (y), in kN: the plane
/// of the sweep and the Pareto study.
fn spring_total_chart<'a, 'b>(
    root: &'a Area<'b>,
    caption: &str,
    (x, y): (std::ops::Range<f64>, std::ops::Range<f64>),
) -> Result<Chart<'a, 'b>, Error> {
    let mut chart = ChartBuilder::on(root)
        .caption(caption, ("sans-serif", 24))
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x, y)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc("peak spring force (kN)")
        .y_desc("peak total force (kN)")
        .draw()
        .map_err(plot_err)?;
    Ok(chart)
}

/// Render with `draw` onto a white canvas and return the SVG.
fn svg(draw: impl FnOnce(&Area) -> Result<(), Error>) -> Result<String, Error> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        draw(&root)?;
        root.present().map_err(plot_err)?;
    }
    Ok(out)
}

/// The largest of `values` with 8% headroom, for an axis that starts at 0.
fn top(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(0.0, f64::max) * 1.08
}

/// Figure 1: peak spring force by scenario, MR beside passive (kN), and the
/// reduction by MR (%).
pub fn figure_1(rows: &[TableRow]) -> Result<String, Error> {
    svg(|root| {
        let (upper, lower) = root.split_vertically(SIZE.1 * 62 / 100);
        let ids: Vec<String> = rows.iter().map(|r| r.scenario.id.clone()).collect();
        let n = rows.len() as f64;
        let springs: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| {
                (
                    r.comparison.mr.peak_spring_n() / 1e3,
                    r.comparison.passive.peak_spring_n() / 1e3,
                )
            })
            .collect();
        let ymax = top(springs.iter().flat_map(|&(a, b)| [a, b]));
        let label = |x: &f64| {
            let i = x.round();
            if (x - i).abs() < 1e-9 && i >= 0.0 && (i as usize) < ids.len() {
                ids[i as usize].clone()
            } else {
                String::new()
            }
        };
        let mut chart = ChartBuilder::on(&upper)
            .caption(
                "Figure 1. Peak spring force by scenario (1-DOF, RK4)",
                ("sans-serif", 24),
            )
            .margin(14)
            .x_label_area_size(36)
            .y_label_area_size(64)
            .build_cartesian_2d(-0.6..(n - 0.4), 0.0..ymax)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(rows.len())
            .x_label_formatter(&label)
            .y_desc("peak spring force (kN)")
            .draw()
            .map_err(plot_err)?;
        for (kind, offset) in [(DamperKind::Mr, -0.2), (DamperKind::Passive, 0.2)] {
            let c = colour(kind);
            chart
                .draw_series(springs.iter().enumerate().map(|(i, &(mr, pas))| {
                    let v = if kind == DamperKind::Mr { mr } else { pas };
                    let x = i as f64 + offset;
                    Rectangle::new([(x - 0.18, 0.0), (x + 0.18, v)], c.filled())
                }))
                .map_err(plot_err)?
                .label(legend_name(kind))
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 14, y + 5)], c.filled()));
        }
        legend(&mut chart, SeriesLabelPosition::UpperLeft)?;

        let reductions: Vec<f64> = rows
            .iter()
            .map(|r| r.comparison.spring_reduction_pct())
            .collect();
        let mut chart = ChartBuilder::on(&lower)
            .margin(14)
            .x_label_area_size(36)
            .y_label_area_size(64)
            .build_cartesian_2d(-0.6..(n - 0.4), 0.0..top(reductions.iter().copied()))
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(rows.len())
            .x_label_formatter(&label)
            .x_desc("scenario (Table 1)")
            .y_desc("reduction by MR (%)")
            .draw()
            .map_err(plot_err)?;
        chart
            .draw_series(reductions.iter().enumerate().map(|(i, &v)| {
                let x = i as f64;
                Rectangle::new([(x - 0.25, 0.0), (x + 0.25, v)], GREY.filled())
            }))
            .map_err(plot_err)?;
        Ok(())
    })
}

/// Figure 2: time histories of one landing, MR against passive: total
/// (contact) force and spring force (kN), and displacement (cm).
pub fn figure_2(title: &str, runs: &[(DamperKind, &Trace)]) -> Result<String, Error> {
    svg(|root| {
        let panels = root.split_evenly((3, 1));
        let t_end = runs
            .iter()
            .flat_map(|(_, t)| t.samples.last().map(|s| s.t_s))
            .fold(0.0, f64::max);
        let quantities: [Quantity<crate::trace::LegSample>; 3] = [
            ("contact force (kN)", |s| s.total_n / 1e3),
            ("spring force (kN)", |s| s.spring_n / 1e3),
            ("displacement (cm)", |s| s.stroke_m * 1e2),
        ];
        for (p, (name, f)) in panels.iter().zip(quantities) {
            let values = || runs.iter().flat_map(|(_, t)| t.samples.iter().map(f));
            let lo = values().fold(0.0, f64::min) * 1.08;
            let hi = top(values());
            let first = std::ptr::eq(p, &panels[0]);
            let last = std::ptr::eq(p, &panels[2]);
            let mut b = ChartBuilder::on(p);
            b.margin(10).x_label_area_size(if last { 36 } else { 8 });
            b.y_label_area_size(64);
            if first {
                b.caption(
                    format!("Figure 2. Time histories, {title}"),
                    ("sans-serif", 24),
                );
            }
            let mut chart = b.build_cartesian_2d(0.0..t_end, lo..hi).map_err(plot_err)?;
            let mut mesh = chart.configure_mesh();
            mesh.y_desc(name);
            if last {
                mesh.x_desc("time from touchdown (s)");
            } else {
                mesh.x_labels(0);
            }
            mesh.draw().map_err(plot_err)?;
            for (kind, trace) in runs {
                let c = colour(*kind);
                labelled_line(
                    &mut chart,
                    trace.samples.iter().map(|s| (s.t_s, f(s))),
                    c.stroke_width(2),
                    legend_name(*kind).to_string(),
                )?;
            }
            if first {
                legend(&mut chart, SeriesLabelPosition::UpperRight)?;
            }
        }
        Ok(())
    })
}

/// Figure 3: the passive sweep as a front of peak total against peak
/// spring force (kN), each point labelled with its c, and the MR point.
pub fn figure_3(title: &str, sweep: &Sweep) -> Result<String, Error> {
    svg(|root| {
        let pts: Vec<(f64, f64, f64)> = sweep
            .points
            .iter()
            .map(|p| {
                (
                    p.run.peak_spring_n() / 1e3,
                    p.run.peak_total_n() / 1e3,
                    p.c_ns_per_m,
                )
            })
            .collect();
        let mr = (
            sweep.mr.peak_spring_n() / 1e3,
            sweep.mr.peak_total_n() / 1e3,
        );
        let xmax = top(pts.iter().map(|p| p.0).chain([mr.0]));
        let ymax = top(pts.iter().map(|p| p.1).chain([mr.1]));
        let mut chart = spring_total_chart(
            root,
            &format!("Figure 3. Passive sweep and the MR point, {title}"),
            (0.0..xmax, 0.0..ymax),
        )?;
        labelled_line(
            &mut chart,
            pts.iter().map(|p| (p.0, p.1)),
            PASSIVE.stroke_width(2),
            "passive, c swept",
        )?;
        chart
            .draw_series(pts.iter().map(|&(x, y, c)| {
                EmptyElement::at((x, y))
                    + Circle::new((0, 0), 5, PASSIVE.filled())
                    + Text::new(
                        format!("c = {c:.0}"),
                        (8, -16),
                        ("sans-serif", 15).into_font().color(&GREY),
                    )
            }))
            .map_err(plot_err)?;
        chart
            .draw_series(std::iter::once(
                EmptyElement::at(mr)
                    + TriangleMarker::new((0, 0), 9, MR.filled())
                    + Text::new(
                        "skyhook MR",
                        (10, -4),
                        ("sans-serif", 16).into_font().color(&MR),
                    ),
            ))
            .map_err(plot_err)?
            .label("skyhook MR")
            .legend(|(x, y)| TriangleMarker::new((x + 8, y), 6, MR.filled()));
        legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        Ok(())
    })
}

/// A campaign's distributions of peak leg spring and total force (kN), one
/// histogram per law, overlaid, with the p99 of each marked.
pub fn campaign_histograms(rows: &[LandingRow]) -> Result<String, Error> {
    let first = rows
        .first()
        .ok_or_else(|| Error::Usage("no rows to plot".into()))?;
    let title = format!(
        "{}: {} model, {} samples (seed {})",
        first.campaign,
        first.model.name(),
        rows.iter().map(|r| r.sample).max().map_or(0, |m| m + 1),
        first.seed
    );
    let mut kinds: Vec<DamperKind> = Vec::new();
    for r in rows {
        if !kinds.contains(&r.damper) {
            kinds.push(r.damper);
        }
    }
    svg(|root| {
        let panels = root.split_evenly((2, 1));
        let quantities: [Quantity<LandingRow>; 2] = [
            ("peak leg spring force (kN)", |r| r.peak_spring_n / 1e3),
            ("peak leg total force (kN)", |r| r.peak_total_n / 1e3),
        ];
        for (i, (p, (name, f))) in panels.iter().zip(quantities).enumerate() {
            let lo = rows.iter().map(f).fold(f64::INFINITY, f64::min);
            let hi = rows.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
            let bins = 60usize;
            let width = ((hi - lo) / bins as f64).max(1e-9);
            let count = |kind: DamperKind| {
                let mut c = vec![0u32; bins];
                for r in rows.iter().filter(|r| r.damper == kind) {
                    let b = (((f(r) - lo) / width) as usize).min(bins - 1);
                    c[b] += 1;
                }
                c
            };
            let counts: Vec<(DamperKind, Vec<u32>)> =
                kinds.iter().map(|&k| (k, count(k))).collect();
            let cmax = counts
                .iter()
                .flat_map(|(_, c)| c.iter().copied())
                .max()
                .unwrap_or(1);
            let mut b = ChartBuilder::on(p);
            b.margin(14).x_label_area_size(40).y_label_area_size(64);
            if i == 0 {
                b.caption(format!("Campaign {title}"), ("sans-serif", 22));
            }
            let mut chart = b
                .build_cartesian_2d(lo..(lo + width * bins as f64), 0.0..(cmax as f64 * 1.1))
                .map_err(plot_err)?;
            chart
                .configure_mesh()
                .x_desc(name)
                .y_desc("landings")
                .y_label_formatter(&|y| format!("{y:.0}"))
                .draw()
                .map_err(plot_err)?;
            for (kind, c) in &counts {
                let colour = colour(*kind);
                chart
                    .draw_series(c.iter().enumerate().map(|(j, &n)| {
                        let x0 = lo + j as f64 * width;
                        Rectangle::new(
                            [(x0, 0.0), (x0 + width, n as f64)],
                            colour.mix(0.45).filled(),
                        )
                    }))
                    .map_err(plot_err)?
                    .label(format!("{} (line: p99)", legend_name(*kind)))
                    .legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 14, y + 5)], colour.mix(0.45).filled())
                    });
                let v: Vec<f64> = rows.iter().filter(|r| r.damper == *kind).map(f).collect();
                let p99 = crate::campaign::summary::Spread::of(v).p99;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        [(p99, 0.0), (p99, cmax as f64 * 1.05)],
                        colour.stroke_width(2),
                    )))
                    .map_err(plot_err)?;
            }
            legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        }
        Ok(())
    })
}

/// The Pareto study: the passive sweep and its front, the force limit's
/// front, and each law's point, on (peak spring, peak total) in kN.
pub fn pareto(title: &str, r: &crate::report::ParetoReport) -> Result<String, Error> {
    let law_points: Vec<(&str, f64, f64)> = r
        .laws
        .iter()
        .map(|v| {
            (
                v.law.as_str(),
                v.point.peak_spring_kn,
                v.point.peak_total_kn,
            )
        })
        .collect();
    let all = || {
        r.passive
            .iter()
            .chain(&r.force_limit_front)
            .map(|p| (p.peak_spring_kn, p.peak_total_kn))
            .chain(law_points.iter().map(|l| (l.1, l.2)))
    };
    // Zoom on the interesting corner: up to the front's spring range.
    let xmax =
        top(all().map(|p| p.0)).min(top(r.passive_front.iter().map(|p| p.peak_spring_kn)) * 1.3);
    // ...and up to a little over the laws' highest total force.
    let ymax = top(all().filter(|p| p.0 <= xmax).map(|p| p.1))
        .min(top(law_points.iter().map(|l| l.2)) * 1.15);
    let xmin = all().map(|p| p.0).fold(f64::INFINITY, f64::min) * 0.9;
    let ymin = all().map(|p| p.1).fold(f64::INFINITY, f64::min) * 0.9;
    svg(|root| {
        let mut chart = spring_total_chart(
            root,
            &format!("Pareto study, {title}"),
            (xmin..xmax, ymin..ymax),
        )?;
        let inside = |p: &&crate::report::ParetoPointReport| {
            p.peak_spring_kn <= xmax && p.peak_total_kn <= ymax
        };
        chart
            .draw_series(r.passive.iter().filter(inside).map(|p| {
                Circle::new(
                    (p.peak_spring_kn, p.peak_total_kn),
                    3,
                    PASSIVE.mix(0.35).filled(),
                )
            }))
            .map_err(plot_err)?
            .label("passive, c swept")
            .legend(|(x, y)| Circle::new((x + 8, y), 3, PASSIVE.mix(0.35).filled()));
        let line = |points: &[crate::report::ParetoPointReport]| {
            points
                .iter()
                .map(|p| (p.peak_spring_kn, p.peak_total_kn))
                .filter(|p| p.0 <= xmax && p.1 <= ymax)
                .collect::<Vec<_>>()
        };
        labelled_line(
            &mut chart,
            line(&r.passive_front),
            PASSIVE.stroke_width(2),
            "passive front",
        )?;
        let fl = colour(DamperKind::ForceLimit);
        labelled_line(
            &mut chart,
            line(&r.force_limit_front),
            fl.stroke_width(2),
            "force-limit front (target swept)",
        )?;
        for (v, (name, x, y)) in r.laws.iter().zip(&law_points) {
            let c = colour(v.point.damper);
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((*x, *y))
                        + TriangleMarker::new((0, 0), 8, c.filled())
                        + Text::new(
                            name.to_string(),
                            (10, -4),
                            ("sans-serif", 15).into_font().color(&c),
                        ),
                ))
                .map_err(plot_err)?;
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight)
    })
}

/// An energy in J or kJ, three significant figures or so.
fn energy(j: f64) -> String {
    if j.abs() < 1e3 {
        format!("{j:.1} J")
    } else {
        format!("{:.1} kJ", j / 1e3)
    }
}

/// The axes of a loop figure: each quantity's title and its factor from SI.
pub struct LoopAxes {
    pub stroke: (&'static str, f64),
    pub rate: (&'static str, f64),
    pub force: (&'static str, f64),
}

/// Device loops side by side: force against stroke (left) and against
/// stroke rate (right), one line per loop, its dissipated work in the
/// legend.
pub fn device_loops(
    title: &str,
    loops: &[crate::study::loops::DeviceLoop],
    axes: &LoopAxes,
) -> Result<String, Error> {
    use crate::study::loops::LoopSample;
    const PALETTE: [RGBColor; 4] = [
        RGBColor(31, 119, 180),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(214, 39, 40),
    ];
    svg(|root| {
        let (head, body) = root.split_vertically(40);
        head.draw(&Text::new(
            title.to_string(),
            (20, 10),
            ("sans-serif", 24).into_font(),
        ))
        .map_err(plot_err)?;
        let panels = body.split_evenly((1, 2));
        let span = |f: fn(&LoopSample) -> f64, k: f64, room: f64| {
            let m = loops
                .iter()
                .flat_map(|l| l.samples.iter().map(move |s| (f(s) * k).abs()))
                .fold(0.0, f64::max);
            -m * 1.08..m * room
        };
        // Room above the loops for the legend.
        let force = span(|s| s.force_n, axes.force.1, 1.45);
        type Reader = fn(&LoopSample) -> f64;
        let xs: [(&str, f64, Reader); 2] = [
            (axes.stroke.0, axes.stroke.1, |s| s.stroke_m),
            (axes.rate.0, axes.rate.1, |s| s.rate_mps),
        ];
        for (p, (x_name, k, x)) in panels.iter().zip(xs) {
            let mut chart = ChartBuilder::on(p)
                .margin(14)
                .x_label_area_size(40)
                .y_label_area_size(64)
                .build_cartesian_2d(span(x, k, 1.08), force.clone())
                .map_err(plot_err)?;
            chart
                .configure_mesh()
                .x_desc(x_name)
                .y_desc(axes.force.0)
                .draw()
                .map_err(plot_err)?;
            for (l, c) in loops.iter().zip(PALETTE.iter().cycle()) {
                let c = *c;
                let closed = l.samples.iter().chain(l.samples.first());
                labelled_line(
                    &mut chart,
                    closed.map(|s| (x(s) * k, s.force_n * axes.force.1)),
                    c.stroke_width(2),
                    format!("{}: {} per cycle", l.label, energy(l.dissipated_j)),
                )?;
            }
            if std::ptr::eq(p, &panels[0]) {
                legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
            }
        }
        Ok(())
    })
}

/// A measured damper record against models: force over time, the measured
/// force in black and each model's prediction in colour, its normalised
/// RMS error in the legend.
pub fn measured_record(
    title: &str,
    record: &[crate::study::measured::RecordSample],
    models: &[(&str, Vec<f64>)],
) -> Result<String, Error> {
    use crate::study::measured::normalised_error;
    const PALETTE: [RGBColor; 3] = [MR, PASSIVE, RGBColor(44, 160, 44)];
    svg(|root| {
        let t_end = record.last().map_or(1.0, |s| s.t_s);
        let m = record
            .iter()
            .map(|s| s.force_n.abs())
            .chain(models.iter().flat_map(|(_, p)| p.iter().map(|f| f.abs())))
            .fold(0.0, f64::max)
            / 1e3;
        let mut chart = ChartBuilder::on(root)
            .margin(14)
            .caption(title, ("sans-serif", 22))
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..t_end, -m * 1.08..m * 1.45)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc("force (kN)")
            .draw()
            .map_err(plot_err)?;
        labelled_line(
            &mut chart,
            record.iter().map(|s| (s.t_s, s.force_n / 1e3)),
            BLACK.stroke_width(3),
            "measured",
        )?;
        for ((label, predicted), c) in models.iter().zip(PALETTE) {
            let error = normalised_error(record, predicted);
            labelled_line(
                &mut chart,
                record.iter().zip(predicted).map(|(s, f)| (s.t_s, f / 1e3)),
                c.stroke_width(2),
                format!("{label}: normalised RMS error {error:.2}"),
            )?;
        }
        legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        Ok(())
    })
}

/// A colour of viridis, plotters' sequential scale, t in [0, 1] (a
/// figure that is not a number takes its low end).
fn heat(t: f64) -> RGBColor {
    use plotters::style::colors::colormaps::{ColorMap, ViridisRGB};
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    ViridisRGB.get_color(t)
}

/// The envelope's heat maps, by file name: for each figure (largest tilt,
/// peak leg spring and total force, peak deceleration) one SVG with a
/// panel per law on one colour scale, tipped cells crossed, and the edge
/// of the upright region drawn through its bisection points.
pub fn envelope_maps(
    r: &crate::study::envelope::EnvelopeReport,
) -> Result<Vec<(String, String)>, Error> {
    use crate::description::envelope::Along;
    use crate::study::envelope::EnvelopeRow;
    let quantities: [(&str, Quantity<EnvelopeRow>); 4] = [
        ("tilt", ("largest tilt (deg)", |c| c.max_tilt_deg)),
        (
            "spring",
            ("peak leg spring force (kN)", |c| c.peak_spring_n / 1e3),
        ),
        (
            "total",
            ("peak leg total force (kN)", |c| c.peak_total_n / 1e3),
        ),
        ("decel", ("peak deceleration (g)", |c| c.peak_decel_g)),
    ];
    // Half a cell beyond the outer cells, so that each cell is a square
    // around its grid point.
    let span = |a: &crate::description::envelope::Axis| {
        let half = if a.steps > 1 {
            0.5 * (a.to - a.from) / (a.steps - 1) as f64
        } else {
            0.5
        };
        (a.from - half, a.to + half, half)
    };
    let ((x0, x1, hx), (y0, y1, hy)) = (span(&r.x), span(&r.y));
    let mut maps = Vec::new();
    for (tag, (title, f)) in quantities {
        let values: Vec<f64> = r.cells.iter().map(f).filter(|v| v.is_finite()).collect();
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let scale = move |v: f64| if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
        let svg = svg(|root| {
            let (head, body) = root.split_vertically(56);
            head.draw(&Text::new(
                format!(
                    "Envelope {}: {title}, {:.3} (dark) to {:.3} (light); x: tipped over; line: edge of the upright region",
                    r.envelope, lo, hi
                ),
                (14, 18),
                ("sans-serif", 17),
            ))
            .map_err(plot_err)?;
            let panels = body.split_evenly((1, r.dampers.len().max(1)));
            for (panel, &kind) in panels.iter().zip(&r.dampers) {
                let mut chart = ChartBuilder::on(panel)
                    .caption(legend_name(kind), ("sans-serif", 20))
                    .margin(12)
                    .x_label_area_size(44)
                    .y_label_area_size(60)
                    .build_cartesian_2d(x0..x1, y0..y1)
                    .map_err(plot_err)?;
                chart
                    .configure_mesh()
                    .disable_mesh()
                    .x_desc(r.x.input.title())
                    .y_desc(r.y.input.title())
                    .draw()
                    .map_err(plot_err)?;
                let mine: Vec<&EnvelopeRow> = r.cells.iter().filter(|c| c.damper == kind).collect();
                chart
                    .draw_series(mine.iter().map(|c| {
                        Rectangle::new(
                            [(c.x - hx, c.y - hy), (c.x + hx, c.y + hy)],
                            heat(scale(f(c))).filled(),
                        )
                    }))
                    .map_err(plot_err)?;
                chart
                    .draw_series(
                        mine.iter()
                            .filter(|c| !c.upright)
                            .map(|c| Cross::new((c.x, c.y), 6, WHITE.stroke_width(2))),
                    )
                    .map_err(plot_err)?;
                let edge: Vec<(f64, f64)> = r
                    .edge
                    .iter()
                    .filter(|p| p.damper == kind)
                    .map(|p| match r.along {
                        Along::X => (p.at, p.across),
                        Along::Y => (p.across, p.at),
                    })
                    .collect();
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        edge.clone(),
                        colour(kind).stroke_width(3),
                    )))
                    .map_err(plot_err)?;
                chart
                    .draw_series(
                        edge.iter()
                            .map(|&p| Circle::new(p, 4, colour(kind).filled())),
                    )
                    .map_err(plot_err)?;
            }
            Ok(())
        })?;
        maps.push((format!("envelope-{}-{tag}.svg", r.envelope), svg));
    }
    Ok(maps)
}
