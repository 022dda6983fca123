// syscall(SYS_gettid) answered from a per-thread cache, for the recorder process only.
//
// Why: Debian's libfastrtps 2.9.1 is built without NDEBUG, so the debug checks in its reliable
// reader (`assert(get_mutex_owner() == get_thread_id())` at the top of every WriterProxy
// method) run, and get_thread_id() is `syscall(SYS_gettid)`: several system calls per received
// sample of every reliable writer. On this VM a system call costs microseconds (paravirtualised
// entry/exit); `perf record` on the recorder showed `syscall` with ~55 % of its CPU time. A
// thread's id never changes, so the cached value is exactly what the kernel would return.
//
// How: this executable defines `syscall` (exported, see CMakeLists.txt), which the dynamic
// linker binds before libc's for every library of the process. SYS_gettid is answered from a
// thread_local (the glibc gettid() wrapper fills it: that one is not routed through syscall());
// every other number is passed on unchanged to libc's syscall (six register-sized arguments,
// as the x86-64 / aarch64 syscall ABIs pass them). After fork() the child forgets the cache.
#include <dlfcn.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cstdarg>

namespace {

using SyscallFn = long (*)(long, ...);

thread_local long t_tid = 0;

SyscallFn libcSyscall() {
  static const SyscallFn fn = reinterpret_cast<SyscallFn>(::dlsym(RTLD_NEXT, "syscall"));
  return fn;
}

struct ForkReset {
  ForkReset() { ::pthread_atfork(nullptr, nullptr, [] { t_tid = 0; }); }
} g_fork_reset;

}  // namespace

extern "C" long syscall(long number, ...) {
  if (number == SYS_gettid) {
    if (t_tid == 0) t_tid = ::gettid();
    return t_tid;
  }
  va_list ap;
  va_start(ap, number);
  const long a1 = va_arg(ap, long), a2 = va_arg(ap, long), a3 = va_arg(ap, long);
  const long a4 = va_arg(ap, long), a5 = va_arg(ap, long), a6 = va_arg(ap, long);
  va_end(ap);
  return libcSyscall()(number, a1, a2, a3, a4, a5, a6);
}
