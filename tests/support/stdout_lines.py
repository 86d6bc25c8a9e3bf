"""Reading a child process's stdout line by line with a deadline."""

import queue
import threading
import time


def wait_for_line(proc, text, timeout, copy_to=None):
    """The first line of proc's stdout that holds `text`. A thread keeps reading the rest (so the child
    never blocks on a full pipe), appending every line to the file `copy_to` if given.

    Raises TimeoutError if no such line comes within `timeout` s, EOFError if stdout closes first."""
    lines = queue.Queue()

    def pump():
        out = open(copy_to, "a") if copy_to else None
        try:
            for line in proc.stdout:
                if out:
                    out.write(line)
                    out.flush()
                lines.put(line)
        finally:
            if out:
                out.close()
            lines.put(None)

    threading.Thread(target=pump, daemon=True).start()
    deadline = time.monotonic() + timeout
    while True:
        try:
            line = lines.get(timeout=max(0.0, deadline - time.monotonic()))
        except queue.Empty:
            raise TimeoutError(f"no line with {text!r} within {timeout} s") from None
        if line is None:
            raise EOFError(f"stdout closed before a line with {text!r}")
        if text in line:
            return line
