# Nothing to protect: not "certified safe".
structure: {}
