"""Serve a recording (sonarsim.recording) as if it were sonarsimd.

    with ReplayServer("run.ssrec") as server:     # listens on 127.0.0.1, a free port
        client = sonarsim.Client(server.address)
        frame = client.ping()                      # the recording's first frame

What it answers, per connection:

- Hello: the recorded ServerInfo, as recorded (a Hello of another major
  version: Error UNSUPPORTED_VERSION, then the connection is closed as after
  a framing error).
- GetConfig: the recorded SonarConfig of that sonar ("" = the first).
- GetStats: a Stats: uptime, per sonar the frames served and the recorded
  ping rate (stage timings are 0: nothing is rendered), per client frames
  and bytes sent and Errors, connections accepted.
- PingRequest: the connection's next recorded frame of that sonar, with the
  request's request_id; after the last one it starts again from the first.
  The request's stamp and vehicle pose are ignored.
- Subscribe: streams that sonar's recorded frames, from the first, with
  request_id 0. A FAST subscription, or any when ``pace="fast"``, gets them
  as fast as the client reads them; a REALTIME one when ``pace="recorded"``
  gets them at the recorded pace: each frame follows the one before by the
  difference of their stamps where that is positive, else (frames streamed
  without pose stamps all carry stamp 0) by the sonar's ping period,
  ``1 / min(max_ping_rate, sound_speed / (2 max_range))`` of its recorded
  config. A Subscribe's rate (Hz) caps either: 0 (no cap) or a finite rate
  of at least 0.001 Hz, else Error INVALID_CONFIG. With ``loop=True`` (the
  default) the stream starts again from the first frame after the last, so
  ping numbers repeat; with ``loop=False`` it ends there (the connection
  stays open). A second Subscribe to the same sonar changes mode and rate
  and goes on where the stream is; Unsubscribe stops it.
- SetConfig, Pose: Error NOT_SUPPORTED (a recording cannot be re-rendered),
  as are the messages only servers send.

Like the daemon, a framing error (bad magic, version, CRC, a frame over
1 MiB) is answered with an Error and closes the connection (after sending
FIN and reading what the client still sends until it closes too, or 2 s); a
payload that is not an Envelope is answered with an Error and the connection
goes on. A recording with frames of a sonar its ServerInfo does not list is
refused (ValueError) when it is opened.
Frames are sent with the bytes recorded (only request_id is rewritten when
it has to be), so a client gets byte-identical SonarFrame messages.
"""

from __future__ import annotations

import math
import os
import socket
import socketserver
import threading
import time
from dataclasses import dataclass, field

from sonarsim import sonarsim_pb2 as pb
from sonarsim import wire
from sonarsim.client import parse_url, ping_rate
from sonarsim.recording import iter_recording

PACES = ("recorded", "fast")
MIN_RATE = 0.001  # Hz, the lowest nonzero Subscribe rate (protocol/README.md)
LINGER_S = 2.0  # after a framing error: how long the client gets to close too (protocol/README.md)
CLOSE_JOIN_S = 5.0  # close(): how long to wait for the connections' threads to end


@dataclass
class _Recorded:
    offset: int
    size: int
    stamp: float
    request_id: int


@dataclass
class _Subscription:
    sonar: str
    mode: int
    rate: float
    stop: threading.Event = field(default_factory=threading.Event)
    thread: threading.Thread | None = None


class _TcpServer(socketserver.ThreadingTCPServer):
    allow_reuse_address = True
    daemon_threads = True

    def __init__(self, address, replay: "ReplayServer"):
        self.replay = replay
        super().__init__(address, _Handler)


class _Handler(socketserver.BaseRequestHandler):
    def handle(self) -> None:
        _Connection(self.server.replay, self.request, self.client_address).run()


class _Connection:
    def __init__(self, replay: "ReplayServer", sock: socket.socket, peer):
        self.replay = replay
        self.sock = sock
        self.peer = f"tcp://{peer[0]}:{peer[1]}"
        self.thread = threading.current_thread()  # the handler's; close() of the server joins it
        self.frames_sent = 0
        self.bytes_sent = 0
        self.errors = 0
        self.closed = threading.Event()
        self._send_lock = threading.Lock()
        self._subscriptions: dict[str, _Subscription] = {}
        self._stream_threads: list[threading.Thread] = []  # every one started, Unsubscribed ones included
        self._ping_cursor: dict[str, int] = {}
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        replay._register(self)  # sets self.id; last: a server closing meanwhile closes this at once

    # --- sending ---------------------------------------------------------
    def _send(self, data: bytes, frame: bool = False) -> bool:
        with self._send_lock:
            if self.closed.is_set():
                return False
            try:
                self.sock.sendall(data)
            except OSError:
                self.closed.set()
                return False
            self.bytes_sent += len(data)
            if frame:
                self.frames_sent += 1
            return True

    def reply(self, request_id: int, envelope: pb.Envelope) -> None:
        envelope.request_id = request_id
        self._send(wire.encode_frame(envelope))

    def error(self, request_id: int, code: int, text: str) -> None:
        e = pb.Envelope()
        e.request_id = request_id
        e.error.code = code
        e.error.text = text
        self.errors += 1
        self._send(wire.encode_frame(e))

    def send_recorded(self, rec: _Recorded, request_id: int) -> bool:
        data = self.replay._read(rec)
        if data is None:  # the server is closed
            self.closed.set()
            return False
        if rec.request_id != request_id:
            e = wire.parse_envelope(wire.check_frame(data))
            e.request_id = request_id
            data = wire.encode_frame(e)
        return self._send(data, frame=True)

    # --- receiving -------------------------------------------------------
    def run(self) -> None:
        decoder = wire.StreamDecoder(wire.SERVER_MAX_PAYLOAD)
        try:
            while not self.closed.is_set():
                try:
                    data = self.sock.recv(1 << 16)
                except OSError:
                    break
                if not data:
                    break
                decoder.feed(data)
                while not self.closed.is_set():
                    try:
                        payload = decoder.next()
                    except wire.ProtocolError as e:
                        self.error(0, e.code, e.text)
                        self._linger()
                        return  # the stream has lost its frame boundaries
                    if payload is None:
                        break
                    try:
                        envelope = wire.parse_envelope(payload)
                    except wire.ProtocolError as e:
                        self.error(0, e.code, e.text)
                        continue
                    self.handle(envelope)
        finally:
            self.close()

    def _linger(self) -> None:
        """After an Error that ends the connection: send FIN and read what the client still sends until it
        closes too, or LINGER_S: closing with unread bytes would reset the connection and could lose the
        Error on its way. run() then closes."""
        self.closed.set()
        try:
            self.sock.shutdown(socket.SHUT_WR)
            deadline = time.monotonic() + LINGER_S
            while True:
                left = deadline - time.monotonic()
                if left <= 0:
                    break
                self.sock.settimeout(left)
                if not self.sock.recv(1 << 16):
                    break
        except OSError:  # a timeout included
            pass

    def close(self) -> None:
        self.closed.set()  # not under the send lock: a sender may be blocked on a client that does not read
        for sub in list(self._subscriptions.values()):
            sub.stop.set()
        try:
            self.sock.shutdown(socket.SHUT_RDWR)  # wakes the handler's recv and a stream's sendall
        except OSError:
            pass
        self.replay._unregister(self)

    def join(self, deadline: float) -> None:
        """Wait until the handler and stream threads have ended, or time.monotonic() reaches deadline."""
        for t in [self.thread, *list(self._stream_threads)]:
            if t is not threading.current_thread():
                t.join(max(0.0, deadline - time.monotonic()))

    def _sonar(self, request_id: int, name: str) -> str | None:
        names = self.replay.sonars
        if not name and names:
            return names[0]
        if name in names:
            return name
        self.error(
            request_id, pb.ERROR_CODE_UNKNOWN_SONAR, f"no sonar named '{name}' (this server has: {', '.join(names)})"
        )
        return None

    def handle(self, m: pb.Envelope) -> None:
        rid = m.request_id
        body = m.WhichOneof("body")
        if body == "hello":
            if m.hello.protocol_major != wire.VERSION:
                self.error(
                    rid,
                    pb.ERROR_CODE_UNSUPPORTED_VERSION,
                    f"protocol {m.hello.protocol_major}.x is not served; this server speaks "
                    f"{wire.VERSION}.{wire.PROTOCOL_MINOR}",
                )
                self._linger()  # run() stops reading and closes
                return
            e = pb.Envelope()
            e.server_info.CopyFrom(self.replay.info)
            self.reply(rid, e)
        elif body == "get_config":
            sonar = self._sonar(rid, m.get_config.sonar)
            if sonar is not None:
                e = pb.Envelope()
                e.sonar_config.CopyFrom(self.replay.configs[sonar])
                self.reply(rid, e)
        elif body == "get_stats":
            self.reply(rid, self.replay.stats())
        elif body == "ping_request":
            sonar = self._sonar(rid, m.ping_request.sonar)
            if sonar is None:
                return
            frames = self.replay.frames.get(sonar, [])
            if not frames:
                self.error(rid, pb.ERROR_CODE_RENDER_FAILED, f"the recording holds no frames of sonar '{sonar}'")
                return
            i = self._ping_cursor.get(sonar, 0)
            self._ping_cursor[sonar] = (i + 1) % len(frames)
            if self.send_recorded(frames[i], rid):
                self.replay._served(sonar)
        elif body == "subscribe":
            s = m.subscribe
            sonar = self._sonar(rid, s.sonar)
            if sonar is None:
                return
            if s.mode not in (pb.STREAM_MODE_REALTIME, pb.STREAM_MODE_FAST):
                self.error(rid, pb.ERROR_CODE_INVALID_CONFIG, f"mode: {s.mode} is not REALTIME (1) or FAST (2)")
                return
            if not (s.rate == 0 or (math.isfinite(s.rate) and s.rate >= MIN_RATE)):
                self.error(
                    rid, pb.ERROR_CODE_INVALID_CONFIG, "rate: must be 0 (no cap) or a finite rate of at least 0.001 Hz"
                )
                return
            sub = self._subscriptions.get(sonar)
            if sub is not None and not sub.stop.is_set():
                sub.mode, sub.rate = s.mode, s.rate
                return
            sub = _Subscription(sonar, s.mode, s.rate)
            sub.thread = threading.Thread(
                target=self._stream, args=(sub,), daemon=True, name=f"replay-stream-{self.id}-{sonar}"
            )
            self._subscriptions[sonar] = sub
            sub.thread.start()
            self._stream_threads = [t for t in self._stream_threads if t.is_alive()] + [sub.thread]
        elif body == "unsubscribe":
            sonar = self._sonar(rid, m.unsubscribe.sonar)
            if sonar is not None and sonar in self._subscriptions:
                self._subscriptions.pop(sonar).stop.set()
        elif body in ("set_config", "pose"):
            name = "SetConfig" if body == "set_config" else "Pose"
            self.error(
                rid,
                pb.ERROR_CODE_NOT_SUPPORTED,
                f"{name} is not supported by a replay of the recording {self.replay.path}",
            )
        else:
            name = pb.Envelope.DESCRIPTOR.fields_by_name[body].message_type.name
            self.error(rid, pb.ERROR_CODE_NOT_SUPPORTED, f"{name} is sent by servers, not to them")

    def _stream(self, sub: _Subscription) -> None:
        frames = self.replay.frames.get(sub.sonar, [])
        if not frames:
            return
        period = 1.0 / ping_rate(self.replay.configs[sub.sonar])
        due = time.monotonic()
        i = 0
        first = True
        previous: _Recorded | None = None  # None at the start and at the seam of a loop
        while not sub.stop.is_set() and not self.closed.is_set():
            rec = frames[i]
            paced = sub.mode == pb.STREAM_MODE_REALTIME and self.replay.pace == "recorded"
            gap = 0.0
            if not first:
                if paced:
                    d = rec.stamp - previous.stamp if previous is not None else math.nan
                    gap = d if math.isfinite(d) and d > 0 else period
                if sub.rate > 0:
                    gap = max(gap, 1.0 / sub.rate)
            now = time.monotonic()
            due = max(due + gap, now - 0.25) if gap > 0 else now  # a slow reader is not made up for in bursts
            if due > now and sub.stop.wait(due - now):
                return
            if not self.send_recorded(rec, 0):
                return
            self.replay._served(sub.sonar)
            first = False
            previous = rec
            i += 1
            if i == len(frames):
                if not self.replay.loop:
                    return
                i, previous = 0, None


class ReplayServer:
    """Serves a recording over TCP like sonarsimd (see the module's docstring)."""

    def __init__(
        self, path: str | os.PathLike, listen: str = "tcp://127.0.0.1:0", pace: str = "recorded", loop: bool = True
    ):
        if pace not in PACES:
            raise ValueError(f"pace must be one of {PACES}, got {pace!r}")
        self.path = os.fspath(path)
        self.pace = pace
        self.loop = loop
        address = parse_url(listen)
        if address.scheme != "tcp":
            raise ValueError(f"{listen!r}: a replay listens at tcp://HOST:PORT, not on a {address.scheme} line")
        self.frames: dict[str, list[_Recorded]] = {}
        recorded = iter_recording(self.path)
        _, _, first = next(recorded)
        self.info: pb.ServerInfo = first.server_info
        for offset, data, envelope in recorded:
            f = envelope.sonar_frame
            self.frames.setdefault(f.sonar, []).append(_Recorded(offset, len(data), f.stamp, envelope.request_id))
        self.configs = {c.name: c for c in self.info.sonars}
        self.sonars = [c.name for c in self.info.sonars]
        for name in self.frames:
            if name not in self.configs:
                raise ValueError(
                    f"{self.path}: frames of sonar '{name}', which the recorded ServerInfo does not "
                    f"list (it has: {', '.join(self.sonars) or 'none'})"
                )
        self._fd = os.open(self.path, os.O_RDONLY)
        self._fd_lock = threading.Lock()  # close() closes the fd only while no pread runs
        self._lock = threading.Lock()
        self._connections: dict[int, _Connection] = {}
        self._closing = False
        self._next_id = 1
        self._accepted = 0
        self._served_count: dict[str, int] = {name: 0 for name in self.sonars}
        self._started = time.monotonic()
        self._thread: threading.Thread | None = None
        try:
            self._server = _TcpServer((address.host, address.port), self)
        except BaseException:
            os.close(self._fd)
            raise

    @property
    def address(self) -> str:
        host, port = self._server.server_address[:2]
        return f"tcp://{host}:{port}"

    def __enter__(self) -> "ReplayServer":
        self.start()
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def start(self) -> None:
        """Serve in a background thread."""
        if self._thread is None:
            self._thread = threading.Thread(target=self._server.serve_forever, name="replay-accept", daemon=True)
            self._thread.start()

    def close(self) -> None:
        """Stop accepting, close every connection, wait (CLOSE_JOIN_S at most) for their handler and stream
        threads to end, then close the file."""
        if self._thread is not None:
            self._server.shutdown()
            self._thread.join()
            self._thread = None
        with self._lock:
            self._closing = True  # a connection registering from now on is closed at once
            connections = list(self._connections.values())
        for c in connections:
            c.close()
        deadline = time.monotonic() + CLOSE_JOIN_S
        for c in connections:
            c.join(deadline)
        self._server.server_close()
        with self._fd_lock:  # a thread that outlived the wait reads no closed, or reused, fd
            if self._fd >= 0:
                os.close(self._fd)
                self._fd = -1

    # --- used by connections ---------------------------------------------
    def _read(self, rec: _Recorded) -> bytes | None:
        """The recorded frame's bytes; None once the server is closed."""
        with self._fd_lock:
            if self._fd < 0:
                return None
            return os.pread(self._fd, rec.size, rec.offset)

    def _register(self, c: _Connection) -> None:
        with self._lock:
            i = c.id = self._next_id
            self._next_id += 1
            self._accepted += 1
            if self._closing:
                c.closed.set()
            else:
                self._connections[i] = c

    def _unregister(self, c: _Connection) -> None:
        with self._lock:
            self._connections.pop(c.id, None)

    def _served(self, sonar: str) -> None:
        with self._lock:
            self._served_count[sonar] = self._served_count.get(sonar, 0) + 1

    def stats(self) -> pb.Envelope:
        e = pb.Envelope()
        st = e.stats
        st.uptime = time.monotonic() - self._started
        with self._lock:
            for name in self.sonars:
                s = st.sonars.add()
                s.sonar = name
                s.pings = self._served_count.get(name, 0)
                s.last.SetInParent()
                s.mean.SetInParent()
                s.ping_rate = ping_rate(self.configs[name])
            for cid, c in sorted(self._connections.items()):
                cs = st.clients.add()
                cs.id = cid
                cs.peer = c.peer
                cs.frames_sent = c.frames_sent
                cs.bytes_sent = c.bytes_sent
                cs.errors = c.errors
            st.connections = self._accepted
        return e
