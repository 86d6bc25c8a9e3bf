"""Building in the checkout leaves nothing that git would pick up, or that the image build would
send in its context: a plain `pip install` of each client (the Dockerfile's way) writes setuptools'
build/ and egg-info beside the sources, which .gitignore and .dockerignore must both cover."""

from __future__ import annotations

import subprocess
import sys

import pytest
from conftest import ROOT
from test_docker_files import dockerignored


def untracked() -> set[str]:
    listed = subprocess.run(
        ["git", "-C", str(ROOT), "ls-files", "--others", "--exclude-standard"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert listed.returncode == 0, listed.stderr
    return set(listed.stdout.splitlines())


def every_file_under(folder: str) -> list[str]:
    return [str(p.relative_to(ROOT)) for p in (ROOT / folder).rglob("*") if p.is_file()]


@pytest.mark.parametrize("client", ["clients/python", "clients/can"])
def test_a_plain_pip_install_of_a_client_leaves_nothing_untracked_or_in_the_image_context(client, tmp_path):
    before = untracked()
    done = subprocess.run(
        [sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(tmp_path), str(ROOT / client)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert untracked() - before == set()
    # What it wrote beside the sources stays out of the image's build context too.
    leftovers = every_file_under(f"{client}/build")
    assert leftovers, f"pip left no {client}/build/: this test no longer tries what it means to"
    assert [f for f in leftovers if not dockerignored(f)] == []
