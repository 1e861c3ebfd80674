#!/usr/bin/env python3
"""Escape unit brackets in Rust doc comments so rustdoc does not read them as intra-doc links.

``/// speed [m/s]`` makes rustdoc look for an item ``m/s`` and warn about a broken link; written
``/// speed \\[m/s\\]`` it renders the same and links nothing. This script rewrites, in the ``///``
and ``//!`` comments of the given files or folders (``*.rs``, recursively), every ``[...]`` that is
not a link into ``\\[...\\]``. It leaves alone:

* links: ``[`Foo`]``, ``[text](url)``, ``[text][ref]``, ``[ref]: url`` definitions, and ``[Foo]`` or
  ``[a::b]`` when ``Foo`` / ``b`` is the name of an item defined in the same crate (``struct``,
  ``enum``, ``fn``, ``trait``, ``type``, ``const``, ``static``, ``mod``, ``macro_rules!``, enum
  variants are not collected: write those as ``[`Enum::Variant`]``);
* code: inline code spans (backticks) and fenced code blocks;
* brackets already escaped.

Usage: ``python scripts/escape_doc_units.py [--check] PATH...``; ``--check`` changes nothing and
exits 1 when a file would change (for CI). Idempotent.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

DOC = re.compile(r"^(\s*//[/!])(.*)$")
ITEM = re.compile(
    r"\b(?:struct|enum|fn|trait|type|const|static|mod|union)\s+([A-Za-z_][A-Za-z0-9_]*)"
    r"|macro_rules!\s*([A-Za-z_][A-Za-z0-9_]*)"
)
PATH = re.compile(r"^(?:[A-Za-z_][A-Za-z0-9_]*::)*([A-Za-z_][A-Za-z0-9_]*)(?:\(\)|!)?$")


def crate_root(path: Path) -> Path:
    """The folder holding the ``Cargo.toml`` nearest above ``path`` (or ``path``'s folder)."""
    for parent in [path, *path.parents]:
        if (parent / "Cargo.toml").is_file():
            return parent
    return path.parent


def item_names(root: Path) -> set[str]:
    """Names of the items defined anywhere in the crate at ``root``."""
    names: set[str] = set()
    for f in root.rglob("*.rs"):
        if "target" in f.parts:
            continue
        for m in ITEM.finditer(f.read_text(encoding="utf-8")):
            names.add(m.group(1) or m.group(2))
    return names


def _matching(text: str, i: int) -> int:
    """Index of the ``]`` that closes the ``[`` at ``i`` (nesting, skipping code spans), or -1."""
    depth, j = 0, i
    while j < len(text):
        c = text[j]
        if c == "`":
            k = text.find("`", j + 1)
            if k < 0:
                return -1
            j = k
        elif c == "\\":
            j += 1
        elif c == "[":
            depth += 1
        elif c == "]":
            depth -= 1
            if depth == 0:
                return j
        j += 1
    return -1


def escape_text(text: str, items: set[str]) -> str:
    """Escape the non-link brackets of one line of doc text (outside code spans)."""
    if re.match(r"^\s*\[[^\]]+\]:\s", text):  # a reference-link definition
        return text
    out: list[str] = []
    i = 0
    while i < len(text):
        c = text[i]
        if c == "`":  # copy a code span unchanged
            k = text.find("`", i + 1)
            if k < 0:
                out.append(text[i:])
                break
            out.append(text[i : k + 1])
            i = k + 1
            continue
        if c == "\\" and i + 1 < len(text):
            out.append(text[i : i + 2])
            i += 2
            continue
        if c != "[":
            out.append(c)
            i += 1
            continue
        j = _matching(text, i)
        if j < 0:
            out.append(c)
            i += 1
            continue
        inner = text[i + 1 : j]
        after = text[j + 1 : j + 2]
        before = text[i - 1] if i > 0 else ""
        m = PATH.match(inner.strip())
        is_link = (
            inner.startswith("`")
            or after in ("(", "[")
            or before == "]"
            or (m is not None and m.group(1) in items)
        )
        if is_link:
            # keep the link; still escape brackets inside its text, e.g. [speed [m/s]](url)
            out.append("[" + escape_text(inner, items) + "]")
        else:
            out.append("\\[" + escape_text(inner, items) + "\\]")
        i = j + 1
    return "".join(out)


def escape_source(source: str, items: set[str]) -> str:
    """Escape the unit brackets in every doc comment of a Rust source text."""
    lines = source.split("\n")
    fenced = False
    for k, line in enumerate(lines):
        m = DOC.match(line)
        if m is None:
            fenced = False
            continue
        prefix, text = m.group(1), m.group(2)
        if text.strip().startswith("```"):
            fenced = not fenced
            continue
        if fenced:
            continue
        lines[k] = prefix + escape_text(text, items)
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Rewrite (or with ``--check``, report) the files; returns the exit status."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("paths", nargs="+", type=Path, help="Rust files or folders (searched for *.rs)")
    ap.add_argument("--check", action="store_true", help="change nothing; exit 1 if a file would change")
    args = ap.parse_args(argv)
    files: list[Path] = []
    for p in args.paths:
        files += sorted(p.rglob("*.rs")) if p.is_dir() else [p]
    cache: dict[Path, set[str]] = {}
    changed = []
    for f in files:
        root = crate_root(f.resolve().parent)
        items = cache.setdefault(root, item_names(root))
        old = f.read_text(encoding="utf-8")
        new = escape_source(old, items)
        if new != old:
            changed.append(f)
            if not args.check:
                f.write_text(new, encoding="utf-8")
    verb = "would change" if args.check else "changed"
    for f in changed:
        print(f"{verb} {f}")
    return 1 if args.check and changed else 0


if __name__ == "__main__":
    sys.exit(main())
