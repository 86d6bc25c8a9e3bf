"""The engine, the image built from docker/Dockerfile, and containers of it (make docker-test).

Nothing here skips: without an engine, or with a build that fails, every test fails with the
reason. The engine's folder is SONARSIM_DOCKER_ROOT (default /var/tmp/sonarsim-docker), which
keeps the base image and the build's layers between runs.
"""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
import uuid
from pathlib import Path

import pytest
from engine import Engine, EngineError

ROOT = Path(__file__).resolve().parents[3]
BUILD = Path(os.environ.get("SONARSIM_BUILD_DIR", ROOT / "build"))
IMAGE = "sonarsim"  # the daemon's, as docker/compose.yaml names it
CLIENT_IMAGE = "sonarsim-client"  # the Python client's (the Dockerfile's client stage)
REPORT = BUILD / "docker-image.md"


@pytest.fixture(scope="session")
def engine():
    e = Engine(Path(os.environ.get("SONARSIM_DOCKER_ROOT", "/var/tmp/sonarsim-docker")))
    try:
        e.start()
        e.ensure_base_image()
    except EngineError as err:
        e.stop()
        pytest.fail(f"no Docker engine: {err}", pytrace=False)
    yield e
    e.stop()


@pytest.fixture(scope="session")
def image(engine):
    """The daemon's image and the client's, built from the repository as a user would (`docker build
    -f docker/Dockerfile`, and `--target client`), on the host's network: the engine has no default
    bridge. Their sizes and layers go to REPORT."""
    report = ["# The sonarsim images\n"]
    for name, target in ((IMAGE, []), (CLIENT_IMAGE, ["--target", "client"])):
        start = time.monotonic()
        try:
            engine(
                "build",
                "--network",
                "host",
                "-f",
                "docker/Dockerfile",
                *target,
                "-t",
                name,
                ".",
                cwd=ROOT,
                timeout=3600,
            )
        except EngineError as err:
            pytest.fail(f"{name} does not build: {err}", pytrace=False)
        seconds = time.monotonic() - start
        size = int(engine("image", "inspect", "--format", "{{.Size}}", name).stdout)
        history = engine("history", "--format", "{{.Size}}\t{{.CreatedBy}}", name).stdout
        layers = [line.split("\t", 1) for line in history.splitlines()]
        report.append(
            f"\n## {name}\n\nBuilt in {seconds:.0f} s; {size / 1e6:.1f} MB.\n\n| size | layer |\n|---|---|\n"
            + "".join(f"| {s} | `{c[:150].replace('|', '/')}` |\n" for s, c in layers)
        )
    REPORT.write_text("".join(report))
    print(REPORT.read_text(), file=sys.stderr)
    return IMAGE


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Containers:
    """Containers of the image on the host's network, each on a port of its own; all removed after."""

    def __init__(self, engine: Engine):
        self.engine = engine
        self.names: list[str] = []

    def run(self, *args: str, port: int | None = None, command: tuple[str, ...] = ()) -> tuple[str, str]:
        """Start a container (`docker run -d --network host ARGS IMAGE COMMAND`) serving on
        tcp://127.0.0.1:PORT; returns its name and URL."""
        port = port or free_port()
        name = f"sonarsim-test-{uuid.uuid4().hex[:8]}"
        listen = f"tcp://127.0.0.1:{port}"
        self.engine(
            "run", "-d", "--name", name, "--network", "host", "-e", f"SONARSIM_LISTEN={listen}", *args, IMAGE, *command
        )
        self.names.append(name)
        return name, listen

    def remove_all(self) -> None:
        for name in self.names:
            self.engine("rm", "-f", name, check=False)


@pytest.fixture
def containers(engine, image):
    c = Containers(engine)
    yield c
    c.remove_all()


@pytest.fixture(scope="session")
def sonarsimd():
    exe = BUILD / "sonarsimd"
    if not exe.exists():
        pytest.fail(f"{exe} is not built; run `make build`", pytrace=False)
    return exe


def run(*argv, timeout=120, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([str(a) for a in argv], capture_output=True, text=True, timeout=timeout, **kw)
