#include "vehicle_view.hpp"

#include "swarmsweep.h"
#include "swarmsweepPubSubTypes.h"

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

namespace swarmsweep::monitor {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

struct VehicleView::Impl : fdds::DataReaderListener {
  struct Seen {
    msg::VehicleState state;
    Clock::time_point at;
  };
  EventHub& hub;
  int agents;
  std::map<const fdds::DataReader*, int> id_of;
  std::vector<fdds::DataReader*> readers;
  std::mutex mutex;
  std::vector<std::optional<Seen>> seen;
  std::mutex callback;  // held by a callback while it runs; the destructor takes it to wait one out
  bool alive = true;

  Impl(dds::Participant& p, EventHub& h, int n) : hub(h), agents(n), seen(static_cast<std::size_t>(n)) {
    for (int id = 0; id < n; ++id) {
      readers.push_back(p.reader(p.topic<msg::VehicleStatePubSubType>(dds::topics::vehicle_state(id)), dds::stream_reader_qos()));
      id_of[readers.back()] = id;
    }
    hub.publish("setup", nlohmann::json{{"mode", "vehicles"}, {"agents", n}}.dump());
    publish();
    for (auto* r : readers) r->set_listener(this);
  }

  // Anything thrown here would end the process (Fast DDS's thread): a bad sample is dropped.
  void on_data_available(fdds::DataReader* reader) override {
    std::lock_guard guard(callback);
    if (!alive) return;
    try {
      take(reader);
    } catch (const std::exception&) {
    }
  }

  void take(fdds::DataReader* reader) {
    const auto it = id_of.find(reader);
    if (it == id_of.end()) return;
    const int id = it->second;
    msg::VehicleState s;
    fdds::SampleInfo info;
    bool fresh = false;
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || s.agent_id() != id) continue;  // a payload naming another agent: dropped
      std::lock_guard lock(mutex);
      seen[static_cast<std::size_t>(id)] = Seen{s, Clock::now()};
      fresh = true;
    }
    if (fresh) publish();
  }

  void publish() {
    nlohmann::json rows = nlohmann::json::array();
    {
      std::lock_guard lock(mutex);
      const auto now = Clock::now();
      for (int id = 0; id < agents; ++id) {
        const auto& v = seen[static_cast<std::size_t>(id)];
        if (!v) {
          rows.push_back({{"id", id}, {"heard", false}});
          continue;
        }
        const auto& s = v->state;
        rows.push_back({{"id", id},
                        {"heard", true},
                        {"silent_s", std::chrono::duration<double>(now - v->at).count()},
                        {"step", s.step()},
                        {"phase", s.phase()},
                        {"autopilot", s.autopilot()},
                        {"custom_mode", s.custom_mode()},
                        {"in_control_mode", s.in_control_mode()},
                        {"armed", s.armed()},
                        {"sampling", s.sampling()},
                        {"altitude", std::isfinite(s.altitude()) ? nlohmann::json(s.altitude()) : nlohmann::json()},
                        {"heartbeat_age_s", s.heartbeat_age_s()},
                        {"parent", s.parent()}});
      }
    }
    // Strings came off the wire: invalid UTF-8 is replaced, not thrown on (in a DDS thread).
    hub.publish("vehicles", nlohmann::json{{"vehicles", rows}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }
};

VehicleView::VehicleView(dds::Participant& p, EventHub& hub, int agents) : impl_(std::make_unique<Impl>(p, hub, agents)) {}

VehicleView::~VehicleView() {
  for (auto* r : impl_->readers) r->set_listener(nullptr);
  std::lock_guard guard(impl_->callback);
  impl_->alive = false;
}

void VehicleView::run(const std::atomic<bool>& stop) {
  while (!stop) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    impl_->publish();
  }
}

}  // namespace swarmsweep::monitor
