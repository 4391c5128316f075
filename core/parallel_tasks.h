#pragma once
// A few independent tasks on the cores, through OpenCV's parallel framework rather than
// std::threads: Debian's OpenCV runs on TBB, whose shared arena would make outside threads queue
// for its slots (measured 2x slower than one after the other for the SIFT pair), while as tasks
// the work and OpenCV's own inner loops share the cores. An exception in a task is rethrown
// (the first task's first) once every task has ended; ThreadSanitizer is told of the join.
#include <functional>

namespace heft {

void runTasks(int count, const std::function<void(int task)>& task);

}  // namespace heft
