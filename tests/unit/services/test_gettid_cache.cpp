// The opt-in gettid cache: it redirects libfastrtps's syscall slot and nothing else, answers
// gettid per thread exactly as the kernel does, and passes every other call through.
#include "gettid_cache.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <catch2/catch.hpp>

#include <dlfcn.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <thread>
#include <vector>

using hexapod::recorder::enableGettidCache;
using hexapod::recorder::hexapodCachedSyscall;

TEST_CASE("cached gettid is each thread's own id, other calls pass through",
          "[services][recorder]") {
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&] {
      for (int k = 0; k < 3; ++k)
        if (hexapodCachedSyscall(SYS_gettid) != ::gettid()) ++wrong;
    });
  }
  for (auto& t : threads) t.join();
  CHECK(wrong == 0);
  CHECK(hexapodCachedSyscall(SYS_gettid) == ::gettid());
  CHECK(hexapodCachedSyscall(SYS_getpid) == ::getpid());
  CHECK(hexapodCachedSyscall(SYS_getppid) == ::getppid());
}

TEST_CASE("a forked child gets its own id, not the parent's cached one", "[services][recorder]") {
  const long parent = hexapodCachedSyscall(SYS_gettid);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0)
    ::_exit(hexapodCachedSyscall(SYS_gettid) == ::gettid() && ::gettid() != parent ? 0 : 1);
  int status = 0;
  ::waitpid(pid, &status, 0);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
}

TEST_CASE("enableGettidCache redirects libfastrtps's syscall slot, twice harmlessly",
          "[services][recorder]") {
  // Make sure the library is loaded and used by this process.
  REQUIRE(eprosima::fastdds::dds::DomainParticipantFactory::get_instance() != nullptr);
  std::string why;
  const int slots = enableGettidCache(&why);
  INFO(why);
  CHECK(slots >= 1);
  CHECK(why.empty());
  CHECK(enableGettidCache(&why) == slots);
  // Nothing process-wide is replaced: the global `syscall` is still libc's.
  CHECK(::dlsym(RTLD_DEFAULT, "syscall") != reinterpret_cast<void*>(&hexapodCachedSyscall));
  CHECK(::dlsym(RTLD_DEFAULT, "syscall") ==
        ::dlsym(::dlopen("libc.so.6", RTLD_NOW | RTLD_NOLOAD), "syscall"));
}
