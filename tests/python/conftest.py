"""Shared fixtures: the built executables and a runner for them."""

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("SONARSIM_BUILD_DIR", ROOT / "build"))


@pytest.fixture(scope="session")
def sonarsimd():
    exe = BUILD / "sonarsimd"
    if not exe.exists():
        pytest.fail(f"{exe} is not built; run `make build`")
    return exe


@pytest.fixture(scope="session")
def sonarsimd_osmesa():
    return BUILD / "sonarsimd-osmesa"


@pytest.fixture
def run():
    """Run an executable with arguments; returns the CompletedProcess."""

    def _run(exe, *args, timeout=120):
        return subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, timeout=timeout)

    return _run


@pytest.fixture
def world(tmp_path):
    """Write an SDF world around `models` and return its path."""

    def _world(models="", name="world.sdf"):
        path = tmp_path / name
        path.write_text(
            '<?xml version="1.0"?>\n<sdf version="1.9" xmlns:sonarsim="urn:sonarsim:sdf">'
            f'<world name="w">{models}</world></sdf>\n'
        )
        return path

    return _world
