//! `touchdown merge`: a campaign's shards put back together.

use crate::campaign::{self, summary};
use crate::error::Error;
use crate::sink;

use crate::cli::args::MergeArgs;

pub fn run(args: &MergeArgs) -> Result<bool, Error> {
    args.merged.check(&args.output)?;
    let parts = args
        .files
        .iter()
        .map(|p| Ok((p.display().to_string(), campaign::shard::read_rows(p)?)))
        .collect::<Result<Vec<_>, Error>>()?;
    let rows = campaign::shard::merge(parts)?;
    args.merged.write(&rows)?;
    let summary = summary::summarise(&rows).expect("a merge has rows");
    args.output.emit(
        &summary,
        |s| {
            format!(
                "merged {} files\n{}",
                args.files.len(),
                sink::terminal::campaign_summary(s)
            )
        },
        sink::csv::campaign_summary,
    )?;
    Ok(summary.all_landed())
}
