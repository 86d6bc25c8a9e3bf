"""`sonarsim view` needs OpenCV, the client's optional `view` extra: without it, the CLI says which
extra to install, and the rest of the client (its codec, `info`, `record`) imports without it."""

import subprocess
import sys
from pathlib import Path

CLIENT = Path(__file__).resolve().parents[1]

# Run in a child, with cv2 made unimportable (None in sys.modules makes `import cv2` raise ImportError).
WITHOUT_CV2 = "import sys; sys.modules['cv2'] = None; sys.path.insert(0, {path!r}); "


def run_without_cv2(code: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", WITHOUT_CV2.format(path=str(CLIENT)) + code], capture_output=True, text=True, timeout=60
    )


def test_view_without_opencv_names_the_extra_to_install():
    done = run_without_cv2("from sonarsim.cli import main; sys.exit(main(['view', 'tcp://127.0.0.1:9']))")
    assert done.returncode == 1, done.stderr
    assert "pip install 'sonarsim[view]'" in done.stderr and "OpenCV" in done.stderr, done.stderr


def test_the_client_and_its_other_commands_import_without_opencv():
    done = run_without_cv2("import sonarsim, sonarsim.cli, sonarsim.recording, sonarsim.wire; print('ok')")
    assert done.returncode == 0 and done.stdout.strip() == "ok", done.stderr
