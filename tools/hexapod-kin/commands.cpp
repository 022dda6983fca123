#include "commands.hpp"

#include "hexapod/kinematics/forward.hpp"
#include "hexapod/kinematics/validate.hpp"
#include "hexapod/kinematics/wrench.hpp"
#include "json.hpp"

#include <cfloat>
#include <cmath>
#include <exception>
#include <stdexcept>

namespace hexapod::kin {
namespace {

using Type = JsonValue::Type;

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument(what); }

const JsonValue& member(const JsonValue& obj, const std::string& key, const std::string& where) {
  const JsonValue* v = obj.find(key);
  if (!v) bad(where + ": missing \"" + key + "\"");
  return *v;
}

double number(const JsonValue& v, const std::string& where) {
  if (v.type != Type::Number) bad(where + ": expected a number");
  return v.number;
}

std::vector<double> numbers(const JsonValue& v, std::size_t n, const std::string& where) {
  if (v.type != Type::Array || v.array.size() != n) {
    bad(where + ": expected an array of " + std::to_string(n) + " numbers");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(number(v.array[i], where + "[" + std::to_string(i) + "]"));
  return out;
}

Vector6d vector6(const JsonValue& v, const std::string& where) {
  const auto a = numbers(v, 6, where);
  Vector6d out;
  for (int i = 0; i < 6; ++i) out(i) = a[static_cast<std::size_t>(i)];
  return out;
}

Eigen::Vector3d vector3(const JsonValue& v, const std::string& where) {
  const auto a = numbers(v, 3, where);
  return {a[0], a[1], a[2]};
}

/// Six points of `dims` coordinates (2: z = 0 implied; 3: x, y, z; 0: 2 or 3).
Points6 points(const JsonValue& v, int dims, const std::string& where) {
  if (v.type != Type::Array || v.array.size() != 6) bad(where + ": expected 6 points");
  Points6 out;
  for (std::size_t n = 0; n < 6; ++n) {
    const JsonValue& p = v.array[n];
    const std::string w = where + "[" + std::to_string(n) + "]";
    const std::size_t k = p.type == Type::Array ? p.array.size() : 0;
    if ((dims == 2 && k != 2) || (dims == 3 && k != 3) || (dims == 0 && k != 2 && k != 3)) {
      bad(w + (dims == 2 ? ": expected [x, y]" : dims == 3 ? ": expected [x, y, z]" : ": expected [x, y] or [x, y, z]"));
    }
    const auto c = numbers(p, k, w);
    out[n] = Eigen::Vector3d(c[0], c[1], k == 3 ? c[2] : 0.0);
  }
  return out;
}

Pose pose(const JsonValue& v, const std::string& where) {
  if (v.type != Type::Object) bad(where + ": expected {\"position\": [x,y,z], \"quaternion\": [w,x,y,z]}");
  Pose p;
  p.position = vector3(member(v, "position", where), where + ".position");
  const auto q = numbers(member(v, "quaternion", where), 4, where + ".quaternion");
  const Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
  const double n = quat.norm();
  if (!(n > 1e-12) || !std::isfinite(n)) bad(where + ".quaternion: zero or not finite");
  p.rotation = quat.normalized();
  return p;
}

LegSet legSet(const JsonValue& v, const std::string& where) {
  if (v.type != Type::Object) bad(where + ": expected {\"base_joints\": ..., \"platform_joints\": ...}");
  LegSet legs;
  legs.base = points(member(v, "base_joints", where), 0, where + ".base_joints");
  legs.platform = points(member(v, "platform_joints", where), 0, where + ".platform_joints");
  checkLegSet(legs, where);
  return legs;
}

SensorGeometry sensorGeometry(const JsonValue& v, const std::string& where) {
  if (v.type != Type::Object) bad(where + ": expected an object");
  const JsonValue& layout = member(v, "layout", where);
  if (layout.type != Type::String) bad(where + ".layout: expected \"similar\" or \"general\"");
  if (layout.string == "similar") {
    const double mu = number(member(v, "mu", where), where + ".mu");
    const JsonValue& bj = member(v, "base_joints", where);
    const Points6 b = points(bj, 0, where + ".base_joints");
    std::array<Eigen::Vector2d, 6> xy;
    for (int n = 0; n < 6; ++n) {
      if (b[n].z() != 0.0) bad(where + ".base_joints[" + std::to_string(n) + "]: the similar layout is planar (z must be 0)");
      xy[n] = b[n].head<2>();
    }
    SensorGeometry g = makeSimilarGeometry(mu, xy);
    validateSimilarGeometry(g);
    return g;
  }
  if (layout.string == "general") {
    SensorGeometry g = makeGeneralGeometry(legSet(v, where));
    return g;
  }
  bad(where + ".layout: \"" + layout.string + "\" is neither \"similar\" nor \"general\"");
}

Vector6d lengths(const JsonValue& v, const std::string& where) {
  const Vector6d l = vector6(v, where);
  for (int i = 0; i < 6; ++i) {
    if (!(l(i) > 0)) bad(where + "[" + std::to_string(i) + "]: a length must be > 0");
  }
  return l;
}

void appendVector(std::string& out, const double* v, int n) {
  out += '[';
  for (int i = 0; i < n; ++i) {
    if (i) out += ", ";
    appendNumber(out, v[i]);
  }
  out += ']';
}

void appendPose(std::string& out, const Pose& p) {
  const Pose c = p.canonical();
  const double q[4] = {c.rotation.w(), c.rotation.x(), c.rotation.y(), c.rotation.z()};
  out += "{\"position\": ";
  appendVector(out, c.position.data(), 3);
  out += ", \"quaternion\": ";
  appendVector(out, q, 4);
}

double finiteOrMax(double v) { return std::isfinite(v) ? v : DBL_MAX; }

std::string errorLine(const std::string& what) {
  std::string out = "{\"error\": ";
  appendString(out, what);
  out += '}';
  return out;
}

void requireFinite(const Vector6d& v, const std::string& what) {
  if (!v.allFinite()) throw std::runtime_error(what + " is not finite");
}

std::string fk(const JsonValue& req) {
  const SensorGeometry g = sensorGeometry(member(req, "sensors", "request"), "sensors");
  const Vector6d l = lengths(member(req, "lengths", "request"), "lengths");
  std::optional<Pose> near;
  if (const JsonValue* n = req.find("near"); n && n->type != Type::Null) near = pose(*n, "near");
  const WorkspaceBox ws = defaultWorkspace(g.legs, l);
  FkResult r;
  if (g.layout == SensorLayout::Similar) {
    const SimilarForwardKinematics solver(g, ws);
    r = solver.solve(l, near);
  } else {
    const GeneralForwardKinematics solver(g.legs, ws);
    r = near ? solver.track(l, *near) : solver.solveGlobal(l);
  }
  if (!r.ok()) return errorLine(r.error);
  std::string out = "{\"solutions\": [";
  for (std::size_t i = 0; i < r.solutions.size(); ++i) {
    const auto& s = r.solutions[i];
    if (!s.pose.position.allFinite() || !s.pose.rotation.coeffs().allFinite() || !std::isfinite(s.residual)) {
      return errorLine("internal: non-finite solution");
    }
    if (i) out += ", ";
    appendPose(out, s.pose);
    out += ", \"residual\": ";
    appendNumber(out, s.residual);
    out += '}';
  }
  out += "], \"selected\": " + std::to_string(r.selected) + ", \"condition\": ";
  appendNumber(out, finiteOrMax(r.condition));
  out += '}';
  return out;
}

std::string ik(const JsonValue& req) {
  const JsonValue* s = req.find("sensors");
  if (!s) s = req.find("legs");
  if (!s) bad("request: missing \"sensors\"");
  const SensorGeometry g = s->find("layout") ? sensorGeometry(*s, "sensors") : makeGeneralGeometry(legSet(*s, "legs"));
  const Pose p = pose(member(req, "pose", "request"), "pose");
  const Vector6d l = legLengths(g.legs, p);
  requireFinite(l, "lengths");
  std::string out = "{\"lengths\": ";
  appendVector(out, l.data(), 6);
  out += '}';
  return out;
}

std::string forces(const JsonValue& req) {
  const SensorGeometry g = sensorGeometry(member(req, "sensors", "request"), "sensors");
  const LegSet act = legSet(member(req, "actuators", "request"), "actuators");
  const Pose p = pose(member(req, "pose", "request"), "pose");
  const Vector6d fv = vector6(member(req, "virtual_forces", "request"), "virtual_forces");
  Vector6d fa;
  if (!actuatorForcesFromVirtual(act, g.legs, p, fv, fa, 1e12)) {
    const double c = conditionNumber(lengthJacobian(act, p));
    std::string msg = "the actuator Jacobian is singular at this pose (condition ";
    appendNumber(msg, finiteOrMax(c));
    return errorLine(msg + ")");
  }
  std::string out = "{\"actuator_forces\": ";
  appendVector(out, fa.data(), 6);
  out += '}';
  return out;
}

std::string resolution(const JsonValue& req) {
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
  std::string out = "{\"table\": [";
  for (int n = 0; n < 6; ++n) {
    if (n) out += ", ";
    const Vector6d row = table.row(n).transpose();
    appendVector(out, row.data(), 6);
  }
  out += "]}";
  return out;
}

}  // namespace

bool isCommand(const std::string& c) {
  return c == "fk" || c == "ik" || c == "forces" || c == "resolution";
}

std::string handleRequest(const std::string& command, const std::string& line) {
  try {
    std::size_t k = 0;
    while (k < line.size() && (line[k] == ' ' || line[k] == '\t' || line[k] == '\r')) ++k;
    if (k == line.size()) return errorLine("empty request");
    const JsonValue req = parseJson(line);
    if (req.type != Type::Object) return errorLine("request: expected a JSON object");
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
