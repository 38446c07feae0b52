# The experiment for the line-world fixtures of tests/validate (fixtures/broken_line.c): only its
# domain config and problems matter to `mra validate`.
name: validate_line
domain:
  plugin: mra.test.validate.line
  config:
    length: 40
problems:
  kind: fixed
  start: [4, 17, 30, 8]
  goal: [35, 2, 30, 9]
planners:
  - {label: MRA*, algorithm: mra, resolutions: ["1", "2"]}
