"""A model's reply -> a checked PDDL problem, in three steps.

    reply --extract--> problem text --lint (against the domain)--> reasons
                                    --detect (against the detector)--> reasons

``owl2pddl.problem_check`` strings them together with the parser; each
module here is one step and returns ``Reason`` values, never raises on
anything a reply can hold.
"""
