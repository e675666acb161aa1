#include "step_log.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace swarmsweep::protocol {

using nlohmann::json;

namespace {
// JSON has no NaN or infinity (nlohmann writes them as null): those go as strings, so that a step
// with a non-finite value replays as it was.
json num(double x) {
  if (std::isfinite(x)) return x;
  return std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
}
double num(const json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string s = j.get<std::string>();
  if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (s == "inf") return std::numeric_limits<double>::infinity();
  if (s == "-inf") return -std::numeric_limits<double>::infinity();
  throw std::invalid_argument("step log: '" + s + "' is not a number");
}
json vec(const Vec3& v) { return json::array({num(v.x), num(v.y), num(v.z)}); }
Vec3 vec(const json& j) { return {num(j.at(0)), num(j.at(1)), num(j.at(2))}; }
}  // namespace

void to_json(json& j, const SensorBundle& b) {
  j = {{"agent_id", b.agent_id}, {"step", b.step}, {"time_s", num(b.time_s)}, {"period_s", num(b.period_s)},
       {"altitude", num(b.altitude)}, {"body_velocity", vec(b.body_velocity)}, {"yaw", num(b.yaw)},
       {"yaw_rate", num(b.yaw_rate)}, {"sender_positions", b.sender_positions}};
  j["edges"] = json::array();
  for (const auto& e : b.edges) j["edges"].push_back({num(e.distance), num(e.normal_x), num(e.normal_y)});
  j["obstacles"] = json::array();
  for (const auto& o : b.obstacles) j["obstacles"].push_back(vec(o));
  j["neighbours"] = json::array();
  for (const auto& n : b.neighbours) j["neighbours"].push_back({{"id", n.id}, {"position", vec(n.position)}, {"yaw", num(n.yaw)}});
  j["inbox"] = json::array();
  for (const auto& m : b.inbox) {
    j["inbox"].push_back({{"sender", m.sender}, {"has_position", m.has_position}, {"position", vec(m.position)}, {"payload", m.payload}});
  }
  j["pheromone"] = {{"available", b.pheromone.available}, {"ahead", num(b.pheromone.ahead)},
                    {"left", num(b.pheromone.left)}, {"right", num(b.pheromone.right)}};
}

void from_json(const json& j, SensorBundle& b) {
  b.agent_id = j.at("agent_id");
  b.step = j.at("step");
  b.time_s = num(j.at("time_s"));
  b.period_s = num(j.at("period_s"));
  b.altitude = num(j.at("altitude"));
  b.body_velocity = vec(j.at("body_velocity"));
  b.yaw = num(j.at("yaw"));
  b.yaw_rate = num(j.at("yaw_rate"));
  b.sender_positions = j.at("sender_positions");
  for (const auto& e : j.at("edges")) b.edges.push_back({num(e.at(0)), num(e.at(1)), num(e.at(2))});
  for (const auto& o : j.at("obstacles")) b.obstacles.push_back(vec(o));
  for (const auto& n : j.at("neighbours")) {
    NeighbourObservation o;
    o.id = n.at("id");
    o.position = vec(n.at("position"));
    o.yaw = num(n.at("yaw"));
    b.neighbours.push_back(o);
  }
  for (const auto& m : j.at("inbox")) {
    ReceivedMessage r;
    r.sender = m.at("sender");
    r.has_position = m.at("has_position");
    r.position = vec(m.at("position"));
    r.payload = m.at("payload").get<RadioPayload>();
    b.inbox.push_back(std::move(r));
  }
  const auto& p = j.at("pheromone");
  b.pheromone = {p.at("available").get<bool>(), num(p.at("ahead")), num(p.at("left")), num(p.at("right"))};
}

void to_json(json& j, const Command& c) {
  j = {{"agent_id", c.agent_id}, {"step", c.step}, {"body_vx", num(c.body_vx)}, {"body_vy", num(c.body_vy)},
       {"yaw_rate", num(c.yaw_rate)}, {"altitude", num(c.altitude)}, {"sampling", c.sampling},
       {"parent", c.parent}};
  j["outbox"] = json::array();
  for (const auto& o : c.outbox) j["outbox"].push_back({{"range", num(o.range)}, {"payload", o.payload}});
}

void from_json(const json& j, Command& c) {
  c.agent_id = j.at("agent_id");
  c.step = j.at("step");
  c.body_vx = num(j.at("body_vx"));
  c.body_vy = num(j.at("body_vy"));
  c.yaw_rate = num(j.at("yaw_rate"));
  c.altitude = num(j.at("altitude"));
  c.sampling = j.at("sampling");
  c.parent = j.value("parent", -1);
  for (const auto& o : j.at("outbox")) c.outbox.push_back({num(o.at("range")), o.at("payload").get<RadioPayload>()});
}

}  // namespace swarmsweep::protocol

namespace swarmsweep::vehicle {

StepLog::StepLog(const std::string& path, int agent_id, const std::string& approach, std::uint64_t seed)
    : out_(path), path_(path) {
  if (!out_) throw std::runtime_error("cannot write the step log " + path);
  out_ << nlohmann::json{{"swarmsweep_step_log", 1}, {"agent_id", agent_id}, {"approach", approach}, {"seed", seed}}.dump()
       << '\n';
}

void StepLog::write(const protocol::SensorBundle& bundle, const protocol::Command& command, const std::string& phase,
                    double formation_error_m) {
  // Doubles are written with full precision (nlohmann round-trips them), so a replay sees the same bits.
  nlohmann::json line{{"phase", phase}, {"bundle", bundle}, {"command", command}};
  if (std::isfinite(formation_error_m)) line["formation_error_m"] = formation_error_m;
  out_ << line.dump() << '\n';
  out_.flush();
}

}  // namespace swarmsweep::vehicle
