#pragma once
// A document fetched over plain HTTP/1.0 (sim-serve's truth beside its camera stream).
#include <optional>
#include <string>

namespace heft::hw::net {

// The body of http://HOST:PORT/PATH when it answers 200 within the timeout; nothing otherwise.
std::optional<std::string> httpGet(const std::string& url, double timeout_s);

}  // namespace heft::hw::net
