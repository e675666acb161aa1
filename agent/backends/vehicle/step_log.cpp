#include "step_log.hpp"

#include <stdexcept>

namespace swarmsweep::protocol {

using nlohmann::json;

namespace {
json vec(const Vec3& v) { return json::array({v.x, v.y, v.z}); }
Vec3 vec(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }
}  // namespace

void to_json(json& j, const SensorBundle& b) {
  j = {{"agent_id", b.agent_id}, {"step", b.step}, {"time_s", b.time_s}, {"period_s", b.period_s},
       {"altitude", b.altitude}, {"body_velocity", vec(b.body_velocity)}, {"yaw", b.yaw}, {"yaw_rate", b.yaw_rate},
       {"sender_positions", b.sender_positions}};
  j["edges"] = json::array();
  for (const auto& e : b.edges) j["edges"].push_back({e.distance, e.normal_x, e.normal_y});
  j["obstacles"] = json::array();
  for (const auto& o : b.obstacles) j["obstacles"].push_back(vec(o));
  j["neighbours"] = json::array();
  for (const auto& n : b.neighbours) j["neighbours"].push_back({{"id", n.id}, {"position", vec(n.position)}, {"yaw", n.yaw}});
  j["inbox"] = json::array();
  for (const auto& m : b.inbox) {
    j["inbox"].push_back({{"sender", m.sender}, {"has_position", m.has_position}, {"position", vec(m.position)}, {"payload", m.payload}});
  }
  j["pheromone"] = {{"available", b.pheromone.available}, {"ahead", b.pheromone.ahead}, {"left", b.pheromone.left},
                    {"right", b.pheromone.right}};
}

void from_json(const json& j, SensorBundle& b) {
  b.agent_id = j.at("agent_id");
  b.step = j.at("step");
  b.time_s = j.at("time_s");
  b.period_s = j.at("period_s");
  b.altitude = j.at("altitude");
  b.body_velocity = vec(j.at("body_velocity"));
  b.yaw = j.at("yaw");
  b.yaw_rate = j.at("yaw_rate");
  b.sender_positions = j.at("sender_positions");
  for (const auto& e : j.at("edges")) b.edges.push_back({e.at(0), e.at(1), e.at(2)});
  for (const auto& o : j.at("obstacles")) b.obstacles.push_back(vec(o));
  for (const auto& n : j.at("neighbours")) {
    NeighbourObservation o;
    o.id = n.at("id");
    o.position = vec(n.at("position"));
    o.yaw = n.at("yaw");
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
  b.pheromone = {p.at("available"), p.at("ahead"), p.at("left"), p.at("right")};
}

void to_json(json& j, const Command& c) {
  j = {{"agent_id", c.agent_id}, {"step", c.step}, {"body_vx", c.body_vx}, {"body_vy", c.body_vy},
       {"yaw_rate", c.yaw_rate}, {"altitude", c.altitude}, {"sampling", c.sampling}};
  j["outbox"] = json::array();
  for (const auto& o : c.outbox) j["outbox"].push_back({{"range", o.range}, {"payload", o.payload}});
}

void from_json(const json& j, Command& c) {
  c.agent_id = j.at("agent_id");
  c.step = j.at("step");
  c.body_vx = j.at("body_vx");
  c.body_vy = j.at("body_vy");
  c.yaw_rate = j.at("yaw_rate");
  c.altitude = j.at("altitude");
  c.sampling = j.at("sampling");
  for (const auto& o : j.at("outbox")) c.outbox.push_back({o.at("range"), o.at("payload").get<RadioPayload>()});
}

}  // namespace swarmsweep::protocol

namespace swarmsweep::vehicle {

StepLog::StepLog(const std::string& path, int agent_id, const std::string& approach, std::uint64_t seed)
    : out_(path), path_(path) {
  if (!out_) throw std::runtime_error("cannot write the step log " + path);
  out_ << nlohmann::json{{"swarmsweep_step_log", 1}, {"agent_id", agent_id}, {"approach", approach}, {"seed", seed}}.dump()
       << '\n';
}

void StepLog::write(const protocol::SensorBundle& bundle, const protocol::Command& command, const std::string& phase) {
  // Doubles are written with full precision (nlohmann round-trips them), so a replay sees the same bits.
  out_ << nlohmann::json{{"phase", phase}, {"bundle", bundle}, {"command", command}}.dump() << '\n';
  out_.flush();
}

}  // namespace swarmsweep::vehicle
