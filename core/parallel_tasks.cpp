#include "core/parallel_tasks.h"

#include "core/tsan_annotations.h"

#include <opencv2/core/utility.hpp>

#include <exception>
#include <vector>

namespace heft {

void runTasks(int count, const std::function<void(int)>& task) {
    if (count <= 0) return;
    if (count == 1) return task(0);
    std::vector<std::exception_ptr> errors(static_cast<size_t>(count));
    HEFT_TSAN_RELEASE(errors.data());
    cv::parallel_for_(cv::Range(0, count), [&](const cv::Range& r) {
        HEFT_TSAN_ACQUIRE(errors.data());
        for (int i = r.start; i < r.end; ++i) {
            try {
                task(i);
            } catch (...) {
                errors[size_t(i)] = std::current_exception();
            }
        }
        HEFT_TSAN_RELEASE(errors.data());
    }, count);
    HEFT_TSAN_ACQUIRE(errors.data());  // the join: what the tasks wrote is the caller's now
    for (auto& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace heft
