//! `check-contract FMU...`: checks packaged FMUs against the interface contract
//! (`docs/contract.json`). Exit status 0 when every contract variable is declared with the right
//! causality, type, unit and enumeration items; 1 with one line per breach otherwise.

use packaging::contract::Contract;
use packaging::{report, Error};
use std::process::ExitCode;

fn main() -> ExitCode {
    let paths: Vec<String> = std::env::args().skip(1).collect();
    if paths.is_empty() {
        eprintln!("usage: check-contract FMU [FMU ...]");
        return ExitCode::from(2);
    }
    match check(&paths) {
        Ok(0) => ExitCode::SUCCESS,
        Ok(_) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("check-contract: error: {}", report(&e));
            ExitCode::FAILURE
        }
    }
}

/// Prints every breach and the summary line; returns how many there were.
fn check(paths: &[String]) -> Result<usize, Error> {
    let contract = Contract::ours()?;
    let mut problems = 0;
    for path in paths {
        for p in contract.check_fmu(path.as_ref())? {
            println!("{p}");
            problems += 1;
        }
    }
    println!("contract: {problems} problem(s) in {} FMU(s)", paths.len());
    Ok(problems)
}
