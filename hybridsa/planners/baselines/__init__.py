"""The thesis's and the field's baselines as planners: Feng et al.'s MDPs, θ-blind and clairvoyant references,
Dahiya et al.'s Whittle index, fixed policies."""
