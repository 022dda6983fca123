// IDL subset parser and CDR decoder, checked against payloads serialized by Fast CDR itself
// (the library Fast DDS 2.9's generated types use).
#include <catch2/catch.hpp>

#include <array>
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <vector>

#include "hexapod/telemetry/cdr.hpp"
#include "hexapod/telemetry/idl.hpp"

using namespace hexapod::telemetry;
namespace fc = eprosima::fastcdr;

namespace {

const char* kIdl = R"(
#include "other.idl"
// Test types.
module hexapod {
module test {
  const long N = 3;
  enum Mode { IDLE, RUN, FAULT };
  struct Vec3 {
    double x;  // [m] along X
    double y, z;  // position, units: m
  };
  typedef double Matrix2[2][2];
  struct Base { uint32 stamp_seq; };
  /* the main sample */
  struct Sample : Base {
    @key unsigned long id;
    boolean flag;
    octet o;
    short s;
    long long big;
    float f;        // force, units: N
    @unit("rad") double d[N];
    Vec3 v;
    sequence<float, 8> seq;
    string label;
    Mode mode;
    char c;
    unsigned short us;
    int8 i8;
    uint64 u64;
    Matrix2 m;
    sequence<Vec3> points;
  };
};  // module test
};
)";

std::vector<std::uint8_t> serialize(fc::Cdr::Endianness endian) {
  std::vector<char> buf(1024);
  fc::FastBuffer fb(buf.data(), buf.size());
  fc::Cdr cdr(fb, endian, fc::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  cdr << static_cast<std::uint32_t>(77);                          // Base.stamp_seq
  cdr << static_cast<std::uint32_t>(4000000000u);                  // id
  cdr << true;                                                     // flag
  cdr << static_cast<std::uint8_t>(200);                           // o
  cdr << static_cast<std::int16_t>(-1234);                         // s
  cdr << static_cast<std::int64_t>(-9000000000000LL);              // big
  cdr << 0.1f;                                                     // f
  std::array<double, 3> d{0.1, -2.5e-9, 1.0 / 3.0};
  cdr << d;
  cdr << 1.5 << -2.0 << 0.000123;                                  // v
  std::vector<float> seq{1.0f, 2.5f};
  cdr << seq;
  cdr << std::string("hello \"world\"");
  cdr << static_cast<std::uint32_t>(2);                            // mode FAULT
  cdr << 'Z';
  cdr << static_cast<std::uint16_t>(65000);
  cdr << static_cast<std::int8_t>(-5);
  cdr << static_cast<std::uint64_t>(18000000000000000000ull);
  std::array<std::array<double, 2>, 2> m{{{1, 2}, {3, 4}}};
  cdr << m;
  cdr << static_cast<std::uint32_t>(1) << 7.0 << 8.0 << 9.0;       // points
  const auto* p = reinterpret_cast<const std::uint8_t*>(buf.data());
  return std::vector<std::uint8_t>(p, p + cdr.getSerializedDataLength());
}

idl::Registry registry() {
  idl::Registry reg;
  reg.parse("module hexapod { module other { struct Unused { long a; }; }; };", "other.idl");
  reg.parse(kIdl, "test.idl");
  return reg;
}

}  // namespace

TEST_CASE("IDL subset parses with units from comments and @unit", "[telemetry]") {
  const idl::Registry reg = registry();
  auto s = reg.findStruct("hexapod::test::Sample");
  REQUIRE(s);
  REQUIRE(s->base);
  CHECK(s->fields.size() == 17);
  CHECK(s->fields[0].key);
  CHECK(s->fields[5].unit == "N");
  CHECK(s->fields[6].unit == "rad");
  auto v = reg.findStruct("hexapod::test::Vec3");
  REQUIRE(v);
  CHECK(v->fields[0].unit == "m");
  CHECK(v->fields[1].unit == "m");
  CHECK(v->fields[2].unit == "m");
  const std::string src = reg.sourceFor("hexapod::test::Sample");
  CHECK(src.find("other.idl") < src.find("test.idl"));
}

TEST_CASE("IDL errors name file and line", "[telemetry]") {
  idl::Registry reg;
  try {
    reg.parse("module m {\n struct S {\n  Unknown x;\n };\n};", "bad.idl");
    FAIL("no error");
  } catch (const idl::IdlError& e) {
    CHECK(std::string(e.what()).find("bad.idl:3:") == 0);
  }
  CHECK_THROWS_AS(reg.parse("union U switch (long) { case 1: long a; };", "u.idl"), idl::IdlError);
}

TEST_CASE("CDR decoder reproduces Fast CDR's values exactly", "[telemetry]") {
  const idl::Registry reg = registry();
  CdrDecoder dec(reg.findStruct("hexapod::test::Sample"));
  for (auto endian : {fc::Cdr::LITTLE_ENDIANNESS, fc::Cdr::BIG_ENDIANNESS}) {
    const auto bytes = serialize(endian);
    std::vector<FieldValue> out;
    dec.decode(bytes.data(), bytes.size(), out);
    std::map<std::string, std::string> text;
    for (const auto& f : out) text[f.path] = f.value.text();
    CHECK(text.at("stamp_seq") == "77");
    CHECK(text.at("id") == "4000000000");
    CHECK(text.at("flag") == "true");
    CHECK(text.at("o") == "200");
    CHECK(text.at("s") == "-1234");
    CHECK(text.at("big") == "-9000000000000");
    CHECK(text.at("f") == "0.1");
    CHECK(text.at("d[0]") == "0.1");
    CHECK(text.at("d[1]") == "-2.5e-09");
    CHECK(std::stod(text.at("d[2]")) == 1.0 / 3.0);
    CHECK(text.at("v.x") == "1.5");
    CHECK(text.at("v.z") == "0.000123");
    CHECK(text.at("seq[0]") == "1");
    CHECK(text.at("seq[1]") == "2.5");
    CHECK(text.count("seq[2]") == 0);
    CHECK(text.at("label") == "hello \"world\"");
    CHECK(text.at("mode") == "FAULT");
    CHECK(text.at("c") == "Z");
    CHECK(text.at("us") == "65000");
    CHECK(text.at("i8") == "-5");
    CHECK(text.at("u64") == "18000000000000000000");
    CHECK(text.at("m[1][0]") == "3");
    CHECK(text.at("points[0].y") == "8");
    CHECK(out.size() == 28);
    for (const auto& f : out) {
      if (f.path == "v.y") CHECK(*f.unit == "m");
    }
    // A truncated payload is an error, not garbage.
    std::vector<FieldValue> partial;
    CHECK_THROWS_AS(dec.decode(bytes.data(), bytes.size() - 9, partial), DecodeError);
  }
}

TEST_CASE("stored IDL text builds a decoder", "[telemetry]") {
  const idl::Registry reg = registry();
  auto dec = makeDecoder("hexapod::test::Sample", reg.sourceFor("hexapod::test::Sample"));
  REQUIRE(dec);
  CHECK(dec->root().name == "hexapod::test::Sample");
  CHECK_THROWS(makeDecoder("hexapod::test::Nope", reg.sourceFor("hexapod::test::Sample")));
}

TEST_CASE("the project's idl/ parses, with units from its comments", "[telemetry]") {
  idl::Registry reg;
  reg.parseFile(HEXAPOD_SOURCE_DIR "/idl");
  auto s = reg.findStruct("hexapod::msg::SensorLengths");
  REQUIRE(s);
  CdrDecoder dec(s);
  std::map<std::string, std::string> units;
  for (const auto& c : dec.columns()) units[c.name] = c.unit;
  CHECK(units.at("length_m[5]") == "m");
  CHECK(units.at("header.source_time_ns") == "ns");
  CHECK(units.at("header.source_seq") == "count");
  CHECK(units.at("status[0]").empty());
  CHECK(units.at("all_ok").empty());
  for (const auto& name : reg.structNames()) {
    CHECK_FALSE(reg.sourceFor(name).empty());
    CHECK_NOTHROW(makeDecoder(name, reg.sourceFor(name)));
  }
}
