"""Mutation testing of the project itself: a maintained list of deliberate bugs
(tests/mutations.yaml), each applied to a copy of the tree, rebuilt and tested
(scripts/mutate; docs/testing.md)."""
