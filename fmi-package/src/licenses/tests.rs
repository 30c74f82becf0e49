//! Where a crate's licence texts are found, and the folder written from them.

use super::*;

fn meta(name: &str, dir: &Path, source: Option<&str>) -> Package {
    Package {
        name: name.into(),
        id: name.into(),
        version: "1.2.3".into(),
        license: Some("MIT OR Apache-2.0".into()),
        license_file: None,
        authors: vec!["Ann Example <ann@example.org>".into()],
        repository: Some("https://example.org/ann/crate".into()),
        source: source.map(String::from),
        manifest_path: dir.join("Cargo.toml"),
        targets: Vec::new(),
    }
}

const REGISTRY: Option<&str> = Some("registry+https://github.com/rust-lang/crates.io-index");

fn write(dir: &Path, files: &[&str]) {
    std::fs::create_dir_all(dir).unwrap();
    for f in files {
        std::fs::write(dir.join(f), format!("text of {f}")).unwrap();
    }
}

#[test]
fn the_licence_files_are_found_by_name_in_any_case() {
    let dir = tempfile::tempdir().unwrap();
    let files = [
        "LICENSE-MIT",
        "license-apache.md",
        "COPYING",
        "NOTICE",
        "UNLICENSE",
        "Licence.txt",
        "README.md",
        "Cargo.toml",
    ];
    write(dir.path(), &files);
    std::fs::create_dir(dir.path().join("licenses-dir-is-no-file")).unwrap();
    let found: Vec<String> = licence_files(dir.path())
        .unwrap()
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    let want = [
        "COPYING",
        "LICENSE-MIT",
        "Licence.txt",
        "NOTICE",
        "UNLICENSE",
        "license-apache.md",
    ];
    assert_eq!(found, want);
}

#[test]
fn a_crate_without_a_licence_file_is_refused_by_name_unless_supplied() {
    let tmp = tempfile::tempdir().unwrap();
    let (root, package, supplements) = (
        tmp.path().join("ws"),
        tmp.path().join("registry/bare-1.2.3"),
        tmp.path().join("ws/licenses"),
    );
    write(&package, &["Cargo.toml", "README.md"]);
    let bare = meta("bare", &package, REGISTRY);
    let e = texts(&bare, &root, &[&supplements])
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("bare 1.2.3 ships no licence file"), "{e}");
    assert!(e.contains("https://example.org/ann/crate"), "{e}");
    assert!(e.contains("bare-1.2.3"), "{e}");
    write(
        &supplements.join("bare-1.2.3"),
        &["LICENSE-MIT", "ORIGIN.txt"],
    );
    let want = vec![
        supplements.join("bare-1.2.3/LICENSE-MIT"),
        supplements.join("bare-1.2.3/ORIGIN.txt"),
    ];
    assert_eq!(
        texts(&bare, &root, &[&supplements]).unwrap(),
        Texts::Files(want)
    );
    write(&package, &["LICENSE"]);
    let own = vec![package.join("LICENSE")];
    assert_eq!(
        texts(&bare, &root, &[&supplements]).unwrap(),
        Texts::Files(own),
        "the package's own files come first"
    );
}

#[test]
fn the_workspace_crates_are_under_its_licence_and_a_licence_file_is_found() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("ws");
    write(&root.join("model"), &["Cargo.toml"]);
    let ours = meta("model", &root.join("model"), None);
    assert_eq!(texts(&ours, &root, &[&root]).unwrap(), Texts::Workspace);
    let elsewhere = tmp.path().join("vendored");
    write(&elsewhere, &["Cargo.toml", "docs.txt"]);
    let mut vendored = meta("vendored", &elsewhere, None);
    assert!(
        texts(&vendored, &root, &[&root]).is_err(),
        "a path crate outside the workspace is not ours"
    );
    vendored.license_file = Some("docs.txt".into());
    let named = vec![elsewhere.join("docs.txt")];
    assert_eq!(
        texts(&vendored, &root, &[&root]).unwrap(),
        Texts::Files(named)
    );
}

#[test]
fn the_folder_lists_every_crate_and_holds_their_files() {
    let tmp = tempfile::tempdir().unwrap();
    write(tmp.path(), &["LICENSE-MIT", "LICENSE-APACHE"]);
    let crate_of = |name: &str, texts| Crate {
        id: CrateId {
            name: name.into(),
            version: "1.2.3".into(),
        },
        license: Some("MIT OR Apache-2.0".into()),
        authors: vec!["Ann Example <ann@example.org>".into()],
        repository: None,
        texts,
    };
    let files = vec![
        tmp.path().join("LICENSE-APACHE"),
        tmp.path().join("LICENSE-MIT"),
    ];
    let (ours, theirs) = (
        crate_of("model", Texts::Workspace),
        crate_of("dep", Texts::Files(files)),
    );
    let entries = entries("Licences of M 1.0", &[&theirs, &ours], "OUR LICENCE\n").unwrap();
    let names: Vec<&str> = entries.iter().map(|e| e.name.as_str()).collect();
    let want = [
        "licenses/dep-1.2.3/LICENSE-APACHE",
        "licenses/dep-1.2.3/LICENSE-MIT",
        "licenses/license.txt",
    ];
    assert_eq!(names, want);
    assert_eq!(entries[1].bytes, b"text of LICENSE-MIT");
    let index = String::from_utf8(entries[2].bytes.clone()).unwrap();
    assert!(index.starts_with("Licences of M 1.0\n"), "{index}");
    let lines = [
        "- dep 1.2.3: MIT OR Apache-2.0; dep-1.2.3/LICENSE-APACHE, dep-1.2.3/LICENSE-MIT\n    by Ann Example <ann@example.org>\n",
        "- model 1.2.3: MIT OR Apache-2.0; this project's crate, under LICENSE (at the end)\n",
    ];
    for line in lines {
        assert!(index.contains(line), "{line} in {index}");
    }
    assert!(index.ends_with(
        "LICENSE (this project's)\n{RULE}\n\nOUR LICENCE\n"
            .replace("{RULE}", RULE)
            .as_str()
    ));
}
