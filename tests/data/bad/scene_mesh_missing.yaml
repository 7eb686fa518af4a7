# A scene whose mesh file does not exist.
structure:
  meshes:
    - name: ghost
      file: no_such_mesh.stl
