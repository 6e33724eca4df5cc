# mapper_service: its targets are defined here.
