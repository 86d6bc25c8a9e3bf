"""The Ping heads' message table, server/src/heads/ping/messages.json, checked against brping's
machine-readable definitions (generated from ping-protocol's JSON).

The C++ codecs are checked against the same table by server/src/heads/ping/ping_table_test.cpp. brping
(bluerobotics-ping 0.2.5) is the oracle here: its definitions must agree with the table field by
field, what it packs must be what the table lays out, and what the table lays out must parse in
brping to the same fields. The C++ test carries the captured bytes.
"""

import json
import struct
from pathlib import Path

import pytest
from brping import PingMessage, PingParser, definitions

TABLE = json.loads((Path(__file__).resolve().parent / "messages.json").read_text())
STRUCT = {"u8": "B", "u16": "H", "u32": "I"}


def layout(message):
    """(name, fixed-part struct format, field names) as brping states them: a vector is its length
    (a field of its own, name_length) then its items, which take the rest of the payload, as a
    string does."""
    fmt, names = "", []
    for f in message["payload"]:
        if f["type"] == "vector":
            fmt += STRUCT[f["sizetype"]]
            names.append(f"{f['name']}_length")
        elif f["type"] != "string":
            fmt += STRUCT[f["type"]]
        names.append(f["name"])
    return message["name"], fmt, names


MESSAGES = [m for device in TABLE["messages"].values() for m in device]
LAYOUTS = {m["id"]: layout(m) for m in MESSAGES}
TAILS = {m["id"]: f["name"] for m in MESSAGES for f in m["payload"] if f["type"] in ("vector", "string")}
LENGTHS = {f"{name}_length" for name in TAILS.values()}
# Each message as a brping device of its kind reads it: the common messages and the device's own
# (brping's payload_dict_all gives some Ping1D ids to other devices' messages).
DEVICE = {m["id"]: device for device, messages in TABLE["messages"].items() for m in messages}
DEFINITIONS = {
    i: {**definitions.payload_dict_common, **getattr(definitions, f"payload_dict_{device}")}
    for i, device in DEVICE.items()
}


def test_the_table_names_each_id_once():
    assert len(LAYOUTS) == len(MESSAGES)


def sample_values(msg_id):
    """Distinct, in-range values for the fixed fields, and a tail."""
    name, fmt, fields = LAYOUTS[msg_id]
    fixed = [f for f in fields if f not in TAILS.values()]
    tail = b"unknown message id 9" if msg_id == 2 else bytes([0, 7, 128, 255]) if msg_id in TAILS else b""
    values = {}
    for i, (field, code) in enumerate(zip(fixed, fmt)):
        values[field] = (i + 1) * {"B": 11, "H": 37, "I": 100003}[code] % (1 << 8 * struct.calcsize(code))
        if field in LENGTHS:
            values[field] = len(tail)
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
    d = DEFINITIONS[msg_id][msg_id]
    assert d["name"] == name
    assert d["format"] == fmt
    assert list(d["field_names"]) == fields
    assert d["payload_length"] == struct.calcsize("<" + fmt)


# brping 0.2.5 cannot make a nack from nothing (PingMessage(2) sets
# nack_message to 0, then takes its len()); only a device sends one, and the
# parse test below covers it.
@pytest.mark.parametrize("msg_id", sorted(set(LAYOUTS) - {2}))
def test_brping_packs_what_our_layout_gives(msg_id):
    values, tail = sample_values(msg_id)
    m = PingMessage(msg_id, payload_dict=DEFINITIONS[msg_id])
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
    parser = PingParser(payload_dict=DEFINITIONS[msg_id])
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
