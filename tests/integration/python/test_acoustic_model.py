"""The acoustic model on the real renderer (server/src/acoustics/MODEL.md): spreading and
absorption, ensonified area, side lobes, speckle and seeds, each against numbers derived here.

Scenes are written per test: plates facing the sonar, a small sphere, a flat seabed. Every sonar
uses f32 frames, so the echo energy is compared as computed.
"""

import math

import numpy as np
import pytest
import sonarsim
from scipy import stats
from sonarsim import sonarsim_pb2

PLATE = (
    '<model name="{name}"><static>true</static><pose>{x} {y} 0 0 0 0</pose><link name="l">'
    '<visual name="v"><geometry><box><size>0.01 {a} {a}</size></box></geometry>'
    "<sonarsim:reflectivity>0.5</sonarsim:reflectivity></visual></link></model>"
)
SEABED = (
    '<model name="seabed"><static>true</static><link name="l"><visual name="v"><geometry><plane>'
    "<normal>0 0 1</normal><size>200 200</size></plane></geometry>"
    "<sonarsim:reflectivity>0.3</sonarsim:reflectivity></visual></link></model>"
)


def serve(daemon, tmp_path, world, sonar, vehicle=(0, 0, 0)):
    """A daemon on `world` with one sonar of YAML flow-map text `sonar`; returns a Client."""
    cfg = tmp_path / "sonar.yaml"
    cfg.write_text(
        f"scene: {world}\nvehicle_pose: {{xyz: [{vehicle[0]}, {vehicle[1]}, {vehicle[2]}]}}\n"
        f"sonars:\n  - {{name: s, {sonar}}}\n"
    )
    return sonarsim.Client(daemon("--config", cfg))


# Francois–Garrison at 100 kHz, 10 °C, 35 ppt, pH 8, at the surface: 33.6 dB/km, its published check value.
WATER = "water: {temperature: 10, salinity: 35, depth: 0, ph: 8}"
ALPHA = 0.0336  # dB/m


@pytest.mark.parametrize(
    "target, size, spreading",
    [
        # A plate 0.4 m square is a point target: its echo falls as 40 log r. Raster coverage of its
        # edges (0.23° at 40 m, on 0.005° pixels) is the 0.1 dB of slack.
        ("point", 0.4, 40),
        # A wall that fills the 2° field is an extended target: its ensonified area grows as r², so
        # its echo falls as 20 log r; no edge is drawn, and the field's corners are 0.03 % further.
        ("extended", 40.0, 20),
    ],
)
def test_the_same_target_at_10_and_40_m_differs_by_spreading_and_absorption(
    daemon, world, tmp_path, target, size, spreading
):
    # The target's face at x = 50.045, pinged from 10.05 m and 40.05 m away: a bin centre both
    # times (bins of 0.1 m from 0).
    face = 50.045
    scene = world(PLATE.format(name="target", x=face + 0.005, y=0, a=size))
    fov = 10 if target == "point" else 2
    sonar = (
        f"fov_deg: {fov}, aperture_deg: {fov}, beams: 32, bins: 500, min_range: 0, max_range: 50, "
        f"sound_speed: 1500, frequency: 100000, render_size: [2048, 2048], acoustics: {{tvg: 'off', {WATER}}}"
    )
    with serve(daemon, tmp_path, scene, sonar) as c:
        near = c.ping("s", position=(face - 10.05, 0, 0)).data.sum(dtype=np.float64)
        far = c.ping("s", position=(face - 40.05, 0, 0)).data.sum(dtype=np.float64)
    expected = spreading * math.log10(40.05 / 10.05) + 2 * ALPHA * 30  # and 2αr, out and back
    assert 10 * math.log10(near / far) == pytest.approx(expected, abs=0.1 if target == "point" else 0.01)


def test_energy_scales_with_the_ensonified_area(daemon, world, tmp_path):
    """Plates of 0.2 m and 0.4 m at 10 m: 4× the area, 4× the echo. A wall that fills the field:
    its ensonified area is the field's solid angle times r², and its echo in proportion."""
    sonar = (
        "fov_deg: 4, aperture_deg: 4, beams: 16, bins: 200, min_range: 5, max_range: 15, sound_speed: 1500, "
        "render_size: [2048, 2048]"
    )  # fine pixels: the plates' edges cost < 0.5 %
    energies = {}
    for a in (0.2, 0.4):
        with serve(daemon, tmp_path, world(PLATE.format(name="p", x=10.005, y=0, a=a), name=f"p{a}.sdf"), sonar) as c:
            energies[a] = c.ping("s").data.sum(dtype=np.float64)
    assert energies[0.4] / energies[0.2] == pytest.approx(4.0, rel=0.005)
    with serve(daemon, tmp_path, world(PLATE.format(name="w", x=10.005, y=0, a=20), name="wall.sdf"), sonar) as c:
        wall = c.ping("s").data.sum(dtype=np.float64)
    # With a 20 log r gain an area a at range r returns μ a / r² (MODEL.md); the field of width W and
    # true-elevation aperture H subtends W · 2 sin(H/2) sr. Off-axis incidence (cos ψ ≥ cos 2.8°)
    # and the range the wall's corners add are within 0.2 %.
    field = math.radians(4) * 2 * math.sin(math.radians(2))
    assert (energies[0.2] / wall) == pytest.approx((0.2**2 / 10.0**2) / field, rel=0.004)


def line_pattern_mean(lo, hi, k, n=4001):
    """The mean of sinc²(k sin θ) over [lo, hi], by the trapezoid rule (numpy's sinc is sin(πx)/(πx))."""
    theta = np.linspace(lo, hi, n)
    return np.trapezoid(np.sinc(k * np.sin(theta) / np.pi) ** 2, theta) / (hi - lo)


@pytest.mark.parametrize("width_in_beams", [1, 4])
def test_a_bright_target_leaks_into_its_neighbours_at_the_side_lobe_level(daemon, world, tmp_path, width_in_beams):
    """Beams as wide as their spacing, and beams four spacings wide (a Gemini 720is: 1.0° beams every 0.25°)."""
    beams, fov = 64, 32.0
    spacing = math.radians(fov / beams)
    width = width_in_beams * spacing
    target = 40  # centre at −16° + 40.5 · 0.5° = 4.25°, to starboard
    azimuth = math.radians(-fov / 2 + (target + 0.5) * fov / beams)
    sphere = (
        '<model name="ball"><static>true</static><pose>{x} {y} 0 0 0 0</pose><link name="l"><visual name="v">'
        "<geometry><sphere><radius>0.02</radius></sphere></geometry>"
        "<sonarsim:reflectivity>1</sonarsim:reflectivity></visual></link></model>"
    )
    scene = world(sphere.format(x=10 * math.cos(azimuth), y=-10 * math.sin(azimuth)))
    # Pixels of 0.016°: the 0.23° sphere is drawn (the automatic size, a few pixels a beam, may miss it).
    base = (
        f"fov_deg: {fov}, aperture_deg: 10, beams: {beams}, bins: 200, min_range: 5, max_range: 15, "
        f"sound_speed: 1500, render_size: [2048, 640], beam_width_deg: {math.degrees(width)}"
    )
    per_beam = {}
    for pattern in ("false", "true"):
        with serve(daemon, tmp_path, scene, base + f", acoustics: {{beam_pattern: {pattern}}}") as c:
            frame = c.ping("s")
            per_beam[pattern] = frame.data.sum(axis=1, dtype=np.float64)
    assert frame.beam_width == pytest.approx(width, rel=1e-6)
    off, on = per_beam["false"], per_beam["true"]
    assert off[target] > 0.999 * off.sum()  # without the pattern the sphere is in its own beam only
    # sinc² with its −3 dB width `width`: half power where k sin(width/2) = 1.39156.
    k = 1.3915573782515103 / math.sin(width / 2)
    main = line_pattern_mean(-spacing / 2, spacing / 2, k)
    for m in range(1, 8):
        level = line_pattern_mean((m - 0.5) * spacing, (m + 0.5) * spacing, k) / main
        for neighbour in (target - m, target + m):
            assert on[neighbour] / on[target] == pytest.approx(level, rel=1e-3), m
    if width_in_beams == 1:
        # The first side lobe of sinc² peaks at −13.26 dB; averaged over a beam the leak stays below it.
        assert 10 * math.log10(on[target + 2] / on[target]) < -13.26
    else:
        # Beams whose centres lie within ±width/2 of the target (±1°) see it above half power: m = 0, ±1;
        # m = ±2 sits right at ±1°, the half-power edge itself, and sees about half.
        assert (on / on[target] > 0.6).sum() == 3
        assert on[target + 2] / on[target] == pytest.approx(0.5, abs=0.05)


@pytest.mark.parametrize(
    "preset, fov, apart, resolved",
    [
        # Two small spheres d apart at 10 m. 1° beams blur them into one echo, brightest between
        # them; 0.625° beams show a dip between two. With sinc² beams of −3 dB width w the echo midway
        # is 2 b(d/2) / (1 + b(d)) of the peaks: 1.17 at w = 1° (d = 0.762°), 0.64 at w = 0.625° (d = 0.781°).
        ("oculus_m750d_lf", 130.0, 3, False),  # 3 beams of 130°/512 = 0.762°
        ("oculus_m750d_hf", 80.0, 5, True),  # 5 beams of 80°/512 = 0.781°
    ],
)
def test_the_oculus_presets_resolve_by_their_beam_widths(daemon, world, tmp_path, preset, fov, apart, resolved):
    beams = 512
    spacing = math.radians(fov / beams)
    first = 300
    sphere = (
        '<model name="b{i}"><static>true</static><pose>{x} {y} 0 0 0 0</pose><link name="l"><visual name="v">'
        "<geometry><sphere><radius>0.01</radius></sphere></geometry>"
        "<sonarsim:reflectivity>1</sonarsim:reflectivity></visual></link></model>"
    )
    models = ""
    for i, b in enumerate((first, first + apart)):
        azimuth = -math.radians(fov) / 2 + (b + 0.5) * spacing
        models += sphere.format(i=i, x=10 * math.cos(azimuth), y=-10 * math.sin(azimuth))
    scene = world(models)
    # 0.005° × 0.014° pixels: the 0.11° spheres cover some 20 × 8 of them.
    base = f"preset: {preset}, bins: 100, min_range: 5, max_range: 15, sound_speed: 1500, render_size: [4096, 2048]"
    per_beam = {}
    for pattern in ("false", "true"):
        with serve(daemon, tmp_path, scene, base + f", acoustics: {{beam_pattern: {pattern}}}") as c:
            frame = c.ping("s")
            per_beam[pattern] = frame.data.sum(axis=1, dtype=np.float64)
    assert frame.beams == beams
    off, on = per_beam["false"], per_beam["true"]
    assert off[first] + off[first + apart] > 0.999 * off.sum()  # each sphere in its own beam
    width = frame.beam_width
    k = 1.3915573782515103 / math.sin(width / 2)
    main = line_pattern_mean(-spacing / 2, spacing / 2, k)
    kernel = [1.0] + [line_pattern_mean((m - 0.5) * spacing, (m + 0.5) * spacing, k) / main for m in range(1, 12)]
    for b in range(first - 6, first + apart + 7):
        expected = sum(kernel[abs(b - t)] * off[t] for t in (first, first + apart) if abs(b - t) < len(kernel))
        print(b, on[b], expected, on[b] / expected)
    peaks = min(on[first], on[first + apart])
    between = on[first + 1 : first + apart].min()
    assert (between < peaks) == resolved, between / peaks


def test_the_vertical_pattern_weighs_each_elevation_and_reaches_past_the_aperture(daemon, world, tmp_path):
    """Small spheres at 10 m: one on the axis, one at a quarter of the 20° aperture, one at 0.6 of it,
    outside the −3 dB edge but inside the first null. The two-way pattern b(el)² weighs each."""
    aperture = math.radians(20)
    k = 1.3915573782515103 / math.sin(aperture / 2)  # −3 dB at ±aperture/2
    sphere = (
        '<model name="b{i}"><static>true</static><pose>{x} {y} {z} 0 0 0</pose><link name="l"><visual name="v">'
        "<geometry><sphere><radius>0.04</radius></sphere></geometry>"
        "<sonarsim:reflectivity>1</sonarsim:reflectivity></visual></link></model>"
    )
    elevations = [0.0, aperture / 4, 0.6 * aperture]
    beams = [4, 12, 20]  # each sphere in a beam of its own: 1° beams from −12°
    models = ""
    for i, (el, b) in enumerate(zip(elevations, beams)):
        az = math.radians(-12 + (b + 0.5) * 1.0)
        models += sphere.format(
            i=i, x=10 * math.cos(el) * math.cos(az), y=-10 * math.cos(el) * math.sin(az), z=10 * math.sin(el)
        )
    scene = world(models)
    # The pattern renders out to its first nulls, ±asin(π/k) = ±23.08°; the rows are scaled so that
    # both renders have the same pixel pitch on the image plane (its height goes as tan).
    rows = {"false": 1200, "true": round(1200 * math.tan(math.asin(math.pi / k)) / math.tan(aperture / 2))}
    energy = {}
    for pattern in ("false", "true"):
        sonar = (
            "fov_deg: 24, aperture_deg: 20, beams: 24, bins: 100, min_range: 5, max_range: 15, "
            f"sound_speed: 1500, render_size: [1400, {rows[pattern]}], acoustics: {{beam_pattern: {pattern}}}"
        )
        with serve(daemon, tmp_path, scene, sonar) as c:
            energy[pattern] = c.ping("s").data.sum(axis=1, dtype=np.float64)[beams]
    on, off = energy["true"], energy["false"]
    assert off[2] == 0.0  # outside the aperture: not seen without the pattern
    two_way = [np.sinc(k * math.sin(el) / np.pi) ** 4 for el in elevations]  # b² = sinc⁴
    assert on[0] == pytest.approx(off[0] * two_way[0], rel=0.01)
    assert on[1] == pytest.approx(off[1] * two_way[1], rel=0.01)
    assert on[2] == pytest.approx(off[0] * two_way[2], rel=0.02)  # the same sphere, as seen on the axis


def test_materials_return_by_their_law_and_the_config_adds_its_own(daemon, world, tmp_path):
    """Three 0.5 m plates 10 m ahead, facing the sonar, at −6°, 0° and 6°: sand (Lambert, Mackenzie's
    μ = −27 dB), steel (no μ: its power reflection coefficient R², from ρc) and a `hull` the config
    defines (μ = −10 dB), found from its visual's name. At normal incidence each returns μ dΩ."""
    plate = (
        '<model name="{m}"><static>true</static><pose>{x} {y} 0 0 0 {yaw}</pose><link name="l">'
        '<visual name="{v}"><geometry><box><size>0.01 0.5 0.5</size></box></geometry>{tag}</visual></link></model>'
    )
    models = ""
    for m, v, tag, az in (
        ("a", "v", "<sonarsim:material>sand</sonarsim:material>", -6),
        ("b", "v", "<sonarsim:material>steel</sonarsim:material>", 0),
        ("c", "hull_plate", "", 6),
    ):
        a = math.radians(az)
        models += plate.format(m=m, v=v, tag=tag, x=10 * math.cos(a), y=-10 * math.sin(a), yaw=-a)
    cfg = tmp_path / "m.yaml"
    cfg.write_text(
        f"scene: {world(models)}\nmaterials: {{hull: {{lambert_mu_db: -10}}}}\nsonars:\n"
        "  - {name: s, fov_deg: 24, aperture_deg: 10, beams: 24, bins: 100, min_range: 5, max_range: 15, "
        "sound_speed: 1500, render_size: [2400, 1000]}\n"
    )
    with sonarsim.Client(daemon("--config", cfg)) as c:
        beams = c.ping("s").data.sum(axis=1, dtype=np.float64)
    sand, steel, hull = beams[5:7].sum(), beams[11:13].sum(), beams[17:19].sum()  # −6°, 0°, 6° ± a beam
    # Steel in sea water: R = (7850·5960 − 1026.95·1500) / (7850·5960 + 1026.95·1500) = 0.93625.
    assert steel / sand == pytest.approx(0.93625**2 / 10**-2.7, rel=0.01)
    assert hull / sand == pytest.approx(10**-1.0 / 10**-2.7, rel=0.01)


def test_f32_db_frames_carry_the_energy_in_decibels(daemon, world, tmp_path):
    scene = world(PLATE.format(name="p", x=10.005, y=0, a=0.4))
    with serve(
        daemon,
        tmp_path,
        scene,
        "fov_deg: 10, aperture_deg: 10, beams: 8, bins: 100, min_range: 5, " "max_range: 15, sound_speed: 1500",
    ) as c:
        energy = c.ping("s").data
        c.configure("s", dtype="f32_db", db_min=-120.0, db_max=0.0)
        m = c.ping("s")
    lit = energy > 10**-12
    assert lit.any() and (~lit).any()
    # Each bin's 10 log10 E as sent (clamped to the window), and E again after decoding.
    assert m.codes[lit] == pytest.approx(10 * np.log10(energy[lit]), abs=1e-4)
    assert (m.codes[energy == 0] == -120.0).all()
    assert m.data[lit] == pytest.approx(energy[lit], rel=1e-5)


def test_the_terms_switch_at_run_time_over_the_protocol(daemon, world, tmp_path):
    """SetConfig carries the acoustic terms: turning the TVG off takes the 20 log r gain away from
    each bin; a bad value is refused with its key and changes nothing."""
    scene = world(PLATE.format(name="p", x=10.005, y=0, a=0.4))
    with serve(
        daemon,
        tmp_path,
        scene,
        "fov_deg: 10, aperture_deg: 10, beams: 8, bins: 100, min_range: 5, "
        "max_range: 15, sound_speed: 1500, acoustics: {absorption: false}",
    ) as c:
        before = c.ping("s")
        config = c.configure("s", acoustics={"tvg": "off"})
        assert (config.acoustics.tvg, config.acoustics.absorption) == (sonarsim_pb2.TVG_OFF, False)
        after = c.ping("s")
        lit = before.data > 0
        # 20 log r undone at each bin's centre range: E / r².
        r = np.broadcast_to(before.ranges, before.data.shape)[lit]
        assert after.data[lit] == pytest.approx(before.data[lit] / r**2, rel=1e-5)
        with pytest.raises(sonarsim.ServerError, match=r"acoustics.pulse_length: must be within \[0, 0.1\] s, got -1"):
            c.configure("s", acoustics={"pulse_length": -1.0})
        assert c.config("s").acoustics.pulse_length == 0.0
        c.configure("s", acoustics={"noise_floor_db": -90.0})
        assert c.config("s").acoustics.noise_floor
        assert c.configure("s", acoustics={"noise_floor": False}).acoustics.noise_floor is False


SEABED_SONAR = (
    "mount: {xyz: [0, 0, 0], rpy_deg: [0, 30, 0]}, fov_deg: 60, aperture_deg: 20, beams: 128, "
    "bins: 300, min_range: 5, max_range: 20, sound_speed: 1500, frequency: 350000, seed: 7"
)


def test_speckle_is_rayleigh_frozen_in_the_world_and_follows_the_seed(daemon, world, tmp_path):
    scene = world(SEABED)
    with (
        serve(daemon, tmp_path, scene, SEABED_SONAR + ", acoustics: {speckle: true}", vehicle=(0, 0, 5)) as c,
        serve(daemon, tmp_path, scene, SEABED_SONAR, vehicle=(0, 0, 5)) as plain,
    ):
        first, again = c.ping("s"), c.ping("s")
        mean = plain.ping("s").data
        assert first.data.tobytes() == again.data.tobytes()  # a static scene: the same speckle
        lit = mean > 0
        factor = first.data[lit] / mean[lit]
        factor = factor[factor != 1.0]  # cells with energy spread into them but no scatterer of their own
        assert factor.size > 5000
        # Intensity over the mean: exponential with mean 1 (Rayleigh amplitude).
        assert factor.mean() == pytest.approx(1.0, abs=0.05)
        assert stats.kstest(factor, "expon").pvalue > 1e-3
        assert stats.kstest(np.sqrt(factor), "rayleigh", args=(0, math.sqrt(0.5))).pvalue > 1e-3
        # 5 cm to port, the seabed under the beams is other scatterers: the speckle decorrelates.
        moved = c.ping("s", position=(0, 0.05, 5)).data
        moved_mean = plain.ping("s", position=(0, 0.05, 5)).data
        both = lit & (moved_mean > 0)
        r = np.corrcoef(first.data[both] / mean[both], moved[both] / moved_mean[both])[0, 1]
        assert abs(r) < 0.2
        assert np.corrcoef(mean[both], moved_mean[both])[0, 1] > 0.9  # while the mean echo barely changes
        c.configure("s", seed=8)
        other = c.ping("s", position=(0, 0, 5)).data
        assert other.tobytes() != first.data.tobytes()
        c.configure("s", seed=7)
        assert c.ping("s", position=(0, 0, 5)).data.tobytes() == first.data.tobytes()
