"""PDDL front end (text -> IR) and writer (IR -> canonical text)."""
