# The experiment for the template C domain (plugins/template/domain_c/room.c) under validate.
name: validate_room
domain:
  plugin: template.room
  config:
    width: 13
    height: 10
problems:
  kind: random
  count: 4
  seed: 3
planners:
  - {label: MRA*, algorithm: mra, resolutions: ["1", "3"]}
