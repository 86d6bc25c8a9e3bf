"""A side-scan sonar (SSS) served over the native protocol, over a flat seabed, and its waterfall.

Every expectation is derived here from geometry and the echo model (server/src/acoustics/MODEL.md):
a flat seabed at altitude h is met at slant range r by the ray at depression δ = asin(h / r), at
ground range √(r² − h²) and grazing angle δ; a channel tilted `tilt` down with a vertical
beamwidth w covers depressions tilt − w/2 to tilt + w/2.
"""

import math
import subprocess
import sys

import cv2
import numpy as np
import pytest
import sonarsim
from sonarsim import sonarsim_pb2 as pb
from sonarsim.client import ping_rate
from sonarsim.frame import Frame
from sonarsim.waterfall import Waterfall, waterfall_image

MU = 0.3  # the seabed's Lambert μ
BINS, MAX_RANGE = 800, 40.0
BIN = MAX_RANGE / BINS  # 5 cm, from 0 m
SEABED = (
    '<model name="seabed"><static>true</static><link name="l"><visual name="v"><geometry><plane>'
    "<normal>0 0 1</normal><size>400 400</size></plane></geometry>"
    "<sonarsim:reflectivity>{mu}</sonarsim:reflectivity></visual></link></model>"
)
BOX = (
    '<model name="{name}"><static>true</static><pose>{x} {y} 0.5 0 0 0</pose><link name="l"><visual name="v">'
    "<geometry><box><size>1 1 1</size></box></geometry>"
    "<sonarsim:reflectivity>1</sonarsim:reflectivity></visual></link></model>"
)


def serve(daemon, tmp_path, scene, sonar="", altitude=5.0):
    """A daemon on `scene` with one SSS named sss (YAML flow-map keys `sonar` added), the vehicle
    `altitude` above the origin facing east: port is north (+y), starboard south."""
    cfg = tmp_path / "sss.yaml"
    cfg.write_text(
        f"scene: {scene}\nvehicle_pose: {{xyz: [0, 0, {altitude}]}}\nsonars:\n"
        f"  - {{name: sss, type: sss, bins: {BINS}, min_range: 0, max_range: {MAX_RANGE}, "
        f"sound_speed: 1500, horizontal_beamwidth_deg: 1, dtype: f32{', ' + sonar if sonar else ''}}}\n"
    )
    return sonarsim.Client(daemon("--config", cfg))


def bin_of(r):
    return math.floor(r / BIN)


def lit(line):
    """First and last bins with an echo."""
    nonzero = np.flatnonzero(line > 0)
    return (int(nonzero[0]), int(nonzero[-1])) if nonzero.size else (None, None)


def seabed_echo(h, tilt, r0, r1, beam_width=math.radians(1)):
    """The seabed's echo over slant ranges [r0, r1] (20 log r gain, MODEL.md: E = μ cos ψ dΩ): the ray
    at depression δ meets it at r = h / sin δ with cos ψ = h / r; it lies at elevation tilt − δ in the
    channel, where dΩ = β cos(tilt − δ) dδ, and dδ = h dr / (r √(r² − h²))."""
    r = np.linspace(r0, r1, 20001)
    density = MU * beam_width * h * h * np.cos(tilt - np.arcsin(h / r)) / (r * r * np.sqrt(r * r - h * h))
    return float(np.trapezoid(density, r))


def window(line, r0, r1):
    return float(line[bin_of(r0) : bin_of(r1)].sum(dtype=np.float64))


# --- the config --------------------------------------------------------------------------------


def test_the_config_is_a_side_scan_of_two_beams_with_its_tilt(daemon, world, tmp_path):
    with serve(daemon, tmp_path, world(SEABED.format(mu=MU)), "tilt_deg: 25, vertical_beamwidth_deg: 40") as c:
        config = c.config("sss")
        assert config.type == pb.SONAR_TYPE_SSS
        assert (config.beams, config.bins) == (2, BINS)
        assert math.degrees(config.fov) == pytest.approx(1.0)
        assert math.degrees(config.aperture) == pytest.approx(40.0)
        assert math.degrees(config.tilt) == pytest.approx(25.0)
        # Both channels ping at once, once per round trip: 1500 / 80 = 18.75 Hz, capped at 15.
        assert ping_rate(config) == pytest.approx(15.0)
        assert c.stats().sonars[0].ping_rate == pytest.approx(15.0)
        changed = c.configure("sss", tilt=math.radians(10), max_range=20.0)
        assert math.degrees(changed.tilt) == pytest.approx(10.0)
        assert c.stats().sonars[0].ping_rate == pytest.approx(min(15.0, 1500 / 40))
        with pytest.raises(sonarsim.ServerError, match=r"beams: an sss has two beams \(port and starboard\), got 1"):
            c.configure("sss", beams=1)
        with pytest.raises(sonarsim.ServerError, match=r"tilt_deg: must be within \[0, 90\] degrees"):
            c.configure("sss", tilt=-0.1)
        with pytest.raises(sonarsim.ServerError, match="step: not a field of an sss sonar"):
            c.configure("sss", step=0.1)
        assert math.degrees(c.config("sss").tilt) == pytest.approx(10.0)  # refused updates change nothing


def test_a_frame_is_port_then_starboard_abeam_and_tilted(daemon, world, tmp_path):
    with serve(daemon, tmp_path, world(SEABED.format(mu=MU)), "tilt_deg: 20") as c:
        request = pb.Envelope()
        request.request_id = 7
        request.ping_request.sonar = "sss"
        c.send(request)
        reply = c.receive()
        while reply.request_id != 7:
            reply = c.receive()
        m = reply.sonar_frame
    assert (m.beams, m.bins) == (2, BINS)
    assert list(m.beam_azimuths) == pytest.approx([-math.pi / 2, math.pi / 2])  # beam 0 port, beam 1 starboard
    assert list(m.beam_elevations) == pytest.approx([-math.radians(20)] * 2)
    assert list(m.rx_beamwidths) == pytest.approx([math.radians(1)] * 2)
    assert list(m.tx_beamwidths) == pytest.approx([math.radians(50)] * 2)
    # The sonar on the vehicle, neither turned nor tilted.
    assert (m.sonar_pose.position.z, m.sonar_pose.orientation.w) == pytest.approx((5.0, 1.0))


# --- a flat seabed -------------------------------------------------------------------------------


def test_a_hard_cut_beam_meets_the_seabed_between_its_edges_with_the_grazing_law(daemon, world, tmp_path):
    """30° down, 40° wide: depressions 10° to 50°. From h = 5 m the near edge meets the seabed at
    5 / sin 50° = 6.53 m and the far edge at 5 / sin 10° = 28.79 m; nothing comes back before
    (the water column) or after; between them the echo is the seabed's at its grazing angle."""
    tilt = math.radians(30)
    with serve(daemon, tmp_path, world(SEABED.format(mu=MU)), "tilt_deg: 30, vertical_beamwidth_deg: 40") as c:
        f = c.ping("sss")
    for beam in (0, 1):
        first, last = lit(f.data[beam])
        assert first == pytest.approx(bin_of(5 / math.sin(math.radians(50))), abs=1), beam
        assert last == pytest.approx(bin_of(5 / math.sin(math.radians(10))), abs=1), beam
        for r in (8.0, 12.0, 18.0, 25.0):
            expected = seabed_echo(5.0, tilt, r, r + 1)
            assert window(f.data[beam], r, r + 1) == pytest.approx(expected, rel=0.005), (beam, r)
    # A flat seabed is symmetric about the track: port and starboard are mirror images.
    np.testing.assert_allclose(f.data[0], f.data[1], rtol=1e-5, atol=0)
    assert f.first_returns is None  # a side-scan's frames carry none


@pytest.mark.parametrize("altitude", [3.0, 5.0, 8.0])
def test_with_the_beam_pattern_the_nadir_gap_is_the_altitude(daemon, world, tmp_path, altitude):
    """A 50° beam's pattern is rendered out to its first nulls, k sin θ = π with
    k = 1.39156 / sin 25°: θ = ±72.57° about the axis, which tilted 20° down reaches 92.57° of
    depression, past nadir. The first echo on each side is the seabed straight below."""
    with serve(
        daemon,
        tmp_path,
        world(SEABED.format(mu=MU)),
        "tilt_deg: 20, vertical_beamwidth_deg: 50, " "acoustics: {beam_pattern: true}",
        altitude=altitude,
    ) as c:
        f = c.ping("sss")
    for beam in (0, 1):
        first, last = lit(f.data[beam])
        assert first == pytest.approx(bin_of(altitude), abs=1), (beam, altitude)
        assert last == BINS - 1  # the pattern's far side stays on the seabed (20° − 72.57° < 0)
        assert f.data[beam][: bin_of(altitude) - 1].sum() == 0  # the water column


def test_port_and_starboard_are_mirror_images_over_a_symmetric_seabed(daemon, world, tmp_path):
    scene = world(SEABED.format(mu=MU) + BOX.format(name="north", x=0, y=10) + BOX.format(name="south", x=0, y=-10))
    with serve(daemon, tmp_path, scene, "tilt_deg: 20") as c:
        f = c.ping("sss")
    # The boxes' near top edges 9.5 m across and 4 m below: √(9.5² + 4²) = 10.31 m.
    assert f.data[0][bin_of(10.2) : bin_of(10.6)].max() > 10 * f.data[0][bin_of(9.6) : bin_of(10.0)].max()
    # A cube's faces are split into triangles along diagonals that the mirror flips, so the pixels
    # on its edges are rasterised differently on each side: bins there agree to 1e-4, the rest exactly.
    np.testing.assert_allclose(f.data[0], f.data[1], rtol=1e-3, atol=0)
    assert (f.data[0] == f.data[1]).mean() > 0.95
    # Off the symmetry the lines differ: a box to starboard only.
    with serve(
        daemon,
        tmp_path,
        world(SEABED.format(mu=MU) + BOX.format(name="south", x=0, y=-10), name="s.sdf"),
        "tilt_deg: 20",
    ) as c:
        g = c.ping("sss")
    assert window(g.data[1], 10.2, 11.3) > 10 * window(g.data[0], 10.2, 11.3)


# --- the waterfall -------------------------------------------------------------------------------


def sss_config(max_range=40.0, bins=800):
    return pb.SonarConfig(name="sss", type=pb.SONAR_TYPE_SSS, beams=2, bins=bins, min_range=0, max_range=max_range)


def ping(x, port=(), starboard=(), y=0.0, z=5.0, number=0):
    """A synthetic SSS ping at (x, y, z) with 1 in the bins at the slant ranges given."""
    data = np.zeros((2, BINS), np.float32)
    for beam, ranges in ((0, port), (1, starboard)):
        for r in ranges:
            data[beam, bin_of(r)] = 1.0
    return Frame(
        data=data,
        azimuths=np.array([-math.pi / 2, math.pi / 2]),
        ranges=(np.arange(BINS) + 0.5) * BIN,
        ping_number=number,
        stamp=0.0,
        sound_speed=1500.0,
        beam_width=math.radians(1),
        aperture=math.radians(50),
        bin_length=BIN,
        position=(x, y, z),
        orientation_wxyz=(1, 0, 0, 0),
    )


def test_a_waterfall_places_each_line_by_the_distance_moved():
    fall = Waterfall(sss_config(), resolution=0.1)
    assert fall.across.size == 800
    assert (fall.across[0], fall.across[-1]) == pytest.approx((-39.95, 39.95))
    # Speeding up: 0.1, 0.2 then 0.3 m between pings, and a diagonal 0.3 × 0.4 m step (0.5 m).
    for k, (x, y) in enumerate([(0, 0), (0.1, 0), (0.3, 0), (0.6, 0), (0.9, 0.4)]):
        fall.add(ping(x, starboard=[10 + k], y=y, number=k))
    assert fall.distance == pytest.approx(1.1)
    image = fall.image
    assert image.shape == (12, 800) and fall.along[-1] == pytest.approx(1.1)
    # Pings land on rows 0, 1, 3, 6 and 11; the rows between take the nearer ping's line. Ping k's
    # echo, one 5 cm bin at 10 + k m, is half of the 10 cm column from 10 + k m.
    line_of = [0, 1, 1, 2, 2, 3, 3, 3, 3, 4, 4, 4]
    assert [int(np.argmax(row)) for row in image] == [400 + 100 + 10 * k for k in line_of]
    assert image.max(axis=1) == pytest.approx([0.5] * 12)
    assert (image > 1e-6).sum(axis=1).tolist() == [1] * 12
    # A ping that has not moved a row replaces the last line.
    fall.add(ping(0.92, y=0.4, starboard=[20.01]))
    assert fall.image.shape == (12, 800) and int(np.argmax(fall.image[-1])) == 400 + 200


def test_slant_range_keeps_the_water_column_and_ground_range_corrects_for_the_altitude():
    # One bin lit on each side: 13 m to starboard, 3 m to port (under the 5 m altitude).
    f = ping(0, port=[3.01], starboard=[13.01])
    slant = Waterfall(sss_config(), resolution=BIN)
    line = slant.line(f)
    # Columns as fine as the bins: bin [3.00, 3.05) m is the column 3.025 m to port.
    assert np.flatnonzero(line > 1e-6).tolist() == [800 - 1 - bin_of(3.01), 800 + bin_of(13.01)]
    assert slant.across[np.flatnonzero(line > 1e-6)] == pytest.approx([-3.025, 13.025])
    assert line.max() == pytest.approx(1.0)
    # Ground range: √(13.025² − 5²) = 12.03 m across; 3 m is under the 5 m altitude, in the water column.
    ground = Waterfall(sss_config(), resolution=BIN, seabed_z=0.0)
    line = ground.line(f)
    lit_columns = np.flatnonzero(line > 1e-6)
    assert lit_columns.size and (ground.across[lit_columns] > 0).all()
    centre = (ground.across[lit_columns] * line[lit_columns]).sum() / line[lit_columns].sum()
    assert centre == pytest.approx(math.sqrt(13.025**2 - 25), abs=BIN / 2)
    # The bin's energy is spread over the columns it covers (dx = r dr / x: 1.08 columns), not lost.
    assert line[lit_columns].sum() == pytest.approx(13.025 / math.sqrt(13.025**2 - 25), rel=0.01)
    # The seabed 1 m below the world's z = 0: the sonar is 6 m up.
    deeper = Waterfall(sss_config(), resolution=BIN, seabed_z=-1.0)
    line = deeper.line(f)
    lit_columns = np.flatnonzero(line > 1e-6)
    centre = (deeper.across[lit_columns] * line[lit_columns]).sum() / line[lit_columns].sum()
    assert centre == pytest.approx(math.sqrt(13.025**2 - 36), abs=BIN / 2)
    with pytest.raises(ValueError, match="is not an SSS"):
        Waterfall(pb.SonarConfig(name="f", type=pb.SONAR_TYPE_FLS))


def test_the_waterfall_image_has_the_newest_line_on_top_and_port_on_the_left():
    fall = Waterfall(sss_config(max_range=10.0, bins=200), resolution=0.05)
    for k in range(400):
        fall.add(ping(0.05 * k, port=[5.0] if k == 0 else [], starboard=[5.0] if k == 399 else [], number=k))
    img = waterfall_image(fall, size=400, labels=False)
    assert img.shape == (400, 400, 3)
    darkest = cv2.applyColorMap(np.zeros((1, 1), np.uint8), cv2.COLORMAP_INFERNO)[0, 0]
    bright = np.argwhere(np.abs(img.astype(int) - darkest.astype(int)).sum(axis=2) > 100)
    # The first ping (port, 5 m) at the bottom left, the last (starboard, 5 m) at the top right.
    assert {(int(r) // 100, int(c) // 100) for r, c in bright} == {(3, 0), (0, 3)}


def test_a_waterfall_puts_targets_where_they_are_in_metres_though_the_vehicle_speeds_up(daemon, world, tmp_path):
    """The vehicle drives east along y = 0, 5 m up, from x = 2 to 18 m, speeding up from 2 to
    16 cm a ping. Boxes (1 m cubes) stand to starboard at x = 6 and 14 m, 12 m off the track, and to
    port at x = 10 m, 8 m off. In ground range over the seabed (z = 0) each must appear at its
    along-track position, as long along-track as it is (1 m plus the beam's 1° footprint: 0.2 m),
    and across-track where its echo and shadow fall: a box's near top edge (11.5 m off, 1 m up) is
    at slant range √(11.5² + 4²), which over a flat seabed reads √(11.5² + 4² − 5²) = 11.10 m
    (layover: it stands 1 m above the seabed); its near foot at 11.5 m, its far top edge at
    √(12.5² + 4² − 5²) = 12.14 m; behind it the ray over that edge meets the seabed at
    12.5 · 5 / 4 = 15.63 m, and the seabed between is in its shadow."""
    scene = world(
        SEABED.format(mu=0.01)
        + BOX.format(name="a", x=6, y=-12)
        + BOX.format(name="b", x=14, y=-12)
        + BOX.format(name="c", x=10, y=8)
    )
    with serve(daemon, tmp_path, scene, "tilt_deg: 20, vertical_beamwidth_deg: 50") as c:
        fall = Waterfall(c.config("sss"), seabed_z=0.0)
        k, x = 0, 2.0
        while x <= 18.0:
            fall.add(c.ping("sss", position=(x, 0, 5), stamp=k))
            last = x
            k += 1
            x = 2.0 + 0.02 * k + 0.0004 * k * k
    assert fall.distance == pytest.approx(last - 2.0)
    image, along, across = fall.image, fall.along + 2.0, fall.across
    seabed = np.median(image, axis=0)  # per column, over the whole track: the bare seabed

    def target(lo, hi):
        """Rows and columns of (across-track) [lo, hi] m whose echo is 20× the bare seabed's."""
        cols = (across >= lo) & (across <= hi)
        bright = image[:, cols] > 20 * seabed[cols]
        return np.flatnonzero(bright.any(axis=1)), across[cols][bright.any(axis=0)]

    for x_box, side in ((6, 1), (14, 1), (10, -1)):
        off = 12.0 if side > 0 else 8.0
        near_top = math.sqrt((off - 0.5) ** 2 + 16 - 25)
        far_top = math.sqrt((off + 0.5) ** 2 + 16 - 25)
        lo, hi = sorted((side * (near_top - 0.2), side * (far_top + 0.2)))
        rows, cols = target(lo, hi)
        rows = rows[np.abs(along[rows] - x_box) < 2.0]
        assert rows.size, (x_box, side)
        # Along-track: centred on the box, 1 m + 0.2 m long (to a row and a ping's step either side).
        assert along[rows].mean() == pytest.approx(x_box, abs=0.12), (x_box, side)
        assert along[rows[-1]] - along[rows[0]] == pytest.approx(1.2, abs=0.35), (x_box, side)
        # Across-track: between the near top edge's layover and the far top edge.
        assert np.abs(cols).min() == pytest.approx(near_top, abs=0.15), (x_box, side)
        assert np.abs(cols).max() == pytest.approx(far_top, abs=0.15), (x_box, side)
        # Behind it, its shadow, to where the ray over its far top edge meets the seabed.
        row = int(np.argmin(np.abs(along - x_box)))
        ground = (off + 0.5) * 5 / 4
        behind = (np.abs(across) > far_top + 0.15) & (np.abs(across) < ground - 0.15) & (np.sign(across) == side)
        assert image[row, behind].max() == 0, (x_box, side)
        beyond = (np.abs(across) > ground + 0.15) & (np.abs(across) < ground + 1) & (np.sign(across) == side)
        assert image[row, beyond].min() > 0, (x_box, side)


def test_view_writes_the_waterfall_of_a_driven_vehicle(daemon, world, tmp_path):
    scene = world(SEABED.format(mu=0.01) + BOX.format(name="b", x=10, y=-8))
    cfg = tmp_path / "view.yaml"
    cfg.write_text(
        f"scene: {scene}\nvehicle_pose: {{xyz: [0, 0, 5]}}\nsonars:\n"
        "  - {name: sss, type: sss, bins: 400, min_range: 0, max_range: 10, tilt_deg: 20}\n"
    )
    url = daemon("--config", cfg)
    out = tmp_path / "fall.png"
    # 1500 / 20 = 75 Hz is capped at 15: 2 m/s is 2/15 m a ping; 20 m of waterfall (as long as it is
    # wide) is 150 steps, 151 pings.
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
            "400",
            "--drive",
            "2",
            "--seabed-z",
            "0",
            "--no-grid",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    assert f"wrote {out}: ping 150, 400x400" in r.stdout
    img = cv2.imread(str(out)).astype(int)
    # Each pixel's level (0..255 over 50 dB below the peak) from the colour map.
    lut = cv2.applyColorMap(np.arange(256, dtype=np.uint8).reshape(-1, 1), cv2.COLORMAP_INFERNO)[:, 0].astype(int)
    level = np.abs(img[:, :, None, :] - lut[None, None]).sum(axis=3).argmin(axis=2)
    rows, cols = np.nonzero(level >= 230)  # within 5 dB of the peak: the box
    # 20 m along-track over 400 rows, newest on top: the box at x = 10 m, 10 m after the start,
    # is 10 m from the top. 20 m across-track over 400 columns, the track in the middle, starboard
    # right: the box's echo is between its near top edge's layover, √(7.5² + 4² − 5²) = 6.87 m,
    # and its far top edge, √(8.5² + 4² − 5²) = 7.95 m.
    assert rows.size > 0
    assert rows.min() >= 200 - 0.7 * 20 and rows.max() <= 200 + 0.7 * 20
    assert cols.min() >= 200 + (6.87 - 0.2) * 20 and cols.max() <= 200 + (7.95 + 0.2) * 20
