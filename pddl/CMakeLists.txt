# The general PDDL planner: parser, grounder, heuristics, searches, plan reader and validator, the
# Fast Downward backend. It knows nothing of tables; planning/ (table clearing) builds on it.
declutter_module(declutter_pddl pddl declutter_common)
