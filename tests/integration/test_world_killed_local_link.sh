#!/usr/bin/env bash
# test_world_killed.sh with lockstep.transport local: the world killed mid-run, its agents on the
# local link leave at once (the link closes), the monitor within the world's DDS lease.
TEST_NAME=test_world_killed_local_link WORLD_KILLED_TRANSPORT=local WORLD_KILLED_DOMAIN=183 \
  exec bash "$(dirname "$0")/test_world_killed.sh" "$@"
