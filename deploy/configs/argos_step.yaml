# The paper's setup, but with its step taken as ARGoS's default tick of 0.1 s instead of the
# 0.026 s calibrated from RB's CCT. Only the windows counted in the paper's steps (LDR, PM
# inhibitions; pheromone evaporation) and the conversion of CCT to paper steps change.
# Used for the sensitivity study in docs/REPRODUCTION.md.
control:
  paper_step_s: 0.1
