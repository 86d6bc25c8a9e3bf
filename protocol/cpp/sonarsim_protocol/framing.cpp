#include "sonarsim_protocol/framing.hpp"

#include <cstring>

#include <boost/crc.hpp>

namespace sonarsim::protocol {

namespace {

void putU32(std::string& out, std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out[at + i] = char((v >> (8 * i)) & 0xFF);
}

std::uint32_t getU32(std::string_view in, std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t(std::uint8_t(in[at + i])) << (8 * i);
    return v;
}

std::string hexByte(std::uint8_t b) {
    static const char* digits = "0123456789abcdef";
    return std::string("0x") + digits[b >> 4] + digits[b & 15];
}

ProtocolError badMagic(char b0, char b1) {
    return ProtocolError(v1::ERROR_CODE_BAD_MAGIC,
                         "bad magic " + hexByte(b0) + " " + hexByte(b1) + " (expected 0x53 0x4e, 'SN')");
}

// Validates the 8-byte header; returns the payload length.
std::uint32_t checkHeader(std::string_view header, std::uint32_t maxPayload) {
    if (std::uint8_t(header[0]) != kMagic[0] || std::uint8_t(header[1]) != kMagic[1])
        throw badMagic(header[0], header[1]);
    if (std::uint8_t(header[2]) != kFramingVersion)
        throw ProtocolError(v1::ERROR_CODE_UNSUPPORTED_VERSION,
                            "framing version " + std::to_string(std::uint8_t(header[2])) + " (this side speaks " +
                                std::to_string(kFramingVersion) + ")");
    if (header[3] != 0)
        throw ProtocolError(v1::ERROR_CODE_BAD_MAGIC, "flags byte " + hexByte(header[3]) + " (must be 0)");
    const std::uint32_t length = getU32(header, 4);
    if (length > maxPayload)
        throw ProtocolError(v1::ERROR_CODE_FRAME_TOO_LONG, "frame length " + std::to_string(length) +
                                                               " exceeds the limit of " + std::to_string(maxPayload) +
                                                               " bytes");
    return length;
}

void checkCrc(std::string_view frame, std::uint32_t payloadLength) {
    const std::size_t body = kHeaderSize + payloadLength;
    const std::uint32_t expected = getU32(frame, body);
    const std::uint32_t actual = crc32c(frame.substr(0, body));
    if (expected != actual)
        throw ProtocolError(v1::ERROR_CODE_BAD_CRC, "CRC-32C mismatch: frame says " + std::to_string(expected) +
                                                        ", bytes give " + std::to_string(actual));
}

}  // namespace

bool ProtocolError::losesSync() const {
    switch (code_) {
        case v1::ERROR_CODE_BAD_MAGIC:
        case v1::ERROR_CODE_UNSUPPORTED_VERSION:
        case v1::ERROR_CODE_BAD_CRC:
        case v1::ERROR_CODE_FRAME_TOO_LONG:
            return true;
        default:
            return false;
    }
}

std::uint32_t crc32cPortable(std::string_view bytes) {
    boost::crc_optimal<32, 0x1EDC6F41, 0xFFFFFFFF, 0xFFFFFFFF, true, true> crc;
    crc.process_bytes(bytes.data(), bytes.size());
    return crc.checksum();
}

#if defined(__x86_64__)
namespace {
// SSE 4.2's crc32 instruction computes CRC-32C: ~8 GB/s against Boost's
// table's 0.3 GB/s, which cost 1.8 ms on each side of a 512 kB frame.
__attribute__((target("sse4.2"))) std::uint32_t crc32cSse42(std::string_view bytes) {
    const char* p = bytes.data();
    std::size_t n = bytes.size();
    std::uint64_t crc = 0xFFFFFFFFu;
    for (; n >= 8; p += 8, n -= 8) {
        std::uint64_t word;
        std::memcpy(&word, p, 8);
        crc = __builtin_ia32_crc32di(crc, word);
    }
    auto crc32 = std::uint32_t(crc);
    for (; n > 0; ++p, --n) crc32 = __builtin_ia32_crc32qi(crc32, std::uint8_t(*p));
    return ~crc32;
}
}  // namespace
#endif

std::uint32_t crc32c(std::string_view bytes) {
#if defined(__x86_64__)
    static const bool hardware = __builtin_cpu_supports("sse4.2");
    if (hardware) return crc32cSse42(bytes);
#endif
    return crc32cPortable(bytes);
}

std::string encodeFrame(const v1::Envelope& message) {
    const std::size_t length = message.ByteSizeLong();
    std::string out(kHeaderSize + length + kTrailerSize, '\0');
    out[0] = char(kMagic[0]);
    out[1] = char(kMagic[1]);
    out[2] = char(kFramingVersion);
    out[3] = 0;
    putU32(out, 4, std::uint32_t(length));
    message.SerializeWithCachedSizesToArray(reinterpret_cast<std::uint8_t*>(out.data() + kHeaderSize));
    putU32(out, kHeaderSize + length, crc32c(std::string_view(out).substr(0, kHeaderSize + length)));
    return out;
}

std::string_view checkFrame(std::string_view frame, std::uint32_t maxPayload) {
    if (frame.size() < kHeaderSize + kTrailerSize)
        throw ProtocolError(v1::ERROR_CODE_BAD_MAGIC,
                            "frame of " + std::to_string(frame.size()) + " bytes is shorter than the 12-byte minimum");
    const std::uint32_t length = checkHeader(frame.substr(0, kHeaderSize), maxPayload);
    if (frame.size() != kHeaderSize + length + kTrailerSize)
        throw ProtocolError(v1::ERROR_CODE_BAD_MAGIC, "frame of " + std::to_string(frame.size()) +
                                                          " bytes, but its header says " +
                                                          std::to_string(kHeaderSize + length + kTrailerSize));
    checkCrc(frame, length);
    return frame.substr(kHeaderSize, length);
}

v1::Envelope parseEnvelope(std::string_view payload) {
    v1::Envelope message;
    if (!message.ParseFromArray(payload.data(), int(payload.size())))
        throw ProtocolError(v1::ERROR_CODE_MALFORMED_MESSAGE,
                            "payload of " + std::to_string(payload.size()) + " bytes is not a valid Envelope");
    if (message.body_case() == v1::Envelope::BODY_NOT_SET) {
        const auto& unknown = message.GetReflection()->GetUnknownFields(message);
        if (unknown.field_count() > 0)
            throw ProtocolError(v1::ERROR_CODE_UNKNOWN_MESSAGE, "unknown message type (Envelope field " +
                                                                    std::to_string(unknown.field(0).number()) +
                                                                    ") in protocol " + std::to_string(kFramingVersion) +
                                                                    "." + std::to_string(kProtocolMinor));
        throw ProtocolError(v1::ERROR_CODE_MALFORMED_MESSAGE, "Envelope without a body");
    }
    return message;
}

std::optional<std::string> StreamDecoder::next() {
    if (buffer_.size() < kHeaderSize) {
        // Refuse a wrong start as soon as it shows, not after 8 bytes.
        for (std::size_t i = 0; i < buffer_.size() && i < 2; ++i)
            if (std::uint8_t(buffer_[i]) != kMagic[i]) throw badMagic(buffer_[0], i > 0 ? buffer_[1] : 0);
        return std::nullopt;
    }
    const std::uint32_t length = checkHeader(std::string_view(buffer_).substr(0, kHeaderSize), maxPayload_);
    const std::size_t total = kHeaderSize + length + kTrailerSize;
    if (buffer_.size() < total) return std::nullopt;
    checkCrc(buffer_, length);
    std::string payload = buffer_.substr(kHeaderSize, length);
    buffer_.erase(0, total);
    return payload;
}

std::string cobsEncode(std::string_view in) {
    std::string out;
    out.reserve(in.size() + in.size() / 254 + 2);
    std::size_t codeAt = 0;
    out.push_back('\0');
    std::uint8_t code = 1;
    for (std::size_t i = 0; i < in.size(); ++i) {
        const char c = in[i];
        if (c == '\0') {
            out[codeAt] = char(code);
            codeAt = out.size();
            out.push_back('\0');
            code = 1;
            continue;
        }
        out.push_back(c);
        // A full block at the very end needs no empty block after it.
        if (++code == 0xFF && i + 1 < in.size()) {
            out[codeAt] = char(code);
            codeAt = out.size();
            out.push_back('\0');
            code = 1;
        }
    }
    out[codeAt] = char(code);
    return out;
}

std::string cobsDecode(std::string_view in) {
    std::string out;
    out.reserve(in.size());
    std::size_t i = 0;
    while (i < in.size()) {
        const std::uint8_t code = std::uint8_t(in[i]);
        if (code == 0) throw ProtocolError(v1::ERROR_CODE_BAD_MAGIC, "COBS: zero byte inside a frame");
        if (i + code > in.size())
            throw ProtocolError(v1::ERROR_CODE_BAD_MAGIC,
                                "COBS: code byte " + std::to_string(code) + " runs past the end of the frame");
        for (std::size_t k = 1; k < code; ++k) {
            if (in[i + k] == '\0') throw ProtocolError(v1::ERROR_CODE_BAD_MAGIC, "COBS: zero byte inside a frame");
            out.push_back(in[i + k]);
        }
        i += code;
        if (code != 0xFF && i < in.size()) out.push_back('\0');
    }
    return out;
}

std::string encodeSerialFrame(const v1::Envelope& message) {
    std::string out = cobsEncode(encodeFrame(message));
    out.push_back('\0');
    return out;
}

std::optional<std::string> SerialDecoder::next() {
    const std::size_t end = buffer_.find('\0');
    // COBS adds at most one byte in 254.
    const std::size_t limit = kHeaderSize + maxPayload_ + kTrailerSize;
    const std::size_t encodedLimit = limit + limit / 254 + 2;
    if (end == std::string::npos) {
        if (buffer_.size() > encodedLimit) {
            buffer_.clear();
            skipping_ = true;
            throw ProtocolError(v1::ERROR_CODE_FRAME_TOO_LONG,
                                "no frame delimiter within " + std::to_string(encodedLimit) + " bytes");
        }
        return std::nullopt;
    }
    const std::string encoded = buffer_.substr(0, end);
    buffer_.erase(0, end + 1);
    if (skipping_) {
        skipping_ = false;
        return next();
    }
    if (encoded.empty()) return next();  // idle delimiters are allowed
    const std::string frame = cobsDecode(encoded);
    return std::string(checkFrame(frame, maxPayload_));
}

}  // namespace sonarsim::protocol
