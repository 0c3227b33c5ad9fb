#!/usr/bin/env python3
"""Remove cargo's extracted copies of this workspace's packages (registry/src/*/<name>-<version> and
registry/cache/*/<name>-<version>.crate) so that `cargo publish --dry-run` verifies each crate against the sibling
packages built from this tree, not against copies left by an earlier run in a persistent cargo home. Also removes the
target directory's `package/` folder and the dev-profile fingerprints of these packages: cargo treats registry
packages as immutable, so the copies it compiled for an earlier dry-run (in `target/debug`) are reused even when
the packaged sources changed."""
import glob
import json
import os
import shutil
import subprocess

home = os.environ.get("CARGO_HOME") or os.path.join(os.path.expanduser("~"), ".cargo")
meta = json.loads(
    subprocess.run(
        ["cargo", "metadata", "--no-deps", "--format-version", "1", "--locked"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
)
removed = 0
for pkg in meta["packages"]:
    stem = f"{pkg['name']}-{pkg['version']}"
    for d in glob.glob(os.path.join(home, "registry", "src", "*", stem)):
        shutil.rmtree(d)
        removed += 1
    for f in glob.glob(os.path.join(home, "registry", "cache", "*", stem + ".crate")):
        os.remove(f)
        removed += 1
for pkg in meta["packages"]:
    for d in glob.glob(os.path.join(meta["target_directory"], "debug", ".fingerprint", pkg["name"] + "-*")):
        shutil.rmtree(d)
        removed += 1
package_dir = os.path.join(meta["target_directory"], "package")
if os.path.isdir(package_dir):
    shutil.rmtree(package_dir)
    removed += 1
print(f"cleared {removed} stale packaged copies and fingerprints of {len(meta['packages'])} workspace packages")
