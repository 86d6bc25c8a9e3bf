#include "io/endpoint.hpp"

#include <stdexcept>

#include <asio/ip/address.hpp>

namespace sonarsim::io {

namespace {

unsigned parseNumber(const std::string& url, const std::string& text, const std::string& what, unsigned long max) {
    std::size_t used = 0;
    unsigned long v = 0;
    try {
        v = std::stoul(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (text.empty() || used != text.size() || v > max || text[0] == '-')
        throw std::invalid_argument("'" + url + "': " + what + " '" + text + "' is not a number within [0, " +
                                    std::to_string(max) + "]");
    return unsigned(v);
}

}  // namespace

Endpoint parseEndpoint(const std::string& url) {
    Endpoint e;
    const auto scheme = url.find("://");
    if (scheme == std::string::npos)
        throw std::invalid_argument("'" + url +
                                    "': expected tcp://HOST:PORT, serial:///dev/ttyX?baud=N or pty:///PATH");
    const std::string kind = url.substr(0, scheme), rest = url.substr(scheme + 3);
    if (kind == "tcp" || kind == "udp") {
        e.kind = kind == "tcp" ? Endpoint::Kind::Tcp : Endpoint::Kind::Udp;
        std::string host, port;
        if (!rest.empty() && rest[0] == '[') {
            const auto close = rest.find("]:");
            if (close == std::string::npos)
                throw std::invalid_argument("'" + url + "': expected " + kind + "://[IPV6]:PORT");
            host = rest.substr(1, close - 1);
            port = rest.substr(close + 2);
        } else {
            const auto colon = rest.rfind(':');
            if (colon == std::string::npos)
                throw std::invalid_argument("'" + url + "': no port (" + kind + "://HOST:PORT)");
            host = rest.substr(0, colon);
            port = rest.substr(colon + 1);
        }
        if (host == "localhost") host = "127.0.0.1";
        std::error_code ec;
        asio::ip::make_address(host, ec);
        if (ec) throw std::invalid_argument("'" + url + "': '" + host + "' is not a numeric IP address");
        e.host = host;
        e.port = std::uint16_t(parseNumber(url, port, "port", 65535));
    } else if (kind == "serial") {
        e.kind = Endpoint::Kind::Serial;
        const auto query = rest.find('?');
        e.path = rest.substr(0, query);
        if (query != std::string::npos) {
            const std::string q = rest.substr(query + 1);
            if (q.rfind("baud=", 0) != 0) throw std::invalid_argument("'" + url + "': the only option is ?baud=N");
            e.baud = parseNumber(url, q.substr(5), "baud", 4000000);
            if (e.baud == 0) throw std::invalid_argument("'" + url + "': baud must be positive");
        }
    } else if (kind == "pty") {
        e.kind = Endpoint::Kind::Pty;
        e.path = rest;
    } else {
        throw std::invalid_argument("'" + url + "': unknown scheme '" + kind + "' (expected tcp, udp, serial or pty)");
    }
    const bool network = e.kind == Endpoint::Kind::Tcp || e.kind == Endpoint::Kind::Udp;
    if (!network && (e.path.empty() || e.path[0] != '/'))
        throw std::invalid_argument("'" + url + "': expected an absolute path after " + kind + "://");
    return e;
}

bool isLoopback(const std::string& host) {
    std::error_code ec;
    const auto address = asio::ip::make_address(host, ec);
    return !ec && address.is_loopback();
}

std::string toString(const Endpoint& e) {
    switch (e.kind) {
        case Endpoint::Kind::Tcp:
        case Endpoint::Kind::Udp:
            return std::string(e.kind == Endpoint::Kind::Tcp ? "tcp://" : "udp://") +
                   (e.host.find(':') != std::string::npos ? "[" + e.host + "]" : e.host) + ":" + std::to_string(e.port);
        case Endpoint::Kind::Serial:
            return "serial://" + e.path + "?baud=" + std::to_string(e.baud);
        case Endpoint::Kind::Pty:
            return "pty://" + e.path;
    }
    return {};
}

}  // namespace sonarsim::io
