#include "view_publisher.hpp"

#include "swarmsweep.h"
#include "swarmsweepPubSubTypes.h"

#include <algorithm>
#include <cmath>

namespace swarmsweep::server {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

struct ViewPublisher::Impl {
  fdds::DataWriter* header = nullptr;
  fdds::DataWriter* state = nullptr;
  fdds::DataWriter* heatmap = nullptr;
  Clock::duration state_period{}, heatmap_period{};
  Clock::time_point last_state{}, last_heatmap{};
  std::vector<double> range_since;  // largest broadcast since the last view, per UAV; <0 none
  std::vector<std::uint8_t> inside;
  msg::ViewState state_sample;
  msg::ViewHeatmap heatmap_sample;
};

namespace {
Clock::duration period_of(double hz) {
  return hz > 0 ? std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / hz)) : Clock::duration::max();
}
}  // namespace

ViewPublisher::ViewPublisher(dds::Participant& p, const record::Header& header, double state_hz, double heatmap_hz)
    : impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  if (state_hz <= 0 && heatmap_hz <= 0) return;
  auto reliable = dds::stream_writer_qos();
  reliable.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  m.header = p.writer(p.topic<msg::ViewHeaderPubSubType>(dds::topics::kViewHeader), dds::state_writer_qos());
  m.state = p.writer(p.topic<msg::ViewStatePubSubType>(dds::topics::kViewState), dds::stream_writer_qos());
  m.heatmap = p.writer(p.topic<msg::ViewHeatmapPubSubType>(dds::topics::kViewHeatmap), reliable);
  m.state_period = period_of(state_hz);
  m.heatmap_period = period_of(heatmap_hz);
  m.range_since.assign(static_cast<std::size_t>(header.agents), -1);
  m.inside = header.inside;
  msg::ViewHeader h;
  h.header_json(record::header_json(header).dump());
  m.header->write(&h);
}

ViewPublisher::~ViewPublisher() = default;

void ViewPublisher::on_step(const world::World& w, double steps_per_s, bool final_step,
                            const std::vector<double>* link_age_s) {
  auto& m = *impl_;
  if (!m.state) return;
  for (std::size_t i = 0; i < w.size(); ++i) {
    for (const auto& b : w.broadcasts(i)) m.range_since[i] = std::max(m.range_since[i], b.range);
  }
  const auto now = Clock::now();
  if (final_step || (m.state_period != Clock::duration::max() && now - m.last_state >= m.state_period)) {
    m.last_state = now;
    auto& s = m.state_sample;
    s.step(w.step());
    s.time_s(w.time_s());
    s.covered_fraction(w.coverage().covered_fraction());
    s.steps_per_s(steps_per_s);
    s.live_agents(static_cast<std::int32_t>(w.live_count()));
    s.total_agents(static_cast<std::int32_t>(w.size()));
    s.uavs().resize(w.size());
    for (std::size_t i = 0; i < w.size(); ++i) {
      const auto& u = w.uavs()[i];
      auto& v = s.uavs()[i];
      v.x(u.position.x());
      v.y(u.position.y());
      v.z(u.position.z());
      v.yaw(std::remainder(u.yaw, 2 * M_PI));
      const bool broadcast = u.alive && m.range_since[i] >= 0;
      v.flags((u.alive ? record::kAlive : 0) | (w.sampling(i) ? record::kSampling : 0) | (broadcast ? record::kBroadcast : 0));
      v.range_dm(broadcast ? record::range_units(m.range_since[i]) : 0);
      v.parent(static_cast<std::int16_t>(u.alive ? w.parent(i) : -1));
      const double age = link_age_s && i < link_age_s->size() ? (*link_age_s)[i] : NAN;
      v.link_ms(static_cast<std::int16_t>(std::isfinite(age) ? std::clamp(std::lround(age * 1000), 0L, 32767L) : -1));
      m.range_since[i] = -1;
    }
    m.state->write(&s);
  }
  if (final_step || (m.heatmap_period != Clock::duration::max() && now - m.last_heatmap >= m.heatmap_period)) {
    m.last_heatmap = now;
    const auto& g = w.coverage();
    auto& h = m.heatmap_sample;
    h.step(w.step());
    h.visits().resize(m.inside.size());
    for (int iy = 0; iy < g.ny(); ++iy) {
      for (int ix = 0; ix < g.nx(); ++ix) {
        const auto k = static_cast<std::size_t>(iy) * g.nx() + ix;
        h.visits()[k] = m.inside[k] ? g.visits({ix, iy}) : -1;
      }
    }
    m.heatmap->write(&h);
  }
}

}  // namespace swarmsweep::server
