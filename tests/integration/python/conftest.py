"""Shared fixtures: the built executables and a runner for them; and every test here marked
`integration`, which `make unit` deselects (pytest.ini)."""

import os
import signal
import subprocess
from pathlib import Path

import pytest
from stdout_lines import wait_for_line

ROOT = Path(__file__).resolve().parents[3]
BUILD = Path(os.environ.get("SONARSIM_BUILD_DIR", ROOT / "build"))
HERE = Path(__file__).resolve().parent


def pytest_collection_modifyitems(items):
    for item in items:
        if HERE in Path(item.fspath).resolve().parents:
            item.add_marker(pytest.mark.integration)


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


@pytest.fixture
def daemon(sonarsimd, tmp_path):
    """A factory that starts sonarsimd on a free loopback TCP port and returns its URL.

        url = daemon()                      # the built-in demo scene
        url = daemon("--config", path)      # extra sonarsimd arguments
        url = daemon("--beams", 64, timeout=120)

    Each call runs ``sonarsimd --listen tcp://127.0.0.1:0 ARGS...``, waits up to
    `timeout` seconds (default 60) for its ``listening on tcp://...`` line and
    returns that URL (``tcp://127.0.0.1:PORT``). If it exits or times out first,
    the test fails with its output. ``daemon.processes`` lists the Popen objects,
    ``daemon.output(i)`` the stdout+stderr of the i-th so far. After the test each
    process still running gets SIGTERM and, if it has not exited 10 s later, SIGKILL.
    """

    class _Daemons:
        def __init__(self):
            self.processes = []
            self._logs = []

        def output(self, i=-1):
            out, err = self._logs[i]
            return out.read_text(errors="replace") + err.read_text(errors="replace")

        def __call__(self, *args, timeout=60):
            log = tmp_path / f"sonarsimd-{len(self.processes)}.out"
            err = log.with_suffix(".err")
            log.write_text("")
            self._logs.append((log, err))
            with open(err, "w") as err_file:
                proc = subprocess.Popen(
                    [str(sonarsimd), "--listen", "tcp://127.0.0.1:0", *map(str, args)],
                    stdout=subprocess.PIPE,
                    stderr=err_file,
                    text=True,
                    bufsize=1,
                )
            self.processes.append(proc)
            try:
                line = wait_for_line(proc, "listening on ", timeout, copy_to=log)
            except TimeoutError:
                proc.kill()
                proc.wait()
                pytest.fail(f"sonarsimd printed no 'listening on' line within {timeout} s:\n" + self.output())
            except EOFError:  # its stdout closed: it has exited
                try:
                    proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()
                pytest.fail(f"sonarsimd exited with {proc.returncode} before listening:\n" + self.output())
            return line.split("listening on ", 1)[1].strip()

        def stop_all(self):
            for proc in self.processes:
                if proc.poll() is None:
                    proc.send_signal(signal.SIGTERM)
            for proc in self.processes:
                try:
                    proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()

    daemons = _Daemons()
    try:
        yield daemons
    finally:
        daemons.stop_all()
