"""Beliefs over the hidden part ``x``: every class here satisfies :class:`hybridsa.types.Belief`."""

from hybridsa.beliefs.dirichlet import BAMOMDPBelief, BAMOMDPSample, DirichletCounts, TransitionSample
from hybridsa.beliefs.particles import ParticleFilter, WeightedParticles, project_simplex, systematic_resample

__all__ = [
    "BAMOMDPBelief",
    "BAMOMDPSample",
    "DirichletCounts",
    "ParticleFilter",
    "TransitionSample",
    "WeightedParticles",
    "project_simplex",
    "systematic_resample",
]
