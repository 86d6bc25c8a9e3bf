"""The real daemon against clients and scenes it should not trust: the token
that guards control messages, mesh URIs outside the scene's folders, and
length fields that would have it hold more than its limit."""

import os
import subprocess
import sys
import time
from pathlib import Path

import cobs.cobs
import pytest
import sonarsim
from sonarsim import sonarsim_pb2 as pb
from sonarsim.client import ServerError

TOKEN = "correct horse battery staple"
REFUSED = "needs this server's token: send it in Hello.token"
CLI = Path(sys.executable).parent / "sonarsim"


def envelope(request_id=0, **body):
    e = pb.Envelope(request_id=request_id)
    for name, value in body.items():
        getattr(e, name).CopyFrom(value)
    return e


def reply_to(client, message):
    client.send(message)
    while True:
        reply = client.receive()
        if reply.request_id == message.request_id:
            return reply


def assert_unauthorized(reply, text):
    assert reply.WhichOneof("body") == "error", reply
    assert reply.error.code == pb.ERROR_CODE_UNAUTHORIZED, reply.error
    assert reply.error.text == text


@pytest.fixture
def token_file(tmp_path):
    path = tmp_path / "token"
    path.write_text(TOKEN + "\n")
    path.chmod(0o600)
    return path


def test_with_a_token_only_its_holders_control_and_anyone_observes(daemon, token_file):
    url = daemon("--listen", "tcp://0.0.0.0:0", "--allow-remote", "--token-file", token_file)
    assert "without a token" not in daemon.output()
    with sonarsim.Client(url) as observer:
        assert "auth.token" in observer.info.capabilities
        # Reading is open: the config, the stats, a realtime stream.
        assert observer.config().beams == observer.info.sonars[0].beams
        assert observer.stats().connections >= 1
        observer.subscribe(mode="realtime")
        assert next(observer.frame_messages()).beams == observer.info.sonars[0].beams
        observer.unsubscribe()
        # Control is not: each is refused by name, and the session goes on.
        refused = {
            "SetConfig": envelope(101, set_config=pb.SetConfig(config=pb.SonarConfig(beams=16))),
            "Pose": envelope(102, pose=pb.Pose(vehicle=sonarsim.client.pose3((1, 2, 3)))),
            "PingRequest": envelope(103, ping_request=pb.PingRequest()),
            "Subscribe FAST": envelope(104, subscribe=pb.Subscribe(mode=pb.STREAM_MODE_FAST)),
        }
        for name, message in refused.items():
            assert_unauthorized(reply_to(observer, message), f"{name} {REFUSED}")
        assert observer.config().beams == observer.info.sonars[0].beams  # SetConfig changed nothing
    with sonarsim.Client(url, token=TOKEN) as controller:
        assert controller.configure(beams=16, bins=40).beams == 16
        controller.set_pose((0, 0, 5))
        assert controller.ping().data.shape == (16, 40)
        controller.subscribe(mode="fast")
        assert next(controller.frame_messages()).beams == 16


def test_a_wrong_token_is_refused_and_its_connection_closed(daemon, token_file):
    url = daemon("--token-file", token_file)
    for wrong in [TOKEN[:-1], TOKEN + "!", TOKEN.upper(), "x"]:
        with pytest.raises(ServerError) as e:
            sonarsim.Client(url, token=wrong)
        assert e.value.code == pb.ERROR_CODE_UNAUTHORIZED
        assert e.value.text == "Hello.token does not match this server's token"
    # The daemon serves on; the right token still works.
    with sonarsim.Client(url, token=TOKEN) as c:
        assert c.ping().data.max() > 0
        assert c.stats().sonars[0].pings >= 1


def test_without_a_token_every_client_controls_as_before(daemon):
    url = daemon()
    with sonarsim.Client(url) as c, sonarsim.Client(url, token="ignored without one") as other:
        assert "auth.token" not in c.info.capabilities
        assert c.configure(beams=16, bins=40).beams == 16
        assert other.ping().data.shape == (16, 40)


def test_remote_listening_without_a_token_is_warned_about(daemon):
    daemon("--listen", "tcp://0.0.0.0:0", "--allow-remote")
    assert (
        "sonarsimd: warning: remote listening allowed without a token: anyone who reaches it may configure "
        "the sonars and set the pose (see --token-file)"
    ) in daemon.output()


def test_bad_token_files_are_named(sonarsimd, run, tmp_path):
    p = run(sonarsimd, "--token-file", tmp_path / "none")
    assert p.returncode == 2
    assert f"sonarsimd: invalid configuration: --token-file: cannot read {tmp_path / 'none'}" in p.stderr
    (tmp_path / "empty").write_text("\n")
    p = run(sonarsimd, "--token-file", tmp_path / "empty")
    assert p.returncode == 2 and f"--token-file: {tmp_path / 'empty'} is empty" in p.stderr


def test_the_cli_sends_the_token_from_its_file_or_the_environment(daemon, token_file, tmp_path):
    url = daemon("--token-file", token_file)
    png = tmp_path / "fan.png"
    env = {k: v for k, v in os.environ.items() if k != "SONARSIM_TOKEN"}

    def view(*options, token=None):
        run_env = env if token is None else {**env, "SONARSIM_TOKEN": token}
        return subprocess.run(
            [str(CLI), *options, "view", url, "--drive", "1", "--frames", "1", "--out", str(png)],
            capture_output=True,
            text=True,
            timeout=120,
            env=run_env,
        )

    # view --drive sets poses and pings in lockstep: control.
    p = view("--token-file", token_file)
    assert p.returncode == 0 and png.stat().st_size > 0, p.stderr
    png.unlink()
    p = view(token=TOKEN)
    assert p.returncode == 0 and png.stat().st_size > 0, p.stderr
    p = view()
    assert p.returncode == 1
    assert "the server refused: ERROR_CODE_UNAUTHORIZED: " in p.stderr and REFUSED in p.stderr


@pytest.mark.parametrize(
    "uri, names",
    [
        ("../../../../../../../../../../etc/passwd", "/etc/passwd"),
        ("/etc/passwd", "/etc/passwd"),
        ("file:///etc/passwd", "/etc/passwd"),
        ("model://../../../../../../../../../../etc/passwd", "/etc/passwd"),
        ("link.dae", "/etc/passwd"),  # a symlink in the scene's folder
    ],
)
def test_a_mesh_outside_the_scene_and_resource_folders_is_refused(sonarsimd, run, world, tmp_path, uri, names):
    (tmp_path / "link.dae").symlink_to("/etc/passwd")
    scene = world(
        '<model name="m"><static>true</static><link name="l"><visual name="v"><geometry><mesh>'
        f"<uri>{uri}</uri></mesh></geometry></visual></link></model>"
    )
    p = run(sonarsimd, "--scene", scene, "--once", "--out", tmp_path / "x.npy")
    assert p.returncode == 3, p.stderr
    assert (
        f"m::l::v: mesh URI '{uri}' names {names}, outside the folders a scene may read from: {tmp_path} "
        "(the SDF file's); add its folder to resource_path to allow it"
    ) in p.stderr


def _open_pty(daemon, tmp_path, *options):
    link = tmp_path / "sonar"
    daemon("--listen", f"pty://{link}", *options)
    deadline = time.monotonic() + 10  # the pty opens just after the TCP listener the fixture waits for
    while not os.path.islink(link) and time.monotonic() < deadline:
        time.sleep(0.05)
    return sonarsim.Client(f"serial://{link}?baud=115200", timeout=30)


def test_a_line_frame_over_the_limit_is_dropped_and_the_line_goes_on(daemon, tmp_path):
    # protocol/README.md: a server takes payloads up to 1 MiB; a COBS frame of
    # (8 + 1 MiB + 4) bytes is at most that plus one byte in 254, plus 2.
    bound = (8 + (1 << 20) + 4) + (8 + (1 << 20) + 4) // 254 + 2
    with _open_pty(daemon, tmp_path) as c:
        c._link.send(b"\x01" * (bound + 100_000) + b"\x00")
        reply = c.receive()
        assert reply.error.code == pb.ERROR_CODE_FRAME_TOO_LONG
        assert reply.error.text == f"no frame delimiter within {bound} bytes"
        # A header claiming 4 GiB is refused from its 8 bytes.
        c._link.send(cobs.cobs.encode(b"SN\x01\x00\xff\xff\xff\xff\x00\x00\x00\x00") + b"\x00")
        reply = c.receive()
        assert reply.error.code == pb.ERROR_CODE_FRAME_TOO_LONG
        assert reply.error.text == "frame length 4294967295 exceeds the limit of 1048576 bytes"
        assert c.config().name == "fls"


def test_wrong_tokens_on_a_line_make_it_wait_doubling_and_a_hello_starts_afresh(daemon, tmp_path, token_file):
    # A line has no connection to close on a wrong guess: it takes no other
    # token for 1 s, then 2 s after the next wrong one in a row.
    def hello(request_id, token):
        return envelope(request_id, hello=pb.Hello(protocol_major=sonarsim.wire.VERSION, token=token))

    set_beams = envelope(90, set_config=pb.SetConfig(config=pb.SonarConfig(beams=16)))
    with _open_pty(daemon, tmp_path, "--token-file", token_file) as c:
        assert_unauthorized(
            reply_to(c, hello(1, "guess")),
            "Hello.token does not match this server's token; this line takes the next in 1000 ms",
        )
        early = reply_to(c, hello(2, TOKEN))  # the right one, too soon: refused unseen
        assert early.error.code == pb.ERROR_CODE_UNAUTHORIZED
        prefix = "a wrong token came on this line: it takes the next in "
        assert early.error.text.startswith(prefix) and early.error.text.endswith(" ms")
        wait_ms = int(early.error.text[len(prefix) : -3])
        assert 0 < wait_ms <= 1000
        assert_unauthorized(reply_to(c, set_beams), f"SetConfig {REFUSED}")
        time.sleep(wait_ms / 1000 + 0.1)
        assert reply_to(c, hello(3, TOKEN)).WhichOneof("body") == "server_info"
        assert reply_to(c, set_beams).sonar_config.beams == 16
        # A Hello without the token, as the next client on the line sends: control is gone.
        assert reply_to(c, hello(4, "")).WhichOneof("body") == "server_info"
        assert_unauthorized(reply_to(c, set_beams), f"SetConfig {REFUSED}")
        # After a right token the count starts again; in a row, the wait doubles.
        assert_unauthorized(
            reply_to(c, hello(5, "guess")),
            "Hello.token does not match this server's token; this line takes the next in 1000 ms",
        )
        time.sleep(1.05)
        assert_unauthorized(
            reply_to(c, hello(6, "guess")),
            "Hello.token does not match this server's token; this line takes the next in 2000 ms",
        )
