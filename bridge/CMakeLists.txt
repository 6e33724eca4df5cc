# bridge: its targets are defined here.
