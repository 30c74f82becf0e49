//! The Rust target this crate is built for, as `FMI_PLATFORM_TARGET` (see `HOST`).

fn main() {
    let target = std::env::var("TARGET").expect("cargo sets TARGET for build scripts");
    println!("cargo:rustc-env=FMI_PLATFORM_TARGET={target}");
    println!("cargo:rerun-if-changed=build.rs");
}
