"""The published planners' domain knowledge by domain: :func:`published_knowledge` picks POMCP's legal and preferred
actions for a model (hybridsa/domains/rocksample_knowledge.py, hybridsa/domains/tag_knowledge.py)."""

from __future__ import annotations

from hybridsa.models.knowledge import ActionKnowledge


def published_knowledge(model, **settings) -> ActionKnowledge:
    """Silver & Veness's POMCP knowledge for ``model`` (a RockSample or a Tag).

    Args:
        settings: :class:`~hybridsa.models.knowledge.ActionKnowledge`'s ``tree``, ``rollout``, ``prior_count``,
            ``prior_value``.

    Raises:
        ValueError: a model of another domain (no published knowledge here).
    """
    from hybridsa.domains.rocksample import RockSample
    from hybridsa.domains.tag import Tag

    if isinstance(model, RockSample):
        from hybridsa.domains.rocksample_knowledge import RockSampleKnowledge

        return RockSampleKnowledge(model, **settings)
    if isinstance(model, Tag):
        from hybridsa.domains.tag_knowledge import TagKnowledge

        return TagKnowledge(model, **settings)
    raise ValueError(f"no published knowledge for {type(model).__name__} (RockSample and Tag have POMCP's)")
