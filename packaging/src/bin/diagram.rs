//! `diagram OUT_DIR SSP...`: draws each system file's diagram from its own geometry (see
//! [`packaging::diagram`]) into `OUT_DIR/<file name>.svg`; `docs/diagrams/` holds those of the
//! shipped FMI 2.0 systems.

use packaging::{report, Error};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let Some((out, ssps)) = args.split_first().filter(|(_, s)| !s.is_empty()) else {
        eprintln!("usage: diagram OUT_DIR SSP [SSP ...]");
        return ExitCode::from(2);
    };
    match ssps.iter().try_for_each(|ssp| draw(out, ssp)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("diagram: error: {}", report(&e));
            ExitCode::FAILURE
        }
    }
}

fn draw(out: &Path, ssp: &Path) -> Result<(), Error> {
    let svg = packaging::diagram::svg(ssp)?;
    let stem = ssp
        .file_stem()
        .ok_or_else(|| Error::NoFileName { path: ssp.into() })?;
    let path = out.join(stem).with_extension("svg");
    std::fs::create_dir_all(out).map_err(|source| fmi_package::Error::CreateDir {
        path: out.into(),
        source,
    })?;
    std::fs::write(&path, svg).map_err(|source| fmi_package::Error::Write {
        path: path.clone(),
        source,
    })?;
    println!("diagram: wrote {}", path.display());
    Ok(())
}
