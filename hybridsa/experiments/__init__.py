"""Episode runner, results files, figures and the Hydra-driven experiment loop (used by eval/)."""
