#pragma once
// A small blocking TCP client and listener with timeouts on every call (poll), for the arm
// drivers: nothing here waits without bound, so a slow or dead peer cannot freeze its caller.
#include <cstdint>
#include <string>
#include <vector>

namespace heft::hw::net {

class TcpListener;

class TcpSocket {
public:
    TcpSocket() = default;
    explicit TcpSocket(int fd) : fd_(fd) {}
    ~TcpSocket() { close(); }
    TcpSocket(TcpSocket&& o) noexcept : fd_(o.fd_), buffer_(std::move(o.buffer_)) { o.fd_ = -1; }
    TcpSocket& operator=(TcpSocket&& o) noexcept;
    TcpSocket(const TcpSocket&) = delete;
    TcpSocket& operator=(const TcpSocket&) = delete;

    // Throws heft::Error naming host:port when it cannot connect within the timeout.
    static TcpSocket connect(const std::string& host, int port, double timeout_s);
    bool isOpen() const { return fd_ >= 0; }
    void close();
    // Sends FIN but keeps reading: a peer told why it is dropped gets the line before the close
    // (closing with its unread data would answer with a reset, which can discard the line).
    void shutdownWrite();
    // False when the peer is gone or the data could not be sent within the timeout.
    bool sendAll(const std::string& data, double timeout_s);
    // As much of data as the socket takes now, without waiting: the bytes sent, or -1 when the
    // peer is gone (the socket is closed). Servers that must not wait on a slow client use it.
    long sendNow(const char* data, size_t size);
    // Bounds the kernel's send buffer (no autotuning past it): what a slow reader can hold queued.
    void limitSendBuffer(int bytes);
    enum class Read { Ok, Timeout, Closed };
    // One line without its '\n'. Lines longer than maxLength close the socket (a garbage peer).
    Read readLine(std::string& line, double timeout_s, size_t maxLength = 1 << 20);
    // Exactly n bytes.
    Read readExact(std::string& out, size_t n, double timeout_s);

private:
    friend void waitForInput(const TcpListener*, const std::vector<const TcpSocket*>&, double);
    Read fill(double timeout_s);
    int fd_ = -1;
    std::string buffer_;
};

class TcpListener {
public:
    // Binds address:port (port 0: any free port). Throws heft::Error when it cannot.
    TcpListener(const std::string& address, int port);
    ~TcpListener();
    TcpListener(const TcpListener&) = delete;
    TcpListener& operator=(const TcpListener&) = delete;
    int port() const { return port_; }
    // A connection, or a closed socket when none came within the timeout.
    TcpSocket accept(double timeout_s);

private:
    friend void waitForInput(const TcpListener*, const std::vector<const TcpSocket*>&, double);
    int fd_ = -1;
    int port_ = 0;
};

// Waits until a connection comes to the listener (may be null), one of the sockets has input (or
// a whole line buffered already) or closes, or the timeout passes: one poll for a server's loop.
void waitForInput(const TcpListener* listener, const std::vector<const TcpSocket*>& sockets, double timeout_s);

}  // namespace heft::hw::net
