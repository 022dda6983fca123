#pragma once
// The security tests' PKI (make_pki.sh): made once under the build tree by the first test
// process that needs it, under a lock so parallel ctest processes wait instead of racing, and
// remade when the tool, the templates or the script are newer than it.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace hexapod::security::test {

inline std::string pkiDir() {
  namespace fs = std::filesystem;
  const fs::path dir = HEXAPOD_TEST_PKI;
  const fs::path stamp = dir / "ready";
  fs::create_directories(dir.parent_path());
  const std::string lock_file = dir.string() + ".lock";
  const int fd = ::open(lock_file.c_str(), O_CREAT | O_RDWR, 0600);
  if (fd < 0 || ::flock(fd, LOCK_EX) != 0) throw std::runtime_error("cannot lock " + lock_file);
  bool fresh = fs::exists(stamp);
  const fs::path src = HEXAPOD_SOURCE_DIR;
  for (const fs::path& input :
       {fs::path(HEXAPOD_PKI_TOOL), fs::path(HEXAPOD_MAKE_PKI),
        src / "deploy/security/governance.xml", src / "deploy/security/permissions.xml.in"})
    if (fresh && fs::last_write_time(input) > fs::last_write_time(stamp)) fresh = false;
  if (!fresh) {
    // Appended piecewise: GCC 12's -Warray-bounds misfires on a chain of operator+.
    std::string cmd = HEXAPOD_MAKE_PKI;
    for (const std::string& part :
         {std::string(HEXAPOD_PKI_TOOL), dir.string(), std::string("&& touch"), stamp.string()})
      cmd.append(" ").append(part);
    if (std::system(cmd.c_str()) != 0) {
      ::close(fd);
      throw std::runtime_error("make_pki.sh failed: " + cmd);
    }
  }
  ::close(fd);
  return dir.string();
}

}  // namespace hexapod::security::test
