# A swarm manifest for a first hardware-in-the-loop flight in a lab (deploy/launch MANIFEST; see
# README "First flight in a lab"). Two real vehicles, each flown by the agent on its own companion
# computer over a serial link to its autopilot; the other 8 agents are simulated on the ground
# station, which also runs the world simulator (it senses for the real vehicles too), the monitor
# and a Fast DDS discovery server. Every host needs this repository built at `root`
# (deploy/setup.sh) and key-based ssh from the ground station.
#
# The scenario: deploy/configs/hil.yaml (10 UAVs, 16 m arena: x and y in -8..8 m). Copy it, add
# to its hil section the start poses you measured, then copy the result to the same path on every
# companion computer (the agents read it there, under `root`):
#
#   cp deploy/configs/hil.yaml deploy/configs/lab_hil.yaml
#   edit deploy/configs/lab_hil.yaml: its hil section becomes
#     hil:
#       vehicles:             # where each real vehicle stands in the arena frame when it arms:
#         - {id: 0, x: -2.0, y: -7.0, heading_deg: 90}   # metres; heading counter-clockwise from +x
#         - {id: 1, x: 2.0, y: -7.0, heading_deg: 90}
#       leave_margin_m: 1.5   # a real vehicle this far outside the arena hovers until the run ends
#                             # (RB; SoNS-RW's line turns outside by design: keep 4 m for it)
#   scp deploy/configs/lab_hil.yaml pi@192.168.1.21:/opt/swarmsweep/deploy/configs/
#   scp deploy/configs/lab_hil.yaml pi@192.168.1.22:/opt/swarmsweep/deploy/configs/
#
# The ids under `vehicles:` below must be exactly the scenario's hil.vehicles ids: deploy/launch
# refuses the manifest otherwise.
scenario: deploy/configs/lab_hil.yaml
approach: rb
seed: 1
# domain: 5                          # default: the scenario's lockstep.domain
discovery_server: ground:11811       # multicast rarely crosses a lab's Wi-Fi: use a discovery server
dds_profile: deploy/dds/udp_only.xml
root: /opt/swarmsweep                # the repository on the companion computers
hosts:
  ground: {address: 192.168.1.10}    # the ground station: this machine (no ssh, no prefix)
  cc1: {ssh: pi@192.168.1.21}        # companion computer of the PX4 vehicle
  cc2: {ssh: pi@192.168.1.22}        # companion computer of the ArduPilot vehicle
world: ground
monitor: ground
agents:
  cc1: "0"
  cc2: "1"
  ground: "2-9"                      # simulated
vehicles:                            # the real ones: agent id -> its autopilot's MAVLink link
  0:
    mavlink: serial:///dev/ttyACM0:921600   # a Pixhawk's USB port
    autopilot: px4
  1:
    mavlink: serial:///dev/ttyUSB0:57600    # an FTDI cable on the flight controller's TELEM port
    autopilot: ardupilot
    # step_log: false                # default true: <root>/runs/<run name>/steps_1.jsonl on cc2
land_wait_s: 90                      # on Ctrl-C, how long the vehicles get to land before their agents
                                     # are killed; keep it above the scenario's vehicle.land_timeout_s (60)
