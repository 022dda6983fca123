#pragma once
// spdlog to the console (stderr) and to <log_dir>/<name>.log; becomes the default logger.
#include <spdlog/spdlog.h>

#include <memory>
#include <string>

namespace hexapod::dds {

/// `log_dir` empty: console only. Creates the directory. `level`: spdlog level name.
std::shared_ptr<spdlog::logger> setupLogging(const std::string& name, const std::string& log_dir,
                                             const std::string& level = "info");

}  // namespace hexapod::dds
