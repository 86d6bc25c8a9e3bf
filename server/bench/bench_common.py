"""What the Python benchmarks share: the machine's name and a daemon started on a config."""

import contextlib
import platform
import socket
import subprocess
from pathlib import Path


def cpu_model():
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return platform.processor() or "unknown"


def free_port():
    """A TCP port on the loopback that nothing listens on now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def running_daemon(daemon, config, ready):
    """The daemon on `config`, once it has printed a line containing `ready`; yields its GL renderer."""
    proc = subprocess.Popen([daemon, "--config", config], stdout=subprocess.PIPE, text=True)
    try:
        renderer = ""
        for line in proc.stdout:
            renderer = line.split(":", 1)[1].strip() if line.startswith("GL_RENDERER") else renderer
            if ready in line:
                break
        yield renderer
    finally:
        proc.terminate()
        proc.wait(timeout=30)
