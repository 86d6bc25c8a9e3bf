"""The image on a real Docker engine, as users run it (README, Docker): it builds, is small, turns
healthy, runs as uid and gid 10001, serves a host client the frame the host's own build renders,
runs docker/compose.yaml with and without its token overlay, serves a Ping360 head on a host pty
passed in, and stops on SIGTERM with exit 0.

Compose is Debian 12's docker-compose 1.29 (COMPOSE, default `docker-compose`): Debian ships no
Compose v2, and no registry is reachable here to fetch it.
"""

from __future__ import annotations

import math
import os
import select
import shlex
import subprocess
import sys
import threading
import time
import tty
from pathlib import Path

import pytest
import sonarsim
from brping import Ping360, definitions
from conftest import ROOT, free_port, run
from post_grid import INNER_RING, bearing
from sonarsim.recording import read_recording
from stdout_lines import wait_for_line

MAX_IMAGE_BYTES = 400e6
UID = GID = "10001"  # the image's user and group (docker/Dockerfile)
COMPOSE = shlex.split(os.environ.get("COMPOSE", "docker-compose"))
TOKEN_OVERLAY = ROOT / "docker" / "compose.token.yaml"


def test_the_image_is_at_most_400_mb(engine, image):
    size = int(engine("image", "inspect", "--format", "{{.Size}}", image).stdout)
    assert size <= MAX_IMAGE_BYTES, f"{image} is {size / 1e6:.1f} MB"


def test_it_turns_healthy_as_10001_and_serves_the_frame_the_hosts_build_renders(
    engine, containers, sonarsimd, tmp_path
):
    name, url = containers.run()
    engine.wait_healthy(name)
    assert engine("exec", name, "id", "-u").stdout.strip() == UID
    assert engine("exec", name, "id", "-g").stdout.strip() == GID
    with sonarsim.Client(url) as c:
        frame = c.ping(stamp=12.5)
    # The image's default config is scenes/demo_fls (docker/Dockerfile copies it to /config).
    once = run(sonarsimd, "--config", ROOT / "scenes/demo_fls/sonar.yaml", "--once", "--out", tmp_path / "f.npy")
    assert once.returncode == 0, once.stderr
    expected = sonarsim.read_frame(tmp_path / "f.npy")
    assert frame.data.shape == expected.data.shape and frame.data.max() > 0
    assert frame.data.tobytes() == expected.data.tobytes()


def test_the_port_is_one_setting_that_the_daemon_and_its_healthcheck_follow(engine, containers):
    port = free_port()
    name, url = containers.run(port=port)
    engine.wait_healthy(name)
    with sonarsim.Client(url) as c:
        assert c.sonars == ["fls"]
    logs = engine("logs", name)
    assert f"listening on tcp://127.0.0.1:{port}" in logs.stdout + logs.stderr


def test_sigterm_stops_it_with_exit_0(engine, containers):
    name, _ = containers.run()
    engine.wait_healthy(name)
    start = time.monotonic()
    engine("stop", "--time", "30", name, timeout=60)  # SIGTERM, then SIGKILL (exit 137) after 30 s
    print(f"docker stop: {time.monotonic() - start:.1f} s")
    assert engine("inspect", "--format", "{{.State.ExitCode}}", name).stdout.strip() == "0"


# --- compose ---------------------------------------------------------------------------------------------------


def compose(engine, project: str, files: list[Path], *args: str, port: int, timeout: float = 300):
    argv = [*COMPOSE, "-p", project, *(a for f in files for a in ("-f", str(f))), *args]
    p = subprocess.run(
        argv, capture_output=True, text=True, timeout=timeout, env={**engine.env, "SONARSIM_PORT": str(port)}
    )
    assert p.returncode == 0, f"{' '.join(argv)} exited {p.returncode}:\n{p.stdout[-3000:]}{p.stderr[-3000:]}"
    return p.stdout


def recorded_frames(engine, project, files, port, tmp_path) -> int:
    """Wait for the compose client to exit 0, and count the frames of the recording it left."""
    (client,) = compose(engine, project, files, "ps", "-aq", "client", port=port).split()
    deadline = time.monotonic() + 300
    while engine("inspect", "--format", "{{.State.Status}}", client).stdout.strip() != "exited":
        assert time.monotonic() < deadline, engine("logs", client, check=False).stderr[-3000:]
        time.sleep(1)
    logs = engine("logs", client, check=False)
    assert engine("inspect", "--format", "{{.State.ExitCode}}", client).stdout.strip() == "0", logs.stderr[-3000:]
    engine("cp", f"{client}:/recordings/demo_fls.ssrec", str(tmp_path / "demo_fls.ssrec"))
    _, frames = read_recording(tmp_path / "demo_fls.ssrec")
    return sum(1 for _ in frames)


@pytest.fixture
def project(engine, image):
    """A compose project name of its own, taken down (with its volumes) after the test."""
    name = f"sonarsim-test-{os.getpid()}"
    used: dict = {}
    yield name, used
    if used:
        subprocess.run(
            [*COMPOSE, "-p", name, *(a for f in used["files"] for a in ("-f", str(f))), "down", "-v"],
            capture_output=True,
            timeout=120,
            env={**engine.env, "SONARSIM_PORT": str(used["port"])},
        )


def test_compose_runs_the_daemon_and_a_client_that_records_30_frames(engine, project, tmp_path):
    name, used = project
    files, port = [ROOT / "docker/compose.yaml"], free_port()
    used.update(files=files, port=port)
    compose(engine, name, files, "up", "-d", "--no-build", port=port)
    assert recorded_frames(engine, name, files, port, tmp_path) == 30


def documented_token_commands() -> list[str]:
    """The commands compose.token.yaml's comments give to make the token file, before `docker compose`."""
    lines = [ln.removeprefix("#").strip() for ln in TOKEN_OVERLAY.read_text().splitlines() if ln.startswith("#   ")]
    return [ln for ln in lines if not ln.startswith("docker compose")]


def test_the_token_overlay_records_with_the_token_and_refuses_a_fast_stream_without_it(engine, project, tmp_path):
    token = ROOT / "docker" / "sonarsim-token"
    assert not token.exists(), f"{token} exists already: remove it"
    try:
        # Made as its comments say, so that the image's user can read the secret.
        for command in documented_token_commands():
            subprocess.run(command, shell=True, check=True, cwd=ROOT)
        name, used = project
        files, port = [ROOT / "docker/compose.yaml", TOKEN_OVERLAY], free_port()
        used.update(files=files, port=port)
        compose(engine, name, files, "up", "-d", "--no-build", port=port)
        assert recorded_frames(engine, name, files, port, tmp_path) == 30
        # From the host, through the published port: a fast stream without the token is refused.
        refused = run(
            sys.executable,
            "-m",
            "sonarsim",
            "record",
            f"tcp://127.0.0.1:{port}",
            tmp_path / "refused.ssrec",
            "--frames",
            "1",
            "--mode",
            "fast",
        )
        assert refused.returncode != 0 and "ERROR_CODE_UNAUTHORIZED" in refused.stderr, refused.stderr
    finally:
        token.unlink(missing_ok=True)


# --- a Ping360 on a host pty ------------------------------------------------------------------------------------

SAMPLES, RANGE, SOUND_SPEED = 500, 10.0, 1500.0
# range = sample_period · 25 ns · samples · c / 2 (docs/wire-formats.md §1.3)
SAMPLE_PERIOD = round(2 * RANGE / (SAMPLES * SOUND_SPEED * 25e-9))


HEAD = (0.5, 1.0)  # m, the head in the world (ENU), level, facing +x


def head_config(scene: str, listen: str) -> str:
    return f"""
scene: {scene}
vehicle_pose: {{xyz: [{HEAD[0]}, {HEAD[1]}, 2.7], rpy_deg: [0, 0, 0]}}
heads:
  - name: ping360
    type: ping360
    mount: {{xyz: [0, 0, 0.3]}}
    listen: {listen}
    timing: fast
    baud: 115200
"""


class PtyBridge:
    """Two host pty pairs and a thread copying between their masters, as socat would: the
    container's device is one pair's terminal, brping opens the other's (README, Serial devices)."""

    def __init__(self):
        self.device_master, device = os.openpty()
        self.client_master, client = os.openpty()
        self.device, self.client = os.ttyname(device), os.ttyname(client)
        # Raw from the start: no echo or line editing before an end opens its side.
        for fd in (device, client):
            tty.setraw(fd)
        self._fds = (device, client)  # held open, so that neither master reads a hang-up
        self._stop = False
        self._thread = threading.Thread(target=self._copy, daemon=True)
        self._thread.start()

    def _copy(self):
        peer = {self.device_master: self.client_master, self.client_master: self.device_master}
        while not self._stop:
            ready, _, _ = select.select(list(peer), [], [], 0.1)
            for fd in ready:
                try:
                    os.write(peer[fd], os.read(fd, 65536))
                except OSError:  # a side not open yet, or closed: its bytes have no reader
                    pass

    def close(self):
        self._stop = True
        self._thread.join()
        for fd in (self.device_master, self.client_master, *self._fds):
            os.close(fd)


def sweep(path: str) -> dict[int, bytes]:
    p = Ping360()
    p.connect_serial(path, 115200)
    try:
        assert p.initialize()
        p.set_number_of_samples(SAMPLES)
        p.set_sample_period(SAMPLE_PERIOD)
        scan = {}
        for angle in range(400):
            m = p.transmitAngle(angle)
            assert m is not None and m.message_id == definitions.PING360_DEVICE_DATA, angle
            assert (m.angle, len(m.data)) == (angle, SAMPLES)
            scan[angle] = bytes(m.data)
        return scan
    finally:
        p.iodev.close()


def test_a_ping360_on_a_host_pty_passed_into_the_container_sweeps_as_the_hosts_build(
    engine, containers, sonarsimd, tmp_path
):
    bridge = PtyBridge()
    try:
        os.chown(bridge.device, int(UID), -1)  # the image's user opens it
        config = tmp_path / "config"
        config.mkdir()
        config.chmod(0o755)
        (config / "sonar.yaml").write_text(
            head_config("/opt/sonarsim/share/sonarsim/scenes/demo_msis/world.sdf", "serial:///dev/ttySIM?baud=115200")
        )
        # A bind mount, not --device: a pty belongs to its devpts instance, and a device node made of
        # it in the container's /dev answers EIO (README, Serial devices and ptys).
        name, _ = containers.run("-v", f"{bridge.device}:/dev/ttySIM", "-v", f"{config}:/config:ro")
        engine.wait_healthy(name)
        logs = engine("logs", name)
        assert "(Ping360) on serial:///dev/ttySIM" in logs.stdout + logs.stderr, logs.stdout + logs.stderr
        contained = sweep(bridge.client)
    finally:
        bridge.close()
    # The same head from the host's build, on a pty of its own.
    (tmp_path / "host.yaml").write_text(
        head_config(f"{ROOT}/scenes/demo_msis/world.sdf", f"pty://{tmp_path / 'ping360'}")
    )
    host = subprocess.Popen(
        [str(sonarsimd), "--config", str(tmp_path / "host.yaml"), "--listen", "tcp://127.0.0.1:0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        wait_for_line(host, "(Ping360) on pty://", 120)
        expected = sweep(str(tmp_path / "ping360"))
    finally:
        host.terminate()
        host.wait(timeout=30)
    # It sees each post of the inner ring on its bearing (tests/support/post_grid.py), and all of it
    # byte for byte as the host's build does.
    for x, y in INNER_RING:
        angle = round(math.degrees(bearing(HEAD, x, y)) % 360 / 0.9) % 400
        assert any(contained[angle]), f"no echo of the post at ({x}, {y}) at {angle} gradians"
    assert contained == expected
