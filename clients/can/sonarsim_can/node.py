"""The bridge's NMEA 2000 node: who it is on the bus, how it reaches the bus, and what it sends.

nmea2000's N2KDevice does the node's duties: ISO 11783-5 address claim (PGN 60928, NAME
arbitration, moving to a free address when a higher-priority NAME claims ours), answers to ISO
requests (59904) for the address claim, product information and PGN lists, product information
(126996, a fast packet) once claimed, and the heartbeat (126993).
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


def make_device(client, *, address: int, state: Path, heartbeat: float) -> N2KDevice:
    """The node on `client`: it claims `address` first (or the address it held last, which it keeps
    with its unique number in the JSON file `state`) and sends a heartbeat every `heartbeat` s."""
    device = N2KDevice(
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
        transmit_pgns=[WATER_DEPTH],
        receive_pgns=list(POSE_PGNS),
        heartbeat_interval=heartbeat,
        persistence_path=state,
    )
    # The NAME is fixed at construction, and the claimer arbitrates with it: both are redone.
    device._own_name &= ~NAME_RESERVED_BIT  # pylint: disable=protected-access
    device._claimer = device._new_claimer()  # pylint: disable=protected-access
    return device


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
