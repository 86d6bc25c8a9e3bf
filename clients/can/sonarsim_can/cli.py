"""``sonarsim-can``: sonarsim as an NMEA 2000 node.

    sonarsim-can --interface socketcan --channel can0
    sonarsim-can --interface slcan --channel /dev/ttyACM0 --origin 43.2961,5.3699
    sonarsim-can --daemon tcp://127.0.0.1:4750 --depth-from tcp://127.0.0.1:10110 \\
                 --interface slcan --channel /dev/pts/5 --address 35 --z 5

It sends the daemon's depth sounder (an ``nmea0183`` head) as PGN 128267 and sets the daemon's
vehicle pose from PGNs 127257, 127250 and 129025. Runs until SIGINT or SIGTERM; bad arguments exit 2.
"""

from __future__ import annotations

import argparse
import asyncio
import logging
import math
import signal
import sys
from pathlib import Path

from sonarsim.client import parse_url, token_from

from sonarsim_can import depth
from sonarsim_can.bridge import Bridge, Options

PROG = "sonarsim-can"


def _daemon_url(text: str) -> str:
    try:
        parse_url(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None
    return text


def _depth_url(text: str) -> str:
    try:
        depth.parse_source(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None
    return text


def _origin(text: str) -> tuple[float, float]:
    try:
        lat, lon = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected LAT,LON in degrees") from None
    if not (abs(lat) <= 90 and abs(lon) <= 180):
        raise argparse.ArgumentTypeError(f"{text!r}: latitude within ±90°, longitude within ±180°")
    return lat, lon


def _bounded(kind, low: float, high: float, what: str):
    def parse(text: str):
        try:
            v = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r}: expected a number") from None
        if not (math.isfinite(v) and low <= v <= high):
            raise argparse.ArgumentTypeError(f"{text!r}: {what} must be within [{low}, {high}]")
        return v

    return parse


def parse_args(argv: list[str] | None = None) -> Options:
    d = Options()
    p = argparse.ArgumentParser(
        prog=PROG,
        description="sonarsim as an NMEA 2000 node: the depth sounder out "
        "as PGN 128267, the vehicle pose in from PGNs 127257, 127250 and 129025.",
    )
    p.add_argument(
        "--daemon",
        type=_daemon_url,
        default=d.daemon,
        metavar="URL",
        help=f"sonarsimd's native port (default {d.daemon})",
    )
    p.add_argument(
        "--token-file", metavar="FILE", help="the daemon's token (first line), if it has one; default $SONARSIM_TOKEN"
    )
    p.add_argument(
        "--depth-from",
        type=_depth_url,
        default=d.depth_from,
        metavar="URL",
        help=f"the daemon's nmea0183 head, tcp://HOST:PORT (default {d.depth_from})",
    )
    p.add_argument(
        "--interface", default=d.interface, help=f"python-can interface: socketcan, slcan, ... (default {d.interface})"
    )
    p.add_argument(
        "--channel",
        default=d.channel,
        help=f"CAN channel: can0, or for slcan a serial port such as /dev/ttyACM0[@BAUD] (default {d.channel})",
    )
    p.add_argument(
        "--bitrate",
        type=int,
        default=d.bitrate,
        help=f"bit/s for adapters that set it (slcan); socketcan takes it from ip link (default {d.bitrate})",
    )
    # ISO 11783-5: 254 is the null address (no address yet), 255 the global one.
    p.add_argument(
        "--address",
        type=_bounded(int, 0, 253, "an address"),
        default=d.address,
        help=f"the source address to claim first (default {d.address}); once claimed, the node "
        "claims the address it held last, as NMEA 2000 nodes do",
    )
    p.add_argument(
        "--origin",
        type=_origin,
        metavar="LAT,LON",
        help="the WGS 84 point (degrees) at world x = y = 0; without it positions (129025) are ignored",
    )
    p.add_argument(
        "--z",
        type=_bounded(float, -1e6, 1e6, "z"),
        metavar="Z",
        help="the vehicle's world z (m, up) in every pose: the PGNs carry no depth " "(default: the daemon's at start)",
    )
    p.add_argument(
        "--pose-rate",
        type=_bounded(float, 0.01, 1000, "the rate"),
        default=d.pose_rate,
        metavar="HZ",
        help=f"poses sent a second at most (default {d.pose_rate:g})",
    )
    p.add_argument(
        "--heartbeat",
        type=_bounded(float, 0.1, 65.532, "the interval"),
        default=d.heartbeat,
        metavar="S",
        help=f"s between heartbeats, PGN 126993 (default {d.heartbeat:g})",
    )
    p.add_argument(
        "--state",
        type=Path,
        default=d.state,
        metavar="FILE",
        help=f"where the node keeps its unique number and last address (default {d.state})",
    )
    p.add_argument("-v", "--verbose", action="store_true", help="log nmea2000's and python-can's details too")
    a = p.parse_args(argv)
    logging.basicConfig(format=f"{PROG}: %(message)s", level=logging.INFO, stream=sys.stderr)
    if not a.verbose:
        for name in ("nmea2000", "can"):
            logging.getLogger(name).setLevel(logging.WARNING)
    try:
        token = token_from(a.token_file)
    except ValueError as e:
        p.error(f"--token-file {e}")
    return Options(
        daemon=a.daemon,
        token=token,
        depth_from=a.depth_from,
        interface=a.interface,
        channel=a.channel,
        bitrate=a.bitrate,
        address=a.address,
        origin=a.origin,
        z=a.z,
        pose_rate=a.pose_rate,
        heartbeat=a.heartbeat,
        state=a.state,
    )


async def _serve(options: Options) -> None:
    stop = asyncio.Event()
    loop = asyncio.get_running_loop()
    for sig in (signal.SIGINT, signal.SIGTERM):
        loop.add_signal_handler(sig, stop.set)
    await Bridge(options).run(stop)


def main(argv: list[str] | None = None) -> int:
    options = parse_args(argv)
    asyncio.run(_serve(options))
    return 0
