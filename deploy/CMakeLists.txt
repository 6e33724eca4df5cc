# deploy: its targets are defined here.
