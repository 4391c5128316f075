#include "hw/net/line_broadcaster.h"

#include <chrono>
#include <vector>

namespace heft::hw::net {

LineBroadcaster::LineBroadcaster(const std::string& address, int port, std::string greeting, size_t maxClients,
                                 size_t maxBuffered)
    : listener_(address, port), greeting_(std::move(greeting)), maxClients_(maxClients), maxBuffered_(maxBuffered),
      thread_([this] { loop(); }) {}

LineBroadcaster::~LineBroadcaster() {
    stop_ = true;
    thread_.join();
}

size_t LineBroadcaster::clients() const {
    std::lock_guard lock(mutex_);
    return clients_.size();
}

void LineBroadcaster::publish(const std::string& line) {
    std::lock_guard lock(mutex_);
    for (Client& c : clients_) {
        if (c.pending.size() + line.size() + 1 > maxBuffered_) {
            ++c.dropped, ++dropped_;  // a slow client loses this line, not the others their pace
            continue;
        }
        c.pending += line;
        c.pending += '\n';
        long n = c.socket.sendNow(c.pending.data(), c.pending.size());
        if (n > 0) c.pending.erase(0, size_t(n));
    }
}

void LineBroadcaster::loop() {
    while (!stop_) {
        std::vector<const TcpSocket*> sockets;
        bool pending = false;
        {
            std::lock_guard lock(mutex_);
            for (const Client& c : clients_) sockets.push_back(&c.socket), pending = pending || !c.pending.empty();
        }
        // Clients only listen: their input is read and dropped, and a close is seen here.
        waitForInput(&listener_, sockets, pending ? 0.005 : 0.05);
        std::lock_guard lock(mutex_);
        for (TcpSocket s = listener_.accept(0.0); s.isOpen(); s = listener_.accept(0.0)) {
            if (clients_.size() >= maxClients_) {
                s.sendAll("{\"error\":\"busy: the detection stream serves its clients; try later\"}\n", 0.0);
                continue;
            }
            ++served_;
            s.limitSendBuffer(int(maxBuffered_));  // a slow reader's queue stays bounded in the kernel too
            clients_.push_back({std::move(s), greeting_ + "\n", 0});
        }
        for (auto it = clients_.begin(); it != clients_.end();) {
            std::string ignored;
            TcpSocket::Read r = TcpSocket::Read::Ok;
            for (int n = 0; n < 16 && r == TcpSocket::Read::Ok; ++n) r = it->socket.readLine(ignored, 0.0, 4096);
            if (!it->pending.empty()) {
                long sent = it->socket.sendNow(it->pending.data(), it->pending.size());
                if (sent > 0) it->pending.erase(0, size_t(sent));
            }
            if (r == TcpSocket::Read::Closed || !it->socket.isOpen()) it = clients_.erase(it);
            else ++it;
        }
    }
}

}  // namespace heft::hw::net
