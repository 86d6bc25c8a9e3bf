"""The Docker image and compose files, checked without a Docker engine (`make docker-test`,
tests/integration/docker/, builds and runs the image on one).

What `make test` proves here: every path docker/Dockerfile and docker/compose.yaml name exists;
the image's build steps are the Makefile's (docker/apt-deps.sh, `make install`), run here for
real; the installed daemon, started with the image's ENTRYPOINT and CMD and its SONARSIM_LISTEN,
serves and passes the image's HEALTHCHECK command, and the compose files' client commands record
from it; the image's user and group are 10001, as the token overlay's instructions assume;
docker/runtime-files.sh finds every file the serving daemon maps; and the runtime stage's
package list provides the client's Python and nothing more."""

from __future__ import annotations

import json
import os
import re
import shlex
import shutil
import subprocess
import sys
from dataclasses import dataclass, field
from fnmatch import fnmatch
from pathlib import Path, PurePosixPath

import pytest
import yaml
from conftest import BUILD, ROOT
from stdout_lines import wait_for_line

DOCKERFILE = ROOT / "docker" / "Dockerfile"
COMPOSE = ROOT / "docker" / "compose.yaml"
CLIENT_PACKAGES = ROOT / "docker" / "debian-client-packages.txt"
PORT = "4750"  # the image's port, in its SONARSIM_LISTEN
SERVICE = ROOT / "docker" / "service.sh"  # the image's sonarsim-service


# --- the Dockerfile --------------------------------------------------------------------------------------------


@dataclass
class Instruction:
    keyword: str  # upper case: FROM, RUN, COPY, ...
    args: str  # the rest, continuation lines joined
    line: int  # where it starts, 1-based

    def flags_and_rest(self) -> tuple[dict[str, str], str]:
        """Leading --name=value flags (COPY --from=build, HEALTHCHECK --interval=10s), and what follows."""
        flags, rest = {}, self.args
        while m := re.match(r"--([\w-]+)=(\S+)\s+", rest):
            flags[m.group(1)] = m.group(2)
            rest = rest[m.end() :]
        return flags, rest

    def words(self) -> list[str]:
        """The arguments after the flags: a JSON array's items, else shell words."""
        rest = self.flags_and_rest()[1]
        return json.loads(rest) if rest.startswith("[") else shlex.split(rest)


@dataclass
class Stage:
    base: str
    name: str | None
    instructions: list[Instruction] = field(default_factory=list)

    def all(self, keyword: str) -> list[Instruction]:
        return [i for i in self.instructions if i.keyword == keyword]

    def last(self, keyword: str) -> Instruction:
        found = self.all(keyword)
        assert found, f"{DOCKERFILE}: the {self.name or self.base} stage has no {keyword}"
        return found[-1]


def parse_dockerfile(text: str) -> list[Stage]:
    """Stages of instructions. Comment lines go, even inside a continued instruction (as Docker drops
    them); a trailing backslash continues an instruction on the next line."""
    instructions, pending, start = [], "", 0
    for n, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        if line.startswith("#") or (not line and not pending):
            continue
        if not pending:
            start = n
        if line.endswith("\\"):
            pending += line[:-1] + " "
            continue
        keyword, _, args = (pending + line).strip().partition(" ")
        instructions.append(Instruction(keyword.upper(), args.strip(), start))
        pending = ""
    assert not pending, f"{DOCKERFILE}: the last instruction ends in a continuation"
    stages: list[Stage] = []
    for i in instructions:
        if i.keyword == "FROM":
            words = i.args.split()
            stages.append(Stage(words[0], words[2] if len(words) == 3 and words[1].upper() == "AS" else None))
        else:
            assert stages, f"{DOCKERFILE}:{i.line}: {i.keyword} before FROM"
            stages[-1].instructions.append(i)
    return stages


STAGES = parse_dockerfile(DOCKERFILE.read_text())
RUNTIME = STAGES[-1]


def dockerignored(path: str) -> bool:
    """Whether .dockerignore leaves `path` out of the build context: a pattern matches it or a folder
    above it (a `**/` pattern at any depth)."""
    lines = (ROOT / ".dockerignore").read_text().splitlines()
    patterns = [p.strip().rstrip("/") for p in lines if p.strip() and not p.strip().startswith("#")]
    parts = PurePosixPath(path).parts
    for k in range(1, len(parts) + 1):
        for p in patterns:
            if fnmatch(parts[k - 1], p[3:]) if p.startswith("**/") else fnmatch("/".join(parts[:k]), p):
                return True
    return False


def copied_files(stage: Stage) -> dict[PurePosixPath, Path]:
    """Where the stage's COPY instructions from the build context put repository paths: container path
    to repository path, resolving relative destinations against the WORKDIR in force."""
    placed: dict[PurePosixPath, Path] = {}
    workdir = PurePosixPath("/")
    for i in stage.instructions:
        if i.keyword == "WORKDIR":
            workdir = workdir / i.args
        elif i.keyword == "COPY" and "from" not in i.flags_and_rest()[0]:
            *sources, dest = i.words()
            target = workdir / dest
            for s in sources:
                repo = (ROOT / s).resolve()
                if dest.endswith("/") or len(sources) > 1:
                    placed[target / repo.name if s != "." else target] = repo
                else:
                    placed[target] = repo
    return placed


def run_paths(stage: Stage) -> list[tuple[Instruction, str, PurePosixPath]]:
    """Every relative path a RUN names (a word with a slash, not an option or a make variable), with
    the container path it means under the WORKDIR in force."""
    found = []
    workdir = PurePosixPath("/")
    for i in stage.instructions:
        if i.keyword == "WORKDIR":
            workdir = workdir / i.args
        elif i.keyword == "RUN":
            for word in i.words():
                # Not an absolute path, an option, a variable, a redirection, an assignment or a URL.
                named = not word.startswith(("/", "-", "$", ">", "<")) and "=" not in word and "://" not in word
                if "/" in word and named:
                    found.append((i, word, workdir / word))
    return found


STAGE = {s.name: s for s in STAGES}


def test_the_stages_build_on_bookworm_slim_and_only_the_client_installs_packages():
    assert [(s.name, s.base) for s in STAGES] == [
        ("build", "debian:bookworm-slim"),
        ("base", "debian:bookworm-slim"),
        ("client", "base"),
        ("runtime", "base"),
    ]
    lists = {name: {p.name for p in copied_files(s).values() if p.suffix == ".txt"} for name, s in STAGE.items()}
    assert lists["client"] == {CLIENT_PACKAGES.name}
    assert lists["runtime"] == lists["base"] == set()  # the daemon's libraries are runtime-files.sh's


def test_every_copy_source_exists_in_the_build_context():
    for stage in STAGES:
        for i in stage.all("COPY") + stage.all("ADD"):
            if "from" in i.flags_and_rest()[0]:
                continue
            for source in i.words()[:-1]:
                assert (ROOT / source).exists(), f"{DOCKERFILE}:{i.line}: COPY {source}: no such file"
                if source != ".":
                    assert not dockerignored(source), f"{DOCKERFILE}:{i.line}: .dockerignore leaves out {source}"


def test_every_copy_from_a_stage_takes_what_that_stage_installs():
    names = [s.name for s in STAGES]
    for k, stage in enumerate(STAGES):
        for i in stage.all("COPY"):
            origin = i.flags_and_rest()[0].get("from")
            if origin is None:
                continue
            assert origin in names[:k], f"{DOCKERFILE}:{i.line}: --from={origin} names no earlier stage"
            made = " ".join(r.args for r in STAGES[names.index(origin)].all("RUN"))
            for source in i.words()[:-1]:
                roots = [p for p in re.findall(r"(?<![\w/])/[\w./-]+", made) if source.startswith(p.rstrip("/"))]
                assert roots, f"{DOCKERFILE}:{i.line}: nothing in stage {origin} makes {source}"


def test_every_path_a_run_names_was_copied_into_its_stage_and_exists():
    checked = 0
    for stage in STAGES:
        placed = copied_files(stage)
        for i, word, path in run_paths(stage):
            repo = next((r / path.relative_to(c) for c, r in placed.items() if path == c or c in path.parents), None)
            assert repo is not None, f"{DOCKERFILE}:{i.line}: RUN names {word}, which no COPY put at {path}"
            assert repo.exists(), f"{DOCKERFILE}:{i.line}: RUN names {word}: {repo} does not exist"
            if repo.suffix == ".sh":
                assert os.access(repo, os.X_OK), f"{repo} is not executable"
            checked += 1
    assert checked >= 4  # the two package steps' script and lists, and the client's folder


def test_the_build_stage_installs_packages_with_the_makefiles_command():
    dry = subprocess.run(
        ["make", "-s", "-n", "-C", str(ROOT), "apt-deps"], capture_output=True, text=True, env=_make_env(), timeout=60
    )
    assert dry.returncode == 0, dry.stderr
    recipe = dry.stdout.strip()
    assert recipe == "docker/apt-deps.sh docker/debian-packages.txt"
    assert recipe in [i.args for i in STAGES[0].all("RUN")]


def option(words: list[str], name: str) -> str:
    """The value of `name VALUE` among a command's words."""
    assert name in words, f"no {name} in {words}"
    return words[words.index(name) + 1]


def image_user() -> tuple[str, str, str]:
    """(name, uid, gid) of the runtime stage's USER, as its groupadd and useradd make them."""
    user = RUNTIME.last("USER").args.split(":")[0]
    run = next(i for i in STAGE["base"].all("RUN") if "useradd" in i.args)
    commands, command = [], []
    for w in run.words() + ["&&"]:
        if w == "&&":
            commands.append(command)
            command = []
        else:
            command.append(w)
    useradd = next(c for c in commands if c[0] == "useradd")
    groupadd = next(c for c in commands if c[0] == "groupadd")
    assert useradd[-1] == user and groupadd[-1] == user, f"{DOCKERFILE}:{run.line}: no user and group {user}"
    return user, option(useradd, "--uid"), option(groupadd, "--gid")


def test_the_runtime_stage_runs_as_a_user_that_is_not_root_of_uid_and_gid_10001():
    user, uid, gid = image_user()
    assert user not in ("root", "0")
    # Fixed, so that what is given to a container (a secret, a device) can be made readable to it.
    assert (uid, gid) == ("10001", "10001")


# --- the compose file ------------------------------------------------------------------------------------------

COMPOSE_FILE = yaml.safe_load(COMPOSE.read_text())
SERVICES = COMPOSE_FILE["services"]


def mounts(service: dict) -> list[tuple[str, str]]:
    """(source, target) of a service's volumes, short (SRC:DST[:MODE]) or long syntax."""
    out = []
    for v in service.get("volumes", []):
        if isinstance(v, str):
            source, target = v.split(":")[:2]
        else:
            source, target = v["source"], v["target"]
        out.append((source, target))
    return out


def test_every_compose_service_builds_the_tested_dockerfile():
    for name, service in SERVICES.items():
        build = service.get("build")
        assert build, f"{COMPOSE}: service {name} does not build its image, so compose would try to pull it"
        context = (COMPOSE.parent / build["context"]).resolve()
        assert context == ROOT, f"{COMPOSE}: service {name} builds from {context}, not the repository"
        assert (context / build["dockerfile"]).resolve() == DOCKERFILE


def test_every_compose_mount_exists_and_holds_what_the_image_reads_there():
    arguments = RUNTIME.last("ENTRYPOINT").words() + RUNTIME.last("CMD").words()
    for name, service in SERVICES.items():
        for source, target in mounts(service):
            if source.startswith((".", "/")):
                host = (COMPOSE.parent / source).resolve()
                assert host.exists(), f"{COMPOSE}: service {name} mounts {source}, which does not exist"
                for a in arguments:
                    if a.startswith(target + "/"):
                        assert (host / a[len(target) + 1 :]).exists(), f"the image reads {a}; {host} lacks it"
            else:
                assert source in COMPOSE_FILE.get("volumes", {}), f"{COMPOSE}: volume {source} is not declared"


def test_the_compose_client_waits_until_the_daemon_is_healthy():
    conditions = SERVICES["client"]["depends_on"]
    assert conditions == {"sonarsimd": {"condition": "service_healthy"}}
    # The daemon's health is the image's HEALTHCHECK, unless the service sets its own.
    assert "healthcheck" in SERVICES["sonarsimd"] or RUNTIME.all("HEALTHCHECK")


# --- the package lists -----------------------------------------------------------------------------------------


def read_list(path: Path) -> list[str]:
    return [w for line in path.read_text().splitlines() for w in line.split("#", 1)[0].split()]


@pytest.mark.skipif(shutil.which("apt-cache") is None, reason="apt-cache is absent: not a Debian system")
def test_runtime_packages_are_debian_packages():
    packages = read_list(CLIENT_PACKAGES)
    assert packages
    shown = subprocess.run(
        ["apt-cache", "show", "--no-all-versions", *packages], capture_output=True, text=True, timeout=60
    )
    names = set(re.findall(r"^Package: (\S+)$", shown.stdout, re.M))
    assert names == set(packages), f"unknown to apt: {sorted(set(packages) - names)}\n{shown.stderr}"


# --- the installed daemon, run as the image runs it ------------------------------------------------------------


def _make_env() -> dict[str, str]:
    # This may run under `make test`; a nested make must not join its jobserver or inherit its flags.
    return {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL")}


@dataclass
class Installed:
    prefix: Path
    config: Path
    url: str
    port: str
    maps: list[str]  # the files the serving daemon has mapped


def image_env() -> dict[str, str]:
    """The runtime stage's ENV settings."""
    return dict(w.split("=", 1) for i in RUNTIME.all("ENV") for w in i.words())


def image_argv(installed_prefix: Path, config: Path, command: list[str] | None = None) -> list[str]:
    """The image's ENTRYPOINT and CMD (or `command`, a service's), its paths made this machine's."""
    argv = RUNTIME.last("ENTRYPOINT").words() + (RUNTIME.last("CMD").words() if command is None else command)
    assert argv[0] == "sonarsim-service", argv
    return [str(installed_prefix / "bin" / argv[0])] + [
        str(config) + a[len("/config") :] if a.startswith("/config/") else a for a in argv[1:]
    ]


def service_env(installed_prefix: Path, listen: str | None = None) -> dict[str, str]:
    """The environment the image runs its ENTRYPOINT and HEALTHCHECK in, on this machine: its PATH's
    first folder the installed prefix's (no Python client: the image has none); SONARSIM_LISTEN the
    image's on any free port, or `listen`."""
    image = image_env()
    listen = listen or image["SONARSIM_LISTEN"].replace(f":{PORT}", ":0")
    path = f"{installed_prefix / 'bin'}:{os.environ['PATH']}"
    return {**os.environ, "PATH": path, "SONARSIM_LISTEN": listen}


MAKE_INSTALL = next(i for i in STAGES[0].all("RUN") if i.words()[:2] == ["make", "install"])
MAKE_WORDS = MAKE_INSTALL.words()
MAKE_VARIABLES = dict(w.split("=", 1) for w in MAKE_WORDS[2 : MAKE_WORDS.index("&&") if "&&" in MAKE_WORDS else None])
IMAGE_PREFIX = MAKE_VARIABLES["PREFIX"]  # where the image has the daemon, its shaders, scenes and client


def make_install_argv(build: Path, prefix: Path) -> list[str]:
    """The build stage's `make install` RUN, for this machine's build folder and a scratch prefix."""
    values = {"BUILD": str(build), "PREFIX": str(prefix)}
    assert set(MAKE_VARIABLES) == set(values), f"{DOCKERFILE}:{MAKE_INSTALL.line}: {MAKE_INSTALL.args}"
    return ["make", "-s", "-C", str(ROOT), "install", *(f"{k}={v}" for k, v in values.items())]


def test_the_runtime_stage_finds_the_installed_executables_on_its_path():
    path = next(i.args for i in RUNTIME.all("ENV") if i.args.startswith("PATH="))
    assert path.removeprefix("PATH=").split(":")[0] == f"{IMAGE_PREFIX}/bin"
    client = next(i for i in STAGES[0].all("RUN") if "venv" in i.args)
    venv = option(client.words(), "--system-site-packages")
    assert STAGE["client"].last("ENTRYPOINT").words() == [f"{venv}/bin/sonarsim"]


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """`make install` into a scratch prefix, the config copied as the image copies it, and the daemon
    started with the image's arguments."""
    if not (BUILD / "build.ninja").exists():
        pytest.fail(f"{BUILD} is not configured; run `make build`")
    root = tmp_path_factory.mktemp("image")
    prefix = root / IMAGE_PREFIX.lstrip("/")
    done = subprocess.run(
        make_install_argv(BUILD, prefix), capture_output=True, text=True, env=_make_env(), timeout=600
    )
    assert done.returncode == 0, done.stdout + done.stderr

    # The build stage installs docker/service.sh as sonarsim-service beside the daemon.
    install = next(i for i in STAGES[0].all("RUN") if str(SERVICE.relative_to(ROOT)) in i.words())
    assert f"{IMAGE_PREFIX}/bin/sonarsim-service" in install.words(), f"{DOCKERFILE}:{install.line}"
    shutil.copy(SERVICE, prefix / "bin" / "sonarsim-service")

    copy = next(i for i in RUNTIME.all("COPY") if i.words()[-1] == "/config/")
    source = copy.words()[0]
    assert source.startswith(IMAGE_PREFIX + "/"), f"{DOCKERFILE}:{copy.line}: {source}"
    config = root / "config"
    shutil.copytree(prefix / source[len(IMAGE_PREFIX) + 1 :], config)

    proc = subprocess.Popen(
        image_argv(prefix, config),
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        bufsize=1,
        env={**service_env(prefix), "HOME": str(root)},
    )
    try:
        line = wait_for_line(proc, "listening on ", 120, copy_to=root / "sonarsimd.out")
        port = line.rsplit(":", 1)[1].strip()
        maps = sorted(
            {
                ln.split(None, 5)[5]
                for ln in Path(f"/proc/{proc.pid}/maps").read_text().splitlines()
                if len(ln.split(None, 5)) == 6
            }
        )
        yield Installed(prefix, config, f"tcp://127.0.0.1:{port}", port, maps)
    except (TimeoutError, EOFError) as e:
        proc.kill()
        pytest.fail(f"the installed daemon did not listen ({e}):\n{(root / 'sonarsimd.out').read_text()}")
    finally:
        if proc.poll() is None:
            proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def sonarsim_cli(*args: str, timeout: float = 60) -> subprocess.CompletedProcess:
    """The Python client's CLI, as the image's venv runs it."""
    return subprocess.run([sys.executable, "-m", "sonarsim", *args], capture_output=True, text=True, timeout=timeout)


def healthcheck_argv() -> list[str]:
    """HEALTHCHECK [OPTIONS] CMD command: the command's argv (its exec form, or the shell's)."""
    flags, rest = RUNTIME.last("HEALTHCHECK").flags_and_rest()
    assert {"interval", "timeout", "start-period"} <= set(flags), flags
    kind, _, command = rest.partition(" ")
    assert kind == "CMD", rest
    return json.loads(command) if command.lstrip().startswith("[") else ["/bin/sh", "-c", command]


def test_the_healthcheck_command_passes_against_the_image_command(installed):
    argv = healthcheck_argv()
    assert argv == ["sonarsim-service", "health"], argv
    # The daemon serves the image's all-interfaces address; the check asks it on the loopback.
    listen = image_env()["SONARSIM_LISTEN"].replace(f":{PORT}", f":{installed.port}")
    assert listen.startswith("tcp://0.0.0.0:")
    check = subprocess.run(
        [str(installed.prefix / "bin" / argv[0]), *argv[1:]],
        capture_output=True,
        text=True,
        timeout=60,
        env=service_env(installed.prefix, listen),
    )
    assert check.returncode == 0, check.stderr
    # The config it serves is the one at /config, not the source tree's.
    assert f"scene: {installed.config / 'world.sdf'}" in check.stdout.splitlines()


def test_the_installed_daemon_reads_its_installed_shaders(installed, tmp_path):
    copy = tmp_path / "prefix"
    shutil.copytree(installed.prefix, copy, symlinks=True)
    missing = copy / "share" / "sonarsim" / "shaders" / "gbuffer.frag"
    missing.unlink()
    # --once: one frame and exit, so that a daemon that found shaders elsewhere ends too.
    done = subprocess.run(
        [*image_argv(copy, installed.config), "--once"],
        capture_output=True,
        text=True,
        timeout=120,
        env=service_env(copy),
    )
    assert done.returncode != 0
    assert f"shader not found: {missing}" in done.stdout + done.stderr


def test_the_compose_client_command_records_from_the_image_command(installed, tmp_path):
    from sonarsim.recording import read_recording

    client = SERVICES["client"]
    # The client image's ENTRYPOINT is the client's CLI, whose arguments the command gives.
    assert client["build"]["target"] == "client" and "entrypoint" not in client
    assert STAGE["client"].last("ENTRYPOINT").words()[0].endswith("/bin/sonarsim")
    args = [
        a.replace(f"tcp://sonarsimd:{PORT}", installed.url).replace("/recordings/", f"{tmp_path}/")
        for a in client["command"]
    ]
    done = sonarsim_cli(*args, timeout=120)
    assert done.returncode == 0, done.stderr
    frames = int(client["command"][client["command"].index("--frames") + 1])
    recording = next(tmp_path.glob("*.ssrec"))
    _, recorded = read_recording(recording)
    assert sum(1 for _ in recorded) == frames


TOKEN_OVERLAY = ROOT / "docker" / "compose.token.yaml"
OVERLAY = yaml.safe_load(TOKEN_OVERLAY.read_text())


def test_the_token_overlay_gives_each_service_the_secret_its_command_reads():
    for name, service in OVERLAY["services"].items():
        assert name in SERVICES, f"{TOKEN_OVERLAY}: service {name} is not in {COMPOSE}"
        assert service["secrets"], f"{TOKEN_OVERLAY}: service {name} has no secret"
        for secret in service["secrets"]:
            assert secret in OVERLAY["secrets"], f"{TOKEN_OVERLAY}: secret {secret} is not declared"
            command = service["command"]
            assert command[command.index("--token-file") + 1] == f"/run/secrets/{secret}"
    # The daemon's command is the image's CMD with the token added.
    assert OVERLAY["services"]["sonarsimd"]["command"][:2] == RUNTIME.last("CMD").words()
    # The build context is the repository: the token file must not go into a layer.
    for name, secret in OVERLAY["secrets"].items():
        file = (TOKEN_OVERLAY.parent / secret["file"]).resolve().relative_to(ROOT)
        assert dockerignored(str(file)), f"{TOKEN_OVERLAY}: secret {name}'s {file} would be in the build context"


def test_the_token_overlays_chgrp_is_the_images_group():
    """The overlay's comments say how to make the secret readable to the image's user: by its group."""
    commands = [ln for ln in TOKEN_OVERLAY.read_text().splitlines() if ln.startswith("#") and "chgrp" in ln]
    assert commands, f"{TOKEN_OVERLAY}: no chgrp in its instructions"
    _, _, gid = image_user()
    for line in commands:
        words = shlex.split(line.lstrip("#"))
        assert words[words.index("chgrp") + 1] == gid, f"{TOKEN_OVERLAY}: {line.strip()} is not the image's group {gid}"


# Compose v1.29 (Debian 12's docker-compose) refuses any other top-level key; v2 reads these too.
COMPOSE_V1_KEYS = {"version", "services", "volumes", "networks", "secrets", "configs"}


@pytest.mark.parametrize("path", [COMPOSE, TOKEN_OVERLAY], ids=lambda p: p.name)
def test_the_compose_files_use_only_top_level_keys_compose_v1_reads(path):
    keys = {k for k in yaml.safe_load(path.read_text()) if not k.startswith("x-")}
    assert keys <= COMPOSE_V1_KEYS, f"{path}: {sorted(keys - COMPOSE_V1_KEYS)} would be refused by Compose v1"


def test_the_compose_project_is_named_where_v1_and_v2_read_it():
    env = dict(
        ln.split("=", 1) for ln in (COMPOSE.parent / ".env").read_text().splitlines() if ln and not ln.startswith("#")
    )
    assert env.get("COMPOSE_PROJECT_NAME") == "sonarsim"


def test_the_token_overlay_client_records_from_a_daemon_with_the_token(installed, tmp_path):
    from sonarsim.recording import read_recording

    token = tmp_path / "sonarsim-token"
    token.write_text("s3cret\n")
    (secret,) = OVERLAY["secrets"]

    def local(a: str) -> str:
        return a.replace(f"/run/secrets/{secret}", str(token)).replace("/recordings/", f"{tmp_path}/")

    argv = image_argv(
        installed.prefix, installed.config, [local(a) for a in OVERLAY["services"]["sonarsimd"]["command"]]
    )
    proc = subprocess.Popen(
        argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, bufsize=1, env=service_env(installed.prefix)
    )
    try:
        url = "tcp://127.0.0.1:" + wait_for_line(proc, "listening on ", 120).rsplit(":", 1)[1].strip()
        args = [local(a).replace(f"tcp://sonarsimd:{PORT}", url) for a in OVERLAY["services"]["client"]["command"]]
        done = sonarsim_cli(*args, timeout=120)
        assert done.returncode == 0, done.stderr
        _, recorded = read_recording(next(tmp_path.glob("*.ssrec")))
        assert sum(1 for _ in recorded) == int(args[args.index("--frames") + 1])
        # The same command without the token is refused: the overlay's stream is control.
        i = args.index("--token-file")
        refused = sonarsim_cli(*args[:i], *args[i + 2 :], timeout=120)
        assert refused.returncode != 0 and "ERROR_CODE_UNAUTHORIZED" in refused.stderr, refused.stderr
    finally:
        proc.terminate()
        proc.wait(timeout=10)


# --- the runtime libraries -------------------------------------------------------------------------------------


def owners(paths: list[str]) -> dict[str, set[str]]:
    """The Debian packages that ship each path; merged /usr means dpkg may know it under /lib or /usr/lib."""

    def spellings(p: str) -> list[str]:
        real = os.path.realpath(p)
        out = []
        for q in (p, real):
            out += [q, q.removeprefix("/usr")] if q.startswith("/usr/") else [q, "/usr" + q]
        return out

    candidates = sorted({s for p in paths for s in spellings(p)})
    listed = subprocess.run(["dpkg-query", "-S", *candidates], capture_output=True, text=True, timeout=60)
    by_path: dict[str, set[str]] = {}
    for line in listed.stdout.splitlines():
        pkgs, _, path = line.partition(": ")
        by_path.setdefault(path, set()).update(p.split(":")[0] for p in pkgs.split(", "))
    return {p: set().union(*(by_path.get(s, set()) for s in spellings(p))) for p in paths}


def installed_dependencies() -> dict[str, set[str]]:
    """Each installed package's Depends and Pre-Depends, as apt would pick them for an image that has
    none yet: of alternatives (A | B) the first that is installed here; a virtual package, its
    installed providers."""
    fmt = "${Package}\t${Provides}\t${Depends}, ${Pre-Depends}\n"
    out = subprocess.run(["dpkg-query", "-W", "-f", fmt], capture_output=True, text=True, timeout=60).stdout
    rows = [line.split("\t") for line in out.splitlines()]
    provided: dict[str, set[str]] = {}
    for name, provides, _ in rows:
        provided.setdefault(name, set()).add(name)
        for v in filter(None, (re.split(r"[\s(:]", p.strip())[0] for p in provides.split(","))):
            provided.setdefault(v, set()).add(name)
    deps: dict[str, set[str]] = {}
    for name, _, depends in rows:
        deps[name] = set()
        for group in filter(str.strip, depends.split(",")):
            names = [re.split(r"[\s(:]", alt.strip())[0] for alt in group.split("|")]
            deps[name] |= next((provided[n] for n in names if n in provided), set())
    return deps


def closure(roots: set[str], deps: dict[str, set[str]]) -> set[str]:
    seen, todo = set(), list(roots)
    while todo:
        p = todo.pop()
        if p not in seen:
            seen.add(p)
            todo += deps.get(p, ())
    return seen


def python_files() -> list[str]:
    """The client's interpreter, standard library and NumPy, which its venv takes from the system."""
    python = shutil.which("python3", path="/usr/bin")
    assert python, "/usr/bin/python3 is missing (the build list's python3)"
    found = subprocess.run(
        [python, "-c", "import argparse, numpy; print(argparse.__file__); print(numpy.__file__)"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert found.returncode == 0, f"{python}: {found.stderr} (the runtime list's python3-numpy: apt-get install it)"
    return [python, *found.stdout.split()]


def test_the_runtime_list_provides_the_clients_python_and_nothing_more():
    files = python_files()
    by_file = owners(files)
    orphans = [f for f, pkgs in by_file.items() if not pkgs]
    assert not orphans, f"from no Debian package: {orphans}"
    deps = installed_dependencies()
    listed = set(read_list(CLIENT_PACKAGES))
    provided = closure(listed, deps)
    uncovered = {f: sorted(p) for f, p in by_file.items() if not p & provided}
    assert not uncovered, f"{CLIENT_PACKAGES.name} brings no package that ships: {uncovered}"
    redundant = [p for p in sorted(listed) if all(pkgs & closure(listed - {p}, deps) for pkgs in by_file.values())]
    assert not redundant, f"{CLIENT_PACKAGES.name}: the others already bring {redundant}"


RUNTIME_FILES = ROOT / "docker" / "runtime-files.sh"


def test_runtime_files_gathers_every_file_the_serving_daemon_maps(installed, tmp_path):
    """The image's libraries are what docker/runtime-files.sh finds (the build stage runs it): run
    here on the installed daemon, with no package left to a base image, it must gather every file
    the daemon started as the image starts it has mapped, under the names the loader asks for."""
    run = next(i for i in STAGES[0].all("RUN") if str(RUNTIME_FILES.relative_to(ROOT)) in i.words())
    words = run.words()
    script = words.index(str(RUNTIME_FILES.relative_to(ROOT)))
    assert words[script + 1] == IMAGE_PREFIX, f"{DOCKERFILE}:{run.line}"
    staging, meshes = tmp_path / "runtime", ROOT / words[script + 3]
    (tmp_path / "base").write_text("")
    done = subprocess.run(
        ["sh", str(RUNTIME_FILES), str(installed.prefix), str(staging), str(meshes), str(tmp_path / "base")],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    mapped = [
        m
        for m in installed.maps
        if Path(m).is_file() and not m.startswith(str(installed.prefix)) and ".cache/" not in m
    ]
    assert any("libEGL_mesa" in m for m in mapped), "the daemon mapped no Mesa EGL vendor library"
    missing = [m for m in mapped if not (staging / os.path.realpath(m).lstrip("/")).is_file()]
    assert not missing, f"{RUNTIME_FILES.name} leaves out what the daemon maps: {missing}"
    # Every library the executables link resolves, in the gathered tree, by the name the loader asks for.
    for exe in ("sonarsimd", "sonarsimd-osmesa"):
        listed = subprocess.run(["ldd", str(installed.prefix / "bin" / exe)], capture_output=True, text=True)
        for name, path in re.findall(r"^\s*(\S+) => (/\S+)", listed.stdout, re.M):
            where = staging / os.path.realpath(os.path.dirname(path)).lstrip("/") / name
            assert where.exists(), f"{exe} links {name} ({path}); {RUNTIME_FILES.name} gives no {where}"


# --- the README's CI examples ----------------------------------------------------------------------------------


def readme_ci_examples() -> list[dict]:
    """The YAML blocks of the README's 'In a CI pipeline' section, parsed."""
    text = (ROOT / "README.md").read_text()
    section = text[text.index("### In a CI pipeline") :]
    section = section[: section.index("\n### ", 1)]
    blocks = re.findall(r"```yaml\n(.*?)```", section, re.S)
    assert len(blocks) == 2, "the section should hold a GitHub Actions and a GitLab CI example"
    return [yaml.safe_load(b) for b in blocks]


def image_port() -> str:
    exposed = RUNTIME.last("EXPOSE").words()
    assert exposed == [PORT] and image_env()["SONARSIM_LISTEN"].endswith(f":{PORT}")
    return PORT


def test_the_github_actions_example_runs_the_image_as_a_service_on_its_port():
    github, _ = readme_ci_examples()
    (job,) = github["jobs"].values()
    service = job["services"]["sonarsimd"]
    assert service["image"].rsplit(":", 1)[0].endswith("/sonarsim")
    assert service["ports"] == [f"{image_port()}:{image_port()}"]
    runs = [step["run"] for step in job["steps"] if "run" in step]
    assert f"sonarsim info tcp://127.0.0.1:{image_port()}" in runs
    assert "pip install ./clients/python" in runs and (ROOT / "clients/python/pyproject.toml").exists()


def test_the_gitlab_example_names_the_service_and_a_scene_the_image_has():
    _, gitlab = readme_ci_examples()
    (job,) = gitlab.values()
    (service,) = job["services"]
    assert service["alias"] == "sonarsimd"
    config = option(service["command"], "--config")
    # The image's built-in scenes are the repository's scenes/, installed under the prefix.
    built_in = f"{IMAGE_PREFIX}/share/sonarsim/scenes/"
    assert config.startswith(built_in) and (ROOT / "scenes" / config[len(built_in) :]).is_file(), config
    assert f"sonarsim --wait 60 info tcp://sonarsimd:{image_port()}" in job["script"]
