#include "io/listeners.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

namespace sonarsim::io {

namespace {

class TcpListener final : public Listener {
public:
    TcpListener(asio::io_context& io, const Endpoint& e, ChannelHandler onChannel)
        : acceptor_(io), pause_(io), onChannel_(std::move(onChannel)) {
        const asio::ip::tcp::endpoint at(asio::ip::make_address(e.host), e.port);
        std::error_code ec;
        acceptor_.open(at.protocol(), ec);
        if (!ec) acceptor_.set_option(asio::ip::tcp::acceptor::reuse_address(true), ec);
        if (!ec) acceptor_.bind(at, ec);
        if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
        if (ec) throw TransportError(toString(e) + ": " + ec.message());
        accept();
    }
    std::string address() const override {
        const auto at = acceptor_.local_endpoint();
        const auto host = at.address().to_string();
        return "tcp://" + (at.address().is_v6() ? "[" + host + "]" : host) + ":" + std::to_string(at.port());
    }

private:
    void accept() {
        acceptor_.async_accept([this](const std::error_code& ec, asio::ip::tcp::socket socket) {
            if (ec == asio::error::operation_aborted) return;
            if (ec) {
                // Out of descriptors, say: it fails again at once, so pause
                // rather than spin; the listener must not stop.
                pause_.expires_after(std::chrono::milliseconds(100));
                pause_.async_wait([this](const std::error_code& e) {
                    if (!e) accept();
                });
                return;
            }
            std::error_code ignored;
            socket.set_option(asio::ip::tcp::no_delay(true), ignored);
            const auto remote = socket.remote_endpoint(ignored);
            const std::string peer = "tcp://" + remote.address().to_string() + ":" + std::to_string(remote.port());
            onChannel_(std::make_unique<AsioChannel<asio::ip::tcp::socket>>(std::move(socket), peer, false));
            accept();
        });
    }
    asio::ip::tcp::acceptor acceptor_;
    asio::steady_timer pause_;
    ChannelHandler onChannel_;
};

class UdpListener final : public Listener {
public:
    UdpListener(asio::io_context& io, const Endpoint& e, const ChannelHandler& onChannel) {
        asio::ip::udp::socket socket(io);
        const asio::ip::udp::endpoint at(asio::ip::make_address(e.host), e.port);
        std::error_code ec;
        socket.open(at.protocol(), ec);
        if (!ec) socket.bind(at, ec);
        if (ec) throw TransportError(toString(e) + ": " + ec.message());
        const auto bound = socket.local_endpoint();
        address_ = "udp://" + bound.address().to_string() + ":" + std::to_string(bound.port());
        onChannel(std::make_unique<UdpChannel>(std::move(socket)));
    }
    std::string address() const override { return address_; }

private:
    std::string address_;
};

class SerialListener final : public Listener {
public:
    SerialListener(asio::io_context& io, const Endpoint& e, const ChannelHandler& onChannel) : address_(toString(e)) {
        asio::serial_port port(io);
        std::error_code ec;
        port.open(e.path, ec);
        if (!ec) port.set_option(asio::serial_port::baud_rate(e.baud), ec);
        if (!ec) port.set_option(asio::serial_port::character_size(8), ec);
        if (!ec) port.set_option(asio::serial_port::parity(asio::serial_port::parity::none), ec);
        if (!ec) port.set_option(asio::serial_port::stop_bits(asio::serial_port::stop_bits::one), ec);
        if (!ec) port.set_option(asio::serial_port::flow_control(asio::serial_port::flow_control::none), ec);
        if (ec) throw TransportError(address_ + ": " + ec.message());
        onChannel(std::make_unique<AsioChannel<asio::serial_port>>(std::move(port), address_, true));
    }
    std::string address() const override { return address_; }

private:
    std::string address_;
};

// A new pseudo-terminal whose slave is linked at the endpoint's path, so a
// client opens it as it would a serial port.
class PtyListener final : public Listener {
public:
    PtyListener(asio::io_context& io, const Endpoint& e, const ChannelHandler& onChannel, PtyHangups hangups)
        : link_(e.path) {
        const int master = posix_openpt(O_RDWR | O_NOCTTY);
        if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) {
            const std::string why = std::strerror(errno);
            if (master >= 0) ::close(master);
            throw TransportError("pty://" + link_ + ": cannot open a pseudo-terminal: " + why);
        }
        slaveName_ = ptsname(master);
        // Holding the slave open keeps the master readable while no client
        // has it open (reads would fail with EIO), and sets it raw once.
        slave_ = ::open(slaveName_.c_str(), O_RDWR | O_NOCTTY);
        termios t{};
        if (slave_ < 0 || tcgetattr(slave_, &t) != 0) {
            ::close(master);
            throw TransportError("pty://" + link_ + ": cannot open " + slaveName_);
        }
        cfmakeraw(&t);
        tcsetattr(slave_, TCSANOW, &t);
        if (hangups == PtyHangups::Reported) {
            ::close(slave_);
            slave_ = -1;
        }
        std::error_code ec;
        std::filesystem::remove(link_, ec);
        std::filesystem::create_symlink(slaveName_, link_, ec);
        if (ec) {
            ::close(master);
            ::close(slave_);
            throw TransportError("pty://" + link_ + ": cannot link " + slaveName_ + " there: " + ec.message());
        }
        onChannel(std::make_unique<AsioChannel<asio::posix::stream_descriptor>>(
            asio::posix::stream_descriptor(io, master), "pty://" + link_, true));
    }
    ~PtyListener() override {
        std::error_code ignored;
        std::filesystem::remove(link_, ignored);
        if (slave_ >= 0) ::close(slave_);
    }
    std::string address() const override { return "pty://" + link_ + " (" + slaveName_ + ")"; }

private:
    std::string link_, slaveName_;
    int slave_ = -1;
};

}  // namespace

std::unique_ptr<Listener> listen(asio::io_context& io, const Endpoint& endpoint, ChannelHandler onChannel,
                                 PtyHangups hangups) {
    switch (endpoint.kind) {
        case Endpoint::Kind::Tcp:
            return std::make_unique<TcpListener>(io, endpoint, std::move(onChannel));
        case Endpoint::Kind::Udp:
            return std::make_unique<UdpListener>(io, endpoint, onChannel);
        case Endpoint::Kind::Serial:
            return std::make_unique<SerialListener>(io, endpoint, onChannel);
        case Endpoint::Kind::Pty:
            return std::make_unique<PtyListener>(io, endpoint, onChannel, hangups);
    }
    throw TransportError("unknown endpoint kind");
}

std::unique_ptr<ByteChannel> openUdpSender(asio::io_context& io, const Endpoint& endpoint) {
    std::error_code ec;
    const asio::ip::address host = asio::ip::make_address(endpoint.host, ec);
    if (ec) throw TransportError(toString(endpoint) + ": " + ec.message());
    const asio::ip::udp::endpoint to(host, endpoint.port);
    asio::ip::udp::socket socket(io);
    socket.open(to.protocol(), ec);
    if (!ec) socket.bind(asio::ip::udp::endpoint(to.protocol(), 0), ec);
    if (ec) throw TransportError(toString(endpoint) + ": " + ec.message());
    return std::make_unique<UdpSendChannel>(std::move(socket), to);
}

}  // namespace sonarsim::io
