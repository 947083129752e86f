"""Data files shipped inside the owl2pddl wheel."""
