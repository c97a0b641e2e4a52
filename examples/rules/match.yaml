# examples/rules: the default match with red reading examples/rules/red_support.yaml
# (docs/your-team.md, step a). Every key not given here keeps its default (docs/config.md).
name: red_support
teams:
  red:
    numbers: [1, 2, 3]
    program: learning
    rules: examples/rules/red_support.yaml
  blue:
    numbers: [1, 2, 3]
    program: fixed
