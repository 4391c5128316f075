#include "hw/net/http_get.h"

#include "hw/net/tcp_socket.h"

#include <cctype>
#include <chrono>

namespace heft::hw::net {

std::optional<std::string> httpGet(const std::string& url, double timeout_s) {
    const std::string scheme = "http://";
    if (url.rfind(scheme, 0) != 0) return std::nullopt;
    std::string rest = url.substr(scheme.size());
    size_t slash = rest.find('/');
    std::string hostPort = rest.substr(0, slash), path = slash == std::string::npos ? "/" : rest.substr(slash);
    size_t colon = hostPort.rfind(':');
    std::string host = hostPort.substr(0, colon);
    int port = 80;
    try {
        if (colon != std::string::npos) port = std::stoi(hostPort.substr(colon + 1));
        TcpSocket s = TcpSocket::connect(host, port, timeout_s);
        if (!s.sendAll("GET " + path + " HTTP/1.0\r\nHost: " + hostPort + "\r\n\r\n", timeout_s)) return std::nullopt;
        std::string status, line, body;
        if (s.readLine(status, timeout_s) != TcpSocket::Read::Ok || status.find(" 200") == std::string::npos) return std::nullopt;
        size_t length = 0;
        for (;;) {  // headers, up to the empty line
            if (s.readLine(line, timeout_s) != TcpSocket::Read::Ok) return std::nullopt;
            if (line.empty()) break;
            const std::string key = "content-length:";
            std::string lower = line;
            for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
            if (lower.rfind(key, 0) == 0) length = size_t(std::stoul(line.substr(key.size())));
        }
        if (length == 0 || length > (16u << 20)) return std::nullopt;
        if (s.readExact(body, length, timeout_s) != TcpSocket::Read::Ok) return std::nullopt;
        return body;
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

}  // namespace heft::hw::net
