#pragma once
// A camera's network stream the way IP cameras serve one: JPEG frames as an MJPEG stream over
// HTTP (multipart/x-mixed-replace), which OpenCV's FFmpeg back end opens like any network camera,
// and small documents beside it. Any number of clients; one that reads slower than the frames
// come misses frames (counted) instead of slowing the camera or the other clients.
#include "hw/net/tcp_socket.h"

#include <cstdint>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <string>

namespace heft::hw::net {

class MjpegServer {
public:
    // Listens on address:port (port 0: a free one). Throws heft::Error when it cannot.
    MjpegServer(const std::string& address, int port, std::string streamPath);
    int port() const { return listener_.port(); }
    const std::string& streamPath() const { return streamPath_; }
    // A document served at `path` (GET), e.g. a calibration or the simulator's truth.
    void setDocument(const std::string& path, const std::string& contentType, std::string body);
    // A document made per request from its query ("a=1&b=2"): the status line's code and text, and
    // the body (sim-serve's /place). Runs on the serving thread.
    struct Answer {
        std::string status = "200 OK", contentType = "application/json", body;
    };
    void setHandler(const std::string& path, std::function<Answer(const std::string& query)> handler);
    // Accepts connections, answers requests and sends what is pending, waiting up to timeout_s.
    void serve(double timeout_s);
    // One frame to every streaming client that has taken the previous one whole.
    void publish(const std::string& jpeg);
    size_t streamingClients() const;
    int64_t framesPublished() const { return published_; }
    int64_t framesMissed() const { return missed_; }  // frames a slow client did not get

private:
    struct Client {
        TcpSocket socket;
        enum class State { Request, Streaming, Closing } state = State::Request;
        std::string requestLine;
        double since_s = 0;
        std::shared_ptr<const std::string> pending;  // what is being sent
        size_t sent = 0;
    };
    void answer(Client& c);
    void flush(Client& c);

    TcpListener listener_;
    std::string streamPath_;
    std::map<std::string, std::pair<std::string, std::string>> documents_;  // path -> type, body
    std::map<std::string, std::function<Answer(const std::string&)>> handlers_;
    std::list<Client> clients_;
    int64_t published_ = 0, missed_ = 0;
};

}  // namespace heft::hw::net
