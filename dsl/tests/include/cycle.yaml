include: sub/_cycle-a.yaml
scenario: cycle
