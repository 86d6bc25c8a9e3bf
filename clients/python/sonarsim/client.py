"""``sonarsim.Client``: talk to sonarsimd over TCP or a serial line.

    client = sonarsim.Client("tcp://127.0.0.1:4750")
    client.set_pose((0, 0, 5))                  # x, y, z in m; rpy in rad
    frame = client.ping()                       # lockstep: render now
    client.subscribe()                          # stream at the ping rate
    for frame in client.frames():
        ...

Serial lines: ``sonarsim.Client("serial:///dev/ttyUSB0?baud=921600")``.
"""

from __future__ import annotations

import collections
import math
import os
import socket
import urllib.parse
from dataclasses import dataclass
from typing import Iterator, Sequence

import numpy as np

from sonarsim import sonarsim_pb2 as pb
from sonarsim import wire
from sonarsim.frame import FirstReturns, Frame

DEFAULT_URL = "tcp://127.0.0.1:4750"


class ServerError(wire.CodedError):
    """An Error message from the server; ``code`` is a sonarsim_pb2.ErrorCode."""


def pose3(position: Sequence[float] = (0.0, 0.0, 0.0), rpy: Sequence[float] = (0.0, 0.0, 0.0)) -> pb.Pose3:
    """A Pose3 from x, y, z (m) and roll, pitch, yaw (rad, about x, y, z of FLU)."""
    r, p, y = (a / 2 for a in rpy)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    m = pb.Pose3()
    m.position.x, m.position.y, m.position.z = (float(v) for v in position)
    m.orientation.w = cr * cp * cy + sr * sp * sy
    m.orientation.x = sr * cp * cy - cr * sp * sy
    m.orientation.y = cr * sp * cy + sr * cp * sy
    m.orientation.z = cr * cp * sy - sr * sp * cy
    return m


def _multiply(a: Sequence[float], b: Sequence[float]) -> tuple[float, float, float, float]:
    """The Hamilton product of quaternions (w, x, y, z)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def rotate(q: Sequence[float], v: Sequence[float]) -> tuple[float, float, float]:
    """The vector `v` turned by the unit quaternion `q` (w, x, y, z)."""
    _, x, y, z = _multiply(_multiply(q, (0.0, *v)), (q[0], -q[1], -q[2], -q[3]))
    return x, y, z


def vehicle_from_sonar(
    sonar_position: Sequence[float], sonar_q: Sequence[float], mount_position: Sequence[float], mount_q: Sequence[float]
):
    """The vehicle's pose in the world, (position, quaternion), from a sonar's pose in the world and
    its mount on the vehicle (sonar = vehicle · mount, protocol/README.md). A mount quaternion of all
    zeros, a Pose3 whose orientation was never set, is the identity."""
    if tuple(mount_q) == (0, 0, 0, 0):
        mount_q = (1.0, 0.0, 0.0, 0.0)
    q = _multiply(sonar_q, (mount_q[0], -mount_q[1], -mount_q[2], -mount_q[3]))
    offset = rotate(q, mount_position)
    return tuple(s - o for s, o in zip(sonar_position, offset)), q


def enum_names(enum, prefix: str) -> list[str]:
    """The names a user types for an enum of the schema: DATA_TYPE_U16 -> "u16"."""
    return [n[len(prefix) :].lower() for n in enum.keys() if not n.endswith("UNSPECIFIED")]


def _enum_value(enum, prefix: str, name: str) -> int:
    if name.lower() not in enum_names(enum, prefix):
        raise ValueError(f"{name!r}: expected one of {', '.join(enum_names(enum, prefix))}")
    return enum.Value(prefix + name.upper())


def ping_rate(config: pb.SonarConfig) -> float:
    """Pings a second in realtime mode: one round trip to max_range (and, for an MSIS, one motor
    step), capped by max_ping_rate."""
    cycle = 2 * config.max_range / config.sound_speed
    if config.type == pb.SONAR_TYPE_MSIS:
        cycle += config.motor_step_time
    return min(config.max_ping_rate, 1.0 / cycle)


def decode_frame(m: pb.SonarFrame) -> Frame:
    """A SonarFrame message as a Frame; u8/u16 codes and f32_db values are turned back into energy."""
    shape = (m.beams, m.bins)
    width = {pb.DATA_TYPE_F32: 4, pb.DATA_TYPE_F32_DB: 4, pb.DATA_TYPE_U16: 2, pb.DATA_TYPE_U8: 1}.get(m.dtype)
    if width is None:
        raise wire.ProtocolError(
            pb.ERROR_CODE_MALFORMED_MESSAGE, f"frame dtype {m.dtype} is not f32, u16, u8 or f32_db"
        )
    if len(m.data) != m.beams * m.bins * width:
        raise wire.ProtocolError(
            pb.ERROR_CODE_MALFORMED_MESSAGE, f"frame data has {len(m.data)} bytes, expected {m.beams * m.bins * width}"
        )
    codes = None
    if m.dtype == pb.DATA_TYPE_F32:
        data = np.frombuffer(m.data, dtype="<f4").reshape(shape)
    elif m.dtype == pb.DATA_TYPE_F32_DB:
        codes = np.frombuffer(m.data, dtype="<f4").reshape(shape)  # dB as sent; db_min is no echo
        data = np.where(codes > m.db_min, 10.0 ** (codes / 10.0), 0.0).astype(np.float32)
    else:
        codes = np.frombuffer(m.data, dtype="<u2" if width == 2 else "u1").reshape(shape)
        top = 65535.0 if width == 2 else 255.0
        db = m.db_min + codes / top * (m.db_max - m.db_min)
        data = np.where(codes > 0, 10.0 ** (db / 10.0), 0.0).astype(np.float32)
    first_returns = None
    returns = (m.first_return_ranges, m.first_return_intensities, m.first_return_confidences)
    if any(returns):
        if any(len(r) != m.beams for r in returns):
            raise wire.ProtocolError(
                pb.ERROR_CODE_MALFORMED_MESSAGE,
                f"frame first returns: {[len(r) for r in returns]} ranges, intensities and confidences "
                f"for {m.beams} beams",
            )
        if m.bottom_depths and len(m.bottom_depths) != m.beams:
            raise wire.ProtocolError(
                pb.ERROR_CODE_MALFORMED_MESSAGE, f"frame bottom depths: {len(m.bottom_depths)} for {m.beams} beams"
            )
        depths = np.asarray(m.bottom_depths, dtype=np.float32) if m.bottom_depths else None
        first_returns = FirstReturns(*(np.asarray(r, dtype=np.float32) for r in returns), depths=depths)
    p, q = m.sonar_pose.position, m.sonar_pose.orientation
    return Frame(
        data=data,
        azimuths=np.asarray(m.beam_azimuths, dtype=np.float64),
        ranges=np.asarray(m.ranges, dtype=np.float64),
        ping_number=m.ping_number,
        stamp=m.stamp,
        sound_speed=m.sound_speed,
        beam_width=float(m.rx_beamwidths[0]) if m.rx_beamwidths else 0.0,
        aperture=float(m.tx_beamwidths[0]) if m.tx_beamwidths else 0.0,
        bin_length=m.bin_length,
        position=(p.x, p.y, p.z),
        orientation_wxyz=(q.w, q.x, q.y, q.z),
        sonar=m.sonar,
        frequency=m.frequency,
        codes=codes,
        first_returns=first_returns,
    )


class _Tcp:
    framed = staticmethod(wire.encode_frame)

    def __init__(self, host: str, port: int, timeout: float):
        self.sock = socket.create_connection((host, port), timeout=timeout)
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.decoder = wire.StreamDecoder()

    @property
    def timeout(self) -> float | None:
        return self.sock.gettimeout()

    @timeout.setter
    def timeout(self, seconds: float | None) -> None:
        self.sock.settimeout(seconds)

    def send(self, data: bytes) -> None:
        self.sock.sendall(data)

    def recv(self) -> bytes:
        return self.sock.recv(1 << 16)

    def close(self) -> None:
        self.sock.close()


class _Serial:
    framed = staticmethod(wire.encode_serial_frame)

    def __init__(self, path: str, baud: int, timeout: float):
        import serial  # pyserial; only serial users need it

        self.port = serial.Serial(path, baudrate=baud, timeout=timeout)
        self.decoder = wire.SerialDecoder()

    @property
    def timeout(self) -> float | None:
        return self.port.timeout

    @timeout.setter
    def timeout(self, seconds: float | None) -> None:
        self.port.timeout = seconds

    def send(self, data: bytes) -> None:
        self.port.write(data)

    def recv(self) -> bytes:
        data = self.port.read(max(1, self.port.in_waiting))
        if not data:
            raise TimeoutError("no bytes from the serial line within the timeout")
        return data

    def close(self) -> None:
        self.port.close()


@dataclass(frozen=True)
class Address:
    """Where a server is: ``tcp://HOST:PORT`` or ``serial:///dev/ttyX?baud=N``."""

    scheme: str  # "tcp" or "serial"
    host: str = ""  # tcp
    port: int = 0  # tcp
    path: str = ""  # serial
    baud: int = 115200  # serial


def token_from(token_file: str | os.PathLike | None = None) -> str | None:
    """A server's token, as a tool given --token-file takes it: the file's first line (less its
    newline), else $SONARSIM_TOKEN, else None. ValueError naming the file if it cannot be read or
    is empty."""
    if token_file:
        try:
            with open(token_file, encoding="utf-8") as f:
                token = f.readline().rstrip("\r\n")
        except OSError as e:
            raise ValueError(f"{token_file}: {e.strerror or e}") from None
        if not token:
            raise ValueError(f"{token_file}: the file is empty")
        return token
    return os.environ.get("SONARSIM_TOKEN") or None


def parse_url(url: str) -> Address:
    """The Address in `url`; ValueError names what is wrong."""
    u = urllib.parse.urlsplit(url)
    if u.scheme == "tcp":
        try:
            port = u.port
        except ValueError:
            port = None
        if not u.hostname or port is None:
            raise ValueError(f"{url!r}: expected tcp://HOST:PORT")
        return Address("tcp", host=u.hostname, port=port)
    if u.scheme == "serial":
        query = urllib.parse.parse_qs(u.query)
        baud = query.get("baud", ["115200"])[0]
        if not u.path or set(query) - {"baud"} or not baud.isdigit() or int(baud) == 0:
            raise ValueError(f"{url!r}: expected serial:///dev/ttyX?baud=N")
        return Address("serial", path=u.path, baud=int(baud))
    raise ValueError(f"{url!r}: expected tcp://HOST:PORT or serial:///dev/ttyX?baud=N")


def _open(url: str, timeout: float):
    a = parse_url(url)
    return _Tcp(a.host, a.port, timeout) if a.scheme == "tcp" else _Serial(a.path, a.baud, timeout)


class Client:
    """A connection to sonarsimd (or to `sonarsim replay`). Not thread-safe.

    Messages that get no reply (set_pose, subscribe, unsubscribe) are refused
    with an Error that arrives later: the next call that reads raises it.

    ``token``: the server's shared token, where it has one (``"auth.token" in
    client.info.capabilities``); without it the client may only observe
    (protocol/README.md, Access). A wrong one raises ServerError here.
    """

    def __init__(
        self, url: str = DEFAULT_URL, timeout: float = 30.0, name: str = "sonarsim-python", token: str | None = None
    ):
        self.url = url
        self._link = _open(url, timeout)
        self._next_id = 1
        self._streamed: collections.deque[pb.Envelope] = collections.deque()
        hello = pb.Envelope()
        hello.hello.protocol_major = wire.VERSION
        hello.hello.protocol_minor = wire.PROTOCOL_MINOR
        hello.hello.client_name = name
        if token:
            hello.hello.token = token
        try:
            self.info: pb.ServerInfo = self._request(hello, "server_info").server_info
        except BaseException:
            self._link.close()
            raise

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        self._link.close()

    @property
    def timeout(self) -> float | None:
        """Seconds a read waits for the server before TimeoutError (None: forever)."""
        return self._link.timeout

    @timeout.setter
    def timeout(self, seconds: float | None) -> None:
        self._link.timeout = seconds

    @property
    def sonars(self) -> list[str]:
        return [s.name for s in self.info.sonars]

    def send(self, message: pb.Envelope) -> None:
        """Send one Envelope as it is (no reply is awaited)."""
        self._link.send(self._link.framed(message))

    def receive(self) -> pb.Envelope:
        """The next Envelope from the server, whatever it is."""
        while True:
            payload = self._link.decoder.next()
            if payload is not None:
                return wire.parse_envelope(payload)
            data = self._link.recv()
            if not data:
                raise ConnectionError(f"{self.url}: the server closed the connection")
            self._link.decoder.feed(data)

    def _request(self, message: pb.Envelope, expected: str) -> pb.Envelope:
        message.request_id = self._next_id
        self._next_id += 1
        self.send(message)
        while True:
            reply = self.receive()
            if reply.request_id != message.request_id:
                if reply.request_id == 0 and reply.HasField("sonar_frame"):
                    self._streamed.append(reply)
                elif reply.request_id == 0 and reply.HasField("error"):
                    raise ServerError(reply.error.code, reply.error.text)
                # Else a reply to a request that raised before it came: stale.
                continue
            if reply.HasField("error"):
                raise ServerError(reply.error.code, reply.error.text)
            if reply.WhichOneof("body") != expected:
                raise wire.ProtocolError(
                    pb.ERROR_CODE_MALFORMED_MESSAGE, f"expected {expected}, got {reply.WhichOneof('body')}"
                )
            return reply

    def config(self, sonar: str = "") -> pb.SonarConfig:
        m = pb.Envelope()
        m.get_config.sonar = sonar
        return self._request(m, "sonar_config").sonar_config

    def configure(self, sonar: str = "", **fields) -> pb.SonarConfig:
        """Set some fields of a sonar's config (names of SonarConfig, SI units); returns the config in force.

        ``acoustics`` takes a dict of AcousticTerms fields: ``acoustics={"speckle": True, "tvg": "40log"}``.
        """
        m = pb.Envelope()
        m.set_config.config.name = sonar
        for key, value in fields.items():
            if key == "mount":
                m.set_config.config.mount.CopyFrom(value if isinstance(value, pb.Pose3) else pose3(*value))
            elif key == "dtype" and isinstance(value, str):
                m.set_config.config.dtype = _enum_value(pb.DataType, "DATA_TYPE_", value)
            elif key == "scan_mode" and isinstance(value, str):
                m.set_config.config.scan_mode = _enum_value(pb.ScanMode, "SCAN_MODE_", value)
            elif key == "acoustics":
                terms = m.set_config.config.acoustics
                terms.SetInParent()  # present even when it sets nothing
                for name, v in value.items():
                    if name == "law" and isinstance(v, str):
                        v = _enum_value(pb.EchoLaw, "ECHO_LAW_", v)
                    elif name == "tvg" and isinstance(v, str):
                        v = _enum_value(pb.Tvg, "TVG_", v)
                    setattr(terms, name, v)
            else:
                setattr(m.set_config.config, key, value)
        return self._request(m, "sonar_config").sonar_config

    def set_pose(
        self,
        position: Sequence[float] = (0, 0, 0),
        rpy: Sequence[float] = (0, 0, 0),
        stamp: float = 0.0,
        vehicle: pb.Pose3 | None = None,
    ) -> None:
        """The vehicle's pose in the world (ENU), for every sonar on it."""
        m = pb.Envelope()
        m.pose.stamp = stamp
        m.pose.vehicle.CopyFrom(vehicle if vehicle is not None else pose3(position, rpy))
        self.send(m)

    def ping(
        self,
        sonar: str = "",
        position: Sequence[float] | None = None,
        rpy: Sequence[float] = (0, 0, 0),
        stamp: float = 0.0,
        vehicle: pb.Pose3 | None = None,
    ) -> Frame:
        """Lockstep: render one ping now (at `vehicle`, else `position`/`rpy`, else the last pose) and return it."""
        m = pb.Envelope()
        m.ping_request.sonar = sonar
        m.ping_request.stamp = stamp
        if vehicle is not None:
            m.ping_request.vehicle.CopyFrom(vehicle)
        elif position is not None:
            m.ping_request.vehicle.CopyFrom(pose3(position, rpy))
        return decode_frame(self._request(m, "sonar_frame").sonar_frame)

    def subscribe(self, sonar: str = "", mode: str = "realtime", rate: float = 0.0) -> None:
        """Stream frames: 'realtime' at the ping rate, or 'fast'; at most `rate` Hz if given."""
        m = pb.Envelope()
        m.subscribe.sonar = sonar
        m.subscribe.mode = _enum_value(pb.StreamMode, "STREAM_MODE_", mode)
        m.subscribe.rate = rate
        self.send(m)

    def unsubscribe(self, sonar: str = "") -> None:
        m = pb.Envelope()
        m.unsubscribe.sonar = sonar
        self.send(m)

    def frame_messages(self) -> Iterator[pb.SonarFrame]:
        """Subscribed frames as messages, as they arrive."""
        while True:
            e = self._streamed.popleft() if self._streamed else self.receive()
            if e.HasField("sonar_frame"):
                yield e.sonar_frame
            elif e.HasField("error"):
                raise ServerError(e.error.code, e.error.text)

    def frames(self) -> Iterator[Frame]:
        """Subscribed frames, decoded, as they arrive."""
        for m in self.frame_messages():
            yield decode_frame(m)

    def stats(self) -> pb.Stats:
        m = pb.Envelope()
        m.get_stats.SetInParent()
        return self._request(m, "stats").stats
