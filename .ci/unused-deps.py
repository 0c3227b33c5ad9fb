#!/usr/bin/env python3
"""Unused-dependency check for every package of the workspace (the root and crates/*).

A dependency counts as used when its crate name (the dependency key, `-` read as `_`) appears as a path
(`name::`), in a `use name` / `extern crate name` item, or in a `name!` macro call, in the sources of the
targets that can see it: [dependencies] in src/, examples/, tests/, benches/ and build.rs; [dev-dependencies] in
those except build.rs; [build-dependencies] in build.rs. Deliberately unused entries go in the package's
`[package.metadata.unused-deps] ignored = [...]` with a comment saying why. A [workspace.dependencies] entry
that no member inherits is reported too. Exits 1 and lists each unused
dependency otherwise. Needs Python >= 3.11 (tomllib) and nothing else.
"""
import pathlib
import re
import sys
import tomllib

ROOT = pathlib.Path(__file__).resolve().parent.parent


def sources(pkg: pathlib.Path, dirs: list[str]) -> str:
    text = []
    for d in dirs:
        p = pkg / d
        if p.is_file():
            text.append(p.read_text(encoding="utf-8"))
        elif p.is_dir():
            text.extend(f.read_text(encoding="utf-8") for f in sorted(p.rglob("*.rs")))
    return "\n".join(text)


def main() -> int:
    ws = tomllib.loads((ROOT / "Cargo.toml").read_text(encoding="utf-8"))
    members = [ROOT] + sorted(
        p for pat in ws["workspace"]["members"] for p in ROOT.glob(pat) if (p / "Cargo.toml").is_file()
    )
    sections = {
        "dependencies": ["src", "examples", "tests", "benches", "build.rs"],
        "dev-dependencies": ["src", "examples", "tests", "benches"],
        "build-dependencies": ["build.rs"],
    }
    unused, checked = [], 0
    inherited = set()
    for pkg in members:
        manifest = tomllib.loads((pkg / "Cargo.toml").read_text(encoding="utf-8"))
        meta = manifest.get("package", {}).get("metadata", {}).get("unused-deps", {})
        ignored = set(meta.get("ignored", []))
        for section, dirs in sections.items():
            deps = manifest.get(section, {})
            if not deps:
                continue
            text = sources(pkg, dirs)
            for key, spec in deps.items():
                checked += 1
                if isinstance(spec, dict) and spec.get("workspace"):
                    inherited.add(key)
                ident = re.escape(key.replace("-", "_"))
                used = re.search(
                    rf"\b{ident}\s*::|\buse\s+{ident}\b|\bextern\s+crate\s+{ident}\b|\b{ident}!", text
                )
                if not used and key not in ignored:
                    unused.append(f"{pkg.relative_to(ROOT) or '.'}/Cargo.toml [{section}] {key}")
    for key in ws.get("workspace", {}).get("dependencies", {}):
        if key not in inherited:
            unused.append(f"Cargo.toml [workspace.dependencies] {key} (no member uses it)")
    for u in unused:
        print(f"unused dependency: {u}")
    print(f"unused-deps: {checked} dependency entries checked in {len(members)} packages, {len(unused)} unused")
    return 1 if unused else 0


if __name__ == "__main__":
    sys.exit(main())
