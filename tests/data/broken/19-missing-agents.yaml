# expect: 2:1: missing required key 'agents' at the top level
name: broken
timing: {sample_time: 0.2, duration: 10}
clouds:
  - {name: cloud-a, intra_delay: 1, agents: [abs1]}
  - {name: cloud-b, intra_delay: 1, agents: [abs2]}
links:
  - {clouds: [cloud-a, cloud-b], delay: 2}
