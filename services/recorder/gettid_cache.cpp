// See gettid_cache.hpp. The slot is found the way the dynamic linker found it: libfastrtps's
// relocations (DT_JMPREL, DT_RELA) against the symbol "syscall". Debian links the library with
// BIND_NOW and RELRO, so the slot is already resolved and read-only: it is made writable for
// the one store and read-only again.
#include "gettid_cache.hpp"

#include <elf.h>
#include <link.h>
#include <pthread.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <cstdint>
#include <cstring>
#include <mutex>

// Patching a GOT slot is address arithmetic by nature: the casts between integers and pointers
// below are the point, not an optimisation loss.
// NOLINTBEGIN(performance-no-int-to-ptr)
namespace hexapod::recorder {

namespace {

thread_local long t_tid = 0;

struct ForkReset {
  ForkReset() {
    ::pthread_atfork(nullptr, nullptr, [] { t_tid = 0; });
  }
} g_fork_reset;

#if defined(__x86_64__)
constexpr std::uint32_t kJumpSlot = R_X86_64_JUMP_SLOT, kGlobDat = R_X86_64_GLOB_DAT;
#elif defined(__aarch64__)
constexpr std::uint32_t kJumpSlot = R_AARCH64_JUMP_SLOT, kGlobDat = R_AARCH64_GLOB_DAT;
#else
constexpr std::uint32_t kJumpSlot = ~0u, kGlobDat = ~0u;  // not supported: nothing is patched
#endif

struct Search {
  int slots = 0;
  bool found_library = false;
  std::string error;
};

bool isFastRtps(const char* path) {
  if (path == nullptr) return false;
  const char* base = std::strrchr(path, '/');
  return std::strncmp(base ? base + 1 : path, "libfastrtps.so", 14) == 0;
}

// Writes `fn` into the GOT slot at `slot`; false (errno set) when the page cannot be made writable.
bool redirect(void** slot, void* fn, bool read_only) {
  const long page = ::sysconf(_SC_PAGESIZE);
  auto* start = reinterpret_cast<void*>(reinterpret_cast<std::uintptr_t>(slot) &
                                        ~static_cast<std::uintptr_t>(page - 1));
  if (read_only && ::mprotect(start, static_cast<std::size_t>(page), PROT_READ | PROT_WRITE) != 0)
    return false;
  // Threads calling through the slot meanwhile see the old or the new address, both correct.
  __atomic_store_n(slot, fn, __ATOMIC_RELEASE);
  if (read_only) ::mprotect(start, static_cast<std::size_t>(page), PROT_READ);
  return true;
}

int onObject(dl_phdr_info* info, std::size_t, void* data) {
  auto& search = *static_cast<Search*>(data);
  if (!isFastRtps(info->dlpi_name)) return 0;
  search.found_library = true;
  const ElfW(Addr) base = info->dlpi_addr;
  const ElfW(Dyn)* dyn = nullptr;
  ElfW(Addr) relro_begin = 0, relro_end = 0;
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type == PT_DYNAMIC) dyn = reinterpret_cast<const ElfW(Dyn)*>(base + ph.p_vaddr);
    if (ph.p_type == PT_GNU_RELRO)
      relro_begin = base + ph.p_vaddr, relro_end = relro_begin + ph.p_memsz;
  }
  if (dyn == nullptr) {
    search.error = "libfastrtps has no dynamic section";
    return 1;
  }
  // glibc relocates these entries in place on most targets; some leave them relative.
  auto address = [&](ElfW(Addr) v) { return v < base ? v + base : v; };
  const ElfW(Sym)* symtab = nullptr;
  const char* strtab = nullptr;
  const ElfW(Rela) * tables[2] = {nullptr, nullptr};
  std::size_t sizes[2] = {0, 0};
  bool plt_rela = true;
  for (const ElfW(Dyn)* d = dyn; d->d_tag != DT_NULL; ++d) {
    switch (d->d_tag) {
      case DT_SYMTAB:
        symtab = reinterpret_cast<const ElfW(Sym)*>(address(d->d_un.d_ptr));
        break;
      case DT_STRTAB:
        strtab = reinterpret_cast<const char*>(address(d->d_un.d_ptr));
        break;
      case DT_JMPREL:
        tables[0] = reinterpret_cast<const ElfW(Rela)*>(address(d->d_un.d_ptr));
        break;
      case DT_PLTRELSZ:
        sizes[0] = d->d_un.d_val;
        break;
      case DT_PLTREL:
        plt_rela = d->d_un.d_val == DT_RELA;
        break;
      case DT_RELA:
        tables[1] = reinterpret_cast<const ElfW(Rela)*>(address(d->d_un.d_ptr));
        break;
      case DT_RELASZ:
        sizes[1] = d->d_un.d_val;
        break;
      default:
        break;
    }
  }
  if (symtab == nullptr || strtab == nullptr || !plt_rela) {
    search.error = "libfastrtps: unexpected dynamic section (no symbol table or REL relocations)";
    return 1;
  }
  void* const fn = reinterpret_cast<void*>(&hexapodCachedSyscall);
  for (int t = 0; t < 2; ++t) {
    for (std::size_t i = 0; tables[t] != nullptr && i < sizes[t] / sizeof(ElfW(Rela)); ++i) {
      const ElfW(Rela)& r = tables[t][i];
      const auto type = static_cast<std::uint32_t>(ELF64_R_TYPE(r.r_info));
      if (type != kJumpSlot && type != kGlobDat) continue;
      const ElfW(Sym)& sym = symtab[ELF64_R_SYM(r.r_info)];
      if (std::strcmp(strtab + sym.st_name, "syscall") != 0) continue;
      auto** slot = reinterpret_cast<void**>(base + r.r_offset);
      const auto at = reinterpret_cast<ElfW(Addr)>(slot);
      if (*slot != fn && !redirect(slot, fn, at >= relro_begin && at < relro_end)) {
        search.error =
            std::string("cannot write libfastrtps's syscall slot: ") + std::strerror(errno);
        continue;
      }
      ++search.slots;
    }
  }
  return 1;
}

}  // namespace

extern "C" long hexapodCachedSyscall(long number, ...) {
  if (number == SYS_gettid) {
    if (t_tid == 0) t_tid = ::gettid();  // glibc's gettid() does not go through syscall()
    return t_tid;
  }
  // Six register-sized arguments, as the x86-64 and aarch64 system-call ABIs pass them.
  va_list ap;
  va_start(ap, number);
  const long a1 = va_arg(ap, long), a2 = va_arg(ap, long), a3 = va_arg(ap, long);
  const long a4 = va_arg(ap, long), a5 = va_arg(ap, long), a6 = va_arg(ap, long);
  va_end(ap);
  return ::syscall(number, a1, a2, a3, a4, a5, a6);
}

int enableGettidCache(std::string* why_not) {
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  Search search;
  ::dl_iterate_phdr(&onObject, &search);
  if (why_not != nullptr) {
    if (!search.found_library)
      *why_not = "libfastrtps is not loaded in this process";
    else if (!search.error.empty())
      *why_not = search.error;
    else if (search.slots == 0)
      *why_not = "libfastrtps does not call syscall() through a GOT slot";
    else
      why_not->clear();
  }
  return search.slots;
}

}  // namespace hexapod::recorder
// NOLINTEND(performance-no-int-to-ptr)
