"""The atheris fuzzers' seeds and every crash they found (tests/fuzz/corpus/py_<name>/,
tests/fuzz/regressions/py_<name>/), replayed through the fuzz targets' own functions
(tests/fuzz/py_targets.py), without atheris: bad bytes get only the decoder's
documented refusal, never another exception or a broken invariant."""

import sys
from pathlib import Path

import pytest

FUZZ = Path(__file__).resolve().parent
sys.path.insert(0, str(FUZZ))

import py_targets  # noqa: E402

INPUTS = sorted(
    (d.name, f)
    for kind in ("corpus", "regressions")
    for d in (FUZZ / kind).glob("py_*")
    if d.is_dir()
    for f in d.iterdir()
    if f.is_file()
)


def test_every_python_target_has_seeds():
    targets = {s.stem[len("fuzz_") :] for s in FUZZ.glob("fuzz_py_*.py")}
    assert targets and targets <= {target for target, _ in INPUTS}


@pytest.mark.parametrize(("target", "path"), INPUTS, ids=[f"{t}/{p.parent.parent.name}/{p.name}" for t, p in INPUTS])
def test_input_decodes_or_is_refused_cleanly(target, path):
    getattr(py_targets, target[len("py_") :])(path.read_bytes())
