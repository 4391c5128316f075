#pragma once
// One exception type for every user-facing failure: the message names the file or value at fault.
#include <stdexcept>
#include <string>

namespace heft {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace heft
