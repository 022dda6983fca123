// The recording browser's reads (recordings.hpp): what it lists, and the requests it refuses
// with a reason (answered 400) before reading anything. Plotting a real recording is checked
// in the browser test (console_browser, with the recorder's file of a move).
#include "recordings.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

using namespace hexapod::console;
using Catch::Matchers::Contains;

namespace {

std::string scratch() {
  const auto d =
      std::filesystem::temp_directory_path() / ("console-recordings-" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d / "sub");
  std::ofstream(d / "a.hxr") << "HXR1";
  std::ofstream(d / "sub" / "b.hxr") << "HXR1xyz";
  return d.string();
}

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const RecordingRequestError& e) {
    return e.what();
  }
  return "answered";
}

}  // namespace

TEST_CASE("the recording browser lists the folder's files with sizes", "[console][recordings]") {
  const auto dir = scratch();
  const auto j = listRecordings(dir);
  REQUIRE(j.at("files").size() == 2);
  std::map<std::string, std::uint64_t> sizes;
  for (const auto& f : j.at("files")) sizes[f.at("name")] = f.at("size_bytes");
  CHECK(sizes.at("a.hxr") == 4);
  CHECK(sizes.at("sub/b.hxr") == 7);
  CHECK(listRecordings(dir + "/nonexistent").at("files").empty());
}

TEST_CASE("the recording browser refuses names outside its folder and files not there",
          "[console][recordings][fault]") {
  const auto dir = scratch();
  CHECK_THAT(refusal([&] { recordingTopics(dir, "../etc/passwd"); }),
             Contains("not a name under the recordings folder"));
  CHECK_THAT(refusal([&] { recordingTopics(dir, "/etc/passwd"); }),
             Contains("not a name under the recordings folder"));
  CHECK_THAT(refusal([&] { recordingFields(dir, "nope.hxr", "hexapod/PlatformState"); }),
             Contains("no recording 'nope.hxr'"));
  CHECK_THAT(refusal([&] { recordingSeries(dir, "", "t", "f", 100); }), Contains("no file"));
  CHECK_THAT(refusal([&] { recordingTopics("", "a.hxr"); }), Contains("no recordings_dir"));
  // A file that is there but holds no sample of the topic.
  CHECK_THAT(refusal([&] { recordingSeries(dir, "a.hxr", "hexapod/PlatformState", "x", 100); }),
             Contains("no sample of topic 'hexapod/PlatformState'"));
}
