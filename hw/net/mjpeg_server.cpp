#include "hw/net/mjpeg_server.h"

#include <algorithm>
#include <chrono>
#include <sstream>
#include <vector>

namespace heft::hw::net {

namespace {

constexpr const char* kBoundary = "heftframe";
constexpr size_t kMaxClients = 32;
constexpr double kRequestTimeout_s = 5.0;  // a connection that has not finished its request by then is dropped
constexpr size_t kMaxRequestLine = 8192;

double seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::shared_ptr<const std::string> response(const std::string& status, const std::string& type, const std::string& body) {
    std::ostringstream s;
    s << "HTTP/1.0 " << status << "\r\nContent-Type: " << type << "\r\nContent-Length: " << body.size()
      << "\r\nConnection: close\r\n\r\n"
      << body;
    return std::make_shared<const std::string>(s.str());
}

}  // namespace

MjpegServer::MjpegServer(const std::string& address, int port, std::string streamPath)
    : listener_(address, port), streamPath_(std::move(streamPath)) {}

void MjpegServer::setHandler(const std::string& path, std::function<Answer(const std::string&)> handler) {
    handlers_[path] = std::move(handler);
}

void MjpegServer::setDocument(const std::string& path, const std::string& contentType, std::string body) {
    documents_[path] = {contentType, std::move(body)};
}

size_t MjpegServer::streamingClients() const {
    return size_t(std::count_if(clients_.begin(), clients_.end(),
                                [](const Client& c) { return c.state == Client::State::Streaming; }));
}

void MjpegServer::answer(Client& c) {
    // "GET /path HTTP/1.x"; the headers that follow are read and ignored.
    std::istringstream line(c.requestLine);
    std::string method, target;
    line >> method >> target;
    std::string query;
    if (auto q = target.find('?'); q != std::string::npos) query = target.substr(q + 1), target.resize(q);
    if (method != "GET") {
        c.pending = response("405 Method Not Allowed", "text/plain", "only GET\n");
        c.state = Client::State::Closing;
    } else if (target == streamPath_) {
        c.pending = std::make_shared<const std::string>(
            std::string("HTTP/1.0 200 OK\r\nCache-Control: no-cache\r\nConnection: close\r\n"
                        "Content-Type: multipart/x-mixed-replace; boundary=") +
            kBoundary + "\r\n\r\n");
        c.state = Client::State::Streaming;
    } else if (auto h = handlers_.find(target); h != handlers_.end()) {
        Answer a = h->second(query);
        c.pending = response(a.status, a.contentType, a.body);
        c.state = Client::State::Closing;
    } else if (auto d = documents_.find(target); d != documents_.end()) {
        c.pending = response("200 OK", d->second.first, d->second.second);
        c.state = Client::State::Closing;
    } else {
        std::string known = streamPath_;
        for (const auto& [path, doc] : documents_) known += " " + path;
        c.pending = response("404 Not Found", "text/plain", target + " is not here; served: " + known + "\n");
        c.state = Client::State::Closing;
    }
    c.sent = 0;
}

void MjpegServer::flush(Client& c) {
    if (!c.pending) return;
    long n = c.socket.sendNow(c.pending->data() + c.sent, c.pending->size() - c.sent);
    if (n < 0) return;  // closed; dropped by serve()
    c.sent += size_t(n);
    if (c.sent == c.pending->size()) c.pending.reset(), c.sent = 0;
}

void MjpegServer::serve(double timeout_s) {
    std::vector<const TcpSocket*> reading;
    bool sending = false;
    for (const Client& c : clients_) {
        if (c.state == Client::State::Request) reading.push_back(&c.socket);
        sending = sending || c.pending;
    }
    // A client's pending bytes go out as its socket takes them: look again soon.
    waitForInput(&listener_, reading, sending ? std::min(timeout_s, 0.002) : timeout_s);
    for (TcpSocket s = listener_.accept(0.0); s.isOpen(); s = listener_.accept(0.0)) {
        if (clients_.size() >= kMaxClients) {
            s.sendAll(*response("503 Service Unavailable", "text/plain", "the camera serves its clients; try later\n"), 0.0);
            continue;
        }
        clients_.push_back({std::move(s), Client::State::Request, {}, seconds(), nullptr, 0});
    }
    const double now = seconds();
    for (auto it = clients_.begin(); it != clients_.end();) {
        Client& c = *it;
        if (c.state == Client::State::Request) {
            std::string line;
            TcpSocket::Read r;
            while ((r = c.socket.readLine(line, 0.0, kMaxRequestLine)) == TcpSocket::Read::Ok) {
                if (!line.empty() && line.back() == '\r') line.pop_back();
                if (c.requestLine.empty()) {
                    c.requestLine = line;
                } else if (line.empty()) {
                    answer(c);
                    break;
                }
            }
            if (r == TcpSocket::Read::Closed || (c.state == Client::State::Request && now - c.since_s > kRequestTimeout_s)) {
                it = clients_.erase(it);
                continue;
            }
        }
        flush(c);
        bool done = c.state == Client::State::Closing && !c.pending;
        if (!c.socket.isOpen() || done) {
            it = clients_.erase(it);
            continue;
        }
        ++it;
    }
}

void MjpegServer::publish(const std::string& jpeg) {
    ++published_;
    std::shared_ptr<const std::string> part;
    for (Client& c : clients_) {
        if (c.state != Client::State::Streaming) continue;
        if (c.pending) {
            ++missed_;  // still sending an earlier frame: this one is skipped for it
            continue;
        }
        if (!part) {
            std::string p = std::string("--") + kBoundary + "\r\nContent-Type: image/jpeg\r\nContent-Length: " +
                            std::to_string(jpeg.size()) + "\r\n\r\n";
            p += jpeg;
            p += "\r\n";
            part = std::make_shared<const std::string>(std::move(p));
        }
        c.pending = part, c.sent = 0;
        flush(c);
    }
}

}  // namespace heft::hw::net
