"""scripts/lib/libclang.sh finds libclang as bindgen (clang-sys) does: libclang.so, libclang-*.so
or either with a version suffix, and never libclang-cpp, which Debian's llvm ships on its own
(a new machine with only libclang-cpp.so.14 must get libclang-dev installed)."""
import subprocess

import pytest

from conftest import ROOT


def found(folder):
    script = f'source "{ROOT}/scripts/lib/libclang.sh"; find_libclang "$1"'
    out = subprocess.run(["bash", "-c", script, "bash", str(folder)], capture_output=True, text=True, check=True)
    return sorted(line.rsplit("/", 1)[-1] for line in out.stdout.split())


def folder_with(tmp_path, *names):
    for name in names:
        (tmp_path / name).write_bytes(b"\x7fELF")
    return tmp_path


def test_libclang_cpp_alone_is_not_libclang(tmp_path):
    assert found(folder_with(tmp_path, "libclang-cpp.so.14", "libclang-cpp.so")) == []


@pytest.mark.parametrize("name", ["libclang.so", "libclang.so.1", "libclang-14.so", "libclang-14.so.1"])
def test_each_name_bindgen_loads_is_found(tmp_path, name):
    assert found(folder_with(tmp_path, "libclang-cpp.so.14", name)) == [name]


def test_a_missing_folder_finds_nothing(tmp_path):
    assert found(tmp_path / "absent") == []
