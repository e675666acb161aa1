#include "swarmsweep/controllers/id_map.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <utility>
#include <vector>

namespace swarmsweep::controllers {
namespace {

// IdMap replaced std::map in the SoNS nodes because results depend on iterating in id order:
// 20,000 random operations must leave both with the same contents, in the same order.
TEST(IdMap, BehavesAsAStdMapUnderRandomOperations) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> id(0, 40), op(0, 4);
  IdMap<int> mine;
  std::map<int, int> theirs;
  for (int i = 0; i < 20000; ++i) {
    const int k = id(rng);
    switch (op(rng)) {
      case 0:
        mine[k] += i;
        theirs[k] += i;
        break;
      case 1: {
        const auto [it, fresh] = mine.try_emplace(k);
        ASSERT_EQ(fresh, theirs.try_emplace(k).second);
        ASSERT_EQ(it->first, k);
        break;
      }
      case 2:
        ASSERT_EQ(mine.erase(k), theirs.erase(k));
        break;
      case 3: {
        const auto it = mine.find(k);
        ASSERT_EQ(it != mine.end(), theirs.count(k) == 1);
        if (it != mine.end()) {
          ASSERT_EQ(it->second, theirs[k]);
        }
        break;
      }
      default:  // erase while iterating, as the nodes forget stale entries
        for (auto it = mine.begin(); it != mine.end();) it = it->second % 3 == 0 ? mine.erase(it) : std::next(it);
        for (auto it = theirs.begin(); it != theirs.end();) it = it->second % 3 == 0 ? theirs.erase(it) : std::next(it);
    }
    ASSERT_EQ(mine.size(), theirs.size());
  }
  const std::vector<std::pair<int, int>> a(mine.begin(), mine.end());
  const std::vector<std::pair<int, int>> b(theirs.begin(), theirs.end());
  EXPECT_EQ(a, b);
  EXPECT_FALSE(mine.empty());
}

// A node's step looks its senders up in ascending order, mostly the same ones each step, some new,
// some gone: the lookups that start from the entry after the last one found.
TEST(IdMap, BehavesAsAStdMapUnderAscendingWalks) {
  std::mt19937 rng(11);
  std::bernoulli_distribution heard(0.8), forget(0.1);
  IdMap<int> mine;
  std::map<int, int> theirs;
  for (int step = 0; step < 2000; ++step) {
    for (int k = 0; k < 30; ++k) {
      if (!heard(rng)) continue;
      const auto [it, fresh] = mine.try_emplace(k);
      ASSERT_EQ(fresh, theirs.try_emplace(k).second) << "step " << step << ", id " << k;
      ASSERT_EQ(it->first, k);
      it->second = step;
      theirs[k] = step;
      if (forget(rng)) {
        const int gone = (k * 7 + step) % 30;
        ASSERT_EQ(mine.erase(gone), theirs.erase(gone));
      }
      ASSERT_EQ(mine.count(k + 1), theirs.count(k + 1));
    }
    const std::vector<std::pair<int, int>> a(mine.begin(), mine.end()), b(theirs.begin(), theirs.end());
    ASSERT_EQ(a, b) << "step " << step;
  }
}

}  // namespace
}  // namespace swarmsweep::controllers
