"""The bridge's NMEA 2000 node: who it is on the bus, how it reaches the bus, and what it sends.

nmea2000's N2KDevice does the node's duties: ISO 11783-5 address claim (PGN 60928, NAME
arbitration, moving to a free address when a higher-priority NAME claims ours), answers to ISO
requests (59904) for the address claim, product and configuration information and PGN lists,
product (126996) and configuration information (126998), fast packets, once claimed, and the
heartbeat (126993). A group function (126208) that requests Water Depth is answered here
(`depth_request_reply`); every other request or command gets nmea2000's "PGN not supported".
"""

from __future__ import annotations

import asyncio
import json
import logging
from importlib.metadata import version
from pathlib import Path

import can
from nmea2000 import N2KDevice, NMEA2000Field, NMEA2000Message, PythonCanAsyncIOClient, backend
from nmea2000._canboat import EncodeError

logger = logging.getLogger(__name__)

# The NAME (ISO 11783-5, PGN 60928; codes from NMEA 2000 Appendix B.6 as canboat lists them):
# 2046 is an unallocated manufacturer code that unregistered nodes use (e.g. pdjr-modules/NOP100,
# mbouyer/canbus_solar_mppt); class 60 Navigation, function 130 Bottom Depth; industry group 4 Marine.
MANUFACTURER_CODE = 2046
DEVICE_CLASS = 60
DEVICE_FUNCTION = 130
INDUSTRY_GROUP = 4
PRODUCT_CODE = 1  # a product code is assigned at NMEA certification; this node has none
MODEL_ID = "sonarsim-can"
# PGN 126998: N2KDevice answers a request for it only when one of its strings is set.
MANUFACTURER_INFORMATION = "sonarsim: a simulated depth sounder"

WATER_DEPTH = 128267
WATER_DEPTH_PRIORITY = 3  # as in the reference's verified frame (docs/wire-formats.md §5.3)
# SIDs tie readings of one instant together; 0-252 (canboat: an unsigned field's top three values
# are reserved, 255 meaning "not available").
SID_MODULO = 253
# The PGNs whose vehicle pose the bridge takes (sonarsim_can.pose).
POSE_PGNS = (127257, 127250, 129025)


class CanTransport(PythonCanAsyncIOClient):
    """nmea2000's python-can client, made to keep serving on a noisy line.

    python-can's slcan parses a frame line with int() and bytes.fromhex(), so line noise raises
    ValueError from recv(); the base client would take that for a lost connection and open a second
    Bus on the same port. Here a bad line is dropped. The Bus opens in a thread (slcan sleeps 2 s
    after opening a serial port), a reconnect shuts the old Bus down first, and closing a port that
    has gone (an adapter unplugged) is no error.
    """

    async def _connect_impl(self):
        if self.bus is not None:
            old, self.bus = self.bus, None
            try:
                old.shutdown()
            except (can.CanError, OSError):
                pass  # its port has gone: nothing left to close
        logger.info("opening %s %s", self.interface, self.channel)
        self.bus = await asyncio.to_thread(can.Bus, interface=self.interface, channel=self.channel, **self.can_options)

    async def _receive_impl(self):
        try:
            await super()._receive_impl()
        except (ValueError, IndexError) as e:
            logger.debug("dropped a malformed line from %s: %s", self.channel, e)

    async def close(self):
        try:
            await super().close()
        except (can.CanError, OSError) as e:
            logger.warning("closing %s: %s", self.channel, e)


def _kept_unique_number(state: Path) -> int | None:
    """The unique number N2KDevice keeps in `state`. nmea2000 2026.10.3 writes it as "unique_number"
    but reads "uniqueNumber", so left to itself it draws a new one, a new NAME, at every start."""
    try:
        n = int(json.loads(state.read_text(encoding="utf-8"))["unique_number"])
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return n if 0 <= n < 1 << 21 else None  # the NAME's 21 bits


# The NAME's reserved bit 48, which real devices send as 0 and nmea2000 sets
# (docs/wire-formats.md §5).
NAME_RESERVED_BIT = 1 << 48


class _Device(N2KDevice):
    """N2KDevice, whose `address` is the address it may send from. In nmea2000 2026.10.3 that is the
    preferred address while a contest that the node won settles, and its heartbeat, sent from
    `address`, then goes out from an address the node does not hold."""

    @property
    def address(self) -> int:
        held = self._claimer.send_address
        return super().address if held is None else held


def make_device(client, *, address: int, state: Path, heartbeat: float) -> N2KDevice:
    """The node on `client`: it claims `address` first (or the address it held last, which it keeps
    with its unique number in the JSON file `state`) and sends a heartbeat every `heartbeat` s."""
    device = _Device(
        client,
        preferred_address=address,
        unique_number=_kept_unique_number(state),
        manufacturer_code=MANUFACTURER_CODE,
        device_function=DEVICE_FUNCTION,
        device_class=DEVICE_CLASS,
        industry_group=INDUSTRY_GROUP,
        arbitrary_address_capable=True,
        product_code=PRODUCT_CODE,
        model_id=MODEL_ID,
        model_version=f"sonarsim-can {version('sonarsim-can')}",
        software_version_code=version("sonarsim-can"),
        manufacturer_information=MANUFACTURER_INFORMATION,
        transmit_pgns=[WATER_DEPTH],
        receive_pgns=list(POSE_PGNS),
        heartbeat_interval=heartbeat,
        persistence_path=state,
    )
    # The NAME is fixed at construction, and the claimer arbitrates with it: both are redone.
    device._own_name &= ~NAME_RESERVED_BIT  # pylint: disable=protected-access
    device._claimer = device._new_claimer()  # pylint: disable=protected-access
    return device


# PGN 126208's codes (canboat's GROUP_FUNCTION, PGN_ERROR_CODE and TRANSMISSION_INTERVAL lookups).
GROUP_FUNCTION_REQUEST = 0
PGN_ACKNOWLEDGE = 0
PGN_TEMPORARILY_NOT_AVAILABLE = 2
INTERVAL_ACKNOWLEDGE = 0
INTERVAL_NOT_SUPPORTED = 1
# A request's transmission interval that changes nothing: none given, or "restore the default".
INTERVALS_KEPT = (None, 0xFFFFFFFF, 0xFFFFFFFE)
GROUP_FUNCTION_PRIORITY = 3


def depth_request_reply(
    request: NMEA2000Message, last_depth: NMEA2000Message | None, source: int
) -> list[NMEA2000Message] | None:
    """What the node sends for a group function (126208) from the bus: None when it is not a Request
    for Water Depth (nmea2000 then acknowledges "PGN not supported"). Otherwise, as NMEA 2000 devices
    answer a Request group function (ttlappalainen/NMEA2000, N2kGroupFunction.cpp): the last depth,
    broadcast, and, to a request addressed to this node, an Acknowledge whose PGN code is 0, or 2
    (temporarily not available) before any depth; its interval code is 1 (not supported) when the
    request asks for another transmission interval, which this node, sending each reading as it
    comes, cannot keep."""
    raw = {f.id: f.raw_value for f in request.fields}
    if request.PGN != 126208 or raw.get("functionCode") != GROUP_FUNCTION_REQUEST or raw.get("pgn") != WATER_DEPTH:
        return None
    interval = raw.get("transmissionInterval")
    replies = [] if last_depth is None else [last_depth]
    if request.destination != 255:
        pgn_code = PGN_ACKNOWLEDGE if last_depth is not None else PGN_TEMPORARILY_NOT_AVAILABLE
        interval_code = INTERVAL_ACKNOWLEDGE if interval in INTERVALS_KEPT else INTERVAL_NOT_SUPPORTED
        fields = [
            NMEA2000Field("pgn", value=WATER_DEPTH),
            NMEA2000Field("pgnErrorCode", value=pgn_code),
            NMEA2000Field("transmissionIntervalPriorityErrorCode", value=interval_code),
            NMEA2000Field("numberOfParameters", value=0),
            NMEA2000Field("parameter", value=0),
        ]
        ack = NMEA2000Message(
            PGN=126208,
            id="nmeaAcknowledgeGroupFunction",
            priority=GROUP_FUNCTION_PRIORITY,
            source=source,
            destination=request.source,
            fields=fields,
        )
        replies.append(ack)
    return replies


def sending_address(device: N2KDevice) -> int | None:
    """The address `device` may send from now, or None before it has one. (N2KDevice.address is the
    preferred address while a contest that the node won settles, in nmea2000 2026.10.3.)"""
    return device._claimer.send_address  # pylint: disable=protected-access


def water_depth(
    sid: int, depth: float | None, offset: float | None, max_range: float | None, source: int
) -> NMEA2000Message:
    """PGN 128267 Water Depth from `source` (docs/wire-formats.md §5.3): depth below the transducer
    (m), offset (m, + transducer to waterline, − transducer to keel) and the maximum range (m).
    None, or a value the field cannot hold, is sent as "data not available"."""
    values = {"sid": sid % SID_MODULO, "depth": depth, "offset": offset, "range": max_range}
    for key in ("depth", "offset", "range"):
        try:
            backend.DATABASE.encode("waterDepth", {key: values[key]})
        except EncodeError:  # out of the field's range, or NaN
            values[key] = None
    # Values only, as floats: nmea2000 2026.10.3 encodes a whole-number value that comes with an
    # equal raw_value (as its decoder reports them) as the raw wire number, e.g. a 50 m range as 500 m.
    fields = [NMEA2000Field(key, value=None if v is None else float(v)) for key, v in values.items()]
    return NMEA2000Message(
        PGN=WATER_DEPTH, id="waterDepth", priority=WATER_DEPTH_PRIORITY, source=source, destination=255, fields=fields
    )
