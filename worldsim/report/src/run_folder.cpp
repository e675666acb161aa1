#include "swarmsweep/report/run_folder.hpp"

#include "swarmsweep/record/recording.hpp"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace swarmsweep::report {

nlohmann::json metrics_json(const world::RunRecord& r) {
  nlohmann::json j;
  j["approach"] = r.approach;
  j["seed"] = r.seed;
  j["agents"] = r.agents;
  j["completed"] = r.completed;
  j["cct_s"] = r.cct_s ? nlohmann::json(*r.cct_s) : nlohmann::json(nullptr);
  j["cct_steps"] = r.cct_steps ? nlohmann::json(*r.cct_steps) : nlohmann::json(nullptr);
  j["cct_paper_steps"] = r.cct_s ? nlohmann::json(*r.cct_s / r.paper_step_s) : nlohmann::json(nullptr);
  j["tcu"] = r.tcu;
  j["lcu"] = r.lcu;
  j["covered_fraction"] = r.covered_fraction;
  j["steps"] = r.steps;
  j["setup_steps"] = r.setup_steps;
  j["time_s"] = r.time_s;
  j["control_period_s"] = r.period_s;
  j["paper_step_s"] = r.paper_step_s;
  j["min_separation_m"] = r.stats.min_separation_m;
  j["outside_uav_s"] = r.stats.outside_uav_s;
  j["max_outside_m"] = r.stats.max_outside_m;
  j["distance_flown_m"] = r.stats.distance_flown_m;
  nlohmann::json failed = nlohmann::json::array();
  for (const auto& f : r.failed) failed.push_back({{"id", f.id}, {"step", f.step}, {"reason", f.reason}});
  j["failed_agents"] = failed;
  return j;
}

namespace {
// Hardware in the loop: each real vehicle's track in the arena frame, from the recording.
void write_tracks(const std::filesystem::path& dir, const std::vector<std::uint8_t>& recording) {
  if (record::decode_header(recording).real_vehicles.empty()) return;
  const auto r = record::decode(recording);
  std::ofstream out(dir / "tracks.csv");
  out << "id,step,t_s,x,y,z,yaw,sampling,alive\n";
  for (const auto& f : r.frames) {
    for (int id : r.header.real_vehicles) {
      const auto& u = f.uavs.at(static_cast<std::size_t>(id));
      out << fmt::format("{},{},{:.2f},{:.3f},{:.3f},{:.3f},{:.4f},{},{}\n", id, f.step, f.step * r.header.period_s,
                         u.x * record::kMetresPerUnit, u.y * record::kMetresPerUnit, u.z * record::kMetresPerUnit,
                         record::yaw_of(u.yaw), (u.flags & record::kSampling) ? 1 : 0, (u.flags & record::kAlive) ? 1 : 0);
    }
  }
  if (!out) throw std::runtime_error("cannot write " + (dir / "tracks.csv").string());
}
}  // namespace

void write_run_folder(const std::filesystem::path& dir, const nlohmann::json& metrics,
                      const std::vector<world::CellVisit>& cells,
                      const std::vector<world::CoverageSample>& coverage, bool plots,
                      const std::vector<std::uint8_t>& recording) {
  std::filesystem::create_directories(dir);
  {
    std::ofstream out(dir / "metrics.json");
    out << metrics.dump(2) << '\n';
    if (!out) throw std::runtime_error("cannot write " + (dir / "metrics.json").string());
  }
  {
    std::ofstream out(dir / "visits.csv");
    out << "x,y,visits\n";
    for (const auto& c : cells) out << fmt::format("{},{},{}\n", c.x, c.y, c.visits);
    if (!out) throw std::runtime_error("cannot write " + (dir / "visits.csv").string());
  }
  {
    std::ofstream out(dir / "coverage.csv");
    out << "t_s,step,covered_fraction\n";
    for (const auto& c : coverage) out << fmt::format("{},{},{}\n", c.time_s, c.step, c.covered_fraction);
    if (!out) throw std::runtime_error("cannot write " + (dir / "coverage.csv").string());
  }
  if (!recording.empty()) {
    std::ofstream out(dir / "recording.bin.gz", std::ios::binary);
    out.write(reinterpret_cast<const char*>(recording.data()), static_cast<std::streamsize>(recording.size()));
    if (!out) throw std::runtime_error("cannot write " + (dir / "recording.bin.gz").string());
    write_tracks(dir, recording);
  }
  if (!plots) return;
  const char* script_env = std::getenv("SWARMSWEEP_PLOT_SCRIPT");
  const std::string script = script_env ? script_env : SWARMSWEEP_PLOT_SCRIPT;
  // Debian's python3 has Debian's matplotlib; a python3 earlier on PATH (pyenv, venv) may not.
  const char* python_env = std::getenv("SWARMSWEEP_PYTHON");
  const std::string python = python_env ? python_env : "/usr/bin/python3";
  const std::string cmd = python + " '" + script + "' '" + dir.string() + "' > '" + (dir / "plot.log").string() + "' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    spdlog::warn("could not draw heatmap.png (see {})", (dir / "plot.log").string());
  }
}

std::filesystem::path default_run_dir(const std::string& approach, std::uint64_t seed) {
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  localtime_r(&now, &tm);
  std::ostringstream name;
  name << std::put_time(&tm, "%Y%m%d-%H%M%S") << '-' << approach << '-' << seed;
  return std::filesystem::path("runs") / name.str();
}

std::string summary_line(const nlohmann::json& m) {
  const auto number = [](const nlohmann::json& v, const char* f) {
    return v.is_null() ? std::string("n/a") : fmt::format(fmt::runtime(f), v.get<double>());
  };
  return fmt::format("{} seed {}: {} CCT {} s ({} steps, {} paper steps), TCU {}, LCU {}, failed agents {}",
                     m["approach"].get<std::string>(), m["seed"].get<std::uint64_t>(),
                     m["completed"].get<bool>() ? "complete,"
                     : m.contains("ended_early")  ? "INCOMPLETE (ended early),"
                                                  : "INCOMPLETE (time limit),",
                     number(m["cct_s"], "{:.1f}"), number(m["cct_steps"], "{:.0f}"),
                     number(m["cct_paper_steps"], "{:.0f}"), number(m["tcu"], "{:.3f}"),
                     number(m["lcu"], "{:.3f}"), m["failed_agents"].size());
}

}  // namespace swarmsweep::report
