#include "replay.hpp"

#include "view_json.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace swarmsweep::monitor {

namespace {
std::vector<std::int32_t> empty_visits(const record::Header& h) {
  std::vector<std::int32_t> v(h.inside.size(), 0);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = h.inside[k] ? 0 : -1;
  return v;
}
}  // namespace

Replay::Replay(record::Recording recording, nlohmann::json metrics, EventHub& hub, double speed)
    : rec_(std::move(recording)), metrics_(std::move(metrics)), hub_(hub), speed_(speed) {
  if (rec_.frames.empty()) throw std::invalid_argument("the recording has no frames");
  visits_ = empty_visits(rec_.header);
  nlohmann::json coverage = nlohmann::json::array();
  const std::size_t stride = std::max<std::size_t>(1, rec_.frames.size() / 1000);
  const double cells = std::max<double>(1, rec_.header.arena_cells);
  for (std::size_t k = 0; k < rec_.frames.size(); k += stride) {
    const auto& f = rec_.frames[k];
    coverage.push_back({f.step * rec_.header.period_s, f.covered_cells / cells});
  }
  const auto& last = rec_.frames.back();
  coverage.push_back({last.step * rec_.header.period_s, last.covered_cells / cells});
  hub_.publish("setup", nlohmann::json{{"mode", "replay"},
                                       {"header", record::header_json(rec_.header)},
                                       {"frames", rec_.frames.size()},
                                       {"first_step", rec_.frames.front().step},
                                       {"last_step", last.step},
                                       {"coverage", coverage},
                                       {"metrics", metrics_}}
                            .dump());
  std::lock_guard lock(mutex_);
  show_locked(true);
  hub_.publish("replay", status_locked());
}

std::string Replay::status_locked() const {
  return nlohmann::json{{"playing", playing_}, {"speed", speed_}, {"frame", shown_}, {"frames", rec_.frames.size()},
                        {"step", rec_.frames[shown_].step}}
      .dump();
}

std::string Replay::control(const std::string& body) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(body);
  } catch (const nlohmann::json::exception&) {
    throw std::invalid_argument("the control is not JSON");
  }
  if (!j.is_object()) throw std::invalid_argument("the control must be a JSON object");
  std::lock_guard lock(mutex_);
  if (j.contains("speed")) {
    if (!j["speed"].is_number() || j["speed"].get<double>() <= 0 || j["speed"].get<double>() > 10000) {
      throw std::invalid_argument("speed must be a number in (0, 10000]");
    }
    speed_ = j["speed"];
  }
  if (j.contains("seek")) {
    if (!j["seek"].is_number()) throw std::invalid_argument("seek must be a step number");
    const auto step = j["seek"].get<double>();
    const auto it = std::lower_bound(rec_.frames.begin(), rec_.frames.end(), step,
                                     [](const record::Frame& f, double s) { return f.step < s; });
    position_ = static_cast<double>(std::min<std::size_t>(it - rec_.frames.begin(), rec_.frames.size() - 1));
    show_locked(true);
  }
  if (j.contains("play")) {
    if (!j["play"].is_boolean()) throw std::invalid_argument("play must be true or false");
    playing_ = j["play"];
    if (playing_ && shown_ + 1 >= rec_.frames.size()) position_ = 0;  // play again from the start
  }
  const auto status = status_locked();
  hub_.publish("replay", status);
  return status;
}

void Replay::show_locked(bool heatmap_due) {
  const auto target = static_cast<std::size_t>(std::clamp(position_, 0.0, static_cast<double>(rec_.frames.size() - 1)));
  if (shown_any_ && target == shown_ && !heatmap_due) return;
  if (target + 1 < counted_up_to_) {  // backwards: count again from the start
    visits_ = empty_visits(rec_.header);
    counted_up_to_ = 0;
  }
  // Broadcasts of the frames skipped since the last view show in this one, as live.
  std::vector<double> range(rec_.frames[target].uavs.size(), -1);
  const std::size_t from = shown_any_ && target > shown_ ? shown_ + 1 : target;
  for (std::size_t k = from; k <= target; ++k) {
    for (std::size_t i = 0; i < range.size(); ++i) {
      const auto& u = rec_.frames[k].uavs[i];
      if (u.flags & record::kBroadcast) range[i] = std::max(range[i], u.broadcast_range * record::kRangeMetresPerUnit);
    }
  }
  for (; counted_up_to_ <= target; ++counted_up_to_) {
    for (auto c : rec_.frames[counted_up_to_].counted_cells) ++visits_[static_cast<std::size_t>(c)];
  }
  const auto& f = rec_.frames[target];
  StateView v;
  v.step = f.step;
  v.time_s = f.step * rec_.header.period_s;
  v.covered = static_cast<double>(f.covered_cells) / std::max<double>(1, rec_.header.arena_cells);
  v.total = static_cast<int>(f.uavs.size());
  for (std::size_t i = 0; i < f.uavs.size(); ++i) {
    const auto& u = f.uavs[i];
    const bool alive = u.flags & record::kAlive;
    v.live += alive;
    int flags = u.flags & ~record::kBroadcast;
    if (alive && range[i] >= 0) flags |= record::kBroadcast;
    v.uavs.push_back({u.x * record::kMetresPerUnit, u.y * record::kMetresPerUnit, u.z * record::kMetresPerUnit,
                      record::yaw_of(u.yaw), flags, std::max(range[i], 0.0), u.parent, -1});  // no link data
  }
  shown_ = target;
  shown_any_ = true;
  hub_.publish("state", state_json(v));
  if (heatmap_due || target + 1 == rec_.frames.size()) hub_.publish("heatmap", heatmap_json(f.step, visits_));
}

void Replay::run(const std::atomic<bool>& stop, double hz) {
  const auto tick = std::chrono::duration<double>(1.0 / hz);
  auto last_heatmap = std::chrono::steady_clock::now();
  {
    std::lock_guard lock(mutex_);
    hub_.publish("replay", status_locked());
  }
  while (!stop) {
    std::this_thread::sleep_for(tick);
    std::lock_guard lock(mutex_);
    if (!playing_) continue;
    position_ += speed_ * tick.count() / rec_.header.period_s;
    const bool at_end = position_ >= static_cast<double>(rec_.frames.size() - 1);
    const auto now = std::chrono::steady_clock::now();
    const bool heatmap_due = now - last_heatmap > std::chrono::milliseconds(500);
    if (heatmap_due) last_heatmap = now;
    show_locked(heatmap_due);
    if (at_end) {
      playing_ = false;
      hub_.publish("replay", status_locked());
    }
  }
}

}  // namespace swarmsweep::monitor
