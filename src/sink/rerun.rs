//! Rerun recordings: a landing's trajectories as an `.rrd` that the Rerun
//! viewer opens, or streamed to a running viewer.
//!
//! Everything is logged in columns (one `send_columns` call per entity and
//! quantity), on a `sim_time` timeline in seconds. Layout:
//!
//! - `/world/ground` (flat ground); `/world/{damper}/booster` (pose over
//!   time) with its body; `/world/{damper}/leg{i}/strut`, `.../foot`,
//!   `.../ground_force`. The MR and passive landings stand side by side,
//!   offset along y; on a slope or a terrain each stands on its own copy,
//!   `/world/{damper}/terrain/ground` (a mesh) and `.../terrain/rocks`.
//! - `/plots/{quantity_with_unit}/{damper}/leg{i}` per leg, and
//!   `/plots/{quantity}/1dof/{damper}` for the 1-DOF reference run.
//! - `/plots/vehicle/{quantity}/{damper}` for the body.

use super::style::Series;
use crate::damper::DamperKind;
use crate::error::Error;
use crate::model::three_d::ground::Plane;
use crate::model::three_d::{Frame, LegFrame, ThreeDModel};
use crate::trace::{LegSample, Trace};
use rerun::blueprint::components::PanelState;
use rerun::blueprint::{
    Blueprint, BlueprintActivation, BlueprintPanel, ContainerLike, Horizontal, SelectionPanel,
    Spatial3DView, Tabs, TimePanel, TimeSeriesView, Vertical,
};
use rerun::{RecordingStream, RecordingStreamBuilder, TimeColumn};
use std::path::{Path, PathBuf};

/// The timeline every series is logged on.
pub const TIMELINE: &str = "sim_time";
/// Ground force arrows: metres of arrow per newton (1 m per 40 kN, so a
/// leg's share of the weight is a metre and a touchdown peak several).
const ARROW_M_PER_N: f64 = 2.5e-5;
/// How far apart the MR and passive landings stand in the scene (m).
const SIDE_BY_SIDE_M: f64 = 16.0;

/// Where a recording goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RecordingTarget {
    /// An `.rrd` file, written whole or not at all.
    File(PathBuf),
    /// A viewer started (or found running) on this machine.
    Spawn,
}

/// An open recording. [`Recording::finish`] makes the file appear; dropped
/// unfinished (an error on the way), it leaves nothing behind.
pub struct Recording {
    stream: Option<RecordingStream>,
    /// The file being written, for a file target.
    file: Option<super::Temporary>,
}

fn write_error(path: &Path, message: impl Into<String>) -> Error {
    Error::Write {
        path: path.to_path_buf(),
        source: std::io::Error::other(message.into()),
    }
}

impl Recording {
    pub fn create(target: &RecordingTarget, name: &str) -> Result<Self, Error> {
        let builder = RecordingStreamBuilder::new("touchdown");
        match target {
            RecordingTarget::Spawn => {
                // A live viewer keeps each run apart: a fresh id each time.
                let stream = builder.recording_name(name).spawn().map_err(|e| {
                    Error::Usage(format!(
                        "--spawn: cannot start or reach a Rerun viewer ({e}); install it with `pip install rerun-sdk==0.36.3`, or write a file with --rrd PATH"
                    ))
                })?;
                Ok(Recording {
                    stream: Some(stream),
                    file: None,
                })
            }
            RecordingTarget::File(path) => {
                // Fails now, with the path, if the folder cannot take a file.
                let (tmp, file) = super::Temporary::beside(path)?;
                drop(file);
                // The same command, the same recording: its id from its
                // name, no wall-clock start time or `log_time` timeline.
                // Rerun's own chunk and row ids are time-based (TUIDs), so
                // the file's bytes still differ run to run.
                let stream = builder
                    .recording_id(format!("touchdown {name}"))
                    .save(tmp.path())
                    .map_err(|e| write_error(path, e.to_string()))?;
                stream.set_log_time_enabled(false);
                stream
                    .send_recording_name(name)
                    .map_err(|e| write_error(path, e.to_string()))?;
                Ok(Recording {
                    stream: Some(stream),
                    file: Some(tmp),
                })
            }
        }
    }

    pub fn stream(&self) -> &RecordingStream {
        self.stream.as_ref().expect("an open recording")
    }

    /// Flush everything, close the stream and move the file into place.
    pub fn finish(mut self) -> Result<(), Error> {
        let stream = self.stream.take().expect("an open recording");
        let flushed = stream.flush_blocking();
        drop(stream);
        if let Some(tmp) = self.file.take() {
            if let Err(e) = flushed {
                // Probed while the partial file still fills the disk.
                let path = tmp.target().to_path_buf();
                let why = why_unwritten(&path, e);
                drop(tmp);
                return Err(write_error(&path, why));
            }
            tmp.persist()?;
        }
        Ok(())
    }
}

/// Rerun's writer thread stops on the first failed write and says only
/// "File-writer thread shut down prematurely": find the cause by writing a
/// probe beside the output (a full disk says "No space left on device").
fn why_unwritten(path: &Path, rerun_says: impl std::fmt::Display) -> String {
    let probe = super::Temporary::beside(path).and_then(|(tmp, mut file)| {
        use std::io::Write;
        let written = file
            .write_all(&[0u8; 64 * 1024])
            .and_then(|_| file.sync_all());
        drop(tmp);
        written.map_err(|source| Error::Write {
            path: path.to_path_buf(),
            source,
        })
    });
    match probe {
        Err(Error::Write { source, .. }) => {
            format!("the recording could not be written whole: {source}")
        }
        _ => format!("the recording could not be written whole ({rerun_says})"),
    }
}

impl Drop for Recording {
    fn drop(&mut self) {
        // The stream closes its file before the temporary is removed.
        drop(self.stream.take());
        drop(self.file.take());
    }
}

fn logged(path: &str, e: impl std::fmt::Display) -> Error {
    Error::Usage(format!("recording {path}: {e}"))
}

/// Columns of one entity, one row per sample time, on the timeline.
fn send_over_time(
    rec: &RecordingStream,
    path: &str,
    times: &[f64],
    columns: rerun::SerializationResult<impl Iterator<Item = rerun::SerializedComponentColumn>>,
) -> Result<(), Error> {
    let columns = columns.map_err(|e| logged(path, e))?;
    rec.send_columns(
        path,
        [TimeColumn::new_duration_secs(
            TIMELINE,
            times.iter().copied(),
        )],
        columns,
    )
    .map_err(|e| logged(path, e))
}

/// Data that holds at every time (shapes, styles, names).
fn send_static(
    rec: &RecordingStream,
    path: &str,
    archetype: &impl rerun::AsComponents,
) -> Result<(), Error> {
    rec.log_static(path, archetype).map_err(|e| logged(path, e))
}

/// One scalar series on the timeline.
fn series(
    rec: &RecordingStream,
    path: &str,
    times: &[f64],
    values: impl Iterator<Item = f64>,
) -> Result<(), Error> {
    let columns = rerun::Scalars::update_fields()
        .with_scalars(values)
        .columns_of_unit_batches();
    send_over_time(rec, path, times, columns)
}

fn v3(v: parry3d_f64::math::Vector) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

fn rgb(series: Series) -> [u8; 3] {
    series.style().rgb
}

fn color(series: Series) -> rerun::Color {
    let [r, g, b] = rgb(series);
    rerun::Color::from_rgb(r, g, b)
}

/// The name of the series a 1-DOF or 3D run contributes to a plot.
fn label(rec: &RecordingStream, path: &str, name: &str, color: rerun::Color) -> Result<(), Error> {
    send_static(
        rec,
        path,
        &rerun::SeriesLines::new()
            .with_names([name])
            .with_colors([color]),
    )
}

/// A plotted quantity: its entity name (with its unit) and how to read it.
type Quantity<T> = (&'static str, fn(&T) -> f64);

const LEG_QUANTITIES: [Quantity<LegFrame>; 6] = [
    ("stroke_m", |l| l.state.stroke),
    ("stroke_rate_mps", |l| l.state.stroke_rate),
    ("spring_force_kN", |l| l.force.spring_n / 1e3),
    ("total_force_kN", |l| l.force.total_n() / 1e3),
    ("damping_Ns_per_m", |l| l.force.c_ns_per_m),
    ("ground_normal_kN", |l| l.ground_normal_n / 1e3),
];

const VEHICLE_QUANTITIES: [Quantity<Frame>; 4] = [
    ("height_m", |f| f.com.z),
    ("tilt_deg", Frame::tilt_deg),
    ("vertical_velocity_mps", |f| f.com_velocity.z),
    // The ground's push on the body's hull: zero but where it lies on the
    // ground (and always on an engine that does not model it).
    ("hull_ground_kN", |f| f.hull_normal_n / 1e3),
];

/// The 1-DOF run's series, named as the 3D legs' so they share plots.
const ONE_DOF_QUANTITIES: [Quantity<LegSample>; 5] = [
    ("stroke_m", |s| s.stroke_m),
    ("stroke_rate_mps", |s| s.stroke_rate_mps),
    ("spring_force_kN", |s| s.spring_n / 1e3),
    ("total_force_kN", |s| s.total_n / 1e3),
    ("damping_Ns_per_m", |s| s.c_ns_per_m),
];

/// Log a 3D landing under `/world/{damper}` and its series under `/plots`.
/// `slot` places it in the scene (0, 1, ... side by side).
pub fn log_3d(
    rec: &RecordingStream,
    model: &ThreeDModel,
    kind: DamperKind,
    slot: usize,
    frames: &[Frame],
) -> Result<(), Error> {
    let damper = kind.name();
    let look = Series::Law(kind);
    let times: Vec<f64> = frames.iter().map(|f| f.t_s).collect();
    let root = format!("/world/{damper}");
    let slot_offset = [0.0, SIDE_BY_SIDE_M as f32 * slot as f32, 0.0];
    send_static(
        rec,
        &root,
        &rerun::Transform3D::from_translation(slot_offset),
    )?;

    // The body: its pose over time, its shape once.
    let booster = format!("{root}/booster");
    let pose = rerun::Transform3D::update_fields()
        .with_many_translation(frames.iter().map(|f| v3(f.pose.translation)))
        .with_many_quaternion(frames.iter().map(|f| {
            let q = f.pose.rotation;
            rerun::Quaternion::from_xyzw([q.x as f32, q.y as f32, q.z as f32, q.w as f32])
        }))
        .columns_of_unit_batches();
    send_over_time(rec, &booster, &times, pose)?;
    let [r, g, b] = rgb(look);
    send_static(
        rec,
        &format!("{booster}/body"),
        &rerun::Cylinders3D::from_lengths_and_radii(
            [model.body_height_m as f32],
            [model.body_radius_m as f32],
        )
        .with_centers([[0.0, 0.0, model.body_height_m as f32 / 2.0]])
        .with_colors([rerun::Color::from_unmultiplied_rgba(r, g, b, 170)]),
    )?;

    let foot_radius = model.foot_radius_m;
    for i in 0..model.legs() {
        // The leg's own shade of its law's colour: on its strut, its foot
        // and its curves.
        let [r, g, b] = crate::sink::style::leg_shade(rgb(look), i, model.legs());
        let shade = rerun::Color::from_rgb(r, g, b);
        let leg = format!("{root}/leg{i}");
        let strut = format!("{leg}/strut");
        let ends = frames
            .iter()
            .map(|f| [v3(f.legs[i].hip), v3(f.legs[i].foot)]);
        let strips = rerun::LineStrips3D::update_fields().with_strips(ends);
        send_over_time(rec, &strut, &times, strips.columns_of_unit_batches())?;
        send_static(
            rec,
            &strut,
            &rerun::LineStrips3D::update_fields()
                .with_radii([0.08])
                .with_colors([shade]),
        )?;

        log_members(rec, &leg, i, shade, &times, frames, damper)?;
        let foot = format!("{leg}/foot");
        let centres = frames.iter().map(|f| v3(f.legs[i].foot));
        let points = rerun::Points3D::update_fields().with_positions(centres);
        send_over_time(rec, &foot, &times, points.columns_of_unit_batches())?;
        // A mechanism's pad is drawn its own size.
        let drawn = model
            .linkage
            .as_ref()
            .map_or(foot_radius, |l| 0.5 * l.pad.diameter_m);
        send_static(
            rec,
            &foot,
            &rerun::Points3D::update_fields()
                .with_radii([drawn as f32])
                .with_colors([shade])
                .with_labels([format!("leg {i}")])
                .with_show_labels(true),
        )?;

        let force = format!("{leg}/ground_force");
        // Along the ground's normal where the foot meets it, from there.
        let arrows = rerun::Arrows3D::update_fields()
            .with_origins(frames.iter().map(|f| {
                let l = &f.legs[i];
                v3(l.foot - l.ground_normal * foot_radius)
            }))
            .with_vectors(frames.iter().map(|f| {
                let l = &f.legs[i];
                v3(l.ground_normal * (l.ground_normal_n * ARROW_M_PER_N))
            }));
        send_over_time(rec, &force, &times, arrows.columns_of_unit_batches())?;
        send_static(
            rec,
            &force,
            &rerun::Arrows3D::update_fields()
                .with_radii([0.07])
                .with_colors([rerun::Color::from_rgb(220, 30, 30)]),
        )?;

        let name = format!("{damper} leg {i}");
        // A crushable strut's crush, beside its other curves.
        const CRUSHED: Quantity<LegFrame> = ("crushed_m", |l| l.crushed_m.unwrap_or(0.0));
        let crushable = frames[0].legs[i].crushed_m.is_some();
        let quantities = LEG_QUANTITIES.iter().chain(crushable.then_some(&CRUSHED));
        for &(quantity, value) in quantities {
            let path = format!("/plots/{quantity}/{damper}/leg{i}");
            series(rec, &path, &times, frames.iter().map(|f| value(&f.legs[i])))?;
            label(rec, &path, &name, shade)?;
        }
    }
    for (quantity, value) in VEHICLE_QUANTITIES {
        let path = format!("/plots/vehicle/{quantity}/{damper}");
        series(rec, &path, &times, frames.iter().map(value))?;
        label(rec, &path, damper, color(look))?;
    }
    Ok(())
}

/// A mechanism gear's struts on leg `i` (the primary is the leg's own
/// line): each drawn between its two ends, and its force plotted.
fn log_members(
    rec: &RecordingStream,
    leg_path: &str,
    i: usize,
    shade: rerun::Color,
    times: &[f64],
    frames: &[Frame],
    damper: &str,
) -> Result<(), Error> {
    // Every frame holds the struts in the same order.
    for (k, m) in frames[0].members.iter().enumerate() {
        if m.leg != i {
            continue;
        }
        let name = m.member.name();
        let at = |f: &Frame| f.members[k];
        if m.member != crate::description::linkage::Member::Primary {
            let path = format!("{leg_path}/{name}");
            let ends = frames.iter().map(|f| at(f).ends.map(v3));
            let strips = rerun::LineStrips3D::update_fields().with_strips(ends);
            send_over_time(rec, &path, times, strips.columns_of_unit_batches())?;
            send_static(
                rec,
                &path,
                &rerun::LineStrips3D::update_fields()
                    .with_radii([0.04])
                    .with_colors([shade]),
            )?;
        }
        let path = format!("/plots/strut_force_kN/{damper}/leg{i}/{name}");
        let force = |f: &Frame| crate::units::kn(at(f).force.total_n());
        series(rec, &path, times, frames.iter().map(force))?;
        label(rec, &path, &format!("{damper} leg {i} {name}"), shade)?;
    }
    Ok(())
}

/// The ground plane, once per recording (flat ground: one for every
/// landing side by side).
pub fn log_ground(rec: &RecordingStream, slots: usize) -> Result<(), Error> {
    let span = SIDE_BY_SIDE_M as f32 * slots.max(1) as f32;
    send_static(
        rec,
        "/world/ground",
        &rerun::Boxes3D::from_centers_and_half_sizes(
            [[0.0, span / 2.0 - SIDE_BY_SIDE_M as f32 / 2.0, -0.05]],
            [[12.0, span / 2.0 + 4.0, 0.05]],
        )
        .with_colors([rerun::Color::from_rgb(150, 140, 120)]),
    )
}

/// The most grid points a drawn heightfield keeps along a side: a larger
/// grid is drawn at every n-th point (the landing uses all of them).
const DRAWN_SIDE: usize = 257;

/// The ground's colour at height `z` on a terrain spanning `lo` to `hi`:
/// darker low, lighter high.
fn earth(z: f64, lo: f64, hi: f64) -> rerun::Color {
    let t = if hi > lo {
        ((z - lo) / (hi - lo)) as f32
    } else {
        0.5
    };
    let mix = |a: f32, b: f32| (a + t * (b - a)).round() as u8;
    rerun::Color::from_rgb(mix(95.0, 200.0), mix(85.0, 185.0), mix(70.0, 150.0))
}

/// The terrain under one landing (`root`: its slot), when the ground is not
/// flat: the slope's plane or the heightfield as a mesh, its rocks as caps.
pub fn log_terrain(rec: &RecordingStream, root: &str, model: &ThreeDModel) -> Result<(), Error> {
    use crate::model::three_d::ground::Base;
    let terrain = &model.terrain;
    let (positions, triangles) = match &terrain.base {
        Base::Plane(plane) => {
            let (x, y) = (12.0, SIDE_BY_SIDE_M / 2.0);
            let corners = [(-x, -y), (x, -y), (-x, y), (x, y)];
            (
                corners.map(|(x, y)| [x, y, plane.height_at(x, y)]).to_vec(),
                vec![[0u32, 1, 2], [1, 3, 2]],
            )
        }
        Base::Heightfield(h) => {
            let (nx, ny) = h.source.size();
            let stride = nx.max(ny).div_ceil(DRAWN_SIDE).max(1);
            // Every stride-th point, and always the last, so the mesh spans
            // the grid.
            let pick = |n: usize| {
                let mut v: Vec<usize> = (0..n).step_by(stride).collect();
                if v.last() != Some(&(n - 1)) {
                    v.push(n - 1);
                }
                v
            };
            let (is, js) = (pick(nx), pick(ny));
            let [x0, _, y0, _] = h.extent;
            let s = h.source.spacing_m;
            let mut positions = Vec::with_capacity(is.len() * js.len());
            for &j in &js {
                for &i in &is {
                    let z = h.source.heights_m[j][i];
                    positions.push([x0 + i as f64 * s, y0 + j as f64 * s, z]);
                }
            }
            let at = |i: usize, j: usize| (j * is.len() + i) as u32;
            let mut triangles = Vec::new();
            for j in 0..js.len() - 1 {
                for i in 0..is.len() - 1 {
                    // parry's split: (x0, y0) (x1, y0) (x0, y1), and
                    // (x1, y0) (x1, y1) (x0, y1).
                    triangles.push([at(i, j), at(i + 1, j), at(i, j + 1)]);
                    triangles.push([at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
                }
            }
            (positions, triangles)
        }
    };
    let lo = positions.iter().map(|p| p[2]).fold(f64::INFINITY, f64::min);
    let hi = positions
        .iter()
        .map(|p| p[2])
        .fold(f64::NEG_INFINITY, f64::max);
    send_static(
        rec,
        &format!("{root}/terrain/ground"),
        &rerun::Mesh3D::new(positions.iter().map(|p| p.map(|c| c as f32)))
            .with_triangle_indices(triangles)
            .with_vertex_colors(positions.iter().map(|p| earth(p[2], lo, hi))),
    )?;
    if !terrain.rocks.is_empty() {
        send_static(
            rec,
            &format!("{root}/terrain/rocks"),
            &rerun::Ellipsoids3D::from_centers_and_radii(
                terrain.rocks.iter().map(|r| v3(r.centre)),
                terrain.rocks.iter().map(|r| r.sphere_radius_m as f32),
            )
            .with_fill_mode(rerun::components::FillMode::Solid)
            .with_colors([rerun::Color::from_rgb(120, 115, 110)]),
        )?;
    }
    Ok(())
}

/// Log a 1-DOF run's displacement and forces under `/plots/{quantity}/1dof/{damper}`.
/// In a 3D recording the reference is drawn in grey beside the 3D legs.
pub fn log_1dof(rec: &RecordingStream, kind: DamperKind, trace: &Trace) -> Result<(), Error> {
    let damper = kind.name();
    log_1dof_series(
        rec,
        &format!("1dof/{damper}"),
        &format!("1-DOF {damper}"),
        Series::Reference,
        trace,
    )
}

/// Log a 1-DOF run's series under `/plots/{quantity}/{group}`, named `name`
/// in the legend and coloured as `look` says.
pub fn log_1dof_series(
    rec: &RecordingStream,
    group: &str,
    name: &str,
    look: Series,
    trace: &Trace,
) -> Result<(), Error> {
    let times: Vec<f64> = trace.samples.iter().map(|s| s.t_s).collect();
    for (quantity, value) in ONE_DOF_QUANTITIES {
        let path = format!("/plots/{quantity}/{group}");
        series(rec, &path, &times, trace.samples.iter().map(value))?;
        label(rec, &path, name, color(look))?;
    }
    Ok(())
}

fn plot(title: &str, quantity: &str) -> ContainerLike {
    TimeSeriesView::new(title)
        .with_origin(format!("/plots/{quantity}"))
        .into()
}

/// One damper's legs of one quantity, with the 1-DOF reference run of the
/// same law beside them where there is one: five series, so that the
/// legend (bottom right) stays clear of the touchdown peaks (top left).
fn per_damper(title: &str, quantity: &str, damper: &str, reference: bool) -> ContainerLike {
    let origin = format!("/plots/{quantity}/{damper}");
    let mut contents = vec!["+ $origin/**".to_string()];
    if reference {
        contents.push(format!("+ /plots/{quantity}/1dof/{damper}"));
    }
    TimeSeriesView::new(format!("{title}: {damper}"))
        .with_origin(origin)
        .with_contents(contents)
        .into()
}

/// What a recording's first view shows.
#[derive(Debug, Clone, Copy)]
pub enum Layout<'a> {
    /// A 3D landing under these laws: the scene, then per law its legs'
    /// spring, total and ground forces with the 1-DOF reference beside
    /// them, the other series in tabs.
    Landing3d { dampers: &'a [&'a str] },
    /// 1-DOF runs only: one plot per quantity.
    Plots,
}

/// The first view a user gets (see [`Layout`]).
pub fn send_blueprint(rec: &RecordingStream, layout: Layout<'_>) -> Result<(), Error> {
    // The other quantities, one tab each.
    let more = || {
        Tabs::new([
            plot("Stroke (m)", "stroke_m"),
            plot("Stroke rate (m/s)", "stroke_rate_mps"),
            plot("Damping coefficient (N s/m)", "damping_Ns_per_m"),
            plot("Vehicle height of CoM (m)", "vehicle/height_m"),
            plot("Vehicle tilt (deg)", "vehicle/tilt_deg"),
            plot(
                "Vehicle vertical velocity (m/s)",
                "vehicle/vertical_velocity_mps",
            ),
            plot("Ground on the hull (kN)", "vehicle/hull_ground_kN"),
        ])
    };
    let root: ContainerLike = match layout {
        Layout::Landing3d { dampers } => {
            let columns = dampers.iter().map(|d| {
                Vertical::new([
                    per_damper("Spring force k s (kN)", "spring_force_kN", d, true),
                    per_damper("Total strut force (kN)", "total_force_kN", d, true),
                    per_damper("Ground normal force (kN)", "ground_normal_kN", d, false),
                ])
                .into()
            });
            let forces = Horizontal::new(columns.collect::<Vec<ContainerLike>>());
            Horizontal::new([
                Spatial3DView::new("Landing (m)")
                    .with_origin("/world")
                    .into(),
                forces.into(),
                more().into(),
            ])
            .with_column_shares([0.36, 0.5, 0.14])
            .into()
        }
        Layout::Plots => {
            let forces = Vertical::new([
                plot("Spring force k s (kN)", "spring_force_kN"),
                plot("Total strut force |k s + c s'| (kN)", "total_force_kN"),
            ]);
            Horizontal::new([forces.into(), more().into()]).into()
        }
    };
    // The scene and plots get the room; the side panels start collapsed.
    let blueprint = Blueprint::new(root)
        .with_blueprint_panel(BlueprintPanel::from_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::from_state(PanelState::Collapsed))
        .with_time_panel(
            TimePanel::new()
                .with_state(PanelState::Collapsed)
                .with_timeline(TIMELINE),
        );
    send_with_legends_top_right(rec, &blueprint).map_err(|e| logged("blueprint", e))
}

/// Any of the errors the blueprint's round trip can give, as text.
fn text(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// Send `blueprint` with every plot's legend in its top right corner: the
/// peaks come in the first half second, top left, and the viewer's default
/// corner (bottom left) covers the curves as they rise. The Rust builder
/// has no setter for a view's `PlotLegend`, so the blueprint is built into
/// memory, a `PlotLegend` is added at each view's blueprint entity (as
/// Rerun's Python API logs it), and the whole is sent on.
fn send_with_legends_top_right(rec: &RecordingStream, blueprint: &Blueprint) -> Result<(), String> {
    use rerun::blueprint::components::Corner2D;
    use rerun::external::re_sdk_types::blueprint::archetypes::PlotLegend;
    use rerun::log::{Chunk, LogMsg, RowId};
    let (scratch, storage) = RecordingStreamBuilder::new("touchdown")
        .memory()
        .map_err(text)?;
    // The same command, the same blueprint: one blueprint id (Rerun draws
    // a random one for each send), and no `log_time` column (its own
    // stream stamps the wall clock) beside the `blueprint` timeline.
    let fixed = |store: &rerun::StoreId| {
        rerun::StoreId::new(
            rerun::StoreKind::Blueprint,
            store.application_id().clone(),
            "touchdown blueprint",
        )
    };
    blueprint
        .send(&scratch, BlueprintActivation::default())
        .map_err(text)?;
    scratch.flush_blocking().map_err(text)?;
    let mut messages = Vec::new();
    let mut activation = None;
    let mut views = Vec::new();
    for msg in storage.take() {
        match msg {
            LogMsg::BlueprintActivationCommand(mut cmd) => {
                cmd.blueprint_id = fixed(&cmd.blueprint_id);
                activation = Some(cmd);
            }
            LogMsg::ArrowMsg(store, arrow) if store.kind() == rerun::StoreKind::Blueprint => {
                let store = fixed(&store);
                let chunk = Chunk::from_arrow_msg(&arrow)
                    .map_err(text)?
                    .timeline_sliced(rerun::time::TimelineName::from_static_str("blueprint"));
                let entity = chunk.entity_path().to_string();
                let is_view = entity.starts_with("/view/") && entity.matches('/').count() == 2;
                if is_view && !views.contains(&(store.clone(), entity.clone())) {
                    views.push((store.clone(), entity));
                }
                messages.push(LogMsg::ArrowMsg(store, chunk.to_arrow_msg().map_err(text)?));
            }
            LogMsg::SetStoreInfo(mut info)
                if info.info.store_id.kind() == rerun::StoreKind::Blueprint =>
            {
                info.info.store_id = fixed(&info.info.store_id);
                messages.push(LogMsg::SetStoreInfo(info));
            }
            _ => {}
        }
    }
    let time =
        rerun::time::TimePoint::default().with(rerun::time::Timeline::new_sequence("blueprint"), 0);
    let legend = PlotLegend::new().with_corner(Corner2D::RightTop);
    for (store, view) in views {
        let chunk = Chunk::builder(format!("{view}/PlotLegend").as_str())
            .with_archetype(RowId::new(), time.clone(), &legend)
            .build()
            .map_err(text)?;
        messages.push(LogMsg::ArrowMsg(store, chunk.to_arrow_msg().map_err(text)?));
    }
    let cmd = activation.ok_or("the blueprint came without its activation")?;
    rec.send_blueprint(messages, cmd);
    Ok(())
}

/// Record 3D landings side by side, one per law (its frames), each with
/// the 1-DOF reference of the same scenario under the same law on the same
/// plots (`reference(kind)`: its trace; none for a law the 1-DOF leg has
/// not got), in the per-law layout.
pub fn record_3d(
    target: &RecordingTarget,
    name: &str,
    model: &ThreeDModel,
    landings: &[(DamperKind, &Vec<Frame>)],
    reference: impl Fn(DamperKind) -> Option<Trace>,
) -> Result<(), Error> {
    let rec = Recording::create(target, name)?;
    let flat = model.terrain.as_plane() == Some(&Plane::FLAT);
    if flat {
        log_ground(rec.stream(), landings.len())?;
    }
    for (slot, (kind, frames)) in landings.iter().enumerate() {
        log_3d(rec.stream(), model, *kind, slot, frames)?;
        if !flat {
            log_terrain(rec.stream(), &format!("/world/{}", kind.name()), model)?;
        }
        if let Some(trace) = reference(*kind) {
            log_1dof(rec.stream(), *kind, &trace)?;
        }
    }
    let dampers: Vec<&str> = landings.iter().map(|(k, _)| k.name()).collect();
    send_blueprint(rec.stream(), Layout::Landing3d { dampers: &dampers })?;
    rec.finish()
}

/// One 1-DOF run to record: its group under `/plots/<quantity>/`, its name
/// in the legend, its damper (for the colour) and its samples.
pub type RecordedRun = (String, String, Series, Trace);

/// Record 1-DOF runs, with the plots-only layout.
pub fn record_1dof(
    target: &RecordingTarget,
    name: &str,
    runs: &[RecordedRun],
) -> Result<(), Error> {
    let rec = Recording::create(target, name)?;
    for (group, label, series, trace) in runs {
        log_1dof_series(rec.stream(), group, label, *series, trace)?;
    }
    send_blueprint(rec.stream(), Layout::Plots)?;
    rec.finish()
}
