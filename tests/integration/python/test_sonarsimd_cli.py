"""sonarsimd as a user runs it: one frame out, every flag, every bad input."""

import json
import os
import re
import struct
import subprocess

import numpy as np
import pytest
from conftest import ROOT
from sonarsim import read_frame

SCENES = ROOT / "scenes"

WALL = (
    '<model name="wall"><static>true</static><pose>20.15 0 0 0 0 0</pose><link name="l">'
    '<visual name="v"><geometry><box><size>0.2 50 50</size></box></geometry></visual></link></model>'
)


def png_size(path):
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    return struct.unpack(">II", head[16:24])


def test_demo_writes_npy_metadata_and_fan_image(sonarsimd, run, tmp_path):
    npy, png = tmp_path / "demo.npy", tmp_path / "demo.png"
    p = run(sonarsimd, "--once", "--out", npy, "--out", png)
    assert p.returncode == 0, p.stderr
    assert re.search(r"^GL_RENDERER: \S", p.stdout, re.M), p.stdout
    assert re.search(r"total [0-9.]+ ms", p.stdout), p.stdout

    frame = read_frame(npy)
    assert frame.data.shape == (256, 500) and frame.data.dtype == np.float32
    assert np.isfinite(frame.data).all() and frame.data.max() > 0
    width = np.radians(120) / 256
    assert frame.azimuths == pytest.approx(-np.radians(60) + (np.arange(256) + 0.5) * width, abs=1e-6)
    assert frame.ranges == pytest.approx(0.5 + (np.arange(500) + 0.5) * 49.5 / 500, abs=1e-5)
    assert frame.sound_speed == 1500
    # The demo sonar sits on the vehicle 5 m up, 0.8 m forward, 0.2 m higher.
    assert frame.position == pytest.approx((0.8, 0, 5.2))

    # 120° fan of 600 px radius: 2·600·sin 60° wide, 600 px tall.
    assert png_size(png) == (int(np.ceil(1200 * np.sin(np.radians(60)))), 600)


def test_the_npy_file_is_standard_numpy_with_documented_header(sonarsimd, run, tmp_path, world):
    out = tmp_path / "f.npy"
    assert run(sonarsimd, "--scene", world(WALL), "--once", "--out", out, "--beams", 3, "--bins", 7).returncode == 0
    raw = out.read_bytes()
    assert raw[:8] == b"\x93NUMPY\x01\x00"
    header_len = struct.unpack("<H", raw[8:10])[0]
    assert (10 + header_len) % 64 == 0
    assert "'descr': '<f4'" in raw[10 : 10 + header_len].decode() and "(3, 7)" in raw[10 : 10 + header_len].decode()
    assert len(raw) == 10 + header_len + 3 * 7 * 4
    meta = json.loads((tmp_path / "f.npy.json").read_text())
    assert meta["shape"] == [3, 7] and len(meta["beam_azimuths"]) == 3 and len(meta["bin_ranges"]) == 7


def test_flags_override_the_config_and_put_the_wall_in_its_bin(sonarsimd, run, tmp_path, world):
    out = tmp_path / "wall.npy"
    p = run(
        sonarsimd,
        "--scene",
        world(WALL),
        "--once",
        "--out",
        out,
        "--pose",
        "0,0,0,0,0,0",
        "--fov-deg",
        2,
        "--aperture-deg",
        2,
        "--beams",
        1,
        "--bins",
        500,
        "--min-range",
        0,
        "--max-range",
        50,
    )
    assert p.returncode == 0, p.stderr
    frame = read_frame(out)
    # The wall face is 20.05 m ahead: bin 200 covers 20.0–20.1 m.
    assert frame.data[0, 200] > 0.99 * frame.data.sum()


def test_help_lists_every_flag(sonarsimd, run):
    p = run(sonarsimd, "--help")
    assert p.returncode == 0
    for flag in [
        "--config",
        "--scene",
        "--once",
        "--out",
        "--gl",
        "--pose",
        "--mount",
        "--fov-deg",
        "--aperture-deg",
        "--beams",
        "--bins",
        "--min-range",
        "--max-range",
        "--sound-speed",
        "--render-size",
        "--resource-path",
        "--shader-dir",
        "--version",
    ]:
        assert flag in p.stdout, flag


def test_frames_are_byte_identical_across_runs(sonarsimd, run, tmp_path):
    a, b = tmp_path / "a.npy", tmp_path / "b.npy"
    assert run(sonarsimd, "--once", "--out", a).returncode == 0
    assert run(sonarsimd, "--once", "--out", b).returncode == 0
    assert a.read_bytes() == b.read_bytes()


def test_osmesa_build_renders_the_same_frame_and_exits_cleanly(sonarsimd, sonarsimd_osmesa, run, tmp_path):
    # Separate executable (EGL and OSMesa cannot share a process). A wrong
    # link order shows as GL_VERSION (null) and a crash; a wrong shutdown
    # order as a crash on exit.
    egl, osmesa = tmp_path / "egl.npy", tmp_path / "osmesa.npy"
    assert run(sonarsimd, "--once", "--gl", "egl-surfaceless", "--out", egl).returncode == 0
    p = run(sonarsimd_osmesa, "--once", "--gl", "osmesa", "--out", osmesa)
    assert p.returncode == 0, p.stderr
    assert "GL backend: osmesa" in p.stdout
    assert re.search(r"^GL_VERSION: \d", p.stdout, re.M), p.stdout
    np.testing.assert_allclose(np.load(osmesa), np.load(egl), rtol=1e-5, atol=1e-9)


def test_the_egl_device_platform_renders_the_same_frame(sonarsimd, run, tmp_path):
    # On a machine without a GPU this is Mesa's software device.
    surfaceless, device = tmp_path / "s.npy", tmp_path / "d.npy"
    assert run(sonarsimd, "--once", "--gl", "egl-surfaceless", "--out", surfaceless).returncode == 0
    p = run(sonarsimd, "--once", "--gl", "egl-device", "--out", device)
    assert p.returncode == 0, p.stderr
    assert "GL backend: egl-device" in p.stdout
    if "llvmpipe" in p.stdout:  # the same software rasteriser gives the same bytes
        assert np.load(device).tobytes() == np.load(surfaceless).tobytes()
    else:  # another rasteriser: the same frame to rounding
        np.testing.assert_allclose(np.load(device), np.load(surfaceless), rtol=1e-3, atol=1e-7)


def test_auto_falls_back_to_the_osmesa_build_when_egl_fails(sonarsimd, tmp_path):
    # GLVND with no EGL vendor: every EGL platform fails, as on a machine
    # without libEGL_mesa; --gl auto then runs sonarsimd-osmesa.
    env = dict(os.environ, __EGL_VENDOR_LIBRARY_FILENAMES=str(tmp_path / "no-vendor.json"))
    out = tmp_path / "f.npy"
    p = subprocess.run(
        [str(sonarsimd), "--once", "--out", str(out)], capture_output=True, text=True, env=env, timeout=120
    )
    assert p.returncode == 0, p.stderr
    assert "no EGL context (egl-surfaceless:" in p.stderr
    assert "GL backend: osmesa" in p.stdout
    assert read_frame(out).data.max() > 0


def test_each_executable_refuses_the_other_family(sonarsimd, sonarsimd_osmesa, run, tmp_path):
    p = run(sonarsimd, "--once", "--gl", "osmesa", "--out", tmp_path / "x.npy")
    assert p.returncode != 0 and "run sonarsimd-osmesa instead" in p.stderr
    p = run(sonarsimd_osmesa, "--once", "--gl", "egl-surfaceless", "--out", tmp_path / "x.npy")
    assert p.returncode != 0 and "run sonarsimd instead" in p.stderr


@pytest.mark.parametrize(
    "args, message",
    [
        (["--bins", "0"], "invalid configuration: --bins: must be within [1, 16384], got 0"),
        (["--min-range", "-1"], "--min-range: must be within [0, 1000] m, got -1"),
        (["--max-range", "-5"], "--max-range: must be within (0, 1000] m, got -5"),
        (["--min-range", "10", "--max-range", "5"], "--max-range: must be greater than min_range"),
        (["--seed", "-3"], "--seed: expected a whole number in [0, 2^64), got '-3'"),
        (["--bins", "2.5"], "--bins: expected a whole number, got 2.5"),
        (["--dtype", "u32"], "--dtype: expected f32, u16, u8 or f32_db, got 'u32'"),
        # Each kind takes its own keys' flags, and names what it is for the others.
        (["--config", SCENES / "demo_msis" / "sonar.yaml", "--fov-deg", "30"], "--fov-deg: sonars[0] is an msis"),
        (
            ["--config", SCENES / "demo_mbes" / "sonar.yaml", "--swath-deg", "200"],
            "--swath-deg: must be within [0.1, 180]",
        ),
        (["--step-deg", "1"], "--step-deg: sonars[0] is an fls, which has no step_deg"),
        (["--beams", "5000"], "--beams: must be within [1, 2048], got 5000"),
        (["--fov-deg", "nan"], "--fov-deg: must be within [0.1, 360] degrees"),
        (["--pose", "0,0,nan,0,0,0"], "--pose: must be finite"),
        (["--listen", "tcp://127.0.0.1"], "--listen: 'tcp://127.0.0.1': no port (tcp://HOST:PORT)"),
        (["--pose", "1,2"], "--pose: expected X,Y,Z,ROLL,PITCH,YAW"),
        (["--render-size", "big"], "render_size: expected WIDTHxHEIGHT"),
        (["--gl", "vulkan"], "unknown backend 'vulkan'"),
        (["--out", "frame.txt"], "the extension must be .npy or .png"),
    ],
)
def test_invalid_settings_are_refused_with_the_field_named(sonarsimd, run, tmp_path, args, message):
    p = run(sonarsimd, "--once", *args)
    assert p.returncode == 2, p.stderr
    assert message in p.stderr


def test_help_has_a_flag_for_every_key_of_every_sonar_kind_and_config_keys_prints_their_table(sonarsimd, run):
    help_text = run(sonarsimd, "--help").stdout
    for flag in ("--fov-deg", "--bins", "--step-deg", "--tilt-deg", "--swath-deg", "--along-track-deg", "--dtype"):
        assert flag in help_text, flag
    assert "(sonars[0], fls, msis, sss, mbes)" in help_text  # --bins: every kind has it
    keys = run(sonarsimd, "--config-keys")
    assert keys.returncode == 0
    rows = [line for line in keys.stdout.splitlines() if line.startswith("| `")]
    assert "| `swath_deg` | mbes | deg | [0.1, 180] | `fov` |" in keys.stdout
    assert len(rows) == len({line.split("|")[1] + line.split("|")[2] for line in rows})


def test_a_missing_scene_file_is_named(sonarsimd, run, tmp_path):
    p = run(sonarsimd, "--once", "--scene", tmp_path / "nowhere.sdf")
    assert p.returncode == 3
    assert f"scene file not found: {tmp_path / 'nowhere.sdf'}" in p.stderr


def test_malformed_sdf_is_named(sonarsimd, run, tmp_path):
    bad = tmp_path / "bad.sdf"
    bad.write_text('<sdf version="1.9"><world name="w"><model name="m">')
    p = run(sonarsimd, "--once", "--scene", bad)
    assert p.returncode == 3 and f"{bad}: invalid SDF" in p.stderr


def test_a_missing_mesh_is_named(sonarsimd, run, world):
    sdf = world(
        '<model name="wreck"><static>true</static><link name="hull"><visual name="v"><geometry>'
        "<mesh><uri>meshes/hull.dae</uri></mesh></geometry></visual></link></model>"
    )
    p = run(sonarsimd, "--once", "--scene", sdf)
    assert p.returncode == 3
    assert "wreck::hull::v: mesh not found: 'meshes/hull.dae'" in p.stderr


def test_a_broken_config_file_is_named(sonarsimd, run, tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("sonars: [{bins: -3}]\nscene: world.sdf\n")
    p = run(sonarsimd, "--once", "--config", cfg)
    assert p.returncode == 2 and f"{cfg}: sonars[0].bins: must be within" in p.stderr
    p = run(sonarsimd, "--once", "--config", tmp_path / "none.yaml")
    assert p.returncode == 2 and f"config file not found: {tmp_path / 'none.yaml'}" in p.stderr


def test_a_broken_shader_is_refused(sonarsimd, run, tmp_path):
    shaders = tmp_path / "shaders"
    shaders.mkdir()
    (shaders / "gbuffer.vert").write_text("#version 130\nvoid main() { gl_Position = undefined_thing; }\n")
    (shaders / "gbuffer.frag").write_text("#version 130\nout vec4 gbuffer;\nvoid main() { gbuffer = vec4(1); }\n")
    p = run(sonarsimd, "--once", "--shader-dir", shaders, "--out", tmp_path / "x.npy")
    assert p.returncode == 5
    assert "the G-buffer shader program did not compile or link" in p.stderr
    p = run(sonarsimd, "--once", "--shader-dir", tmp_path / "none", "--out", tmp_path / "x.npy")
    assert p.returncode == 5 and f"shader not found: {tmp_path / 'none' / 'gbuffer.vert'}" in p.stderr


def test_flags_override_a_bad_value_in_the_config_file(sonarsimd, run, tmp_path, world):
    cfg = tmp_path / "c.yaml"
    cfg.write_text(f"scene: {world(WALL)}\nsonars: [{{bins: 0}}]\n")
    p = run(sonarsimd, "--once", "--config", cfg)
    assert p.returncode == 2 and f"{cfg}: sonars[0].bins: must be within" in p.stderr
    assert run(sonarsimd, "--once", "--config", cfg, "--bins", 500, "--out", tmp_path / "x.npy").returncode == 0
    cfg.write_text(f"scene: {world(WALL)}\nvehicle_pose: {{xyz: [0, .nan, 0]}}\n")
    p = run(sonarsimd, "--once", "--config", cfg)
    assert p.returncode == 2 and f"{cfg}: vehicle_pose: must be finite" in p.stderr


def test_help_names_the_default_address(sonarsimd, run):
    p = run(sonarsimd, "--help")
    assert p.returncode == 0 and "default tcp://127.0.0.1:4750" in p.stdout
