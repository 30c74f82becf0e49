//! Which source a packaging run shipped: the git commit of the workspace, and whether the
//! working tree differed from it. No clock: the same commit gives the same words, so the same
//! bytes.

use std::fmt;
use std::path::Path;
use std::process::Command;

/// The source the files were built from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Source {
    /// A git commit; `modified`: the working tree had changes (or new files) not committed.
    Commit { id: String, modified: bool },
    /// Not a git checkout, or no git to ask.
    Unknown,
}

impl Source {
    /// The source of the workspace at `dir`.
    pub fn of(dir: &Path) -> Source {
        let git = |args: &[&str]| {
            let out = Command::new("git")
                .arg("-C")
                .arg(dir)
                .args(args)
                .output()
                .ok()?;
            out.status
                .success()
                .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
        };
        match (
            git(&["rev-parse", "--verify", "HEAD"]),
            git(&["status", "--porcelain"]),
        ) {
            (Some(id), Some(status)) => Source::Commit {
                id,
                modified: !status.is_empty(),
            },
            _ => Source::Unknown,
        }
    }
}

impl fmt::Display for Source {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Source::Commit {
                id,
                modified: false,
            } => write!(f, "git commit {id}"),
            Source::Commit { id, modified: true } => {
                write!(f, "git commit {id} with uncommitted changes")
            }
            Source::Unknown => write!(f, "unknown (not built in a git checkout)"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn git(dir: &Path, args: &[&str]) {
        let status = Command::new("git")
            .arg("-C")
            .arg(dir)
            .args(["-c", "user.name=t", "-c", "user.email=t@example.org"])
            .args(args)
            .status()
            .expect("git runs");
        assert!(status.success(), "git {args:?}");
    }

    #[test]
    fn a_checkout_is_its_commit_and_says_when_it_was_changed() {
        let dir = tempfile::tempdir().unwrap();
        assert_eq!(Source::of(dir.path()), Source::Unknown);
        assert_eq!(
            Source::Unknown.to_string(),
            "unknown (not built in a git checkout)"
        );
        git(dir.path(), &["init", "-q"]);
        std::fs::write(dir.path().join("a.rs"), "fn a() {}").unwrap();
        git(dir.path(), &["add", "a.rs"]);
        git(dir.path(), &["commit", "-q", "-m", "a"]);
        let Source::Commit { id, modified } = Source::of(dir.path()) else {
            panic!("a checkout is a commit");
        };
        assert!(!modified);
        assert!(
            id.len() == 40 && id.chars().all(|c| c.is_ascii_hexdigit()),
            "{id}"
        );
        assert_eq!(
            Source::of(dir.path()).to_string(),
            format!("git commit {id}")
        );
        std::fs::write(dir.path().join("b.rs"), "fn b() {}").unwrap();
        let changed = Source::of(dir.path());
        assert_eq!(
            changed.to_string(),
            format!("git commit {id} with uncommitted changes")
        );
    }
}
