#include "hw/net/tcp_socket.h"

#include "core/error.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

namespace heft::hw::net {

namespace {

int timeoutMs(double s) { return s <= 0 ? 0 : int(s * 1000 + 0.5); }

bool waitFor(int fd, short events, double timeout_s) {
    pollfd p{fd, events, 0};
    int r;
    do {
        r = ::poll(&p, 1, timeoutMs(timeout_s));
    } while (r < 0 && errno == EINTR);
    return r > 0;
}

}  // namespace

TcpSocket& TcpSocket::operator=(TcpSocket&& o) noexcept {
    if (this != &o) {
        close();
        fd_ = o.fd_, buffer_ = std::move(o.buffer_);
        o.fd_ = -1;
    }
    return *this;
}

void TcpSocket::close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    buffer_.clear();
}

void TcpSocket::shutdownWrite() {
    if (fd_ >= 0) ::shutdown(fd_, SHUT_WR);
}

TcpSocket TcpSocket::connect(const std::string& host, int port, double timeout_s) {
    std::string where = host + ":" + std::to_string(port);
    if (port <= 0 || port > 65535) throw Error(where + ": not a TCP port");
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    addrinfo* res = nullptr;
    if (int e = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res); e != 0)
        throw Error(where + ": cannot resolve the host (" + gai_strerror(e) + ")");
    std::string lastError = "no address";
    for (addrinfo* a = res; a; a = a->ai_next) {
        int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
        if (fd < 0) continue;
        ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
        int r = ::connect(fd, a->ai_addr, a->ai_addrlen);
        if (r < 0 && errno == EINPROGRESS && waitFor(fd, POLLOUT, timeout_s)) {
            int err = 0;
            socklen_t len = sizeof err;
            ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
            r = err == 0 ? 0 : -1;
            errno = err ? err : ETIMEDOUT;
        } else if (r < 0 && errno == EINPROGRESS) {
            errno = ETIMEDOUT;
        }
        if (r == 0) {
            int one = 1;
            ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
            ::freeaddrinfo(res);
            return TcpSocket(fd);
        }
        lastError = std::strerror(errno);
        ::close(fd);
    }
    ::freeaddrinfo(res);
    throw Error(where + ": cannot connect (" + lastError + ")");
}

bool TcpSocket::sendAll(const std::string& data, double timeout_s) {
    auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    size_t sent = 0;
    while (fd_ >= 0 && sent < data.size()) {
        ssize_t n = ::send(fd_, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
        if (n > 0) {
            sent += size_t(n);
            continue;
        }
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
            double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
            if (left <= 0 || !waitFor(fd_, POLLOUT, left)) return false;
            continue;
        }
        close();
        return false;
    }
    return fd_ >= 0;
}

long TcpSocket::sendNow(const char* data, size_t size) {
    if (fd_ < 0) return -1;
    size_t sent = 0;
    while (sent < size) {
        ssize_t n = ::send(fd_, data + sent, size - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n > 0) {
            sent += size_t(n);
            continue;
        }
        if (n < 0 && errno == EINTR) continue;
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
        close();
        return -1;
    }
    return long(sent);
}

void TcpSocket::limitSendBuffer(int bytes) {
    if (fd_ >= 0) ::setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &bytes, sizeof bytes);
}

TcpSocket::Read TcpSocket::fill(double timeout_s) {
    if (fd_ < 0) return Read::Closed;
    if (!waitFor(fd_, POLLIN, timeout_s)) return Read::Timeout;
    char buf[4096];
    ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n > 0) {
        buffer_.append(buf, size_t(n));
        return Read::Ok;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return Read::Timeout;
    close();
    return Read::Closed;
}

TcpSocket::Read TcpSocket::readLine(std::string& line, double timeout_s, size_t maxLength) {
    auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    bool looked = false;  // a zero timeout still takes what has already arrived
    for (;;) {
        auto nl = buffer_.find('\n');
        if (nl != std::string::npos) {
            line = buffer_.substr(0, nl);
            if (!line.empty() && line.back() == '\r') line.pop_back();
            buffer_.erase(0, nl + 1);
            return Read::Ok;
        }
        if (buffer_.size() > maxLength) {
            close();
            return Read::Closed;
        }
        double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
        if (left <= 0 && fd_ >= 0 && looked) return Read::Timeout;
        looked = true;
        Read r = fill(std::max(0.0, left));
        if (r != Read::Ok) return r;
    }
}

TcpSocket::Read TcpSocket::readExact(std::string& out, size_t n, double timeout_s) {
    auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (buffer_.size() < n) {
        double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
        if (left <= 0) return Read::Timeout;
        Read r = fill(left);
        if (r != Read::Ok) return r;
    }
    out = buffer_.substr(0, n);
    buffer_.erase(0, n);
    return Read::Ok;
}

TcpListener::TcpListener(const std::string& address, int port) {
    std::string where = address + ":" + std::to_string(port);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(uint16_t(port));
    if (::inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1) throw Error(where + ": not an IPv4 address");
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    // The backlog is the kernel's most (not 4): when the queue of connections not yet accepted is
    // full, the kernel drops the next SYN and the client retries only after 1 s, so a burst of
    // connects stalled every few connections.
    int one = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) < 0 || ::listen(fd_, SOMAXCONN) < 0) {
        std::string why = std::strerror(errno);
        if (fd_ >= 0) ::close(fd_);
        throw Error(where + ": cannot listen (" + why + ")");
    }
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
}

TcpListener::~TcpListener() {
    if (fd_ >= 0) ::close(fd_);
}

TcpSocket TcpListener::accept(double timeout_s) {
    if (!waitFor(fd_, POLLIN, timeout_s)) return TcpSocket();
    int fd = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (fd < 0) return TcpSocket();
    int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    return TcpSocket(fd);
}

void waitForInput(const TcpListener* listener, const std::vector<const TcpSocket*>& sockets, double timeout_s) {
    std::vector<pollfd> fds;
    if (listener && listener->fd_ >= 0) fds.push_back({listener->fd_, POLLIN, 0});
    for (const TcpSocket* s : sockets) {
        if (!s || s->fd_ < 0) continue;
        if (s->buffer_.find('\n') != std::string::npos) timeout_s = 0;  // a line waits to be read
        fds.push_back({s->fd_, POLLIN, 0});
    }
    if (fds.empty()) {
        std::this_thread::sleep_for(std::chrono::duration<double>(std::max(0.0, timeout_s)));
        return;
    }
    int r;
    do {
        r = ::poll(fds.data(), fds.size(), timeoutMs(timeout_s));
    } while (r < 0 && errno == EINTR);
}

}  // namespace heft::hw::net
