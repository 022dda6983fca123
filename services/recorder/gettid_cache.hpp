#pragma once
// An opt-in work-around (RecorderConfig.gettid_cache) for the cost of Fast DDS's debug asserts.
//
// Why: Debian's libfastrtps 2.9.1 is built without NDEBUG, so the checks in its reliable reader
// (`assert(get_mutex_owner() == get_thread_id())` at the top of every WriterProxy method) run,
// and get_thread_id() is `syscall(SYS_gettid)`: several system calls per received sample of
// every reliable writer. On a paravirtualised VM a system call costs microseconds. A thread's
// id never changes, so a cached value is exactly what the kernel would return.
//
// How: libfastrtps calls syscall() through its own GOT slot. enableGettidCache() points that
// slot, in libfastrtps only, at cachedSyscall(); nothing else in the process is touched (the
// executable does not define or export a `syscall` of its own).
#include <string>

namespace hexapod::recorder {

/// Redirects libfastrtps's calls of syscall() to cachedSyscall(). Returns the number of its
/// GOT slots that now point there (0: libfastrtps not loaded, no such slot, or the slot could
/// not be written: `why_not` says which). Calling it again is harmless.
int enableGettidCache(std::string* why_not = nullptr);

/// syscall() with SYS_gettid answered from a per-thread cache (reset in a forked child); every
/// other number is passed on unchanged to libc's syscall.
extern "C" long hexapodCachedSyscall(long number, ...);

}  // namespace hexapod::recorder
