# Ablation: AS-DTRRT without the artificial-potential-field guidance (F = F_rand only, eq (9)
# without F_att and F_rep); the adaptive step stays on.  Its own name in the database.
planner: ASDTRRT
name: ASDTRRT-noAPF
params:
  apf: false
