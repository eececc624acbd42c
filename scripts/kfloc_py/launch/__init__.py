"""Live runs: the launcher that starts and supervises a launch file's processes
(scripts/launch), lcm-spy with the project's types (scripts/spy), and private network
namespaces that keep a run's LCM traffic to itself."""
