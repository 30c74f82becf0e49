"""No module of a workspace crate depends on itself through others: the modules' `use` paths
(`super::…`, `crate::…`, outside test modules) form no cycle. Edges to a module's own ancestors
are left out (a parent declares and re-exports its children)."""
import re

import pytest

from conftest import ROOT

PATH = re.compile(r"\b(super|crate)((?:::[A-Za-z_]\w*)+)")
GROUP = re.compile(r"\b(super|crate)::\{([^}]*)\}")


def modules(src):
    """Module path (tuple of names) -> its file, for a crate's source tree."""
    found = {}
    for file in src.rglob("*.rs"):
        parts = list(file.relative_to(src).with_suffix("").parts)
        if parts[-1] == "mod":
            parts.pop()
        found[() if parts in (["lib"], ["main"]) else tuple(parts)] = file
    return found


def resolve(base, names, known):
    """The deepest known module along `base` + `names`."""
    path = tuple(base)
    for name in names:
        if path + (name,) not in known:
            break
        path += (name,)
    return path


def uses(module, file, known):
    """The modules `module` names in its code (test modules and comments left out)."""
    text = re.sub(r"//.*", "", file.read_text().split("#[cfg(test)]")[0])
    base = lambda kind: module[:-1] if kind == "super" else ()
    out = {resolve(base(k), p.split("::")[1:], known) for k, p in PATH.findall(text)}
    for kind, group in GROUP.findall(text):
        out |= {resolve(base(kind), [i.strip().split("::")[0]], known) for i in group.split(",")}
    return {m for m in out if m != module[: len(m)]}


def cycle(src):
    """One cycle of the crate's module graph, or None."""
    known = modules(src)
    graph = {m: uses(m, f, known) for m, f in known.items()}
    state, stack = {}, []

    def visit(m):
        state[m] = "open"
        stack.append(m)
        for n in sorted(graph.get(m, ())):
            if state.get(n) == "open":
                return stack[stack.index(n):] + [n]
            if n not in state and (found := visit(n)):
                return found
        stack.pop()
        state[m] = "done"
        return None

    return next((c for m in sorted(graph) if m not in state and (c := visit(m))), None)


def crates():
    """The workspace's members (Cargo.toml's `members = [...]`) that have a source tree."""
    block = re.search(r"members\s*=\s*\[(.*?)\]", (ROOT / "Cargo.toml").read_text(), re.S)
    members = re.findall(r'"([^"]+)"', block.group(1))
    return [m for m in members if (ROOT / m / "src").is_dir()]


@pytest.mark.parametrize("crate", crates())
def test_no_module_cycles(crate):
    found = cycle(ROOT / crate / "src")
    assert found is None, f"{crate}: " + " -> ".join("::".join(m) or "crate" for m in found)


def test_a_cycle_is_found(tmp_path):
    (tmp_path / "a.rs").write_text("use super::b::X;\n")
    (tmp_path / "b.rs").write_text("use crate::{a::Y};\n")
    (tmp_path / "c.rs").write_text("#[cfg(test)]\nuse super::a::Z;\n")
    (tmp_path / "lib.rs").write_text("mod a; mod b; mod c;\n")
    assert cycle(tmp_path) == [("a",), ("b",), ("a",)]
    (tmp_path / "b.rs").write_text("// use super::a::Y;\n")
    assert cycle(tmp_path) is None
