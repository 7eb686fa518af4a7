structure: {boxes: [
  - name: b
