scenario: [unclosed
duration: 1 s
