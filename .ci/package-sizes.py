#!/usr/bin/env python3
"""Size check of the packaged crates (run after `cargo package` / `cargo publish --dry-run`).

Reads the newest `target/package/**/<name>-<version>.crate` of the workspace's packages, prints its compressed size,
file count and largest file, and fails when a crate exceeds MAX_CRATE bytes compressed or ships a file larger
than MAX_FILE bytes (the bundled font of capillary-cases, ~0.7 MB, is the largest intended file). Needs Python >= 3.11.
"""
import pathlib
import sys
import tarfile
import tomllib

ROOT = pathlib.Path(__file__).resolve().parent.parent
MAX_CRATE = 2 * 1024 * 1024
MAX_FILE = 1024 * 1024


def main() -> int:
    ws = tomllib.loads((ROOT / "Cargo.toml").read_text(encoding="utf-8"))
    version = ws["workspace"]["package"]["version"]
    names = [ws["package"]["name"]] + sorted(
        tomllib.loads((p / "Cargo.toml").read_text(encoding="utf-8"))["package"]["name"]
        for pat in ws["workspace"]["members"]
        for p in ROOT.glob(pat)
        if (p / "Cargo.toml").is_file()
    )
    bad = []
    for name in names:
        # `cargo package` leaves them in target/package/, `cargo publish --dry-run` in a subfolder of it
        found = sorted((ROOT / "target" / "package").rglob(f"{name}-{version}.crate"), key=lambda p: p.stat().st_mtime)
        if not found:
            bad.append(f"target/package/**/{name}-{version}.crate missing (run cargo package first)")
            continue
        crate = found[-1]
        with tarfile.open(crate, "r:gz") as t:
            files = [m for m in t.getmembers() if m.isfile()]
        big = max(files, key=lambda m: m.size)
        size = crate.stat().st_size
        print(f"{name}: {size / 1024:.0f} KiB compressed, {len(files)} files, largest {big.name} ({big.size / 1024:.0f} KiB)")
        if size > MAX_CRATE:
            bad.append(f"{name}: {size} bytes compressed > {MAX_CRATE}")
        bad += [f"{name}: ships {m.name} of {m.size} bytes > {MAX_FILE}" for m in files if m.size > MAX_FILE]
    for b in bad:
        print(f"package-sizes: {b}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
