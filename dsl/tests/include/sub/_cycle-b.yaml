include: _cycle-a.yaml
