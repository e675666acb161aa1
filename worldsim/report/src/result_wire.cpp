#include "swarmsweep/report/result_wire.hpp"

namespace swarmsweep::report {

msg::RunResult to_wire(const nlohmann::json& metrics, const world::RunRecord& record) {
  msg::RunResult out;
  out.metrics_json(metrics.dump());
  for (const auto& c : record.cells) {
    msg::CellVisits w;
    w.x(c.x);
    w.y(c.y);
    w.visits(c.visits);
    out.cells().push_back(w);
  }
  for (const auto& s : record.coverage) {
    msg::CoverageSample w;
    w.time_s(s.time_s);
    w.step(s.step);
    w.covered_fraction(s.covered_fraction);
    out.coverage().push_back(w);
  }
  out.recording(record.recording);
  return out;
}

ReceivedResult from_wire(const msg::RunResult& in) {
  ReceivedResult r;
  r.metrics = nlohmann::json::parse(in.metrics_json());
  for (const auto& c : in.cells()) r.cells.push_back({c.x(), c.y(), c.visits()});
  for (const auto& s : in.coverage()) r.coverage.push_back({s.time_s(), s.step(), s.covered_fraction()});
  r.recording = in.recording();
  return r;
}

}  // namespace swarmsweep::report
