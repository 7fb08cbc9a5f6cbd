include: _cycle-b.yaml
