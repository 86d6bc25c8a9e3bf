"""The Ping360 head's hand-written message layouts, checked against brping's
machine-readable definitions (generated from ping-protocol's JSON).

LAYOUTS restates, from docs/wire-formats.md §1.2-1.3, the
layout server/src/heads/ping360/ping360_messages.cpp writes and reads. brping
(bluerobotics-ping 0.2.5) is the oracle: its definitions must agree field
by field, what it packs must be what the layout gives, and what the layout
gives must parse in brping to the same fields. Independent of the C++; the
C++ test carries the captured bytes.
"""

import struct

import pytest
from brping import PingMessage, PingParser, definitions

# id: (name, fixed-part struct format, field names; a trailing vector or
# string field takes the rest of the payload)
LAYOUTS = {
    1: ("ack", "H", ["acked_id"]),
    2: ("nack", "H", ["nacked_id", "nack_message"]),
    4: (
        "device_information",
        "BBBBBB",
        [
            "device_type",
            "device_revision",
            "firmware_version_major",
            "firmware_version_minor",
            "firmware_version_patch",
            "reserved",
        ],
    ),
    5: ("protocol_version", "BBBB", ["version_major", "version_minor", "version_patch", "reserved"]),
    6: ("general_request", "H", ["requested_id"]),
    2000: ("set_device_id", "BB", ["id", "reserved"]),
    2300: (
        "device_data",
        "BBHHHHHH",
        [
            "mode",
            "gain_setting",
            "angle",
            "transmit_duration",
            "sample_period",
            "transmit_frequency",
            "number_of_samples",
            "data_length",
            "data",
        ],
    ),
    2301: (
        "auto_device_data",
        "BBHHHHHHBBHH",
        [
            "mode",
            "gain_setting",
            "angle",
            "transmit_duration",
            "sample_period",
            "transmit_frequency",
            "start_angle",
            "stop_angle",
            "num_steps",
            "delay",
            "number_of_samples",
            "data_length",
            "data",
        ],
    ),
    2600: ("reset", "BB", ["bootloader", "reserved"]),
    2601: (
        "transducer",
        "BBHHHHHBB",
        [
            "mode",
            "gain_setting",
            "angle",
            "transmit_duration",
            "sample_period",
            "transmit_frequency",
            "number_of_samples",
            "transmit",
            "reserved",
        ],
    ),
    2602: (
        "auto_transmit",
        "BBHHHHHHBB",
        [
            "mode",
            "gain_setting",
            "transmit_duration",
            "sample_period",
            "transmit_frequency",
            "number_of_samples",
            "start_angle",
            "stop_angle",
            "num_steps",
            "delay",
        ],
    ),
    2903: ("motor_off", "", []),
}
# Fixed-part sizes as the reference tables give them.
FIXED_SIZES = {1: 2, 2: 2, 4: 6, 5: 4, 6: 2, 2000: 2, 2300: 14, 2301: 20, 2600: 2, 2601: 14, 2602: 16, 2903: 0}
TAILS = {2: "nack_message", 2300: "data", 2301: "data"}
DEFINITIONS = {**definitions.payload_dict_common, **definitions.payload_dict_ping360}


def sample_values(msg_id):
    """Distinct, in-range values for the fixed fields, and a tail."""
    name, fmt, fields = LAYOUTS[msg_id]
    fixed = [f for f in fields if f not in ("data", "nack_message")]
    tail = b"unknown message id 9" if msg_id == 2 else bytes([0, 7, 128, 255]) if msg_id in TAILS else b""
    values = {}
    for i, (field, code) in enumerate(zip(fixed, fmt)):
        values[field] = (i + 1) * (37 if code == "H" else 11) % (65536 if code == "H" else 256)
    if "data_length" in values:
        values["data_length"] = len(tail)
    return values, tail


def layout_payload(msg_id, values, tail):
    _, fmt, fields = LAYOUTS[msg_id]
    fixed = [f for f in fields if f not in TAILS.values()]
    return struct.pack("<" + fmt, *(values[f] for f in fixed)) + tail


def frame(msg_id, payload, src=1, dst=0):
    head = struct.pack("<BBHHBB", 0x42, 0x52, len(payload), msg_id, src, dst) + payload
    return head + struct.pack("<H", sum(head) & 0xFFFF)


@pytest.mark.parametrize("msg_id", sorted(LAYOUTS))
def test_definitions_agree_with_our_layout(msg_id):
    name, fmt, fields = LAYOUTS[msg_id]
    d = DEFINITIONS[msg_id]
    assert d["name"] == name
    assert d["format"] == fmt
    assert list(d["field_names"]) == fields
    assert d["payload_length"] == struct.calcsize("<" + fmt) == FIXED_SIZES[msg_id]


# brping 0.2.5 cannot make a nack from nothing (PingMessage(2) sets
# nack_message to 0, then takes its len()); only a device sends one, and the
# parse test below covers it.
@pytest.mark.parametrize("msg_id", sorted(set(LAYOUTS) - {2}))
def test_brping_packs_what_our_layout_gives(msg_id):
    values, tail = sample_values(msg_id)
    m = PingMessage(msg_id)
    for field, value in values.items():
        setattr(m, field, value)
    if msg_id in TAILS:
        setattr(m, TAILS[msg_id], tail)
    packed = bytes(m.pack_msg_data())
    assert packed == frame(msg_id, layout_payload(msg_id, values, tail), src=0)


@pytest.mark.parametrize("msg_id", sorted(LAYOUTS))
def test_brping_parses_what_our_layout_gives(msg_id):
    """The device's direction: bytes laid out as ours, read by the client."""
    values, tail = sample_values(msg_id)
    parser = PingParser()
    results = [parser.parse_byte(b) for b in b"UUU" + frame(msg_id, layout_payload(msg_id, values, tail))]
    assert results[-1] == PingParser.NEW_MESSAGE
    assert results.count(PingParser.NEW_MESSAGE) == 1
    m = parser.rx_msg
    assert (m.message_id, m.src_device_id, m.dst_device_id) == (msg_id, 1, 0)
    for field, value in values.items():
        assert getattr(m, field) == value, field
    if msg_id in TAILS:
        assert bytes(getattr(m, TAILS[msg_id])) == tail


def test_brping_reproduces_the_captured_requests():
    """The exact bytes the C++ test decodes are what brping sends."""

    def packed(msg_id, **fields):
        m = PingMessage(msg_id)
        for k, v in fields.items():
            setattr(m, k, v)
        return bytes(m.pack_msg_data()).hex(" ")

    transducer = dict(
        gain_setting=0,
        transmit_duration=32,
        sample_period=80,
        transmit_frequency=740,
        number_of_samples=200,
        reserved=0,
    )
    assert packed(6, requested_id=5) == "42 52 02 00 06 00 00 00 05 00 a1 00"
    assert packed(6, requested_id=2300) == "42 52 02 00 06 00 00 00 fc 08 a0 01"
    assert (
        packed(2601, mode=1, angle=0, transmit=0, **transducer)
        == "42 52 0e 00 29 0a 00 00 01 00 00 00 20 00 50 00 e4 02 c8 00 00 00 f4 02"
    )
    assert (
        packed(2601, mode=0, angle=360, transmit=1, **transducer)
        == "42 52 0e 00 29 0a 00 00 00 00 68 01 20 00 50 00 e4 02 c8 00 01 00 5d 03"
    )
    assert (
        packed(
            2602,
            mode=1,
            gain_setting=1,
            transmit_duration=32,
            sample_period=80,
            transmit_frequency=740,
            number_of_samples=300,
            start_angle=0,
            stop_angle=399,
            num_steps=1,
            delay=0,
        )
        == "42 52 10 00 2a 0a 00 00 01 01 20 00 50 00 e4 02 2c 01 00 00 8f 01 01 00 ee 02"
    )
    assert packed(2903) == "42 52 00 00 57 0b 00 00 f6 00"
