#!/usr/bin/env bash
# test_agent_killed_mid_run.sh with lockstep.transport local: late world, steps over the local
# link, agent 7 killed mid-run; the world removes it because its link closed.
TEST_NAME=test_agent_killed_local_link KILLED_TRANSPORT=local KILLED_DOMAIN=182 exec bash "$(dirname "$0")/test_agent_killed_mid_run.sh" "$@"
