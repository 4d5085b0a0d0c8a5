# CI-sized smoke sweep: 3 realisations of 2 minutes per cell on the case's own grid (Hs, Tp, KG
# stay the case's). Numbers from it are not a survival assessment (too short, too few runs:
# every cell without a capsize is "no verdict (n < 10)"); use res14 for that.
# A preset overrides the case's keys of the same name (see shipstab_cli/sweep/presets.py).
description: quick smoke sweep (the case's grid, 3 realisations of 120 s per cell)
simulation:
  duration: 120
  realisations: 3
  capsize: {mean_heel_window: 60}
