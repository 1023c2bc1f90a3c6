# expect: 1:1: the scenario: expected a map
