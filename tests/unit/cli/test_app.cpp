#include "hexapod/cli/app.hpp"

#include <catch2/catch.hpp>
#include <sstream>

using namespace hexapod::cli;
using Catch::Matchers::Contains;

namespace {
struct Tool {
  CLI::App app{"A test tool", "tool"};
  int domain = -1;
  double elevation = M_PI / 2;
  double hold = 1.0;
  std::string out;
  Tool() {
    applyConventions(app);
    addDomain(app, domain);
    auto* loads = app.add_subcommand("loads", "Leg forces");
    addQuantity(*loads, "--elevation", elevation, Dimension::Angle, "Telescope elevation",
                {0, 0, M_PI / 2, "deg"});
    addQuantity(app, "--hold", hold, Dimension::Time, "Hold time", {0, 0, 3600, "s"});
    app.add_option("--out-dir", out, "Output folder")->type_name("DIR");
    app.add_subcommand("joint-angles", "Joint angles");
  }
  std::optional<int> run(std::vector<std::string> args) {
    err.str("");
    out_s.str("");
    return parse(app, std::move(args), {out_s, err});
  }
  std::ostringstream out_s, err;
};
}  // namespace

TEST_CASE("help goes to stdout, exit 0, every option described", "[cli][app]") {
  Tool t;
  REQUIRE(t.run({"--help"}) == 0);
  CHECK_THROWS(t.app.get_option("--generate-man"));  // hidden: not an option at all
  CHECK_THAT(t.out_s.str(), Contains("--domain") && Contains("DDS domain id") &&
                                Contains("--hold") && Contains("Hold time") && Contains("loads"));
  CHECK(t.err.str().empty());
  Tool u;
  REQUIRE(u.run({"loads", "--help"}) == 0);
  CHECK_THAT(u.out_s.str(), Contains("--elevation") && Contains("deg"));
}

TEST_CASE("the version flag prints the project version", "[cli][app]") {
  Tool t;
  REQUIRE(t.run({"--version"}) == 0);
  CHECK(t.out_s.str() == std::string("tool ") + version() + "\n");
}

TEST_CASE("values land in SI; nothing given keeps the default", "[cli][app]") {
  Tool t;
  REQUIRE_FALSE(t.run({"--domain", "7", "--hold", "2min", "loads", "--elevation", "30deg"}));
  CHECK(t.domain == 7);
  CHECK(t.hold == Approx(120));
  CHECK(t.elevation == Approx(M_PI / 6));
  Tool u;
  REQUIRE_FALSE(u.run({}));
  CHECK(u.domain == -1);
  CHECK(u.hold == 1.0);
}

TEST_CASE("usage errors exit 2 and name the option and what is accepted", "[cli][app]") {
  Tool t;
  CHECK(t.run({"--domain", "-5"}) == kExitUsage);
  CHECK_THAT(t.err.str(), Contains("--domain") && Contains("232"));
  CHECK(t.run({"--domain", "12a"}) == kExitUsage);
  CHECK_THAT(t.err.str(), Contains("--domain"));
  CHECK(t.run({"--hold", "1m"}) == kExitUsage);
  CHECK_THAT(t.err.str(), Contains("--hold") && Contains("length unit") && Contains("s, ms"));
  CHECK(t.run({"--hold", "10"}) == kExitUsage);
  CHECK_THAT(t.err.str(), Contains("missing unit"));
  CHECK(t.run({"loads", "--elevation", "100deg"}) == kExitUsage);
  CHECK_THAT(t.err.str(),
             Contains("--elevation") && Contains("out of range") && Contains("0deg to 90deg"));
  CHECK_THAT(t.err.str(), Contains("tool loads --help"));
}

TEST_CASE("a misspelt option or command gets the closest valid one", "[cli][app]") {
  Tool t;
  CHECK(t.run({"--domian", "5"}) == kExitUsage);
  CHECK_THAT(t.err.str(), Contains("unknown option '--domian'") && Contains("'--domain'"));
  CHECK(t.run({"lods"}) == kExitUsage);
  CHECK_THAT(t.err.str(), Contains("unknown command 'lods'") && Contains("'loads'"));
  CHECK(t.run({"loads", "--elevaton=30deg"}) == kExitUsage);
  CHECK_THAT(t.err.str(), Contains("'--elevation'"));
  Tool v;  // an option's value is not taken for a misspelt command
  CHECK(v.run({"--domain", "5", "--hold", "2s", "lods"}) == kExitUsage);
  CHECK_THAT(v.err.str(),
             Contains("unknown command 'lods'") && !Contains("'5'") && !Contains("'2s'"));
  Tool m;  // an option of another command is misplaced, not unknown
  CHECK(m.run({"joint-angles", "--elevation", "30deg"}) == kExitUsage);
  CHECK_THAT(m.err.str(), Contains("'--elevation' is not an option of 'tool joint-angles'") &&
                              Contains("it belongs to 'tool loads'"));
  Tool w;
  CHECK(w.run({"--domian", "5", "jump"}) == kExitUsage);
  CHECK_THAT(w.err.str(),
             Contains("'--domain'") && !Contains("'5'") && Contains("unknown command 'jump'"));
  CHECK(t.run({"jump"}) == kExitUsage);
  CHECK_THAT(t.err.str(), Contains("unknown command 'jump'") && Contains("commands: loads"));
  CHECK(t.run({"--zzzzzz"}) == kExitUsage);
  CHECK_THAT(t.err.str(), !Contains("did you mean"));
}

TEST_CASE("closest() ranks by edit distance and knows prefixes", "[cli][app]") {
  CHECK(editDistance("kitten", "sitting") == 3);
  CHECK(editDistance("", "abc") == 3);
  CHECK(editDistance("Topic", "topic") == 1);
  const std::vector<std::string> c = {"--domain", "--profile", "--hold", "--help"};
  CHECK(closest("--domian", c) == std::vector<std::string>{"--domain"});
  CHECK(closest("--prof", c).front() == "--profile");
  CHECK(closest("--DOMAIN", c).front() == "--domain");
  CHECK(closest("--xyzzyq", c).empty());
}
