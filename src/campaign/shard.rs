//! Running one campaign on many machines: `--shard I/N` lands a fixed,
//! contiguous share of the samples, and merging the shards' rows gives
//! exactly the rows (and so the summary) of one run on one machine.

use super::LandingRow;
use crate::damper::DamperKind;
use crate::description::campaign::ROW_INPUTS;
use crate::description::inputs;
use crate::error::{Error, Origin};
use crate::field::{Bound, Field};
use std::ops::Range;
use std::path::Path;
use std::str::FromStr;

/// Shard `index` of `count` (`I/N` on the command line, 0 <= I < N): the
/// indices a Slurm job array or a Kubernetes Indexed Job hands out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// The whole campaign.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// This shard's samples: shard I of N gets [I S / N, (I + 1) S / N).
    pub fn samples(&self, samples: usize) -> Range<usize> {
        let at = |i: usize| (i as u128 * samples as u128 / self.count as u128) as usize;
        at(self.index)..at(self.index + 1)
    }
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let usage = "give I/N with 0 <= I < N, e.g. 0/4 (Slurm: $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT)";
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("`{s}` is not I/N; {usage}"))?;
        let parse = |v: &str| {
            v.trim()
                .parse::<usize>()
                .map_err(|_| format!("`{s}`: `{v}` is not a whole number; {usage}"))
        };
        let (index, count) = (parse(i)?, parse(n)?);
        if count == 0 || index >= count {
            return Err(format!("`{s}` is out of range; {usage}"));
        }
        Ok(Shard { index, count })
    }
}

/// Read the rows a `batch --rows` run wrote.
pub fn read_rows(path: &Path) -> Result<Vec<LandingRow>, Error> {
    crate::rows::read_records(
        path,
        "touchdown batch --rows",
        |headers, record| {
            let mut row: LandingRow = record
                .deserialize(Some(headers))
                .map_err(|e| e.to_string())?;
            // The other dispersed inputs: the columns named by an input's
            // key beyond the ten every row has.
            for (key, text) in headers.iter().zip(record.iter()) {
                let Some(input) = inputs::find(key).filter(|i| !ROW_INPUTS.contains(&i.key)) else {
                    continue;
                };
                let x = text
                    .parse::<f64>()
                    .map_err(|e| format!("column {key}: `{text}`: {e}"))?;
                row.inputs.push((input.key, x));
            }
            Ok(row)
        },
        |i, row| {
            check_row(
                row,
                &Origin::File(format!("{} row {}", path.display(), i + 1)),
            )
        },
    )
}

/// A figure a landing can report: finite and not negative.
const fn figure(column: &'static str, unit: &'static str) -> Field {
    Field::new(column, "", unit).min(Bound::Closed(0.0))
}

/// A row read back passes the checks a fresh landing's inputs pass (each
/// under its CSV column's name), and its figures are finite: a NaN, an
/// infinity or a stroke of -5 is an edited or corrupt file, not a landing.
fn check_row(r: &LandingRow, origin: &Origin) -> Result<(), Error> {
    let row_inputs = [
        r.velocity_mps,
        r.tilt_deg,
        r.tilt_azimuth_deg,
        r.drift_mps,
        r.drift_azimuth_deg,
        r.ground_stiffness_n_per_m,
        r.mu,
        r.mass_kg,
        r.slope_deg,
        r.slope_azimuth_deg,
    ];
    let columns = ROW_INPUTS
        .iter()
        .zip(row_inputs)
        .chain(r.inputs.iter().map(|(k, x)| (k, *x)))
        .map(|(key, x)| (inputs::find(key).expect("an input's key").keyed(), x));
    let figures = [
        (figure("peak_spring_n", "N"), r.peak_spring_n),
        (figure("peak_total_n", "N"), r.peak_total_n),
        (figure("max_stroke_m", "m"), r.max_stroke_m),
        (Field::new("peak_decel_g", "", "g"), r.peak_decel_g),
    ];
    for (field, value) in columns.chain(figures) {
        field.check(value, origin)?;
    }
    figure("settle_s", "s").check_opt(r.settle_s, origin)?;
    figure("max_crushed_m", "m").check_opt(r.max_crushed_m, origin)?;
    Field::new("min_nozzle_clearance_m", "", "m").check_opt(r.min_nozzle_clearance_m, origin)?;
    figure("peak_secondary_n", "N").check_opt(r.peak_secondary_n, origin)?;
    Ok(())
}

/// The shard count N under which each file's samples are exactly one shard
/// of N (shard I of N lands [I S / N, (I + 1) S / N)), the smallest if
/// several are: how the run was split, read back from what it left.
fn shard_count(ranges: &[Range<usize>], samples: usize) -> Option<usize> {
    let is_a_shard = |r: &Range<usize>, count: usize| {
        let index = (r.start as u128 * count as u128).div_ceil(samples.max(1) as u128) as usize;
        index < count && Shard { index, count }.samples(samples) == *r
    };
    (1..=samples.min(1 << 16)).find(|&n| ranges.iter().all(|r| is_a_shard(r, n)))
}

/// Samples `gap` of a campaign of `samples` are in no file: named as the
/// shards of the run's split that hold them, where the files show it.
fn missing(gap: Range<usize>, samples: usize, ranges: &[Range<usize>]) -> Error {
    let what = if gap.len() == 1 {
        format!("sample {} of {samples} is missing", gap.start)
    } else {
        format!(
            "samples {} to {} of {samples} are missing",
            gap.start,
            gap.end - 1
        )
    };
    let shards = shard_count(ranges, samples).and_then(|count| {
        let holding: Vec<usize> = (0..count)
            .filter(|&index| {
                let r = Shard { index, count }.samples(samples);
                !r.is_empty() && r.start < gap.end && gap.start < r.end
            })
            .collect();
        // Only when the gap is exactly those shards' samples.
        let covered = holding
            .iter()
            .map(|&index| Shard { index, count }.samples(samples).len())
            .sum::<usize>();
        (covered == gap.len()).then(|| {
            let named: Vec<String> = holding.iter().map(|i| format!("{i}/{count}")).collect();
            let (s, was, it) = if named.len() == 1 {
                ("", "was", "it")
            } else {
                ("s", "were", "them")
            };
            let indices: Vec<String> = holding.iter().map(usize::to_string).collect();
            format!(
                "shard{s} {} (--shard {}) did not finish or {was} left out; rerun {it} and \
                 merge again",
                indices.join(", "),
                named.join(", --shard ")
            )
        })
    });
    let next = if gap.end < samples {
        format!(" (the next present is {})", gap.end)
    } else {
        String::new()
    };
    Error::Usage(format!(
        "{what}{next}: {}",
        shards.unwrap_or_else(
            || "a shard is missing or did not finish; rerun it and merge again".into()
        )
    ))
}

/// Put shards' rows back together in sample order, checking that they are
/// the parts of one campaign (same name, seed, size and model), that no
/// sample comes twice and that none is missing.
pub fn merge(parts: Vec<(String, Vec<LandingRow>)>) -> Result<Vec<LandingRow>, Error> {
    let Some(first) = parts
        .iter()
        .flat_map(|(_, rows)| rows.first())
        .next()
        .cloned()
    else {
        return Err(Error::Usage("no rows to merge: the files are empty".into()));
    };
    let identity = |r: &LandingRow| (r.campaign.clone(), r.seed, r.samples, r.model, r.engine);
    let engine = |r: &LandingRow| r.engine.map_or(String::new(), |e| format!(" on {e}"));
    for (name, rows) in &parts {
        if let Some(r) = rows.iter().find(|r| identity(r) != identity(&first)) {
            return Err(Error::Usage(format!(
                "{name}: sample {} is from campaign `{}` (seed {}, {} samples, model {}{}), \
                 but {} is from `{}` (seed {}, {} samples, model {}{}); merge only the shards of one run",
                r.sample,
                r.campaign,
                r.seed,
                r.samples,
                r.model.name(),
                engine(r),
                parts[0].0,
                first.campaign,
                first.seed,
                first.samples,
                first.model.name(),
                engine(&first)
            )));
        }
    }
    // One run disperses the same inputs in every row.
    let dispersed = |r: &LandingRow| r.inputs.iter().map(|&(k, _)| k).collect::<Vec<_>>();
    for (name, rows) in &parts {
        if let Some(r) = rows.iter().find(|r| dispersed(r) != dispersed(&first)) {
            let list = |keys: Vec<&str>| match keys.is_empty() {
                true => "none beyond the ten".to_string(),
                false => keys.join(", "),
            };
            return Err(Error::Usage(format!(
                "{name}: sample {} disperses other inputs ({}) than {} ({}); merge only the \
                 shards of one run",
                r.sample,
                list(dispersed(r)),
                parts[0].0,
                list(dispersed(&first))
            )));
        }
    }
    // One run's setup in every row: the same name, seed and size can hold
    // another vehicle, scenario, dispersion or law set (rows written before
    // the column carry none, and merge only with their like).
    for (name, rows) in &parts {
        if let Some(r) = rows.iter().find(|r| r.setup != first.setup) {
            let setup = |s: &str| match s.is_empty() {
                true => "none: written by an earlier touchdown".to_string(),
                false => s.to_string(),
            };
            return Err(Error::Usage(format!(
                "{name}: sample {} was landed in another setup of campaign `{}` than {} (setup \
                 {} against {}: its vehicle, scenario, dispersions or laws differ); merge only \
                 the shards of one run, landed from the same files and flags",
                r.sample,
                r.campaign,
                parts[0].0,
                setup(&r.setup),
                setup(&first.setup)
            )));
        }
    }
    // Each file's samples [first, last + 1), to name a missing shard by.
    let ranges: Vec<Range<usize>> = parts
        .iter()
        .filter_map(|(_, rows)| {
            let lo = rows.iter().map(|r| r.sample).min()?;
            let hi = rows.iter().map(|r| r.sample).max()?;
            Some(lo..hi + 1)
        })
        .collect();
    let mut rows: Vec<(usize, LandingRow)> = parts
        .into_iter()
        .flat_map(|(_, rows)| rows)
        .enumerate()
        .collect();
    // Stable on (sample, position read): a sample's laws keep their order.
    rows.sort_by_key(|(i, r)| (r.sample, *i));
    let rows: Vec<LandingRow> = rows.into_iter().map(|(_, r)| r).collect();
    // Its laws, each once: a duplicated row is a repeat, not another law.
    let mut first_laws: Vec<DamperKind> = Vec::new();
    for r in rows.iter().filter(|r| r.sample == first.sample) {
        if !first_laws.contains(&r.damper) {
            first_laws.push(r.damper);
        }
    }
    let per_sample = first_laws.len();
    let reference_laws: Vec<DamperKind> = rows
        .iter()
        .take_while(|r| r.sample == rows[0].sample)
        .map(|r| r.damper)
        .collect();
    let mut expected = 0;
    for group in rows.chunk_by(|a, b| a.sample == b.sample) {
        let sample = group[0].sample;
        if sample >= first.samples {
            return Err(Error::Usage(format!(
                "sample {sample} is past the end of a campaign of {} samples (0..={}): \
                 the file was edited, or is not from this run",
                first.samples,
                first.samples.saturating_sub(1)
            )));
        }
        if sample != expected {
            return Err(missing(expected..sample, first.samples, &ranges));
        }
        let laws: Vec<_> = group.iter().map(|r| r.damper).collect();
        let repeated = (1..laws.len()).any(|i| laws[..i].contains(&laws[i]));
        if repeated || group.len() > per_sample {
            return Err(Error::Usage(format!(
                "sample {sample} comes more than once ({} rows for {per_sample} laws): a shard \
                 was given twice, or shards of different runs were mixed",
                group.len()
            )));
        }
        if group.len() < per_sample {
            return Err(Error::Usage(format!(
                "sample {sample} has {} of its {per_sample} landings: a rows file was cut \
                 short (its run did not finish, or the disk filled) or edited; rerun that \
                 shard and merge again",
                group.len()
            )));
        }
        // Every sample lands under the campaign's laws, sample 0's.
        let group_laws: Vec<_> = group.iter().map(|r| r.damper).collect();
        if group_laws != reference_laws {
            let names = |l: &[DamperKind]| l.iter().map(|d| d.name()).collect::<Vec<_>>();
            return Err(Error::Usage(format!(
                "sample {sample} lands under {:?}, sample 0 under {:?}: every sample of a \
                 campaign lands under the same laws; the file was edited, or shards of different \
                 runs were mixed",
                names(&group_laws),
                names(&reference_laws)
            )));
        }
        expected += 1;
    }
    if expected != first.samples {
        return Err(missing(expected..first.samples, first.samples, &ranges));
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_the_samples_once() {
        for samples in [1, 7, 10, 1000] {
            for count in 1..=8 {
                let mut next = 0;
                for index in 0..count {
                    let r = Shard { index, count }.samples(samples);
                    assert_eq!(r.start, next);
                    next = r.end;
                }
                assert_eq!(next, samples);
            }
        }
        assert_eq!("2/4".parse::<Shard>(), Ok(Shard { index: 2, count: 4 }));
        // The split read back from the files present: shards 0, 1 and 3 of
        // 4 over 8 samples are no split into fewer.
        assert_eq!(shard_count(&[0..2, 2..4, 6..8], 8), Some(4));
        assert_eq!(shard_count(&[0..3, 3..7], 7), Some(2));
        assert_eq!(shard_count(&[0..3, 4..7], 7), None);
        let said = missing(4..6, 8, &[0..2, 2..4, 6..8]).to_string();
        assert!(said.contains("shard 2 (--shard 2/4)"), "{said}");
        let said = missing(2..6, 8, &[0..2, 6..8]).to_string();
        assert!(
            said.contains("shards 1, 2 (--shard 1/4, --shard 2/4)"),
            "{said}"
        );
        for bad in ["4/4", "1", "a/2", "0/0", "-1/3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
