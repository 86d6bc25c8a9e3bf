"""The virtual CAN bus (sonarsim-slcan-bus): ptys that act as Lawicel/SLCAN adapters on one bus.

Hosts are python-can 4.6.1's slcan interface, unchanged, and bare pyserial ports for the lines a
host never sends. Expected answers are the Lawicel CANUSB manual's: CR for OK, BELL (0x07) for an
error, z/Z CR for a frame sent, and frames as t/T/r/R lines.
"""

import subprocess
import sys
import threading
import time

import can
import pytest
import serial
from stdout_lines import wait_for_line


@pytest.fixture
def ports(tmp_path):
    links = [tmp_path / f"can{i}" for i in range(3)]
    proc = subprocess.Popen(
        [sys.executable, "-m", "sonarsim_can.slcan_bus", *(a for link in links for a in ("--link", link))],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        log = tmp_path / "bus.log"
        wait_for_line(proc, "slcan bus ready", 10, copy_to=log)
        lines = log.read_text().splitlines()
        assert [line.split(": ")[0] for line in lines[:3]] == ["port 0", "port 1", "port 2"]
        assert all(f"({link})" in line and "/dev/pts/" in line for link, line in zip(links, lines))
        yield links
    finally:
        proc.terminate()
        code = proc.wait(10)
    assert code == 0
    assert not any(link.exists() for link in links)  # its links go with it


def host(link):
    return can.Bus(interface="slcan", channel=str(link), bitrate=250000, sleep_after_open=0)


def receive_all(bus, expected, grace=0.3, patience=10.0):
    """What `bus` receives: until `expected` frames came (at most `patience` s, a loaded machine's
    margin), then `grace` s more, for any that should not have come."""
    got, deadline = [], time.monotonic() + patience
    while len(got) < expected and time.monotonic() < deadline:
        m = bus.recv(0.05)
        if m is not None:
            got.append(m)
    end = time.monotonic() + grace
    while time.monotonic() < end:
        m = bus.recv(0.05)
        if m is not None:
            got.append(m)
    return got


def raw(link):
    return serial.Serial(str(link), timeout=0.3)


def ask(port, line):
    """Send one command line; the adapter's answer (up to its CR or BELL)."""
    port.reset_input_buffer()
    port.write(line)
    answer = b""
    while not answer.endswith((b"\r", b"\a")):
        byte = port.read(1)
        if not byte:
            break
        answer += byte
    return answer


def test_every_frame_reaches_every_other_host_and_not_its_sender(ports):
    a, b, c = (host(link) for link in ports)
    try:
        time.sleep(0.1)
        sent = [
            can.Message(arbitration_id=0x0DF50B23, data=bytes.fromhex("0077010000F4010A")),
            can.Message(arbitration_id=0x123, is_extended_id=False, data=b"\x01\x02"),
            can.Message(arbitration_id=0x1FFFFFFF, data=b""),
            can.Message(arbitration_id=0x18EEFF23, is_remote_frame=True, dlc=8),
        ]
        for m in sent:
            a.send(m)
        for receiver in (b, c):
            got = receive_all(receiver, len(sent))
            assert [(m.arbitration_id, m.is_extended_id, m.is_remote_frame, m.dlc, bytes(m.data)) for m in got] == [
                (m.arbitration_id, m.is_extended_id, m.is_remote_frame, m.dlc, bytes(m.data)) for m in sent
            ]
        assert receive_all(a, 0) == []
    finally:
        for bus in (a, b, c):
            bus.shutdown()


def test_the_adapter_answers_as_a_lawicel_one(ports):
    p = raw(ports[0])
    assert ask(p, b"C\r") == b"\a"  # not open
    assert ask(p, b"S5\r") == b"\r"
    assert ask(p, b"S9\r") == b"\a"  # the manual's S0-S8
    assert ask(p, b"s031C\r") == b"\r"
    assert ask(p, b"V\r") == b"V1010\r"
    assert ask(p, b"N\r").startswith(b"N") and len(ask(p, b"N\r")) == 6
    assert ask(p, b"T0DF50B2380077010000F4010A\r") == b"\a"  # a frame on a closed channel
    assert ask(p, b"O\r") == b"\r"
    assert ask(p, b"O\r") == b"\a"  # already open
    assert ask(p, b"S5\r") == b"\a"  # only while closed
    assert ask(p, b"F\r") == b"F00\r"
    assert ask(p, b"T0DF50B2380077010000F4010A\r") == b"Z\r"
    assert ask(p, b"t1230\r") == b"z\r"
    assert ask(p, b"C\r") == b"\r"
    assert ask(p, b"L\r") == b"\r"
    assert ask(p, b"T0DF50B2380077010000F4010A\r") == b"\a"  # listen only
    assert ask(p, b"X\r") == b"\a"
    p.close()


@pytest.mark.parametrize(
    "line",
    [
        b"T0DF50B2380077010000F401\r",  # DLC 8, 7 bytes
        b"T0DF50B2380077010000F4010A00\r",  # DLC 8, 9 bytes
        b"T2DF50B2380077010000F4010A\r",  # id over 29 bits
        b"t8001\r",  # id over 11 bits
        b"T0DF50B2390077010000F4010A\r",  # DLC 9
        b"T0DF50B2G80077010000F4010A\r",  # not hex
        b"r1230AA\r",  # a remote frame with data
        b"\xff\xfe\r",
        b"T" + b"0" * 100 + b"\r",  # over any frame's length
    ],
)
def test_a_malformed_line_gets_bell_and_goes_nowhere(ports, line):
    sender, receiver = raw(ports[0]), host(ports[1])
    try:
        for command in (b"S5\r", b"O\r"):
            assert ask(sender, command) == b"\r"
        time.sleep(0.05)
        assert ask(sender, line) == b"\a"
        assert ask(sender, b"T0DF50B2380077010000F4010A\r") == b"Z\r"  # the next good line is fine
        got = receive_all(receiver, 1)
        assert [m.arbitration_id for m in got] == [0x0DF50B23]
    finally:
        sender.close()
        receiver.shutdown()


def test_a_host_that_closes_its_port_leaves_the_bus_until_it_opens_again(ports):
    a, b = host(ports[0]), host(ports[1])
    try:
        time.sleep(0.1)
        b.shutdown()  # python-can sends C, then closes the pty
        a.send(can.Message(arbitration_id=0x100, data=b"\x01"))  # no one to hear it
        time.sleep(0.1)
        b = host(ports[1])
        time.sleep(1.0)  # the bus sees the port open again
        a.send(can.Message(arbitration_id=0x101, data=b"\x02"))
        assert [m.arbitration_id for m in receive_all(b, 1)] == [0x101]
    finally:
        a.shutdown()
        b.shutdown()


def test_a_host_that_stops_reading_holds_up_no_one(ports):
    a, b = host(ports[0]), host(ports[1])
    stalled = raw(ports[2])  # on the bus, never read: its pty and its queue in the bus fill up
    assert ask(stalled, b"O\r") == b"\r"
    count, got = 1500, []

    def read():
        deadline = time.monotonic() + 20
        while len(got) < count and time.monotonic() < deadline:
            m = b.recv(0.1)
            if m is not None:
                got.append(m)

    reader = threading.Thread(target=read)
    try:
        time.sleep(0.1)
        reader.start()
        frame = can.Message(arbitration_id=0x0DF50B23, data=bytes(8))
        for _ in range(count):  # 40 kB of frame lines, at a quarter of a 250 kbit/s bus's frame rate
            a.send(frame)
            time.sleep(0.002)
        reader.join()
        assert len(got) == count
        # The stalled host lost what its pty and queue could not hold.
        stalled.timeout = 0.5
        assert 0 < stalled.read(count * 27).count(b"T0DF50B23") < count
    finally:
        stalled.close()
        a.shutdown()
        b.shutdown()
