// The run folder, an interface users' scripts rely on (see README "Run folder"):
//   metrics.json, visits.csv (x,y,visits), coverage.csv (t_s,step,covered_fraction), heatmap.png,
//   and with real vehicles in the loop tracks.csv (their tracks in the arena frame).
#pragma once

#include "swarmsweep/world/coverage_run.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace swarmsweep::report {

// The deterministic part of the metrics (same seed => same JSON, in-process or over DDS).
nlohmann::json metrics_json(const world::RunRecord& record);

// Writes metrics.json (metrics plus `extra`, e.g. wall-clock timing), visits.csv, coverage.csv,
// recording.bin.gz when `recording` is not empty, then, if `plots`, draws heatmap.png and
// coverage.png with monitor/plot_run.py (a warning if that fails).
void write_run_folder(const std::filesystem::path& dir, const nlohmann::json& metrics,
                      const std::vector<world::CellVisit>& cells,
                      const std::vector<world::CoverageSample>& coverage, bool plots = true,
                      const std::vector<std::uint8_t>& recording = {});

// runs/<date-time>-<approach>-<seed>
std::filesystem::path default_run_dir(const std::string& approach, std::uint64_t seed);

// One line for people: CCT (s and steps), TCU, LCU.
std::string summary_line(const nlohmann::json& metrics);

}  // namespace swarmsweep::report
