"""owl2pddl: planning domains kept in an OWL knowledge graph, compiled
losslessly to PDDL and Unified Planning.

Nothing heavy is imported here: ``owl2pddl --help`` must answer fast.
"""
__version__ = "0.1.0"
