// A map from agent id to T, kept as a vector sorted by id. It iterates in the same order as the
// std::map it replaces (the SoNS rules' results depend on that order), without a node allocation
// per insertion or a pointer chase per step: a node hears every other node every step.
// An insertion or erasure invalidates references, as a vector's do.
// Lookups try the entry after the last one found first: messages come in ascending sender order,
// so a node's lookups of one step walk the map in order, mostly without a binary search.
#pragma once

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace swarmsweep::controllers {

template <class T>
class IdMap {
 public:
  using value_type = std::pair<int, T>;
  using iterator = typename std::vector<value_type>::iterator;
  using const_iterator = typename std::vector<value_type>::const_iterator;

  iterator begin() { return v_.begin(); }
  iterator end() { return v_.end(); }
  const_iterator begin() const { return v_.begin(); }
  const_iterator end() const { return v_.end(); }
  std::size_t size() const { return v_.size(); }
  bool empty() const { return v_.empty(); }

  iterator find(int id) { return v_.begin() + static_cast<std::ptrdiff_t>(index_of(id)); }
  const_iterator find(int id) const { return v_.begin() + static_cast<std::ptrdiff_t>(index_of(id)); }
  std::size_t count(int id) const { return find(id) != end(); }

  // The guess inline, the rest out of line: a call here made its caller keep its values on the
  // stack around it, every message of every step.
  std::pair<iterator, bool> try_emplace(int id) {
    if (next_ < v_.size() && v_[next_].first == id) return {v_.begin() + static_cast<std::ptrdiff_t>(next_++), false};
    return try_emplace_searching(id);
  }
  T& operator[](int id) { return try_emplace(id).first->second; }

  iterator erase(iterator it) { return v_.erase(it); }
  std::size_t erase(int id) {
    const auto it = find(id);
    if (it == v_.end()) return 0;
    v_.erase(it);
    return 1;
  }

 private:
  [[gnu::noinline]] std::pair<iterator, bool> try_emplace_searching(int id) {
    const std::size_t at = index_of(id);
    if (at != v_.size()) return {v_.begin() + static_cast<std::ptrdiff_t>(at), false};
    const auto it = v_.emplace(lower(id), id, T{});
    next_ = static_cast<std::size_t>(it - v_.begin()) + 1;
    return {it, true};
  }
  // The index of `id`, or size() if it is not here.
  std::size_t index_of(int id) const {
    if (next_ < v_.size() && v_[next_].first == id) return next_++;
    const auto it = lower(id);
    if (it == v_.end() || it->first != id) return v_.size();
    const auto at = static_cast<std::size_t>(it - v_.begin());
    next_ = at + 1;
    return at;
  }
  typename std::vector<value_type>::const_iterator lower(int id) const {
    return std::lower_bound(v_.begin(), v_.end(), id, [](const value_type& a, int b) { return a.first < b; });
  }
  std::vector<value_type> v_;
  mutable std::size_t next_ = 0;  // a guess, always checked: the entry after the last one found
};

}  // namespace swarmsweep::controllers
