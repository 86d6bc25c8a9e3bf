#include "heads/oculus/oculus_messages.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include "heads/little_endian.hpp"

namespace sonarsim::heads::oculus {

namespace {

using heads::Reader;
using heads::Writer;

[[noreturn]] void layout(const std::string& what) { throw LayoutError(what); }

std::string sizes(std::size_t got, std::size_t expected) {
    return std::to_string(got) + " bytes, expected " + std::to_string(expected);
}

void expectSize(const char* name, const std::string& message, std::size_t expected) {
    if (message.size() != expected) layout(std::string(name) + ": message is " + sizes(message.size(), expected));
}

void expectAtLeast(const char* name, const std::string& message, std::size_t expected) {
    if (message.size() < expected)
        layout(std::string(name) + ": message is " + std::to_string(message.size()) + " bytes, expected at least " +
               std::to_string(expected));
}

void expectId(const char* name, const Header& h, std::uint16_t msgId) {
    if (h.msgId != msgId)
        layout(std::string(name) + ": msgId is " + std::to_string(h.msgId) + ", expected " + std::to_string(msgId));
}

// The header claims a payload; the message must hold just that.
void expectPayloadSize(const char* name, const Header& h, std::size_t messageSize) {
    if (h.payloadSize + kHeaderSize != messageSize)
        layout(std::string(name) + ": payloadSize " + std::to_string(h.payloadSize) + " + 16 is not the message's " +
               std::to_string(messageSize) + " bytes");
}

// SimpleFire's 37 bytes after the header (offsets 16–52), and in v2 the 36 after them (53–88).
void writeSettings(Writer& w, const FireSettings& s, Version v) {
    w.u8(s.masterMode).u8(s.pingRate).u8(s.networkSpeed).u8(s.gammaCorrection).u8(s.flags);
    w.f64(s.range).f64(s.gainPercent).f64(s.speedOfSound).f64(s.salinity);
    if (v == Version::V2) w.u32(s.extFlags).u32s(s.reserved);
}

FireSettings readSettings(Reader& r, Version v) {
    FireSettings s;
    s.masterMode = r.u8();
    s.pingRate = r.u8();
    s.networkSpeed = r.u8();
    s.gammaCorrection = r.u8();
    s.flags = r.u8();
    s.range = r.f64();
    s.gainPercent = r.f64();
    s.speedOfSound = r.f64();
    s.salinity = r.f64();
    if (v == Version::V2) {
        s.extFlags = r.u32();
        r.u32s(s.reserved);
    }
    return s;
}

Version versionOf(const Header& h) { return h.msgVersion == 2 ? Version::V2 : Version::V1; }

std::size_t fireSize(Version v) { return v == Version::V2 ? kFireV2Size : kFireV1Size; }

// Doubles compare bitwise: a fire repeated byte for byte is the same fire, NaNs included.
bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

bool isKnownMessage(std::uint16_t msgId) {
    for (const std::uint16_t known :
         {id::SimpleFire, id::PingResult, id::SimplePingResult, id::UserConfig, id::Logs, id::Dummy})
        if (msgId == known) return true;
    return false;
}

bool FireSettings::operator==(const FireSettings& o) const {
    return masterMode == o.masterMode && pingRate == o.pingRate && networkSpeed == o.networkSpeed &&
           gammaCorrection == o.gammaCorrection && flags == o.flags && sameBits(range, o.range) &&
           sameBits(gainPercent, o.gainPercent) && sameBits(speedOfSound, o.speedOfSound) &&
           sameBits(salinity, o.salinity) && extFlags == o.extFlags && reserved == o.reserved;
}

std::string Header::encode() const {
    return Writer()
        .u16(oculusId)
        .u16(srcDeviceId)
        .u16(dstDeviceId)
        .u16(msgId)
        .u16(msgVersion)
        .u32(payloadSize)
        .u16(spare2)
        .out;
}

Header Header::decode(const std::string& message) {
    expectAtLeast("header", message, kHeaderSize);
    Reader r{message};
    Header h;
    h.oculusId = r.u16();
    h.srcDeviceId = r.u16();
    h.dstDeviceId = r.u16();
    h.msgId = r.u16();
    h.msgVersion = r.u16();
    h.payloadSize = r.u32();
    h.spare2 = r.u16();
    return h;
}

std::string SimpleFire::encode() const {
    Header h = head;
    h.msgId = id::SimpleFire;
    h.payloadSize = std::uint32_t(fireSize(version()) - kHeaderSize);
    Writer w{h.encode()};
    writeSettings(w, settings, version());
    return w.out;
}

SimpleFire SimpleFire::decode(const std::string& message) {
    const Header h = Header::decode(message);
    const Version v = versionOf(h);
    const char* name = v == Version::V2 ? "simple_fire v2" : "simple_fire v1";
    expectId(name, h, id::SimpleFire);
    expectSize(name, message, fireSize(v));
    expectPayloadSize(name, h, message.size());
    Reader r{message, kHeaderSize};
    return SimpleFire{h, readSettings(r, v)};
}

std::string SimplePingResult::encode() const {
    const std::size_t bytes = bytesPerSample();
    const bool gains = (fire.flags & flag::SendGain) != 0;
    if (dataSize > 1)
        throw std::invalid_argument("simple_ping_result: dataSize " + std::to_string(dataSize) +
                                    " is not sent (8- or 16-bit only)");
    if (bearings.size() != nBeams)
        throw std::invalid_argument("simple_ping_result: " + std::to_string(bearings.size()) + " bearings for " +
                                    std::to_string(nBeams) + " beams");
    if (samples.size() != std::size_t(nRanges) * nBeams * bytes)
        throw std::invalid_argument("simple_ping_result: " + std::to_string(samples.size()) + " sample bytes for " +
                                    std::to_string(nRanges) + " × " + std::to_string(nBeams) + " × " +
                                    std::to_string(bytes));
    if (rowGains.size() != (gains ? nRanges : 0u))
        throw std::invalid_argument("simple_ping_result: " + std::to_string(rowGains.size()) + " row gains for " +
                                    std::to_string(nRanges) + " rows, gain flag " + (gains ? "set" : "clear"));
    const std::size_t offset = structSize() + 2 * std::size_t(nBeams);
    const std::size_t rowBytes = nBeams * bytes + (gains ? 4 : 0);
    const std::size_t total = offset + nRanges * rowBytes;
    if (total > std::numeric_limits<std::uint32_t>::max())
        throw std::invalid_argument("simple_ping_result: " + std::to_string(total) + " bytes do not fit a u32 size");

    Header h = head;
    h.msgId = id::SimplePingResult;
    // bps_oculus reads a v1 result only when msgVersion is 1 (and v2 when 2).
    h.msgVersion = version == Version::V2 ? 2 : 1;
    h.payloadSize = std::uint32_t(total - kHeaderSize);
    Writer w{h.encode()};
    w.out.reserve(total);
    writeSettings(w, fire, version);
    w.u32(pingId).u32(status).f64(frequency).f64(temperature).f64(pressure);
    if (version == Version::V2) w.f64(heading).f64(pitch).f64(roll);
    w.f64(speedOfSoundUsed);
    if (version == Version::V2)
        w.f64(pingStartTime);
    else
        w.u32(std::uint32_t(std::round(std::fmin(std::fmax(pingStartTime, 0.0), 4294967295.0))));
    w.u8(dataSize).f64(rangeResolution).u16(nRanges).u16(nBeams);
    if (version == Version::V2) w.u32s(spare);
    w.u32(std::uint32_t(offset)).u32(std::uint32_t(nRanges * rowBytes)).u32(std::uint32_t(total));
    for (const auto b : bearings) w.i16(b);
    const std::size_t sampleRow = nBeams * bytes;
    for (std::size_t row = 0; row < nRanges; ++row) {
        if (gains) w.f32(rowGains[row]);
        w.out.append(samples, row * sampleRow, sampleRow);
    }
    return w.out;
}

SimplePingResult SimplePingResult::decode(const std::string& message) {
    const Header h = Header::decode(message);
    SimplePingResult p;
    p.version = versionOf(h);
    const char* name = p.version == Version::V2 ? "simple_ping_result v2" : "simple_ping_result v1";
    expectId(name, h, id::SimplePingResult);
    expectAtLeast(name, message, p.structSize());
    expectPayloadSize(name, h, message.size());
    p.head = h;
    Reader r{message, kHeaderSize};
    p.fire = readSettings(r, p.version);
    p.pingId = r.u32();
    p.status = r.u32();
    p.frequency = r.f64();
    p.temperature = r.f64();
    p.pressure = r.f64();
    if (p.version == Version::V2) {
        p.heading = r.f64();
        p.pitch = r.f64();
        p.roll = r.f64();
    }
    p.speedOfSoundUsed = r.f64();
    p.pingStartTime = p.version == Version::V2 ? r.f64() : double(r.u32());
    p.dataSize = r.u8();
    p.rangeResolution = r.f64();
    p.nRanges = r.u16();
    p.nBeams = r.u16();
    if (p.version == Version::V2) r.u32s(p.spare);
    p.imageOffset = r.u32();
    p.imageSize = r.u32();
    p.messageSize = r.u32();

    if (p.dataSize > 3) layout(std::string(name) + ": dataSize " + std::to_string(p.dataSize) + " is not 0-3");
    const bool gains = (p.fire.flags & flag::SendGain) != 0;
    const std::size_t rowBytes = p.nBeams * p.bytesPerSample() + (gains ? 4 : 0);
    const std::size_t bearingsEnd = p.structSize() + 2 * std::size_t(p.nBeams);
    if (p.imageSize != p.nRanges * rowBytes)
        layout(std::string(name) + ": imageSize " + std::to_string(p.imageSize) +
               " is not nRanges · row = " + std::to_string(p.nRanges * rowBytes));
    if (p.imageOffset < bearingsEnd)
        layout(std::string(name) + ": imageOffset " + std::to_string(p.imageOffset) +
               " is inside the bearings, which end at " + std::to_string(bearingsEnd));
    if (p.messageSize != message.size() || std::size_t(p.imageOffset) + p.imageSize != message.size())
        layout(std::string(name) + ": message is " + std::to_string(message.size()) + " bytes, but messageSize is " +
               std::to_string(p.messageSize) + " and imageOffset + imageSize " +
               std::to_string(std::size_t(p.imageOffset) + p.imageSize));
    for (std::size_t b = 0; b < p.nBeams; ++b) p.bearings.push_back(r.i16());
    r.at = p.imageOffset;
    const std::size_t sampleRow = p.nBeams * p.bytesPerSample();
    p.samples.reserve(p.nRanges * sampleRow);
    for (std::size_t row = 0; row < p.nRanges; ++row) {
        if (gains) p.rowGains.push_back(r.f32());
        p.samples.append(message, r.at, sampleRow);
        r.at += sampleRow;
    }
    return p;
}

std::string StatusMessage::encode() const {
    Header h = head;
    h.payloadSize = std::uint32_t(kStatusSize - kHeaderSize);
    Writer w{h.encode()};
    w.u32(deviceId).u16(deviceType).u16(partNumber).u32(status).u32s(versionInfo);
    w.bytes(ipAddr).bytes(ipMask).bytes(connectedIpAddr).bytes(macAddr);
    for (const double t : temperatures) w.f64(t);
    w.f64(pressure);
    return w.out;
}

StatusMessage StatusMessage::decode(const std::string& datagram) {
    // liboculus's StatusRx takes only datagrams of exactly this size (§2.1).
    expectSize("status", datagram, kStatusSize);
    StatusMessage s;
    s.head = Header::decode(datagram);
    Reader r{datagram, kHeaderSize};
    s.deviceId = r.u32();
    s.deviceType = r.u16();
    s.partNumber = r.u16();
    s.status = r.u32();
    r.u32s(s.versionInfo);
    r.bytes(s.ipAddr);
    r.bytes(s.ipMask);
    r.bytes(s.connectedIpAddr);
    r.bytes(s.macAddr);
    for (double& t : s.temperatures) t = r.f64();
    s.pressure = r.f64();
    return s;
}

void Parser::skipByte() {
    ++counters_.junkBytes;
    ++at_;
}

std::optional<std::string> Parser::next() {
    last_.reset();
    for (;;) {
        const std::size_t avail = buffer_.size() - at_;
        const char* p = buffer_.data() + at_;
        // OculusId 0x4F53, little-endian: 0x53 then 0x4F.
        if (avail >= 1 && std::uint8_t(p[0]) != 0x53) {
            skipByte();
            continue;
        }
        if (avail >= 2 && std::uint8_t(p[1]) != 0x4F) {
            skipByte();
            continue;
        }
        if (avail < kHeaderSize) break;
        const std::uint32_t payload = Header::decode(buffer_.substr(at_, kHeaderSize)).payloadSize;
        if (payload > maxPayload_) {
            ++counters_.oversized;
            skipByte();
            continue;
        }
        const std::size_t total = kHeaderSize + payload;
        if (avail < total) break;
        last_ = at_;
        at_ += total;
        return buffer_.substr(*last_, total);
    }
    // Only a partial message (or nothing) is left: drop what was consumed.
    buffer_.erase(0, at_);
    at_ = 0;
    return std::nullopt;
}

void Parser::rejectLast() {
    if (!last_) return;
    ++counters_.rejected;
    // The message's bytes, all but its first, are hunted through again.
    counters_.junkBytes += 1;
    at_ = *last_ + 1;
    last_.reset();
}

}  // namespace sonarsim::heads::oculus
