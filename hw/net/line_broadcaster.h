#pragma once
// JSON lines to every TCP client that connects (the detection stream): clients come and go at
// any time and get the lines from then on; a client that reads slower than the lines come has its
// lines dropped once its buffer is full (counted, per client and in all), so it never slows the
// producer or the other clients. The server side runs on a thread of its own.
#include "hw/net/tcp_socket.h"

#include <atomic>
#include <cstdint>
#include <list>
#include <mutex>
#include <string>
#include <thread>

namespace heft::hw::net {

class LineBroadcaster {
public:
    // Listens on address:port (port 0: a free one); `greeting` is the first line each client gets.
    LineBroadcaster(const std::string& address, int port, std::string greeting, size_t maxClients = 32,
                    size_t maxBuffered = 256 * 1024);
    ~LineBroadcaster();
    int port() const { return listener_.port(); }
    // One line (without its newline) to every client; never waits.
    void publish(const std::string& line);
    size_t clients() const;
    int64_t linesDropped() const { return dropped_; }   // for slow clients, in all
    int64_t clientsServed() const { return served_; }   // connections taken since the start

private:
    struct Client {
        TcpSocket socket;
        std::string pending;
        int64_t dropped = 0;
    };
    void loop();
    TcpListener listener_;
    std::string greeting_;
    size_t maxClients_, maxBuffered_;
    mutable std::mutex mutex_;
    std::list<Client> clients_;
    std::atomic<int64_t> dropped_{0}, served_{0};
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

}  // namespace heft::hw::net
