"""An emulated NMEA 0183 depth sounder looking straight down at a flat seabed: DBT and DPT sentences
over TCP, a pseudo-terminal and UDP, parsed by pynmea2 1.19.0 (checksums checked).

The seabed is the plane z = 0; the transducer is DEPTH above it, pitched 90° down. The sounder's
beam is the Ping's (sonar::echoSounderBeam): 200 bins over 0-30 m, so a bin is 0.15 m.
"""

import re
import socket
import time

import pynmea2
import pytest

DEPTH = 2.87  # m below the transducer; off the bin edges
BIN = 30.0 / 200  # m
OFFSET = 0.5  # m, transducer to waterline
RATE = 5.0  # Hz
SEABED = (
    '<model name="seabed"><static>true</static><link name="l"><visual name="v"><geometry><plane>'
    "<normal>0 0 1</normal><size>200 200</size></plane></geometry>"
    "<sonarsim:reflectivity>0.3</sonarsim:reflectivity></visual></link></model>"
)


@pytest.fixture
def sounder(daemon, tmp_path, world):
    """A daemon with one depth sounder on TCP and a pty, also sending to a UDP socket of this test's;
    yields ((host, TCP port), the pty link, the UDP socket)."""
    sink = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sink.bind(("127.0.0.1", 0))
    link = tmp_path / "nmea"
    cfg = tmp_path / "heads.yaml"
    cfg.write_text(f"""
scene: {world(SEABED)}
vehicle_pose: {{xyz: [0, 0, {DEPTH}]}}
heads:
  - name: depth
    type: nmea0183
    mount: {{rpy_deg: [0, 90, 0]}}
    listen: [tcp://127.0.0.1:0, pty://{link}]
    send_to: udp://127.0.0.1:{sink.getsockname()[1]}
    talker: SD
    offset: {OFFSET}
    rate: {RATE:g}
    timing: fast
""")
    daemon("--config", cfg)
    deadline = time.monotonic() + 10
    while f"on pty://{link}" not in daemon.output() and time.monotonic() < deadline:
        time.sleep(0.05)
    port = re.search(r"head 'depth' \(NMEA 0183 depth sounder\) on tcp://127\.0\.0\.1:(\d+)", daemon.output()).group(1)
    yield ("127.0.0.1", int(port)), str(link), sink
    sink.close()


def read_lines(read, count, timeout=10.0):
    """`count` whole lines from `read()` (bytes as they come), with the time each was complete."""
    buffer, lines = b"", []
    deadline = time.monotonic() + timeout
    while len(lines) < count:
        assert time.monotonic() < deadline, f"only {len(lines)} of {count} lines: {lines!r}"
        data = read()
        assert data, "the line closed"
        buffer += data
        while b"\r\n" in buffer and len(lines) < count:
            line, buffer = buffer.split(b"\r\n", 1)
            lines.append((time.monotonic(), line.decode("ascii")))
    return lines


def check_sentences(lines):
    """Each line a valid DBT or DPT of the seabed below, DBT then DPT per ping."""
    parsed = [pynmea2.parse(text, check=True) for _, text in lines]  # check: the checksum must be there and right
    dbts = [m for m in parsed if m.sentence_type == "DBT"]
    dpts = [m for m in parsed if m.sentence_type == "DPT"]
    assert [m.sentence_type for m in parsed[:2]] == ["DBT", "DPT"] and abs(len(dbts) - len(dpts)) <= 1
    for m in parsed:
        assert m.talker == "SD"
    for m in dbts:
        metres = float(m.depth_meters)
        assert abs(metres - DEPTH) <= BIN
        # Each to 0.01 from the same depth: 1 ft = 0.3048 m, 1 fathom = 6 ft = 1.8288 m.
        assert abs(float(m.depth_feet) - metres / 0.3048) <= 0.005 + 0.005 / 0.3048
        assert abs(float(m.depth_fathoms) - metres / 1.8288) <= 0.005 + 0.005 / 1.8288
        assert (m.unit_feet, m.unit_meters, m.unit_fathoms) == ("f", "M", "F")
    for m in dpts:
        # DPT's depth is below the transducer; the offset to the waterline comes apart, as configured.
        assert abs(float(m.depth) - DEPTH) <= BIN
        assert float(m.offset) == OFFSET and float(m.range) == 30.0
    return dbts


def test_tcp_streams_dbt_and_dpt_at_the_rate(sounder):
    address, _, _ = sounder
    with socket.create_connection(address, timeout=5) as s:
        lines = read_lines(lambda: s.recv(4096), 12)
    dbts = check_sentences(lines)
    times = [t for (t, text) in lines if "DBT" in text]
    assert len(dbts) == 6
    # Five intervals of 1 / 5 Hz at least between six pings (the first goes out at once).
    assert times[-1] - times[0] >= 5 / RATE * 0.9


def test_the_pty_carries_the_same_sentences(sounder):
    import serial

    _, link, _ = sounder
    with serial.Serial(link, 4800, timeout=0.5) as port:
        # The sounder has streamed since the daemon started: drop what waited, up to a line's end.
        port.reset_input_buffer()
        read = lambda: port.read(port.in_waiting or 1)  # noqa: E731
        read_lines(read, 1)
        lines = read_lines(read, 6)
        # What the host sends is ignored; the stream goes on.
        port.write(b"$GPGGA,not,for,a,sounder*00\r\n\x00\xff junk")
        lines += read_lines(read, 6)
    first = next(i for i, (_, text) in enumerate(lines) if "DBT" in text)
    check_sentences(lines[first:])


def test_udp_sends_one_sentence_a_datagram(sounder):
    _, _, sink = sounder
    sink.settimeout(5)
    datagrams = [sink.recv(4096) for _ in range(8)]
    for d in datagrams:
        assert d.endswith(b"\r\n") and d.count(b"$") == 1 and d.count(b"\r\n") == 1
    start = next(i for i, d in enumerate(datagrams) if b"DBT" in d)  # a stream may be joined mid-ping
    check_sentences([(0.0, d[:-2].decode("ascii")) for d in datagrams[start:]])


def test_a_client_leaving_mid_stream_leaves_the_others_streaming(sounder):
    address, _, _ = sounder
    stayer = socket.create_connection(address, timeout=5)
    leaver = socket.create_connection(address, timeout=5)
    try:
        read_lines(lambda: leaver.recv(16), 1)  # mid-sentence, most likely
        leaver.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, b"\x01\x00\x00\x00\x00\x00\x00\x00")
        leaver.close()  # an abortive close: a reset
        stayer.sendall(b"junk from the host\r\n")
        check_sentences(read_lines(lambda: stayer.recv(4096), 10))
        # A newcomer is served too.
        with socket.create_connection(address, timeout=5) as late:
            check_sentences(read_lines(lambda: late.recv(4096), 4))
    finally:
        stayer.close()


def test_no_bottom_in_range_leaves_the_depth_fields_empty(daemon, tmp_path, world):
    """The seabed 40 m down, past the 30 m sounded: the sentences go on, their depths empty."""
    cfg = tmp_path / "deep.yaml"
    cfg.write_text(f"""
scene: {world(SEABED)}
vehicle_pose: {{xyz: [0, 0, 40]}}
heads: [{{name: depth, type: nmea0183, mount: {{rpy_deg: [0, 90, 0]}}, listen: tcp://127.0.0.1:0, rate: 10,
          timing: fast}}]
""")
    daemon("--config", cfg)
    deadline = time.monotonic() + 10
    while "depth sounder) on tcp://" not in daemon.output() and time.monotonic() < deadline:
        time.sleep(0.05)
    port = int(re.search(r"depth sounder\) on tcp://127\.0\.0\.1:(\d+)", daemon.output()).group(1))
    with socket.create_connection(("127.0.0.1", port), timeout=5) as s:
        lines = read_lines(lambda: s.recv(4096), 4)
    assert [text for _, text in lines[:2]] == ["$SDDBT,,f,,M,,F*28", "$SDDPT,,0.00,30.0*78"]
    dbt, dpt = pynmea2.parse(lines[0][1], check=True), pynmea2.parse(lines[1][1], check=True)
    assert dbt.depth_meters is None and dbt.depth_feet is None and dbt.depth_fathoms is None
    assert dpt.depth is None and float(dpt.offset) == 0.0
