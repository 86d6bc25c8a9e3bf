"""A Docker engine for the image tests, and the Debian base image they build on.

`Engine.start()` uses the engine that answers on DOCKER_HOST (or the default socket). When none
does, it starts one: `dockerd --iptables=false --ip6tables=false --bridge=none` with its own data
root, socket and PID file under `root`, which work on machines whose kernel lets no engine manage
a firewall. `Engine.stop()` stops only an engine it started, by that PID. Without the default
bridge, a container reaches the network only with `--network host`, which is what the image
build's package downloads use; user-defined networks (compose's) still work.

No registry can be reached from our machines, so `debian:bookworm-slim` is made when it is
absent: `debootstrap --variant=minbase bookworm` from this machine's Debian mirror, then `docker
import`. It takes this machine's way out: its apt sources and settings, and, where its network
runs HTTPS through a proxy of its own, its CA bundle and pip's settings, so that the image build
reaches Debian and PyPI as this machine does. A real debian:bookworm-slim needs none of it.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import time
from pathlib import Path

BASE_IMAGE = "debian:bookworm-slim"
DOCKERD_FLAGS = ["--iptables=false", "--ip6tables=false", "--bridge=none"]
# What minbase holds that no image needs: docs, manuals, translations, apt's caches.
# HTTPS as this machine trusts it: its bundle, which holds any proxy's CA, and the local CAs it was
# made from, which Debian's ca-certificates puts back into the bundle when a build installs it; and
# pip told to use the bundle.
NETWORK_SETTINGS = [
    Path("/etc/ssl/certs/ca-certificates.crt"),
    *sorted(Path("/usr/local/share/ca-certificates").glob("*.crt")),
    Path("/etc/pip.conf"),
]
TRIMMED = ["usr/share/doc", "usr/share/man", "usr/share/info", "usr/share/locale", "var/cache/apt", "var/lib/apt/lists"]


class EngineError(RuntimeError):
    """The engine could not be reached, started or used; the message says which, with its log."""


class Engine:
    def __init__(self, root: Path, docker: str | None = None):
        self.root = root
        # docker.io's own client, of the engine's version, unless DOCKER names another.
        self.docker = (
            docker or os.environ.get("DOCKER") or ("/usr/bin/docker" if Path("/usr/bin/docker").exists() else "docker")
        )
        self.env = dict(os.environ, DOCKER_BUILDKIT="0")  # the classic builder: no buildx plugin needed
        self.started: subprocess.Popen | None = None
        self.log = root / "dockerd.log"

    def __call__(self, *args: str, timeout: float = 120, check: bool = True, **kw) -> subprocess.CompletedProcess:
        """`docker ARGS...`; a failure raises with the command and its output."""
        p = subprocess.run([self.docker, *args], capture_output=True, text=True, timeout=timeout, env=self.env, **kw)
        if check and p.returncode != 0:
            raise EngineError(f"docker {' '.join(args)} exited {p.returncode}:\n{p.stdout[-4000:]}{p.stderr[-4000:]}")
        return p

    def answers(self) -> bool:
        return self("version", "--format", "{{.Server.Version}}", check=False, timeout=30).returncode == 0

    def start(self) -> None:
        if shutil.which(self.docker) is None:
            raise EngineError(f"no {self.docker} command: install docker.io (make docker-test does)")
        if self.answers():
            return
        if os.geteuid() != 0:
            raise EngineError("no Docker engine answers, and starting one (dockerd) needs root")
        self.root.mkdir(parents=True, exist_ok=True)
        socket = self.root / "docker.sock"
        argv = [
            "dockerd",
            *DOCKERD_FLAGS,
            f"--data-root={self.root / 'data'}",
            f"--exec-root={self.root / 'exec'}",
            f"--pidfile={self.root / 'dockerd.pid'}",
            f"--host=unix://{socket}",
        ]
        with open(self.log, "ab") as log:
            self.started = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        self.env["DOCKER_HOST"] = f"unix://{socket}"
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if self.started.poll() is not None:
                raise EngineError(f"{' '.join(argv)} exited {self.started.returncode}:\n{self.log_tail()}")
            if self.answers():
                return
            time.sleep(0.5)
        self.stop()
        raise EngineError(f"{' '.join(argv)} did not answer within 60 s:\n{self.log_tail()}")

    def stop(self) -> None:
        if self.started is None or self.started.poll() is not None:
            return
        self.started.send_signal(signal.SIGTERM)
        try:
            self.started.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.started.kill()
            self.started.wait()

    def log_tail(self, lines: int = 30) -> str:
        return "\n".join(self.log.read_text(errors="replace").splitlines()[-lines:]) if self.log.exists() else ""

    def has_image(self, name: str) -> bool:
        return self("image", "inspect", name, check=False).returncode == 0

    def ensure_base_image(self) -> None:
        if self.has_image(BASE_IMAGE):
            return
        work = self.root / "base"
        rootfs = debootstrap(work)
        tar = subprocess.Popen(["tar", "-C", str(rootfs), "-c", "."], stdout=subprocess.PIPE)
        try:
            self("import", "-", BASE_IMAGE, stdin=tar.stdout, timeout=600)
        finally:
            tar.stdout.close()
            tar.wait()
            shutil.rmtree(work, ignore_errors=True)

    def health(self, container: str) -> str:
        state = json.loads(self("inspect", "--format", "{{json .State}}", container).stdout)
        return state.get("Health", {}).get("Status", "none")

    def wait_healthy(self, container: str, timeout: float = 120) -> None:
        deadline = time.monotonic() + timeout
        while (status := self.health(container)) != "healthy":
            if status == "unhealthy" or time.monotonic() > deadline:
                logs = self("logs", container, check=False)
                raise EngineError(f"{container} is {status}:\n{logs.stdout[-3000:]}{logs.stderr[-3000:]}")
            time.sleep(1)


def apt_sources() -> tuple[str, list[Path]]:
    """This machine's Debian mirror (the first URI of its sources) and the apt files that name it."""
    files = [Path("/etc/apt/sources.list"), *sorted(Path("/etc/apt/sources.list.d").glob("*"))]
    files = [f for f in files if f.suffix in (".list", ".sources") and f.is_file()]
    for f in files:
        text = f.read_text()
        m = re.search(r"^URIs:\s*(\S+/debian)\s*$", text, re.M) or re.search(
            r"^deb\s+(?:\[[^]]*\]\s+)?(\S+/debian)\s", text, re.M
        )
        if m:
            return m.group(1), [g for g in files if "/debian" in g.read_text()]
    raise EngineError("no Debian mirror in /etc/apt/sources.list or /etc/apt/sources.list.d/")


def debootstrap(work: Path) -> Path:
    """A minimal bookworm made by debootstrap in work/rootfs, with this machine's apt sources and
    settings (a proxy, a snapshot's validity), so that the image's apt reaches what ours does."""
    if shutil.which("debootstrap") is None:
        raise EngineError("no debootstrap: install it (make docker-test does)")
    mirror, sources = apt_sources()
    rootfs = work / "rootfs"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    p = subprocess.run(
        ["debootstrap", "--variant=minbase", "bookworm", str(rootfs), mirror],
        capture_output=True,
        text=True,
        timeout=1200,
    )
    if p.returncode != 0:
        raise EngineError(f"debootstrap from {mirror} exited {p.returncode}:\n{p.stdout[-3000:]}{p.stderr[-3000:]}")
    (rootfs / "etc/apt/sources.list").unlink(missing_ok=True)
    for f in sources:
        shutil.copy(
            f, rootfs / "etc/apt/sources.list.d" / (f.name if f.parent.name == "sources.list.d" else "host.list")
        )
    for f in Path("/etc/apt/apt.conf.d").glob("*"):
        if f.is_file():
            shutil.copy(f, rootfs / "etc/apt/apt.conf.d" / f.name)
    for f in NETWORK_SETTINGS:
        if f.is_file():
            (rootfs / f.relative_to("/")).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(f, rootfs / f.relative_to("/"))
    for d in TRIMMED:
        for child in (rootfs / d).glob("*"):
            shutil.rmtree(child) if child.is_dir() and not child.is_symlink() else child.unlink()
    return rootfs
