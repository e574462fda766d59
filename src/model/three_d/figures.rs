//! The figures of a 3D landing, from its frames: per leg and for the
//! vehicle as a whole.

use super::linkage::Member;
use super::{Frame, ThreeDModel, stability, tilt_deg_of};
use crate::damper::DamperKind;
use crate::metrics::{
    EnergyAudit, LegMetrics, MemberMetrics, SETTLE_RATE_MPS, SETTLE_STROKE_M, VehicleMetrics,
    reached_end_stop,
};
use crate::model::LandingRun;
use crate::units::GRAVITY;

/// Past this tilt the booster is falling over (deg).
pub const TIP_OVER_DEG: f64 = 60.0;

/// The first sample from which `at_rest` holds to the end.
fn rest_from(frames: &[Frame], at_rest: impl Fn(&Frame) -> bool) -> Option<f64> {
    let still = frames.iter().rev().take_while(|f| at_rest(f)).count();
    (still > 0).then(|| frames[frames.len() - still].t_s)
}

fn max(it: impl Iterator<Item = f64>) -> f64 {
    it.fold(f64::NEG_INFINITY, f64::max)
}

fn leg_at_rest(frame: &Frame, i: usize, final_stroke: f64) -> bool {
    let s = &frame.legs[i].state;
    s.stroke_rate.abs() < SETTLE_RATE_MPS && (s.stroke - final_stroke).abs() < SETTLE_STROKE_M
}

pub fn figures(
    model: &ThreeDModel,
    frames: &[Frame],
    audit: EnergyAudit,
    damper: DamperKind,
    (c_min, c_max): (f64, f64),
    hull_modelled: bool,
) -> LandingRun {
    let last = frames.last().expect("a run has frames");
    let final_strokes: Vec<f64> = last.legs.iter().map(|l| l.state.stroke).collect();
    let legs = (0..model.legs())
        .map(|i| {
            let leg = |f: &Frame| f.legs[i];
            let max_stroke = max(frames.iter().map(|f| leg(f).state.stroke));
            LegMetrics {
                peak_spring_n: max(frames.iter().map(|f| leg(f).force.spring_n)),
                peak_total_n: max(frames.iter().map(|f| leg(f).force.total_n().abs())),
                max_stroke_m: max_stroke,
                settle_s: rest_from(frames, |f| leg_at_rest(f, i, final_strokes[i])),
                touchdown_s: frames.iter().find(|f| leg(f).in_contact).map(|f| f.t_s),
                // A mechanism's legs carry side loads through their joints,
                // which they do not report.
                peak_side_load_n: model
                    .linkage
                    .is_none()
                    .then(|| max(frames.iter().map(|f| leg(f).side_load_n))),
                peak_ground_normal_n: Some(max(frames.iter().map(|f| leg(f).ground_normal_n))),
                // On its stop at any sample, or at the limit between two.
                bottomed_out: Some(
                    frames.iter().any(|f| {
                        leg(f)
                            .force
                            .on_compression_stop(leg(f).state.stroke, model.stroke_limit_m)
                    }) || reached_end_stop(max_stroke, model.stroke_limit_m),
                ),
                crushed_m: last.legs[i].crushed_m,
                // The engine's law knows its table: [`super::land`] fills it.
                crush_left_m: None,
            }
        })
        .collect();
    let dt = model.dt_s;
    let peak_decel = max(frames.windows(2).map(|w| {
        (w[1].com_velocity.z - w[0].com_velocity.z) / (w[1].t_s - w[0].t_s).max(dt * 1e-9)
    }));
    let tip_over_s = frames
        .iter()
        .find(|f| f.tilted_past(TIP_OVER_DEG))
        .map(|f| f.t_s);
    // A disc on the body's axis `below` its base's centre, per sample.
    let discs = |below: f64, radius: f64| -> Vec<_> {
        frames
            .iter()
            .map(|f| {
                let axis = f.pose.rotation * crate::model::three_d::Vector::Z;
                (f.pose.translation - axis * below, axis, radius)
            })
            .collect()
    };
    let min_base_clearance_m = model
        .terrain
        .least_disc_clearance(&discs(0.0, model.body_radius_m));
    // The nozzle's exit: a disc on the axis, below the hip plane.
    let nozzle = model.nozzle.map(|n| discs(n.exit_below_m, n.exit_radius_m));
    let nozzle_contact_s = nozzle.as_ref().and_then(|discs| {
        let touching = |&(c, a, r): &(_, _, f64)| {
            model
                .terrain
                .disc_clearance(c, a, r, f64::MIN_POSITIVE)
                .is_some_and(|gap| gap <= 0.0)
        };
        discs.iter().position(touching).map(|k| frames[k].t_s)
    });
    let hull = frames.iter().find(|f| f.hull_normal_n > 0.0);
    let final_margin = stability::margin(model, last);
    let start = frames[0].pose.translation;
    let end = last.pose.translation;
    let vehicle = VehicleMetrics {
        peak_decel_g: peak_decel / GRAVITY,
        final_tilt_deg: last.tilt_deg(),
        // The arc cosine falls as its argument rises: the greatest tilt is
        // the least uprightness's.
        max_tilt_deg: tilt_deg_of(
            frames
                .iter()
                .map(Frame::uprightness)
                .fold(f64::INFINITY, f64::min),
        ),
        tipped_over: tip_over_s.is_some(),
        tip_over_s,
        settle_s: rest_from(frames, |f| {
            f.com_velocity.length() < SETTLE_RATE_MPS
                && (0..model.legs()).all(|i| leg_at_rest(f, i, final_strokes[i]))
        }),
        slide_m: (end.x - start.x).hypot(end.y - start.y),
        end_s: last.t_s,
        outcome: stability::outcome(model, frames, tip_over_s.is_some(), final_margin),
        min_stability_margin_m: frames
            .iter()
            .filter_map(|f| stability::margin(model, f))
            .reduce(f64::min),
        final_stability_margin_m: final_margin,
        min_base_clearance_m,
        min_nozzle_clearance_m: nozzle
            .as_ref()
            .map(|discs| model.terrain.least_disc_clearance(discs)),
        nozzle_contact_s,
        hull_contact_s: hull.map(|f| f.t_s),
        hull_peak_force_n: hull.map(|_| max(frames.iter().map(|f| f.hull_normal_n))),
        hull_modelled,
        left_terrain_leg: model.leg_off_terrain(last),
        energy: audit,
    };
    LandingRun {
        damper,
        c_min_ns_per_m: c_min,
        c_max_ns_per_m: c_max,
        legs,
        carried_mass_kg: model.body_mass_kg / model.legs() as f64,
        gravity_m_per_s2: model.gravity_m_per_s2,
        vehicle: Some(vehicle),
        force_limit: None,
        members: members(model, frames),
    }
}

/// Each strut of a mechanism gear: its peak force, its stroke each way,
/// what it crushed and absorbed, and the stroke it has left.
fn members(model: &ThreeDModel, frames: &[Frame]) -> Vec<MemberMetrics> {
    let (Some(linkage), Some(last)) = (&model.linkage, frames.last()) else {
        return Vec::new();
    };
    (0..last.members.len())
        .map(|j| {
            let at = |f: &Frame| f.members[j];
            let end = at(last);
            let limit = match end.member {
                Member::Secondary(_) => linkage.secondary.as_ref().map_or(0.0, |s| s.compression_m),
                Member::Primary | Member::Strut => model.stroke_limit_m,
            };
            let push = max(frames.iter().map(|f| at(f).force.total_n()));
            let pull = max(frames.iter().map(|f| -at(f).force.total_n()));
            let max_stroke = max(frames.iter().map(|f| at(f).stroke_m)).max(0.0);
            MemberMetrics {
                leg: end.leg,
                member: end.member,
                peak_force_n: if push >= pull { push } else { -pull },
                max_stroke_m: max_stroke,
                max_stretch_m: max(frames.iter().map(|f| -at(f).stroke_m)).max(0.0),
                crushed_m: end.crushed_m,
                stroke_left_m: limit - end.crushed_m.map_or(max_stroke, |[c, _]| c),
                absorbed_j: end.absorbed_j,
                bottomed: end.bottomed,
            }
        })
        .collect()
}
