#include "commands.hpp"

#include "hexapod/kinematics/forward.hpp"
#include "hexapod/kinematics/validate.hpp"
#include "hexapod/kinematics/wrench.hpp"

#include <nlohmann/json.hpp>

#include <cfloat>
#include <cmath>
#include <exception>
#include <stdexcept>

namespace hexapod::kin {
namespace {

using nlohmann::json;

// A request is a handful of small arrays; anything nested deeper is not one of ours.
constexpr int kMaxDepth = 16;

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument(what); }

const json& member(const json& obj, const std::string& key, const std::string& where) {
  const auto it = obj.find(key);
  if (it == obj.end()) bad(where + ": missing \"" + key + "\"");
  return *it;
}

double number(const json& v, const std::string& where) {
  if (!v.is_number()) bad(where + ": expected a number");
  return v.get<double>();
}

std::vector<double> numbers(const json& v, std::size_t n, const std::string& where) {
  if (!v.is_array() || v.size() != n)
    bad(where + ": expected an array of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(number(v[i], where + "[" + std::to_string(i) + "]"));
  return out;
}

Vector6d vector6(const json& v, const std::string& where) {
  const auto a = numbers(v, 6, where);
  Vector6d out;
  for (int i = 0; i < 6; ++i) out(i) = a[static_cast<std::size_t>(i)];
  return out;
}

Eigen::Vector3d vector3(const json& v, const std::string& where) {
  const auto a = numbers(v, 3, where);
  return {a[0], a[1], a[2]};
}

/// Six points of `dims` coordinates (2: z = 0 implied; 3: x, y, z; 0: 2 or 3).
Points6 points(const json& v, int dims, const std::string& where) {
  if (!v.is_array() || v.size() != 6) bad(where + ": expected 6 points");
  Points6 out;
  for (std::size_t n = 0; n < 6; ++n) {
    const json& p = v[n];
    const std::string w = where + "[" + std::to_string(n) + "]";
    const std::size_t k = p.is_array() ? p.size() : 0;
    if ((dims == 2 && k != 2) || (dims == 3 && k != 3) || (dims == 0 && k != 2 && k != 3)) {
      bad(w + (dims == 2   ? ": expected [x, y]"
               : dims == 3 ? ": expected [x, y, z]"
                           : ": expected [x, y] or [x, y, z]"));
    }
    const auto c = numbers(p, k, w);
    out[n] = Eigen::Vector3d(c[0], c[1], k == 3 ? c[2] : 0.0);
  }
  return out;
}

Pose pose(const json& v, const std::string& where) {
  if (!v.is_object()) bad(where + ": expected {\"position\": [x,y,z], \"quaternion\": [w,x,y,z]}");
  Pose p;
  p.position = vector3(member(v, "position", where), where + ".position");
  const auto q = numbers(member(v, "quaternion", where), 4, where + ".quaternion");
  const Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
  const double n = quat.norm();
  if (!(n > 1e-12) || !std::isfinite(n)) bad(where + ".quaternion: zero or not finite");
  p.rotation = quat.normalized();
  return p;
}

LegSet legSet(const json& v, const std::string& where) {
  if (!v.is_object()) bad(where + ": expected {\"base_joints\": ..., \"platform_joints\": ...}");
  LegSet legs;
  legs.base = points(member(v, "base_joints", where), 0, where + ".base_joints");
  legs.platform = points(member(v, "platform_joints", where), 0, where + ".platform_joints");
  checkLegSet(legs, where);
  return legs;
}

SensorGeometry sensorGeometry(const json& v, const std::string& where) {
  if (!v.is_object()) bad(where + ": expected an object");
  const json& layout = member(v, "layout", where);
  if (!layout.is_string()) bad(where + ".layout: expected \"similar\" or \"general\"");
  const std::string name = layout.get<std::string>();
  if (name == "similar") {
    const double mu = number(member(v, "mu", where), where + ".mu");
    const Points6 b = points(member(v, "base_joints", where), 0, where + ".base_joints");
    std::array<Eigen::Vector2d, 6> xy;
    for (int n = 0; n < 6; ++n) {
      if (b[n].z() != 0.0)
        bad(where + ".base_joints[" + std::to_string(n) +
            "]: the similar layout is planar (z must be 0)");
      xy[n] = b[n].head<2>();
    }
    SensorGeometry g = makeSimilarGeometry(mu, xy);
    validateSimilarGeometry(g);
    return g;
  }
  if (name == "general") return makeGeneralGeometry(legSet(v, where));
  bad(where + ".layout: \"" + name + "\" is neither \"similar\" nor \"general\"");
}

json vectorJson(const double* v, int n) {
  json out = json::array();
  for (int i = 0; i < n; ++i) out.push_back(v[i]);
  return out;
}

json poseJson(const Pose& p) {
  const Pose c = p.canonical();
  const double q[4] = {c.rotation.w(), c.rotation.x(), c.rotation.y(), c.rotation.z()};
  return {{"position", vectorJson(c.position.data(), 3)}, {"quaternion", vectorJson(q, 4)}};
}

double finiteOrMax(double v) { return std::isfinite(v) ? v : DBL_MAX; }

/// One output line. Messages may quote request bytes that are not UTF-8: replaced, not thrown.
/// Results are checked finite before (a NaN would print as null).
std::string line(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

std::string errorLine(const std::string& what) { return line({{"error", what}}); }

Vector6d lengths(const json& v, const std::string& where) {
  Vector6d l = vector6(v, where);
  for (int i = 0; i < 6; ++i) {
    if (!(l(i) > 0)) bad(where + "[" + std::to_string(i) + "]: a length must be > 0");
  }
  return l;
}

void requireFinite(const Vector6d& v, const std::string& what) {
  if (!v.allFinite()) throw std::runtime_error(what + " is not finite");
}

std::string fk(const json& req) {
  const SensorGeometry g = sensorGeometry(member(req, "sensors", "request"), "sensors");
  const Vector6d l = lengths(member(req, "lengths", "request"), "lengths");
  std::optional<Pose> near;
  if (const auto n = req.find("near"); n != req.end() && !n->is_null()) near = pose(*n, "near");
  const WorkspaceBox ws = defaultWorkspace(g.legs, l);
  FkResult r;
  if (g.layout == SensorLayout::Similar) {
    const SimilarForwardKinematics solver(g, ws);
    r = solver.solve(l, near);
  } else {
    const GeneralForwardKinematics solver(g.legs, ws);
    r = near ? solver.track(l, *near) : solver.solveGlobal(l);
  }
  if (!r.ok()) return errorLine(toString(r.error));
  json solutions = json::array();
  for (const auto& s : r.solutions) {
    if (!s.pose.position.allFinite() || !s.pose.rotation.coeffs().allFinite() ||
        !std::isfinite(s.residual)) {
      return errorLine("internal: non-finite solution");
    }
    json one = poseJson(s.pose);
    one["residual"] = s.residual;
    solutions.push_back(std::move(one));
  }
  return line({{"solutions", std::move(solutions)},
               {"selected", r.selected},
               {"condition", finiteOrMax(r.condition)}});
}

std::string ik(const json& req) {
  auto s = req.find("sensors");
  if (s == req.end()) s = req.find("legs");
  if (s == req.end()) bad("request: missing \"sensors\"");
  const bool has_layout = s->is_object() && s->contains("layout");
  const SensorGeometry g =
      has_layout ? sensorGeometry(*s, "sensors") : makeGeneralGeometry(legSet(*s, "legs"));
  const Pose p = pose(member(req, "pose", "request"), "pose");
  const Vector6d l = legLengths(g.legs, p);
  requireFinite(l, "lengths");
  return line({{"lengths", vectorJson(l.data(), 6)}});
}

std::string forces(const json& req) {
  const SensorGeometry g = sensorGeometry(member(req, "sensors", "request"), "sensors");
  const LegSet act = legSet(member(req, "actuators", "request"), "actuators");
  const Pose p = pose(member(req, "pose", "request"), "pose");
  const Vector6d fv = vector6(member(req, "virtual_forces", "request"), "virtual_forces");
  Vector6d fa;
  if (!actuatorForcesFromVirtual(act, g.legs, p, fv, fa, 1e12)) {
    const double c = conditionNumber(lengthJacobian(act, p));
    return errorLine("the actuator Jacobian is singular at this pose (condition " +
                     json(finiteOrMax(c)).dump() + ")");
  }
  return line({{"actuator_forces", vectorJson(fa.data(), 6)}});
}

std::string resolution(const json& req) {
  const LegSet legs = legSet(member(req, "legs", "request"), "legs");
  const Pose home = pose(member(req, "home", "request"), "home");
  const Eigen::Vector3d pivot = vector3(member(req, "pivot", "request"), "pivot");
  const Vector6d steps = vector6(member(req, "steps", "request"), "steps");
  const Vector6d l0 = legLengths(legs, home);
  Eigen::Matrix<double, 6, 6> table;  // rows legs, columns steps
  for (int i = 0; i < 6; ++i) {
    Pose moved = home;
    if (i < 3) {
      moved.position(i) += steps(i);
    } else {
      const Eigen::Quaterniond q(Eigen::AngleAxisd(steps(i), Eigen::Vector3d::Unit(i - 3)));
      moved = rotateAboutPivot(home, q, pivot);
    }
    table.col(i) = legLengths(legs, moved) - l0;
  }
  if (!table.allFinite()) throw std::runtime_error("table is not finite");
  json rows = json::array();
  for (int n = 0; n < 6; ++n) {
    const Vector6d row = table.row(n).transpose();
    rows.push_back(vectorJson(row.data(), 6));
  }
  return line({{"table", std::move(rows)}});
}

/// Parses one request; a syntax error or a too deep document names the byte where it is.
json parseRequest(const std::string& text) {
  const json::parser_callback_t depth_limit = [](int depth, json::parse_event_t, json&) {
    if (depth > kMaxDepth)
      throw std::invalid_argument("request nested deeper than " + std::to_string(kMaxDepth) +
                                  " levels");
    return true;
  };
  try {
    return json::parse(text, depth_limit);
  } catch (const json::exception& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line 1, column 7: ..."
    const std::string what = e.what();
    const auto k = what.find("] ");
    throw std::invalid_argument("malformed JSON: " +
                                (k == std::string::npos ? what : what.substr(k + 2)));
  }
}

}  // namespace

bool isCommand(const std::string& c) {
  return c == "fk" || c == "ik" || c == "forces" || c == "resolution";
}

std::string handleRequest(const std::string& command, const std::string& text) {
  try {
    std::size_t k = 0;
    while (k < text.size() && (text[k] == ' ' || text[k] == '\t' || text[k] == '\r')) ++k;
    if (k == text.size()) return errorLine("empty request");
    const json req = parseRequest(text);
    if (!req.is_object()) return errorLine("request: expected a JSON object");
    if (command == "fk") return fk(req);
    if (command == "ik") return ik(req);
    if (command == "forces") return forces(req);
    if (command == "resolution") return resolution(req);
    return errorLine("unknown subcommand '" + command + "'");
  } catch (const std::exception& e) {
    return errorLine(e.what());
  } catch (...) {
    return errorLine("unknown error");
  }
}

}  // namespace hexapod::kin
