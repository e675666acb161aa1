# The paper's evaluation (SPEC section 8): every approach, 30 seeded runs each. Used by
# deploy/experiment.sh; every key can also be given on its command line (see --help).
scenario: paper.yaml    # scenario YAML, relative to this file
approaches: [rb, ldr-random, ldr-repulsive, pm, sons-bs, sons-rw]
# sons-arw (SoNS-ARW, the adaptive SoNS random walk) also exists, beyond the paper: add it with
# --approaches, e.g. --approaches rb,ldr-random,ldr-repulsive,pm,sons-bs,sons-rw,sons-arw
runs: 30                # seeded runs per approach
first_seed: 1           # seeds first_seed .. first_seed + runs - 1, the same for every approach
backend: inprocess      # inprocess (all agents in one process) | dds (one process per agent)
jobs: 0                 # runs in parallel; 0 = one per core (inprocess) or 2 (dds)
run_timeout_s: 1800     # a run still going after this is stopped and reported as failed
dds_first_domain: 120   # dds: parallel runs use domains dds_first_domain, +1, ...
out: runs/experiment    # results folder, relative to the repository; rerun to resume
