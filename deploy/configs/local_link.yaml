# The paper's setup with the lockstep's steps over the local link (README, "Lockstep protocol"):
# agents on the world's machine step over a Unix socket, the others over DDS; same results.
#   deploy/demo.sh --config deploy/configs/local_link.yaml
lockstep:
  transport: local
