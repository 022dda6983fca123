// hexapod-console's logic without DDS: frames built from samples (the user-frame pose from the
// 1 kHz estimate, names, health ages, NaN), the decimation, the session token and the page's
// commands parsed into HexapodCommand fields.
#include "console_core.hpp"
#include "hexapod/config/geometry_config.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <set>

using namespace hexapod;
using namespace hexapod::console;
using Catch::Matchers::Contains;

namespace {

const HexapodGeometry& geometry() {
  static const HexapodGeometry g =
      loadGeometry(std::string(HEXAPOD_DEPLOY_DIR_FOR_TESTS) + "/geometry/example.pbtxt");
  return g;
}

msg::PlatformPose toMsg(const Pose& p) {
  msg::PlatformPose m;
  m.position_m({p.position.x(), p.position.y(), p.position.z()});
  const auto q = p.canonical().rotation;
  m.quaternion({q.w(), q.x(), q.y(), q.z()});
  return m;
}

trajectory::UserPose user(double x_um, double y_um, double z_um, double rx_as, double ry_as,
                          double rz_as) {
  trajectory::UserPose u;
  u.translation = Eigen::Vector3d(x_um, y_um, z_um) / kUm;
  u.rotation = Eigen::Vector3d(rx_as, ry_as, rz_as) / kArcsec;
  return u;
}

constexpr std::uint64_t kNow = 1797705601000000000ull;

}  // namespace

TEST_CASE("the frame's estimated pose is the PlatformState in the user frame, um and arcsec",
          "[console][frame]") {
  const auto& g = geometry();
  Latest l;
  const trajectory::UserFrame frame(g.home, g.pivot);
  msg::PlatformState s;
  s.pose(toMsg(frame.toBase(user(60, -40, 25, 0, 4, 12))));
  s.valid(true);
  s.header().source_time_ns(kNow - 2000000);
  l.state = s;
  const Json f = buildFrame(l, g, 7, kNow, 1.0);
  CHECK(f.at("type") == "frame");
  CHECK(f.at("seq") == 7);
  const Json& u = f.at("pose").at("user");
  CHECK(u.at("x_um").get<double>() == Approx(60).margin(1e-6));
  CHECK(u.at("y_um").get<double>() == Approx(-40).margin(1e-6));
  CHECK(u.at("z_um").get<double>() == Approx(25).margin(1e-6));
  CHECK(u.at("rx_arcsec").get<double>() == Approx(0).margin(1e-6));
  CHECK(u.at("ry_arcsec").get<double>() == Approx(4).margin(1e-6));
  CHECK(u.at("rz_arcsec").get<double>() == Approx(12).margin(1e-6));
  CHECK(f.at("pose").at("source_time_ns") == kNow - 2000000);
  CHECK(f.at("pose").at("valid") == true);
  CHECK_FALSE(f.contains("status"));  // none received yet
}

TEST_CASE("the frame uses the status's pivot once a status has arrived", "[console][frame]") {
  const auto& g = geometry();
  const Eigen::Vector3d pivot = g.pivot + Eigen::Vector3d(0.3, 0, 0);  // off the z axis
  const trajectory::UserFrame frame(g.home, pivot);
  Latest l;
  msg::PlatformState s;
  s.pose(toMsg(frame.toBase(user(0, 0, 0, 0, 0, 3600))));  // 1 deg about z through the pivot
  l.state = s;
  msg::HexapodStatus st;
  st.pivot_m({pivot.x(), pivot.y(), pivot.z()});
  st.state(msg::HEXAPOD_ENABLED_IDLE);
  l.status = st;
  l.status_recv_ns = kNow - 500000000;
  const Json f = buildFrame(l, g, 1, kNow, 1.0);
  CHECK(f.at("pose").at("user").at("rz_arcsec").get<double>() == Approx(3600).margin(1e-6));
  CHECK(std::abs(f.at("pose").at("user").at("x_um").get<double>()) < 1e-6);
  CHECK(f.at("status").at("state") == "HEXAPOD_ENABLED_IDLE");
  CHECK(f.at("status").at("age_s").get<double>() == Approx(0.5));
  // With the geometry's pivot the same pose would have a translation: the pivot matters.
  l.status.reset();
  const Json g2 = buildFrame(l, g, 2, kNow, 1.0);
  CHECK(std::abs(g2.at("pose").at("user").at("x_um").get<double>()) +
            std::abs(g2.at("pose").at("user").at("y_um").get<double>()) >
        1);
}

TEST_CASE("state, ack and lifecycle names are the IDL's", "[console][frame]") {
  CHECK(std::string(stateName(msg::HEXAPOD_ENABLED_IDLE)) == "HEXAPOD_ENABLED_IDLE");
  CHECK(std::string(stateName(msg::HEXAPOD_FAULT)) == "HEXAPOD_FAULT");
  CHECK(std::string(resultName(msg::ACK_REJECTED)) == "ACK_REJECTED");
  CHECK(std::string(kindName(msg::CMD_MOVE_RELATIVE)) == "CMD_MOVE_RELATIVE");
  CHECK(std::string(lifecycleName(msg::STATE_ENABLED)) == "STATE_ENABLED");
}

TEST_CASE("health entries carry their age and go stale", "[console][frame]") {
  Latest l;
  msg::Health h;
  h.service("controller");
  h.state(msg::STATE_ENABLED);
  h.loop_rate_hz(999.5);
  l.health["controller"] = HealthEntry{h, kNow - 200000000};
  h.service("encoder_io");
  l.health["encoder_io"] = HealthEntry{h, kNow - 3000000000ull};
  const Json f = buildFrame(l, geometry(), 1, kNow, 1.0);
  REQUIRE(f.at("health").size() == 2);
  const Json& c = f.at("health").at(0);
  CHECK(c.at("service") == "controller");
  CHECK(c.at("state") == "STATE_ENABLED");
  CHECK(c.at("age_s").get<double>() == Approx(0.2));
  CHECK(c.at("stale") == false);
  CHECK(f.at("health").at(1).at("stale") == true);
}

TEST_CASE("acks are numbered in arrival order and the newest 16 kept", "[console][frame]") {
  Latest l;
  for (int i = 1; i <= 20; ++i) {
    msg::CommandAck a;
    a.command_id(1000 + i);
    a.result(i == 20 ? msg::ACK_REJECTED : msg::ACK_COMPLETED);
    a.reason(i == 20 ? "outside the workspace" : "");
    l.addAck(a, msg::CMD_MOVE_ABSOLUTE, kNow);
  }
  REQUIRE(l.acks.size() == Latest::kMaxAcks);
  CHECK(l.acks.front().n == 5);
  const Json f = buildFrame(l, geometry(), 1, kNow, 1.0);
  const Json& last = f.at("acks").back();
  CHECK(last.at("n") == 20);
  CHECK(last.at("command_id") == "1020");  // a string: 64-bit ids do not fit a JS number
  CHECK(last.at("kind") == "CMD_MOVE_ABSOLUTE");
  CHECK(last.at("result") == "ACK_REJECTED");
  CHECK(last.at("reason") == "outside the workspace");
}

TEST_CASE("a broken sample gives null, never a JSON that does not parse", "[console][frame]") {
  Latest l;
  msg::PlatformState s;
  s.pose().position_m({NAN, 0, INFINITY});
  s.pose().quaternion({1, 0, 0, 0});
  l.state = s;
  msg::SensorLengths sl;
  sl.length_m({NAN, 1, 1, 1, 1, 1});
  l.sensors = sl;
  const std::string text = buildFrame(l, geometry(), 1, kNow, 1.0).dump();
  const Json back = Json::parse(text);
  CHECK(back.at("pose").at("base").at("position_m").at(0).is_null());
  CHECK(back.at("sensors").at("length_m").at(0).is_null());
}

TEST_CASE("loop latency: the newest and the largest since the last frame", "[console][frame]") {
  Latest l;
  msg::ActuatorCommand c;
  c.header().source_time_ns(kNow);
  l.addLatency(c, kNow + 300000);
  l.addLatency(c, kNow + 900000);
  l.addLatency(c, kNow + 400000);
  CHECK(l.latency_us == Approx(400));
  CHECK(l.latency_max_us == Approx(900));
  l.addLatency(c, kNow - 5);  // a clock step backwards is not a latency
  CHECK(l.latency_us == Approx(400));
}

TEST_CASE("decimation: at most one frame per period, no burst after a stall",
          "[console][decimation]") {
  Decimator d(30);
  int due = 0;
  for (int ms = 0; ms < 1000; ++ms) due += d.due(ms * 1e-3) ? 1 : 0;
  CHECK(due >= 30);
  CHECK(due <= 31);
  // A 2 s stall: one frame, then the rate again.
  int after = 0;
  for (int ms = 3000; ms < 3100; ++ms) after += d.due(ms * 1e-3) ? 1 : 0;
  CHECK(after >= 3);
  CHECK(after <= 4);
  CHECK(d.period() == Approx(1.0 / 30));
  CHECK_THROWS_AS(Decimator(0), std::invalid_argument);
  CHECK_THROWS_AS(Decimator(NAN), std::invalid_argument);
  CHECK_THROWS_AS(Decimator(5000), std::invalid_argument);
}

TEST_CASE("session tokens: 128 random bits in hex, compared whole", "[console][token]") {
  const std::string a = makeToken(), b = makeToken();
  CHECK(a.size() == 32);
  CHECK(a.find_first_not_of("0123456789abcdef") == std::string::npos);
  CHECK(a != b);
  CHECK(tokenEquals(a, a));
  CHECK_FALSE(tokenEquals(a, b));
  CHECK_FALSE(tokenEquals(a, a.substr(0, 31)));
  CHECK_FALSE(tokenEquals(a, a + "0"));
  CHECK_FALSE(tokenEquals("", ""));  // no token is never a session
  CHECK_FALSE(tokenEquals(a, ""));
}

TEST_CASE("request targets: path and query parameters", "[console][token]") {
  CHECK(targetPath("/ws?token=abc") == "/ws");
  CHECK(targetPath("/") == "/");
  CHECK(queryParam("/ws?token=ab%31c&x=1", "token") == std::optional<std::string>("ab1c"));
  CHECK(queryParam("/ws?x=1&token=zz", "token") == std::optional<std::string>("zz"));
  CHECK(queryParam("/ws?x=1", "token") == std::nullopt);
  CHECK(queryParam("/ws", "token") == std::nullopt);
  CHECK(queryParam("/ws?token=", "token") == std::optional<std::string>(""));
  CHECK(queryParam("/ws?token=%zz", "token") == std::optional<std::string>("%zz"));
  CHECK(consoleUrl("127.0.0.1", 8080, "ab") == "http://127.0.0.1:8080/?token=ab");
}

TEST_CASE("page commands become HexapodCommand fields in SI", "[console][command]") {
  const Json j = Json::parse(R"({"type":"command","kind":"move","target":
      {"x_um":60,"y_um":-40,"z_um":25,"rx_arcsec":0,"ry_arcsec":4,"rz_arcsec":12}})");
  const auto c = parseCommand(j, kNow, 5);
  CHECK(c.kind() == msg::CMD_MOVE_ABSOLUTE);
  CHECK(c.target().translation_m()[0] == Approx(60e-6));
  CHECK(c.target().translation_m()[1] == Approx(-40e-6));
  CHECK(c.target().translation_m()[2] == Approx(25e-6));
  CHECK(c.target().rotation_rad()[1] == Approx(4 / kArcsec));
  CHECK(c.target().rotation_rad()[2] == Approx(12 / kArcsec));
  CHECK(c.send_time_ns() == kNow);
  CHECK(c.valid_until_ns() == kNow + 5000000000ull);
  CHECK(c.command_id() == 0);  // the TCS client's to fill

  const auto r =
      parseCommandText(R"({"kind":"move","relative":true,"target":{"z_um":-3}})", kNow, 5);
  CHECK(r.kind() == msg::CMD_MOVE_RELATIVE);
  CHECK(r.target().translation_m()[0] == 0);
  CHECK(r.target().translation_m()[2] == Approx(-3e-6));

  const std::pair<const char*, msg::CommandKind> kinds[] = {
      {"enable", msg::CMD_ENABLE}, {"disable", msg::CMD_DISABLE},
      {"home", msg::CMD_HOME},     {"stop", msg::CMD_STOP},
      {"abort", msg::CMD_ABORT},   {"clear_fault", msg::CMD_CLEAR_FAULT}};
  for (const auto& [name, kind] : kinds)
    CHECK(parseCommand(Json{{"kind", name}}, kNow, 5).kind() == kind);
}

TEST_CASE("malformed page commands are refused naming the field", "[console][command][fault]") {
  auto refused = [](const std::string& text) {
    try {
      parseCommandText(text, kNow, 5);
    } catch (const CommandError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK_THAT(refused("{"), Contains("not JSON"));
  CHECK_THAT(refused("[1,2]"), Contains("JSON object"));
  CHECK_THAT(refused(R"({"type":"command"})"), Contains("kind: missing"));
  CHECK_THAT(refused(R"({"kind":"launch"})"), Contains("unknown 'launch'"));
  CHECK_THAT(refused(R"({"kind":"move"})"), Contains("target: missing"));
  CHECK_THAT(refused(R"({"kind":"move","target":{"x_um":"5"}})"), Contains("target.x_um"));
  CHECK_THAT(refused(R"({"kind":"move","target":{"x_mm":5}})"), Contains("unknown axis"));
  CHECK_THAT(refused(R"({"kind":"move","target":{"z_um":1e300}})"), Contains("not a pose"));
  CHECK_THAT(refused(R"({"kind":"move","target":{"rx_arcsec":1e7}})"), Contains("target.rx"));
  CHECK_THAT(refused(R"({"kind":"move","relative":"yes","target":{}})"), Contains("relative"));
  // Outside this hexapod's workspace but a pose: the planner's to refuse, with its reason.
  CHECK(refused(R"({"kind":"move","target":{"x_um":500000}})") == "accepted");
  const Json r = refusalJson("move", "read-only");
  CHECK(r.at("type") == "refused");
  CHECK(r.at("reason") == "read-only");
}
