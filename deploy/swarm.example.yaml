# A swarm manifest for deploy/launch: which host runs what. Every host needs this repository built
# at `root` and key-based ssh from the launching machine.
scenario: deploy/configs/paper.yaml
approach: rb
seed: 1
domain: 5
discovery_server: ground:11811      # a Fast DDS discovery server on host "ground"
dds_profile: deploy/dds/udp_only.xml
root: /opt/swarmsweep
hosts:
  ground: {address: 192.168.1.10}   # this machine (no ssh, no prefix)
  cc1: {ssh: pi@192.168.1.21}
  cc2: {ssh: pi@192.168.1.22}
world: ground
monitor: ground
agents:
  cc1: "0-12"
  cc2: "13-24"
