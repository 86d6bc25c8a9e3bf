"""Error against run time: the renderer's frames against the ray-traced reference, over its knobs.

    python tests/reference/accuracy.py --build build --out reports   (make report)

For each scene, the daemon renders at its automatic resolution and at coarser and finer ones (pixels
per beam, elevation samples, views), and each frame is compared with sonar_reference.Reference at a
sampling dense enough that its own error, shown by its convergence, is far below the renderer's.
Writes reports/accuracy.md, reports/accuracy.json and the figures in reports/accuracy/.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT / "clients" / "python"))

import sonarsim  # noqa: E402
from sonar_reference import FrameGeometry, Reference, Water  # noqa: E402

SIGNAL_DB = -60.0  # bins within 60 dB of the reference's peak carry signal
RETURN_DB = -40.0  # a beam's first return: its first bin within 40 dB of the frame's peak
PINGS = 15  # timed pings a setting, after one warm-up


# --- scenes ------------------------------------------------------------------------------------

FLAT_WORLD = """<?xml version="1.0"?>
<sdf version="1.9" xmlns:sonarsim="urn:sonarsim:sdf"><world name="flat">
<model name="seabed"><static>true</static><link name="l"><visual name="v"><geometry><plane><normal>0 0 1</normal>
<size>400 400</size></plane></geometry><sonarsim:reflectivity>0.3</sonarsim:reflectivity></visual></link></model>
</world></sdf>
"""
FLAT_CONFIG = """# A level sonar 2 m above a flat seabed: grazing from 10° at 11.5 m down to 3.8° at 30 m.
scene: world.sdf
vehicle_pose: {xyz: [0, 0, 2]}
sonars:
  - {name: s, fov_deg: 60, aperture_deg: 20, beams: 64, bins: 200, min_range: 0.5, max_range: 30, sound_speed: 1500}
"""
MESH_CONFIG = """# A rough terrain of {triangles} triangles, 8 m below a sonar pitched 30° down.
scene: world.sdf
vehicle_pose: {{xyz: [0, 0, 8]}}
sonars:
  - {{name: s, mount: {{xyz: [0, 0, 0], rpy_deg: [0, 30, 0]}}, fov_deg: 90, aperture_deg: 20, beams: 128, bins: 300,
      min_range: 1, max_range: 40, sound_speed: 1500}}
"""


TERMS_CONFIG = """# The flat seabed under a surface 4 m above the sonar, with every water-column term but refraction.
scene: world.sdf
vehicle_pose: {xyz: [0, 0, 2]}
sonars:
  - name: s
    fov_deg: 60
    aperture_deg: 40
    beams: 64
    bins: 300
    min_range: 0.5
    max_range: 40
    sound_speed: 1500
    frequency: 200000
    acoustics:
      surface: {z: 6, roughness: 0.002, wind_speed: 5}
      seabed: {z: 0, material: sand}
      multipath: {order: 2}
      volume_scattering_db: -80
"""
# The same terms for the reference; sand as the built-in material gives it (MODEL.md, "Materials").
TERMS_WATER = dict(
    surface_z=6.0,
    surface_roughness=0.002,
    wind_speed=5.0,
    order=2,
    seabed_z=0.0,
    seabed_density=1900.0,
    seabed_speed=1650.0,
    volume_db=-80.0,
)


def terrain_obj(path: Path, n: int = 521, size: float = 80.0) -> int:
    """A deterministic rough heightfield of 2 (n − 1)² triangles, as Wavefront OBJ."""
    x = np.linspace(-size / 2, size / 2, n)
    X, Y = np.meshgrid(x + size / 2 - 5, x, indexing="ij")
    Z = 0.6 * np.sin(0.35 * X) * np.cos(0.27 * Y) + 0.25 * np.sin(1.3 * X + 0.7 * Y) + 0.08 * np.cos(3.1 * X - 2.3 * Y)
    idx = np.arange(n * n).reshape(n, n) + 1
    a, b, c, d = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    faces = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    with open(path, "w") as f:
        f.write("# sonarsim accuracy terrain\n")
        np.savetxt(f, np.stack([X.ravel(), Y.ravel(), Z.ravel()], 1), fmt="v %.5f %.5f %.5f")
        np.savetxt(f, faces, fmt="f %d %d %d")
    return len(faces)


def mesh_world(obj: Path) -> str:
    return (
        f'<?xml version="1.0"?>\n<sdf version="1.9" xmlns:sonarsim="urn:sonarsim:sdf"><world name="mesh">'
        f'<model name="terrain"><static>true</static><link name="l"><visual name="v"><geometry><mesh>'
        f"<uri>{obj.name}</uri></mesh></geometry><sonarsim:reflectivity>0.3</sonarsim:reflectivity>"
        f"</visual></link></model></world></sdf>\n"
    )


@dataclass
class Scene:
    name: str
    title: str
    config: Path
    msis: bool = False
    triangles: int = 0
    water: dict | None = None  # the water-column terms, as Water's fields less frequency and sound speed


def prepare_scenes(work: Path) -> list[Scene]:
    flat = work / "flat"
    flat.mkdir(parents=True, exist_ok=True)
    (flat / "world.sdf").write_text(FLAT_WORLD)
    (flat / "sonar.yaml").write_text(FLAT_CONFIG)
    terms = work / "terms"
    terms.mkdir(parents=True, exist_ok=True)
    (terms / "world.sdf").write_text(FLAT_WORLD)
    (terms / "sonar.yaml").write_text(TERMS_CONFIG)
    mesh = work / "mesh"
    mesh.mkdir(parents=True, exist_ok=True)
    obj = mesh / "terrain.obj"
    triangles = terrain_obj(obj)
    (mesh / "world.sdf").write_text(mesh_world(obj))
    (mesh / "sonar.yaml").write_text(MESH_CONFIG.format(triangles=triangles))
    return [
        Scene("flat", "flat seabed, grazing (64 beams × 200 bins, 60° × 20°)", flat / "sonar.yaml"),
        Scene("manifold", "the demo manifold (256 × 500, 120° × 20°)", ROOT / "scenes" / "demo_fls" / "sonar.yaml"),
        Scene(
            "msis_grid",
            "the MSIS grid, 40 pings of a turn (1 × 500, 3° × 35°)",
            ROOT / "scenes" / "demo_msis" / "sonar.yaml",
            msis=True,
        ),
        Scene("mesh", f"rough terrain mesh, {triangles} triangles (128 × 300, 90° × 20°)", mesh / "sonar.yaml"),
        Scene(
            "terms",
            "flat seabed 2 m down, surface 4 m up: multipath order 2, the surface's echo, volume reverberation "
            "(64 × 300, 60° × 40°)",
            terms / "sonar.yaml",
            water=TERMS_WATER,
        ),
    ]


# --- the daemon --------------------------------------------------------------------------------


class Daemon:
    """sonarsimd on a free port with a config and extra flags; its startup lines are kept."""

    def __init__(self, build: Path, config: Path, extra: list[str]):
        self.process = subprocess.Popen(
            [str(build / "sonarsimd"), "--config", str(config), "--listen", "tcp://127.0.0.1:0", *extra],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        self.lines = []
        for line in self.process.stdout:
            self.lines.append(line)
            m = re.search(r"listening on (tcp://\S+)", line)
            if m:
                self.url = m.group(1)
                break
        else:
            raise RuntimeError("sonarsimd did not start:\n" + "".join(self.lines))
        for line in self.process.stdout:
            self.lines.append(line)
            if "rendered in" in line:
                break
        self.client = sonarsim.Client(self.url, timeout=120)

    def views(self) -> tuple[int, int, int]:
        m = re.search(r"rendered in (\d+) views? of (\d+)x(\d+) px", "".join(self.lines))
        return int(m.group(1)), int(m.group(2)), int(m.group(3))

    def close(self):
        self.client.close()
        self.process.terminate()
        self.process.wait(timeout=30)


def export(build: Path, scene: Scene, work: Path) -> Path:
    prefix = work / scene.name / "scene"
    prefix.parent.mkdir(parents=True, exist_ok=True)
    subprocess.run(
        [str(build / "sonarsimd"), "--config", str(scene.config), "--export-scene", str(prefix)],
        check=True,
        capture_output=True,
    )
    return prefix


def frames_and_times(d: Daemon, pings: int) -> tuple[list, list[float]]:
    sonar = d.client.sonars[0]
    d.client.ping(sonar)  # warm-up: shader compilation, first allocation
    frames, times = [], []
    for _ in range(pings):
        frames.append(d.client.ping(sonar))
        times.append(d.client.stats().sonars[0].last.total_ms)
    return frames, times


# --- metrics -----------------------------------------------------------------------------------


def first_returns(frame: np.ndarray, peak: float) -> np.ndarray:
    above = frame >= peak * 10 ** (RETURN_DB / 10)
    return np.where(above.any(axis=1), above.argmax(axis=1), -1)


def metrics(frame: np.ndarray, reference: np.ndarray) -> dict:
    peak = reference.max()
    signal = reference >= peak * 10 ** (SIGNAL_DB / 10)
    floor = peak * 10 ** (SIGNAL_DB / 10)
    ratio_db = 10 * np.log10(np.maximum(frame[signal], floor) / reference[signal])
    fr, rr = first_returns(frame, peak), first_returns(reference, peak)
    both = (fr >= 0) & (rr >= 0)
    delta = np.abs(fr[both] - rr[both])
    return {
        "rms_db": float(np.sqrt(np.mean(ratio_db**2))),
        "signal_bins": int(signal.sum()),
        "missed_bins": int((frame[signal] <= 0).sum()),
        "first_return_mean_bins": float(delta.mean()) if len(delta) else 0.0,
        "first_return_max_bins": int(delta.max()) if len(delta) else 0,
        "beams_with_return": int(both.sum()),
        "energy_error": float(frame.sum() / reference.sum() - 1),
    }


# Reference sampling: cells a beam across its azimuth span × across the vertical aperture.
SAMPLINGS = [(2, 250), (4, 500), (8, 1000), (16, 2000), (32, 4000), (64, 8000)]
# With the water column's terms each cell traces every image and bins every pair of legs: lighter.
WATER_SAMPLINGS = [(1, 125), (2, 250), (4, 500), (8, 1000)]


def reference_series(
    ref: Reference, geometries: list[FrameGeometry], samplings: list, water: Water | None = None
) -> list[list[np.ndarray]]:
    """Each sampling's reference frames; frames of the same geometry (a static FLS) are traced once."""

    def key(g: FrameGeometry):
        return (g.position, g.orientation_wxyz, tuple(g.azimuth_edges))

    distinct = {key(g): g for g in geometries}
    series = []
    for n_az, n_el in samplings:
        traced = {k: ref.frame(g, n_az, n_el, water) for k, g in distinct.items()}
        series.append([traced[key(g)] for g in geometries])
    return series


def stack(frames: list[np.ndarray]) -> np.ndarray:
    return np.concatenate(frames, axis=0)


@dataclass
class Setting:
    label: str
    flags: list[str] = field(default_factory=list)


def settings_for(scene: Scene, views: int, width: int, height: int) -> list[Setting]:
    out = [Setting(f"automatic ({views} × {width}×{height} px)")]
    for s in (0.25, 0.5, 2.0):
        out.append(
            Setting(
                f"columns ×{s:g} ({max(1, round(width * s))}×{height})",
                ["--render-size", f"{max(1, round(width * s))}x{height}"],
            )
        )
    for s in (0.25, 0.5, 2.0, 4.0):
        if height * s <= 4096:
            out.append(
                Setting(
                    f"rows ×{s:g} ({width}×{max(1, round(height * s))})",
                    ["--render-size", f"{width}x{max(1, round(height * s))}"],
                )
            )
    if not scene.msis:
        for v in (views + 1, 2 * views + 1):
            out.append(Setting(f"views {v} (automatic size)", ["--views", str(v)]))
    return out


def run_scene(build: Path, scene: Scene, work: Path) -> dict:
    prefix = export(build, scene, work)
    probe = Daemon(build, scene.config, [])
    views, width, height = probe.views()
    sound_speed = probe.client.info.sonars[0].sound_speed
    frequency = probe.client.info.sonars[0].frequency
    probe.close()
    water = Water(frequency=frequency, sound_speed=sound_speed, **scene.water) if scene.water else None
    samplings = WATER_SAMPLINGS if water else SAMPLINGS
    ref = Reference(prefix, sound_speed)
    scene.triangles = len(ref.triangles)
    pings = 40 if scene.msis else PINGS
    rows, series = [], None
    for setting in settings_for(scene, views, width, height):
        d = Daemon(build, scene.config, setting.flags)
        frames, times = frames_and_times(d, pings)
        d.close()
        if series is None:
            t0 = time.time()
            series = reference_series(ref, [FrameGeometry.of(f) for f in frames], samplings, water)
            reference_seconds = time.time() - t0
            best = stack(series[-1])
            convergence = [
                dict(metrics(stack(s), best), cells_per_beam=a * e) for s, (a, e) in zip(series[:-1], samplings[:-1])
            ]
        frame = stack([f.data.astype(np.float64) for f in frames])
        rows.append(
            dict(
                setting=setting.label,
                median_ms=float(np.median(times)),
                p95_ms=float(np.percentile(times, 95)),
                **metrics(frame, best),
            )
        )
        print(
            f"  {scene.name}: {setting.label}: {rows[-1]['median_ms']:.2f} ms, {rows[-1]['rms_db']:.3f} dB RMS",
            flush=True,
        )
    return {
        "scene": scene.name,
        "title": scene.title,
        "triangles": scene.triangles,
        "pings": pings,
        "reference": {
            "cells_per_beam": samplings[-1][0] * samplings[-1][1],
            "seconds": reference_seconds,
            "convergence": convergence,
        },
        "settings": rows,
    }


# --- the report --------------------------------------------------------------------------------


def plot(results: list[dict], out: Path) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    names = []
    for key, label, name in (
        ("rms_db", "RMS error over signal bins (dB)", "rms_vs_time.png"),
        ("energy_error", "|total energy error|", "energy_vs_time.png"),
    ):
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for r in results:
            t = [s["median_ms"] for s in r["settings"]]
            e = [abs(s[key]) for s in r["settings"]]
            ax.plot(t, e, "o", label=r["scene"])
            ax.plot(t[0], e[0], "k*", markersize=12)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("median frame time (ms, render + readback + binning)")
        ax.set_ylabel(label)
        ax.set_title("Error against run time (★ = the automatic default)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(out / name, dpi=110)
        plt.close(fig)
        names.append(name)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for r in results:
        c = r["reference"]["convergence"]
        ax.plot([x["cells_per_beam"] for x in c], [x["rms_db"] for x in c], "o-", label=r["scene"])
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("reference cells per beam")
    ax.set_ylabel("RMS dB against the finest reference")
    ax.set_title("The reference converges")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "reference_convergence.png", dpi=110)
    plt.close(fig)
    names.append("reference_convergence.png")
    return names


def renderer_name(build: Path) -> str:
    d = Daemon(build, ROOT / "scenes" / "demo_fls" / "sonar.yaml", [])
    name = d.client.info.gl_renderer
    d.close()
    return name


def cpu_name() -> str:
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def write_report(results: list[dict], out: Path, machine: str, renderer: str, figures: list[str]) -> None:
    md = [
        "# Accuracy: error against run time",
        "",
        "Generated by `make report` (tests/reference/accuracy.py); do not edit by hand.",
        "",
        f"Machine: {machine}. GL renderer: {renderer}.",
        "",
        "Each frame is compared with a brute-force Embree ray tracing of the same acoustic model "
        "(tests/reference/sonar_reference.py), which shares no code with the renderer. Default terms "
        "(absorption on, 20 log TVG), so frames are echo energy. The last scene adds the water column's "
        'terms (MODEL.md, "Multipath" and "Reverberation"), which the reference traces through the scene\'s '
        "images in the surface and the seabed; refraction is not in the reference yet.",
        "",
        "- **RMS dB**: over the bins within 60 dB of the reference's peak; a bin the renderer leaves empty "
        "counts at −60 dB.",
        "- **first return**: per beam, the first bin within 40 dB of the peak; mean and largest |Δ| in bins.",
        "- **energy**: the frame's total energy against the reference's.",
        "- **time**: the daemon's own stage total per ping (render + readback + binning + model), median and "
        f"p95 of {PINGS} pings (40 for the MSIS) after one warm-up.",
        "",
    ]
    for f in figures:
        md.append(f"![{f}](accuracy/{f})")
    md.append("")
    for r in results:
        ref = r["reference"]
        md += [
            f"## {r['title']}",
            "",
            f"{r['triangles']} triangles. Reference: {ref['cells_per_beam']} cells a beam, "
            f"{ref['seconds']:.1f} s. Its convergence (each against the finest):",
            "",
            "| cells a beam | RMS dB | energy error |",
            "|---|---|---|",
        ]
        for c in ref["convergence"]:
            md.append(f"| {c['cells_per_beam']} | {c['rms_db']:.4f} | {c['energy_error']:+.2e} |")
        md += [
            "",
            "| setting | median ms | p95 ms | RMS dB | missed bins | first return mean / max (bins) | energy error |",
            "|---|---|---|---|---|---|---|",
        ]
        for s in r["settings"]:
            md.append(
                f"| {s['setting']} | {s['median_ms']:.2f} | {s['p95_ms']:.2f} | {s['rms_db']:.3f} | "
                f"{s['missed_bins']} / {s['signal_bins']} | {s['first_return_mean_bins']:.2f} / "
                f"{s['first_return_max_bins']} | {s['energy_error']:+.2e} |"
            )
        md.append("")
    (out / "accuracy.md").write_text("\n".join(md))
    (out / "accuracy.json").write_text(
        json.dumps({"machine": machine, "gl_renderer": renderer, "results": results}, indent=2) + "\n"
    )


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--build", type=Path, default=ROOT / "build")
    p.add_argument("--out", type=Path, default=ROOT / "reports")
    p.add_argument(
        "--only", nargs="*", help="scene names to run (default: all); the others keep their rows from accuracy.json"
    )
    args = p.parse_args()
    work = args.build / "accuracy"
    scenes = [s for s in prepare_scenes(work) if not args.only or s.name in args.only]
    results = []
    for scene in scenes:
        print(f"{scene.name}: {scene.title}", flush=True)
        results.append(run_scene(args.build, scene, work))
    args.out.mkdir(parents=True, exist_ok=True)
    previous = args.out / "accuracy.json"
    if args.only and previous.exists():
        ran = {r["scene"] for r in results}
        order = [s.name for s in prepare_scenes(work)]
        kept = [r for r in json.loads(previous.read_text())["results"] if r["scene"] not in ran]
        results = sorted(kept + results, key=lambda r: order.index(r["scene"]) if r["scene"] in order else len(order))
    figures = plot(results, args.out / "accuracy")
    machine = f"{cpu_name()}, {len(os.sched_getaffinity(0))} cores"
    write_report(results, args.out, machine, renderer_name(args.build), figures)
    print(f"wrote {args.out / 'accuracy.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
