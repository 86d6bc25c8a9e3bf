"""Device heads at shutdown: a head's TCP client gets the message being written whole, and then
EOF (a device switched off sends no more), not a message cut short or a reset."""

import signal
import socket
import struct
import time

from test_oculus_head import BEAMS512, BITS16, GAIN, METRES, SIMPLE, decode, fire, start_head


def split_messages(data):
    """Whole Oculus messages (16-byte header, payload size at offset 10) and the bytes after them."""
    messages, at = [], 0
    while at + 16 <= len(data):
        size = 16 + struct.unpack_from("<I", data, at + 10)[0]
        if at + size > len(data):
            break
        messages.append(data[at:at + size])
        at += size
    return messages, len(data) - at


def test_sigterm_finishes_the_head_message_being_written_then_ends_with_eof(daemon, tmp_path):
    port = start_head(daemon, tmp_path)
    proc = daemon.processes[-1]
    sock = socket.socket()
    # A small window: the daemon is mid-message, blocked on the socket, when the signal comes.
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 14)
    sock.connect(("127.0.0.1", port))
    sock.settimeout(10)
    # 40 Hz, 512 beams × 1000 rows of 16 bits: a message is about 1 MB.
    sock.sendall(fire(2, rate=2, flags=METRES | SIMPLE | BITS16 | GAIN | BEAMS512, rng=5.0))
    data = bytearray(sock.recv(1 << 16))
    # Not read for a while: the socket's buffers fill (a few MB) and the daemon, which renders
    # faster than that, is held mid-message with more queued behind it.
    time.sleep(1.0)
    proc.send_signal(signal.SIGTERM)
    reset = False
    try:
        while chunk := sock.recv(1 << 16):
            data += chunk
    except ConnectionResetError:
        reset = True
    sock.close()
    rc = proc.wait(timeout=10)
    messages, partial = split_messages(bytes(data))
    summary = {"rc": rc, "messages": len(messages), "partial_bytes": partial, "reset": reset}
    assert rc == 0 and "sonarsimd: stopping" in daemon.output(), (summary, daemon.output())
    assert "still open after" not in daemon.output(), daemon.output()  # it closed, not the give-up
    assert not reset and partial == 0 and messages, summary
    for m in messages:
        r = decode(m)
        assert (r["n_beams"], r["n_ranges"]) == (512, 1000), summary
