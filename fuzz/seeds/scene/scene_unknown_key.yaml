structure:
  ibeams: []
  bogus: 1
