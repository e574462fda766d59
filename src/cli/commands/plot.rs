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
    std::fs::create_dir_all(&args.out).map_err(|source| Error::Write {
        path: args.out.clone(),
        source,
    })?;
    let figures = sink::plot::figures(&vehicle, &scenario, rows.as_deref())?;
    for (name, svg) in &figures {
        let path = args.out.join(name);
        sink::write_atomic(&path, svg.as_bytes())?;
        println!("{}", path.display());
    }
    Ok(())
}
