"""The notebook-style example runs headless on the real DEM and draws a PNG."""

import os
import subprocess
import sys

from conftest import ROOT


def test_route_and_surface_example(data, tmp_path):
    out = tmp_path / "routes.png"
    proc = subprocess.run(
        [sys.executable, str(ROOT / "examples/python/route_and_surface.py"), str(out)],
        capture_output=True, text=True, env={**os.environ, "LSTAR_DATA": str(data), "MPLBACKEND": "Agg"},
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert "fan: " in proc.stdout and "surface: " in proc.stdout and f"wrote {out}" in proc.stdout
    assert "corridor: " in proc.stdout and " cells within 5 % of the optimum " in proc.stdout
    png = out.read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 50_000  # a real picture, not a blank
