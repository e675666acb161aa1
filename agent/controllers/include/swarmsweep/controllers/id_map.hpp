// A map from agent id to T, kept as a vector sorted by id. It iterates in the same order as the
// std::map it replaces (the SoNS rules' results depend on that order), without a node allocation
// per insertion or a pointer chase per step: a node hears every other node every step.
// An insertion or erasure invalidates references, as a vector's do.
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

  iterator find(int id) {
    const auto it = lower(v_, id);
    return it != v_.end() && it->first == id ? it : v_.end();
  }
  const_iterator find(int id) const {
    const auto it = lower(v_, id);
    return it != v_.end() && it->first == id ? it : v_.end();
  }
  std::size_t count(int id) const { return find(id) != end(); }

  std::pair<iterator, bool> try_emplace(int id) {
    const auto it = lower(v_, id);
    if (it != v_.end() && it->first == id) return {it, false};
    return {v_.emplace(it, id, T{}), true};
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
  template <class V>
  static auto lower(V& v, int id) {
    return std::lower_bound(v.begin(), v.end(), id, [](const value_type& a, int b) { return a.first < b; });
  }
  std::vector<value_type> v_;
};

}  // namespace swarmsweep::controllers
