# Bridges: every protocol's lines (good, garbage, bad checksums, partial) and the node's line
# splitting, stamping and counting.
kfloc_add_test(bridges kfloc_bridges_test
  SOURCES protocols_test.cpp bridge_node_test.cpp
  LIBS kfloc_bridges)
