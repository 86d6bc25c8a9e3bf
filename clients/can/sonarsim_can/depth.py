"""The depth sounder's NMEA 0183 sentences (docs/wire-formats.md §4.3) as water depth readings.

The daemon's ``nmea0183`` head sends one ``$--DBT`` and one ``$--DPT`` a ping. DPT carries all that
PGN 128267 holds (depth below the transducer, offset, maximum range), so DPT is what counts; from
a talker that sends no DPT, DBT's metres are taken.
"""

from __future__ import annotations

import asyncio
import logging
import math
import urllib.parse
from dataclasses import dataclass
from typing import AsyncIterator

import pynmea2

logger = logging.getLogger(__name__)

MAX_SENTENCE = 82  # characters, "$" to CR LF: the longest NMEA 0183 sentence
RECONNECT_DELAYS = (0.5, 1.0, 2.0, 5.0)  # s, then 5 s for as long as the source is away


@dataclass(frozen=True)
class Reading:
    """One ping's depth (m): below the transducer, transducer offset, maximum range; None: not given."""

    depth: float | None
    offset: float | None = None
    max_range: float | None = None


def _metres(value) -> float | None:
    try:
        v = float(value)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


class SentenceReader:
    """Readings from the lines of one connection."""

    def __init__(self):
        self.dpt_seen = False

    def feed(self, line: str) -> Reading | None:
        """The reading in `line`, or None for anything else (other sentences, bad checksums, noise)."""
        line = line.strip()
        if not line.startswith("$") or len(line) > MAX_SENTENCE:
            return None
        try:
            sentence = pynmea2.parse(line)
        except (pynmea2.ParseError, ValueError):  # ChecksumError and SentenceTypeError are ParseErrors
            return None
        if isinstance(sentence, pynmea2.DPT):
            self.dpt_seen = True
            return Reading(_metres(sentence.depth), _metres(sentence.offset), _metres(sentence.range))
        if isinstance(sentence, pynmea2.DBT) and not self.dpt_seen:
            return Reading(_metres(sentence.depth_meters))
        return None


def parse_source(url: str) -> tuple[str, int]:
    """(host, port) of ``tcp://HOST:PORT``; ValueError otherwise."""
    u = urllib.parse.urlsplit(url)
    try:
        port = u.port
    except ValueError:
        port = None
    if u.scheme != "tcp" or not u.hostname or port is None:
        raise ValueError(f"{url!r}: expected tcp://HOST:PORT")
    return u.hostname, port


async def readings(url: str) -> AsyncIterator[Reading]:
    """Readings from the NMEA 0183 stream at `url` (tcp://HOST:PORT), for ever: a source that is not
    there yet, or goes away, is connected to again."""
    host, port = parse_source(url)
    failures = 0
    while True:
        try:
            reader, writer = await asyncio.open_connection(host, port)
        except OSError as e:
            if failures == 0:
                logger.warning("depth source %s: %s; trying again", url, e.strerror or e)
            await asyncio.sleep(RECONNECT_DELAYS[min(failures, len(RECONNECT_DELAYS) - 1)])
            failures += 1
            continue
        logger.info("depth source %s connected", url)
        failures = 0
        sentences = SentenceReader()
        pending = b""
        try:
            while data := await reader.read(4096):
                pending += data
                *lines, pending = pending.split(b"\n")
                if len(pending) > MAX_SENTENCE:
                    pending = b""  # no line end in sight: noise
                for line in lines:
                    r = sentences.feed(line.decode("ascii", errors="replace"))
                    if r is not None:
                        yield r
        except OSError as e:
            logger.warning("depth source %s: %s", url, e.strerror or e)
        finally:
            writer.close()
        logger.warning("depth source %s closed; connecting again", url)
        await asyncio.sleep(RECONNECT_DELAYS[0])
