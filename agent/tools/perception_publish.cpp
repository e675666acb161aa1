// perception_publish: stands in for an agent's perception processes. It publishes boundary,
// obstacle and neighbour perception on the agent's topics from a timed YAML script, at a fixed
// rate, stamped with the system clock (the contract in idl/swarmsweep.idl). For tests and
// bench checks of the real backend without a camera.
//
// Script: a list of entries; an entry is active for at_s <= t < until_s (t from the start):
//   - {at_s: 3, until_s: 4, boundary: [[distance, normal_x, normal_y], ...]}
//   - {at_s: 5, until_s: 6, obstacles: [[x, y, z], ...]}
//   - {at_s: 0, until_s: 60, neighbours: [[id, x, y, z, yaw], ...]}
#include "perception_link.hpp"
#include "swarmsweep.h"
#include "swarmsweep/config/app.hpp"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweepPubSubTypes.h"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <thread>

using namespace swarmsweep;
namespace sdds = swarmsweep::dds;

namespace {
struct Entry {
  double at_s = 0, until_s = 0;
  std::vector<std::vector<double>> boundary, obstacles, neighbours;
};

std::vector<std::vector<double>> rows(const YAML::Node& n, std::size_t width, const std::string& what) {
  std::vector<std::vector<double>> out;
  if (!n) return out;
  for (const auto& r : n) {
    auto row = r.as<std::vector<double>>();
    if (row.size() != width) throw config::ConfigError("script: each " + what + " needs " + std::to_string(width) + " numbers");
    out.push_back(row);
  }
  return out;
}

std::vector<Entry> load_script(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw config::ConfigError("script " + path + ": " + e.msg);
  }
  if (!root.IsSequence()) throw config::ConfigError("script " + path + ": expected a list of entries");
  std::vector<Entry> out;
  for (const auto& n : root) {
    Entry e;
    e.at_s = n["at_s"].as<double>(0);
    e.until_s = n["until_s"].as<double>(e.at_s + 1);
    e.boundary = rows(n["boundary"], 3, "boundary edge");
    e.obstacles = rows(n["obstacles"], 3, "obstacle");
    e.neighbours = rows(n["neighbours"], 5, "neighbour");
    out.push_back(std::move(e));
  }
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  return config::run_main("perception_publish", [&] {
    CLI::App app{"Publishes scripted perception (boundary, obstacles, neighbours) for one agent of the real backend."};
    int domain = 0, agent = 0;
    double rate_hz = 10, duration_s = 0;
    std::string script;
    app.add_option("--domain", domain, "DDS domain")->transform(config::whole_number_in(0, 232));
    app.add_option("--agent", agent, "the agent whose perception this is")->transform(config::whole_number_in(0, 999));
    app.add_option("--script", script, "YAML script (see the source's header)")->required()->check(config::regular_file());
    app.add_option("--rate-hz", rate_hz, "publishing rate")->check(config::positive_number());
    app.add_option("--duration-s", duration_s, "stop after this long (0 = after the last entry)")->check(config::non_negative_number());
    config::ProcessOptions process;
    process.add_to(app, true);
    if (const auto code = config::parse_command_line(app, argc, argv, "perception_publish")) return *code;
    auto log = config::setup_logging("perception", process.log_file, process.log_level);
    const auto entries = load_script(script);
    double end_s = duration_s;
    if (end_s == 0) for (const auto& e : entries) end_s = std::max(end_s, e.until_s);
    sdds::load_profiles(process.dds_profile);
    const auto& stop = config::install_stop_handler();
    sdds::Participant p(domain, "swarmsweep-perception-" + std::to_string(agent));
    auto* boundary = p.writer(p.topic<msg::BoundaryPerceptionPubSubType>(sdds::topics::perception(agent, "boundary")), sdds::stream_writer_qos());
    auto* obstacles = p.writer(p.topic<msg::ObstaclePerceptionPubSubType>(sdds::topics::perception(agent, "obstacles")), sdds::stream_writer_qos());
    auto* neighbours = p.writer(p.topic<msg::NeighbourPerceptionPubSubType>(sdds::topics::perception(agent, "neighbours")), sdds::stream_writer_qos());
    log->info("publishing perception for agent {} on domain {} for {:.1f} s", agent, domain, end_s);
    const auto start = std::chrono::steady_clock::now();
    const auto period = std::chrono::duration<double>(1.0 / rate_hz);
    for (int k = 0; !stop; ++k) {
      std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(k * period));
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (t >= end_s) break;
      msg::BoundaryPerception b;
      msg::ObstaclePerception o;
      msg::NeighbourPerception n;
      const double stamp = vehicle::wall_clock_s();
      b.stamp_s(stamp), o.stamp_s(stamp), n.stamp_s(stamp);
      b.agent_id(agent), o.agent_id(agent), n.agent_id(agent);
      for (const auto& e : entries) {
        if (t < e.at_s || t >= e.until_s) continue;
        for (const auto& r : e.boundary) {
          if (b.n_edges() >= SWARMSWEEP_MAX_EDGES) break;
          auto& edge = b.edges()[b.n_edges()];
          edge.distance(r[0]), edge.normal_x(r[1]), edge.normal_y(r[2]);
          b.n_edges(b.n_edges() + 1);
        }
        for (const auto& r : e.obstacles) {
          if (o.n_obstacles() >= SWARMSWEEP_MAX_OBSTACLES) break;
          auto& v = o.obstacles()[o.n_obstacles()];
          v.x(r[0]), v.y(r[1]), v.z(r[2]);
          o.n_obstacles(o.n_obstacles() + 1);
        }
        for (const auto& r : e.neighbours) {
          if (n.n_neighbours() >= SWARMSWEEP_MAX_NEIGHBOURS) break;
          auto& v = n.neighbours()[n.n_neighbours()];
          v.id(static_cast<std::int32_t>(r[0]));
          v.position().x(r[1]), v.position().y(r[2]), v.position().z(r[3]);
          v.yaw(r[4]);
          n.n_neighbours(n.n_neighbours() + 1);
        }
      }
      boundary->write(&b);
      obstacles->write(&o);
      neighbours->write(&n);
    }
    return 0;
  });
}
