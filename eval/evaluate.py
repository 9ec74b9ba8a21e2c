"""Run an experiment: ``python eval/evaluate.py [experiment=NAME] [overrides...]``.

Writes episodes.csv, summary.json and the figure into the Hydra run directory and prints it.
Same function as the ``hybridsa-eval`` console script.
"""

from hybridsa.experiments.cli import eval_main

if __name__ == "__main__":
    eval_main()
