#include "hexapod/cli/app.hpp"

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <sstream>

using namespace hexapod::cli;
using Catch::Matchers::Contains;

namespace {
struct Tool {
  CLI::App app{"Design tools.\nSecond line.", "hexapod-x"};
  std::string file;
  double z = 0;
  Tool() {
    applyConventions(app);
    app.add_option("--config", file, "Geometry file")->type_name("FILE");
    auto* w = app.add_subcommand("workspace", "The -reachable workspace");
    w->add_option("geometry", file, "Geometry file")->type_name("FILE");
    addQuantity(*w, "--z", z, Dimension::Length, "Height", {0, -1, 1, "mm"});
    app.add_subcommand("loads", "Leg forces");
  }
};

std::string shell(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[512];
  while (fgets(buf, sizeof buf, p)) out += buf;
  CHECK(pclose(p) == 0);
  return out;
}
}  // namespace

TEST_CASE("the man page lists every option of every command, roff-escaped", "[cli][docs]") {
  Tool t;
  std::ostringstream out, err;
  REQUIRE(parse(t.app, {"--generate-man"}, {out, err}) == 0);
  const std::string m = out.str();
  CHECK(m == manPage(t.app));
  CHECK_THAT(
      m, Contains(".TH \"HEXAPOD\\-X\" \"1\"") && Contains("hexapod\\-x \\- Design tools.") &&
             Contains("\\-\\-config \\fIFILE\\fR") && Contains(".SS \"hexapod\\-x workspace\"") &&
             Contains("The \\-reachable") && Contains("\\-\\-z") && Contains("default: 0mm"));
  CHECK_THAT(m, !Contains("generate"));
}

TEST_CASE("the bash completion completes commands, options and files", "[cli][docs]") {
  Tool t;
  const std::string script = bashCompletion(t.app);
  const std::string path = "test_cli_completion.bash";
  std::ofstream(path) << script;
  const auto complete = [&](const std::string& words) {
    return shell("bash -c 'source " + path + "; COMP_WORDS=(" + words +
                 "); COMP_CWORD=$((${#COMP_WORDS[@]}-1)); _hexapod_x; echo ${COMPREPLY[@]}'");
  };
  CHECK(complete("hexapod-x wo") == "workspace\n");
  CHECK(complete("hexapod-x workspace --") == "--help --z\n");
  CHECK_THAT(complete("hexapod-x workspace test_cli_comp"), Contains("test_cli_completion.bash"));
  CHECK(complete("hexapod-x loads test_cli_comp") == "\n");  // loads takes no file
  CHECK_THAT(complete("hexapod-x --"), Contains("--config") && Contains("--version"));
  CHECK_THAT(complete("hexapod-x --config test_cli_comp"), Contains("test_cli_completion.bash"));
  std::remove(path.c_str());
}
