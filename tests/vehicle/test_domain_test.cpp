// The DDS domain allocator of the tests that open DDS (tests/support/test_domain.hpp): two in one
// process, or one held by another process, get different domains; a domain is free again once its
// holder is destroyed or killed; with every domain taken it gives up with a message. On domains
// 50..52 (nobody's) with lock files in a folder of its own, so that it never holds up a real test.
#include "support/test_domain.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

namespace swarmsweep::testing_support {
namespace {

using namespace std::chrono_literals;

constexpr int kFirst = 50, kLast = 52;

class TestDomainAllocator : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string templ = (std::filesystem::temp_directory_path() / "swarmsweep-test-domain-XXXXXX").string();
    ASSERT_NE(::mkdtemp(templ.data()), nullptr);
    dir_ = templ;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::unique_ptr<TestDomain> take(int first = kFirst, int last = kLast, std::chrono::milliseconds wait = 0ms) {
    return std::make_unique<TestDomain>(first, last, dir_, wait);
  }

  // Another process that takes a domain of [first, last] and holds it until killed (at the latest
  // when this object goes); domain is what it took (-1: none free).
  struct Holder {
    pid_t pid = -1;
    int domain = -1;
    ~Holder() { kill_and_reap(); }
    void kill_and_reap() {
      if (pid <= 0) return;
      ::kill(pid, SIGKILL);
      int status = 0;
      ::waitpid(pid, &status, 0);
      pid = -1;
    }
  };
  void hold_in_another_process(int first, int last, Holder& h) {
    int fds[2];
    if (::pipe(fds) != 0) return;
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      ::close(fds[0]);
      int id = -1;
      try {
        static TestDomain held(first, last, dir_, 0ms);
        id = held.id();
      } catch (const std::exception&) {
      }
      if (::write(fds[1], &id, sizeof id) != sizeof id) ::_exit(1);
      for (;;) ::pause();
    }
    h.pid = pid;
    ::close(fds[1]);
    if (::read(fds[0], &h.domain, sizeof h.domain) != sizeof h.domain) h.domain = -2;
    ::close(fds[0]);
  }

  std::string dir_;
};

TEST_F(TestDomainAllocator, TwoInOneProcessGetDifferentDomains) {
  auto a = take();
  auto b = take();
  EXPECT_NE(a->id(), b->id());
  for (const auto* d : {a.get(), b.get()}) {
    EXPECT_GE(d->id(), kFirst);
    EXPECT_LE(d->id(), kLast);
    EXPECT_TRUE(std::filesystem::exists(d->lock_file()));
  }
}

TEST_F(TestDomainAllocator, ADestroyedHolderFreesItsDomain) {
  int first_id = -1;
  {
    auto a = take();
    first_id = a->id();
  }
  EXPECT_EQ(take()->id(), first_id);
}

TEST_F(TestDomainAllocator, ADomainHeldByAnotherProcessIsPassedOver) {
  auto mine = take();
  Holder theirs;
  hold_in_another_process(kFirst, kLast, theirs);
  ASSERT_GT(theirs.pid, 0);
  EXPECT_GE(theirs.domain, kFirst) << "the other process found no free domain";
  EXPECT_NE(theirs.domain, mine->id());
}

TEST_F(TestDomainAllocator, AKilledHolderFreesItsDomainAndAFullRangeGivesUp) {
  Holder theirs;
  hold_in_another_process(kFirst, kFirst, theirs);
  ASSERT_EQ(theirs.domain, kFirst);
  try {
    take(kFirst, kFirst, 200ms);
    ADD_FAILURE() << "took a domain another process holds";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("every test DDS domain 50..50 is in use"), std::string::npos) << e.what();
  }
  theirs.kill_and_reap();
  EXPECT_EQ(take(kFirst, kFirst)->id(), kFirst);
}

TEST_F(TestDomainAllocator, ItWaitsForADomainToBeFreed) {
  Holder theirs;
  hold_in_another_process(kFirst, kFirst, theirs);
  ASSERT_EQ(theirs.domain, kFirst);
  std::thread killer([&theirs] {
    std::this_thread::sleep_for(300ms);
    theirs.kill_and_reap();
  });
  const auto start = std::chrono::steady_clock::now();
  auto d = take(kFirst, kFirst, 10s);
  killer.join();
  EXPECT_EQ(d->id(), kFirst);
  EXPECT_GE(std::chrono::steady_clock::now() - start, 250ms);
}

}  // namespace
}  // namespace swarmsweep::testing_support
