lines: [unclosed
