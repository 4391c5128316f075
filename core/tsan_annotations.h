#pragma once
// Happens-before edges ThreadSanitizer cannot see by itself: OpenCV's parallel_for_ runs on TBB
// (Debian's build, not instrumented), so the join between a loop's tasks and its caller is
// invisible to it. A release where a task ends and an acquire where the caller goes on make the
// edge explicit. No-ops outside -fsanitize=thread builds (the tsan preset).
#if defined(__SANITIZE_THREAD__)
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#define HEFT_TSAN_RELEASE(addr) __tsan_release(addr)
#define HEFT_TSAN_ACQUIRE(addr) __tsan_acquire(addr)
#else
#define HEFT_TSAN_RELEASE(addr) ((void)0)
#define HEFT_TSAN_ACQUIRE(addr) ((void)0)
#endif
