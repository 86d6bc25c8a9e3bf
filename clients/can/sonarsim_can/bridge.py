"""The bridge: the daemon's depth sounder out on the NMEA 2000 bus, the bus's vehicle pose in to the daemon.

Three tasks share one asyncio loop: the node (nmea2000's N2KDevice on python-can), the depth source
(the daemon's ``nmea0183`` head over TCP; each DPT becomes a PGN 128267), and the pose sender (every
change that 127257, 127250 or 129025 brings, at most `pose_rate` times a second, to the daemon's
native port). Each keeps going when its peer is away: the CAN port, the depth source and the
daemon are connected again when they come back, and bad input is dropped.
"""

from __future__ import annotations

import asyncio
import logging
import math
import time
from dataclasses import dataclass
from pathlib import Path

import can
from nmea2000 import NMEA2000Message

from sonarsim_can import depth, node
from sonarsim_can.daemon_link import DaemonError, DaemonLink
from sonarsim_can.pose import VehiclePose, ned_attitude

logger = logging.getLogger("sonarsim_can")

RETRY_DELAY = 1.0  # s between tries to reach the daemon
# Every PGN the bridge takes is a single frame of 8 bytes (canboat; unused bytes are 0xFF):
# a shorter frame is truncated.
SINGLE_FRAME_BYTES = 8


@dataclass
class Options:
    daemon: str = "tcp://127.0.0.1:4750"
    token: str | None = None  # the daemon's (sonarsim.client.token_from)
    depth_from: str = "tcp://127.0.0.1:10110"
    interface: str = "socketcan"
    channel: str = "can0"
    bitrate: int = 250000  # NMEA 2000's
    address: int = 35
    origin: tuple[float, float] | None = None  # (lat, lon) degrees at world x = y = 0
    z: float | None = None  # m, the vehicle's world z; None: the daemon's at start
    pose_rate: float = 10.0  # Hz, at most
    heartbeat: float = 60.0  # s, NMEA 2000's interval
    state: Path = Path.home() / ".nmea2000" / "sonarsim-can.json"


class Bridge:
    """One node on one CAN channel, one depth source and one daemon, for as long as `run` runs."""

    def __init__(self, options: Options):
        self.options = options
        self.link = DaemonLink(options.daemon, options.token)
        self.pose: VehiclePose | None = None  # None until the daemon's is known
        self._pose_changed = asyncio.Event()
        self.device = None
        self._last_depth: NMEA2000Message | None = None  # the last Water Depth sent, for a request

    async def run(self, stop: asyncio.Event) -> None:
        o = self.options
        transport = node.CanTransport(o.interface, o.channel, bitrate=o.bitrate)
        self.device = node.make_device(transport, address=o.address, state=o.state, heartbeat=o.heartbeat)
        self.device.set_receive_callback(self._on_message)
        self.device.set_group_function_handler(self._on_group_function)
        tasks = [asyncio.create_task(t) for t in (self._depth_loop(), self._pose_loop(), self._report_address())]
        tasks.append(asyncio.create_task(self.device.start()))  # retries until the port opens
        try:
            await stop.wait()
        finally:
            for t in tasks:
                t.cancel()
            await asyncio.gather(*tasks, return_exceptions=True)
            await self.device.close()
            await asyncio.to_thread(self.link.close)

    # ---- bus → daemon ----

    async def _on_message(self, message: NMEA2000Message) -> None:
        if message.PGN not in node.POSE_PGNS or self.pose is None:
            return
        raw = message.raw_can_data
        if not isinstance(raw, (bytes, bytearray)) or len(raw) < SINGLE_FRAME_BYTES:
            return
        fields = {f.id: f.value for f in message.fields}
        if self.pose.update(message.PGN, fields, self.options.origin):
            self._pose_changed.set()

    async def _start_pose(self) -> VehiclePose:
        """The pose to start from: the daemon's now, so that the bus changes only what it tells."""
        warned = False
        while True:
            try:
                position, rpy = await asyncio.to_thread(self.link.vehicle_pose)
                break
            except OSError as e:
                if not warned:
                    logger.warning("daemon %s: %s; trying again", self.options.daemon, e.strerror or e)
                    warned = True
                await asyncio.sleep(RETRY_DELAY)
            except DaemonError as e:  # it answers, but renders no ping
                logger.warning("the daemon's vehicle pose is unknown (%s); starting from the world's origin", e)
                position, rpy = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
                break
        heading, pitch, roll = ned_attitude(rpy)
        z = position[2] if self.options.z is None else self.options.z
        return VehiclePose(position[0], position[1], z, heading, pitch, roll)

    async def _pose_loop(self) -> None:
        self.pose = await self._start_pose()
        logger.info(
            "vehicle at (%.2f, %.2f, %.2f) m, heading %.1f°", *self.pose.position(), math.degrees(self.pose.heading)
        )
        if self.options.z is not None:
            self._pose_changed.set()  # the vehicle goes to its z now, not at the bus's first change
        away = False
        while True:
            await self._pose_changed.wait()
            self._pose_changed.clear()
            try:
                await asyncio.to_thread(self.link.set_pose, self.pose.position(), self.pose.rpy(), time.time())
            except DaemonError as e:
                if not away:
                    logger.warning("daemon %s: %s; the pose waits for it", self.options.daemon, e)
                    away = True
                self._pose_changed.set()
                await asyncio.sleep(RETRY_DELAY)
                continue
            if away:
                logger.info("daemon %s is back", self.options.daemon)
                away = False
            await asyncio.sleep(1.0 / self.options.pose_rate)

    async def _on_group_function(self, message: NMEA2000Message) -> bool:
        source = node.sending_address(self.device)
        replies = None if source is None else node.depth_request_reply(message, self._last_depth, source)
        if replies is None:
            return False
        for reply in replies:
            reply.source = source
            await self.device.send(reply)
        return True

    # ---- depth source → bus ----

    async def _depth_loop(self) -> None:
        sid = 0
        async for r in depth.readings(self.options.depth_from):
            source = node.sending_address(self.device)
            if source is None:
                continue  # no address yet: a node sends nothing but its claim
            message = node.water_depth(sid, r.depth, r.offset, r.max_range, source)
            self._last_depth = message
            try:
                await self.device.send(message)
            except (can.CanError, OSError, RuntimeError) as e:  # the transport reconnects by itself
                logger.warning("water depth not sent: %s", e)
            sid += 1

    async def _report_address(self) -> None:
        """A line each time the node's claimed address changes (contention can move it)."""
        reported = None
        while True:
            now = node.sending_address(self.device)
            if now != reported and now is not None:
                logger.info("node at address %d on %s %s", now, self.options.interface, self.options.channel)
            reported = now
            await asyncio.sleep(0.1)
