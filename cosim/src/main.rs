//! `flexarm-cosim`: runs scenarios through FMUs (placeholder until the master lands).
fn main() {}
