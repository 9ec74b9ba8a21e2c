"""Beliefs over the hidden part ``x``: every class here satisfies :class:`hybridsa.types.Belief`."""

from hybridsa.beliefs.bernstein import BernsteinPoly, FactoredPoly
from hybridsa.beliefs.bernstein_ops import certify_range, validate_transition_polys
from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.beliefs.dirichlet import BAMOMDPBelief, DirichletCounts
from hybridsa.beliefs.dirichlet_samples import BAMOMDPSample, TransitionSample
from hybridsa.beliefs.particles import ParticleFilter, WeightedParticles, project_simplex, systematic_resample
from hybridsa.beliefs.polynomial import PolynomialBelief, ReductionReport, SamplerSettings
from hybridsa.beliefs.sparse_categorical import SparseCategoricalBelief
from hybridsa.beliefs.state_particles import StateParticles

__all__ = [
    "BAMOMDPBelief",
    "BAMOMDPSample",
    "BernsteinPoly",
    "CategoricalBelief",
    "DirichletCounts",
    "FactoredPoly",
    "ParticleFilter",
    "PolynomialBelief",
    "ReductionReport",
    "SamplerSettings",
    "SparseCategoricalBelief",
    "StateParticles",
    "TransitionSample",
    "WeightedParticles",
    "certify_range",
    "project_simplex",
    "systematic_resample",
    "validate_transition_polys",
]
