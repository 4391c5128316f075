// PCD files as `extract`, `extract-eval` and `rgbd-teach --cloud` read them: Heft's header check,
// then PCL's reader and the conversion to Heft's cloud.
#include "core/rgbd/table_top.h"
#include "fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = heft::fuzz::writeInput("cloud.pcd", {reinterpret_cast<const char*>(data), size});
    heft::fuzz::expectCleanRefusal([&] { heft::loadPcd(path); }, path);
    return 0;
}
