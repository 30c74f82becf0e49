"""No module of a workspace crate depends on itself through others: the paths its code names
(`use` trees and paths in expressions, outside test code) form no cycle.

Each crate root (`lib.rs`, `main.rs`, `bin/*.rs`) is a crate of its own, its modules those its
`mod name;` declarations reach (a `#[cfg(test)]` item, such as a `mod tests;`, is left out with
all it declares; an inline `mod x { … }` is read as part of its file). A path names a module
from `crate::`, `self::`, `super::` or a child module's name; a name a module imports (`use`,
`pub` or not: its descendants see both) leads on to the module that defines it, so a module that
names a re-export depends on the re-exported module too. Edges to a module's own ancestors are
left out (a parent declares and re-exports its children), but not those through them.

And the crates' dependencies point down: the exporter's layer (the platform names, the exporter,
its build half, its packager) and the solvers depend on no crate of the workspace above them, so
that a third party's model needs only them."""
import re
import tomllib

import pytest

from conftest import ROOT

# Comments, string and char literals (one pass, so that each hides the others' markers).
LEXEME = re.compile(
    r"//[^\n]*|/\*.*?\*/|\bb?r(#*)\".*?\"\1|b?\"(?:\\.|[^\"\\])*\"|b?'(?:\\.|[^'\\])'", re.S
)
TEST_ITEM = re.compile(r"#\[cfg\(test\)\]")
ATTRIBUTE = re.compile(r"\s*#!?\[[^\]]*\]")
USE = re.compile(r"\buse\s+([^;]+);")
MOD = re.compile(r"\bmod\s+([A-Za-z_]\w*)\s*;")
PATH = re.compile(r"(?<![\w:])\$?[A-Za-z_]\w*(?:\s*::\s*[A-Za-z_]\w*)+")
DEFINES = r"\b(?:fn|struct|enum|union|const|static|type|trait|mod|macro_rules!)\s+{}\b"


def code(file):
    """The file's code: comments and literals emptied, `#[cfg(test)]` items cut out."""
    text = LEXEME.sub(lambda m: " " if m.group(0)[0] == "/" else '""', file.read_text())
    while found := TEST_ITEM.search(text):
        end = found.end()
        while attribute := ATTRIBUTE.match(text, end):
            end = attribute.end()
        depth = 0
        for end in range(end, len(text)):
            depth += {"(": 1, "[": 1, "{": 1, ")": -1, "]": -1, "}": -1}.get(text[end], 0)
            if depth == 0 and text[end] in ";}":
                break
        text = text[: found.start()] + text[end + 1 :]
    return text


def top_level(text, pattern):
    """The matches of `pattern` outside any braces (a module's own items, not a function's)."""
    depth = lambda at: text.count("{", 0, at) - text.count("}", 0, at)
    return [m for m in pattern.finditer(text) if depth(m.start()) == 0]


def flatten(tree, prefix=()):
    """A `use` tree as (path, name bound) pairs: `a::{self, b as c, d::*}` -> (a, a), (a::b, c),
    (a::d::*, *)."""
    tree = re.sub(r"\s*(::|[{},])\s*", r"\1", tree.strip()).lstrip(":")
    head, brace, rest = tree.partition("{")
    if not brace:
        path, _, alias = tree.partition(" as ")
        segments = [*prefix, *path.split("::")]
        if segments[-1] == "self" and len(segments) > 1:
            segments.pop()
        return [(segments, alias.strip() or segments[-1])]
    prefix = [*prefix, *(s for s in head.split("::") if s)]
    out, depth, start, body = [], 0, 0, rest[:-1]
    for i, char in enumerate(body + ","):
        depth += {"{": 1, "}": -1}.get(char, 0)
        if char == "," and depth == 0:
            if item := body[start:i]:
                out += flatten(item, prefix)
            start = i + 1
    return out


class Crate:
    """One crate's modules (path tuple -> code) and the names each imports."""

    def __init__(self, root):
        self.code, self.imports, self.globs = {}, {}, {}
        self.read((), root, root.parent)

    def read(self, module, file, folder):
        text = code(file)
        self.code[module] = text
        self.imports[module], self.globs[module] = {}, []
        for use in top_level(text, USE):
            for path, name in flatten(use.group(1)):
                if name == "*":
                    self.globs[module].append(path[:-1])
                else:
                    self.imports[module][name] = path
        for name in (m.group(1) for m in top_level(text, MOD)):
            for child in (folder / f"{name}.rs", folder / name / "mod.rs"):
                if child.is_file():
                    self.read(module + (name,), child, folder / name)
                    break

    def modules(self, module, path, seen=frozenset()):
        """The modules `path`, named in `module`, leads to: the deepest one it walks, and where
        the item it then names comes from if that module imports it."""
        if (module, tuple(path)) in seen or not path:
            return set()
        seen = seen | {(module, tuple(path))}
        first, rest = path[0].lstrip("$"), path[1:]
        if first == "crate":
            base = ()
        elif first == "self":
            base = module
        elif first == "super":
            base = module[:-1]
            while rest and rest[0] == "super":
                base, rest = base[:-1], rest[1:]
        elif module + (first,) in self.code:
            base, rest = module, path
        elif first in self.imports[module]:
            return self.modules(module, self.imports[module][first] + rest, seen)
        else:
            return set()  # another crate, or a local name
        while rest and base + (rest[0],) in self.code:
            base, rest = base + (rest[0],), rest[1:]
        found = {base}
        if rest:
            item, after = rest[0], rest[1:]
            if item in self.imports[base]:
                found |= self.modules(base, self.imports[base][item] + after, seen)
            elif item != "*" and not re.search(DEFINES.format(item), self.code[base]):
                for glob in self.globs[base]:
                    found |= self.modules(base, glob + rest, seen)
        return found

    def uses(self, module):
        """The modules `module`'s code depends on, its own ancestors left out."""
        text = self.code[module]
        paths = [p for use in USE.finditer(text) for p, _ in flatten(use.group(1))]
        for named in PATH.finditer(USE.sub(";", text)):
            paths.append(re.sub(r"\s+", "", named.group(0)).split("::"))
        out = set().union(*(self.modules(module, p) for p in paths))
        return {m for m in out if m != module[: len(m)]}

    def cycle(self):
        """One cycle of the module graph, or None."""
        graph = {m: self.uses(m) for m in self.code}
        state, stack = {}, []

        def visit(m):
            state[m] = "open"
            stack.append(m)
            for n in sorted(graph[m]):
                if state.get(n) == "open":
                    return stack[stack.index(n) :] + [n]
                if n not in state and (found := visit(n)):
                    return found
            stack.pop()
            state[m] = "done"
            return None

        return next((c for m in sorted(graph) if m not in state and (c := visit(m))), None)


def roots(src):
    """A source tree's crate roots: the library, the binary, the binaries of `bin/`."""
    found = [src / "lib.rs", src / "main.rs", *sorted((src / "bin").glob("*.rs"))]
    return [f for f in found + sorted((src / "bin").glob("*/main.rs")) if f.is_file()]


def cycle(src):
    """One cycle in the module graph of any of the tree's crates, or None."""
    return next((c for root in roots(src) if (c := Crate(root).cycle())), None)


def workspace():
    """The root manifest's `[workspace]` table."""
    return tomllib.loads((ROOT / "Cargo.toml").read_text())["workspace"]


def crates():
    """The workspace's members (`members = [...]`, globs expanded as cargo does) that have a
    source tree."""
    members = [m.relative_to(ROOT).as_posix()
               for pattern in workspace()["members"] for m in sorted(ROOT.glob(pattern))]
    return [m for m in members if (ROOT / m / "src").is_dir()]


def test_the_member_globs_find_each_models_crate_and_nothing_else():
    found = crates()
    for crate in ("fmus", "fmus/FlexibleArm", "fmus/ValveSchedule", "examples/pneumatic-spring"):
        assert crate in found
    assert not [c for c in found if c.startswith("fmus/") and not c.split("/")[1][0].isupper()]


def exported_models():
    """The workspace packages that build an FMU's binary: a cdylib that uses fmi-export."""
    for crate in crates():
        manifest = tomllib.loads((ROOT / crate / "Cargo.toml").read_text())
        cdylib = "cdylib" in manifest.get("lib", {}).get("crate-type", [])
        if cdylib and "fmi-export" in manifest.get("dependencies", {}):
            yield manifest["package"]["name"]


def test_every_exported_model_is_listed_once_for_the_packaging():
    listed = [f["package"] for f in workspace()["metadata"]["fmus"]]
    assert sorted(listed) == sorted(set(listed)), "each once"
    assert sorted(exported_models()) == sorted(listed), \
        "each FMU's crate has its line in the root Cargo.toml's [workspace.metadata] fmus"


# Each crate that knows no model, and the workspace crates it may depend on (any kind).
MODEL_FREE = {
    "fmi-platform": set(),
    "fmi-export-build": set(),
    "fmi-export": set(),
    "fmi-package": {"fmi-platform", "fmi-export", "fmi-export-build"},
    "solvers": set(),
}


def workspace_dependencies(crate):
    """The workspace crates `crate`'s Cargo.toml names, in any dependency table."""
    manifest = tomllib.loads((ROOT / crate / "Cargo.toml").read_text())
    tables = ("dependencies", "build-dependencies", "dev-dependencies")
    return {name for t in tables for name, spec in manifest.get(t, {}).items()
            if isinstance(spec, dict) and "path" in spec}


@pytest.mark.parametrize("crate", sorted(MODEL_FREE))
def test_the_model_free_crates_depend_on_no_crate_above_them(crate):
    above = workspace_dependencies(crate) - MODEL_FREE[crate]
    assert not above, f"{crate} depends on {sorted(above)}"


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


# How the parent `m` re-exports `B` of its child `b`, and how its child `a` then names it.
REEXPORTS = [
    "pub use b::B;",
    "pub use self::b::{B, C};",
    "pub(crate) use crate::m::b::{self as bee, B};",
    "pub use b::*;",
    "use b::B as B;",
]
NAMINGS = [
    "pub struct A(pub super::B);",
    "use super::{B};",
    "use crate::m::B;",
    "fn f() { crate::m::B::new(); }",
]


@pytest.mark.parametrize("reexport", REEXPORTS)
@pytest.mark.parametrize("naming", NAMINGS)
def test_a_cycle_through_a_reexport_is_found(tmp_path, reexport, naming):
    (tmp_path / "lib.rs").write_text("pub mod m;\n")
    (tmp_path / "m").mkdir()
    # A test module declared first hides nothing that follows it.
    (tmp_path / "m" / "mod.rs").write_text(f"#[cfg(test)]\nmod tests;\nmod a;\nmod b;\n{reexport}")
    (tmp_path / "m" / "tests.rs").write_text("use super::a::A;\nuse super::b::B;\n")
    (tmp_path / "m" / "a.rs").write_text(f"{naming}\n")
    (tmp_path / "m" / "b.rs").write_text("use super::a::A;\npub struct B(A);\npub struct C;\n")
    assert cycle(tmp_path) == [("m", "b"), ("m", "a"), ("m", "b")]
    (tmp_path / "m" / "b.rs").write_text("pub struct B;\npub struct C;\n")
    assert cycle(tmp_path) is None


def test_every_crate_root_is_read_with_the_modules_it_declares(tmp_path):
    (tmp_path / "lib.rs").write_text("pub mod a;\npub mod b;\n")
    (tmp_path / "a.rs").write_text("use crate::b::B;\n")
    (tmp_path / "b.rs").write_text("pub struct B;\n")
    (tmp_path / "main.rs").write_text("mod c;\nmod d;\n")
    (tmp_path / "c.rs").write_text("use crate::d::D;\npub struct C;\n")
    (tmp_path / "d.rs").write_text("pub struct D(crate::c::C);\n")
    assert Crate(tmp_path / "lib.rs").code.keys() == {(), ("a",), ("b",)}
    assert Crate(tmp_path / "lib.rs").cycle() is None
    assert Crate(tmp_path / "main.rs").code.keys() == {(), ("c",), ("d",)}
    assert cycle(tmp_path) == [("c",), ("d",), ("c",)]
