# Sourced by the fake autopilot's flight tests after common.sh, with DOMAIN and OUT set: fly().
fake_dir="${here}/../fake_autopilot"
[ -d "${fake_dir}/node_modules/node-mavlink" ] || fail "node-mavlink is not installed: run deploy/setup.sh"
RUN_DIR="${OUT}"  # fail() shows the tails of ${OUT}/logs/*.log
mkdir -p "${OUT}/logs"

# fly NAME PROFILE FAKE_ARGS...: starts the fake and the agent; the agent's pid is in $agent_pid.
# LINK=tcp makes the fake a TCP server and the agent its client. Each case gets a port of its own:
# the fakes of earlier cases keep sending to theirs until the test ends, and an agent given the
# port of one of them flew that one (a random port per case collided once in a CI run).
next_port=$((14600 + (RANDOM % 300)))
fly() {
  local name="$1" profile="$2"
  shift 2
  next_port=$((next_port + 1))
  local port="${next_port}"
  local fake_link=(--connect "127.0.0.1:${port}") url="udp://127.0.0.1:${port}"
  if [ "${LINK:-udp}" = tcp ]; then
    fake_link=(--tcp-listen "${port}")
    url="tcp://127.0.0.1:${port}"
  fi
  node "${fake_dir}/fake_autopilot.js" --profile "${profile}" "${fake_link[@]}" --log "${OUT}/logs/${name}.fake.log" "$@" \
    > "${OUT}/${name}.fake.out" 2>&1 &
  AGENT_PIDS+=($!)
  "$(bin_of agent)" --backend mavlink ${AGENT_CONFIG:+--config "${AGENT_CONFIG}"} --mavlink "${url}" --autopilot "${profile}" \
    --approach rb --agents 1 --id 0 --domain "${DOMAIN}" --log-file "${OUT}/logs/${name}.agent.log" > "${OUT}/${name}.agent.out" 2>&1 &
  agent_pid=$!
  AGENT_PIDS+=("${agent_pid}")
}
