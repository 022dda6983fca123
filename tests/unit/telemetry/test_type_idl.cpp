// TypeDecoder::idl() and the columns' types: a type stored as TypeObjects comes back as IDL text
// an IDL reader can take (MCAP omgidl schemas): named types defined once, before their use, in
// their modules (as the stored names have them); arrays, sequences and bounded strings inline.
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
  decodertest::Everything registers;  // fastddsgen -typeobject: the constructor registers them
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
  // Names as stored: the nested types without their module (Fast DDS 2.9's generated
  // TypeObjects), the topic type with it.
  CHECK(count(idl, "module decodertest {\n  struct Everything {\n") == 1);
  for (const char* line :
       {"enum Mode {\n  IDLE,\n  RUN,\n  FAULT\n};\n", "struct Vec3 {\n  double x_m;\n",
        "typedef double Matrix2[2][2];\n", "    octet o;\n", "    unsigned short us;\n",
        "    long long big;\n", "    double angle_rad[3];\n", "    Vec3 v;\n",
        "    sequence<float, 8> seq;\n", "    sequence<Vec3> points;\n", "    string<8> tag;\n",
        "    Mode modes[2];\n", "    char c;\n", "    Matrix2 m;\n", "    string<4> names[2];\n",
        // An unbounded string comes back with Fast DDS's default bound.
        "    string<255> label;\n"}) {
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
  CHECK(cols["mode"].type == "Mode");
  CHECK(cols["points[].y_m"].type == "double");
  CHECK(cols["big"].type == "long long");
}

TEST_CASE("a project type as IDL: every type once, before its use", "[telemetry][decoder][idl]") {
  const std::string idl = loaded("hexapod::msg::PlatformState")->idl();
  INFO(idl);
  // Fast DDS 2.9's generated TypeObjects name the nested types without their modules (stored
  // as "SampleHeader"), so those come out at global scope; the topic type keeps hexapod::msg.
  CHECK(count(idl, "module hexapod {\n  module msg {\n    struct PlatformState {\n") == 1);
  CHECK(count(idl, "struct SampleHeader {") == 1);
  CHECK(count(idl, "struct PlatformPose {") == 1);
  CHECK(count(idl, "enum EstimateSource {") == 1);
  CHECK(count(idl, "      SampleHeader header;\n") == 1);
  CHECK(count(idl, "  double quaternion[4];\n") == 1);
  CHECK(count(idl, "      string<120> reason;\n") == 1);
  CHECK(idl.find("struct SampleHeader") < idl.find("struct PlatformState"));
  CHECK(idl.find("enum EstimateSource") < idl.find("struct PlatformState"));
  CHECK(count(idl, "{") == count(idl, "}"));
}
