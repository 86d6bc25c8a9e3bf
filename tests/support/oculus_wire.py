"""The Oculus M-series wire as docs/wire-formats.md §2 gives it, read independently of the daemon's
codec: a SimpleFire to send, and a reading of a SimplePingResult. Used by the head's tests and the
reliability scenarios."""

import struct

import numpy as np

# Flags (§2.3): bit 0 range in metres, 1 16-bit, 2 send gain, 3 simple return, 6 512 beams.
METRES, BITS16, GAIN, SIMPLE, BEAMS512 = 0x01, 0x02, 0x04, 0x08, 0x40


def fire(
    version=1,
    mode=1,
    rate=0,
    flags=METRES | SIMPLE,
    rng=10.0,
    gain=50.0,
    sound_speed=1500.0,
    salinity=35.0,
    msg_id=0x15,
):
    """A SimpleFire (§2.3): v1 53 bytes (msgVersion 0, as older clients send), v2 89 bytes (liboculus's default)."""
    body = struct.pack("<5B4d", mode, rate, 0xFF, 127, flags, rng, gain, sound_speed, salinity)
    if version == 2:
        body += struct.pack("<9I", 0, *([0] * 8))
    header = struct.pack("<5HIH", 0x4F53, 0, 7892, msg_id, 2 if version == 2 else 0, len(body), 0)
    return header + body


def decode(m):
    """Our reading of a SimplePingResult at §2.4's offsets."""
    oculus_id, src, dst, msg_id, version, payload = struct.unpack_from("<5HI", m, 0)
    assert (oculus_id, msg_id) == (0x4F53, 0x23)
    assert payload + 16 == len(m)
    r = {"src": src, "dst": dst, "version": version}
    (
        r["mode"],
        r["rate"],
        r["network_speed"],
        r["gamma"],
        r["flags"],
        r["range"],
        r["gain"],
        r["sound_speed"],
        r["salinity"],
    ) = struct.unpack_from("<5B4d", m, 16)
    if version == 2:
        (
            r["ping_id"],
            r["status"],
            r["frequency"],
            r["temperature"],
            r["pressure"],
            r["heading"],
            r["pitch"],
            r["roll"],
            r["sound_speed_used"],
            r["ping_start_time"],
        ) = struct.unpack_from("<II8d", m, 89)
        r["data_size"], r["range_resolution"], r["n_ranges"], r["n_beams"] = struct.unpack_from("<BdHH", m, 161)
        r["image_offset"], r["image_size"], r["message_size"] = struct.unpack_from("<3I", m, 190)
        struct_size = 202
    else:
        (r["ping_id"], r["status"], r["frequency"], r["temperature"], r["pressure"], r["sound_speed_used"]) = (
            struct.unpack_from("<II4d", m, 53)
        )
        (r["ping_start_time"],) = struct.unpack_from("<I", m, 93)
        r["data_size"], r["range_resolution"], r["n_ranges"], r["n_beams"] = struct.unpack_from("<BdHH", m, 97)
        r["image_offset"], r["image_size"], r["message_size"] = struct.unpack_from("<3I", m, 110)
        struct_size = 122
    beams, rows, size = r["n_beams"], r["n_ranges"], r["data_size"] + 1
    r["bearings"] = np.frombuffer(m, "<i2", beams, struct_size)
    gains = bool(r["flags"] & GAIN)
    row_bytes = beams * size + 4 * gains
    # The consistency liboculus and the Oculus SDK check (§2.4).
    assert r["image_offset"] > 122
    assert r["image_size"] == rows * row_bytes
    assert r["message_size"] == r["image_offset"] + r["image_size"] == len(m)
    image = np.frombuffer(m, np.uint8, r["image_size"], r["image_offset"]).reshape(rows, row_bytes)
    r["gains"] = image[:, :4].copy().view("<f4")[:, 0] if gains else None
    r["image"] = image[:, 4 * gains :].copy().view("<u2" if size == 2 else np.uint8)
    return r
