"""A virtual CAN bus for machines without kernel CAN: N pseudo-terminals, each a Lawicel/SLCAN adapter.

    sonarsim-slcan-bus --link /tmp/can0 --link /tmp/can1      # or: python -m sonarsim_can.slcan_bus

Each pty answers the Lawicel CANUSB ASCII commands that hosts such as python-can's ``slcan``
interface send (``C``, ``Sn``, ``O``, ``L``, ``V``, ...), and every frame that one port transmits
(``t``/``T``/``r``/``R`` lines) is received by every other open port, never by its sender, as on a
real bus. Malformed lines are refused with BELL and go nowhere. Bit rates are accepted, not modelled.
"""

from __future__ import annotations

import argparse
import errno
import os
import selectors
import signal
import sys
import time
import tty
from dataclasses import dataclass, field

# Lawicel CANUSB manual (canusb.com): every command ends in CR; OK is CR, an error BELL.
OK = b"\r"
ERROR = b"\a"
# A frame line is at most T + 8 id digits + DLC + 16 data digits = 26 characters.
MAX_LINE = 32
# What a port may have queued for its host before further frames are lost (an RX overrun):
# about 600 frame lines, beyond what the pty itself holds.
MAX_QUEUED = 1 << 14
# How often a port with no host (its pty not open: reads give EIO) is looked at again, s: the
# delay before a host that opens it is heard.
REATTACH_INTERVAL = 0.01


def parse_frame(line: str) -> bool:
    """Whether `line` (without its CR) is a well-formed Lawicel frame: t/r iii L, T/R iiiiiiii L,
    then 2·L data hex digits for t/T (none for r/R), with ids within 11 or 29 bits and L within 0-8."""
    if not line or line[0] not in "tTrR":
        return False
    width = 3 if line[0] in "tr" else 8
    head = line[1 : 2 + width]
    if len(head) != width + 1 or not all(c in "0123456789abcdefABCDEF" for c in head[:width]):
        return False
    if int(head[:width], 16) >= (1 << (11 if width == 3 else 29)) or head[width] not in "012345678":
        return False
    data = line[2 + width :]
    expected = 0 if line[0] in "rR" else 2 * int(head[width])
    return len(data) == expected and all(c in "0123456789abcdefABCDEF" for c in data)


@dataclass
class Port:
    """One pty of the bus: the adapter a host sees, and its Lawicel state."""

    master: int
    path: str  # the slave, /dev/pts/N
    link: str | None = None
    inbox: bytearray = field(default_factory=bytearray)
    outbox: bytearray = field(default_factory=bytearray)
    overlong: bool = False  # dropping a line that grew past MAX_LINE, up to its CR
    open: bool = False  # O or L given: on the bus
    listen_only: bool = False
    attached: bool = True  # False while no host holds the pty (reads give EIO)

    def reset(self) -> None:
        """The host went away: what a power-cycled adapter would be."""
        self.inbox.clear()
        self.outbox.clear()
        self.overlong = False
        self.open = self.listen_only = False


class SlcanBus:
    """The bus: owns the ptys, answers each as an adapter and forwards frames between them."""

    def __init__(self, ports: int = 2, links: list[str] | None = None):
        links = list(links or [])
        self.ports: list[Port] = []
        for i in range(max(ports, len(links))):
            master, slave = os.openpty()
            tty.setraw(slave)  # no echo, no line discipline: the adapter's line is 8-bit clean
            path = os.ttyname(slave)
            os.close(slave)  # hosts open it by path; the master alone keeps the pty
            os.set_blocking(master, False)
            port = Port(master, path, links[i] if i < len(links) else None)
            if port.link:
                if os.path.islink(port.link):
                    os.unlink(port.link)
                os.symlink(path, port.link)
            self.ports.append(port)
        self.selector = selectors.DefaultSelector()
        for port in self.ports:
            self.selector.register(port.master, selectors.EVENT_READ, port)
        self._detached_since: dict[int, float] = {}

    def close(self) -> None:
        for port in self.ports:
            if port.link and os.path.islink(port.link) and os.readlink(port.link) == port.path:
                os.unlink(port.link)
            os.close(port.master)
        self.selector.close()

    # ---- the adapter ----

    def command(self, port: Port, line: str) -> bytes:
        """Carry out one command line from `port`'s host; returns the adapter's answer."""
        c = line[:1]
        if c in ("t", "T", "r", "R"):
            if not port.open or port.listen_only or not parse_frame(line):
                return ERROR
            self.broadcast(port, line.encode() + OK)
            # With auto poll on (the default) a transmit is acknowledged with z (11 bit) or Z (29 bit).
            return (b"z" if c in "tr" else b"Z") + OK
        if line == "":
            return OK
        if c == "S" and len(line) == 2 and line[1] in "012345678":
            return ERROR if port.open else OK
        if c == "s" and len(line) == 5 and all(ch in "0123456789abcdefABCDEF" for ch in line[1:]):
            return ERROR if port.open else OK
        if line in ("O", "L"):
            if port.open:
                return ERROR
            port.open, port.listen_only = True, line == "L"
            return OK
        if line == "C":
            if not port.open:
                return ERROR
            port.open = port.listen_only = False
            return OK
        if c in ("M", "m") and len(line) == 9 and all(ch in "0123456789abcdefABCDEF" for ch in line[1:]):
            return ERROR if port.open else OK  # acceptance filters: accepted, every frame still passes
        if line == "V":
            return b"V1010" + OK  # hardware 1.0, firmware 1.0
        if line == "N":
            return b"N" + f"SS{self.ports.index(port):02d}".encode() + OK
        if line == "F":
            return b"F00" + OK  # no error flags: a virtual bus has no errors
        if line == "Z0":
            return OK  # time stamps off, as they are
        return ERROR

    def broadcast(self, sender: Port, frame: bytes) -> None:
        for port in self.ports:
            if port is not sender and port.open and port.attached:
                self.send(port, frame)

    def send(self, port: Port, data: bytes) -> None:
        if not port.attached:
            return
        if len(port.outbox) + len(data) > MAX_QUEUED:
            return  # its host is not reading: lost, as in an adapter's full receive FIFO
        port.outbox += data
        self.flush(port)

    def flush(self, port: Port) -> None:
        try:
            while port.outbox:
                n = os.write(port.master, port.outbox)
                del port.outbox[:n]
        except BlockingIOError:
            pass
        except OSError:
            self.detach(port)
            return
        self.selector.modify(port.master, selectors.EVENT_READ | (selectors.EVENT_WRITE if port.outbox else 0), port)

    def receive(self, port: Port, data: bytes) -> None:
        for byte in data:
            if not port.attached:
                return  # an answer found its host gone: the rest is for no one
            if byte == 0x0D:
                if not port.overlong:
                    line = bytes(port.inbox).lstrip(b"\n")
                    try:
                        answer = self.command(port, line.decode("ascii"))
                    except UnicodeDecodeError:
                        answer = ERROR
                    self.send(port, answer)
                else:
                    self.send(port, ERROR)
                port.inbox.clear()
                port.overlong = False
            elif not port.overlong:
                port.inbox.append(byte)
                if len(port.inbox) > MAX_LINE:
                    port.inbox.clear()
                    port.overlong = True

    # ---- the ptys ----

    def detach(self, port: Port) -> None:
        """No host holds `port`'s pty (its reads give EIO): forget its state until one opens it."""
        port.reset()
        port.attached = False
        self.selector.unregister(port.master)
        self._detached_since[port.master] = time.monotonic()

    def _reattach_due(self) -> None:
        now = time.monotonic()
        for port in self.ports:
            if not port.attached and now - self._detached_since[port.master] >= REATTACH_INTERVAL:
                del self._detached_since[port.master]
                port.attached = True
                self.selector.register(port.master, selectors.EVENT_READ, port)

    def poll(self, timeout: float) -> None:
        """Serve the ports for at most `timeout` s."""
        if self._detached_since:
            timeout = min(timeout, REATTACH_INTERVAL)
        for key, events in self.selector.select(timeout):
            port: Port = key.data
            if not port.attached:
                continue
            if events & selectors.EVENT_READ:
                try:
                    data = os.read(port.master, 4096)
                except BlockingIOError:
                    data = None
                except OSError as e:
                    if e.errno != errno.EIO:
                        raise
                    self.detach(port)
                    continue
                if data:
                    self.receive(port, data)
            if port.attached and events & selectors.EVENT_WRITE:
                self.flush(port)
        self._reattach_due()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="sonarsim-slcan-bus",
        description="A virtual CAN bus on pseudo-terminals, each a Lawicel/SLCAN adapter (python-can "
        "interface 'slcan'). Every frame one port sends, the others receive.",
    )
    parser.add_argument("--ports", type=int, default=2, help="how many ptys (default 2, or as many as --link)")
    parser.add_argument(
        "--link",
        action="append",
        default=[],
        metavar="PATH",
        help="a symlink to make to the next port's pty (repeatable)",
    )
    args = parser.parse_args(argv)
    if args.ports < 1:
        parser.error("--ports: at least 1")
    bus = SlcanBus(args.ports, args.link)
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(True))
    signal.signal(signal.SIGINT, lambda *_: stop.append(True))
    for i, port in enumerate(bus.ports):
        print(f"port {i}: {port.path}" + (f" ({port.link})" if port.link else ""), flush=True)
    print("slcan bus ready", flush=True)
    try:
        while not stop:
            bus.poll(0.5)
    finally:
        bus.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
