#include "live_view.hpp"

#include "swarmsweep.h"
#include "swarmsweepPubSubTypes.h"
#include "view_json.hpp"

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <mutex>

namespace swarmsweep::monitor {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

struct LiveView::Impl : fdds::DataReaderListener {
  EventHub& hub;
  std::mutex mutex;  // held by a callback while it runs; the destructor takes it to wait one out
  bool alive = true;
  fdds::DataReader* header = nullptr;
  fdds::DataReader* state = nullptr;
  fdds::DataReader* heatmap = nullptr;

  Impl(dds::Participant& p, EventHub& h) : hub(h) {
    auto reliable = dds::stream_reader_qos();
    reliable.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    // Listeners once the three are set: a sample that arrives while a reader is being created is
    // told to the listener before create_datareader returns, when `take` could not tell which
    // reader it came from, and the header comes only once.
    header = p.reader(p.topic<msg::ViewHeaderPubSubType>(dds::topics::kViewHeader), dds::state_reader_qos(1));
    state = p.reader(p.topic<msg::ViewStatePubSubType>(dds::topics::kViewState), dds::stream_reader_qos());
    heatmap = p.reader(p.topic<msg::ViewHeatmapPubSubType>(dds::topics::kViewHeatmap), reliable);
    for (auto* r : {header, state, heatmap}) {
      r->set_listener(this);
      // What came before the listener, without `mutex`: a callback holds the reader's lock while
      // it waits for `mutex`, so taking with `mutex` held could deadlock.
      take_dropping_bad_samples(r);
    }
  }

  void on_data_available(fdds::DataReader* reader) override {
    std::lock_guard lock(mutex);
    if (alive) take_dropping_bad_samples(reader);
  }

  // Anything thrown in a callback would end the process (Fast DDS's thread): a bad sample is dropped.
  void take_dropping_bad_samples(fdds::DataReader* reader) {
    try {
      take(reader);
    } catch (const std::exception&) {
    }
  }

  void take(fdds::DataReader* reader) {
    fdds::SampleInfo info;
    if (reader == header) {
      msg::ViewHeader h;
      while (reader->take_next_sample(&h, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        hub.publish("setup", nlohmann::json{{"mode", "live"}, {"header", nlohmann::json::parse(h.header_json())}}.dump());
      }
    } else if (reader == state) {
      msg::ViewState s;
      while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        StateView v{s.step(), s.time_s(), s.covered_fraction(), s.steps_per_s(), s.live_agents(), s.total_agents(), {}};
        for (const auto& u : s.uavs()) {
          v.uavs.push_back({u.x(), u.y(), u.z(), u.yaw(), u.flags(), u.range_dm() / 10.0, u.parent(), u.link_ms()});
        }
        hub.publish("state", state_json(v));
      }
    } else if (reader == heatmap) {
      msg::ViewHeatmap h;
      while (reader->take_next_sample(&h, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) hub.publish("heatmap", heatmap_json(h.step(), h.visits()));
      }
    }
  }
};

LiveView::LiveView(dds::Participant& p, EventHub& hub) : impl_(std::make_unique<Impl>(p, hub)) {}

LiveView::~LiveView() {
  // Stop callbacks before the hub goes.
  impl_->header->set_listener(nullptr);
  impl_->state->set_listener(nullptr);
  impl_->heatmap->set_listener(nullptr);
  std::lock_guard lock(impl_->mutex);
  impl_->alive = false;
}

}  // namespace swarmsweep::monitor
