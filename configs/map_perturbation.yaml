# The true map corrupted with known errors, for the perturbed rows of
# `mapunc experiment uncertainty` (prediction/map_perturbation.hpp; docs/predictor.md).
# Every key is required. Drawn per element and per tick, in the map's ego frame.
perturbation:
  seed: 7
  draws: 8                  # independent perturbations per tick, pooled by the perturbed rows
  scale_min_m: 0.05         # per-element error scale s, log-uniform in [min, max]
  scale_max_m: 2.0          #   (the online maps' mean b is 0.6-1.3 m, docs/predictor.md)
  rotation_arm_m: 15.0      # rotation ~ Laplace(0, s / arm) rad about the element's centre
  drop_rate: 0.1            # an element is left out
  false_line_rate: 0.15     # a false copy of the same class beside an element
  false_offset_min_m: 2.0   #   moved along its normal by this much (either side)
  false_offset_max_m: 4.0
  boundary_cut_rate: 0.3    # a boundary is cut short, keeping a fraction of its length
  cut_keep_min: 0.3
  cut_keep_max: 0.8
