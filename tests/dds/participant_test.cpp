// dds::Participant with a fixed participant id in a process that already has a participant with
// that id on the domain: the first must keep working (Fast DDS 2.9, deleting the second after its
// failed enable, deleted the first's insides; link_tests run as one process lost a world that way).
#include "swarmsweep/dds/dds_setup.hpp"
#include "support/test_domain.hpp"

#include "swarmsweepPubSubTypes.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace swarmsweep {
namespace {

TEST(Participant, AFixedIdAlreadyHeldInThisProcessLeavesTheHolderWorking) {
  testing_support::TestDomain domain;
  dds::Participant first(domain.id(), "first");  // the first of a fresh domain: participant id 0
  {
    dds::Participant second(domain.id(), "second", 0, /*participant_id=*/0);
    ASSERT_NE(second.get(), nullptr);
  }
  // The first participant still makes endpoints and still matches a reader of its own.
  auto* topic = first.topic<msg::AgentStatusPubSubType>(dds::topics::agent_status(1));
  auto* writer = first.writer(topic, dds::state_writer_qos());
  dds::Participant third(domain.id(), "third");
  auto* reader = third.reader(third.topic<msg::AgentStatusPubSubType>(dds::topics::agent_status(1)),
                              dds::state_reader_qos(8));
  bool matched = false;
  for (int i = 0; i < 200 && !matched; ++i) {
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    writer->get_publication_matched_status(st);
    matched = st.current_count > 0;
    if (!matched) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_TRUE(matched) << "the first participant's writer never matched";
  ASSERT_NE(reader, nullptr);
}

}  // namespace
}  // namespace swarmsweep
