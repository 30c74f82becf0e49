//! Where an FMU keeps the binary of a platform, derived from the Rust target it is built for:
//! the platform folder under `binaries/` (FMI 2.0 `linux64`, `win64`, `darwin64`, …; FMI 3.0
//! `x86_64-linux`, `x86_64-windows`, `aarch64-darwin`, …), the binary's name there
//! (`<modelIdentifier>.so`, `.dll`, `.dylib`), the file cargo builds a `cdylib` crate into
//! (`lib<crate>.so`, `<crate>.dll`, `lib<crate>.dylib`) and the Rust target an FMI 2.0 platform
//! name given by a user stands for ([`rust_target`]). Stated here once, for the packager, the
//! master that loads FMUs and the tests that load the built libraries; no dependencies, so that
//! any of them may use it.

#![warn(missing_docs)]

/// The Rust target this crate was built for (cargo's `TARGET`): when the tools are built and run
/// here, the host's, which `cargo build` builds the FMUs' libraries for by default.
pub const HOST: &str = env!("FMI_PLATFORM_TARGET");

/// Why a name is no platform FMI names.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Error {
    /// A name that is no Rust target (architecture-vendor-system…).
    NotATarget(String),
    /// A Rust target FMI names no platform for.
    Unnamed(String),
    /// A platform a user named that is neither a Rust target FMI names nor an FMI 2.0 platform
    /// name of [`FMI2_TARGETS`].
    UnknownPlatform(String),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::NotATarget(t) => {
                write!(f, "{t:?} is no Rust target (architecture-vendor-system…)")
            }
            Error::Unnamed(t) => write!(f, "Rust target {t:?}: FMI names no platform for it"),
            Error::UnknownPlatform(p) => write!(
                f,
                "platform {p:?} is neither a Rust target FMI names nor one of {:?}",
                FMI2_TARGETS.map(|t| Platform::of(t).map(|p| p.fmi2()).unwrap_or_default())
            ),
        }
    }
}

impl std::error::Error for Error {}

/// An operating system FMI names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum System {
    Linux,
    Windows,
    Darwin,
}

impl System {
    /// The system's names: FMI 2.0's (the folder's prefix), FMI 3.0's (the tuple's suffix), and
    /// the extension of its shared libraries.
    fn names(self) -> (&'static str, &'static str, &'static str) {
        match self {
            System::Linux => ("linux", "linux", "so"),
            System::Windows => ("win", "windows", "dll"),
            System::Darwin => ("darwin", "darwin", "dylib"),
        }
    }
}

/// A Rust target as FMI sees it: architecture, word size and operating system.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Platform {
    /// FMI 3.0's name of the architecture (`x86_64`, `x86`, `aarch64`, `aarch32`, `riscv64`).
    arch: &'static str,
    /// 32 or 64.
    bits: u8,
    system: System,
}

impl Platform {
    /// The platform of the Rust target `target` (`x86_64-unknown-linux-gnu`,
    /// `x86_64-pc-windows-msvc`, `aarch64-apple-darwin`, …); a target FMI has no name for is an
    /// error naming it.
    pub fn of(target: &str) -> Result<Platform, Error> {
        let unknown = || Error::Unnamed(target.into());
        if target.split('-').count() < 3 {
            return Err(Error::NotATarget(target.into()));
        }
        let (arch, bits) = match target.split('-').next().unwrap_or_default() {
            "x86_64" => ("x86_64", 64),
            "i686" | "i586" => ("x86", 32),
            "aarch64" => ("aarch64", 64),
            a if a.starts_with("arm") || a.starts_with("thumb") => ("aarch32", 32),
            a if a.starts_with("riscv64") => ("riscv64", 64),
            _ => return Err(unknown()),
        };
        let system = if target.contains("-linux") {
            System::Linux
        } else if target.contains("-windows") {
            System::Windows
        } else if target.contains("-apple-darwin") {
            System::Darwin
        } else {
            return Err(unknown());
        };
        Ok(Platform { arch, bits, system })
    }

    /// The platform of [`HOST`].
    pub fn host() -> Result<Platform, Error> {
        Platform::of(HOST)
    }

    /// The FMI 2.0 platform folder: `linux64`, `win32`, `darwin64`, … (FMI 2.0 names the system
    /// and the word size only).
    pub fn fmi2(&self) -> String {
        format!("{}{}", self.system.names().0, self.bits)
    }

    /// The FMI 3.0 platform tuple: `x86_64-linux`, `x86-windows`, `aarch64-darwin`, ….
    pub fn fmi3(&self) -> String {
        format!("{}-{}", self.arch, self.system.names().1)
    }

    /// The shared library's extension: `so`, `dll`, `dylib`.
    pub fn extension(&self) -> &'static str {
        self.system.names().2
    }

    /// The binary's file name in the platform folder of an FMU: `<modelIdentifier>.<extension>`.
    pub fn binary(&self, model_identifier: &str) -> String {
        format!("{model_identifier}.{}", self.extension())
    }

    /// The file cargo builds the `cdylib` of the library crate `name` into: `lib<name>.so`,
    /// `<name>.dll`, `lib<name>.dylib`.
    pub fn cdylib(&self, name: &str) -> String {
        let prefix = if self.system == System::Windows {
            ""
        } else {
            "lib"
        };
        format!("{prefix}{name}.{}", self.extension())
    }
}

/// The Rust target a platform named by a user stands for: a Rust target FMI names
/// (`aarch64-unknown-linux-gnu`) is itself; an FMI 2.0 platform name stands for the first of
/// [`FMI2_TARGETS`] with that name (`linux64`: `x86_64-unknown-linux-gnu`, `win32`:
/// `i686-pc-windows-msvc`). Anything else is an error naming what is accepted.
pub fn rust_target(platform: &str) -> Result<String, Error> {
    if Platform::of(platform).is_ok() {
        return Ok(platform.to_string());
    }
    let fmi2 = |t: &str| Platform::of(t).map(|p| p.fmi2()).unwrap_or_default();
    match FMI2_TARGETS.into_iter().find(|t| fmi2(t) == platform) {
        Some(target) => Ok(target.to_string()),
        None => Err(Error::UnknownPlatform(platform.into())),
    }
}

/// The Rust targets FMI 2.0's platform names stand for in [`rust_target`], one for each of
/// `linux64`, `linux32`, `win64`, `win32`, `darwin64`.
pub const FMI2_TARGETS: [&str; 5] = [
    "x86_64-unknown-linux-gnu",
    "i686-unknown-linux-gnu",
    "x86_64-pc-windows-msvc",
    "i686-pc-windows-msvc",
    "x86_64-apple-darwin",
];

#[cfg(test)]
mod tests {
    use super::*;

    /// Each target with its FMI 2.0 folder, FMI 3.0 folder, binary and cdylib of a model `M`.
    const NAMES: &str = "
        x86_64-unknown-linux-gnu   linux64   x86_64-linux     M.so     libM.so
        i686-unknown-linux-gnu     linux32   x86-linux        M.so     libM.so
        aarch64-unknown-linux-gnu  linux64   aarch64-linux    M.so     libM.so
        x86_64-pc-windows-msvc     win64     x86_64-windows   M.dll    M.dll
        i686-pc-windows-gnu        win32     x86-windows      M.dll    M.dll
        x86_64-apple-darwin        darwin64  x86_64-darwin    M.dylib  libM.dylib
        aarch64-apple-darwin       darwin64  aarch64-darwin   M.dylib  libM.dylib
    ";

    #[test]
    fn each_target_has_its_folders_and_file_names() {
        for row in NAMES.lines().filter(|l| !l.trim().is_empty()) {
            let row: Vec<&str> = row.split_whitespace().collect();
            let p = Platform::of(row[0]).unwrap();
            let names = [p.fmi2(), p.fmi3(), p.binary("M"), p.cdylib("M")];
            assert_eq!(names, row[1..], "{}", row[0]);
        }
    }

    #[test]
    fn a_target_fmi_has_no_name_for_is_refused() {
        for target in [
            "wasm32-unknown-unknown",
            "x86_64-unknown-freebsd",
            "aarch64-apple-ios",
            "x86_64-linux",
            "linux64",
        ] {
            let e = Platform::of(target).unwrap_err();
            assert!(e.to_string().contains(target), "{e}");
        }
    }

    #[test]
    fn the_host_is_the_target_this_was_built_for() {
        use std::env::consts::{DLL_EXTENSION, DLL_PREFIX};
        let host = Platform::host().unwrap();
        assert_eq!(host.cdylib("M"), format!("{DLL_PREFIX}M.{DLL_EXTENSION}"));
        assert_eq!(host.extension(), DLL_EXTENSION);
    }

    #[test]
    fn a_platform_is_a_rust_target_or_an_fmi2_name() {
        assert_eq!(rust_target("linux64").unwrap(), "x86_64-unknown-linux-gnu");
        assert_eq!(rust_target("win32").unwrap(), "i686-pc-windows-msvc");
        assert_eq!(rust_target("darwin64").unwrap(), "x86_64-apple-darwin");
        let arm = "aarch64-apple-darwin";
        assert_eq!(rust_target(arm).unwrap(), arm);
        for unknown in ["x86_64-linux", "win16", "wasm32-unknown-unknown"] {
            let e = rust_target(unknown).unwrap_err().to_string();
            assert!(e.contains(unknown), "{e}");
            assert!(
                e.contains(r#"["linux64", "linux32", "win64", "win32", "darwin64"]"#),
                "{e}"
            );
        }
    }

    #[test]
    fn each_fmi2_name_stands_for_a_target_of_that_name() {
        for target in FMI2_TARGETS {
            let fmi2 = Platform::of(target).unwrap().fmi2();
            assert_eq!(rust_target(&fmi2).unwrap(), target);
        }
    }
}
