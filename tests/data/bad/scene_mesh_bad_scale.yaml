# A scene with a negative mesh scale.
structure:
  meshes:
    - name: beam
      file: mesh_stl_truncated.stl
      scale: -2
