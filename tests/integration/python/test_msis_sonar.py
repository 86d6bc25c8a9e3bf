"""A mechanical scanning sonar served over the native protocol, on scenes/demo_msis (its
sonar.yaml: a 3° × 35° beam, 1.8° steps, 200 pings a turn, starting astern).

Every ping is checked against the geometry of the posts (post_grid.py) seen from the vehicle pose
of that ping, so a vehicle moving during a scan must distort it just as geometry says.
"""

import math
import os
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
import sonarsim
from post_grid import INNER_RING, bearing, expected_first_return
from sonarsim import sonarsim_pb2 as pb
from sonarsim.client import ping_rate
from sonarsim.fan import fan_layout
from sonarsim.frame import Frame
from sonarsim.scan import Scan

ROOT = os.fspath(Path(__file__).resolve().parents[3])
CONFIG = os.path.join(ROOT, "scenes", "demo_msis", "sonar.yaml")
STEP = math.radians(1.8)
HALF_WIDTH = math.radians(1.5)
MAX_RANGE = 9.5  # m; the seabed enters the beam (17.5° down from 3 m) at 9.98 m
MIN_RANGE = 0.5
BINS = 500
BIN = (MAX_RANGE - MIN_RANGE) / BINS
SONAR_HEIGHT = 0.3  # the mount above the vehicle origin


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def first_return(frame):
    """The range (m) of the first bin with an echo, or None."""
    lit = np.flatnonzero(frame.data[0] > 0)
    return None if lit.size == 0 else float(frame.ranges[lit[0]])


def sees_what_geometry_says(frame, head):
    """Asserts the ping's first return is where the posts are, seen from `head` (x, y); False
    where a post grazes the beam's edge and geometry cannot tell."""
    expected = expected_first_return(head, float(frame.azimuths[0]), HALF_WIDTH, MAX_RANGE)
    if expected == "unsure":
        return False
    r = first_return(frame)
    if expected is None:
        assert r is None, (math.degrees(frame.azimuths[0]), head, r)
    else:
        assert r is not None and abs(r - expected) <= 1.5 * BIN, (math.degrees(frame.azimuths[0]), head, r, expected)
    return True


@pytest.fixture
def msis(daemon):
    with sonarsim.Client(daemon("--config", CONFIG)) as client:
        config = client.configure("msis", max_range=MAX_RANGE)
        assert (config.type, config.max_range, config.beams) == (pb.SONAR_TYPE_MSIS, MAX_RANGE, 1)
        yield client


def test_the_config_is_an_msis_with_its_scan(msis):
    c = msis.config("msis")
    assert c.type == pb.SONAR_TYPE_MSIS
    assert (c.beams, c.bins) == (1, BINS)
    assert math.degrees(c.fov) == pytest.approx(3.0)  # the beam's width
    assert math.degrees(c.aperture) == pytest.approx(35.0)
    assert math.degrees(c.step) == pytest.approx(1.8)
    assert (math.degrees(c.sector_start), math.degrees(c.sector_stop)) == pytest.approx((-180.0, 180.0))
    assert (c.scan_mode, c.motor_step_time) == (pb.SCAN_MODE_CONTINUOUS, 0.0)
    assert msis.stats().sonars[0].ping_rate == pytest.approx(min(15.0, 1500 / (2 * MAX_RANGE)))
    # With 100 ms a motor step, a ping every round trip (12.7 ms) plus a step: 8.88 Hz.
    slow = msis.configure("msis", motor_step_time=0.1)
    assert msis.stats().sonars[0].ping_rate == pytest.approx(1 / (2 * MAX_RANGE / 1500 + 0.1))
    assert ping_rate(slow) == pytest.approx(1 / (2 * MAX_RANGE / 1500 + 0.1))
    with pytest.raises(sonarsim.ServerError, match="beams: an msis has one beam, got 4"):
        msis.configure("msis", beams=4)
    with pytest.raises(sonarsim.ServerError, match="step_deg: must be within"):
        msis.configure("msis", step=0.0)


def test_a_full_turn_steps_the_head_and_shows_the_posts_where_they_stand(msis):
    head = (0.5, 1.0)  # off the grid's centre, so that each side is told apart
    checked = []
    for k in range(201):
        f = msis.ping("msis", position=(head[0], head[1], 2.7), stamp=k)
        assert (f.beams, f.bins, f.ping_number) == (1, BINS, k)
        # Ping k points at −180° + k · 1.8°, wrapped; ping 200 is ping 0 again.
        assert f.azimuths[0] == pytest.approx(wrap(-math.pi + (k % 200) * STEP), abs=1e-6)
        # The frame's pose is the sonar's on the vehicle; the head angle is the beam's azimuth.
        assert f.position == pytest.approx((head[0], head[1], 2.7 + SONAR_HEIGHT))
        assert f.orientation_wxyz == pytest.approx((1, 0, 0, 0))
        if sees_what_geometry_says(f, head):
            checked.append(round(math.degrees(float(f.azimuths[0])) / 1.8))
            # Its one beam's first return: none where no bin is lit, else not before the first lit bin.
            (r,), (confidence,) = f.first_returns.ranges, f.first_returns.confidences
            lit = first_return(f)
            assert (r, confidence) == (0, 0) if lit is None else r >= lit - f.bin_length
    assert len(checked) > 150
    for x, y in INNER_RING:  # every post of the inner ring is seen on its own bearing
        assert (
            round(math.degrees(bearing(head, x, y)) / 1.8) in checked
            or round(math.degrees(bearing(head, x, y)) / 1.8) - 1 in checked
        )


def test_a_stream_steps_the_head_from_ping_to_ping(msis):
    msis.configure("msis", scan_mode="sector", sector_start=math.radians(-9), sector_stop=math.radians(9))
    msis.subscribe("msis", mode="fast")
    frames = []
    for f in msis.frames():
        frames.append(f)
        if len(frames) == 12:
            break
    msis.unsubscribe("msis")

    # −9° to 9° in 1.8° steps is 10 steps: out and back (0, 1, …, 10, 9, …, 1, 0, 1, …), each end
    # pinged once per turn-around. The scan restarted at ping 0 (no ping before it), and a slow
    # reader may miss frames, so each frame is checked by its own ping number.
    def position(n):
        return n % 20 if n % 20 <= 10 else 20 - n % 20

    assert frames[-1].ping_number >= 11
    for f in frames:
        assert math.degrees(f.azimuths[0]) == pytest.approx(-9 + 1.8 * position(f.ping_number), abs=1e-4), f.ping_number


def nearest_ahead(msis, heads):
    """Pings 0 to 125 made from heads[k] at ping k, each checked against geometry; over those from
    0° to 45° (ping 100 on), the nearest first return and the azimuth of its ping."""
    hits = []
    for k in range(126):
        f = msis.ping("msis", position=(heads[k][0], heads[k][1], 2.7), stamp=k)
        assert f.position[:2] == pytest.approx(heads[k])
        sees_what_geometry_says(f, heads[k])
        r = first_return(f)
        if k >= 100 and r is not None:
            hits.append((r, float(f.azimuths[0])))
    return min(hits)


def test_a_vehicle_moving_during_the_scan_distorts_it(msis):
    """The vehicle drives east at 1 cm a ping: each ping sees the posts from where the vehicle is at
    that ping, so the post at (4, 0) is met nearer and further to starboard than from a standstill."""
    static = nearest_ahead(msis, [(0.5, 1.0)] * 126)
    msis.configure("msis", step=STEP)  # the same scan, restarted from ping 0's angle
    moving = nearest_ahead(msis, [(0.5 + 0.01 * k, 1.0) for k in range(126)])
    # Standing at (0.5, 1), the post at (4, 0) is at 15.9°, its surface 3.49 m away.
    assert static[0] == pytest.approx(math.hypot(3.5, 1) - 0.15, abs=1.5 * BIN)
    assert math.degrees(static[1]) == pytest.approx(math.degrees(math.atan2(1, 3.5)), abs=1.5 + 1.8)
    # Driving, ping k is at x = 0.5 + 0.01 k and points at −180° + 1.8° k: the head meets the
    # post's bearing atan2(1, 3.5 − 0.01 k) near k = 113 (x = 1.63: 22.9°, 2.42 m), and the
    # next ping still catches its edge a little nearer.
    k = min(range(100, 126), key=lambda k: abs(math.atan2(1, 3.5 - 0.01 * k) - wrap(-math.pi + k * STEP)))
    x = 0.5 + 0.01 * k
    assert moving[0] == pytest.approx(math.hypot(4 - x, 1) - 0.15, abs=0.05)
    assert math.degrees(moving[1]) == pytest.approx(math.degrees(math.atan2(1, 4 - x)), abs=1.5 + 1.8)
    assert static[0] - moving[0] > 1.0 and math.degrees(moving[1] - static[1]) > 5.0


def one_beam_frame(azimuth, value, bins=4):
    return Frame(
        data=np.full((1, bins), value, np.float32),
        azimuths=np.array([azimuth]),
        ranges=np.arange(bins) + 0.5,
        ping_number=0,
        stamp=0.0,
        sound_speed=1500.0,
        beam_width=0.05,
        aperture=0.6,
        bin_length=1.0,
        position=(0, 0, 0),
        orientation_wxyz=(1, 0, 0, 0),
    )


def msis_config(**fields):
    c = pb.SonarConfig(
        name="m", type=pb.SONAR_TYPE_MSIS, sector_start=-math.pi, sector_stop=math.pi, scan_mode=pb.SCAN_MODE_CONTINUOUS
    )
    for k, v in fields.items():
        setattr(c, k, v)
    return c


def test_a_scan_keeps_the_latest_line_of_each_head_angle():
    scan = Scan(msis_config(step=math.pi / 2))  # four positions: astern, port, ahead, starboard
    assert scan.slots == 4
    assert scan.add(one_beam_frame(-math.pi, 1.0)).data[:, 0].tolist() == [1, 0, 0, 0]
    scan.add(one_beam_frame(-math.pi / 2 + 0.01, 2.0))  # within half a step of port
    scan.add(one_beam_frame(math.pi / 2, 4.0))
    assert not scan.complete  # ahead was never pinged (a dropped frame)
    whole = scan.add(one_beam_frame(math.pi, 3.0))  # astern again, from the other side of ±π
    assert whole.data[:, 0].tolist() == [3, 2, 0, 4]
    assert not scan.complete  # five pings, still a slot short
    scan.add(one_beam_frame(0.0, 5.0))
    assert scan.complete
    assert whole.azimuths == pytest.approx([-math.pi, -math.pi / 2, 0, math.pi / 2])
    assert whole.beam_width == pytest.approx(math.pi / 2)  # the fan covers the circle
    # A sector of 45° in 10° steps: positions −20°, −10°, …, 20°; pings beyond it go to the ends.
    sector = Scan(
        msis_config(
            step=math.radians(10),
            scan_mode=pb.SCAN_MODE_SECTOR,
            sector_start=math.radians(-20),
            sector_stop=math.radians(25),
        )
    )
    assert sector.slots == 5
    assert [sector.slot(math.radians(a)) for a in (-20, -11, 0, 20, 24)] == [0, 1, 2, 4, 4]
    with pytest.raises(ValueError, match="is not an MSIS"):
        Scan(pb.SonarConfig(name="f", type=pb.SONAR_TYPE_FLS))


def test_view_draws_a_whole_scan_with_the_posts_in_it(daemon, tmp_path):
    url = daemon("--config", CONFIG, "--max-range", MAX_RANGE)  # the flag sets the MSIS's range
    with sonarsim.Client(url) as c:
        config = c.config("msis")
        assert config.max_range == MAX_RANGE
        layout = fan_layout(Scan(config).add(c.ping("msis")), size=600, labels=False)
    out = tmp_path / "scan.png"
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "sonarsim",
            "view",
            url,
            "--out",
            str(out),
            "--size",
            "600",
            "--mode",
            "fast",
            "--no-grid",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    assert f"wrote {out}: ping " in r.stdout
    img = cv2.imread(str(out))
    assert img.shape[:2] == (layout.height, layout.width)
    darkest = cv2.applyColorMap(np.zeros((1, 1), np.uint8), cv2.COLORMAP_INFERNO)[0, 0]

    def brightest(bearing_deg, r0, r1):
        """The brightest pixel along the bearing from r0 to r1 m, as its distance from the darkest colour."""
        best = 0
        for rr in np.linspace(r0, r1, 12):
            x, y = layout.pixel(rr, math.radians(bearing_deg))
            best = max(best, int(np.abs(img[int(y), int(x)].astype(int) - darkest.astype(int)).sum()))
        return best

    # From the grid's centre each side post of the inner ring stands 3.85 m away (the scene's
    # README) on its bearing; half-way between two of them (22.5°) there is nothing before the seabed.
    for bearing_deg in (0, 90, 180, -90):
        assert brightest(bearing_deg, 3.85, 4.0) > 60, bearing_deg
        assert brightest(bearing_deg, 1.0, 3.7) == 0, bearing_deg
    assert brightest(22.5, 1.0, 9.0) == 0
