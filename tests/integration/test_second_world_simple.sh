#!/usr/bin/env bash
# test_second_world.sh with multicast discovery: the worlds find each other without a server.
TEST_NAME=test_second_world_simple SWARMSWEEP_DISCOVERY=simple SECOND_WORLD_DOMAIN=159 \
  exec bash "$(dirname "$0")/test_second_world.sh" "$@"
