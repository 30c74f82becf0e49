"""The importers that no package registry installs here: OMSimulator and the FMU Compliance
Checker. Each is found through an environment variable naming its executable, or unpacked once
from its prebuilt tarball in ../shared/tools/ (beside the repository, where this project's
machines keep them; a user's clone has none) into the tools cache, $FLEXARM_TOOLS (default
~/.cache/flexarm-tools, where scripts/setup.sh puts fmi-sim). The tests skip with the reason
where neither exists.
"""
import os
import pathlib
import tarfile
import tempfile
from typing import NamedTuple

ROOT = pathlib.Path(__file__).resolve().parents[2]
SHARED = ROOT.parent / "shared" / "tools"
CACHE = pathlib.Path(os.environ.get("FLEXARM_TOOLS", pathlib.Path.home() / ".cache" / "flexarm-tools"))


class Tool(NamedTuple):
    name: str
    env: str
    tarball: str
    executable: str  # inside the tarball


OMSIMULATOR = Tool("OMSimulator", "OMSIMULATOR", "omsimulator-linux64.tar.xz", "oms-install/bin/OMSimulator")
FMUCHECK = Tool("the FMU Compliance Checker", "FMUCHECK", "fmuchk-linux64.tar.xz", "fmuchk-install/fmuCheck.linux64")


def find(tool):
    """(the executable, None), or (None, why it is missing)."""
    given = os.environ.get(tool.env)
    if given:
        ok = os.path.isfile(given) and os.access(given, os.X_OK)
        return (given, None) if ok else (None, f"{tool.env}={given} is not an executable file")
    unpacked = CACHE / tool.executable
    if not unpacked.exists():
        archive = SHARED / tool.tarball
        if not archive.exists():
            return None, (f"{tool.name}: not found; set {tool.env} to its executable, or put "
                          f"{tool.tarball} into {SHARED}")
        unpack(archive)
    return str(unpacked), None


def unpack(archive):
    """The tarball into the cache, through a folder beside it, so that a run cut short leaves
    no half-unpacked tool."""
    CACHE.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=CACHE) as tmp, tarfile.open(archive) as tar:
        tar.extractall(tmp, filter="data")
        for top in pathlib.Path(tmp).iterdir():
            if not (CACHE / top.name).exists():
                top.rename(CACHE / top.name)
