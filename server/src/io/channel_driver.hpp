// What every session does with its byte channel, whatever it speaks: the
// read loop (a line's pause and retry when its far end goes), the write
// queue (paced to a line's rate where one is given), and the close after a
// flush (FIN, then the peer's, within a deadline). A native-protocol
// session and a device-head session each own one and differ only in what
// they make of the bytes. Every call and callback runs on the io_context's
// thread.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>

#include "io/byte_channel.hpp"

namespace sonarsim::io {

class ChannelDriver {
public:
    struct Outgoing {
        std::shared_ptr<const std::string> bytes;  // a whole message, as it goes on the wire
        std::uint8_t tag = 0;                      // the owner's: what kind of message it is
    };
    struct Events {
        std::function<void(const char* data, std::size_t size)> input;  // bytes while open; later ones are discarded
        std::function<void()> lineLost;  // a line's far end went away (once a pause); the line stays
        std::function<void()> peerDone;  // TCP: the peer closed its end (EOF) while open
        // The front message went (ok), or was lost on a line nobody reads.
        std::function<void(const Outgoing& message, bool ok)> written;
        std::function<bool()> owesNothing;  // a flush may end: no reply is still being made
        std::function<void()> ended;        // closed for good
    };

    ChannelDriver(std::unique_ptr<ByteChannel> channel, asio::io_context& io, Events events);
    // Starts reading. `owner` is kept alive by every pending operation.
    void start(std::shared_ptr<void> owner);

    ByteChannel& channel() const { return *channel_; }
    bool isLine() const { return channel_->isLine(); }
    bool open() const { return state_ == State::Open; }
    // Open or flushing: a reply may still be queued.
    bool takesReplies() const { return state_ == State::Open || state_ == State::Flushing; }
    // 0: unpaced. Else a message is written when the line would have
    // carried the one before it, at this many bytes a second.
    void pace(double bytesPerSecond) { rate_ = bytesPerSecond; }

    void send(Outgoing message);
    // Queued messages not yet begun (the one being written is begun).
    std::size_t unsent(const std::function<bool(const Outgoing&)>& which) const;
    // Drops the oldest unsent message that `which` picks; false if none.
    bool dropOldestUnsent(const std::function<bool(const Outgoing&)>& which);
    // Drops every unsent message that `which` picks, one held back by the pace included.
    void dropUnsent(const std::function<bool(const Outgoing&)>& which);

    // TCP: takes no more input, writes what is queued, waits until the owner
    // owes nothing, then sends FIN and reads until the peer's, or
    // `deadline` in all. A line has no connection: nothing happens.
    void closeAfterFlush(std::chrono::steady_clock::duration deadline);
    // The owner's last reply is made: a flush may end now.
    void finishIfFlushed();
    void end();

private:
    enum class State { Open, Flushing, Draining, Ended };
    void read();
    void write();
    void startWrite();

    std::unique_ptr<ByteChannel> channel_;
    Events events_;
    std::weak_ptr<void> owner_;
    std::deque<Outgoing> queue_;  // the front is being written (or paced) while writing_
    bool writing_ = false, readDone_ = false, lineLost_ = false;
    State state_ = State::Open;
    double rate_ = 0.0;
    std::chrono::steady_clock::time_point lineFree_{};  // the line has carried what was sent
    std::array<char, 64 * 1024> readBuffer_{};
    asio::steady_timer retry_;     // a line's pause after a read error
    asio::steady_timer pace_;      // the line's rate, between messages
    asio::steady_timer deadline_;  // for closeAfterFlush
};

}  // namespace sonarsim::io
