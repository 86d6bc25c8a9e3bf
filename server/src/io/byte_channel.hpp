// Bytes in, bytes out: what a session needs of a transport, and nothing of
// messages. Every call and callback runs on the io_context's thread.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <type_traits>

#include <asio.hpp>

namespace sonarsim::io {

class ByteChannel {
public:
    using Handler = std::function<void(const std::error_code&, std::size_t)>;
    virtual ~ByteChannel() = default;
    virtual void asyncReadSome(asio::mutable_buffer buffer, Handler handler) = 0;
    // Writes the whole buffer, which must outlive the call.
    virtual void asyncWrite(asio::const_buffer buffer, Handler handler) = 0;
    virtual void close() = 0;
    // TCP: sends FIN, so that the peer reads what was sent before a close
    // (a close with unread input would reset the connection). Else nothing.
    virtual void shutdownSend() = 0;
    virtual std::string peer() const = 0;
    // A line (serial, pty, UDP) has no connection: it carries COBS frames,
    // and a read error on it is a pause, not an end.
    virtual bool isLine() const = 0;
    // UDP: each write is one datagram, and goes to whoever sent the last one.
    virtual bool isDatagram() const { return false; }
};

// A UDP socket as a line: reads are datagrams, and writes answer the sender
// of the last one (the Ping360 Ethernet convention: one host at a time).
class UdpChannel final : public ByteChannel {
public:
    explicit UdpChannel(asio::ip::udp::socket socket) : socket_(std::move(socket)) {}
    void asyncReadSome(asio::mutable_buffer buffer, Handler handler) override {
        socket_.async_receive_from(buffer, from_,
                                   [this, handler = std::move(handler)](const std::error_code& ec, std::size_t n) {
                                       if (!ec) peer_ = from_;
                                       handler(ec, n);
                                   });
    }
    void asyncWrite(asio::const_buffer buffer, Handler handler) override {
        if (peer_.port() == 0)
            return asio::post(socket_.get_executor(),
                              [handler, n = buffer.size()] { handler(asio::error::not_connected, n); });
        socket_.async_send_to(buffer, peer_, std::move(handler));
    }
    void close() override {
        std::error_code ignored;
        socket_.close(ignored);
    }
    void shutdownSend() override {}
    std::string peer() const override {
        std::error_code ec;
        const auto local = socket_.local_endpoint(ec);
        return "udp://" + local.address().to_string() + ":" + std::to_string(local.port());
    }
    bool isLine() const override { return true; }
    bool isDatagram() const override { return true; }

private:
    asio::ip::udp::socket socket_;
    asio::ip::udp::endpoint from_, peer_;
};

// A UDP socket that sends every write to one fixed address (an NMEA 0183
// stream to port 10110, an Oculus status to 52102): no listener, no peer
// needed first. Reads take what that address sends back.
class UdpSendChannel final : public ByteChannel {
public:
    UdpSendChannel(asio::ip::udp::socket socket, asio::ip::udp::endpoint to) : socket_(std::move(socket)), to_(to) {}
    void asyncReadSome(asio::mutable_buffer buffer, Handler handler) override {
        socket_.async_receive_from(buffer, from_, std::move(handler));
    }
    void asyncWrite(asio::const_buffer buffer, Handler handler) override {
        socket_.async_send_to(buffer, to_, std::move(handler));
    }
    void close() override {
        std::error_code ignored;
        socket_.close(ignored);
    }
    void shutdownSend() override {}
    std::string peer() const override {
        return "udp://" + to_.address().to_string() + ":" + std::to_string(to_.port());
    }
    bool isLine() const override { return true; }
    bool isDatagram() const override { return true; }

private:
    asio::ip::udp::socket socket_;
    asio::ip::udp::endpoint to_, from_;
};

// Any Asio stream: tcp::socket, serial_port, posix::stream_descriptor.
template <typename Stream>
class AsioChannel final : public ByteChannel {
public:
    AsioChannel(Stream stream, std::string peer, bool line)
        : stream_(std::move(stream)), peer_(std::move(peer)), line_(line) {}
    void asyncReadSome(asio::mutable_buffer buffer, Handler handler) override {
        stream_.async_read_some(buffer, std::move(handler));
    }
    void asyncWrite(asio::const_buffer buffer, Handler handler) override {
        asio::async_write(stream_, buffer, std::move(handler));
    }
    void close() override {
        std::error_code ignored;
        stream_.close(ignored);
    }
    void shutdownSend() override {
        if constexpr (std::is_same_v<Stream, asio::ip::tcp::socket>) {
            std::error_code ignored;
            stream_.shutdown(asio::ip::tcp::socket::shutdown_send, ignored);
        }
    }
    std::string peer() const override { return peer_; }
    bool isLine() const override { return line_; }

private:
    Stream stream_;
    std::string peer_;
    bool line_;
};

}  // namespace sonarsim::io
