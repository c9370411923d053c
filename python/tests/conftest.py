"""pytest setup: run from the repository root (the scenes' relative paths), and find
the `popup` CLI binary to compare against (POPUP_BIN, else target/release/popup, else
target/debug/popup)."""

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True)
def at_root(monkeypatch):
    monkeypatch.chdir(ROOT)


@pytest.fixture(scope="session")
def cli():
    candidates = [os.environ.get("POPUP_BIN"), ROOT / "target/release/popup", ROOT / "target/debug/popup"]
    for c in candidates:
        if c and Path(c).is_file():
            binary = str(c)
            break
    else:
        pytest.skip("no popup binary: build it with cargo build --release")

    def run(*args, check=True):
        p = subprocess.run([binary, *map(str, args)], cwd=ROOT, capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"popup {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
        return p

    def start(*args):
        """Starts `popup ARGS` and returns the process (for `finish`)."""
        return subprocess.Popen([binary, *map(str, args)], cwd=ROOT, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)

    def finish(proc):
        """Waits for a process from `start`; fails on a nonzero exit."""
        _, err = proc.communicate()
        if proc.returncode != 0:
            raise AssertionError(f"popup {' '.join(proc.args[1:])}: exit {proc.returncode}\n{err}")

    run.start, run.finish = start, finish
    return run
