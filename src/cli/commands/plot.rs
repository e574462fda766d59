//! `touchdown plot`: the study's figures as SVG files.

use crate::campaign;
use crate::error::Error;
use crate::sink;

use crate::cli::args::PlotArgs;

pub fn run(args: &PlotArgs) -> Result<(), Error> {
    let (scenario, vehicle, _) =
        crate::cli::args::one_dof_landing(&args.scenario, &args.vehicle, "plot")?;
    let rows = args
        .rows
        .as_ref()
        .map(|p| campaign::shard::read_rows(p))
        .transpose()?;
    sink::check_folder(&args.out, "--out")?;
    let figures = sink::plot::figures(&vehicle, &scenario, rows.as_deref())?;
    // Every figure or none.
    let mut staged = sink::Staged::default();
    staged.folder(&args.out)?;
    for (name, svg) in &figures {
        staged.add(&args.out.join(name), svg.as_bytes())?;
    }
    for path in staged.commit()? {
        println!("{}", path.display());
    }
    Ok(())
}
