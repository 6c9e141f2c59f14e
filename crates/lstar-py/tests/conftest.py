"""Shared fixtures: the real data (LSTAR_DATA) and the `lstar` command-line binary."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
IN_CI = os.environ.get("CI") == "true"


def _missing(what: str):
    """Skips on a developer machine; fails in CI, where everything must be there."""
    if IN_CI:
        pytest.fail(f"{what} (required when CI=true)")
    pytest.skip(what)


@pytest.fixture(scope="session")
def data() -> Path:
    value = os.environ.get("LSTAR_DATA")
    if not value or not Path(value, "dem").is_dir():
        _missing("LSTAR_DATA is not set to the real-data folder")
    return Path(value)


@pytest.fixture(scope="session")
def jacksboro() -> Path:
    """The DEM shipped in the repository (needs no LSTAR_DATA)."""
    return ROOT / "crates/lstar-cli/assets/jacksboro_fault_dem.asc"


@pytest.fixture(scope="session")
def cli():
    """Runs the `lstar` binary built by cargo (LSTAR_BIN, or the newest of target/{release,debug})."""
    candidates = [Path(os.environ["LSTAR_BIN"])] if os.environ.get("LSTAR_BIN") else []
    candidates += [ROOT / "target/release/lstar", ROOT / "target/debug/lstar"]
    found = [p for p in candidates if p.is_file()]
    if not found:
        _missing("no lstar binary: run `cargo build -p lstar-cli` first")
    binary = found[0] if os.environ.get("LSTAR_BIN") else max(found, key=lambda p: p.stat().st_mtime)

    def run(*args: str, check_json: bool = True):
        proc = subprocess.run([str(binary), *map(str, args)], capture_output=True, text=True)
        if check_json:
            assert proc.returncode in (0, 1), proc.stderr
            return json.loads(proc.stdout)
        return proc

    return run
