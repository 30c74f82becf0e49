"""Licence and provenance of what dist/ ships, as an importer and a user see them: every .fmu's
description (FMPy's reading) states the workspace's version, authors, copyright and licence;
every .fmu and .ssp says which commit it was built from and carries the licences; the Python
package's metadata states the same licence and ships LICENSE."""
import importlib.metadata
import re
import subprocess
import zipfile
import xml.etree.ElementTree as etree

import pytest
from fmpy import read_model_description

from conftest import DIST, ROOT

FMUS = sorted(DIST.rglob("*.fmu"))
SSPS = sorted(DIST.rglob("*.ssp"))
LICENSE = (ROOT / "LICENSE").read_text()
HOLDERS = next(line for line in LICENSE.splitlines() if line.startswith("Copyright"))


def workspace(field):
    """A field of the workspace's [workspace.package] in Cargo.toml (`authors` as its one entry)."""
    text = (ROOT / "Cargo.toml").read_text()
    block = text.split("[workspace.package]", 1)[1].split("\n[", 1)[0]
    return re.search(rf'^{field}\s*=\s*\[?"([^"]*)"', block, re.M).group(1)


def source():
    """What version.txt must say of the source: the commit of the checkout (and whether it had
    changes), or that it was none."""
    git = lambda *args: subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True)
    head, status = git("rev-parse", "--verify", "HEAD"), git("status", "--porcelain")
    if head.returncode != 0:
        return "unknown (not built in a git checkout)"
    changes = " with uncommitted changes" if status.stdout.strip() else ""
    return f"git commit {head.stdout.strip()}{changes}"


def test_dist_holds_every_file():
    # Which FMUs: test_references.py, from the workspace's list.
    assert FMUS and len(SSPS) == 5, "run `cargo run --release -p packaging` first"


@pytest.mark.parametrize("path", FMUS, ids=lambda p: str(p.relative_to(DIST)))
def test_each_fmu_states_version_authors_copyright_and_licence(path):
    md = read_model_description(str(path))
    assert (md.version, md.author) == (workspace("version"), workspace("authors"))
    assert (md.copyright, md.license) == (HOLDERS, workspace("license"))
    assert md.generationDateAndTime is None, "no clock in the build"


@pytest.mark.parametrize("path", FMUS + SSPS, ids=lambda p: str(p.relative_to(DIST)))
def test_each_file_says_its_commit_and_carries_the_licences(path):
    with zipfile.ZipFile(path) as z:
        version = z.read("documentation/version.txt").decode()
        page = z.read("documentation/index.html").decode()
        licences = z.read("documentation/licenses/license.txt").decode()
        names = z.namelist()
    title = f"{path.stem} {workspace('version')}"
    assert version.startswith(f"{title}\nsource: {source()}\n"), f"dist/ is not of this checkout: {version}"
    commit = source().split()[2] if source().startswith("git") else source()
    assert commit in page, "index.html names the commit"
    assert licences.startswith(f"Licences of {title}\n") and licences.endswith(LICENSE)
    folders = {n.split("/")[2] for n in names if n.startswith("documentation/licenses/") and n.count("/") == 3}
    listed = {"-".join(line[2:].split(":")[0].split(" ")) for line in licences.splitlines()
              if line.startswith("- ") and "this project's crate" not in line}
    assert folders == listed and folders, "a folder of licence files for each crate not ours"


@pytest.mark.parametrize("path", SSPS, ids=lambda p: str(p.relative_to(DIST)))
def test_each_system_file_states_version_authors_copyright_and_licence(path):
    with zipfile.ZipFile(path) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
    got = {k: root.get(k) for k in ("fileversion", "author", "copyright", "license")}
    assert got == {"fileversion": workspace("version"), "author": workspace("authors"),
                   "copyright": HOLDERS, "license": workspace("license")}


def test_the_python_package_states_the_licence_and_ships_it():
    meta = importlib.metadata.metadata("flexarm")
    assert meta["License-Expression"] == workspace("license")
    assert meta["Author"] == workspace("authors")
    files = importlib.metadata.files("flexarm")
    shipped = [f for f in files if f.name == "LICENSE" and "dist-info" in str(f)]
    assert shipped and shipped[0].read_text() == LICENSE
