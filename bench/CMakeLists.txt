# bench: its targets are defined here.
