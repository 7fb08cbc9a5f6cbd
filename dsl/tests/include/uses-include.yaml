include: sub/_common.yaml
scenario: with-include
duration: 12 s
partners:
  human:
    max_force: 30 N
