structure:
  plates:
    - name: p
      center: [0, 0, 0]
      size: [1, 1]
      thickness: thick
