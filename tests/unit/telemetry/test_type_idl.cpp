// TypeDecoder::idl() and the columns' types: a type stored as TypeObjects comes back as IDL text
// an IDL reader can take (MCAP omgidl schemas): named types defined once, before their use, in
// their modules; arrays, sequences and bounded strings inline.
#include <catch2/catch.hpp>

#include <map>
#include <string>

#include <hexapod/idl/register_types.hpp>

#include "DecoderTestPubSubTypes.h"
#include "hexapod/telemetry/type_decoder.hpp"

using namespace hexapod::telemetry;

namespace {

std::unique_ptr<TypeDecoder> loaded(const std::string& name) {
  hexapod::idl::registerAllTypes();
  decodertest::EverythingPubSubType registers_everything;  // its TypeObjects, with -typeobject
  pb::TypeDefinition def;
  std::string why;
  const bool described = describeType(name, def, &why);
  INFO(why);
  REQUIRE(described);
  return TypeDecoder::load(def);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("a stored type comes back as IDL, dependencies first", "[telemetry][decoder][idl]") {
  const auto dec = loaded("decodertest::Everything");
  const std::string idl = dec->idl();
  INFO(idl);
  CHECK(idl.rfind("module decodertest {\n", 0) == 0);
  for (const char* line :
       {"  enum Mode {\n    IDLE,\n    RUN,\n    FAULT\n  };\n",
        "  struct Vec3 {\n    double x_m;\n", "  typedef double Matrix2[2][2];\n", "    octet o;\n",
        "    unsigned short us;\n", "    long long big;\n", "    double angle_rad[3];\n",
        "    decodertest::Vec3 v;\n", "    sequence<float, 8> seq;\n",
        "    sequence<decodertest::Vec3> points;\n", "    string<8> tag;\n",
        "    decodertest::Mode modes[2];\n", "    char c;\n", "    decodertest::Matrix2 m;\n",
        "    string<4> names[2];\n"}) {
    CHECK(count(idl, line) == 1);
  }
  // Each named type once, before the struct that uses it; the modules closed at the end.
  CHECK(count(idl, "struct Vec3 {") == 1);
  CHECK(idl.find("enum Mode") < idl.find("struct Everything"));
  CHECK(idl.find("struct Vec3") < idl.find("struct Everything"));
  CHECK(idl.find("typedef double Matrix2") < idl.find("struct Everything"));
  CHECK(idl.substr(idl.size() - 3) == "};\n");
  CHECK(count(idl, "{") == count(idl, "}"));

  std::map<std::string, TypeDecoder::Column> cols;
  for (const auto& c : dec->columns()) cols[c.name] = c;
  CHECK(cols["angle_rad[1]"].type == "double");
  CHECK(cols["tag"].type == "string<8>");
  CHECK(cols["mode"].type == "decodertest::Mode");
  CHECK(cols["points[].y_m"].type == "double");
  CHECK(cols["big"].type == "long long");
}

TEST_CASE("a project type as IDL: nested modules, included types once",
          "[telemetry][decoder][idl]") {
  const std::string idl = loaded("hexapod::msg::PlatformState")->idl();
  INFO(idl);
  CHECK(idl.rfind("module hexapod {\n  module msg {\n", 0) == 0);
  CHECK(count(idl, "module hexapod {") == 1);  // one module block: every type is in hexapod::msg
  CHECK(count(idl, "struct SampleHeader {") == 1);
  CHECK(count(idl, "struct PlatformPose {") == 1);
  CHECK(count(idl, "enum EstimateSource {") == 1);
  CHECK(count(idl, "      hexapod::msg::SampleHeader header;\n") == 1);
  CHECK(count(idl, "      double quaternion[4];\n") == 1);
  CHECK(count(idl, "      string<120> reason;\n") == 1);
  CHECK(idl.find("struct SampleHeader") < idl.find("struct PlatformState"));
  CHECK(idl.find("enum EstimateSource") < idl.find("struct PlatformState"));
}
