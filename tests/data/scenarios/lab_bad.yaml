# Deliberately invalid: unknown key and out-of-range value (the CLI must exit with status 2).
name: lab_bad
duration: -1
robots:
  circle: {count: 0}
  colour: red
