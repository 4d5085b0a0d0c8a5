# The demo's matrix (`make demo`): the Ro-Ro example's capsize boundary in a few minutes on
# 2 cores. Enough realisations per cell for an MSC.141 verdict (10) and a logistic limit with
# its interval, on the sea states where the Ro-Ro's res14 matrix changes outcome with KG
# (docs/validation.md: Hs 3.0-4.0 m, KG 6.0-7.5 m), with 10-minute runs instead of 30:
# a demonstration of the method, not the MSC.141 assessment (use res14 for that). Its
# limiting KGs lie above the res14 ones, since a shorter run gives a ship fewer chances to
# capsize. This preset sets the Hs grid, so the sweep says on stderr that it replaces it.
description: demo (Hs 3.0, 3.5, 4.0 m; 10 realisations of 600 s per cell)
seaway:
  hs: [3.0, 3.5, 4.0]
simulation:
  duration: 600
  realisations: 10
