"""The importers that no package registry installs here: OMSimulator and the FMU Compliance
Checker. Each is found through an environment variable naming its executable, or unpacked once
from its prebuilt tarball in ../shared/tools/ (beside the repository, where this project's
machines keep them; a user's clone has none) into the tools cache, $FLEXARM_TOOLS (default
~/.cache/flexarm-tools, where scripts/setup.sh puts fmi-sim). The tests skip with the reason
where neither exists.

OMSimulator exits 0 even after an FMU answered fmi2Error: a run is judged by its log, the lines
that start with `error:`.
"""
import csv
import os
import pathlib
import subprocess
import sys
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


class OmsRun(NamedTuple):
    log: str
    errors: list
    rows: list  # the result file's rows as dicts, OMSimulator's full names as keys


def omsimulator(exe, path, work, *options, timeout=900):
    """OMSimulator's command line on `path` in the folder `work` (it unpacks there), writing its
    result file there."""
    result = pathlib.Path(work) / "result.csv"
    run = subprocess.run([exe, *options, f"--resultFile={result.name}", str(path)], cwd=work,
                         capture_output=True, text=True, timeout=timeout)
    log = run.stdout + run.stderr
    assert run.returncode == 0, log
    errors = [line for line in log.splitlines() if line.startswith("error:")]
    rows = []
    if result.exists():
        with open(result, newline="") as f:
            rows = list(csv.DictReader(f))
    return OmsRun(log, errors, rows)


# OMSimulator's library through its C API, in a process of its own (an abort in it ends only
# that): import the file, simulate it with what the file says, write result.csv and library.log.
LIBRARY_RUN = """
import ctypes, sys
lib, s = ctypes.CDLL(sys.argv[1]), ctypes.c_char_p
for f in ("oms_setLogFile", "oms_instantiate", "oms_initialize", "oms_simulate", "oms_terminate"):
    getattr(lib, f).argtypes = [s]
lib.oms_importFile.argtypes = [s, ctypes.POINTER(s)]
lib.oms_setResultFile.argtypes = [s, s, ctypes.c_int]
lib.oms_setLogFile(b"library.log")
model = s()
status = [lib.oms_importFile(sys.argv[2].encode(), ctypes.byref(model))]
for call in (lambda m: lib.oms_setResultFile(m, b"result.csv", 1), lib.oms_instantiate,
             lib.oms_initialize, lib.oms_simulate, lib.oms_terminate):
    status.append(call(model.value))
print("statuses", status)
"""


def oms_library(exe):
    """libOMSimulator.so beside the executable (lib/x86_64-linux-gnu/ in OMSimulator's
    installation), or None."""
    library = pathlib.Path(exe).resolve().parents[1] / "lib" / "x86_64-linux-gnu" / "libOMSimulator.so"
    return library if library.exists() else None


def omsimulator_library(exe, path, work):
    """`oms_importFile`, then `oms_simulate` and nothing set, through the library beside the
    executable (lib/x86_64-linux-gnu/ in OMSimulator's installation); None without it."""
    library = oms_library(exe)
    if library is None:
        return None
    run = subprocess.run([sys.executable, "-c", LIBRARY_RUN, str(library), str(path)], cwd=work,
                         capture_output=True, text=True, timeout=900)
    log = run.stdout + run.stderr + (pathlib.Path(work) / "library.log").read_text()
    assert run.returncode == 0 and "statuses [0, 0, 0, 0, 0, 0]" in run.stdout, log
    errors = [line for line in log.splitlines() if "| error:" in line]
    with open(pathlib.Path(work) / "result.csv", newline="") as f:
        return OmsRun(log, errors, list(csv.DictReader(f)))


# Import a file and export it again through the library (OMSimulator's own writer).
LIBRARY_EXPORT = """
import ctypes, sys
lib, s = ctypes.CDLL(sys.argv[1]), ctypes.c_char_p
lib.oms_importFile.argtypes = [s, ctypes.POINTER(s)]
lib.oms_export.argtypes = [s, s]
model = s()
print("statuses", [lib.oms_importFile(sys.argv[2].encode(), ctypes.byref(model)),
                   lib.oms_export(model.value, sys.argv[3].encode())])
"""


def omsimulator_export(exe, path, out, work):
    """The .ssp at `path` imported and exported to `out` by OMSimulator's library; False without
    the library."""
    library = oms_library(exe)
    if library is None:
        return False
    run = subprocess.run([sys.executable, "-c", LIBRARY_EXPORT, str(library), str(path), str(out)], cwd=work,
                         capture_output=True, text=True, timeout=900)
    assert run.returncode == 0 and "statuses [0, 0]" in run.stdout, run.stdout + run.stderr
    return True


def series(rows, name, step):
    """{k: value at k·step} of the column ending in `name`. OMSimulator writes each
    communication point twice (before and after it passes the outputs on); the last row of
    each time is kept."""
    column = name if name in rows[0] else next(c for c in rows[0] if c.endswith("." + name))
    return {int(round(float(r["time"]) / step)): float(r[column]) for r in rows}
